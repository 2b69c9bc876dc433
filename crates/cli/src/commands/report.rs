//! `tactile report MESH --model grasp|press|touch|PATH | --saliency FILE [--materials FILE]
//! [--clusters K] -o report.html`
//!
//! The material-suggestion report: renders from several views, the saliency histogram, the
//! confidence map, the cluster table with a suggested material or paper stock per cluster, the
//! model's metadata and the settings, in one self-contained HTML file.

use crate::commands::render::LookArgs;
use crate::errors::bad_input;
use crate::fsutil::write_atomic;
use crate::input::load_mesh;
use crate::ui::Ui;
use anyhow::Result;
use render::FigureOptions;
use report::{MeshInfo, SaliencyInput, SuggestionOptions};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The mesh (OBJ, STL, PLY or OFF).
    pub mesh: PathBuf,
    #[command(flatten)]
    pub look: LookArgs,
    /// A material profile (TOML): `[[material]]` entries softest first (printing) or `[[stock]]`
    /// entries lightest first (papercraft), each with a name and optionally shore, color
    /// (#RRGGBB), density_g_cm3, gsm, thickness_mm.
    #[arg(long, value_name = "FILE")]
    pub materials: Option<PathBuf>,
    /// Number of clusters (default: the number of materials, or 4).
    #[arg(long, value_name = "K")]
    pub clusters: Option<usize>,
    /// Where to write the report (.html).
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,
}

pub fn run(args: Args, ui: &Ui) -> Result<()> {
    crate::fsutil::check_output_file(&args.output)?;
    args.look.check(SuggestionOptions::default().figure.size)?;
    if args.clusters == Some(0) {
        return Err(bad_input("--clusters 0: use at least 1"));
    }
    let materials = match &args.materials {
        None => None,
        Some(p) => {
            crate::input::check_readable(p)?;
            let text = std::fs::read_to_string(p)
                .map_err(|e| bad_input(format!("{}: cannot read as text: {e}", p.display())))?;
            let stem = p
                .file_stem()
                .map_or("materials".into(), |s| s.to_string_lossy().into_owned());
            Some(
                report::parse_materials(&text, &stem)
                    .map_err(|e| bad_input(format!("{}: {e}", p.display())))?,
            )
        }
    };
    let source = args.look.saliency.source()?;
    let input = load_mesh(&args.mesh, args.look.units.units, ui)?;
    let sal = source.compute(&input.mesh, &input.path, ui)?;
    let (values, confidence) = (sal.values, sal.confidence);
    let defaults = SuggestionOptions::default();
    let mut settings = vec![(
        "antialiasing".to_string(),
        match args.look.supersample {
            Some(s) => format!("{s} x {s} samples per pixel"),
            None => "auto (3 x 3 up to 600 px, else 2 x 2)".into(),
        },
    )];
    if let Some(m) = &args.materials {
        settings.push(("materials file".into(), m.display().to_string()));
    }
    let options = SuggestionOptions {
        clusters: args.clusters,
        colormap: args.look.colormap,
        figure: FigureOptions {
            views: if args.look.view.is_empty() {
                defaults.figure.views.clone()
            } else {
                args.look.view.clone()
            },
            size: args.look.size.unwrap_or(defaults.figure.size),
            frame: args.look.frame(&input),
            view: render::ViewOptions {
                supersample: args.look.supersample,
                ..render::ViewOptions::default()
            },
            ..defaults.figure.clone()
        },
        settings,
        ..defaults
    };
    let info = MeshInfo {
        name: args
            .mesh
            .file_name()
            .map_or("mesh".into(), |s| s.to_string_lossy().into_owned()),
        sha256: Some(input.sha256.clone()),
        units: Some(format!(
            "{}{}",
            input.units.name(),
            if input.units_guessed {
                " (guessed from the size)"
            } else {
                ""
            }
        )),
    };
    let saliency = SaliencyInput {
        values: &values,
        confidence: confidence.as_deref(),
        model: sal.info,
    };
    let bar = ui.progress();
    let doc = report::material_report(
        &input.mesh,
        &info,
        &saliency,
        materials.as_ref(),
        &options,
        &bar,
    )
    .map_err(|e| bad_input(format!("{}: {e}", args.look.origin(&args.mesh))))?;
    write_atomic(&args.output, |w| report::write_html(w, &doc))?;
    ui.note(format!(
        "wrote {} ({} sections{})",
        args.output.display(),
        doc.sections.len(),
        if confidence.is_none() {
            "; no confidence values in the saliency file"
        } else {
            ""
        }
    ));
    Ok(())
}
