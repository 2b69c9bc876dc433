//! The rankings file (paper section 3: the "original" sets I_orig and E_orig).
//!
//! JSON Lines, one comparison a line:
//!
//! ```json
//! {"mesh":"meshes/mug_0003.obj","sha256":"9f2c…","modality":"grasp","a":120,"b":4410,"relation":"more","worker":"w17","source":"hit"}
//! ```
//!
//! - `mesh`: the mesh file, relative to the rankings file (absolute paths are allowed);
//!   `sha256`: the SHA-256 of the mesh file's bytes, lower-case hex, so a changed mesh is caught.
//! - `a`, `b`: 0-based vertex indices into the mesh *as tactile loads it*: the file's vertices in
//!   file order with exact duplicate positions merged into their first occurrence (for OBJ, PLY and
//!   OFF files without duplicates that is the file's own vertex order; `tactile info` prints the
//!   count). `a` and `b` must differ.
//! - `relation`: `more` (a is more salient than b) or `same` (equal saliency).
//! - `modality`: grasp, press, touch or any name of the user's; one training run uses one.
//! - optional `worker` (who answered) and `source` (for example `hit`, `tool`, `simulated`).
//!
//! Blank lines and lines starting with `#` are ignored. Reading checks every line's shape and says
//! which line is wrong; [`resolve`] then checks every mesh and vertex against the actual files.

use serde::{Deserialize, Serialize};
use sha2::Digest;
use std::collections::HashMap;
use std::io::{BufRead, Write};

/// `more`: a is more salient than b. `same`: a and b are equally salient.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Relation {
    More,
    Same,
}

/// One line of a rankings file.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Comparison {
    pub mesh: String,
    pub sha256: String,
    pub modality: String,
    pub a: u32,
    pub b: u32,
    pub relation: Relation,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub worker: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
}

/// A comparison with the line it came from (1-based).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Line {
    pub line: usize,
    pub comparison: Comparison,
}

/// Why a rankings file is not usable. Lines are 1-based.
#[derive(Debug, thiserror::Error)]
pub enum RankingsError {
    #[error("cannot read: {0}")]
    Io(#[from] std::io::Error),
    #[error("line {line}: {message}")]
    Line { line: usize, message: String },
    #[error("the file has no comparisons")]
    Empty,
    #[error("line {line}: mesh {mesh}: {message}")]
    Mesh {
        line: usize,
        mesh: String,
        message: String,
    },
    #[error(
        "line {line}: vertex {vertex} does not exist in {mesh}, which has {vertex_count} vertices (0 to {last})"
    )]
    Vertex {
        line: usize,
        mesh: String,
        vertex: u32,
        vertex_count: usize,
        last: usize,
    },
    #[error(
        "line {line}: modality `{found}`, but the file's first comparison is `{expected}`: train one modality at a time"
    )]
    Modality {
        line: usize,
        expected: String,
        found: String,
    },
}

/// What [`read`] skipped on the way.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ReadNotes {
    /// The last line was cut off (no newline and not valid JSON): written by a process that
    /// crashed mid-write. It is skipped, never merged.
    pub truncated_last_line: Option<usize>,
}

/// A JSON error inside one line of the file, placed by its column: serde_json's own "at line 1
/// column N" counts lines of the one line it was given, which next to the file's line number read
/// as a contradiction ("line 2: ... at line 1 column 158").
fn json_error_in_line(e: &serde_json::Error) -> String {
    let text = e.to_string();
    let message = match text.rfind(" at line ") {
        Some(i) => &text[..i],
        None => &text,
    };
    if e.column() > 0 {
        format!("{message} (column {})", e.column())
    } else {
        message.to_string()
    }
}

/// Parses one line.
pub fn parse_line(text: &str, line: usize) -> Result<Comparison, RankingsError> {
    let c: Comparison = serde_json::from_str(text).map_err(|e| RankingsError::Line {
        line,
        message: format!("not a comparison: {}", json_error_in_line(&e)),
    })?;
    if c.a == c.b {
        return Err(RankingsError::Line {
            line,
            message: format!(
                "a and b are both vertex {}: compare two different vertices",
                c.a
            ),
        });
    }
    if c.sha256.len() != 64
        || !c
            .sha256
            .bytes()
            .all(|b| b.is_ascii_hexdigit() && !b.is_ascii_uppercase())
    {
        return Err(RankingsError::Line {
            line,
            message: "sha256 must be 64 lower-case hex digits".into(),
        });
    }
    if c.modality.trim().is_empty() {
        return Err(RankingsError::Line {
            line,
            message: "the modality is empty".into(),
        });
    }
    if c.mesh.trim().is_empty() {
        return Err(RankingsError::Line {
            line,
            message: "the mesh path is empty".into(),
        });
    }
    Ok(c)
}

