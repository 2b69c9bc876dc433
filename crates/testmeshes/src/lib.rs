//! Deterministic closed meshes for tests, benchmarks and the `tactile print` demo.
//!
//! Every generator returns a closed, consistently and outward-oriented triangle mesh in
//! millimetres, with a known analytic volume where one exists (`*_volume` functions), so tests
//! can compare against geometry instead of hard-coded outputs. Unions ([`union`]) simply append
//! shells: where they overlap the result self-intersects, which is what CAD exports of "a handle
//! plus a shaft" look like and what the voxelizer must tolerate.
//!
//! This crate is a stop-gap fixture library; the `shapes` crate (a later issue) generates the
//! project's real example objects. [`shared`] finds the shared real meshes for corpus tests.

pub mod shared;

use glam::{Mat3, Vec3};
use mesh::Mesh;
use std::f32::consts::{PI, TAU};

/// A surface of revolution about the z axis through `center`.
///
/// `profile` lists `(radius, z)` points from bottom to top; the first and last must have radius 0
/// (they become the two poles), the others a positive radius. `segments` is the number of
/// divisions around the axis (at least 3).
pub fn revolve(profile: &[(f32, f32)], segments: usize, center: Vec3) -> Mesh {
    assert!(profile.len() >= 3, "a profile needs two poles and a ring");
    assert!(segments >= 3);
    let (first, last) = (profile[0], profile[profile.len() - 1]);
    assert!(
        first.0 == 0.0 && last.0 == 0.0,
        "the profile ends on the axis"
    );
    let rings = &profile[1..profile.len() - 1];
    assert!(rings.iter().all(|r| r.0 > 0.0));
    let mut positions = vec![center + Vec3::new(0.0, 0.0, first.1)];
    for &(r, z) in rings {
        for s in 0..segments {
            let a = TAU * s as f32 / segments as f32;
            positions.push(center + Vec3::new(r * a.cos(), r * a.sin(), z));
        }
    }
    positions.push(center + Vec3::new(0.0, 0.0, last.1));
    let top = (positions.len() - 1) as u32;
    let ring = |i: usize, s: usize| (1 + i * segments + s % segments) as u32;
    let mut faces = Vec::new();
    for s in 0..segments {
        faces.push([0, ring(0, s + 1), ring(0, s)]);
    }
    for i in 0..rings.len() - 1 {
        for s in 0..segments {
            let (a, b, c, d) = (
                ring(i, s),
                ring(i, s + 1),
                ring(i + 1, s + 1),
                ring(i + 1, s),
            );
            faces.push([a, b, c]);
            faces.push([a, c, d]);
        }
    }
    let l = rings.len() - 1;
    for s in 0..segments {
        faces.push([top, ring(l, s), ring(l, s + 1)]);
    }
    Mesh::new(positions, faces, None).expect("a revolved profile is a valid mesh")
}

/// An icosphere: the icosahedron subdivided `levels` times with every vertex on the sphere
/// (20 * 4^levels faces, all nearly equilateral; outward).
pub fn icosphere(center: Vec3, radius: f32, levels: u32) -> Mesh {
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let mut p: Vec<Vec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| Vec3::new(x, y, z).normalize())
    .collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut mid: std::collections::HashMap<(u32, u32), u32> = std::collections::HashMap::new();
        let mut m = |a: u32, b: u32, p: &mut Vec<Vec3>| {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                p.push(((p[a as usize] + p[b as usize]) * 0.5).normalize());
                (p.len() - 1) as u32
            })
        };
        let mut next = Vec::with_capacity(f.len() * 4);
        for &[a, b, c] in &f {
            let (ab, bc, ca) = (m(a, b, &mut p), m(b, c, &mut p), m(c, a, &mut p));
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        f = next;
    }
    for v in &mut p {
        *v = center + *v * radius;
    }
    Mesh::new(p, f, None).expect("an icosphere is a valid mesh")
}

/// A UV sphere: `rings` latitude bands (at least 2), `segments` around.
pub fn sphere(center: Vec3, radius: f32, rings: usize, segments: usize) -> Mesh {
    let profile: Vec<(f32, f32)> = (0..=rings)
        .map(|i| {
            let t = PI * i as f32 / rings as f32;
            let r = if i == 0 || i == rings {
                0.0
            } else {
                radius * t.sin()
            };
            (r, -radius * t.cos())
        })
        .collect();
    revolve(&profile, segments, center)
}

pub fn sphere_volume(radius: f32) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * (radius as f64).powi(3)
}

