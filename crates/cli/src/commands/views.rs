//! `tactile views MESH --model M -o DIR`: each view's depth image and the network's output at
//! every pixel, as PNG (paper figure 10: "the [0, 1] grayscale colors indicate least to most
//! salient").
//!
//! Per view `k`: `view_KK_depth.png` (8-bit grey, near = white, far = dark, background black)
//! and `view_KK_saliency.png` (8-bit grey, the network's output h(x) for the patch centred at
//! each pixel, mapped linearly from the smallest to the largest value over all views, background
//! black), plus `views.json` naming each view's direction.

use crate::fsutil::OutputDir;
use crate::input::{UnitsArg, load_mesh};
use crate::model_arg::load_model;
use crate::ui::Ui;
use anyhow::Result;
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The mesh (OBJ, STL, PLY or OFF).
    pub mesh: PathBuf,
    /// The model: grasp, press, touch (default profiles) or a .model.json file.
    #[arg(long, value_name = "MODEL")]
    pub model: String,
    /// The folder to write the images to (created if missing).
    #[arg(short, long, value_name = "DIR")]
    pub output: PathBuf,
    #[command(flatten)]
    pub up: crate::model_arg::UpArg,
    #[command(flatten)]
    pub units: UnitsArg,
}

pub fn run(args: Args, ui: &Ui) -> Result<()> {
    crate::fsutil::check_output_dir(&args.output)?;
    let (any_model, model_path) = load_model(&args.model)?;
    let model = any_model.deep(&model_path, "tactile views")?;
    let input = load_mesh(&args.mesh, args.units.units, ui)?;
    let bar = ui.progress();
    let images = saliency::infer::view_images(&input.mesh, model, args.up.up.0, &bar)
        .map_err(|e| anyhow::Error::new(e).context(args.mesh.display().to_string()))?;
    let finite = images
        .iter()
        .flat_map(|i| i.saliency.iter().copied())
        .filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f32::INFINITY, f32::NEG_INFINITY), |(l, h), v| {
        (l.min(v), h.max(v))
    });
    let span = if hi > lo { hi - lo } else { 1.0 };
    let mut out = OutputDir::create(&args.output)?;
    let mut index = Vec::new();
    for (k, img) in images.iter().enumerate() {
        let depth = depth_grey(&img.depth_mm);
        let sal: Vec<u8> = img
            .saliency
            .iter()
            .map(|&v| {
                if v.is_finite() {
                    (((v - lo) / span).clamp(0.0, 1.0) * 255.0).round() as u8
                } else {
                    0
                }
            })
            .collect();
        let dname = format!("view_{k:02}_depth.png");
        let sname = format!("view_{k:02}_saliency.png");
        out.write(&dname, |w| write_grey_png(w, img.width, img.height, &depth))?;
        out.write(&sname, |w| write_grey_png(w, img.width, img.height, &sal))?;
        let d = img.view.direction;
        index.push(serde_json::json!({
            "view": k,
            "direction": [d.x, d.y, d.z],
            "depth": dname,
            "saliency": sname,
        }));
    }
    let doc = serde_json::json!({
        "mesh": args.mesh.display().to_string(),
        "model": model_path.display().to_string(),
        "modality": model.modality,
        "saliency_range": [lo, hi],
        "views": index,
    });
    out.write("views.json", |w| {
        serde_json::to_writer_pretty(&mut *w, &doc).map_err(std::io::Error::other)?;
        w.write_all(b"\n")
    })?;
    out.commit()?;
    ui.note(format!(
        "wrote {} views ({} px) to {}",
        images.len(),
        images.first().map(|i| i.width).unwrap_or(0),
        args.output.display()
    ));
    Ok(())
}

/// Depth as grey: nearest covered pixel 255, farthest 40, background 0.
fn depth_grey(depth: &[f32]) -> Vec<u8> {
    let (lo, hi) = depth
        .iter()
        .filter(|d| d.is_finite())
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(l, h), &d| {
            (l.min(d), h.max(d))
        });
    let span = if hi > lo { hi - lo } else { 1.0 };
    depth
        .iter()
        .map(|&d| {
            if d.is_finite() {
                (255.0 - 215.0 * ((d - lo) / span).clamp(0.0, 1.0)).round() as u8
            } else {
                0
            }
        })
        .collect()
}

fn write_grey_png(w: &mut dyn Write, width: u32, height: u32, data: &[u8]) -> std::io::Result<()> {
    let mut e = png::Encoder::new(w, width, height);
    e.set_color(png::ColorType::Grayscale);
    e.set_depth(png::BitDepth::Eight);
    let mut wr = e.write_header().map_err(std::io::Error::other)?;
    wr.write_image_data(data).map_err(std::io::Error::other)?;
    wr.finish().map_err(std::io::Error::other)
}
