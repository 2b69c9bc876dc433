//! The whole simulated data collection: meshes per modality, randomly rotated, labelled by the
//! crowd campaign and the selection tool, as rankings lines plus mesh files (in memory: the
//! caller writes them).
//!
//! Layout the caller writes, per modality:
//! - `<modality>/rankings.jsonl`: one comparison a line (`rankings` crate format), mesh paths
//!   relative to it (`meshes/<family>_<nn>.obj`), the SHA-256 of each mesh file's bytes, the
//!   worker (`w017` crowd, `u04` tool) and the source (`hit` or `tool`);
//! - `<modality>/meshes/<family>_<nn>.obj`: the rotated mesh, part labels as groups;
//! - `<modality>/meshes/<family>_<nn>.latent.csv`: the latent saliency per vertex (`saliency`
//!   and `part` columns, canonical vertex order), the ground truth the crowd perceived;
//! - `summary.json` at the top: counts, rejection rates and the options used.

use crate::hit::{CampaignError, HitOptions, HitReport, Labelled, run_campaign};
use crate::items::Subject;
use crate::tool::{ToolOptions, run_tool};
use crate::worker::{PopulationOptions, Worker, recruit, recruit_tool_users};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rankings::Comparison;
use rayon::prelude::*;
use serde::Serialize;
use shapes::{Family, Modality};
use std::collections::BTreeMap;

/// What to generate. Defaults are the paper's scale (section 3): about 17,000 comparisons over
/// about 150 meshes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DataOptions {
    pub seed: u64,
    /// Comparisons per modality. Default grasp 10,000, press 5,000, touch 2,000.
    pub comparisons: Vec<(Modality, usize)>,
    /// Members of each family per modality. Default grasp 7 (13 families), press 7 (6), touch 6
    /// (3): 151 meshes.
    pub meshes_per_family: Vec<(Modality, usize)>,
    /// Share of each modality's comparisons that come from crowd HITs; the rest from the
    /// selection tool. Default 0.25 (the paper: 4,200 of 17,400).
    pub hit_share: f64,
    /// How each mesh is posed when written. Default [`Posing::Resting`].
    pub posing: Posing,
    pub population: PopulationOptions,
    pub hits: HitOptions,
    pub tool: ToolOptions,
}

impl Default for DataOptions {
    fn default() -> Self {
        DataOptions {
            seed: 1,
            comparisons: vec![
                (Modality::Grasp, 10_000),
                (Modality::Press, 5_000),
                (Modality::Touch, 2_000),
            ],
            meshes_per_family: vec![
                (Modality::Grasp, 7),
                (Modality::Press, 7),
                (Modality::Touch, 6),
            ],
            hit_share: 0.25,
            posing: Posing::Resting,
            population: PopulationOptions::default(),
            hits: HitOptions::default(),
            tool: ToolOptions::default(),
        }
    }
}

/// How the data set's meshes are posed. The crowd judges each shape upright (its latent
/// saliency says the top of a mug handle beats its bottom), as the paper's people judged
/// upright 3D Warehouse models, so a model can only learn such answers if it can find up again.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Posing {
    /// Upright, in one of the two conventions real files use: +Z up (scanners, CAD) or +Y up
    /// (modelling tools), chosen per mesh at random, and turned about up by a random angle. A
    /// model trained on these learns shapes in the poses real meshes come in, and to find up
    /// (`saliency::pose`).
    Upright,
    /// As [`Posing::Upright`], except that the long tools ([`rests_on_its_side`]: screwdrivers,
    /// shovels, knives, hammers) lie on their side, turned about their length by a random
    /// angle, as such tools rest on a table and as their scans come (the ContactDB and YCB
    /// tools of `../shared/meshes` all lie): a model that meets them only standing learns
    /// where their parts are in height (upright views, `saliency::views::ScreenUp::Up`) and
    /// gets the real lying screwdriver backwards (AUC 0.43). The crowd is shown every shape
    /// upright, as in `Upright`, so its answers are the same; only the files lie.
    Resting,
    /// Exactly as generated: +Z up, no turn.
    AsGenerated,
    /// Turned at random altogether: no up survives (for models trained without up).
    Random,
}

