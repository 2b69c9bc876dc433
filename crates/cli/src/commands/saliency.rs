//! `tactile saliency MESH --model M [-o out.ply|out.csv|out.json]`: per-vertex tactile saliency
//! (paper sections 4.3 and 5) with a confidence per vertex.

use crate::colormap::jet;
use crate::errors::bad_input;
use crate::fsutil::write_atomic;
use crate::input::{Input, UnitsArg, load_mesh};
use crate::model_arg::{AnyModel, UpArg, compute_saliency, load_model, note_up};
use crate::ui::Ui;
use anyhow::Result;
use clap::ValueEnum;
use mesh::Attributes;
use saliency::blend::{BlendOptions, Crease};
use saliency::rank::Mapping;
use saliency::{InferOptions, VertexSaliency};
use std::io::Write;
use std::path::PathBuf;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MappingArg {
    /// Linear: least salient 0, most salient 1, gaps kept.
    Minmax,
    /// By rank: a uniform spread over [0, 1].
    Rank,
}

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The mesh (OBJ, STL, PLY or OFF).
    pub mesh: PathBuf,
    /// The model: grasp, press, touch (default profiles) or a .model.json file.
    #[arg(long, value_name = "MODEL")]
    pub model: String,
    /// Output: .csv (x,y,z,saliency,confidence in the input's units), .ply (millimetres, with
    /// saliency and confidence properties and jet colours) or .json. CSV on stdout without -o.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// One-ring blending passes (paper section 5) [default: the model's blending, else 2].
    #[arg(long, value_name = "N", conflicts_with = "blend_radius")]
    pub blend_iterations: Option<u32>,
    /// Weight of the neighbours' mean in each blending pass, in [0, 1] [default: the model's,
    /// else 0.5].
    #[arg(long, value_name = "W")]
    pub blend_weight: Option<f32>,
    /// Blend over this root-mean-square distance instead of a number of passes, as a share of
    /// the bounding-box diagonal (the passes follow from the mesh's mean edge length)
    /// [default: the model's blending].
    #[arg(long, value_name = "SHARE")]
    pub blend_radius: Option<f32>,
    /// Mix in a blend that stops at creases this many degrees sharp (0: plain blending only)
    /// [default: the model's blending].
    #[arg(long, value_name = "DEG")]
    pub blend_crease_deg: Option<f32>,
    /// That blend's share of the map, in [0, 1] [default: the model's, else 0.5].
    #[arg(long, value_name = "SHARE")]
    pub blend_crease_share: Option<f32>,
    /// How values are mapped to [0, 1] (both keep the order).
    #[arg(long, value_enum, default_value_t = MappingArg::Minmax)]
    pub mapping: MappingArg,
    #[command(flatten)]
    pub up: UpArg,
    #[command(flatten)]
    pub units: UnitsArg,
}

enum Kind {
    Csv,
    Ply,
    Json,
}

