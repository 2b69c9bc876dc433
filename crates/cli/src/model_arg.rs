//! `--model grasp|press|touch|PATH` and computing saliency for a loaded mesh: shared by every
//! command that needs per-vertex saliency (saliency, views, print, papercraft, render).
//!
//! A name without a path separator or extension is a profile: `profiles/<name>.model.json`,
//! looked for in `$TACTILE_PROFILES` when set (and only there), else in `../../profiles` beside
//! the executable (a `target/release/tactile` build finds the repository's `profiles/`), else in
//! `./profiles`. Anything else is a model file path.

#![allow(dead_code)] // parts are used by the fabrication and render commands

use crate::errors::bad_input;
use crate::input::Input;
use crate::saliency_file::load_saliency;
use crate::ui::Ui;
use anyhow::Result;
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
}

/// Loads and checks the model a `--model` value names.
pub fn load_model(arg: &str) -> Result<(AnyModel, PathBuf)> {
    let path = resolve_model_path(arg)?;
    let bytes = std::fs::read(&path)
        .map_err(|e| bad_input(format!("{}: cannot read: {e}", path.display())))?;
    let is_linear = serde_json::from_slice::<serde_json::Value>(&bytes)
        .ok()
        .and_then(|v| {
            v.get("format")
                .and_then(|f| f.as_str())
                .map(|f| f == ranksvm::model::FORMAT)
        })
        .unwrap_or(false);
    let model = if is_linear {
        let text = std::str::from_utf8(&bytes).unwrap_or("");
        AnyModel::Linear(
            ranksvm::LinearModel::from_json(text)
                .map_err(|e| anyhow::Error::new(e).context(path.display().to_string()))?,
        )
    } else {
        AnyModel::Deep(
            Model::from_bytes(&bytes)
                .map_err(|e| anyhow::Error::new(e).context(path.display().to_string()))?,
        )
    };
    Ok((model, path))
}

/// Runs `model` on a loaded mesh, with a progress bar. A linear model's raw scores go through
/// the same one-ring blending and mapping as the network's; its confidence is 1 everywhere (it
/// has no per-view spread to measure).
pub fn compute_saliency(
    input: &Input,
    model: &AnyModel,
    options: &InferOptions,
    ui: &Ui,
) -> Result<VertexSaliency> {
    match model {
        AnyModel::Deep(m) => {
            let bar = ui.progress();
            saliency::vertex_saliency(&input.mesh, m, options, &bar)
                .map_err(|e| anyhow::Error::new(e).context(input.path.display().to_string()))
        }
        AnyModel::Linear(m) => {
            let raw = m.score_mesh(&input.mesh);
            let blended = saliency::blend::blend_one_ring(&input.mesh, &raw, &options.blend);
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

/// Tells the user which axis a deep model will treat as up (and why) for `input`.
pub fn note_up(input: &Input, model: &AnyModel, up: UpChoice, ui: &Ui) {
    if let AnyModel::Deep(m) = model {
        let (chosen, scores) = match up.0 {
            Some(u) => (u, Vec::new()),
            None => saliency::pose::choose_up(&input.mesh, m.views.pose),
        };
        let why = match (up.0, m.views.pose) {
            (Some(_), _) => "from --up".to_string(),
            (None, saliency::pose::PoseMode::AsIs) => {
                "the model keeps the file's +z up".to_string()
            }
            (None, saliency::pose::PoseMode::AutoUp) => {
                let s: Vec<String> = scores
                    .iter()
                    .map(|(u, s)| format!("{} {:.2}", u.name(), s))
                    .collect();
                format!(
                    "it stands on that side (footprint {}); pass --up to override",
                    s.join(", ")
                )
            }
        };
        ui.note(format!(
            "{}: up is {} ({why})",
            input.path.display(),
            chosen.name()
        ));
    }
}

/// Where per-vertex saliency comes from: a model (default) or a precomputed file. Flatten this
/// into a command's arguments.
#[derive(clap::Args, Debug, Clone)]
pub struct SaliencyArgs {
    /// The saliency model: grasp, press or touch (the default profiles), a profile name, or a
    /// model file (.model.json).
    #[arg(long, value_name = "MODEL", conflicts_with = "saliency")]
    pub model: Option<String>,
    /// Precomputed per-vertex saliency (CSV, PLY or JSON as `tactile saliency` writes) instead of
    /// running a model.
    #[arg(long, value_name = "FILE")]
    pub saliency: Option<PathBuf>,
    #[command(flatten)]
    pub up: UpArg,
}

impl SaliencyArgs {
    /// Per-vertex saliency in [0, 1] for `input`: read from `--saliency`, or computed with
    /// `--model` (or `default_model` when neither is given).
    pub fn values(&self, input: &Input, default_model: &str, ui: &Ui) -> Result<Vec<f32>> {
        if let Some(file) = &self.saliency {
            return load_saliency(file, input.mesh.positions.len());
        }
        let arg = self.model.as_deref().unwrap_or(default_model);
        let (model, path) = load_model(arg)?;
        ui.note(format!(
            "saliency: {} {} model {}",
            model.modality(),
            model.kind(),
            path.display()
        ));
        note_up(input, &model, self.up.up, ui);
        let options = InferOptions {
            up: self.up.up.0,
            ..InferOptions::default()
        };
        Ok(compute_saliency(input, &model, &options, ui)?.values)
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
