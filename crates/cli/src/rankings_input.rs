//! Loading a rankings file and every mesh it names, at the edge: the file is read, every line
//! checked, every mesh loaded in the canonical numbering (millimetres) and checked against its
//! hash and the vertex indices, with the offending file and line named in errors.

use crate::errors::bad_input;
use crate::input::{Input, UnitsChoice, check_readable, load_mesh};
use crate::ui::{Ui, counted};
use anyhow::Result;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A checked rankings file with its meshes.
pub struct LoadedRankings {
    /// The file's path, for messages.
    pub name: String,
    pub sha256: String,
    /// The folder mesh paths are relative to.
    pub base: PathBuf,
    pub resolved: rankings::Resolved,
    /// `resolved.meshes[i]` loaded, in millimetres.
    pub meshes: Vec<mesh::Mesh>,
    pub load_seconds: f64,
}

/// Reads and checks `path` and loads its meshes (quietly; one note sums up guessed units).
pub fn load_rankings(path: &Path, units: UnitsChoice, ui: &Ui) -> Result<LoadedRankings> {
    check_readable(path)?;
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| bad_input(format!("{name}: cannot read: {e}")))?;
    let sha256 = rankings::sha256_hex(&bytes);
    let (lines, notes) =
        rankings::read(&bytes[..]).map_err(|e| anyhow::Error::new(e).context(name.clone()))?;
    if let Some(l) = notes.truncated_last_line {
        ui.note(format!(
            "{name}: line {l} is cut off (an interrupted write); skipped it"
        ));
    }
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let quiet = Ui::new(true);
    let mut inputs: Vec<Input> = Vec::new();
    let t0 = Instant::now();
    let resolved = rankings::resolve(&lines, |mesh| {
        let input = load_mesh(&base.join(mesh), units, &quiet).map_err(|e| format!("{e:#}"))?;
        let facts = rankings::MeshFacts {
            sha256: input.sha256.clone(),
            vertex_count: input.mesh.positions.len(),
        };
        inputs.push(input);
        Ok(facts)
    })
    .map_err(|e| anyhow::Error::new(e).context(name.clone()))?;
    let guessed: Vec<&Input> = inputs.iter().filter(|i| i.units_guessed).collect();
    if !guessed.is_empty() {
        let mut by_unit: std::collections::BTreeMap<&str, usize> = Default::default();
        for i in &guessed {
            *by_unit.entry(i.units.name()).or_default() += 1;
        }
        let list: Vec<String> = by_unit.iter().map(|(u, n)| format!("{n} in {u}")).collect();
        ui.note(format!(
            "units guessed from size for {}: {} (pass --units to set them)",
            counted(guessed.len(), "mesh"),
            list.join(", ")
        ));
    }
    let meshes: Vec<mesh::Mesh> = inputs.into_iter().map(|i| i.mesh).collect();
    ui.note(format!(
        "{name}: {} `{}` comparisons over {}",
        resolved.pairs.len(),
        resolved.modality,
        counted(meshes.len(), "mesh")
    ));
    Ok(LoadedRankings {
        name,
        sha256,
        base,
        resolved,
        meshes,
        load_seconds: t0.elapsed().as_secs_f64(),
    })
}