/// Reads every comparison. A last line without a newline that does not parse is reported in
/// [`ReadNotes`] and skipped; any other bad line is an error naming it.
pub fn read(reader: impl BufRead) -> Result<(Vec<Line>, ReadNotes), RankingsError> {
    let mut out = Vec::new();
    let mut notes = ReadNotes::default();
    let mut reader = reader;
    let mut buf = Vec::new();
    let mut line = 0;
    loop {
        buf.clear();
        let n = reader.read_until(b'\n', &mut buf)?;
        if n == 0 {
            break;
        }
        line += 1;
        let complete = buf.ends_with(b"\n");
        let text = match std::str::from_utf8(&buf) {
            Ok(t) => t.trim(),
            Err(_) if !complete => {
                notes.truncated_last_line = Some(line);
                break;
            }
            Err(_) => {
                return Err(RankingsError::Line {
                    line,
                    message: "not UTF-8 text".into(),
                });
            }
        };
        if text.is_empty() || text.starts_with('#') {
            continue;
        }
        match parse_line(text, line) {
            Ok(c) => out.push(Line {
                line,
                comparison: c,
            }),
            Err(_) if !complete && serde_json::from_str::<serde_json::Value>(text).is_err() => {
                notes.truncated_last_line = Some(line);
            }
            Err(e) => return Err(e),
        }
    }
    Ok((out, notes))
}

/// Writes one comparison as a line (with its newline).
pub fn write_line(w: &mut impl Write, c: &Comparison) -> std::io::Result<()> {
    let mut s = serde_json::to_string(c).map_err(std::io::Error::other)?;
    s.push('\n');
    w.write_all(s.as_bytes())
}

/// SHA-256 of some bytes, lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    let d = sha2::Sha256::digest(bytes);
    d.iter().map(|b| format!("{b:02x}")).collect()
}

/// What the caller found for a mesh path: its file's hash and its vertex count as loaded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MeshFacts {
    pub sha256: String,
    pub vertex_count: usize,
}

/// A validated comparison, with the mesh as an index into [`Resolved::meshes`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pair {
    pub mesh: u32,
    pub a: u32,
    pub b: u32,
    pub relation: Relation,
    pub line: u32,
}

/// Comparisons checked against their meshes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Resolved {
    pub modality: String,
    /// Mesh paths as written in the file, in first-seen order.
    pub meshes: Vec<String>,
    pub facts: Vec<MeshFacts>,
    pub pairs: Vec<Pair>,
}

