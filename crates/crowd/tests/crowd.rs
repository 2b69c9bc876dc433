//! The simulated collection behaves as the paper's (section 3): the qualification test and the
//! controls filter what they should, the rejection rate follows the careless share, and the data
//! written resolves against its meshes, byte for byte the same for the same seed.

use crowd::hit::{HitOptions, run_campaign};
use crowd::items::Subject;
use crowd::worker::{PopulationOptions, WorkerKind, recruit};
use crowd::{DataOptions, simulate};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use shapes::{Family, Modality, Shape};
use std::collections::{BTreeMap, HashMap};

struct Owned {
    shape: Shape,
    area: Vec<f64>,
    tool: Vec<f64>,
}

fn subjects_from(shapes: &[Owned]) -> Vec<Subject<'_>> {
    shapes
        .iter()
        .map(|o| Subject {
            mesh: &o.shape.mesh,
            latent: o.shape.latent(Modality::Grasp).unwrap(),
            vertex_area: &o.area,
            tool_weight: &o.tool,
        })
        .collect()
}

fn owned() -> Vec<Owned> {
    [(Family::Mug, 0), (Family::Mug, 1), (Family::Cup, 2)]
        .iter()
        .map(|&(f, s)| {
            let shape = shapes::generate(f, s).unwrap();
            let area = mesh::normals::vertex_areas(&shape.mesh);
            let tool = crowd::items::tool_weights(&area, shape.vertex_part());
            Owned { shape, area, tool }
        })
        .collect()
}

#[test]
fn rejection_rate_follows_the_careless_share_and_the_filters_work() {
    let o = owned();
    let subjects = subjects_from(&o);
    for (careless, seed) in [(0.0, 1u64), (0.1, 2), (0.3, 3)] {
        let population = PopulationOptions {
            applicants: 300,
            spammer_share: 0.3,
            careless_share: careless,
            ..Default::default()
        };
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let workers = recruit(&population, &mut rng);
        let (answers, report) =
            run_campaign(&subjects, &workers, 8000, &HitOptions::default(), &mut rng).unwrap();
        assert!(answers.len() >= 8000);
        assert_eq!(
            report.hits_submitted,
            report.hits_accepted + report.hits_rejected
        );
        // Every kept HIT has 20 task images (24 less 4 controls).
        assert_eq!(answers.len(), report.hits_accepted * 20);

        // Qualification: spammers pass with P(at least 4 of 5 right | p = 1/3) = 11/243.
        let applied = |k: &str| *report.applicants.get(k).unwrap_or(&0) as f64;
        let passed = |k: &str| *report.qualified.get(k).unwrap_or(&0) as f64;
        let spam_pass = passed("spammer") / applied("spammer");
        assert!(spam_pass < 0.12, "spammers passing: {spam_pass}");
        assert!(passed("diligent") / applied("diligent") > 0.95);
        if careless > 0.0 {
            // Careless workers are attentive on the announced test.
            assert!(passed("careless") / applied("careless") > 0.95);
        }

        // Controls: a random HIT passes with P(at least 3 of 4 right | p = 1/3) = 1/9.
        let sub = |k: &str| *report.submitted_by_kind.get(k).unwrap_or(&0) as f64;
        let rej = |k: &str| *report.rejected_by_kind.get(k).unwrap_or(&0) as f64;
        let random_hits = sub("careless") + sub("spammer");
        if random_hits > 30.0 {
            let rejected_share = (rej("careless") + rej("spammer")) / random_hits;
            // Within three standard deviations of the binomial.
            let tol = 3.0 * (8.0 / 81.0 / random_hits).sqrt();
            assert!(
                (rejected_share - 8.0 / 9.0).abs() < tol,
                "{rejected_share} of {random_hits}"
            );
        }
        // Diligent workers almost never fail clear-cut controls.
        assert!(rej("diligent") / sub("diligent") < 0.02);
        // The rejection rate is about 8/9 of the share of HITs answered at random.
        let random_share = random_hits / report.hits_submitted as f64;
        assert!(
            (report.rejection_rate - random_share * 8.0 / 9.0).abs() < 0.03,
            "careless {careless}: rejected {} with {random_share} random HITs",
            report.rejection_rate
        );
        if careless == 0.0 {
            assert!(report.rejection_rate < 0.03);
        } else {
            // Near the configured share of careless workers, of whom the controls catch 8 in 9.
            assert!(
                (report.rejection_rate - careless * 8.0 / 9.0).abs() < 0.04,
                "{}",
                report.rejection_rate
            );
        }
    }
}

