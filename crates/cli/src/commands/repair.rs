//! `tactile repair IN OUT`

use crate::errors::bad_input;
use crate::fsutil::write_atomic;
use crate::input::{UnitsArg, load_mesh, output_format};
use crate::ui::Ui;
use anyhow::Result;
use mesh::check::{CheckOptions, check_mesh};
use mesh::repair::{RepairOptions, repair_mesh};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The mesh to repair.
    pub input: PathBuf,
    /// Where to write the repaired mesh (millimetres); its extension picks the format:
    /// .stl (binary), .ply, .obj or .off.
    pub output: PathBuf,
    /// Merge vertices closer than this, in millimetres.
    #[arg(long, default_value_t = 1e-3, value_name = "MM")]
    pub weld_tolerance: f32,
    #[command(flatten)]
    pub units: UnitsArg,
}

pub fn run(args: Args, ui: &Ui) -> Result<()> {
    let format = output_format(&args.output)?;
    crate::fsutil::check_output_file(&args.output)?;
    let tolerance = args.weld_tolerance;
    if !(tolerance >= 0.0 && tolerance.is_finite()) {
        return Err(bad_input(format!(
            "--weld-tolerance {tolerance}: give a distance in mm, 0 or more (default 0.001)"
        )));
    }
    let input = load_mesh(&args.input, args.units.units, ui)?;
    let options = RepairOptions {
        weld_tolerance_mm: tolerance,
        ..RepairOptions::default()
    };
    let (repaired, report) = repair_mesh(&input.mesh, &options);
    // Welding is for duplicate vertices: a tolerance near the edge lengths merges real ones.
    let faces = input.mesh.faces.len();
    if report.dropped_collapsed_faces * 100 > faces {
        let edge = mesh::weld::median_edge_length(&input.mesh).unwrap_or(0.0);
        // Debug form: the shortest that reads back, in exponent form when far from 1 (1e30).
        let what = format!(
            "welding within {tolerance:?} mm collapsed {} of the {faces} faces of {} (its median edge is {edge:.3} mm): the tolerance is for merging duplicate vertices, far below the edges; give a smaller --weld-tolerance",
            report.dropped_collapsed_faces,
            input.path.display(),
        );
        if repaired.faces.is_empty() {
            return Err(bad_input(format!(
                "{what} (nothing would be left to write)"
            )));
        }
        ui.note(what);
    }
    let after = check_mesh(&repaired, &CheckOptions::default());
    write_atomic(&args.output, |w| {
        meshio::write(w, format, &repaired, &Default::default())
    })?;
    ui.note(format!(
        "welded {} vertices; dropped {} collapsed, {} zero-area and {} duplicate faces; flipped {} zero-area faces away; reoriented {} faces; turned {} components outward",
        report.welded_vertices,
        report.dropped_collapsed_faces,
        report.dropped_zero_area_faces,
        report.dropped_duplicate_faces,
        report.flipped_zero_area_faces,
        report.reoriented_faces,
        report.inverted_components
    ));
    ui.note(format!(
        "result: {} vertices, {} faces, {} boundary edges, {} non-manifold edges, watertight: {}, volume {:.1} mm³",
        after.vertices,
        after.faces,
        after.boundary_edges,
        after.non_manifold_edges,
        if after.watertight { "yes" } else { "no" },
        after.volume_mm3
    ));
    ui.note(format!(
        "wrote {} ({}, millimetres)",
        args.output.display(),
        format.name()
    ));
    Ok(())
}