/// One mesh of the data set.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MeshRecord {
    /// Path relative to the modality folder (and so to its rankings file).
    pub path: String,
    pub family: &'static str,
    /// The shape seed (`tactile shapes FAMILY --seed N` makes the same object, upright).
    pub shape_seed: u64,
    pub sha256: String,
    pub vertices: usize,
    pub faces: usize,
    /// The rotation applied (quaternion x, y, z, w) about the bounding-box centre.
    pub rotation: [f32; 4],
    pub parts: Vec<String>,
    pub comparisons: usize,
}

/// A file of the data set.
#[derive(Clone, Debug, PartialEq)]
pub struct File {
    /// Relative to the modality folder.
    pub path: String,
    pub bytes: Vec<u8>,
}

/// Per-family counts.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct FamilyCounts {
    pub meshes: usize,
    pub comparisons: usize,
    pub more: usize,
    pub same: usize,
    /// The latent order's own pairwise error on the family's `more` answers (see
    /// [`ModalityReport::latent_error_rate`]).
    pub latent_error_rate: f64,
    /// Its numerator while answers are counted: `more` answers against the latent order count
    /// 2, those on a latent tie 1.
    #[serde(skip)]
    latent_half_errors: usize,
}

/// What happened for one modality.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModalityReport {
    pub modality: Modality,
    pub meshes: usize,
    pub comparisons: usize,
    pub from_hits: usize,
    pub from_tool: usize,
    pub more: usize,
    pub same: usize,
    /// `more` answers that contradict the latent order (the latent of the vertex answered less
    /// salient is higher).
    pub more_against_latent: usize,
    pub more_against_latent_rate: f64,
    /// The error the latent saliency itself makes on the `more` answers, scored as `tactile
    /// eval` scores a model: an answer against the latent order counts 1, an answer on a latent
    /// tie (the two vertices' latent values equal) counts half, since the crowd's answer there
    /// is a coin flip nothing on the mesh can predict. The floor of every model's error on
    /// this data (per family in `families`): the paper's Table 1 (1.1 to 4.3%) bounds its
    /// crowd's floor from above.
    pub latent_error_rate: f64,
    pub hits: HitReport,
    pub families: BTreeMap<&'static str, FamilyCounts>,
}

/// One modality's data.
#[derive(Clone, Debug)]
pub struct ModalityData {
    pub modality: Modality,
    pub comparisons: Vec<Comparison>,
    pub meshes: Vec<MeshRecord>,
    /// Mesh and latent files (paths relative to the modality folder).
    pub files: Vec<File>,
    pub report: ModalityReport,
}

/// The summary written beside the data.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    pub generator: &'static str,
    pub note: &'static str,
    pub options: DataOptions,
    pub meshes: usize,
    pub comparisons: usize,
    pub hits_submitted: usize,
    pub hits_rejected: usize,
    pub rejection_rate: f64,
    pub modalities: Vec<ModalityReport>,
    pub mesh_list: BTreeMap<String, Vec<MeshRecord>>,
}

/// The generated data set.
#[derive(Clone, Debug)]
pub struct Dataset {
    pub modalities: Vec<ModalityData>,
    pub summary: Summary,
}

/// Why generation failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DataError {
    #[error(transparent)]
    Shape(#[from] shapes::ShapeError),
    #[error("{modality}: {source}")]
    Campaign {
        modality: &'static str,
        source: CampaignError,
    },
    #[error(
        "{0}: the written mesh does not read back in the same vertex numbering (a rotation made two vertices coincide)"
    )]
    NotCanonical(String),
}

/// Stream ids for [`shapes::mix_seed`].
const STREAM_SHAPES: u64 = 0x5ea5;
const STREAM_ROTATION: u64 = 0x7077;
const STREAM_CROWD: u64 = 0xc0d;