/// Checks that every comparison has one modality, and that its mesh exists with the hash given and
/// has both vertices. `lookup` loads a mesh path (as written in the file) and returns its facts, or
/// an error message; it is called once per distinct path.
pub fn resolve(
    lines: &[Line],
    mut lookup: impl FnMut(&str) -> Result<MeshFacts, String>,
) -> Result<Resolved, RankingsError> {
    let first = lines.first().ok_or(RankingsError::Empty)?;
    let modality = first.comparison.modality.clone();
    let mut index: HashMap<String, u32> = HashMap::new();
    let mut meshes = Vec::new();
    let mut facts: Vec<MeshFacts> = Vec::new();
    let mut pairs = Vec::with_capacity(lines.len());
    for l in lines {
        let c = &l.comparison;
        if c.modality != modality {
            return Err(RankingsError::Modality {
                line: l.line,
                expected: modality,
                found: c.modality.clone(),
            });
        }
        let m = match index.get(&c.mesh) {
            Some(&m) => m,
            None => {
                let f = lookup(&c.mesh).map_err(|message| RankingsError::Mesh {
                    line: l.line,
                    mesh: c.mesh.clone(),
                    message,
                })?;
                meshes.push(c.mesh.clone());
                facts.push(f);
                index.insert(c.mesh.clone(), (meshes.len() - 1) as u32);
                (meshes.len() - 1) as u32
            }
        };
        let f = &facts[m as usize];
        if f.sha256 != c.sha256 {
            return Err(RankingsError::Mesh {
                line: l.line,
                mesh: c.mesh.clone(),
                message: format!(
                    "the file's SHA-256 is {} but the rankings say {}: the mesh changed since it was labelled",
                    f.sha256, c.sha256
                ),
            });
        }
        for v in [c.a, c.b] {
            if v as usize >= f.vertex_count {
                return Err(RankingsError::Vertex {
                    line: l.line,
                    mesh: c.mesh.clone(),
                    vertex: v,
                    vertex_count: f.vertex_count,
                    last: f.vertex_count.saturating_sub(1),
                });
            }
        }
        pairs.push(Pair {
            mesh: m,
            a: c.a,
            b: c.b,
            relation: c.relation,
            line: l.line as u32,
        });
    }
    Ok(Resolved {
        modality,
        meshes,
        facts,
        pairs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(a: u32, b: u32) -> String {
        format!(
            r#"{{"mesh":"m.obj","sha256":"{}","modality":"grasp","a":{a},"b":{b},"relation":"more"}}"#,
            sha256_hex(b"mesh")
        )
    }

    #[test]
    fn round_trip_and_resolve() {
        let text = format!("{}\n# comment\n\n{}\n", line(1, 2), line(3, 0));
        let (lines, notes) = read(text.as_bytes()).unwrap();
        assert_eq!(lines.len(), 2);
        assert_eq!(lines[1].line, 4);
        assert_eq!(notes, ReadNotes::default());
        let mut out = Vec::new();
        write_line(&mut out, &lines[0].comparison).unwrap();
        assert_eq!(String::from_utf8(out).unwrap().trim(), line(1, 2));
        let r = resolve(&lines, |_| {
            Ok(MeshFacts {
                sha256: sha256_hex(b"mesh"),
                vertex_count: 4,
            })
        })
        .unwrap();
        assert_eq!(r.pairs.len(), 2);
    }

    #[test]
    fn a_vertex_past_the_end_names_the_line() {
        let (lines, _) = read(format!("{}\n{}\n", line(1, 2), line(1, 9)).as_bytes()).unwrap();
        let e = resolve(&lines, |_| {
            Ok(MeshFacts {
                sha256: sha256_hex(b"mesh"),
                vertex_count: 4,
            })
        })
        .unwrap_err();
        assert!(
            matches!(
                e,
                RankingsError::Vertex {
                    line: 2,
                    vertex: 9,
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().contains("line 2"));
    }

    #[test]
    fn a_changed_mesh_is_caught() {
        let (lines, _) = read(format!("{}\n", line(1, 2)).as_bytes()).unwrap();
        let e = resolve(&lines, |_| {
            Ok(MeshFacts {
                sha256: sha256_hex(b"other"),
                vertex_count: 4,
            })
        })
        .unwrap_err();
        assert!(e.to_string().contains("changed"), "{e}");
    }

    #[test]
    fn a_cut_off_last_line_is_skipped_and_reported() {
        let full = line(1, 2);
        let text = format!("{full}\n{}", &full[..30]);
        let (lines, notes) = read(text.as_bytes()).unwrap();
        assert_eq!(lines.len(), 1);
        assert_eq!(notes.truncated_last_line, Some(2));
        // The same cut in the middle of the file is an error.
        let text = format!("{}\n{full}\n", &full[..30]);
        assert!(read(text.as_bytes()).is_err());
    }

    #[test]
    fn bad_lines_are_errors() {
        assert!(parse_line(&line(2, 2), 1).is_err());
        assert!(
            parse_line(
                r#"{"mesh":"m","sha256":"x","modality":"g","a":1,"b":2,"relation":"more"}"#,
                1
            )
            .is_err()
        );
        assert!(parse_line(&line(1, 2).replace("more", "less"), 1).is_err());
    }

    #[test]
    fn a_json_error_is_placed_by_column_not_by_serdes_line_one() {
        // It read "line 7: not a comparison: unknown variant `less`, ... at line 1 column 158".
        let text = line(1, 2).replace("more", "less");
        let message = parse_line(&text, 7).unwrap_err().to_string();
        assert!(!message.contains("at line 1"), "{message}");
        let column = text.find("less").unwrap() + "less".len() + 1;
        assert!(
            message.starts_with("line 7: not a comparison: unknown variant `less`")
                && message.ends_with(&format!("(column {column})")),
            "{message}"
        );
        // Cut off mid-line: no column to give beyond the end.
        let cut = parse_line(&text[..20], 3).unwrap_err().to_string();
        assert!(
            cut.starts_with("line 3: not a comparison: EOF while parsing"),
            "{cut}"
        );
        assert!(!cut.contains("at line 1"), "{cut}");
    }
}
