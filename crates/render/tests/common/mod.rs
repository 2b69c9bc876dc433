//! Small generated meshes for the renderer's tests (the project's own fixtures, no files).
#![allow(dead_code)]

use glam::Vec3;
use mesh::Mesh;
use std::f32::consts::{PI, TAU};

/// A UV sphere with `lat` rings and `lon` segments, poles shared.
pub fn sphere(center: Vec3, r: f32, lat: usize, lon: usize) -> Mesh {
    let mut p = vec![center + Vec3::Y * r];
    for i in 1..lat {
        let t = i as f32 / lat as f32 * PI;
        for j in 0..lon {
            let u = j as f32 / lon as f32 * TAU;
            p.push(center + Vec3::new(t.sin() * u.cos(), t.cos(), -t.sin() * u.sin()) * r);
        }
    }
    p.push(center - Vec3::Y * r);
    let ring = |i: usize, j: usize| (1 + (i - 1) * lon + j % lon) as u32;
    let last = (p.len() - 1) as u32;
    let mut f = Vec::new();
    for j in 0..lon {
        f.push([0, ring(1, j), ring(1, j + 1)]);
        f.push([last, ring(lat - 1, j + 1), ring(lat - 1, j)]);
    }
    for i in 1..lat - 1 {
        for j in 0..lon {
            f.push([ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)]);
            f.push([ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)]);
        }
    }
    Mesh::new(p, f, None).unwrap()
}

/// A torus around `axis` (unit) through `center`.
pub fn torus(center: Vec3, axis: Vec3, big: f32, small: f32, n: usize, m: usize) -> Mesh {
    let a = axis.normalize();
    let e1 = a.any_orthonormal_vector();
    let e2 = a.cross(e1);
    let mut p = Vec::new();
    for i in 0..n {
        let u = i as f32 / n as f32 * TAU;
        let dir = e1 * u.cos() + e2 * u.sin();
        for j in 0..m {
            let v = j as f32 / m as f32 * TAU;
            p.push(center + dir * (big + small * v.cos()) + a * (small * v.sin()));
        }
    }
    let id = |i: usize, j: usize| ((i % n) * m + j % m) as u32;
    let mut f = Vec::new();
    for i in 0..n {
        for j in 0..m {
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    Mesh::new(p, f, None).unwrap()
}

/// A closed cylinder along Y, capped, centred at `center`.
pub fn cylinder(center: Vec3, r: f32, h: f32, seg: usize, rings: usize) -> Mesh {
    let mut p = Vec::new();
    for i in 0..=rings {
        let y = -h / 2.0 + h * i as f32 / rings as f32;
        for j in 0..seg {
            let u = j as f32 / seg as f32 * TAU;
            p.push(center + Vec3::new(r * u.cos(), y, -r * u.sin()));
        }
    }
    let bottom = p.len() as u32;
    p.push(center - Vec3::Y * (h / 2.0));
    let top = p.len() as u32;
    p.push(center + Vec3::Y * (h / 2.0));
    let id = |i: usize, j: usize| (i * seg + j % seg) as u32;
    let mut f = Vec::new();
    for i in 0..rings {
        for j in 0..seg {
            f.push([id(i, j), id(i, j + 1), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i + 1, j)]);
        }
    }
    for j in 0..seg {
        f.push([bottom, id(0, j + 1), id(0, j)]);
        f.push([top, id(rings, j), id(rings, j + 1)]);
    }
    Mesh::new(p, f, None).unwrap()
}

/// A mug: a cylinder body (80 mm tall, radius 40) and a torus handle on +X.
pub fn mug() -> Mesh {
    let mut m = cylinder(Vec3::ZERO, 40.0, 80.0, 48, 8);
    m.append(&torus(
        Vec3::new(48.0, 0.0, 0.0),
        Vec3::Z,
        22.0,
        6.0,
        32,
        12,
    ));
    m
}

/// A made-up grasp saliency for the mug: rising towards the handle, highest at its outer side.
pub fn mug_saliency(m: &Mesh) -> Vec<f32> {
    m.positions
        .iter()
        .map(|p| ((p.x + 40.0) / 116.0).clamp(0.0, 1.0).powi(2) + 0.1 * (p.y / 40.0))
        .collect()
}

/// An axis-aligned cube with side `s` centred at the origin.
pub fn cube(s: f32) -> Mesh {
    let h = s / 2.0;
    let p: Vec<Vec3> = (0..8)
        .map(|i| {
            Vec3::new(
                if i & 1 == 1 { h } else { -h },
                if i & 2 == 2 { h } else { -h },
                if i & 4 == 4 { h } else { -h },
            )
        })
        .collect();
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [1, 3, 7, 5],
        [0, 4, 6, 2],
    ];
    let f = quads
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    Mesh::new(p, f, None).unwrap()
}
