//! Small generated meshes and a generated ranking task, for tests, benchmarks and the PyTorch
//! peer comparison (`bench/`). Not training data for real models (the `shapes` crate makes
//! those): these exist so the engine can be checked on a task whose answer is known.
//!
//! The task ([`handle_box`]): a box with a capsule handle standing beside one side, like a
//! hand-held tool. Handle vertices are "more salient" than body vertices; comparisons are drawn
//! between the two regions (`more`, handle first) and within a region (`same`).

use glam::{Quat, Vec3};
use mesh::Mesh;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rankings::Relation;

/// A closed box of `size` mm along every axis, centred at the origin, each face an
/// `n` x `n` grid of quads (two triangles each), outward winding.
pub fn cube(size: f32, n: u32) -> Mesh {
    grid_box(Vec3::splat(size), n)
}

/// A closed box with sides `size` (mm), centred at the origin, each face `n` x `n` quads.
pub fn grid_box(size: Vec3, n: u32) -> Mesh {
    let n = n.max(1);
    let h = size * 0.5;
    let coord = |i: u32, half: f32| -half + 2.0 * half * (i as f32 / n as f32);
    let mut positions = Vec::new();
    let mut faces = Vec::new();
    // For each axis and sign: the face's normal axis a, and its two in-plane axes (u, v) chosen
    // so that u x v points outward.
    for a in 0..3 {
        for sign in [1.0f32, -1.0] {
            let (mut u, mut v) = ((a + 1) % 3, (a + 2) % 3);
            if sign < 0.0 {
                std::mem::swap(&mut u, &mut v);
            }
            let base = positions.len() as u32;
            for i in 0..=n {
                for j in 0..=n {
                    let mut p = [0.0f32; 3];
                    p[a] = sign * h[a];
                    p[u] = coord(i, h[u]);
                    p[v] = coord(j, h[v]);
                    positions.push(Vec3::from_array(p));
                }
            }
            let id = |i: u32, j: u32| base + i * (n + 1) + j;
            for i in 0..n {
                for j in 0..n {
                    faces.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                    faces.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
                }
            }
        }
    }
    weld(positions, faces)
}

fn weld(positions: Vec<Vec3>, faces: Vec<[u32; 3]>) -> Mesh {
    let m = Mesh {
        positions,
        faces,
        parts: None,
    };
    let map = mesh::weld::weld_exact_map(&m.positions);
    let mut m = map.apply(&m);
    m.remove_unreferenced();
    m
}

/// A closed surface of revolution about +Z: `profile` is a list of (z, radius) from the bottom
/// pole to the top pole (first and last radius 0), swept in `segments` steps.
pub fn revolve(profile: &[(f32, f32)], segments: u32) -> Mesh {
    let segs = segments.max(3);
    let n = profile.len();
    assert!(n >= 3, "a profile needs two poles and at least one ring");
    let mut positions = vec![Vec3::new(0.0, 0.0, profile[0].0)];
    for &(z, r) in &profile[1..n - 1] {
        for s in 0..segs {
            let a = s as f32 / segs as f32 * std::f32::consts::TAU;
            positions.push(Vec3::new(r * a.cos(), r * a.sin(), z));
        }
    }
    positions.push(Vec3::new(0.0, 0.0, profile[n - 1].0));
    let top = (positions.len() - 1) as u32;
    let ring = |k: u32, s: u32| 1 + k * segs + s % segs;
    let rings = (n - 2) as u32;
    let mut faces = Vec::new();
    for s in 0..segs {
        faces.push([0, ring(0, s + 1), ring(0, s)]);
        faces.push([top, ring(rings - 1, s), ring(rings - 1, s + 1)]);
    }
    for k in 0..rings - 1 {
        for s in 0..segs {
            faces.push([ring(k, s), ring(k, s + 1), ring(k + 1, s + 1)]);
            faces.push([ring(k, s), ring(k + 1, s + 1), ring(k + 1, s)]);
        }
    }
    Mesh {
        positions,
        faces,
        parts: None,
    }
}

/// A capsule along +Z from z = 0 to `length` (mm, including the caps) of `radius` mm.
pub fn capsule(radius: f32, length: f32, rings: u32, segments: u32) -> Mesh {
    let rings = rings.max(2);
    let cap = rings / 2;
    let straight = (length - 2.0 * radius).max(0.0);
    let mut profile = vec![(0.0, 0.0)];
    for k in 1..=cap {
        let a = k as f32 / cap as f32 * std::f32::consts::FRAC_PI_2;
        profile.push((radius * (1.0 - a.cos()), radius * a.sin()));
    }
    let body = rings.max(1);
    for k in 1..body {
        profile.push((radius + straight * k as f32 / body as f32, radius));
    }
    for k in (0..cap).rev() {
        let a = k as f32 / cap as f32 * std::f32::consts::FRAC_PI_2;
        profile.push((radius + straight + radius * a.cos(), radius * a.sin()));
    }
    revolve(&profile, segments)
}

