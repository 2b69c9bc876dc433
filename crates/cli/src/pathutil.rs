//! Paths written into output files (rankings lines, manifests): relative to the file's folder, so
//! a folder of meshes and labels can be moved as a whole.

use crate::errors::bad_input;
use anyhow::Result;
use std::path::{Component, Path, PathBuf};

/// `target` relative to the folder `dir` (both resolved through the file system first), with `/`
/// separators. Falls back to the absolute path when the two share no prefix.
pub fn relative_to_dir(dir: &Path, target: &Path) -> Result<String> {
    let dir = dir
        .canonicalize()
        .map_err(|e| bad_input(format!("{}: {e}", dir.display())))?;
    let target = target
        .canonicalize()
        .map_err(|e| bad_input(format!("{}: {e}", target.display())))?;
    Ok(relative(&dir, &target))
}

/// The relative path from folder `from` to `to`, both absolute and normalized.
pub fn relative(from: &Path, to: &Path) -> String {
    let a: Vec<Component> = from.components().collect();
    let b: Vec<Component> = to.components().collect();
    let common = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    if common == 0 {
        return to.to_string_lossy().replace('\\', "/");
    }
    let mut out = PathBuf::new();
    for _ in common..a.len() {
        out.push("..");
    }
    for c in &b[common..] {
        out.push(c.as_os_str());
    }
    out.to_string_lossy().replace('\\', "/")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_paths() {
        assert_eq!(
            relative(Path::new("/a/b"), Path::new("/a/b/c.obj")),
            "c.obj"
        );
        assert_eq!(
            relative(Path::new("/a/b"), Path::new("/a/m/c.obj")),
            "../m/c.obj"
        );
        assert_eq!(relative(Path::new("/"), Path::new("/x.obj")), "x.obj");
    }
}
