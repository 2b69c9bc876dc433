//! STL, binary and ASCII (told apart by content: a binary file's size is 84 + 50 × its count).

use crate::error::coordinate;
use crate::{Format, ReadError};
use glam::Vec3;
use mesh::Mesh;
use mesh::normals::face_cross;
use std::io::Write;

const F: Format = Format::Stl;

fn count_of(bytes: &[u8]) -> Option<u32> {
    (bytes.len() >= 84).then(|| u32::from_le_bytes(bytes[80..84].try_into().unwrap()))
}

/// True when the length matches the triangle count in the header exactly.
pub(crate) fn looks_binary(bytes: &[u8]) -> bool {
    count_of(bytes).is_some_and(|n| 84 + 50 * n as u64 == bytes.len() as u64)
}

/// Explains why the bytes are not a binary STL (for the unknown-format error).
pub(crate) fn binary_mismatch(bytes: &[u8]) -> String {
    match count_of(bytes) {
        Some(n) => format!(
            "; read as binary STL, its header promises {n} triangles ({} bytes) but the file has {} bytes",
            84 + 50 * n as u64,
            bytes.len()
        ),
        None => format!(
            "; it is {} bytes long, too short even for a binary STL header (84 bytes)",
            bytes.len()
        ),
    }
}

/// Reads binary or ASCII STL as a triangle soup: three vertices per face, not welded.
pub fn read_stl(bytes: &[u8]) -> Result<Mesh, ReadError> {
    let text_start = bytes
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(bytes.len());
    if !looks_binary(bytes) && bytes[text_start..].starts_with(b"solid") {
        return read_ascii(bytes);
    }
    read_binary(bytes)
}

fn read_binary(bytes: &[u8]) -> Result<Mesh, ReadError> {
    let Some(n) = count_of(bytes) else {
        return Err(ReadError::binary(
            F,
            bytes.len(),
            format!(
                "the file ends after {} bytes, inside the 84-byte binary STL header",
                bytes.len()
            ),
        ));
    };
    let need = 84 + 50 * n as u64;
    let have = bytes.len() as u64;
    if have < need {
        let whole = (have - 84) / 50;
        return Err(ReadError::binary(
            F,
            bytes.len(),
            format!(
                "truncated: the header promises {n} triangles ({need} bytes) but the file ends after {have} bytes, inside triangle {}",
                whole + 1
            ),
        ));
    }
    if have > need {
        return Err(ReadError::binary(
            F,
            need as usize,
            format!(
                "the header promises {n} triangles ({need} bytes) but the file has {have} bytes: the count disagrees with the size"
            ),
        ));
    }
    let n = n as usize;
    let mut positions = Vec::with_capacity(3 * n);
    for rec in bytes[84..].chunks_exact(50) {
        for v in 0..3 {
            let o = 12 + 12 * v;
            let c =
                |i: usize| f32::from_le_bytes(rec[o + 4 * i..o + 4 * i + 4].try_into().unwrap());
            positions.push(Vec3::new(c(0), c(1), c(2)));
        }
    }
    if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
        let c = positions[i]
            .to_array()
            .iter()
            .position(|x| !x.is_finite())
            .unwrap_or(0);
        return Err(ReadError::binary(
            F,
            84 + 50 * (i / 3) + 12 + 12 * (i % 3) + 4 * c,
            format!(
                "triangle {} has a coordinate that is not a finite number: {:?}",
                i / 3 + 1,
                positions[i]
            ),
        ));
    }
    let faces = (0..n as u32)
        .map(|f| [3 * f, 3 * f + 1, 3 * f + 2])
        .collect();
    Ok(Mesh {
        positions,
        faces,
        parts: None,
    })
}

