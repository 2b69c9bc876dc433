//! Reading a 1-million-triangle binary STL and welding it (issue: foundation benchmark).

use glam::Vec3;
use mesh::Mesh;

fn main() {
    divan::main();
}

/// A closed, finely tessellated sphere-like grid with `n` triangles, as binary STL bytes.
fn stl_bytes(target_faces: usize) -> Vec<u8> {
    let k = ((target_faces / 2) as f64).sqrt() as usize; // k x k quads -> 2k² triangles
    let mut positions = Vec::with_capacity((k + 1) * (k + 1));
    for i in 0..=k {
        for j in 0..=k {
            let (u, v) = (i as f32 / k as f32, j as f32 / k as f32);
            let (th, ph) = (u * std::f32::consts::PI, v * std::f32::consts::TAU);
            positions.push(Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()) * 50.0);
        }
    }
    let mut faces = Vec::with_capacity(2 * k * k);
    let id = |i: usize, j: usize| (i * (k + 1) + j) as u32;
    for i in 0..k {
        for j in 0..k {
            faces.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            faces.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    let m = Mesh {
        positions,
        faces,
        parts: None,
    };
    let mut out = Vec::new();
    meshio::stl::write_stl(&mut out, &m).unwrap();
    out
}

/// The whole load path of the CLI: read the file from disk, parse, weld exact duplicates, drop
/// unused vertices (meshio::read_canonical).
#[divan::bench(sample_count = 10)]
fn load_1m_triangle_stl_file_and_weld(b: divan::Bencher) {
    let bytes = stl_bytes(1_000_000);
    let dir = std::env::temp_dir().join(format!("tactile-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("million.stl");
    std::fs::write(&path, &bytes).unwrap();
    b.bench(|| {
        let bytes = std::fs::read(divan::black_box(&path)).unwrap();
        meshio::read_canonical(&bytes, Some("stl")).unwrap()
    });
    let _ = std::fs::remove_dir_all(&dir);
}

#[divan::bench(sample_count = 10)]
fn read_and_weld_1m_triangle_stl(b: divan::Bencher) {
    let bytes = stl_bytes(1_000_000);
    b.bench(|| {
        let loaded = meshio::read_bytes(divan::black_box(&bytes), Some("stl")).unwrap();
        let map = mesh::weld::weld_exact_map(&loaded.mesh.positions);
        map.apply(&loaded.mesh)
    });
}

#[divan::bench(sample_count = 10)]
fn read_1m_triangle_stl(b: divan::Bencher) {
    let bytes = stl_bytes(1_000_000);
    b.bench(|| meshio::read_bytes(divan::black_box(&bytes), Some("stl")).unwrap());
}
