//! Where the shared real meshes are, for the corpus test tiers.
//!
//! They are research-only fixtures (ContactDB, YCB and common test models) read in place, never
//! copied into the repository: from `TACTILE_SHARED_MESHES` when set (`make test` sets it), else
//! `<repo>/../shared/meshes`. Tests print a note and pass when the folder is absent.

use std::path::{Path, PathBuf};

/// The shared mesh folder, if it exists.
pub fn shared_meshes_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("TACTILE_SHARED_MESHES")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/meshes"));
    dir.is_dir().then_some(dir)
}

/// The mesh files (OBJ, STL, PLY, OFF) in `dir`, sorted by path.
pub fn mesh_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|r| r.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    files.retain(|p| {
        matches!(
            p.extension().and_then(|e| e.to_str()),
            Some("obj" | "stl" | "ply" | "off")
        )
    });
    files.sort();
    files
}