/// A sphere-like closed mesh with bumps, `rings` x `segments` vertices (for benchmarks).
pub fn bumpy_sphere(radius: f32, rings: u32, segments: u32) -> Mesh {
    let profile: Vec<(f32, f32)> = (0..=rings + 1)
        .map(|k| {
            let t = k as f32 / (rings + 1) as f32 * std::f32::consts::PI;
            (-radius * t.cos(), radius * t.sin())
        })
        .collect();
    let mut m = revolve(&profile, segments);
    for p in &mut m.positions {
        let d = p.normalize_or_zero();
        let bump = 1.0 + 0.08 * (7.0 * d.x).sin() * (5.0 * d.y).cos() * (3.0 * d.z + 1.0).sin();
        *p *= bump;
    }
    m
}

/// One member of the handle-on-a-box task: the mesh and, per vertex, whether it is on the
/// handle (the salient region).
#[derive(Clone, Debug)]
pub struct Task {
    pub mesh: Mesh,
    pub salient: Vec<bool>,
}

/// A box body (sides drawn from 40-80 mm, height 60-120 mm) with a capsule handle (radius 6-10
/// mm, 60-80% of the height) standing beside its +X side, slightly sunk into it; the whole
/// thing turned by a random rotation when `rotate`. Seeded: the same seed gives the same mesh.
pub fn handle_box(seed: u64, rotate: bool) -> Task {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let w = rng.random_range(40.0..80.0f32);
    let d = rng.random_range(40.0..80.0f32);
    let h = rng.random_range(60.0..120.0f32);
    let r = rng.random_range(6.0..10.0f32);
    let len = h * rng.random_range(0.6..0.8f32);
    let body = grid_box(Vec3::new(w, d, h), 12);
    let mut handle = capsule(r, len, 16, 16);
    for p in &mut handle.positions {
        *p += Vec3::new(w * 0.5 + r * 0.7, 0.0, -len * 0.5);
    }
    let mut mesh = body;
    let nb = mesh.positions.len();
    mesh.append(&handle);
    if rotate {
        let q = random_rotation(&mut rng);
        for p in &mut mesh.positions {
            *p = q * *p;
        }
    }
    let salient = (0..mesh.positions.len()).map(|i| i >= nb).collect();
    Task { mesh, salient }
}

/// A rotation drawn uniformly from SO(3) (Shoemake's method).
pub fn random_rotation(rng: &mut impl rand::Rng) -> Quat {
    let (u1, u2, u3): (f32, f32, f32) = (rng.random(), rng.random(), rng.random());
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let (t2, t3) = (std::f32::consts::TAU * u2, std::f32::consts::TAU * u3);
    Quat::from_xyzw(a * t2.sin(), a * t2.cos(), b * t3.sin(), b * t3.cos()).normalize()
}

/// `count` comparisons on a task: a share `same` of them within one region (`same`), the rest
/// between a handle vertex and a body vertex (`more`, handle first). Seeded.
pub fn comparisons(task: &Task, count: usize, same: f64, seed: u64) -> Vec<(u32, u32, Relation)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let hot: Vec<u32> = (0..task.salient.len() as u32)
        .filter(|&v| task.salient[v as usize])
        .collect();
    let cold: Vec<u32> = (0..task.salient.len() as u32)
        .filter(|&v| !task.salient[v as usize])
        .collect();
    let pick = |rng: &mut ChaCha8Rng, v: &[u32]| v[rng.random_range(0..v.len() as u32) as usize];
    let mut out = Vec::with_capacity(count);
    while out.len() < count {
        if rng.random_bool(same) {
            let region = if rng.random_bool(0.5) { &hot } else { &cold };
            let (a, b) = (pick(&mut rng, region), pick(&mut rng, region));
            if a != b {
                out.push((a, b, Relation::Same));
            }
        } else {
            out.push((pick(&mut rng, &hot), pick(&mut rng, &cold), Relation::More));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use mesh::check::{CheckOptions, check_mesh};

    #[test]
    fn generated_meshes_are_closed_and_outward() {
        for m in [
            cube(10.0, 3),
            testmeshes::icosphere(Vec3::ZERO, 5.0, 2),
            capsule(3.0, 20.0, 8, 12),
            bumpy_sphere(10.0, 20, 24),
        ] {
            let r = check_mesh(&m, &CheckOptions::default());
            assert!(r.watertight, "{r}");
            assert!(mesh::volume::signed_volume(&m) > 0.0);
        }
        assert_eq!(
            testmeshes::icosphere(Vec3::ZERO, 1.0, 2).positions.len(),
            162
        );
    }

    #[test]
    fn the_task_is_seeded() {
        let a = handle_box(3, true);
        let b = handle_box(3, true);
        assert_eq!(a.mesh, b.mesh);
        assert!(a.salient.iter().any(|&s| s) && a.salient.iter().any(|&s| !s));
        assert_eq!(comparisons(&a, 50, 0.2, 1), comparisons(&b, 50, 0.2, 1));
    }
}
