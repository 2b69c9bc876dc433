//! Wavefront OBJ, read with `tobj` (triangulated; objects and groups become part labels; a missing
//! .mtl is fine) and written with groups from part labels.
//!
//! Before tobj parses the text, one pass over the lines checks what tobj cannot report with a
//! location: bytes that are not UTF-8, vertex coordinates that are not finite numbers, and face
//! indices that are 0 or point past the vertices defined so far. Each error names its line.
//!
//! The mesh keeps the file's vertex order (tobj renumbers vertices by first use within each
//! group): the pre-scan's `v` positions are the vertex list, and tobj's triangulated faces are
//! mapped back to them by exact position. Vertex `i` of the result is the file's `v` line `i + 1`,
//! except that exact duplicate positions share their first occurrence's index, as after welding.

use crate::error::coordinate;
use crate::{Format, ReadError};
use glam::Vec3;
use mesh::{Mesh, PartLabels};
use std::collections::HashMap;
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

/// Checks UTF-8, coordinates and face indices line by line; see the module docs. Returns the text
/// and the `v` positions in file order.
fn prescan(bytes: &[u8]) -> Result<(&str, Vec<Vec3>), ReadError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let at = e.valid_up_to();
        let line = bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        ReadError::syntax(
            F,
            line,
            format!("byte {at} is not UTF-8 text (OBJ files are text; re-export as UTF-8)"),
        )
    })?;
    let mut positions: Vec<Vec3> = Vec::new();
    let mut faces = 0usize;
    for (i, line) in text.lines().enumerate() {
        let line_no = i + 1;
        let mut w = line.split_whitespace();
        match w.next() {
            Some("v") => {
                let mut c = [0f32; 4];
                let mut k = 0;
                for tok in w.by_ref().take(4) {
                    c[k] = coordinate(tok).map_err(|m| ReadError::syntax(F, line_no, m))?;
                    k += 1;
                }
                if k < 3 {
                    return Err(ReadError::syntax(
                        F,
                        line_no,
                        format!("a vertex needs three coordinates, found {k}"),
                    ));
                }
                // `v x y z w` divides by w, as tobj does; `v x y z r g b` carries a colour.
                let mut p = Vec3::new(c[0], c[1], c[2]);
                if k == 4 && w.next().is_none() {
                    if c[3] == 0.0 {
                        return Err(ReadError::syntax(F, line_no, "a vertex with weight w = 0"));
                    }
                    p /= c[3];
                }
                positions.push(p);
            }
            Some("f") => {
                let vertices = positions.len() as i64;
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
            format!(
                "no faces (`f` lines) among {} vertices: nothing to mesh",
                positions.len()
            ),
        ));
    }
    Ok((text, positions))
}

#[inline]
fn key(p: Vec3) -> [u32; 3] {
    p.to_array().map(|c| if c == 0.0 { 0 } else { c.to_bits() })
}

/// Reads OBJ text in file vertex order (see the module docs). Objects and groups (`o`, `g`) with
/// the same name share a part label; a vertex takes the part of the first face that uses it.
pub fn read_obj(bytes: &[u8]) -> Result<Mesh, ReadError> {
    let (text, positions) = prescan(bytes)?;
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
    let mut first_index: HashMap<[u32; 3], u32> = HashMap::with_capacity(positions.len());
    for (i, &p) in positions.iter().enumerate() {
        first_index.entry(key(p)).or_insert(i as u32);
    }
    let named = models.len() > 1 || models.iter().any(|m| m.name != "unnamed_object");
    let mut names: Vec<String> = Vec::new();
    let mut vertex_part = vec![u32::MAX; positions.len()];
    let mut faces = Vec::new();
    for model in &models {
        let name = if model.name == "unnamed_object" {
            "default".to_string()
        } else {
            model.name.clone()
        };
        let part = match names.iter().position(|n| *n == name) {
            Some(p) => p as u32,
            None => {
                names.push(name);
                (names.len() - 1) as u32
            }
        };
        let m = &model.mesh;
        let map: Vec<u32> = m
            .positions
            .chunks_exact(3)
            .map(|c| {
                let p = Vec3::new(c[0], c[1], c[2]);
                first_index.get(&key(p)).copied().ok_or_else(|| {
                    ReadError::invalid(
                        F,
                        format!("tobj returned a vertex {p:?} that is on no `v` line"),
                    )
                })
            })
            .collect::<Result<_, _>>()?;
        for c in m.indices.chunks_exact(3) {
            let f = [map[c[0] as usize], map[c[1] as usize], map[c[2] as usize]];
            for &v in &f {
                if vertex_part[v as usize] == u32::MAX {
                    vertex_part[v as usize] = part;
                }
            }
            faces.push(f);
        }
    }
    for p in &mut vertex_part {
        if *p == u32::MAX {
            *p = 0;
        }
    }
    let parts = (named && !names.is_empty()).then_some(PartLabels { names, vertex_part });
    Ok(Mesh {
        positions,
        faces,
        parts,
    })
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