/// A capsule along z: a cylinder of `length` between two hemispheres of `radius`, centred at
/// `center`. `rings` bands per hemisphere; the cylinder gets rings at about the same spacing.
pub fn capsule(center: Vec3, radius: f32, length: f32, rings: usize, segments: usize) -> Mesh {
    let h = length / 2.0;
    let mut profile = Vec::new();
    for i in 0..=rings {
        let t = 0.5 * PI * i as f32 / rings as f32;
        let r = if i == 0 { 0.0 } else { radius * t.sin() };
        profile.push((r, -h - radius * t.cos()));
    }
    let spacing = 0.5 * PI * radius / rings as f32;
    let bands = ((length / spacing).round() as usize).max(1);
    for i in 1..bands {
        profile.push((radius, -h + length * i as f32 / bands as f32));
    }
    for i in (0..=rings).rev() {
        let t = 0.5 * PI * i as f32 / rings as f32;
        let r = if i == 0 { 0.0 } else { radius * t.sin() };
        profile.push((r, h + radius * t.cos()));
    }
    revolve(&profile, segments, center)
}

pub fn capsule_volume(radius: f32, length: f32) -> f64 {
    let (r, l) = (radius as f64, length as f64);
    std::f64::consts::PI * r * r * l + sphere_volume(radius)
}

/// A closed cylinder along z with flat caps, centred at `center`.
pub fn cylinder(center: Vec3, radius: f32, length: f32, segments: usize) -> Mesh {
    let h = length / 2.0;
    revolve(
        &[(0.0, -h), (radius, -h), (radius, h), (0.0, h)],
        segments,
        center,
    )
}

/// An axis-aligned box, each side split into `n` x `n` squares.
pub fn cuboid(min: Vec3, max: Vec3, n: usize) -> Mesh {
    let mut m: Option<Mesh> = None;
    // Six faces as grids over the unit square, mapped onto the box.
    let faces: [(usize, usize, usize, f32); 6] = [
        (0, 1, 2, 0.0),
        (0, 1, 2, 1.0),
        (1, 2, 0, 0.0),
        (1, 2, 0, 1.0),
        (2, 0, 1, 0.0),
        (2, 0, 1, 1.0),
    ];
    for (u, v, w, side) in faces {
        let mut positions = Vec::new();
        for i in 0..=n {
            for j in 0..=n {
                let mut t = [0.0f32; 3];
                t[u] = i as f32 / n as f32;
                t[v] = j as f32 / n as f32;
                t[w] = side;
                positions.push(min + (max - min) * Vec3::from_array(t));
            }
        }
        let id = |i: usize, j: usize| (i * (n + 1) + j) as u32;
        let mut tris = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                // (u, v, w) is a cyclic axis order, so u x v = w: counter-clockwise in (u, v)
                // faces +w; the side at 0 faces -w.
                if side == 1.0 {
                    tris.push([a, b, c]);
                    tris.push([a, c, d]);
                } else {
                    tris.push([a, c, b]);
                    tris.push([a, d, c]);
                }
            }
        }
        let f = Mesh::new(positions, tris, None).expect("a box side is a valid mesh");
        match &mut m {
            None => m = Some(f),
            Some(m) => m.append(&f),
        }
    }
    let (welded, _) = mesh::weld::weld(&m.expect("six sides"), 0.0);
    welded
}