struct Built {
    record: MeshRecord,
    mesh: mesh::Mesh,
    latent: Vec<f32>,
    area: Vec<f64>,
    tool_weight: Vec<f64>,
    obj: Vec<u8>,
    csv: Vec<u8>,
}

/// Whether `family` rests on its side under [`Posing::Resting`]: the long tools, which no table
/// holds upright.
pub fn rests_on_its_side(family: Family) -> bool {
    matches!(
        family,
        Family::Screwdriver | Family::Shovel | Family::Knife | Family::Hammer
    )
}

/// Generates one mesh of a modality: the shape, its rotation, its files.
fn build_mesh(
    options: &DataOptions,
    modality: Modality,
    family: Family,
    index: usize,
) -> Result<Built, DataError> {
    let stream = (modality as u64) << 40 | (family as u64) << 20 | index as u64;
    let shape_seed = shapes::mix_seed(STREAM_SHAPES ^ stream, options.seed) >> 32;
    let shape = shapes::generate(family, shape_seed)?;
    let path = format!("meshes/{}_{index:02}.obj", family.name());
    let mut rng =
        ChaCha8Rng::seed_from_u64(shapes::mix_seed(STREAM_ROTATION ^ stream, options.seed));
    // A rotation can (very rarely) round two vertices onto one point; draw again if so.
    for _ in 0..8 {
        // The pose written, and the pose the crowd is shown (upright: see `Posing::Resting`).
        let (rotation, shown) = match options.posing {
            Posing::Random => {
                let r = shapes::random_rotation(&mut rng);
                (r, r)
            }
            Posing::AsGenerated => (glam::Quat::IDENTITY, glam::Quat::IDENTITY),
            Posing::Upright | Posing::Resting => {
                use rand::RngExt;
                let yaw = glam::Quat::from_rotation_z(rng.random::<f32>() * std::f32::consts::TAU);
                // +Z up becomes +Y up by a quarter turn about X.
                let y_up = rng.random::<bool>();
                let convention = if y_up {
                    glam::Quat::from_rotation_x(-std::f32::consts::FRAC_PI_2)
                } else {
                    glam::Quat::IDENTITY
                };
                // Laid down: turned about its length (generated along Z) by a random angle, then
                // a quarter turn about Y puts the length along X. (Drawn after the upright
                // pose's numbers, so every other family's meshes keep their bytes.)
                let lay = if options.posing == Posing::Resting && rests_on_its_side(family) {
                    let roll =
                        glam::Quat::from_rotation_z(rng.random::<f32>() * std::f32::consts::TAU);
                    glam::Quat::from_rotation_y(std::f32::consts::FRAC_PI_2) * roll
                } else {
                    glam::Quat::IDENTITY
                };
                (convention * yaw * lay, convention * yaw)
            }
        };
        let m = shape.rotated(rotation);
        let mut obj = Vec::new();
        meshio::obj::write_obj(&mut obj, &m).expect("writing to memory");
        let back = meshio::read_canonical(&obj, Some("obj"))
            .map_err(|e| DataError::NotCanonical(format!("{path}: {e}")))?;
        if back.mesh.positions.len() != m.positions.len() || back.mesh.faces != m.faces {
            continue;
        }
        let latent = shape
            .latent(modality)
            .expect("family has the modality")
            .to_vec();
        let parts = m.parts.as_ref().expect("labels");
        let mut csv = String::with_capacity(latent.len() * 16);
        csv.push_str("saliency,part\n");
        for (v, l) in latent.iter().enumerate() {
            csv.push_str(&format!(
                "{l},{}\n",
                parts.names[parts.vertex_part[v] as usize]
            ));
        }
        // The crowd sees the shape upright: with the same numbers it gives the same answers
        // as in `Posing::Upright`, whichever way the file lies.
        let upright = (shown != rotation).then(|| shape.rotated(shown));
        let area = mesh::normals::vertex_areas(upright.as_ref().unwrap_or(&m));
        let tool_weight = crate::items::tool_weights(&area, &parts.vertex_part);
        return Ok(Built {
            record: MeshRecord {
                path: path.clone(),
                family: family.name(),
                shape_seed,
                sha256: rankings::sha256_hex(&obj),
                vertices: m.positions.len(),
                faces: m.faces.len(),
                rotation: rotation.to_array(),
                parts: parts.names.clone(),
                comparisons: 0,
            },
            mesh: upright.unwrap_or(m),
            latent,
            area,
            tool_weight,
            obj,
            csv: csv.into_bytes(),
        });
    }
    Err(DataError::NotCanonical(path))
}

