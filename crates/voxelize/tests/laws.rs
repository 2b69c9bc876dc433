//! Geometric laws of the voxelizer across generated shapes with analytic volumes.

use glam::Vec3;
use mesh::Mesh;
use progress::Silent;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use testmeshes::*;
use voxelize::*;

fn solid(m: &Mesh, h: f32) -> Solid {
    voxelize(
        m,
        &VoxelOptions {
            voxel_mm: h,
            ..Default::default()
        },
        &Silent,
    )
    .unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b
}

#[test]
fn voxel_volume_matches_the_analytic_volume() {
    let cases: Vec<(&str, Mesh, f64)> = vec![
        (
            "sphere",
            sphere(Vec3::new(1.3, -2.0, 0.7), 20.0, 64, 128),
            sphere_volume(20.0),
        ),
        (
            "torus",
            torus(Vec3::ZERO, 20.0, 7.0, 128, 48),
            torus_volume(20.0, 7.0),
        ),
        (
            // Tilted: an axis-aligned cylinder repeats the same lattice-count error on every
            // slice instead of averaging it out.
            "capsule",
            transformed(
                capsule(Vec3::ZERO, 8.0, 30.0, 24, 96),
                glam::Mat3::from_euler(glam::EulerRot::XYZ, 0.3, 0.5, 0.1),
                Vec3::new(0.2, 0.1, 0.0),
            ),
            capsule_volume(8.0, 30.0),
        ),
    ];
    for (name, m, v) in cases {
        let s = solid(&m, 0.5);
        // A closed mesh votes unanimously, except at voxel centres that lie exactly on the
        // surface (such as the six extreme points of the sphere).
        let labels = vec![0; m.positions.len()];
        let l = label_voxels(&m, &s, &labels, &LabelOptions::default(), &Silent).unwrap();
        for &c in &s.contested {
            let d = l.distance[c as usize].abs();
            assert!(
                d < 1e-3,
                "{name}: contested voxel {c} is {d} mm from the surface"
            );
        }
        let e = rel(s.stats.volume_mm3, v);
        assert!(
            e < 0.01,
            "{name}: voxel volume {} vs {v} ({e})",
            s.stats.volume_mm3
        );
    }
}

#[test]
fn faces_at_round_coordinates_do_not_tie() {
    // Regression: a grid centred on a 20 mm box put whole layers of voxel centres exactly on its
    // faces, every one of them a tied vote, and the box was refused as inconsistent.
    let m = cuboid(Vec3::ZERO, Vec3::splat(20.0), 2);
    let s = solid(&m, 0.5);
    assert_eq!(s.stats.contested_voxels, 0);
    assert_eq!(s.stats.inside_voxels, 40 * 40 * 40);
}

/// Analytic inside test of the overlapping union below, for a Monte Carlo reference volume.
fn in_union(p: Vec3) -> bool {
    let in_sphere = p.distance(Vec3::new(0.0, 0.0, 0.0)) < 15.0;
    let q = p - Vec3::new(12.0, 0.0, 0.0);
    let ring = (q.x * q.x + q.y * q.y).sqrt() - 14.0;
    let in_torus = ring * ring + q.z * q.z < 36.0;
    in_sphere || in_torus
}

#[test]
fn overlapping_shells_voxelize_as_their_union() {
    let m = union(&[
        sphere(Vec3::ZERO, 15.0, 64, 128),
        torus(Vec3::new(12.0, 0.0, 0.0), 14.0, 6.0, 160, 48),
    ]);
    let s = solid(&m, 0.4);
    assert!(s.stats.contested_voxels * 10_000 <= s.stats.inside_voxels);
    // Monte Carlo over the bounding box with a fixed seed.
    let b = mesh::bounding_box(&m.positions);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let n = 400_000;
    let hits = (0..n)
        .filter(|_| {
            let t = Vec3::new(rng.random(), rng.random(), rng.random());
            in_union(b.min + t * b.size())
        })
        .count();
    let reference =
        hits as f64 / n as f64 * b.size().x as f64 * b.size().y as f64 * b.size().z as f64;
    // The sum of the shells' volumes double-counts the overlap; the voxels must not.
    let shells = mesh::volume::signed_volume(&m);
    assert!(shells > reference * 1.05);
    let e = rel(s.stats.volume_mm3, reference);
    assert!(
        e < 0.015,
        "union {} vs Monte Carlo {reference} ({e})",
        s.stats.volume_mm3
    );
}

#[test]
fn inside_out_meshes_and_flipped_faces_voxelize_the_same() {
    let m = sphere(Vec3::ZERO, 10.0, 32, 64);
    let reference = solid(&m, 0.5);
    let mut inverted = m.clone();
    inverted.flip();
    let s = solid(&inverted, 0.5);
    assert_eq!(s.inside, reference.inside);
    assert_eq!(s.stats.reoriented_faces, m.faces.len());
    let mut mixed = m.clone();
    for f in mixed.faces.iter_mut().step_by(3) {
        f.swap(1, 2);
    }
    let s = solid(&mixed, 0.5);
    assert_eq!(s.inside, reference.inside);
}

/// A sphere with `n` faces removed around its equator: a hole.
fn holed_sphere(n: usize) -> Mesh {
    let mut m = sphere(Vec3::ZERO, 15.0, 64, 128);
    let mut order: Vec<usize> = (0..m.faces.len()).collect();
    let c = |f: usize| {
        let [a, b, c] = m.triangle(f);
        (a + b + c) / 3.0
    };
    let target = Vec3::new(15.0, 0.0, 0.0);
    order.sort_by(|&a, &b| c(a).distance(target).total_cmp(&c(b).distance(target)));
    let drop: std::collections::HashSet<usize> = order[..n].iter().copied().collect();
    m.faces = (0..m.faces.len())
        .filter(|f| !drop.contains(f))
        .map(|f| m.faces[f])
        .collect();
    m
}