/// A torus around the z axis: tube radius `minor` at distance `major` from the axis.
pub fn torus(center: Vec3, major: f32, minor: f32, nu: usize, nv: usize) -> Mesh {
    let mut positions = Vec::with_capacity(nu * nv);
    for i in 0..nu {
        let u = TAU * i as f32 / nu as f32;
        for j in 0..nv {
            let v = TAU * j as f32 / nv as f32;
            let r = major + minor * v.cos();
            positions.push(center + Vec3::new(r * u.cos(), r * u.sin(), minor * v.sin()));
        }
    }
    let id = |i: usize, j: usize| ((i % nu) * nv + j % nv) as u32;
    let mut faces = Vec::with_capacity(2 * nu * nv);
    for i in 0..nu {
        for j in 0..nv {
            faces.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            faces.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    Mesh::new(positions, faces, None).expect("a torus is a valid mesh")
}

pub fn torus_volume(major: f32, minor: f32) -> f64 {
    2.0 * std::f64::consts::PI.powi(2) * major as f64 * (minor as f64).powi(2)
}

/// A sphere whose radius varies smoothly with direction (`1 + amplitude * bumps`), tessellated
/// with about `triangles` faces: a stand-in for a scanned organic shape of a known size.
pub fn bumpy_sphere(center: Vec3, radius: f32, amplitude: f32, triangles: usize) -> Mesh {
    // A UV sphere with r rings and 2r segments has 2 * 2r * (r - 1) triangles.
    let rings = ((triangles as f64 / 4.0).sqrt().round() as usize).max(3);
    let segments = 2 * rings;
    let base = sphere(Vec3::ZERO, 1.0, rings, segments);
    let positions = base
        .positions
        .iter()
        .map(|&p| {
            let bumps = (3.0 * p.x).sin() * (2.0 * p.y).cos() + 0.5 * (5.0 * p.z).sin();
            center + p * radius * (1.0 + amplitude * bumps)
        })
        .collect();
    Mesh::new(positions, base.faces, None).expect("a displaced sphere is a valid mesh")
}

/// Rotates a mesh about the origin and then moves it.
pub fn transformed(mut mesh: Mesh, rotation: Mat3, translation: Vec3) -> Mesh {
    for p in &mut mesh.positions {
        *p = rotation * *p + translation;
    }
    mesh
}

/// All shells in one mesh (overlapping shells self-intersect).
pub fn union(meshes: &[Mesh]) -> Mesh {
    let mut out = meshes[0].clone();
    for m in &meshes[1..] {
        out.append(m);
    }
    out
}

/// The demo object: a screwdriver-like tool along z, a fat capsule handle (the grip) overlapping
/// a slim capsule shaft, with a ring at the top of the handle. About 190 mm long; its shells
/// self-intersect where they overlap.
pub fn screwdriver() -> Mesh {
    union(&[
        capsule(Vec3::new(0.0, 0.0, 55.0), 15.0, 80.0, 16, 64),
        capsule(Vec3::new(0.0, 0.0, -30.0), 3.5, 120.0, 6, 32),
        torus(Vec3::new(0.0, 0.0, 100.0), 12.0, 4.0, 64, 24),
    ])
}

/// A per-vertex value for tests and the demo: a smooth bump centred at `center` along `axis`
/// with width `width` mm (1 at the centre, towards 0 away from it). Used as stand-in grasp
/// saliency where the hand would hold a handle.
pub fn bump_along(mesh: &Mesh, axis: Vec3, center: f32, width: f32) -> Vec<f32> {
    let axis = axis.normalize();
    mesh.positions
        .iter()
        .map(|p| {
            let t = (p.dot(axis) - center) / width;
            (-t * t).exp()
        })
        .collect()
}

/// The height of every vertex along the mesh's longest bounding-box axis, from 0 at the bottom to
/// 1 at the top: the simplest stand-in saliency.
pub fn height_along_longest_axis(mesh: &Mesh) -> Vec<f32> {
    let b = mesh::bounding_box(&mesh.positions);
    let s = b.size();
    let axis = if s.x >= s.y && s.x >= s.z {
        0
    } else if s.y >= s.z {
        1
    } else {
        2
    };
    let (lo, len) = (b.min[axis], s[axis].max(f32::MIN_POSITIVE));
    mesh.positions
        .iter()
        .map(|p| (p[axis] - lo) / len)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use mesh::check::{CheckOptions, check_mesh};
    use mesh::volume::signed_volume;

    fn assert_closed_and_outward(m: &Mesh, expected_volume: f64, tolerance: f64) {
        let r = check_mesh(m, &CheckOptions::default());
        assert!(r.watertight, "not watertight: {r:?}");
        assert_eq!(r.non_manifold_vertices, 0);
        let v = signed_volume(m);
        assert!(
            (v - expected_volume).abs() < tolerance * expected_volume,
            "volume {v} vs analytic {expected_volume}"
        );
    }

    #[test]
    fn generators_are_closed_outward_and_near_their_analytic_volume() {
        assert_closed_and_outward(&sphere(Vec3::ONE, 10.0, 48, 96), sphere_volume(10.0), 0.01);
        assert_closed_and_outward(
            &capsule(Vec3::ZERO, 5.0, 20.0, 24, 96),
            capsule_volume(5.0, 20.0),
            0.01,
        );
        assert_closed_and_outward(
            &torus(Vec3::ZERO, 20.0, 5.0, 128, 48),
            torus_volume(20.0, 5.0),
            0.01,
        );
        let c = cylinder(Vec3::ZERO, 5.0, 10.0, 256);
        assert_closed_and_outward(&c, std::f64::consts::PI * 250.0, 0.01);
        let b = cuboid(Vec3::ZERO, Vec3::new(20.0, 10.0, 5.0), 4);
        assert_closed_and_outward(&b, 1000.0, 1e-6);
    }

    #[test]
    fn bumpy_sphere_has_about_the_asked_triangle_count() {
        let m = bumpy_sphere(Vec3::ZERO, 50.0, 0.1, 100_000);
        assert!((m.faces.len() as f64 - 100_000.0).abs() < 2_000.0);
        let r = check_mesh(&m, &CheckOptions::default());
        assert!(r.watertight);
        assert!(signed_volume(&m) > 0.0);
    }

    #[test]
    fn screwdriver_shells_are_each_closed() {
        let m = screwdriver();
        let r = check_mesh(&m, &CheckOptions::default());
        assert!(r.watertight);
        assert_eq!(r.closed_components, 3);
        let s = height_along_longest_axis(&m);
        assert!(s.iter().all(|v| (0.0..=1.0).contains(v)));
    }
}