#[test]
fn diligent_answers_agree_with_the_latent_order() {
    let o = owned();
    let subjects = subjects_from(&o);
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let workers = recruit(
        &PopulationOptions {
            applicants: 40,
            spammer_share: 0.0,
            careless_share: 0.0,
            ..Default::default()
        },
        &mut rng,
    );
    assert!(workers.iter().all(|w| w.kind == WorkerKind::Diligent));
    let (answers, _) =
        run_campaign(&subjects, &workers, 3000, &HitOptions::default(), &mut rng).unwrap();
    let mut against = 0;
    let mut more = 0;
    for l in &answers {
        let lat = subjects[l.subject as usize].latent;
        let (a, b, relation) = l.answer.to_pair(l.a, l.b);
        if relation == rankings::Relation::More {
            more += 1;
            against += usize::from(lat[a as usize] < lat[b as usize]);
        }
    }
    let rate = against as f64 / more as f64;
    assert!(more > 1000 && rate < 0.06, "{against} of {more}");
}

fn small_options(seed: u64, modalities: &[(Modality, usize)]) -> DataOptions {
    DataOptions {
        seed,
        comparisons: modalities.to_vec(),
        meshes_per_family: vec![
            (Modality::Grasp, 1),
            (Modality::Press, 1),
            (Modality::Touch, 2),
        ],
        ..DataOptions::default()
    }
}

/// The rankings file's bytes, as the CLI writes them.
fn jsonl(m: &crowd::dataset::ModalityData) -> Vec<u8> {
    let mut out = Vec::new();
    for c in &m.comparisons {
        rankings::write_line(&mut out, c).unwrap();
    }
    out
}

#[test]
fn the_data_resolves_against_its_meshes_and_its_floor_is_the_latent_order_error() {
    let options = small_options(
        5,
        &[
            (Modality::Grasp, 400),
            (Modality::Press, 300),
            (Modality::Touch, 200),
        ],
    );
    let data = simulate(&options, &progress::Silent).unwrap();
    assert_eq!(data.modalities.len(), 3);
    for m in &data.modalities {
        let target = options
            .comparisons
            .iter()
            .find(|(x, _)| *x == m.modality)
            .unwrap()
            .1;
        assert_eq!(m.comparisons.len(), target);
        let files: HashMap<&str, &[u8]> = m
            .files
            .iter()
            .map(|f| (f.path.as_str(), f.bytes.as_slice()))
            .collect();
        let (lines, notes) = rankings::read(&jsonl(m)[..]).unwrap();
        assert_eq!(notes, rankings::ReadNotes::default());
        let resolved = rankings::resolve(&lines, |path| {
            let bytes = files.get(path).ok_or("missing")?;
            let c = meshio::read_canonical(bytes, Some("obj")).map_err(|e| e.to_string())?;
            Ok(rankings::MeshFacts {
                sha256: rankings::sha256_hex(bytes),
                vertex_count: c.mesh.positions.len(),
            })
        })
        .unwrap();
        assert_eq!(resolved.modality, m.modality.name());
        // Every mesh is labelled, by both sources.
        assert_eq!(resolved.meshes.len(), m.meshes.len());
        let sources: std::collections::BTreeSet<&str> = m
            .comparisons
            .iter()
            .map(|c| c.source.as_deref().unwrap())
            .collect();
        assert_eq!(sources.into_iter().collect::<Vec<_>>(), ["hit", "tool"]);
        assert!(m.report.from_hits >= target / 4 && m.report.from_hits < target / 4 + 20);
        // Both relations occur, and `more` answers mostly follow the latent order.
        assert!(
            m.report.more > target / 4 && m.report.same > target / 20,
            "{}: {} more, {} same",
            m.modality.name(),
            m.report.more,
            m.report.same
        );
        assert!(
            m.report.more_against_latent_rate < 0.08,
            "{}",
            m.report.more_against_latent_rate
        );
        // Meshes are rotated away from the upright frame, each differently.
        let rotations: Vec<[f32; 4]> = m.meshes.iter().map(|r| r.rotation).collect();
        assert!(rotations.iter().all(|q| q[3].abs() < 0.9999));
        // The latent file has one row per vertex.
        for r in &m.meshes {
            let csv = files[r.path.replace(".obj", ".latent.csv").as_str()];
            assert_eq!(csv.iter().filter(|&&b| b == b'\n').count(), r.vertices + 1);
        }
        // The floor is the latent order's own error on the `more` answers as written (ties
        // half), recomputed here from the rankings and the latent files, per family too.
        let latent: BTreeMap<&str, Vec<f32>> = m
            .meshes
            .iter()
            .map(|r| {
                let csv =
                    std::str::from_utf8(files[r.path.replace(".obj", ".latent.csv").as_str()])
                        .unwrap();
                let values = csv
                    .lines()
                    .skip(1)
                    .map(|l| l.split(',').next().unwrap().parse().unwrap())
                    .collect();
                (r.path.as_str(), values)
            })
            .collect();
        let family_of: BTreeMap<&str, &str> = m
            .meshes
            .iter()
            .map(|r| (r.path.as_str(), r.family))
            .collect();
        let mut half: BTreeMap<&str, (usize, usize)> = BTreeMap::new();
        for c in m
            .comparisons
            .iter()
            .filter(|c| c.relation == rankings::Relation::More)
        {
            let l = &latent[c.mesh.as_str()];
            let (la, lb) = (l[c.a as usize], l[c.b as usize]);
            let h = if la < lb { 2 } else { usize::from(la == lb) };
            for key in ["", family_of[c.mesh.as_str()]] {
                let e = half.entry(key).or_default();
                e.0 += h;
                e.1 += 1;
            }
        }
        let rate = |(h, n): (usize, usize)| 0.5 * h as f64 / n as f64;
        assert!((m.report.latent_error_rate - rate(half[""])).abs() < 1e-12);
        assert!(m.report.latent_error_rate >= m.report.more_against_latent_rate);
        for (family, counts) in &m.report.families {
            assert!(
                (counts.latent_error_rate - rate(half[family])).abs() < 1e-12,
                "{family}: {} against {}",
                counts.latent_error_rate,
                rate(half[family])
            );
        }
    }
    assert_eq!(data.summary.comparisons, 900);
}

