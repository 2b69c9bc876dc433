use glam::Vec3;
use raster::{Camera, rasterize};

fn main() {
    divan::main();
}

/// A UV sphere with about `n` triangles.
fn sphere(n: usize) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let k = ((n / 2) as f64).sqrt() as usize;
    let mut p = Vec::new();
    for i in 0..=k {
        for j in 0..=k {
            let (t, u) = (
                i as f32 / k as f32 * std::f32::consts::PI,
                j as f32 / k as f32 * std::f32::consts::TAU,
            );
            p.push(Vec3::new(t.sin() * u.cos(), t.sin() * u.sin(), t.cos()) * 50.0);
        }
    }
    let id = |i: usize, j: usize| (i * (k + 1) + j) as u32;
    let mut f = Vec::new();
    for i in 0..k {
        for j in 0..k {
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    (p, f)
}

#[divan::bench(args = [300, 1024, 2048])]
fn rasterize_200k_triangles(b: divan::Bencher, size: u32) {
    let (p, f) = sphere(200_000);
    let cam = Camera::fit_sphere(
        Vec3::ZERO,
        50.0,
        Vec3::new(1.0, 0.7, 0.4),
        Vec3::Z,
        size,
        size,
        0.02,
    );
    let s: Vec<Vec3> = p.iter().map(|&q| cam.project(q)).collect();
    b.bench(|| rasterize(divan::black_box(&s), &f, size, size));
}
