//! Output files that are never left half-written: everything is written to a temporary name in
//! the destination folder and renamed into place only when complete.

use crate::errors::bad_input;
use anyhow::{Context, Result};
use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

fn temp_name(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tactile-tmp-{}", std::process::id()))
}

/// The nearest part of `path`'s folders that exists, when it is a file rather than a folder.
fn file_in_the_way(path: &Path) -> Option<PathBuf> {
    let existing = path
        .ancestors()
        .skip(1)
        .find(|a| a.as_os_str().is_empty() || a.exists())?;
    (!existing.as_os_str().is_empty() && !existing.is_dir()).then(|| existing.to_path_buf())
}

/// Refuses, before any work is done, an output folder that cannot be one: a file of that name,
/// or a file where one of its folders would be. (A missing folder is created when written.)
pub fn check_output_dir(dest: &Path) -> Result<()> {
    if dest.exists() && !dest.is_dir() {
        return Err(bad_input(format!(
            "{}: a file of that name exists, and the output is a folder: give a folder (it is created if missing)",
            dest.display()
        )));
    }
    if let Some(file) = file_in_the_way(dest) {
        return Err(bad_input(format!(
            "{}: cannot make this output folder, {} is a file, not a folder",
            dest.display(),
            file.display()
        )));
    }
    Ok(())
}

/// Refuses, before any work is done, an output file that cannot be written: a folder of that
/// name, or a file where one of its folders would be. (Missing folders are created when written.)
pub fn check_output_file(path: &Path) -> Result<()> {
    if path.is_dir() {
        return Err(bad_input(format!(
            "{}: a folder of that name exists; give the output a file name",
            path.display()
        )));
    }
    if let Some(file) = file_in_the_way(path) {
        return Err(bad_input(format!(
            "{}: cannot write there, {} is a file, not a folder",
            path.display(),
            file.display()
        )));
    }
    Ok(())
}

/// Writes `path` atomically: `write` fills a temporary file beside it, which is renamed over
/// `path` only if `write` succeeds. On failure nothing is left behind. Missing folders on the
/// way are created, as for output folders.
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    let tmp = temp_name(path);
    let result = (|| -> std::io::Result<()> {
        if let Some(parent) = path.parent()
            && !parent.as_os_str().is_empty()
        {
            fs::create_dir_all(parent)?;
        }
        let file = File::create(&tmp)?;
        let mut w = BufWriter::new(file);
        write(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result.with_context(|| format!("cannot write {}", path.display()))
}

/// An output folder filled through a hidden staging folder: files appear in the destination only
/// when [`OutputDir::commit`] runs, so a failure midway leaves the destination as it was.
pub struct OutputDir {
    dest: PathBuf,
    staging: PathBuf,
    files: Vec<PathBuf>,
    committed: bool,
}

impl OutputDir {
    pub fn create(dest: &Path) -> Result<OutputDir> {
        check_output_dir(dest)?;
        fs::create_dir_all(dest)
            .with_context(|| format!("cannot create output folder {}", dest.display()))?;
        let staging = dest.join(format!(".tactile-tmp-{}", std::process::id()));
        let _ = fs::remove_dir_all(&staging);
        fs::create_dir_all(&staging)
            .with_context(|| format!("cannot write in {}", dest.display()))?;
        Ok(OutputDir {
            dest: dest.to_path_buf(),
            staging,
            files: Vec::new(),
            committed: false,
        })
    }

    /// The path a file will have once committed.
    pub fn final_path(&self, name: &str) -> PathBuf {
        self.dest.join(name)
    }

    /// Writes one file into the staging folder (`name` may contain `/` for subfolders).
    pub fn write(
        &mut self,
        name: &str,
        write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
    ) -> Result<()> {
        let path = self.staging.join(name);
        if let Some(parent) = path.parent() {
            fs::create_dir_all(parent)?;
        }
        let file = File::create(&path)
            .with_context(|| format!("cannot write {}", self.final_path(name).display()))?;
        let mut w = BufWriter::new(file);
        write(&mut w)
            .with_context(|| format!("cannot write {}", self.final_path(name).display()))?;
        w.flush()?;
        self.files.push(PathBuf::from(name));
        Ok(())
    }

    /// Moves every staged file into the destination.
    pub fn commit(mut self) -> Result<Vec<PathBuf>> {
        let mut out = Vec::new();
        for name in &self.files {
            let to = self.dest.join(name);
            if let Some(parent) = to.parent() {
                fs::create_dir_all(parent)?;
            }
            fs::rename(self.staging.join(name), &to)
                .with_context(|| format!("cannot move {} into place", to.display()))?;
            out.push(to);
        }
        self.committed = true;
        let _ = fs::remove_dir_all(&self.staging);
        Ok(out)
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}
