//! `tactile hits make` and `tactile hits ingest`: crowd rankings through Mechanical Turk (paper
//! section 3). See the `hits` crate.

use crate::errors::bad_input;
use crate::fsutil::{OutputDir, write_atomic};
use crate::input::{UnitsArg, UnitsChoice, load_mesh};
use crate::pathutil::relative_to_dir;
use crate::saliency_file::load_saliency;
use crate::ui::{Ui, counted};
use anyhow::{Context, Result};
use hits::known::KnownPair;
use hits::picture::PictureOptions;
use progress::Progress;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    pub command: Sub,
}

#[derive(clap::Subcommand, Debug)]
pub enum Sub {
    /// Make HIT images, batches, a qualification test and instructions for a folder of meshes.
    Make(MakeArgs),
    /// Read MTurk batch results back into a rankings file, with the paper's worker filters.
    Ingest(IngestArgs),
}

#[derive(clap::Args, Debug)]
pub struct MakeArgs {
    /// The folder of meshes (OBJ, STL, PLY, OFF; `*.saliency.*` files are not meshes).
    pub meshes_dir: PathBuf,
    /// The modality: grasp, press, touch, or a name of your own.
    #[arg(long, value_name = "NAME")]
    pub modality: String,
    /// The HIT folder to create (it must not exist or be empty).
    #[arg(short, long, value_name = "HITS_DIR")]
    pub out: PathBuf,
    /// Images per HIT.
    #[arg(long, default_value_t = 24, value_name = "N")]
    pub per_hit: usize,
    /// Control images (known answers) per HIT.
    #[arg(long, default_value_t = 4, value_name = "N")]
    pub controls: usize,
    /// Controls a worker must get right for a HIT to be kept.
    #[arg(long, default_value_t = 3, value_name = "N")]
    pub min_controls: usize,
    /// Pairs to ask about per mesh.
    #[arg(long, default_value_t = 40, value_name = "N")]
    pub pairs_per_mesh: usize,
    /// The https URL `HITS_DIR/public/` will be served from (image URLs in the batch CSV).
    #[arg(long, value_name = "URL")]
    pub base_url: Option<String>,
    /// A trusted rankings file (for example from `tactile label`) whose `more` comparisons on
    /// these meshes (matched by SHA-256) become the known answers.
    #[arg(long, value_name = "FILE")]
    pub known: Option<PathBuf>,
    /// Draw obvious known pairs from a trusted saliency map beside each mesh:
    /// `NAME.saliency.csv`, `.json` or `.ply` for mesh `NAME.obj` (and so on).
    #[arg(long)]
    pub known_saliency: bool,
    /// Random seed (same inputs and seed, same HITs).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Pixels across each of the two views of an image.
    #[arg(long, default_value_t = 400, value_name = "PX")]
    pub view_px: u32,
    /// Which axis points up in the mesh files (screen up in the images): auto is Z for STL
    /// files, Y for the others.
    #[arg(long, value_enum, default_value = "auto")]
    pub up: crate::commands::render::Up,
    /// Units of the meshes. With a unit given (not auto) images show the real size.
    #[command(flatten)]
    pub units: UnitsArg,
}

#[derive(clap::Args, Debug)]
pub struct IngestArgs {
    /// MTurk batch results CSV files (the HITs' and the qualification's).
    #[arg(required = true, value_name = "RESULTS.csv")]
    pub results: Vec<PathBuf>,
    /// The folder `tactile hits make` wrote.
    #[arg(long, value_name = "HITS_DIR")]
    pub hits: PathBuf,
    /// The rankings file to write (JSON Lines).
    #[arg(short, long, value_name = "FILE")]
    pub out: PathBuf,
    /// Also write the report as JSON.
    #[arg(long, value_name = "FILE")]
    pub report: Option<PathBuf>,
    /// Qualification answers a worker needs right (default: as made, 4 of 5).
    #[arg(long, value_name = "N")]
    pub min_qualification: Option<usize>,
    /// Controls a HIT needs right (default: as made, 3 of 4).
    #[arg(long, value_name = "N")]
    pub min_controls: Option<usize>,
    /// MTurk's auto-graded qualification test screened the workers (no qualification results).
    #[arg(long)]
    pub qualified_by_mturk: bool,
}

pub fn run(args: Args, ui: &Ui) -> Result<()> {
    match args.command {
        Sub::Make(a) => make(a, ui),
        Sub::Ingest(a) => ingest(a, ui),
    }
}

fn is_mesh_file(p: &Path) -> bool {
    let name = p
        .file_name()
        .map(|n| n.to_string_lossy().to_ascii_lowercase());
    let Some(name) = name else { return false };
    if name.contains(".saliency.") || name.starts_with('.') {
        return false;
    }
    [".obj", ".stl", ".ply", ".off"]
        .iter()
        .any(|e| name.ends_with(e))
}

