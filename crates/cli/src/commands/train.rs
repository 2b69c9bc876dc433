//! `tactile train RANKINGS -o MODEL`: learns a saliency model from pairwise comparisons (paper
//! section 4), and writes the model with its loss curve (CSV and SVG, figure 8).

use crate::errors::bad_input;
use crate::fsutil::{OutputDir, write_atomic};
use crate::input::UnitsArg;
use crate::rankings_input::{LoadedRankings, load_rankings};
use crate::ui::Ui;
use anyhow::{Context, Result};
use clap::ValueEnum;
use saliency::blend::{BlendOptions, Crease};
use saliency::loss::LossOptions;
use saliency::patches::PatchOptions;
use saliency::train::{build_pool, first_pass_pairs, train};
use saliency::views::{Directions, ScaleMode, ViewOptions};
use saliency::{Comparison, Optimizer, TrainOptions, TrainingSource, pack_model};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum OptimizerArg {
    /// The paper's batch gradient descent (learning rate 1e-4 by default).
    Paper,
    /// Adam (learning rate 1e-3 by default).
    Adam,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PoseArg {
    /// +z or +y, whichever the mesh stands on (saliency::pose).
    AutoUp,
    /// As auto-up, with the ground slab a share of the bounding-box diagonal for both
    /// candidates, so thin objects with rounded backs (phones, watches) are found lying on
    /// their backs (saliency::pose).
    AutoUpFlat,
    /// The file's +z (the paper's upright meshes).
    AsIs,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ScreenUpArg {
    /// The side and corner views see the mesh upright (its up is screen up).
    Up,
    /// Screen up is the view frame's +y (+z for the views along y): the models trained before
    /// this setting, the side views along x seeing the mesh on its side.
    FrameY,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ScaleArg {
    /// Each mesh scaled to fit the depth images (the paper).
    Fit,
    /// A fixed number of millimetres per pixel (--mm-per-pixel): size matters.
    Physical,
}

/// The training settings, shared by `tactile train` and `tactile eval` (which trains a model
/// per fold with them).
#[derive(clap::Args, Debug, Clone)]
pub struct TrainSettings {
    /// Passes over all comparisons.
    #[arg(long, default_value_t = 100)]
    pub passes: u32,
    /// Learning rate [default: 1e-4 for paper, 1e-3 for adam].
    #[arg(long)]
    pub lr: Option<f32>,
    /// Let the learning rate fall along a half cosine to this fraction of --lr by the last pass
    /// (1 = constant, the paper).
    #[arg(long, default_value_t = 1.0, value_name = "F")]
    pub final_lr: f32,
    /// Patch pairs per batch (the paper uses 100 to 200).
    #[arg(long, default_value_t = 150)]
    pub batch: u32,
    /// C_param of the loss, the weight of the data terms against the regulariser.
    #[arg(long, default_value_t = 1000.0)]
    pub c: f32,
    /// Margin of the inequality loss max(0, margin - (yA - yB))^2.
    #[arg(long, default_value_t = 1.0)]
    pub margin: f32,
    #[arg(long, value_enum, default_value_t = OptimizerArg::Paper)]
    pub optimizer: OptimizerArg,
    /// Seed of every random choice (initial weights, view pairs, batch order, rotations).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Patch pairs drawn per comparison per pass (pairs of views of its two vertices).
    #[arg(long, default_value_t = 8)]
    pub view_pairs: u32,
    /// Randomly turned copies of the view set rendered per mesh, besides the standard one:
    /// teaches shape rather than pose, as real meshes come in any orientation (0 = the paper).
    #[arg(long, default_value_t = 2)]
    pub rotations: u32,
    /// The views: `cube14` (the 6 axis directions and the 8 cube corners) or a number of
    /// directions spread evenly over the sphere.
    #[arg(long, default_value = "cube14", value_name = "cube14|N")]
    pub views: String,
    /// Depth image scale.
    #[arg(long, value_enum, default_value_t = ScaleArg::Fit)]
    pub scale: ScaleArg,
    /// Millimetres per pixel for --scale physical (default 1; refused with --scale fit, which
    /// sizes every view to the mesh).
    #[arg(long, value_name = "MM")]
    pub mm_per_pixel: Option<f32>,
    /// Depth image size in pixels (the minimum size in physical scale).
    #[arg(long, default_value_t = 300, value_name = "PX")]
    pub image_px: u32,
    /// Patch window in pixels.
    #[arg(long, default_value_t = 75, value_name = "PX")]
    pub window_px: u32,
    /// Patch subsampling stride in pixels (the patch is window/stride samples on a side).
    #[arg(long, default_value_t = 5, value_name = "PX")]
    pub stride_px: u32,
    /// How each mesh's up is found before its views are rendered: auto-up (+z or +y, whichever
    /// it stands on) or as-is (the file's +z, the paper).
    #[arg(long, value_enum, default_value_t = PoseArg::AutoUp)]
    pub pose: PoseArg,
    /// Which way is screen up in the views (saliency::views): up (the mesh's up, so the side
    /// views see it upright; the profiles use it) or frame-y (the convention of earlier models).
    #[arg(long, value_enum, default_value_t = ScreenUpArg::FrameY)]
    pub screen_up: ScreenUpArg,
    /// A second, coarse context patch over a wider window, appended to the input (0 = none,
    /// the paper): its window in pixels.
    #[arg(long, default_value_t = 0, value_name = "PX")]
    pub context_window_px: u32,
    /// The context patch's subsampling stride in pixels.
    #[arg(long, default_value_t = 20, value_name = "PX")]
    pub context_stride_px: u32,
    /// A third patch between the main one and the context (0 = none): its window in pixels.
    #[arg(long, default_value_t = 0, value_name = "PX")]
    pub mid_window_px: u32,
    /// The mid patch's subsampling stride in pixels.
    #[arg(long, default_value_t = 10, value_name = "PX")]
    pub mid_stride_px: u32,
    /// Multiplies the main patch's relative depths before the clamp (1 = the paper's scale).
    #[arg(long, default_value_t = 1.0, value_name = "G")]
    pub depth_gain: f32,
    /// Three more inputs: where the patch centre lies in its view (across, down, depth).
    #[arg(long)]
    pub position_inputs: bool,
    /// Two more inputs: the patch centre's height along the mesh's up and its distance from the
    /// vertical axis, the same from every view (needs `--pose auto-up` or `auto-up-flat`).
    #[arg(long)]
    pub up_inputs: bool,
    /// Four more inputs: where the patch centre lies in the frame of the mesh's principal
    /// axes (along the widest, signed and unsigned, from it, and along the narrowest), the same
    /// from every view and in every pose.
    #[arg(long)]
    pub axis_inputs: bool,
    /// Hidden layer sizes, comma-separated (the input is the patch size, the output 1).
    #[arg(long, default_value = "100,100,50,20", value_name = "N,N,..")]
    pub hidden: String,
    /// The blending the model is to be used with, recorded in its file: one-ring passes that
    /// spread each value over this root-mean-square distance, a share of the bounding-box
    /// diagonal (paper section 5 blends "with the neighbors" and says no more). `tactile eval`
    /// then scores the blended map, over every vertex of each mesh [default: none, the paper's
    /// two one-ring passes, and eval scores the vertices alone].
    #[arg(long, value_name = "SHARE")]
    pub blend_radius: Option<f32>,
    /// With --blend-radius: mix in a blend that stops at creases, where neighbours' normals are
    /// this many degrees apart or more (no pull at all), so values do not run round the rim of a
    /// thin wall or over the edge of a base (not in the paper) [default: none].
    #[arg(long, value_name = "DEG", requires = "blend_radius")]
    pub blend_crease_deg: Option<f32>,
    /// With --blend-crease-deg: that blend's share of the map, in [0, 1]; the plain blend has
    /// the rest.
    #[arg(
        long,
        value_name = "SHARE",
        default_value_t = Crease::PROFILE.share,
        requires = "blend_crease_deg"
    )]
    pub blend_crease_share: f32,
}

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The rankings file (JSON Lines; mesh paths are relative to it).
    pub rankings: PathBuf,
    /// Where to write the model (conventionally NAME.model.json).
    #[arg(short, long, value_name = "MODEL")]
    pub output: PathBuf,
    #[command(flatten)]
    pub settings: TrainSettings,
    /// Where to write the loss per pass as CSV [default: next to the model, .loss.csv].
    #[arg(long, value_name = "FILE")]
    pub loss_csv: Option<PathBuf>,
    /// Where to write the loss curve as SVG [default: next to the model, .loss.svg].
    #[arg(long, value_name = "FILE")]
    pub loss_svg: Option<PathBuf>,
    /// Also write the patches and the first pass's patch pairs to DIR (for the PyTorch peer
    /// comparison under bench/).
    #[arg(long, value_name = "DIR")]
    pub export_pool: Option<PathBuf>,
    /// Write timings and counts of the run as JSON.
    #[arg(long, value_name = "FILE")]
    pub summary: Option<PathBuf>,
    /// Also render the saliency map N times over training, evenly spaced (paper figure 9), as
    /// MODEL minus .model.json plus .pass-NNN.png.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub snapshots: u32,
    /// The mesh the snapshots show [default: the rankings' first mesh].
    #[arg(long, value_name = "MESH")]
    pub snapshot_mesh: Option<PathBuf>,
    #[command(flatten)]
    pub units: UnitsArg,
}