#[test]
fn small_holes_are_tolerated_and_large_ones_refused() {
    let closed = solid(&sphere(Vec3::ZERO, 15.0, 64, 128), 0.5);
    let small = solid(&holed_sphere(12), 0.5);
    assert!(small.stats.boundary_edges > 0);
    assert!(small.stats.contested_voxels > 0);
    let differ = small
        .inside
        .iter()
        .zip(&closed.inside)
        .filter(|(a, b)| a != b)
        .count();
    assert!(
        (differ as f64) < 1e-3 * closed.stats.inside_voxels as f64,
        "{differ} voxels changed by a small hole"
    );
    let err = voxelize(&holed_sphere(3000), &VoxelOptions::default(), &Silent).unwrap_err();
    let VoxelError::Open { boundary_edges, .. } = err else {
        panic!("expected an open-mesh error, got {err}")
    };
    assert!(boundary_edges > 50);
    let msg = err.to_string();
    assert!(
        msg.contains("boundary edges") && msg.contains("tactile repair"),
        "{msg}"
    );
}

#[test]
fn the_voxel_cap_names_a_size_that_fits() {
    let m = sphere(Vec3::ZERO, 50.0, 16, 32);
    let err = voxelize(
        &m,
        &VoxelOptions {
            voxel_mm: 0.05,
            max_voxels: 2_000_000,
            ..Default::default()
        },
        &Silent,
    )
    .unwrap_err();
    let VoxelError::TooManyVoxels { fits_mm, .. } = err else {
        panic!("{err}")
    };
    assert!(err.to_string().contains(&format!("{fits_mm} mm")));
    let s = voxelize(
        &m,
        &VoxelOptions {
            voxel_mm: fits_mm,
            max_voxels: 2_000_000,
            ..Default::default()
        },
        &Silent,
    )
    .unwrap();
    assert!(s.grid.len() as u64 <= 2_000_000);
}

#[test]
fn labels_follow_the_closest_surface_point() {
    // A capsule along z; vertices above z = 0 are cluster 1. Inside voxels then split at z = 0,
    // except in the hemispherical ends, where the closest point is on the same side anyway.
    let m = capsule(Vec3::ZERO, 8.0, 30.0, 24, 96);
    let vl: Vec<u32> = m.positions.iter().map(|p| u32::from(p.z > 0.0)).collect();
    let s = solid(&m, 0.5);
    let l = label_voxels(
        &m,
        &s,
        &vl,
        &LabelOptions {
            blend_iterations: 0,
        },
        &Silent,
    )
    .unwrap();
    let mut wrong = 0;
    for (i, &lab) in l.labels.iter().enumerate() {
        if lab == OUTSIDE {
            assert!(!s.inside[i]);
            assert!(l.distance[i] > 0.0);
            continue;
        }
        assert!(l.distance[i] < 0.0);
        let p = s.grid.position(s.grid.coords(i));
        if p.z.abs() > 1.0 && lab != u8::from(p.z > 0.0) {
            wrong += 1;
        }
    }
    assert_eq!(wrong, 0);
    assert_eq!(l.counts.len(), 2);
    let ratio = l.counts[1] as f64 / l.counts[0] as f64;
    assert!((ratio - 1.0).abs() < 0.05, "halves {:?}", l.counts);
}

#[test]
fn labelling_is_deterministic_and_blending_smooths() {
    let m = sphere(Vec3::ZERO, 12.0, 48, 96);
    // Noisy labels: cluster by a hash of the vertex index.
    let vl: Vec<u32> = (0..m.positions.len() as u32)
        .map(|v| (v.wrapping_mul(2654435761) >> 30) % 3)
        .collect();
    let s = solid(&m, 0.5);
    let a = label_voxels(
        &m,
        &s,
        &vl,
        &LabelOptions {
            blend_iterations: 0,
        },
        &Silent,
    )
    .unwrap();
    let b = label_voxels(
        &m,
        &s,
        &vl,
        &LabelOptions {
            blend_iterations: 0,
        },
        &Silent,
    )
    .unwrap();
    assert_eq!(a.labels, b.labels);
    assert_eq!(a.distance, b.distance);
    let smooth = label_voxels(
        &m,
        &s,
        &vl,
        &LabelOptions {
            blend_iterations: 3,
        },
        &Silent,
    )
    .unwrap();
    // Count label changes between face neighbours: blending must reduce them.
    let borders = |l: &[u8]| {
        let g = s.grid;
        (0..l.len())
            .filter(|&i| {
                let [x, _, _] = g.coords(i);
                x + 1 < g.dims[0] && l[i] != OUTSIDE && l[i + 1] != OUTSIDE && l[i] != l[i + 1]
            })
            .count()
    };
    assert!(borders(&smooth.labels) * 2 < borders(&a.labels));
}

#[test]
fn bad_labels_are_refused() {
    let m = sphere(Vec3::ZERO, 5.0, 8, 16);
    let s = solid(&m, 0.5);
    let short = vec![0u32; 3];
    assert!(matches!(
        label_voxels(&m, &s, &short, &LabelOptions::default(), &Silent),
        Err(VoxelError::LabelCount { .. })
    ));
    let big = vec![300u32; m.positions.len()];
    assert!(matches!(
        label_voxels(&m, &s, &big, &LabelOptions::default(), &Silent),
        Err(VoxelError::LabelRange { .. })
    ));
}