/// The saliency file beside a mesh, if there is one.
fn saliency_beside(mesh: &Path) -> Option<PathBuf> {
    let stem = mesh.file_stem()?.to_string_lossy().into_owned();
    ["csv", "json", "ply"]
        .iter()
        .map(|e| mesh.with_file_name(format!("{stem}.saliency.{e}")))
        .find(|p| p.is_file())
}

fn make(a: MakeArgs, ui: &Ui) -> Result<()> {
    crate::fsutil::check_output_dir(&a.out)?;
    let modality = a.modality.trim().to_string();
    if modality.is_empty() {
        return Err(bad_input("--modality is empty"));
    }
    if !a.meshes_dir.is_dir() {
        return Err(bad_input(format!(
            "{}: not a folder of meshes",
            a.meshes_dir.display()
        )));
    }
    if a.out.exists() && (!a.out.is_dir() || std::fs::read_dir(&a.out)?.next().is_some()) {
        return Err(bad_input(format!(
            "{}: exists and is not an empty folder; choose a new HIT folder",
            a.out.display()
        )));
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(&a.meshes_dir)
        .with_context(|| format!("cannot list {}", a.meshes_dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && is_mesh_file(p))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(bad_input(format!(
            "{}: no mesh files (.obj, .stl, .ply, .off)",
            a.meshes_dir.display()
        )));
    }
    let mut out = OutputDir::create(&a.out)?;
    let size_known = a.units.units != UnitsChoice::Auto;
    let mut inputs = Vec::new();
    for f in &files {
        let input = load_mesh(f, a.units.units, ui)?;
        let saliency = if a.known_saliency {
            match saliency_beside(f) {
                Some(p) => Some(load_saliency(&p, input.mesh.positions.len())?),
                None => None,
            }
        } else {
            None
        };
        let size = mesh::bounding_box(&input.mesh.positions).size();
        let up = crate::commands::label::frame(a.up, input.format).up;
        inputs.push(hits::MeshInput {
            path: relative_to_dir(&a.out, f)?,
            sha256: input.sha256,
            size_text: size_known.then(|| label::prompt::size_caption(size)),
            mesh: input.mesh,
            saliency,
            up,
        });
    }
    if a.known_saliency && inputs.iter().all(|m| m.saliency.is_none()) {
        return Err(bad_input(format!(
            "--known-saliency: no NAME.saliency.csv/.json/.ply beside any mesh in {}",
            a.meshes_dir.display()
        )));
    }
    let known = match &a.known {
        Some(p) => known_pairs(p, &inputs, &modality, ui)?,
        None => Vec::new(),
    };
    let options = hits::MakeOptions {
        modality: modality.clone(),
        per_hit: a.per_hit,
        controls: a.controls,
        min_controls_right: a.min_controls,
        pairs_per_mesh: a.pairs_per_mesh,
        base_url: a.base_url.clone(),
        seed: a.seed,
        view_px: a.view_px,
        ..hits::MakeOptions::default()
    };
    let bar = ui.progress();
    let mut manifest =
        hits::plan(&inputs, &known, &options, &bar).map_err(|e| bad_input(e.to_string()))?;

    // Images, in parallel, in chunks so memory stays bounded.
    let prepared: Vec<hits::picture::Prepared> = inputs
        .par_iter()
        .map(|m| hits::picture::Prepared::new(&m.mesh, m.up))
        .collect();
    let picture = PictureOptions {
        view_px: a.view_px,
        ..PictureOptions::default()
    };
    let n = manifest.images.len();
    bar.start("images", n as u64);
    for start in (0..n).step_by(64) {
        let end = (start + 64).min(n);
        let drawn: Vec<(Vec<u8>, _)> = (start..end)
            .into_par_iter()
            .map(|i| {
                let d = hits::draw_image(&manifest, &prepared, i, &picture);
                bar.advance(1);
                d
            })
            .collect();
        for (k, (png, spots)) in drawn.into_iter().enumerate() {
            let i = start + k;
            manifest.images[i].markers = Some(spots);
            let name = format!("public/img/{}.png", manifest.images[i].id);
            out.write(&name, |w| w.write_all(&png))?;
        }
    }
    bar.finish();
    for (name, text) in hits::mturk::documents(&manifest) {
        out.write(&name, |w| w.write_all(text.as_bytes()))?;
    }
    let json = manifest.to_json();
    out.write("manifest.json", |w| w.write_all(json.as_bytes()))?;
    out.commit()?;
    let count = |r: hits::Role| manifest.images.iter().filter(|i| i.role == r).count();
    ui.note(format!(
        "{}: {} HITs of {} images ({} pairs, {} control images, {} qualification, {} examples) over {}",
        a.out.display(),
        manifest.hits.len(),
        a.per_hit,
        count(hits::Role::Pair),
        count(hits::Role::Control),
        count(hits::Role::Qualification),
        count(hits::Role::Example),
        counted(inputs.len(), "mesh")
    ));
    if a.base_url.is_none() {
        ui.note("no --base-url: the batch CSV holds relative image paths; pass the https URL public/ will be served from to get MTurk-ready URLs");
    }
    if !size_known {
        ui.note("pass --units to write each object's real size on its images");
    }
    ui.note(format!(
        "upload {}/public/ and follow {}/README.md; keep manifest.json private (it holds the answers)",
        a.out.display(),
        a.out.display()
    ));
    Ok(())
}

/// The `more` comparisons of a trusted rankings file, on the meshes given (matched by hash).
fn known_pairs(
    path: &Path,
    meshes: &[hits::MeshInput],
    modality: &str,
    ui: &Ui,
) -> Result<Vec<KnownPair>> {
    crate::input::check_readable(path)?;
    let bytes = std::fs::read(path)?;
    let (lines, notes) =
        rankings::read(&bytes[..]).map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
    if let Some(l) = notes.truncated_last_line {
        ui.note(format!(
            "{}: line {l} is cut off and was skipped",
            path.display()
        ));
    }
    let mut out = Vec::new();
    let mut other = 0;
    for l in &lines {
        let c = &l.comparison;
        if c.modality != modality {
            return Err(bad_input(format!(
                "{}: line {} is for modality `{}`, not `{modality}`",
                path.display(),
                l.line,
                c.modality
            )));
        }
        let Some(m) = meshes.iter().position(|m| m.sha256 == c.sha256) else {
            other += 1;
            continue;
        };
        let n = meshes[m].mesh.positions.len() as u32;
        if c.a >= n || c.b >= n {
            return Err(bad_input(format!(
                "{}: line {}: vertex out of range for {} ({n} vertices)",
                path.display(),
                l.line,
                meshes[m].path
            )));
        }
        if c.relation == rankings::Relation::More {
            out.push(KnownPair {
                mesh: m,
                more: c.a,
                less: c.b,
            });
        }
    }
    if other > 0 {
        ui.note(format!(
            "{}: {other} comparisons are on meshes not in this folder and were not used",
            path.display()
        ));
    }
    Ok(out)
}

fn ingest(a: IngestArgs, ui: &Ui) -> Result<()> {
    crate::fsutil::check_output_file(&a.out)?;
    if let Some(r) = &a.report {
        crate::fsutil::check_output_file(r)?;
    }
    let manifest_path = a.hits.join("manifest.json");
    crate::input::check_readable(&manifest_path)?;
    let manifest = hits::Manifest::from_json(&std::fs::read(&manifest_path)?)
        .map_err(|e| bad_input(format!("{}: {e}", manifest_path.display())))?;
    let mut files = Vec::new();
    for p in &a.results {
        crate::input::check_readable(p)?;
        let table = hits::csv::Table::parse(&std::fs::read(p)?)
            .map_err(|e| bad_input(format!("{}: {e}", p.display())))?;
        files.push(hits::ResultsFile {
            name: p.display().to_string(),
            table,
        });
    }
    let options = hits::IngestOptions {
        min_qualification_right: a.min_qualification,
        min_controls_right: a.min_controls,
        qualified_by_mturk: a.qualified_by_mturk,
    };
    let (kept, report) =
        hits::ingest(&manifest, &files, &options).map_err(|e| bad_input(e.to_string()))?;

    // The meshes must still be the ones the HITs showed.
    let out_dir = match a.out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !out_dir.is_dir() {
        return Err(bad_input(format!(
            "{}: the folder {} does not exist",
            a.out.display(),
            out_dir.display()
        )));
    }
    let mut paths = Vec::new();
    for m in &manifest.meshes {
        let p = a.hits.join(&m.path);
        let bytes = std::fs::read(&p).map_err(|e| {
            bad_input(format!(
                "{}: the mesh the HITs showed cannot be read ({e}); keep the meshes where they were when the HITs were made",
                p.display()
            ))
        })?;
        if rankings::sha256_hex(&bytes) != m.sha256 {
            return Err(bad_input(format!(
                "{}: the mesh changed since the HITs were made (its SHA-256 differs)",
                p.display()
            )));
        }
        paths.push(relative_to_dir(&out_dir, &p)?);
    }
    write_atomic(&a.out, |w| {
        for k in &kept {
            let c = rankings::Comparison {
                mesh: paths[k.mesh].clone(),
                sha256: manifest.meshes[k.mesh].sha256.clone(),
                modality: manifest.modality.clone(),
                a: k.a,
                b: k.b,
                relation: k.relation,
                worker: Some(k.worker.clone()),
                source: Some("hit".into()),
            };
            rankings::write_line(&mut &mut *w, &c)?;
        }
        Ok(())
    })?;
    if let Some(r) = &a.report {
        let json = serde_json::to_string_pretty(&report)?;
        write_atomic(r, |w| w.write_all(json.as_bytes()))?;
    }
    print!("{}", report.markdown());
    ui.note(format!(
        "wrote {} comparisons to {}",
        kept.len(),
        a.out.display()
    ));
    Ok(())
}