fn read_ascii(bytes: &[u8]) -> Result<Mesh, ReadError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        ReadError::syntax(F, line, "ASCII STL with bytes that are not UTF-8 text")
    })?;
    #[derive(PartialEq, Clone, Copy, Debug)]
    enum State {
        Outside,
        Solid,
        Facet,
        Loop(u8),
        LoopDone,
    }
    let mut state = State::Outside;
    let mut positions = Vec::new();
    let mut line_no = 0;
    for line in text.lines() {
        line_no += 1;
        let mut w = line.split_whitespace();
        let Some(word) = w.next() else { continue };
        let expect = |what: &str| {
            ReadError::syntax(
                F,
                line_no,
                format!("expected {what}, found `{}`", line.trim()),
            )
        };
        state = match (state, word) {
            (State::Outside, "solid") => State::Solid,
            (State::Solid, "facet") => State::Facet,
            (State::Solid, "endsolid") => State::Outside,
            (State::Facet, "outer") => State::Loop(0),
            (State::Loop(k), "vertex") if k < 3 => {
                let mut c = [0f32; 3];
                for slot in &mut c {
                    let tok = w.next().ok_or_else(|| {
                        ReadError::syntax(F, line_no, "a vertex needs three coordinates")
                    })?;
                    *slot = coordinate(tok).map_err(|m| ReadError::syntax(F, line_no, m))?;
                }
                positions.push(Vec3::from_array(c));
                if k == 2 {
                    State::Loop(3)
                } else {
                    State::Loop(k + 1)
                }
            }
            (State::Loop(3), "endloop") => State::LoopDone,
            (State::Loop(k), "endloop") => {
                return Err(ReadError::syntax(
                    F,
                    line_no,
                    format!("a facet loop with {k} vertices; STL facets have exactly 3"),
                ));
            }
            (State::Loop(3), _) => return Err(expect("`endloop` after the third vertex")),
            (State::Loop(_), _) => return Err(expect("`vertex x y z`")),
            (State::LoopDone, "endfacet") => State::Solid,
            (State::LoopDone, _) => return Err(expect("`endfacet`")),
            (State::Facet, _) => return Err(expect("`outer loop`")),
            (State::Solid, _) => return Err(expect("`facet normal` or `endsolid`")),
            (State::Outside, _) => return Err(expect("`solid`")),
        };
    }
    if !matches!(state, State::Outside | State::Solid) {
        return Err(ReadError::syntax(
            F,
            line_no,
            format!("the file ends inside a facet ({state:?})"),
        ));
    }
    let n = positions.len() as u32 / 3;
    let faces = (0..n).map(|f| [3 * f, 3 * f + 1, 3 * f + 2]).collect();
    Ok(Mesh {
        positions,
        faces,
        parts: None,
    })
}

/// Writes binary STL: an 80-byte header, the count, then per face its unit normal and corners.
pub fn write_stl(w: &mut impl Write, mesh: &Mesh) -> std::io::Result<()> {
    let mut header = [b' '; 80];
    let tag = b"binary STL written by tactile, units: millimetres";
    header[..tag.len()].copy_from_slice(tag);
    let mut out = Vec::with_capacity(84 + 50 * mesh.faces.len());
    out.extend_from_slice(&header);
    out.extend_from_slice(&(mesh.faces.len() as u32).to_le_bytes());
    for f in 0..mesh.faces.len() {
        let n = face_cross(mesh, f).normalize_or_zero().as_vec3();
        for v in std::iter::once(n).chain(mesh.triangle(f)) {
            for c in v.to_array() {
                out.extend_from_slice(&c.to_le_bytes());
            }
        }
        out.extend_from_slice(&[0, 0]);
    }
    w.write_all(&out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ascii_round_numbers() {
        let s = b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
        let m = read_stl(s).unwrap();
        assert_eq!(m.faces.len(), 1);
        assert_eq!(m.positions[1], Vec3::X);
    }

    #[test]
    fn binary_that_begins_with_solid_is_binary() {
        let m = Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            faces: vec![[0, 1, 2]],
            parts: None,
        };
        let mut b = Vec::new();
        write_stl(&mut b, &m).unwrap();
        b[..5].copy_from_slice(b"solid");
        assert_eq!(read_stl(&b).unwrap().positions, m.positions);
    }
}
