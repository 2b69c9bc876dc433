//! Wavefront OBJ, read with `tobj` (triangulated; objects and groups become part labels; a missing
//! .mtl is fine) and written with groups from part labels.
//!
//! Before tobj parses the text, one pass over the lines checks what tobj cannot report with a
//! location: bytes that are not UTF-8, vertex coordinates that are not finite numbers, and face
//! indices that are 0 or point past the vertices defined so far. Each error names its line.

use crate::{Format, ReadError};
use glam::Vec3;
use mesh::{Mesh, PartLabels};
use std::io::{BufWriter, Write};

const F: Format = Format::Obj;

/// True when the first lines look like OBJ statements.
pub(crate) fn looks_like_obj(head: &[u8]) -> bool {
    let text = String::from_utf8_lossy(head);
    text.lines().take(20).any(|l| {
        let w = l.split_whitespace().next().unwrap_or("");
        matches!(
            w,
            "v" | "vn" | "vt" | "f" | "o" | "g" | "mtllib" | "usemtl" | "s"
        )
    })
}

/// Checks UTF-8, coordinates and face indices line by line; see the module docs.
fn prescan(bytes: &[u8]) -> Result<&str, ReadError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let at = e.valid_up_to();
        let line = bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        ReadError::syntax(
            F,
            line,
            format!("byte {at} is not UTF-8 text (OBJ files are text; re-export as UTF-8)"),
        )
    })?;
    let mut vertices: i64 = 0;
    let mut faces = 0usize;
    for (i, line) in text.lines().enumerate() {
        let line_no = i + 1;
        let mut w = line.split_whitespace();
        match w.next() {
            Some("v") => {
                for k in 0..3 {
                    let tok = w.next().ok_or_else(|| {
                        ReadError::syntax(
                            F,
                            line_no,
                            format!("a vertex needs three coordinates, found {k}"),
                        )
                    })?;
                    let x: f64 = tok.parse().map_err(|_| {
                        ReadError::syntax(F, line_no, format!("`{tok}` is not a number"))
                    })?;
                    if !x.is_finite() || x.abs() > f32::MAX as f64 {
                        return Err(ReadError::syntax(
                            F,
                            line_no,
                            format!("coordinate `{tok}` is not a finite number"),
                        ));
                    }
                }
                vertices += 1;
            }
            Some("f") => {
                let mut corners = 0;
                for tok in w {
                    corners += 1;
                    let first = tok.split('/').next().unwrap_or("");
                    let idx: i64 = first.parse().map_err(|_| {
                        ReadError::syntax(
                            F,
                            line_no,
                            format!("face corner `{tok}` does not start with a vertex index"),
                        )
                    })?;
                    if idx == 0 {
                        return Err(ReadError::syntax(
                            F,
                            line_no,
                            "face index 0: OBJ indices start at 1",
                        ));
                    }
                    if idx > vertices {
                        return Err(ReadError::syntax(
                            F,
                            line_no,
                            format!(
                                "face index {idx} is out of range: only {vertices} vertices are defined before this line"
                            ),
                        ));
                    }
                    if idx < 0 && -idx > vertices {
                        return Err(ReadError::syntax(
                            F,
                            line_no,
                            format!(
                                "relative face index {idx} reaches before the first vertex: only {vertices} are defined before this line"
                            ),
                        ));
                    }
                }
                if corners < 3 {
                    return Err(ReadError::syntax(
                        F,
                        line_no,
                        format!("a face needs at least 3 corners, found {corners}"),
                    ));
                }
                faces += 1;
            }
            _ => {}
        }
    }
    if faces == 0 {
        return Err(ReadError::invalid(
            F,
            format!("no faces (`f` lines) among {vertices} vertices: nothing to mesh"),
        ));
    }
    Ok(text)
}

/// Reads OBJ text. Objects and groups (`o`, `g`) with the same name share a part label; vertices
/// come out split per group and at texture seams, in first-use order: weld them afterwards.
pub fn read_obj(bytes: &[u8]) -> Result<Mesh, ReadError> {
    let text = prescan(bytes)?;
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let mut cursor = std::io::Cursor::new(text.as_bytes());
    let (models, _materials) = tobj::load_obj_buf(&mut cursor, &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| ReadError::invalid(F, format!("{e}")))?;
    let named = models.len() > 1 || models.iter().any(|m| m.name != "unnamed_object");
    let mut out = Mesh::default();
    for model in &models {
        let m = &model.mesh;
        let positions: Vec<Vec3> = m
            .positions
            .chunks_exact(3)
            .map(|c| Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32))
            .collect();
        let faces: Vec<[u32; 3]> = m
            .indices
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect();
        let n = positions.len();
        let part = Mesh {
            positions,
            faces,
            parts: named.then(|| PartLabels {
                names: vec![if model.name == "unnamed_object" {
                    "default".into()
                } else {
                    model.name.clone()
                }],
                vertex_part: vec![0; n],
            }),
        };
        out.append(&part);
    }
    Ok(out)
}

/// Writes OBJ: `v` lines in vertex order with shortest round-trip decimals, then faces in order,
/// with a `g` line wherever the part (of a face's first vertex) changes.
pub fn write_obj(w: &mut impl Write, mesh: &Mesh) -> std::io::Result<()> {
    let mut w = BufWriter::new(w);
    writeln!(w, "# written by tactile; units: millimetres")?;
    writeln!(
        w,
        "# {} vertices, {} faces",
        mesh.positions.len(),
        mesh.faces.len()
    )?;
    for p in &mesh.positions {
        writeln!(w, "v {} {} {}", p.x, p.y, p.z)?;
    }
    let mut current = u32::MAX;
    for f in &mesh.faces {
        if let Some(parts) = &mesh.parts {
            let p = parts.vertex_part[f[0] as usize];
            if p != current {
                writeln!(w, "g {}", sanitize(&parts.names[p as usize]))?;
                current = p;
            }
        }
        writeln!(w, "f {} {} {}", f[0] + 1, f[1] + 1, f[2] + 1)?;
    }
    w.flush()
}

/// Group names cannot hold whitespace in OBJ.
fn sanitize(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| if c.is_whitespace() { '_' } else { c })
        .collect();
    if s.is_empty() { "default".into() } else { s }
}
