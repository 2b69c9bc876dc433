//! Reading precomputed per-vertex saliency (`--saliency FILE`), for commands that can take values
//! instead of running a model.
//!
//! Accepted files, one value per vertex in the canonical numbering of the mesh they go with:
//! - CSV with a header row that names a `saliency` column (as `tactile saliency -o out.csv`
//!   writes: `x,y,z,saliency,confidence`);
//! - PLY with a `saliency` vertex property (as `tactile saliency -o out.ply` writes);
//! - JSON: an array of numbers, or an object with a `saliency` array.

#![allow(dead_code)] // used by the fabrication and render commands

use crate::errors::bad_input;
use anyhow::Result;
use std::path::Path;

/// Reads per-vertex saliency for a mesh with `vertex_count` vertices.
pub fn load_saliency(path: &Path, vertex_count: usize) -> Result<Vec<f32>> {
    crate::input::check_readable(path)?;
    let bytes = std::fs::read(path)
        .map_err(|e| bad_input(format!("{}: cannot read: {e}", path.display())))?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let name = path.display();
    let values = match ext.as_str() {
        "ply" => {
            let c = meshio::read_canonical(&bytes, Some("ply"))
                .map_err(|e| bad_input(format!("{name}: {e}")))?;
            c.attributes
                .scalars
                .get("saliency")
                .cloned()
                .ok_or_else(|| {
                    bad_input(format!("{name}: the PLY has no `saliency` vertex property"))
                })?
        }
        "json" => {
            let v: serde_json::Value = serde_json::from_slice(&bytes)
                .map_err(|e| bad_input(format!("{name}: not JSON: {e}")))?;
            let arr = match &v {
                serde_json::Value::Array(a) => a,
                serde_json::Value::Object(o) => o
                    .get("saliency")
                    .and_then(|s| s.as_array())
                    .ok_or_else(|| {
                        bad_input(format!(
                            "{name}: expected an array or an object with a `saliency` array"
                        ))
                    })?,
                _ => return Err(bad_input(format!("{name}: expected an array of numbers"))),
            };
            arr.iter()
                .enumerate()
                .map(|(i, x)| {
                    x.as_f64()
                        .map(|x| x as f32)
                        .ok_or_else(|| bad_input(format!("{name}: value {i} is not a number")))
                })
                .collect::<Result<Vec<f32>>>()?
        }
        _ => read_csv(&bytes, &name.to_string())?,
    };
    if values.len() != vertex_count {
        return Err(bad_input(format!(
            "{name}: {} saliency values, but the mesh has {vertex_count} vertices: give one value per vertex",
            values.len()
        )));
    }
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        return Err(bad_input(format!(
            "{name}: value {i} is not a finite number ({})",
            values[i]
        )));
    }
    Ok(values)
}

fn read_csv(bytes: &[u8], name: &str) -> Result<Vec<f32>> {
    let text = std::str::from_utf8(bytes)
        .map_err(|_| bad_input(format!("{name}: not a text (CSV) file")))?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines
        .next()
        .ok_or_else(|| bad_input(format!("{name}: the file is empty")))?;
    let col = header
        .split(',')
        .position(|h| h.trim().eq_ignore_ascii_case("saliency"))
        .ok_or_else(|| {
            bad_input(format!(
                "{name} line 1: the header names no `saliency` column"
            ))
        })?;
    lines
        .map(|(i, l)| {
            let cell = l.split(',').nth(col).map(str::trim).unwrap_or("");
            cell.parse::<f32>()
                .map_err(|_| bad_input(format!("{name} line {}: `{cell}` is not a number", i + 1)))
        })
        .collect()
}

/// Reads the optional per-vertex `confidence` that travels with saliency in the same file (a CSV
/// `confidence` column, a PLY `confidence` property, or a JSON object's `confidence` array);
/// `None` when the file has none.
pub fn load_confidence(path: &Path, vertex_count: usize) -> Result<Option<Vec<f32>>> {
    let bytes = std::fs::read(path)
        .map_err(|e| bad_input(format!("{}: cannot read: {e}", path.display())))?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let name = path.display().to_string();
    let values: Option<Vec<f32>> = match ext.as_str() {
        "ply" => meshio::read_canonical(&bytes, Some("ply"))
            .map_err(|e| bad_input(format!("{name}: {e}")))?
            .attributes
            .scalars
            .get("confidence")
            .cloned(),
        "json" => {
            let v: serde_json::Value = serde_json::from_slice(&bytes)
                .map_err(|e| bad_input(format!("{name}: not JSON: {e}")))?;
            match v.get("confidence").and_then(|c| c.as_array()) {
                None => None,
                Some(a) => Some(
                    a.iter()
                        .enumerate()
                        .map(|(i, x)| {
                            x.as_f64().map(|x| x as f32).ok_or_else(|| {
                                bad_input(format!("{name}: confidence {i} is not a number"))
                            })
                        })
                        .collect::<Result<Vec<f32>>>()?,
                ),
            }
        }
        _ => read_csv_column(&bytes, &name, "confidence")?,
    };
    let Some(values) = values else {
        return Ok(None);
    };
    if values.len() != vertex_count {
        return Err(bad_input(format!(
            "{name}: {} confidence values, but the mesh has {vertex_count} vertices: give one value per vertex",
            values.len()
        )));
    }
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        return Err(bad_input(format!(
            "{name}: confidence {i} is not a finite number ({})",
            values[i]
        )));
    }
    Ok(Some(values))
}

/// The values of a named CSV column, or `None` when the header does not name it.
fn read_csv_column(bytes: &[u8], name: &str, column: &str) -> Result<Option<Vec<f32>>> {
    let text = std::str::from_utf8(bytes)
        .map_err(|_| bad_input(format!("{name}: not a text (CSV) file")))?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else {
        return Ok(None);
    };
    let Some(col) = header
        .split(',')
        .position(|h| h.trim().eq_ignore_ascii_case(column))
    else {
        return Ok(None);
    };
    lines
        .map(|(i, l)| {
            let cell = l.split(',').nth(col).map(str::trim).unwrap_or("");
            cell.parse::<f32>()
                .map_err(|_| bad_input(format!("{name} line {}: `{cell}` is not a number", i + 1)))
        })
        .collect::<Result<Vec<f32>>>()
        .map(Some)
}
