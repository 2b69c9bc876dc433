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

/// Loads and checks the model a `--model` value names.
pub fn load_model(arg: &str) -> Result<(Model, PathBuf)> {
    let path = resolve_model_path(arg)?;
    let bytes = std::fs::read(&path)
        .map_err(|e| bad_input(format!("{}: cannot read: {e}", path.display())))?;
    let model = Model::from_bytes(&bytes)
        .map_err(|e| anyhow::Error::new(e).context(path.display().to_string()))?;
    Ok((model, path))
}

/// Runs `model` on a loaded mesh, with a progress bar.
pub fn compute_saliency(
    input: &Input,
    model: &Model,
    options: &InferOptions,
    ui: &Ui,
) -> Result<VertexSaliency> {
    let bar = ui.progress();
    saliency::vertex_saliency(&input.mesh, model, options, &bar)
        .map_err(|e| anyhow::Error::new(e).context(input.path.display().to_string()))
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
            "saliency: {} model {}",
            model.modality,
            path.display()
        ));
        Ok(compute_saliency(input, &model, &InferOptions::default(), ui)?.values)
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
