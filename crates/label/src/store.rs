//! The labels file: a rankings JSONL file (see the `rankings` crate) that the tool appends to and
//! takes back from, durably.
//!
//! - **Append**: a label is one `write` of its whole line (newline included) to a file opened for
//!   appending, then `fsync` (`File::sync_data`). Only after that does the page hear "saved". If the
//!   write fails midway (a full disk), the file is cut back to where it was.
//! - **Undo**: the file is cut (`ftruncate`, then `fsync`) at the start of the last label's line.
//!   One truncation is atomic on the file systems tactile runs on, so after a crash the label is
//!   either there whole or gone; the rankings format is unchanged (no retraction records), and
//!   every reader sees exactly the labels that stand.
//! - **Resume**: opening an existing file reads it with [`rankings::read`]. A cut-off last line
//!   (an earlier crash during a write) is reported, copied to `<file>.cut-off` for inspection, and
//!   removed from the file, so the next label starts on a fresh line and never merges with it.
//!   Any other bad line stops the session with an error naming the line.
//! - **One writer**: the file is locked (`flock`) while a session has it open; a second session on
//!   the same file is refused.

use rankings::Comparison;
use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

/// Why the labels file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    #[error("{path}: {message}")]
    Io { path: PathBuf, message: String },
    #[error("{path}: {source}; fix or move the file, or label into another --out file")]
    Rankings {
        path: PathBuf,
        source: rankings::RankingsError,
    },
    #[error(
        "{path}: line {line} is for modality `{found}` but this session labels `{expected}`: keep one modality per file (use another --out)"
    )]
    Modality {
        path: PathBuf,
        line: usize,
        expected: String,
        found: String,
    },
    #[error("{path}: another labelling session has this file open; close it first")]
    Locked { path: PathBuf },
}

fn io_err(path: &Path, what: &str, e: std::io::Error) -> StoreError {
    StoreError::Io {
        path: path.to_path_buf(),
        message: format!("{what}: {e}"),
    }
}

/// One comparison line of the file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Entry {
    /// Byte offset of the line's first byte.
    pub offset: u64,
    /// 1-based line number.
    pub line: usize,
    pub comparison: Comparison,
}

/// A cut-off last line found (and removed) when the file was opened.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CutOff {
    pub line: usize,
    pub bytes: usize,
    /// Where the fragment was saved.
    pub saved_to: PathBuf,
}

/// What opening the file found.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct OpenReport {
    pub created: bool,
    pub existing_comparisons: usize,
    pub cut_off: Option<CutOff>,
}

/// The open labels file.
#[derive(Debug)]
pub struct Store {
    path: PathBuf,
    file: File,
    modality: String,
    entries: Vec<Entry>,
    /// The file's length in bytes.
    len: u64,
    /// Lines in the file (the next appended line gets `lines + 1`).
    lines: usize,
    /// Line numbers of non-blank lines that are not comparisons (comments), ascending.
    other_lines: Vec<usize>,
}

