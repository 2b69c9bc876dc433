//! `--model grasp|press|touch|PATH` and computing saliency for a loaded mesh: shared by every
//! command that needs per-vertex saliency (saliency, views, print, papercraft, render, report),
//! and the model's metadata for reports.
//!
//! A name without a path separator or extension is a profile: `profiles/<name>.model.json`,
//! looked for in `$TACTILE_PROFILES` when set (and only there), else in `../../profiles` beside
//! the executable (a `target/release/tactile` build finds the repository's `profiles/`), else in
//! `./profiles`. Anything else is a model file path.

use crate::errors::bad_input;
use crate::input::Input;
use crate::saliency_file::{load_confidence, load_saliency};
use crate::ui::{Ui, counted};
use anyhow::Result;
use mesh::Mesh;
use report::ModelInfo;
use saliency::{InferOptions, Model, VertexSaliency};
use std::path::{Path, PathBuf};

/// The default profiles `make profiles` trains.
pub const DEFAULT_PROFILES: [&str; 3] = ["grasp", "press", "touch"];

/// Whether a `--model` value names a profile rather than a file.
pub fn is_profile_name(arg: &str) -> bool {
    !arg.is_empty()
        && !arg.contains(['/', '\\', '.'])
        && arg
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

/// The folders searched for profiles, in order.
pub fn profile_folders() -> Vec<PathBuf> {
    if let Some(dir) = std::env::var_os("TACTILE_PROFILES") {
        return vec![PathBuf::from(dir)];
    }
    let mut out = Vec::new();
    if let Ok(exe) = std::env::current_exe() {
        let exe = exe.canonicalize().unwrap_or(exe);
        if let Some(up) = exe.parent().and_then(Path::parent).and_then(Path::parent) {
            out.push(up.join("profiles"));
        }
    }
    out.push(PathBuf::from("profiles"));
    out
}

/// Resolves a `--model` value to a model file.
pub fn resolve_model_path(arg: &str) -> Result<PathBuf> {
    if !is_profile_name(arg) {
        let p = PathBuf::from(arg);
        crate::input::check_readable(&p)?;
        return Ok(p);
    }
    let file = format!("{arg}.model.json");
    let folders = profile_folders();
    for f in &folders {
        let p = f.join(&file);
        if p.is_file() {
            return Ok(p);
        }
    }
    let looked: Vec<String> = folders
        .iter()
        .map(|f| f.join(&file).display().to_string())
        .collect();
    let how = if DEFAULT_PROFILES.contains(&arg) {
        format!(
            "the default `{arg}` profile is not built: run `make profiles` in the tactile repository (it trains profiles/grasp, press and touch), or train one with `tactile train RANKINGS -o {arg}.model.json` and pass --model PATH"
        )
    } else {
        format!(
            "no profile named `{arg}` (the defaults are grasp, press and touch); pass a model file with --model PATH"
        )
    };
    Err(bad_input(format!(
        "{how}; looked for {} (set TACTILE_PROFILES to a folder of profiles to look elsewhere)",
        looked.join(", ")
    )))
}

/// A model file of either kind: the deep ranking (the method) or the linear RankSVM baseline
/// (`tactile eval` writes those). Told apart by the file's `format` field.
#[derive(Clone, Debug)]
pub enum AnyModel {
    Deep(Model),
    Linear(ranksvm::LinearModel),
}

impl AnyModel {
    pub fn modality(&self) -> &str {
        match self {
            AnyModel::Deep(m) => &m.modality,
            AnyModel::Linear(m) => &m.modality,
        }
    }

    /// `deep` or `ranksvm`.
    pub fn kind(&self) -> &'static str {
        match self {
            AnyModel::Deep(_) => "deep",
            AnyModel::Linear(_) => "ranksvm",
        }
    }

    /// The deep model, or an error saying the command needs one.
    pub fn deep(&self, path: &Path, what: &str) -> Result<&Model> {
        match self {
            AnyModel::Deep(m) => Ok(m),
            AnyModel::Linear(_) => Err(bad_input(format!(
                "{}: a RankSVM model has no network; {what} needs a deep-ranking model (tactile train)",
                path.display()
            ))),
        }
    }

    /// Parses a model file of either kind.
    pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<AnyModel> {
        let is_linear = serde_json::from_slice::<serde_json::Value>(bytes)
            .ok()
            .and_then(|v| {
                v.get("format")
                    .and_then(|f| f.as_str())
                    .map(|f| f == ranksvm::model::FORMAT)
            })
            .unwrap_or(false);
        let context = || path.display().to_string();
        Ok(if is_linear {
            let text = std::str::from_utf8(bytes).unwrap_or("");
            AnyModel::Linear(
                ranksvm::LinearModel::from_json(text)
                    .map_err(|e| anyhow::Error::new(e).context(context()))?,
            )
        } else {
            AnyModel::Deep(
                Model::from_bytes(bytes).map_err(|e| anyhow::Error::new(e).context(context()))?,
            )
        })
    }
}