/// Generates the data set (see the module docs). Meshes are made in parallel; the crowd runs in
/// a fixed order from seeded generators, so the same options give the same bytes.
pub fn simulate(
    options: &DataOptions,
    progress: &dyn progress::Progress,
) -> Result<Dataset, DataError> {
    let count_for = |list: &[(Modality, usize)], m: Modality| {
        list.iter()
            .find(|(x, _)| *x == m)
            .map(|(_, n)| *n)
            .unwrap_or(0)
    };
    let mut jobs: Vec<(Modality, Family, usize)> = Vec::new();
    for &(modality, _) in &options.comparisons {
        for family in Family::for_modality(modality) {
            for i in 0..count_for(&options.meshes_per_family, modality) {
                jobs.push((modality, family, i));
            }
        }
    }
    progress.start("shapes", jobs.len() as u64);
    let built: Vec<Result<Built, DataError>> = jobs
        .par_iter()
        .map(|&(m, f, i)| {
            let b = build_mesh(options, m, f, i);
            progress.advance(1);
            b
        })
        .collect();
    progress.finish();
    let mut built_iter = built.into_iter();
    let mut by_modality: Vec<(Modality, usize, Vec<Built>)> = Vec::new();
    for &(modality, n) in &options.comparisons {
        let k = jobs.iter().filter(|(m, _, _)| *m == modality).count();
        let list = (&mut built_iter).take(k).collect::<Result<Vec<_>, _>>()?;
        by_modality.push((modality, n, list));
    }

    let mut crowd_rng = ChaCha8Rng::seed_from_u64(shapes::mix_seed(STREAM_CROWD, options.seed));
    let workers = recruit(&options.population, &mut crowd_rng);
    let tool_users = recruit_tool_users(&options.population, &mut crowd_rng);
    let mut modalities = Vec::new();
    progress.start("crowd", by_modality.len() as u64);
    for (modality, n, list) in by_modality {
        let data = label_modality(options, modality, n, list, &workers, &tool_users)?;
        modalities.push(data);
        progress.advance(1);
    }
    progress.finish();
    let reports: Vec<ModalityReport> = modalities.iter().map(|m| m.report.clone()).collect();
    let hits_submitted: usize = reports.iter().map(|r| r.hits.hits_submitted).sum();
    let hits_rejected: usize = reports.iter().map(|r| r.hits.hits_rejected).sum();
    let summary = Summary {
        generator: concat!("tactile crowd ", env!("CARGO_PKG_VERSION")),
        note: "Simulated crowd on procedural objects: latent saliency from a documented table of part priors (shapes::latent), not real people.",
        options: options.clone(),
        meshes: modalities.iter().map(|m| m.meshes.len()).sum(),
        comparisons: modalities.iter().map(|m| m.comparisons.len()).sum(),
        hits_submitted,
        hits_rejected,
        rejection_rate: hits_rejected as f64 / hits_submitted.max(1) as f64,
        modalities: reports,
        mesh_list: modalities
            .iter()
            .map(|m| (m.modality.name().to_string(), m.meshes.clone()))
            .collect(),
    };
    Ok(Dataset {
        modalities,
        summary,
    })
}