impl Store {
    /// Opens (or creates) the labels file for a session labelling `modality`.
    pub fn open(path: &Path, modality: &str) -> Result<(Store, OpenReport), StoreError> {
        let mut report = OpenReport::default();
        let existed = path.exists();
        let mut file = OpenOptions::new()
            .read(true)
            .append(true)
            .create(true)
            .open(path)
            .map_err(|e| io_err(path, "cannot open for appending", e))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(StoreError::Locked {
                    path: path.to_path_buf(),
                });
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(io_err(path, "cannot lock", e)),
        }
        if !existed {
            report.created = true;
            sync_parent(path)?;
        }
        let mut bytes = Vec::new();
        file.seek(SeekFrom::Start(0))
            .and_then(|_| file.read_to_end(&mut bytes))
            .map_err(|e| io_err(path, "cannot read", e))?;
        let (lines, notes) = rankings::read(&bytes[..]).map_err(|source| StoreError::Rankings {
            path: path.to_path_buf(),
            source,
        })?;
        let starts = line_starts(&bytes);
        let mut len = bytes.len() as u64;
        let mut line_count = starts.len();
        if let Some(cut_line) = notes.truncated_last_line {
            let at = starts[cut_line - 1];
            let fragment = &bytes[at as usize..];
            let saved_to = cut_off_path(path);
            save_fragment(&saved_to, cut_line, fragment)?;
            file.set_len(at)
                .and_then(|_| file.sync_all())
                .map_err(|e| io_err(path, "cannot remove the cut-off last line", e))?;
            report.cut_off = Some(CutOff {
                line: cut_line,
                bytes: fragment.len(),
                saved_to,
            });
            len = at;
            line_count = cut_line - 1;
        } else if !bytes.is_empty() && !bytes.ends_with(b"\n") {
            // A complete last line without its newline: end it so the next label starts fresh.
            file.write_all(b"\n")
                .and_then(|_| file.sync_data())
                .map_err(|e| io_err(path, "cannot write", e))?;
            bytes.push(b'\n');
            len += 1;
        }
        let mut entries = Vec::with_capacity(lines.len());
        for l in lines {
            if l.comparison.modality != modality {
                return Err(StoreError::Modality {
                    path: path.to_path_buf(),
                    line: l.line,
                    expected: modality.to_string(),
                    found: l.comparison.modality,
                });
            }
            entries.push(Entry {
                offset: starts[l.line - 1],
                line: l.line,
                comparison: l.comparison,
            });
        }
        let entry_lines: std::collections::HashSet<usize> =
            entries.iter().map(|e| e.line).collect();
        let other_lines = bytes[..len as usize]
            .split(|&b| b == b'\n')
            .enumerate()
            .map(|(i, l)| (i + 1, l))
            .filter(|(n, l)| !entry_lines.contains(n) && !l.iter().all(u8::is_ascii_whitespace))
            .map(|(n, _)| n)
            .collect();
        report.existing_comparisons = entries.len();
        Ok((
            Store {
                path: path.to_path_buf(),
                file,
                modality: modality.to_string(),
                entries,
                len,
                lines: line_count,
                other_lines,
            },
            report,
        ))
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn modality(&self) -> &str {
        &self.modality
    }

    /// Every comparison in the file, in file order.
    pub fn entries(&self) -> &[Entry] {
        &self.entries
    }

    /// Appends one comparison and returns only once it is on disk (written and fsynced).
    pub fn append(&mut self, c: &Comparison) -> Result<&Entry, StoreError> {
        let mut line = Vec::new();
        rankings::write_line(&mut line, c).map_err(|e| io_err(&self.path, "cannot encode", e))?;
        if let Err(e) = self
            .file
            .write_all(&line)
            .and_then(|_| self.file.sync_data())
        {
            // Take back whatever part of the line reached the file.
            let _ = self
                .file
                .set_len(self.len)
                .and_then(|_| self.file.sync_data());
            return Err(io_err(&self.path, "cannot save the label", e));
        }
        let entry = Entry {
            offset: self.len,
            line: self.lines + 1,
            comparison: c.clone(),
        };
        self.len += line.len() as u64;
        self.lines += 1;
        self.entries.push(entry);
        Ok(self.entries.last().expect("just pushed"))
    }

    /// The last comparison, if `allowed` accepts it and nothing but blank lines follows it.
    pub fn undoable(&self, allowed: impl Fn(&Comparison) -> bool) -> Result<&Entry, UndoRefused> {
        let last = self.entries.last().ok_or(UndoRefused::Nothing)?;
        if self.other_lines.last().is_some_and(|&o| o > last.line) {
            return Err(UndoRefused::OtherLinesFollow);
        }
        if !allowed(&last.comparison) {
            return Err(UndoRefused::NotThisSession(last.line));
        }
        Ok(last)
    }

