//! `tactile print MESH --saliency FILE --materials FILE [--clusters K] [--voxel MM] [--blend N]
//! [--slicer prusa|bambu] [--simplify MM] -o DIR`
//!
//! Paper section 7.2 as files a maker can print: a multi-material 3MF (one object, one part per
//! material, each on its own extruder), one binary STL per part and `report.json`, all written
//! into DIR only once everything succeeded. The pipeline itself is
//! [`printjob::plan_print`], which takes per-vertex saliency as `&[f32]`; this command reads it
//! from a file (`--saliency`), and the saliency model can feed the same function.

use crate::errors::bad_input;
use crate::fsutil::OutputDir;
use crate::input::{UnitsArg, load_mesh};
use crate::saliency_file::load_saliency;
use crate::ui::Ui;
use anyhow::{Result, anyhow};
use printjob::{PrintOptions, Report, model_3mf, plan_print, read_materials};
use std::path::{Path, PathBuf};
use threemf::Flavour;
use voxelize::{LabelOptions, VoxelOptions};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The mesh to print (OBJ, STL, PLY or OFF): a closed surface; overlapping shells and small
    /// holes are tolerated.
    pub mesh: PathBuf,
    /// Per-vertex saliency in the mesh's canonical vertex numbering: CSV with a `saliency`
    /// column, PLY with a `saliency` property, or JSON (as `tactile saliency` writes).
    #[arg(long, value_name = "FILE")]
    pub saliency: PathBuf,
    /// Material profile, materials listed from softest to hardest (see profiles/materials/).
    #[arg(long, value_name = "FILE")]
    pub materials: PathBuf,
    /// Number of saliency clusters, hence parts and materials (default: every material of the
    /// profile; at most that many).
    #[arg(long, value_name = "K")]
    pub clusters: Option<usize>,
    /// Voxel size in millimetres.
    #[arg(long = "voxel", value_name = "MM", default_value_t = 0.5)]
    pub voxel_mm: f32,
    /// Majority-filter passes blending each voxel's cluster with its neighbours.
    #[arg(long, value_name = "N", default_value_t = 2)]
    pub blend: usize,
    /// The slicer family the 3MF is laid out for: prusa (PrusaSlicer) or bambu (Bambu Studio,
    /// OrcaSlicer).
    #[arg(long, value_name = "SLICER", default_value = "prusa")]
    pub slicer: Flavour,
    /// Simplify each part so no surface moves more than this many millimetres (shared surfaces
    /// between parts are kept as they are). Default: no simplification.
    #[arg(long, value_name = "MM")]
    pub simplify: Option<f32>,
    /// The most voxels the grid may have (bounding box plus padding).
    #[arg(long, value_name = "N", default_value_t = 64_000_000)]
    pub max_voxels: u64,
    /// Output folder (created if missing); existing files of the same names are replaced.
    #[arg(short = 'o', long = "output", value_name = "DIR")]
    pub output: PathBuf,
    #[command(flatten)]
    pub units: UnitsArg,
}

pub fn run(args: Args, ui: &Ui) -> Result<()> {
    let set = load_materials(&args.materials)?;
    let input = load_mesh(&args.mesh, args.units.units, ui)?;
    let saliency = load_saliency(&args.saliency, input.mesh.positions.len())?;
    let options = PrintOptions {
        clusters: args.clusters,
        voxel: VoxelOptions {
            voxel_mm: args.voxel_mm,
            max_voxels: args.max_voxels,
            ..Default::default()
        },
        labels: LabelOptions {
            blend_iterations: args.blend,
        },
        parts: parts::PartsOptions {
            simplify_mm: args.simplify,
            ..Default::default()
        },
        ..Default::default()
    };
    let bar = ui.progress();
    let job = plan_print(&input.mesh, &saliency, &set, &options, &bar).map_err(|e| {
        if e.is_input() {
            bad_input(format!("{}: {e}", args.mesh.display()))
        } else {
            anyhow!(e)
        }
    })?;
    progress::Progress::finish(&bar);

    let stem = args
        .mesh
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "print".into());
    let three_mf = format!("{stem}.3mf");
    let model = model_3mf(&job, &set, &stem, args.slicer);
    let package =
        threemf::write_3mf(std::io::Cursor::new(Vec::new()), &model, args.slicer)?.into_inner();
    let report = Report::new(
        &job,
        &input.mesh,
        &args.mesh.display().to_string(),
        &input.sha256,
        &set,
        &options,
        args.slicer,
        &three_mf,
    );

    let mut out = OutputDir::create(&args.output)?;
    out.write(&three_mf, |w| w.write_all(&package))?;
    for (part, entry) in job.parts.iter().zip(&report.parts) {
        out.write(&entry.stl, |mut w| {
            meshio::stl::write_stl(&mut w, &part.mesh)
        })?;
    }
    out.write("report.json", |w| {
        serde_json::to_writer_pretty(&mut *w, &report)?;
        w.write_all(b"\n")
    })?;
    out.commit()?;

    for p in &report.parts {
        ui.note(format!(
            "extruder {}: {} ({}), {:.1} cm³, {:.1} g, mean saliency {:.3} -> {}",
            p.extruder,
            p.material,
            p.shore,
            p.volume_mm3 / 1000.0,
            p.mass_g,
            p.mean_saliency,
            p.stl
        ));
    }
    if !job.empty_clusters.is_empty() {
        ui.note(format!(
            "clusters {:?} ended with no voxels after blending (too small at {} mm): fewer parts than clusters",
            job.empty_clusters, args.voxel_mm
        ));
    }
    ui.note(format!(
        "wrote {} ({} flavour, {} parts), the part STLs and report.json",
        args.output.join(&three_mf).display(),
        args.slicer.name(),
        job.parts.len()
    ));
    Ok(())
}

fn load_materials(path: &Path) -> Result<printjob::MaterialSet> {
    crate::input::check_readable(path)?;
    let file = std::fs::File::open(path)
        .map_err(|e| bad_input(format!("{}: cannot read: {e}", path.display())))?;
    read_materials(file).map_err(|e| bad_input(format!("{}: {e}", path.display())))
}
