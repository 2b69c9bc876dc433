//! Issue 5 benchmark: a 100,000-triangle, 100 mm mesh at 0.5 mm voxels, 4 clusters, end to end
//! (clusters, voxels, labels, parts, the 3MF and the STLs written to memory). Goal: under 10 s
//! and under 2 GB peak memory. The peak resident set size of the process (`VmHWM`) is printed
//! after the run.

use glam::Vec3;
use mesh::Mesh;
use printjob::*;
use progress::Silent;
use std::io::Cursor;

fn main() {
    divan::main();
    if let Ok(status) = std::fs::read_to_string("/proc/self/status")
        && let Some(line) = status.lines().find(|l| l.starts_with("VmHWM"))
    {
        eprintln!("peak memory of the benchmark process: {}", line.trim());
    }
}

/// The bumpy sphere scaled so its longest side is 100 mm.
fn input() -> Mesh {
    let mut m = testmeshes::bumpy_sphere(Vec3::ZERO, 50.0, 0.12, 100_000);
    let s = mesh::bounding_box(&m.positions).size().max_element();
    m.scale(100.0 / s);
    m
}

fn four_materials() -> MaterialSet {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../profiles/materials/tpu-petg-pla.toml");
    read_materials(std::fs::File::open(path).unwrap()).unwrap()
}

#[divan::bench(sample_count = 3, sample_size = 1)]
fn print_100k_triangles_100mm_at_half_mm_4_clusters(b: divan::Bencher) {
    let mesh = input();
    assert!((99_000..=101_000).contains(&mesh.faces.len()));
    let saliency = testmeshes::height_along_longest_axis(&mesh);
    let set = four_materials();
    let options = PrintOptions {
        clusters: Some(4),
        ..Default::default()
    };
    b.bench(|| {
        let job = plan_print(&mesh, &saliency, &set, &options, &Silent).unwrap();
        let flavour = threemf::Flavour::Prusa;
        let model = model_3mf(&job, &set, "bench", flavour);
        let package = threemf::write_3mf(Cursor::new(Vec::new()), &model, flavour).unwrap();
        let mut stl = Vec::new();
        for p in &job.parts {
            meshio::stl::write_stl(&mut stl, &p.mesh).unwrap();
        }
        (package.into_inner().len(), stl.len())
    });
}