    /// Removes the last comparison from the file (see the module docs) and returns it; returns
    /// only once the shorter file is on disk.
    pub fn undo(
        &mut self,
        allowed: impl Fn(&Comparison) -> bool,
    ) -> Result<Result<Entry, UndoRefused>, StoreError> {
        let offset = match self.undoable(allowed) {
            Ok(e) => e.offset,
            Err(r) => return Ok(Err(r)),
        };
        self.file
            .set_len(offset)
            .and_then(|_| self.file.sync_data())
            .map_err(|e| io_err(&self.path, "cannot undo the last label", e))?;
        let entry = self.entries.pop().expect("checked");
        self.len = offset;
        self.lines = entry.line - 1;
        Ok(Ok(entry))
    }
}

/// Why the last label cannot be undone.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum UndoRefused {
    #[error("there is no label to undo")]
    Nothing,
    #[error(
        "the last label in the file (line {0}) is for a mesh outside this session: it is left alone"
    )]
    NotThisSession(usize),
    #[error("other lines follow the last label in the file; edit it by hand")]
    OtherLinesFollow,
}

/// Byte offset of the start of every line (a final line without a newline included).
fn line_starts(bytes: &[u8]) -> Vec<u64> {
    let mut starts = Vec::new();
    let mut at = 0usize;
    while at < bytes.len() {
        starts.push(at as u64);
        match bytes[at..].iter().position(|&b| b == b'\n') {
            Some(p) => at += p + 1,
            None => break,
        }
    }
    starts
}

fn cut_off_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".cut-off");
    path.with_file_name(name)
}

/// Appends a cut-off fragment, with a header line saying where it came from, to `to`.
fn save_fragment(to: &Path, line: usize, fragment: &[u8]) -> Result<(), StoreError> {
    let mut f = OpenOptions::new()
        .create(true)
        .append(true)
        .open(to)
        .map_err(|e| io_err(to, "cannot save the cut-off line", e))?;
    let mut text = format!(
        "# cut-off line {line} ({} bytes), removed from the labels file\n",
        fragment.len()
    )
    .into_bytes();
    text.extend_from_slice(fragment);
    text.push(b'\n');
    f.write_all(&text)
        .and_then(|_| f.sync_all())
        .map_err(|e| io_err(to, "cannot save the cut-off line", e))?;
    sync_parent(to)
}