/// Runs the HIT campaign and the tool on one modality's meshes.
fn label_modality(
    options: &DataOptions,
    modality: Modality,
    target: usize,
    list: Vec<Built>,
    workers: &[Worker],
    tool_users: &[Worker],
) -> Result<ModalityData, DataError> {
    let mut rng = ChaCha8Rng::seed_from_u64(shapes::mix_seed(
        STREAM_CROWD ^ (modality as u64 + 1) << 8,
        options.seed,
    ));
    let subjects: Vec<Subject> = list
        .iter()
        .map(|b| Subject {
            mesh: &b.mesh,
            latent: &b.latent,
            vertex_area: &b.area,
            tool_weight: &b.tool_weight,
        })
        .collect();
    let hit_target = ((target as f64) * options.hit_share.clamp(0.0, 1.0)).round() as usize;
    let (mut hit_answers, hits) = if hit_target > 0 {
        run_campaign(&subjects, workers, hit_target, &options.hits, &mut rng).map_err(|source| {
            DataError::Campaign {
                modality: modality.name(),
                source,
            }
        })?
    } else {
        (Vec::new(), HitReport::default())
    };
    // Whole HITs are kept; the tool makes up the rest of the target.
    hit_answers.truncate(target);
    let tool_target = target - hit_answers.len();
    let tool_answers = run_tool(&subjects, tool_users, tool_target, &options.tool, &mut rng);
    let mut comparisons = Vec::with_capacity(target);
    let mut records: Vec<MeshRecord> = list.iter().map(|b| b.record.clone()).collect();
    let mut families: BTreeMap<&'static str, FamilyCounts> = BTreeMap::new();
    for r in &records {
        families.entry(r.family).or_default().meshes += 1;
    }
    let (mut more, mut same, mut against) = (0, 0, 0);
    let mut push = |l: &Labelled, who: &Worker, source: &str| {
        let rec = &mut records[l.subject as usize];
        let (a, b, relation) = l.answer.to_pair(l.a, l.b);
        let lat = &list[l.subject as usize].latent;
        let fam = families.entry(rec.family).or_default();
        fam.comparisons += 1;
        match relation {
            rankings::Relation::More => {
                more += 1;
                fam.more += 1;
                fam.latent_half_errors += match lat[a as usize].partial_cmp(&lat[b as usize]) {
                    Some(std::cmp::Ordering::Less) => {
                        against += 1;
                        2
                    }
                    Some(std::cmp::Ordering::Equal) => 1,
                    _ => 0,
                };
            }
            rankings::Relation::Same => {
                same += 1;
                fam.same += 1;
            }
        }
        rec.comparisons += 1;
        comparisons.push(Comparison {
            mesh: rec.path.clone(),
            sha256: rec.sha256.clone(),
            modality: modality.name().to_string(),
            a,
            b,
            relation,
            worker: Some(who.id.clone()),
            source: Some(source.to_string()),
        });
    };
    for l in &hit_answers {
        push(l, &workers[l.worker as usize], "hit");
    }
    for l in &tool_answers {
        push(l, &tool_users[l.worker as usize], "tool");
    }
    for counts in families.values_mut() {
        counts.latent_error_rate =
            0.5 * counts.latent_half_errors as f64 / counts.more.max(1) as f64;
    }
    let latent_half_errors: usize = families.values().map(|f| f.latent_half_errors).sum();
    let files = list
        .into_iter()
        .flat_map(|b| {
            let latent_path = b.record.path.replace(".obj", ".latent.csv");
            [
                File {
                    path: b.record.path.clone(),
                    bytes: b.obj,
                },
                File {
                    path: latent_path,
                    bytes: b.csv,
                },
            ]
        })
        .collect();
    let report = ModalityReport {
        modality,
        meshes: records.len(),
        comparisons: comparisons.len(),
        from_hits: hit_answers.len(),
        from_tool: tool_answers.len(),
        more,
        same,
        more_against_latent: against,
        more_against_latent_rate: against as f64 / more.max(1) as f64,
        latent_error_rate: 0.5 * latent_half_errors as f64 / more.max(1) as f64,
        hits,
        families,
    };
    Ok(ModalityData {
        modality,
        comparisons,
        meshes: records,
        files,
        report,
    })
}