/// A model file, loaded and checked, with what a report says about it.
#[derive(Clone, Debug)]
pub struct LoadedModel {
    pub model: AnyModel,
    pub path: PathBuf,
    /// SHA-256 of the file's bytes.
    pub sha256: String,
    /// When it was trained, if the file records it (a string field `trained` or `date`, at the
    /// top level or under `training`). Files `tactile train` writes record none, so the same
    /// inputs and seed write the same bytes; a profile can add one.
    pub date: Option<String>,
}

/// Loads and checks the model a `--model` value names.
pub fn load_model_file(arg: &str) -> Result<LoadedModel> {
    let path = resolve_model_path(arg)?;
    let bytes = std::fs::read(&path)
        .map_err(|e| bad_input(format!("{}: cannot read: {e}", path.display())))?;
    let model = AnyModel::from_bytes(&bytes, &path)?;
    Ok(LoadedModel {
        model,
        sha256: rankings::sha256_hex(&bytes),
        date: recorded_date(&bytes),
        path,
    })
}

/// Loads and checks the model a `--model` value names.
pub fn load_model(arg: &str) -> Result<(AnyModel, PathBuf)> {
    let m = load_model_file(arg)?;
    Ok((m.model, m.path))
}

impl LoadedModel {
    /// Report metadata of a RankSVM model.
    fn linear_info(&self, l: &ranksvm::LinearModel) -> ModelInfo {
        ModelInfo {
            modality: Some(l.modality.clone()),
            training_data: Some(l.training.to_string()),
            trained: Some(
                self.date
                    .clone()
                    .unwrap_or_else(|| "not recorded in the model file".into()),
            ),
            source: self.path.display().to_string(),
            extra: vec![
                (
                    "model kind".into(),
                    format!(
                        "linear RankSVM on {} shape descriptors (paper section 6.2), C {}",
                        l.weights.len(),
                        l.c
                    ),
                ),
                ("model file SHA-256".into(), self.sha256.clone()),
            ],
        }
    }
}

/// The training date a model file records, if any (see [`LoadedModel::date`]).
fn recorded_date(bytes: &[u8]) -> Option<String> {
    let v: serde_json::Value = serde_json::from_slice(bytes).ok()?;
    let pick = |o: &serde_json::Value| {
        ["trained", "date"]
            .iter()
            .find_map(|k| o.get(k).and_then(|d| d.as_str()).map(str::to_string))
    };
    pick(&v).or_else(|| v.get("training").and_then(pick))
}

impl LoadedModel {
    /// The model's metadata for reports: modality, training data, date, kind, settings.
    pub fn info(&self) -> ModelInfo {
        let m = match &self.model {
            AnyModel::Deep(m) => m,
            AnyModel::Linear(l) => return self.linear_info(l),
        };
        let net = &m.network;
        let sizes: Vec<String> = net.sizes.iter().map(|s| s.to_string()).collect();
        let mut extra = vec![
            (
                "model kind".to_string(),
                format!(
                    "{} {} ({} hidden layers, {} output), deep ranking (paper section 4)",
                    net.kind,
                    sizes.join("-"),
                    net.hidden_activation,
                    net.output_activation
                ),
            ),
            (
                "views".into(),
                format!(
                    "{} views, {} px depth images, {} scale; {} px patches sampled every {} px",
                    m.views.directions.count(),
                    m.views.image_px,
                    m.views.scale.name(),
                    m.patch.window_px,
                    m.patch.stride_px
                ),
            ),
            (
                "blending".into(),
                match m.blend {
                    Some(b) if b.radius.is_some() => format!(
                        "one-ring passes spreading each value over {}% of the bounding-box diagonal (weight {}){}",
                        (1000.0 * b.radius.unwrap_or(0.0)).round() / 10.0,
                        b.neighbour_weight,
                        match b.crease {
                            Some(c) if c.share > 0.0 => format!(
                                ", {}% of the map from the same passes stopped at creases of {} degrees",
                                (1000.0 * c.share).round() / 10.0,
                                c.angle_deg
                            ),
                            _ => String::new(),
                        }
                    ),
                    Some(b) => format!(
                        "{} one-ring passes (weight {})",
                        b.iterations, b.neighbour_weight
                    ),
                    None => "2 one-ring passes (weight 0.5; the model file names none)".into(),
                },
            ),
        ];
        let training_data = m.training.as_ref().map(|t| {
            extra.push((
                "training".into(),
                format!(
                    "{} passes, {} optimizer, learning rate {}, batch {}, C {}, margin {}, {} rotations, seed {}",
                    t.passes,
                    t.optimizer.name(),
                    t.learning_rate,
                    t.batch,
                    t.c,
                    t.margin,
                    t.rotations,
                    t.seed
                ),
            ));
            extra.push(("final loss".into(), format!("{:.4}", t.final_loss)));
            if let Some(e) = t.error_per_pass.last() {
                extra.push((
                    "final training pair error".into(),
                    format!("{:.1}%", 100.0 * e),
                ));
            }
            format!(
                "{} comparisons ({} more, {} same) on {}; rankings file SHA-256 {}",
                t.comparisons,
                t.inequalities,
                t.equalities,
                counted(t.meshes, "mesh"),
                t.rankings_sha256.as_deref().unwrap_or("not recorded")
            )
        });
        extra.push((
            "model file".into(),
            format!("format {} version {}", m.format, m.version),
        ));
        extra.push(("model file SHA-256".into(), self.sha256.clone()));
        ModelInfo {
            modality: Some(m.modality.clone()),
            training_data: Some(
                training_data.unwrap_or_else(|| "not recorded in the model file".into()),
            ),
            trained: Some(self.date.clone().unwrap_or_else(|| {
                "not recorded in the model file (tactile train stores nothing time-dependent)"
                    .into()
            })),
            source: self.path.display().to_string(),
            extra,
        }
    }
}