/// Makes a new directory entry durable.
fn sync_parent(path: &Path) -> Result<(), StoreError> {
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    File::open(parent)
        .and_then(|d| d.sync_all())
        .map_err(|e| io_err(parent, "cannot sync the folder", e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rankings::Relation;

    fn c(a: u32, b: u32) -> Comparison {
        Comparison {
            mesh: "m.obj".into(),
            sha256: rankings::sha256_hex(b"m"),
            modality: "grasp".into(),
            a,
            b,
            relation: Relation::More,
            worker: None,
            source: Some("tool".into()),
        }
    }

    fn read_back(path: &Path) -> Vec<(u32, u32)> {
        let bytes = std::fs::read(path).unwrap();
        let (lines, notes) = rankings::read(&bytes[..]).unwrap();
        assert_eq!(notes, rankings::ReadNotes::default());
        lines
            .iter()
            .map(|l| (l.comparison.a, l.comparison.b))
            .collect()
    }

    #[test]
    fn append_undo_and_resume() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("labels.jsonl");
        {
            let (mut s, r) = Store::open(&p, "grasp").unwrap();
            assert!(r.created);
            assert_eq!(s.append(&c(1, 2)).unwrap().line, 1);
            assert_eq!(s.append(&c(3, 4)).unwrap().line, 2);
            let undone = s.undo(|_| true).unwrap().unwrap();
            assert_eq!((undone.comparison.a, undone.line), (3, 2));
            assert_eq!(s.append(&c(5, 6)).unwrap().line, 2);
        }
        assert_eq!(read_back(&p), vec![(1, 2), (5, 6)]);
        let (mut s, r) = Store::open(&p, "grasp").unwrap();
        assert_eq!(r.existing_comparisons, 2);
        assert!(!r.created);
        s.undo(|_| true).unwrap().unwrap();
        s.undo(|_| true).unwrap().unwrap();
        assert_eq!(s.undo(|_| true).unwrap(), Err(UndoRefused::Nothing));
        assert_eq!(std::fs::metadata(&p).unwrap().len(), 0);
    }

    #[test]
    fn a_cut_off_last_line_is_reported_saved_and_removed() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("labels.jsonl");
        let mut good = Vec::new();
        rankings::write_line(&mut good, &c(1, 2)).unwrap();
        let mut bytes = good.clone();
        bytes.extend_from_slice(&good[..good.len() / 2]);
        std::fs::write(&p, &bytes).unwrap();
        let (mut s, r) = Store::open(&p, "grasp").unwrap();
        let cut = r.cut_off.unwrap();
        assert_eq!(cut.line, 2);
        assert_eq!(cut.bytes, good.len() / 2);
        assert_eq!(r.existing_comparisons, 1);
        let saved = std::fs::read_to_string(&cut.saved_to).unwrap();
        assert!(saved.contains(std::str::from_utf8(&good[..good.len() / 2]).unwrap()));
        assert_eq!(s.append(&c(7, 8)).unwrap().line, 2);
        drop(s);
        assert_eq!(read_back(&p), vec![(1, 2), (7, 8)]);
    }

    #[test]
    fn a_complete_last_line_without_newline_is_kept_and_ended() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("labels.jsonl");
        let mut good = Vec::new();
        rankings::write_line(&mut good, &c(1, 2)).unwrap();
        good.pop();
        std::fs::write(&p, &good).unwrap();
        let (mut s, r) = Store::open(&p, "grasp").unwrap();
        assert_eq!((r.existing_comparisons, r.cut_off), (1, None));
        s.append(&c(3, 4)).unwrap();
        drop(s);
        assert_eq!(read_back(&p), vec![(1, 2), (3, 4)]);
    }

    #[test]
    fn a_bad_middle_line_or_another_modality_refuses_to_open() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("labels.jsonl");
        let mut good = Vec::new();
        rankings::write_line(&mut good, &c(1, 2)).unwrap();
        let mut bytes = b"{not json}\n".to_vec();
        bytes.extend_from_slice(&good);
        std::fs::write(&p, &bytes).unwrap();
        let e = Store::open(&p, "grasp").unwrap_err();
        assert!(e.to_string().contains("line 1"), "{e}");
        std::fs::write(&p, &good).unwrap();
        let e = Store::open(&p, "press").unwrap_err();
        assert!(matches!(e, StoreError::Modality { line: 1, .. }), "{e}");
    }

    #[test]
    fn a_second_session_on_the_same_file_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("labels.jsonl");
        let (_s, _) = Store::open(&p, "grasp").unwrap();
        assert!(matches!(
            Store::open(&p, "grasp").unwrap_err(),
            StoreError::Locked { .. }
        ));
    }

    #[test]
    fn undo_leaves_other_sessions_labels_and_hand_edits_alone() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("labels.jsonl");
        let mut other = c(1, 2);
        other.mesh = "other.obj".into();
        let mut bytes = Vec::new();
        rankings::write_line(&mut bytes, &other).unwrap();
        std::fs::write(&p, &bytes).unwrap();
        let (mut s, _) = Store::open(&p, "grasp").unwrap();
        let mine = |c: &Comparison| c.mesh == "m.obj";
        assert_eq!(s.undo(mine).unwrap(), Err(UndoRefused::NotThisSession(1)));
        drop(s);
        bytes.extend_from_slice(b"# a note\n");
        std::fs::write(&p, &bytes).unwrap();
        let (mut s, _) = Store::open(&p, "grasp").unwrap();
        assert_eq!(
            s.undo(|_| true).unwrap(),
            Err(UndoRefused::OtherLinesFollow)
        );
        s.append(&c(4, 5)).unwrap();
        assert_eq!(s.undo(|_| true).unwrap().unwrap().line, 3);
    }
}
