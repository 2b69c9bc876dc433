//! Descriptor cost: every vertex of a real mesh when available (the RankSVM model scores whole
//! meshes), else of a generated sphere of similar size.

use glam::Vec3;
use mesh::Mesh;

fn main() {
    divan::main();
}

fn test_mesh() -> Mesh {
    let shared = std::env::var_os("TACTILE_SHARED_MESHES")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| {
            std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/meshes")
        });
    if let Ok(bytes) = std::fs::read(shared.join("homer.obj")) {
        let mut m = meshio::read_canonical(&bytes, Some("obj")).unwrap().mesh;
        m.scale(1000.0);
        return m;
    }
    // A 6,000-vertex latitude-longitude sphere.
    let (n, r) = (55usize, 50.0f32);
    let mut p = Vec::new();
    for i in 0..=n {
        for j in 0..2 * n {
            let (t, u) = (
                i as f32 / n as f32 * std::f32::consts::PI,
                j as f32 / (2 * n) as f32 * std::f32::consts::TAU,
            );
            p.push(Vec3::new(t.sin() * u.cos(), t.sin() * u.sin(), t.cos()) * r);
        }
    }
    let mut f = Vec::new();
    for i in 0..n {
        for j in 0..2 * n {
            let id = |a: usize, b: usize| (a * 2 * n + b % (2 * n)) as u32;
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    mesh::weld::weld(
        &Mesh {
            positions: p,
            faces: f,
            parts: None,
        },
        1e-4,
    )
    .0
}

#[divan::bench(sample_count = 3)]
fn all_vertices_of_a_6000_vertex_mesh(b: divan::Bencher) {
    let m = test_mesh();
    let all: Vec<u32> = (0..m.positions.len() as u32).collect();
    let o = descriptors::FeatureOptions::default();
    b.bench(|| descriptors::vertex_features(&m, &all, &o));
}