/// `model.model.json` -> `model.loss.csv`; `x.json` -> `x.loss.csv`; else appends.
fn beside(model: &Path, suffix: &str) -> PathBuf {
    let name = model
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "model".into());
    let stem = name
        .strip_suffix(".model.json")
        .or_else(|| name.strip_suffix(".json"))
        .unwrap_or(&name);
    model.with_file_name(format!("{stem}{suffix}"))
}

impl TrainSettings {
    /// The library's options for these flags (checked).
    pub fn options(&self) -> Result<TrainOptions> {
        let a = self;
        let patch = PatchOptions {
            window_px: a.window_px,
            stride_px: a.stride_px,
            context_window_px: a.context_window_px,
            context_stride_px: if a.context_window_px > 0 {
                a.context_stride_px
            } else {
                0
            },
            mid_window_px: a.mid_window_px,
            mid_stride_px: if a.mid_window_px > 0 {
                a.mid_stride_px
            } else {
                0
            },
            depth_gain: a.depth_gain,
            position_inputs: a.position_inputs,
            up_inputs: a.up_inputs,
            axis_inputs: a.axis_inputs,
            ..PatchOptions::default()
        };
        let mut sizes = vec![patch.inputs()];
        for part in a.hidden.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let n: usize = part.parse().map_err(|_| {
            bad_input(format!(
                "--hidden: `{part}` is not a layer size (give positive integers separated by commas)"
            ))
        })?;
            sizes.push(n);
        }
        sizes.push(1);
        let optimizer = match a.optimizer {
            OptimizerArg::Paper => Optimizer::Paper,
            OptimizerArg::Adam => Optimizer::adam(),
        };
        let scale = match (a.scale, a.mm_per_pixel) {
            (ScaleArg::Fit, Some(mm)) => {
                return Err(bad_input(format!(
                    "--mm-per-pixel {mm} applies with --scale physical only: the default --scale fit sizes every view to the mesh; add --scale physical or drop --mm-per-pixel"
                )));
            }
            (ScaleArg::Fit, None) => ScaleMode::default(),
            (ScaleArg::Physical, mm) => ScaleMode::physical(mm.unwrap_or(1.0)),
        };
        let directions = if a.views.eq_ignore_ascii_case("cube14") {
            Directions::Cube14
        } else {
            let count: u32 = a.views.parse().map_err(|_| {
                bad_input(format!(
                    "--views `{}`: give cube14 or a number of evenly spread directions",
                    a.views
                ))
            })?;
            Directions::Spread { count }
        };
        let o = TrainOptions {
            sizes,
            views: ViewOptions {
                directions,
                image_px: a.image_px,
                scale,
                pose: match a.pose {
                    PoseArg::AutoUp => saliency::pose::PoseMode::AutoUp,
                    PoseArg::AutoUpFlat => saliency::pose::PoseMode::AutoUpFlat,
                    PoseArg::AsIs => saliency::pose::PoseMode::AsIs,
                },
                screen_up: match a.screen_up {
                    ScreenUpArg::Up => saliency::views::ScreenUp::Up,
                    ScreenUpArg::FrameY => saliency::views::ScreenUp::FrameY,
                },
                ..ViewOptions::default()
            },
            patch,
            loss: LossOptions {
                c: a.c,
                margin: a.margin,
            },
            optimizer,
            learning_rate: a.lr.unwrap_or(optimizer.default_learning_rate()),
            final_lr_fraction: a.final_lr,
            passes: a.passes,
            batch: a.batch,
            view_pairs: a.view_pairs,
            rotations: a.rotations,
            seed: a.seed,
            blend: a.blend_radius.map(|r| BlendOptions {
                radius: Some(r),
                crease: a.blend_crease_deg.map(|angle_deg| Crease {
                    angle_deg,
                    share: a.blend_crease_share,
                }),
                ..BlendOptions::default()
            }),
            ..TrainOptions::default()
        };
        o.validate().map_err(|e| bad_input(e.to_string()))?;
        Ok(o)
    }
}