/// Runs `model` on a loaded mesh, with a progress bar.
pub fn compute_saliency(
    input: &Input,
    model: &AnyModel,
    options: &InferOptions,
    ui: &Ui,
) -> Result<VertexSaliency> {
    compute_saliency_on(&input.mesh, &input.path, model, options, ui)
}

/// Runs `model` on `mesh` (made from the file `source`, which error messages name), with a
/// progress bar. A linear model's raw scores go through the same one-ring blending and mapping
/// as the network's; its confidence is 1 everywhere (it has no per-view spread to measure).
pub fn compute_saliency_on(
    mesh: &Mesh,
    source: &Path,
    model: &AnyModel,
    options: &InferOptions,
    ui: &Ui,
) -> Result<VertexSaliency> {
    match model {
        AnyModel::Deep(m) => {
            let bar = ui.progress();
            saliency::vertex_saliency(mesh, m, options, &bar)
                .map_err(|e| anyhow::Error::new(e).context(source.display().to_string()))
        }
        AnyModel::Linear(m) => {
            let raw = m.score_mesh(mesh);
            let blended =
                saliency::blend::blend_one_ring(mesh, &raw, &options.blend.unwrap_or_default());
            let values = saliency::rank::map_to_unit(&blended, options.mapping);
            let n = raw.len();
            Ok(VertexSaliency {
                values,
                confidence: vec![1.0; n],
                raw,
                visible_views: vec![0; n],
            })
        }
    }
}

/// `--up`: which axis of the mesh is up when a model looks at it.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct UpArg {
    /// Which axis of the mesh is up for the model: +z, +y (or -z, -y, +x, -x), or auto (the one
    /// of +z and +y the mesh stands on: scanners put +Z up, many modelling tools +Y).
    #[arg(long, default_value = "auto", value_name = "AXIS", value_parser = parse_up)]
    pub up: UpChoice,
}

/// An explicit axis, or `auto`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct UpChoice(pub Option<saliency::pose::Up>);

fn parse_up(s: &str) -> Result<UpChoice, String> {
    if s.eq_ignore_ascii_case("auto") {
        Ok(UpChoice(None))
    } else {
        s.parse().map(|u| UpChoice(Some(u)))
    }
}

/// Tells the user which axis a deep model treats as up for `mesh` (and why).
pub fn note_up(mesh: &Mesh, source: &Path, model: &AnyModel, up: UpChoice, ui: &Ui) {
    if let AnyModel::Deep(m) = model {
        let (chosen, scores) = match up.0 {
            Some(u) => (u, Vec::new()),
            None => saliency::pose::choose_up(mesh, m.views.pose),
        };
        let why = match (up.0, m.views.pose) {
            (Some(_), _) => "from --up".to_string(),
            (None, saliency::pose::PoseMode::AsIs) => {
                "the model keeps the file's +z up".to_string()
            }
            (None, saliency::pose::PoseMode::AutoUp | saliency::pose::PoseMode::AutoUpFlat) => {
                let s: Vec<String> = scores
                    .iter()
                    .map(|(u, s)| format!("{} {:.2}", u.name(), s))
                    .collect();
                format!(
                    "it stands on that side: footprint {}; tactile saliency --up overrides",
                    s.join(", ")
                )
            }
        };
        ui.note(format!(
            "{}: up is {} for the model ({why})",
            source.display(),
            chosen.name()
        ));
    }
}