#[test]
fn same_seed_same_bytes() {
    let run = |seed| {
        let data = simulate(
            &small_options(seed, &[(Modality::Touch, 300)]),
            &progress::Silent,
        )
        .unwrap();
        let m = &data.modalities[0];
        (jsonl(m), m.files.clone())
    };
    let (a, fa) = run(3);
    let (b, fb) = run(3);
    assert_eq!(a, b);
    assert_eq!(fa, fb);
    let (c, _) = run(4);
    assert_ne!(a, c);
}

/// The widest axis of a mesh file's bounding box (0 = x, 1 = y, 2 = z) and its extents.
fn widest_axis(bytes: &[u8]) -> (usize, [f32; 3]) {
    let m = meshio::read_canonical(bytes, Some("obj")).unwrap().mesh;
    let b = mesh::bounding_box(&m.positions);
    let e = (b.max - b.min).to_array();
    let k = (0..3).max_by(|&i, &j| e[i].total_cmp(&e[j])).unwrap();
    (k, e)
}

#[test]
fn resting_lays_the_long_tools_down_and_the_crowd_answers_as_for_upright() {
    let resting = small_options(3, &[(Modality::Grasp, 300)]);
    assert_eq!(resting.posing, crowd::dataset::Posing::Resting);
    let upright = DataOptions {
        posing: crowd::dataset::Posing::Upright,
        ..resting.clone()
    };
    let (r, u) = (
        simulate(&resting, &progress::Silent).unwrap(),
        simulate(&upright, &progress::Silent).unwrap(),
    );
    let (r, u) = (&r.modalities[0], &u.modalities[0]);
    // The same answers on the same vertices; only the tools' files (and their hashes) differ.
    assert_eq!(r.comparisons.len(), u.comparisons.len());
    for (a, b) in r.comparisons.iter().zip(&u.comparisons) {
        assert_eq!(
            (&a.mesh, a.a, a.b, a.relation),
            (&b.mesh, b.a, b.b, b.relation)
        );
    }
    let mut lying = 0;
    for (a, b) in r.meshes.iter().zip(&u.meshes) {
        let file = |d: &crowd::dataset::ModalityData| {
            d.files
                .iter()
                .find(|f| f.path == a.path)
                .unwrap()
                .bytes
                .clone()
        };
        let family = Family::ALL.iter().find(|f| f.name() == a.family).unwrap();
        // The upright file's up: +Z or +Y, the axis its rotation turns +Z to.
        let q = glam::Quat::from_array(b.rotation);
        let up = (q * glam::Vec3::Z).abs();
        let up_axis = if up.y > up.z { 1 } else { 2 };
        if crowd::dataset::rests_on_its_side(*family) {
            assert_ne!(a.sha256, b.sha256, "{}", a.path);
            // Standing, the tool is longest along up; lying, across it.
            let (k_up, _) = widest_axis(&file(u));
            let (k_lying, e) = widest_axis(&file(r));
            assert_eq!(k_up, up_axis, "{} stands", a.path);
            assert_ne!(k_lying, up_axis, "{} lies: extents {e:?}", a.path);
            lying += 1;
        } else {
            assert_eq!(a.sha256, b.sha256, "{}", a.path);
            assert_eq!(file(r), file(u));
        }
    }
    assert_eq!(lying, 4, "screwdriver, shovel, knife and hammer");
}