pub fn run(args: Args, ui: &Ui) -> Result<()> {
    let mut options = args.settings.options()?;
    if let Some(every) = options.passes.checked_div(args.snapshots) {
        options.snapshot_every = every.max(1);
    }
    let loss_csv = args
        .loss_csv
        .clone()
        .unwrap_or_else(|| beside(&args.output, ".loss.csv"));
    let loss_svg = args
        .loss_svg
        .clone()
        .unwrap_or_else(|| beside(&args.output, ".loss.svg"));
    for file in [
        Some(&args.output),
        Some(&loss_csv),
        Some(&loss_svg),
        args.summary.as_ref(),
    ]
    .into_iter()
    .flatten()
    {
        crate::fsutil::check_output_file(file)?;
    }
    if let Some(dir) = &args.export_pool {
        crate::fsutil::check_output_dir(dir)?;
    }
    let loaded = load_rankings(&args.rankings, args.units.units, ui)?;
    let LoadedRankings {
        name,
        sha256: rankings_sha,
        base,
        resolved,
        meshes,
        load_seconds: load_s,
    } = loaded;
    let comparisons: Vec<Comparison> = resolved
        .pairs
        .iter()
        .map(|p| Comparison {
            mesh: p.mesh,
            a: p.a,
            b: p.b,
            relation: p.relation,
        })
        .collect();

    let bar = ui.progress();
    let t1 = Instant::now();
    let pool = build_pool(&meshes, &comparisons, &options, &bar).map_err(|e| match e {
        saliency::SaliencyError::InMesh { mesh, error } => {
            let path = base.join(&resolved.meshes[mesh as usize]);
            anyhow::Error::new(*error).context(path.display().to_string())
        }
        e => anyhow::Error::new(e).context(name.clone()),
    })?;
    let pool_s = t1.elapsed().as_secs_f64();
    if pool.occluded_vertices > 0 {
        ui.note(format!(
            "{} labelled vertices are visible in no view; they use their least-occluded views",
            pool.occluded_vertices
        ));
    }
    if let Some(dir) = &args.export_pool {
        export_pool(dir, &pool, &comparisons, &options)?;
        ui.note(format!("wrote the training set to {}", dir.display()));
    }
    let t2 = Instant::now();
    let trained = train(&pool, &comparisons, &options, &bar)
        .map_err(|e| anyhow::Error::new(e).context(name.clone()))?;
    let train_s = t2.elapsed().as_secs_f64();
    if !trained.snapshots.is_empty() {
        let mesh_path = args
            .snapshot_mesh
            .clone()
            .unwrap_or_else(|| base.join(&resolved.meshes[0]));
        write_snapshots(
            &args.output,
            &mesh_path,
            &meshes,
            &resolved,
            &base,
            &options,
            &trained,
            args.units.units,
            ui,
        )?;
    }
    let source = TrainingSource {
        modality: resolved.modality.clone(),
        rankings_sha256: Some(rankings_sha),
    };
    let model = pack_model(meshes.len(), &options, &source, &trained);
    write_atomic(&args.output, |w| model.write(w))?;
    write_atomic(&loss_csv, |w| {
        saliency::plot::write_loss_csv(w, &trained.loss_per_pass, &trained.error_per_pass)
    })?;
    let title = format!(
        "{} model: loss per pass ({} optimizer, {} patch pairs per pass)",
        resolved.modality,
        options.optimizer.name(),
        trained.patch_pairs_per_pass
    );
    write_atomic(&loss_svg, |w| {
        saliency::plot::write_loss_svg(w, &title, &trained.loss_per_pass)
    })?;
    let steps = trained.patch_pairs_per_pass as f64 * options.passes as f64;
    let last_loss = trained.loss_per_pass.last().copied().unwrap_or(f64::NAN);
    let last_err = trained.error_per_pass.last().copied().unwrap_or(f64::NAN);
    ui.note(format!(
        "{} patches rendered in {pool_s:.1} s; trained {} passes of {} patch pairs in {train_s:.1} s ({:.0} pairs/s); final loss {last_loss:.4}, training pair error {:.1}%",
        pool.len(),
        options.passes,
        trained.patch_pairs_per_pass,
        steps / train_s.max(1e-9),
        100.0 * last_err
    ));
    ui.note(format!(
        "wrote {}, {} and {}",
        args.output.display(),
        loss_csv.display(),
        loss_svg.display()
    ));
    if let Some(path) = &args.summary {
        let s = serde_json::json!({
            "comparisons": trained.comparisons_used,
            "meshes": meshes.len(),
            "patches": pool.len(),
            "patch_pairs_per_pass": trained.patch_pairs_per_pass,
            "passes": options.passes,
            "batch": options.batch,
            "optimizer": options.optimizer.name(),
            "learning_rate": options.learning_rate,
            "load_seconds": load_s,
            "pool_seconds": pool_s,
            "train_seconds": train_s,
            "final_loss": last_loss,
            "final_pair_error": last_err,
        });
        write_atomic(path, |w| {
            serde_json::to_writer_pretty(&mut *w, &s).map_err(std::io::Error::other)?;
            w.write_all(b"\n")
        })?;
    }
    Ok(())
}

