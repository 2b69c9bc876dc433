#![allow(dead_code)]

use std::path::PathBuf;

/// The repository root (two levels above this crate).
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

/// The shared real-mesh folder, if present (`TACTILE_SHARED_MESHES`, else `<repo>/../shared/meshes`).
pub fn shared_meshes() -> Option<PathBuf> {
    let p = std::env::var_os("TACTILE_SHARED_MESHES")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo().join("../shared/meshes"));
    p.join("README.md").exists().then_some(p)
}

pub fn load(path: &std::path::Path) -> meshio::Canonical {
    let bytes = std::fs::read(path).unwrap();
    let ext = path.extension().and_then(|e| e.to_str());
    meshio::read_canonical(&bytes, ext).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}