pub fn run(args: Args, ui: &Ui) -> Result<()> {
    if let Some(p) = &args.output {
        crate::fsutil::check_output_file(p)?;
    }
    let kind = match &args.output {
        None => Kind::Csv,
        Some(p) => match p
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .as_deref()
        {
            Some("csv") => Kind::Csv,
            Some("ply") => Kind::Ply,
            Some("json") => Kind::Json,
            _ => {
                return Err(bad_input(format!(
                    "{}: cannot tell the output format from the extension: use .csv, .ply or .json",
                    p.display()
                )));
            }
        },
    };
    if let Some(n) = args.blend_iterations
        && n > saliency::blend::MAX_PASSES
    {
        return Err(bad_input(format!(
            "--blend-iterations {n}: give at most {} (far fewer blur every part into its neighbours already)",
            saliency::blend::MAX_PASSES
        )));
    }
    if let Some(w) = args.blend_weight
        && !(0.0..=1.0).contains(&w)
    {
        return Err(bad_input(format!(
            "--blend-weight {w}: give a number in [0, 1]"
        )));
    }
    if let Some(r) = args.blend_radius
        && !(r >= 0.0 && r.is_finite())
    {
        return Err(bad_input(format!(
            "--blend-radius {r}: give a share of the bounding-box diagonal, 0 or more (0.08 is 8%)"
        )));
    }
    if let Some(d) = args.blend_crease_deg
        && !(0.0..=180.0).contains(&d)
    {
        return Err(bad_input(format!(
            "--blend-crease-deg {d}: give degrees in [0, 180] (0 turns the crease blend off)"
        )));
    }
    if let Some(c) = args.blend_crease_share
        && !(0.0..=1.0).contains(&c)
    {
        return Err(bad_input(format!(
            "--blend-crease-share {c}: give a number in [0, 1]"
        )));
    }
    let (model, model_path) = load_model(&args.model)?;
    let input = load_mesh(&args.mesh, args.units.units, ui)?;
    // Any blending flag replaces the model's blending; the others keep their defaults.
    let own = match &model {
        AnyModel::Deep(m) => m.blend,
        AnyModel::Linear(_) => None,
    }
    .unwrap_or_default();
    let crease = match (args.blend_crease_deg, args.blend_crease_share) {
        (Some(0.0), _) => None,
        (Some(angle_deg), share) => Some(Crease {
            angle_deg,
            share: share
                .or(own.crease.map(|c| c.share))
                .unwrap_or(Crease::PROFILE.share),
        }),
        (None, Some(share)) => match own.crease {
            Some(c) => Some(Crease { share, ..c }),
            None => {
                return Err(bad_input(format!(
                    "--blend-crease-share {share}: {} blends without a crease; give --blend-crease-deg too",
                    model_path.display()
                )));
            }
        },
        (None, None) => own.crease,
    };
    let blend = (args.blend_iterations.is_some()
        || args.blend_weight.is_some()
        || args.blend_radius.is_some()
        || args.blend_crease_deg.is_some()
        || args.blend_crease_share.is_some())
    .then(|| BlendOptions {
        iterations: args
            .blend_iterations
            .unwrap_or(BlendOptions::default().iterations),
        neighbour_weight: args.blend_weight.unwrap_or(own.neighbour_weight),
        radius: if args.blend_iterations.is_some() {
            None
        } else {
            args.blend_radius.or(own.radius)
        },
        crease,
    });
    let options = InferOptions {
        blend,
        mapping: match args.mapping {
            MappingArg::Minmax => Mapping::MinMax,
            MappingArg::Rank => Mapping::Rank,
        },
        up: args.up.up.0,
        ..InferOptions::default()
    };
    note_up(&input.mesh, &input.path, &model, args.up.up, ui);
    let s = compute_saliency(&input, &model, &options, ui)?;
    match (&args.output, kind) {
        (None, _) => {
            let stdout = std::io::stdout();
            let mut w = std::io::BufWriter::new(stdout.lock());
            write_csv(&mut w, &input, &s)?;
            w.flush()?;
        }
        (Some(p), Kind::Csv) => write_atomic(p, |w| write_csv(w, &input, &s))?,
        (Some(p), Kind::Ply) => {
            let mut attrs = Attributes::default();
            attrs.scalars.insert("saliency".into(), s.values.clone());
            attrs
                .scalars
                .insert("confidence".into(), s.confidence.clone());
            attrs.colors = Some(s.values.iter().map(|&v| jet(v)).collect());
            write_atomic(p, |mut w| {
                meshio::ply::write_ply(
                    &mut w,
                    &input.mesh,
                    &attrs,
                    meshio::ply::Encoding::BinaryLittleEndian,
                )
            })?
        }
        (Some(p), Kind::Json) => {
            let doc = serde_json::json!({
                "mesh": args.mesh.display().to_string(),
                "mesh_sha256": input.sha256,
                "vertices": input.mesh.positions.len(),
                "model": model_path.display().to_string(),
                "modality": model.modality(),
                "model_kind": model.kind(),
                "saliency": s.values,
                "confidence": s.confidence,
                "raw": s.raw,
                "visible_views": s.visible_views,
            });
            write_atomic(p, |w| {
                serde_json::to_writer(&mut *w, &doc).map_err(std::io::Error::other)?;
                w.write_all(b"\n")
            })?
        }
    }
    let n = s.values.len().max(1) as f64;
    let mean_conf = s.confidence.iter().map(|&c| c as f64).sum::<f64>() / n;
    match &model {
        AnyModel::Deep(m) => {
            let unseen = s.visible_views.iter().filter(|&&v| v == 0).count();
            ui.note(format!(
                "{} saliency for {} vertices with {} ({} views); mean confidence {:.2}; {} vertices visible in no view",
                m.modality,
                s.values.len(),
                model_path.display(),
                m.views.directions.count(),
                mean_conf,
                unseen
            ));
        }
        AnyModel::Linear(m) => ui.note(format!(
            "{} saliency for {} vertices with the RankSVM model {} ({} features)",
            m.modality,
            s.values.len(),
            model_path.display(),
            m.weights.len()
        )),
    }
    if let Some(p) = &args.output {
        ui.note(format!("wrote {}", p.display()));
    }
    Ok(())
}

/// `x,y,z,saliency,confidence` per vertex, coordinates in the input's units.
fn write_csv(w: &mut dyn Write, input: &Input, s: &VertexSaliency) -> std::io::Result<()> {
    let inv = 1.0 / input.units.to_mm() as f64;
    writeln!(w, "x,y,z,saliency,confidence")?;
    for (i, p) in input.mesh.positions.iter().enumerate() {
        writeln!(
            w,
            "{},{},{},{},{}",
            (p.x as f64 * inv) as f32,
            (p.y as f64 * inv) as f32,
            (p.z as f64 * inv) as f32,
            s.values[i],
            s.confidence[i]
        )?;
    }
    Ok(())
}