/// Writes the patch pool and the first pass's pairs for peers: `patches.f32` (little-endian
/// f32, patches x inputs), `pairs.u32` (little-endian u32 triples: row of A, row of B, 1 for
/// `more` and 0 for `same`) and `meta.json`.
fn export_pool(
    dir: &Path,
    pool: &saliency::train::PatchPool,
    comparisons: &[Comparison],
    options: &TrainOptions,
) -> Result<()> {
    let pairs = first_pass_pairs(pool, comparisons, options);
    let mut out = OutputDir::create(dir)?;
    out.write("patches.f32", |w| {
        let mut buf = Vec::with_capacity(pool.patches.len() * 4);
        for x in &pool.patches {
            buf.extend_from_slice(&x.to_le_bytes());
        }
        w.write_all(&buf)
    })?;
    out.write("pairs.u32", |w| {
        let mut buf = Vec::with_capacity(pairs.len() * 12);
        for p in &pairs {
            buf.extend_from_slice(&p.a.to_le_bytes());
            buf.extend_from_slice(&p.b.to_le_bytes());
            let more = (p.relation == rankings::Relation::More) as u32;
            buf.extend_from_slice(&more.to_le_bytes());
        }
        w.write_all(&buf)
    })?;
    let meta = serde_json::json!({
        "inputs": pool.inputs,
        "patches": pool.len(),
        "pairs": pairs.len(),
        "sizes": options.sizes,
        "init_std": options.init_std,
        "c": options.loss.c,
        "margin": options.loss.margin,
        "batch": options.batch,
        "passes": options.passes,
        "optimizer": options.optimizer.name(),
        "learning_rate": options.learning_rate,
        "seed": options.seed,
    });
    out.write("meta.json", |w| {
        serde_json::to_writer_pretty(&mut *w, &meta).map_err(std::io::Error::other)?;
        w.write_all(b"\n")
    })?;
    out.commit().context("cannot write the training set")?;
    Ok(())
}

