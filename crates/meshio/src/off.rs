//! OFF (Object File Format): a counts line, vertices, then polygons (fan-triangulated).

use crate::error::coordinate;
use crate::{Format, ReadError};
use glam::Vec3;
use mesh::Mesh;
use std::io::{BufWriter, Write};

const F: Format = Format::Off;

/// Reads OFF, COFF and NOFF text (colours and normals after the coordinates are ignored).
pub fn read_off(bytes: &[u8]) -> Result<Mesh, ReadError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        ReadError::syntax(
            F,
            line,
            "bytes that are not text (binary OFF is not supported)",
        )
    })?;
    // Lines without comments, with their 1-based numbers.
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.split('#').next().unwrap_or("").trim()))
        .filter(|(_, l)| !l.is_empty());
    let (n0, first) = lines.next().ok_or(ReadError::Empty)?;
    let mut words: Vec<&str> = first.split_whitespace().collect();
    if !matches!(words[0], "OFF" | "COFF" | "NOFF" | "CNOFF") {
        return Err(ReadError::syntax(
            F,
            n0,
            format!("expected `OFF`, found `{}`", words[0]),
        ));
    }
    words.remove(0);
    let (n1, counts) = if words.is_empty() {
        let (n, l) = lines
            .next()
            .ok_or_else(|| ReadError::syntax(F, n0, "the file ends before the counts line"))?;
        (n, l.split_whitespace().collect::<Vec<_>>())
    } else {
        (n0, words)
    };
    let parse_count = |s: Option<&&str>, what: &str| -> Result<usize, ReadError> {
        s.and_then(|s| s.parse().ok()).ok_or_else(|| {
            ReadError::syntax(
                F,
                n1,
                format!("the counts line needs a whole number of {what}"),
            )
        })
    };
    let nv = parse_count(counts.first(), "vertices")?;
    let nf = parse_count(counts.get(1), "faces")?;
    let remaining = text.len();
    let mut positions = Vec::with_capacity(nv.min(remaining / 6));
    for k in 0..nv {
        let (n, l) = lines.next().ok_or_else(|| {
            ReadError::invalid(
                F,
                format!("the header promises {nv} vertices, but the file ends after {k}"),
            )
        })?;
        let mut c = [0f32; 3];
        let mut it = l.split_whitespace();
        for slot in &mut c {
            let tok = it
                .next()
                .ok_or_else(|| ReadError::syntax(F, n, "a vertex needs three coordinates"))?;
            *slot = coordinate(tok).map_err(|m| ReadError::syntax(F, n, m))?;
        }
        positions.push(Vec3::from_array(c));
    }
    let mut faces = Vec::with_capacity(nf.min(remaining / 6));
    for k in 0..nf {
        let (n, l) = lines.next().ok_or_else(|| {
            ReadError::invalid(
                F,
                format!("the header promises {nf} faces, but the file ends after {k}"),
            )
        })?;
        let nums: Vec<&str> = l.split_whitespace().collect();
        let count: usize = nums
            .first()
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| ReadError::syntax(F, n, "a face line starts with its corner count"))?;
        if count < 3 || nums.len() < 1 + count {
            return Err(ReadError::syntax(
                F,
                n,
                format!("a face of {count} corners needs {count} indices after the count"),
            ));
        }
        let mut idx = Vec::with_capacity(count);
        for tok in &nums[1..=count] {
            let i: usize = tok
                .parse()
                .map_err(|_| ReadError::syntax(F, n, format!("`{tok}` is not a vertex index")))?;
            if i >= nv {
                return Err(ReadError::syntax(
                    F,
                    n,
                    format!(
                        "vertex index {i} is out of range (0 to {})",
                        nv.saturating_sub(1)
                    ),
                ));
            }
            idx.push(i as u32);
        }
        for j in 1..count - 1 {
            faces.push([idx[0], idx[j], idx[j + 1]]);
        }
    }
    Ok(Mesh {
        positions,
        faces,
        parts: None,
    })
}

/// Writes OFF text.
pub fn write_off(w: &mut impl Write, mesh: &Mesh) -> std::io::Result<()> {
    let mut w = BufWriter::new(w);
    writeln!(w, "OFF")?;
    writeln!(w, "{} {} 0", mesh.positions.len(), mesh.faces.len())?;
    for p in &mesh.positions {
        writeln!(w, "{} {} {}", p.x, p.y, p.z)?;
    }
    for f in &mesh.faces {
        writeln!(w, "3 {} {} {}", f[0], f[1], f[2])?;
    }
    w.flush()
}
