//! `tactile info MESH [--json]`

use crate::input::{UnitsArg, check_size, load_mesh_any_size};
use crate::ui::Ui;
use anyhow::Result;
use mesh::check::{CheckOptions, check_mesh};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The mesh file (OBJ, STL, PLY or OFF; the format is read from the content).
    pub mesh: PathBuf,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub units: UnitsArg,
}

pub fn run(args: Args, ui: &Ui) -> Result<()> {
    // A mesh of any size is reported on; one the other commands would refuse is warned about.
    let input = load_mesh_any_size(&args.mesh, args.units.units, ui)?;
    if let Err(why) = check_size(&input) {
        ui.warn(format!("{why}; the other commands refuse it"));
    }
    let report = check_mesh(&input.mesh, &CheckOptions::default());
    if args.json {
        let out = serde_json::json!({
            "file": args.mesh.display().to_string(),
            "format": input.format.name(),
            "units": input.units.symbol(),
            "units_guessed": input.units_guessed,
            "stored_vertices": input.stored_vertices,
            "merged_duplicate_vertices": input.merged_duplicates,
            "dropped_unreferenced_vertices": input.dropped_unreferenced,
            "sha256": input.sha256,
            "report": report,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!("file                 {}", args.mesh.display());
        println!("format               {}", input.format.name());
        println!(
            "units                {}{}",
            input.units.name(),
            if input.units_guessed {
                " (guessed; --units to override)"
            } else {
                ""
            }
        );
        println!(
            "stored vertices      {} ({} merged: identical positions; {} dropped: used by no face)",
            input.stored_vertices, input.merged_duplicates, input.dropped_unreferenced
        );
        println!("{report}");
    }
    Ok(())
}