/// Renders the saliency map of `mesh_path` with each snapshot network (paper figure 9).
#[allow(clippy::too_many_arguments)]
fn write_snapshots(
    model_path: &Path,
    mesh_path: &Path,
    meshes: &[mesh::Mesh],
    resolved: &rankings::Resolved,
    base: &Path,
    options: &TrainOptions,
    trained: &saliency::Trained,
    units: crate::input::UnitsChoice,
    ui: &Ui,
) -> Result<()> {
    let quiet = Ui::new(true);
    // A mesh of the rankings is already loaded; another one is loaded now.
    let mesh = match resolved
        .meshes
        .iter()
        .position(|m| base.join(m) == mesh_path)
    {
        Some(i) => meshes[i].clone(),
        None => crate::input::load_mesh(mesh_path, units, &quiet)?.mesh,
    };
    let source = TrainingSource {
        modality: resolved.modality.clone(),
        rankings_sha256: None,
    };
    let mut written = Vec::new();
    for (pass, net) in &trained.snapshots {
        let snap = saliency::Trained {
            network: net.clone(),
            snapshots: Vec::new(),
            ..trained.clone()
        };
        let model = pack_model(meshes.len(), options, &source, &snap);
        let s = saliency::vertex_saliency(
            &mesh,
            &model,
            &saliency::InferOptions::default(),
            &progress::Silent,
        )
        .map_err(|e| anyhow::Error::new(e).context(mesh_path.display().to_string()))?;
        let style = render::StyleOptions {
            colormap: render::Colormap::Jet,
            value_label: format!("{} saliency", resolved.modality),
            ..render::StyleOptions::default()
        };
        let styled = render::style_surface(&mesh, &s.values, None, render::Style::Heat, &style)
            .map_err(|e| bad_input(format!("{}: {e}", mesh_path.display())))?;
        let figure = render::FigureOptions {
            size: 320,
            title: Some(format!("pass {pass} of {}", options.passes)),
            ..render::FigureOptions::default()
        };
        let geometry = render::Geometry::new(&mesh, figure.crease_deg);
        let img = render::render_figure(&geometry, &styled.surface, Some(&styled.legend), &figure);
        let path = beside(model_path, &format!(".pass-{pass:03}.png"));
        write_atomic(&path, |w| img.write_png(w))?;
        written.push(path);
    }
    ui.note(format!(
        "wrote {} snapshots of {} ({} ... {})",
        written.len(),
        mesh_path.display(),
        written
            .first()
            .map(|p| p.display().to_string())
            .unwrap_or_default(),
        written
            .last()
            .map(|p| p.display().to_string())
            .unwrap_or_default()
    ));
    Ok(())
}