/// Where per-vertex saliency comes from: exactly one of a model (`--model`) and a file of
/// precomputed values (`--saliency`). Flatten this into a command's arguments.
#[derive(clap::Args, Debug, Clone)]
#[group(required = true, multiple = false)]
pub struct SaliencyArgs {
    /// The saliency model: grasp, press or touch (the default profiles, `make profiles`), another
    /// profile name, or a model file (.model.json).
    #[arg(long, value_name = "MODEL")]
    pub model: Option<String>,
    /// Precomputed per-vertex saliency instead of a model: CSV with a `saliency` column (and
    /// optionally `confidence`), PLY with those vertex properties, or JSON, as `tactile saliency`
    /// writes, one value per vertex in the canonical numbering.
    #[arg(long, value_name = "FILE")]
    pub saliency: Option<PathBuf>,
}

/// A resolved [`SaliencyArgs`]: a loaded model, or a values file.
#[derive(Clone, Debug)]
pub enum SaliencySource {
    Model(Box<LoadedModel>),
    File(PathBuf),
}

/// Per-vertex saliency of one mesh and where it came from.
#[derive(Clone, Debug)]
pub struct Saliency {
    /// In [0, 1] from a model; as given from a file.
    pub values: Vec<f32>,
    /// From the model, or the file's `confidence` column or property when it has one.
    pub confidence: Option<Vec<f32>>,
    pub info: ModelInfo,
}

impl SaliencyArgs {
    /// Resolves the arguments, loading and checking the model (so a bad model fails before any
    /// long work). Exactly one of `--model` and `--saliency` must be given (clap checks it; this
    /// says so too when the struct is built by hand).
    pub fn source(&self) -> Result<SaliencySource> {
        match (&self.model, &self.saliency) {
            (Some(m), None) => Ok(SaliencySource::Model(Box::new(load_model_file(m)?))),
            (None, Some(f)) => {
                crate::input::check_readable(f)?;
                Ok(SaliencySource::File(f.clone()))
            }
            _ => Err(bad_input(
                "give exactly one of --model grasp|press|touch|PATH (compute the saliency with a model) and --saliency FILE (precomputed values)",
            )),
        }
    }
}

impl SaliencySource {
    /// The modality, when a model says it.
    pub fn modality(&self) -> Option<&str> {
        match self {
            SaliencySource::Model(m) => Some(m.model.modality()),
            SaliencySource::File(_) => None,
        }
    }

    /// One line for a summary: "grasp model PATH" or "values read from FILE (...)".
    pub fn describe(info: &ModelInfo) -> String {
        match &info.modality {
            Some(m) => format!("{m} model {}", info.source),
            None => info.source.clone(),
        }
    }

    /// What a report says about the source.
    pub fn info(&self) -> ModelInfo {
        match self {
            SaliencySource::Model(m) => m.info(),
            SaliencySource::File(f) => ModelInfo {
                modality: None,
                training_data: None,
                trained: None,
                source: format!(
                    "values read from {} (no model: its metadata is not known)",
                    f.display()
                ),
                extra: Vec::new(),
            },
        }
    }

    /// The saliency of `mesh` (made from the file `mesh_file`): the model run on it with the
    /// default inference settings, or the values file read for its vertex count.
    pub fn compute(&self, mesh: &Mesh, mesh_file: &Path, ui: &Ui) -> Result<Saliency> {
        let n = mesh.positions.len();
        match self {
            SaliencySource::Model(m) => {
                ui.note(format!(
                    "saliency: {} {} model {} on {} vertices",
                    m.model.modality(),
                    m.model.kind(),
                    m.path.display(),
                    n
                ));
                note_up(mesh, mesh_file, &m.model, UpChoice::default(), ui);
                let s =
                    compute_saliency_on(mesh, mesh_file, &m.model, &InferOptions::default(), ui)?;
                Ok(Saliency {
                    values: s.values,
                    confidence: Some(s.confidence),
                    info: m.info(),
                })
            }
            SaliencySource::File(f) => Ok(Saliency {
                values: load_saliency(f, n)?,
                confidence: load_confidence(f, n)?,
                info: self.info(),
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_paths_are_told_apart() {
        assert!(is_profile_name("grasp"));
        assert!(is_profile_name("my-touch_2"));
        assert!(!is_profile_name("grasp.model.json"));
        assert!(!is_profile_name("models/grasp"));
        assert!(!is_profile_name(""));
    }
}
