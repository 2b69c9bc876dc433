//! A small generated mug and its made-up saliency for the report tests.
#![allow(dead_code)]

use glam::Vec3;
use mesh::Mesh;
use std::f32::consts::TAU;

fn ring_mesh(
    n: usize,
    m: usize,
    at: impl Fn(usize, usize) -> Vec3,
    wrap_j: bool,
) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let mut p = Vec::new();
    for i in 0..n {
        for j in 0..m {
            p.push(at(i, j));
        }
    }
    let id = |i: usize, j: usize| ((i % n) * m + j % m) as u32;
    let mut f = Vec::new();
    let jm = if wrap_j { m } else { m - 1 };
    for i in 0..n {
        for j in 0..jm {
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    (p, f)
}

/// A mug: a closed cylinder (radius 40, height 80 mm) and a torus handle on +X.
pub fn mug() -> Mesh {
    let (seg, rings) = (40, 8);
    let (mut p, mut f) = ring_mesh(
        seg,
        rings + 1,
        |i, j| {
            let u = i as f32 / seg as f32 * TAU;
            Vec3::new(
                40.0 * u.cos(),
                -40.0 + 80.0 * j as f32 / rings as f32,
                -40.0 * u.sin(),
            )
        },
        false,
    );
    let id = |i: usize, j: usize| ((i % seg) * (rings + 1) + j) as u32;
    let bottom = p.len() as u32;
    p.push(Vec3::new(0.0, -40.0, 0.0));
    let top = p.len() as u32;
    p.push(Vec3::new(0.0, 40.0, 0.0));
    for i in 0..seg {
        f.push([bottom, id(i + 1, 0), id(i, 0)]);
        f.push([top, id(i, rings), id(i + 1, rings)]);
    }
    let mut body = Mesh::new(p, f, None).unwrap();
    let (hp, hf) = ring_mesh(
        28,
        10,
        |i, j| {
            let u = i as f32 / 28.0 * TAU;
            let v = j as f32 / 10.0 * TAU;
            Vec3::new(48.0, 0.0, 0.0)
                + Vec3::new(u.cos(), u.sin(), 0.0) * (22.0 + 6.0 * v.cos())
                + Vec3::Z * (6.0 * v.sin())
        },
        true,
    );
    body.append(&Mesh::new(hp, hf, None).unwrap());
    body
}

pub fn saliency(m: &Mesh) -> Vec<f32> {
    m.positions
        .iter()
        .map(|p| ((p.x + 40.0) / 116.0).clamp(0.0, 1.0).powi(2))
        .collect()
}

pub fn confidence(m: &Mesh) -> Vec<f32> {
    m.positions
        .iter()
        .map(|p| 0.5 + 0.5 * (p.y / 40.0))
        .collect()
}

pub const MATERIALS: &str = r##"
name = "Four materials"
[[material]]
name = "TPU 85A"
shore = "85A"
color = "#e4572e"
density_g_cm3 = 1.20
[[material]]
name = "TPU 95A"
shore = "95A"
color = "#f3a712"
density_g_cm3 = 1.21
[[material]]
name = "PETG"
shore = "75D"
color = "#29335c"
density_g_cm3 = 1.27
[[material]]
name = "PLA"
shore = "83D"
color = "#f0f0f0"
density_g_cm3 = 1.24
"##;
