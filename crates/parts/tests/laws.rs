//! Laws of the re-mesher: closed, manifold, outward parts whose volumes add up to the solid and
//! which do not overlap, across generated shapes and adversarial voxel configurations.

use glam::Vec3;
use mesh::Mesh;
use mesh::check::{CheckOptions, check_mesh};
use parts::*;
use progress::Silent;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use testmeshes::*;
use voxelize::*;

fn assert_part_is_solid(p: &Part, what: &str) {
    let r = check_mesh(&p.mesh, &CheckOptions::default());
    assert_eq!(r.boundary_edges, 0, "{what}: part {} open", p.label);
    assert_eq!(r.non_manifold_edges, 0, "{what}: part {}", p.label);
    assert_eq!(r.non_manifold_vertices, 0, "{what}: part {}", p.label);
    assert!(r.consistently_oriented, "{what}: part {}", p.label);
    assert_eq!(
        r.duplicate_vertices, 0,
        "{what}: part {} has coincident vertices",
        p.label
    );
    assert!(p.volume_mm3 > 0.0, "{what}: part {} inside out", p.label);
}

/// A voxel of a hand-made labelling: its sample and its cluster.
type Voxel = ([usize; 3], u8);

/// A labelled grid from explicit voxel sets: `cells` lists (sample, label).
fn grid_of(n: usize, cells: &[Voxel]) -> (Grid, Vec<u8>, Vec<f32>) {
    let grid = Grid {
        dims: [n, n, n],
        origin: Vec3::ZERO,
        voxel_mm: 1.0,
    };
    let mut labels = vec![OUTSIDE; grid.len()];
    for &(c, l) in cells {
        labels[grid.index(c)] = l;
    }
    let distance = labels
        .iter()
        .map(|&l| if l == OUTSIDE { 0.5 } else { -0.5 })
        .collect();
    (grid, labels, distance)
}

fn parts_of(grid: &Grid, labels: &[u8], distance: &[f32], k: usize) -> Vec<Part> {
    mesh_labels(grid, labels, distance, k, &PartsOptions::default(), &Silent).unwrap()
}

#[test]
fn voxels_touching_along_an_edge_or_a_corner_give_manifold_parts() {
    // Regression: surface nets makes a four-face edge where two voxels share only an edge, and a
    // pinched vertex where they share only a corner.
    let cases: Vec<(&str, Vec<Voxel>)> = vec![
        ("edge", vec![([3, 3, 3], 0), ([4, 4, 3], 0)]),
        ("corner", vec![([3, 3, 3], 0), ([4, 4, 4], 0)]),
        (
            "edge between two clusters",
            vec![
                ([3, 3, 3], 0),
                ([4, 4, 3], 0),
                ([4, 3, 3], 1),
                ([3, 4, 3], 1),
            ],
        ),
        (
            "ring around a face",
            // Two voxels diagonal on a face, joined around it on both sides.
            vec![
                ([3, 3, 3], 0),
                ([4, 4, 3], 0),
                ([3, 3, 2], 0),
                ([3, 4, 2], 0),
                ([4, 4, 2], 0),
                ([3, 3, 4], 0),
                ([4, 3, 4], 0),
                ([4, 4, 4], 0),
            ],
        ),
    ];
    for (name, cells) in cases {
        let k = 1 + cells.iter().map(|c| c.1).max().unwrap() as usize;
        let (grid, labels, distance) = grid_of(9, &cells);
        let parts = parts_of(&grid, &labels, &distance, k);
        assert_eq!(parts.len(), k);
        for p in &parts {
            assert_part_is_solid(p, name);
        }
    }
}

#[test]
fn random_labels_in_a_ball_still_give_manifold_parts() {
    // Salt-and-pepper labels with holes: every critical configuration occurs many times.
    let n = 24;
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let c = Vec3::splat(n as f32 / 2.0);
    let mut cells = Vec::new();
    for k in 2..n - 2 {
        for j in 2..n - 2 {
            for i in 2..n - 2 {
                let p = Vec3::new(i as f32, j as f32, k as f32);
                if p.distance(c) < 9.0 && rng.random::<f32>() < 0.85 {
                    cells.push(([i, j, k], rng.random_range(0..3u8)));
                }
            }
        }
    }
    let (grid, labels, distance) = grid_of(n, &cells);
    let parts = parts_of(&grid, &labels, &distance, 3);
    let mut split = 0;
    for p in &parts {
        assert_part_is_solid(p, "random");
        split += p.repair.split_edges + p.repair.split_vertices;
    }
    assert!(split > 10, "the test should exercise the repair ({split})");
}

/// The voxelized solid and its labelled parts for a mesh with per-vertex labels.
fn pipeline(
    m: &Mesh,
    vl: &[u32],
    h: f32,
    blend: usize,
    simplify: Option<f32>,
) -> (Labelled, Vec<Part>) {
    let s = voxelize(
        m,
        &VoxelOptions {
            voxel_mm: h,
            ..Default::default()
        },
        &Silent,
    )
    .unwrap();
    let l = label_voxels(
        m,
        &s,
        vl,
        &LabelOptions {
            blend_iterations: blend,
        },
        &Silent,
    )
    .unwrap();
    let parts = mesh_parts(
        &l,
        &PartsOptions {
            simplify_mm: simplify,
            ..Default::default()
        },
        &Silent,
    )
    .unwrap();
    (l, parts)
}

fn bands(m: &Mesh, k: u32) -> Vec<u32> {
    height_along_longest_axis(m)
        .iter()
        .map(|&t| ((t * k as f32) as u32).min(k - 1))
        .collect()
}

/// Fraction of the solid's volume covered by two or more parts, by voxelizing each part on a
/// finer, shifted grid of sample points.
fn overlap_fraction(parts: &[Part], h: f32) -> f64 {
    let all = {
        let mut m = parts[0].mesh.clone();
        for p in &parts[1..] {
            m.append(&p.mesh);
        }
        m
    };
    let bounds = mesh::bounding_box(&all.positions);
    let grid = Grid::around(&bounds, h * 0.73, 3, u64::MAX).unwrap();
    let mut count = vec![0u8; grid.len()];
    for p in parts {
        let s = voxelize_on(&p.mesh, grid, &VoxelOptions::default(), &Silent).unwrap();
        for (c, &inside) in count.iter_mut().zip(&s.inside) {
            *c += u8::from(inside);
        }
    }
    let covered = count.iter().filter(|&&c| c > 0).count();
    let overlapped = count.iter().filter(|&&c| c > 1).count();
    overlapped as f64 / covered as f64
}

#[test]
fn parts_add_up_to_the_solid_and_do_not_overlap() {
    let shapes: Vec<(&str, Mesh, u32, f32)> = vec![
        ("sphere", sphere(Vec3::ZERO, 15.0, 48, 96), 3, 0.5),
        ("torus", torus(Vec3::ZERO, 16.0, 6.0, 96, 48), 4, 0.5),
        (
            "tilted capsule",
            transformed(
                capsule(Vec3::ZERO, 7.0, 30.0, 16, 64),
                glam::Mat3::from_euler(glam::EulerRot::XYZ, 0.4, 0.2, 0.0),
                Vec3::ZERO,
            ),
            2,
            0.5,
        ),
        ("screwdriver", screwdriver(), 4, 0.6),
    ];
    for (name, m, k, h) in shapes {
        let vl = bands(&m, k);
        let (l, parts) = pipeline(&m, &vl, h, 2, None);
        assert_eq!(parts.len(), k as usize, "{name}");
        for p in &parts {
            assert_part_is_solid(p, name);
        }
        let sum: f64 = parts.iter().map(|p| p.volume_mm3).sum();
        let voxels = l.counts.iter().sum::<usize>() as f64 * l.grid.voxel_volume_mm3();
        let e = (sum - voxels).abs() / voxels;
        assert!(e < 0.01, "{name}: parts {sum} vs voxels {voxels} ({e})");
        let overlap = overlap_fraction(&parts, h);
        assert!(
            overlap < 0.005,
            "{name}: {overlap} of the volume is in two parts"
        );
        let input = mesh::volume::signed_volume(&m);
        eprintln!(
            "{name}: parts/voxels {:+.3}%, parts/input shells {:+.3}%, overlap {:.4}%",
            100.0 * (sum / voxels - 1.0),
            100.0 * (sum / input - 1.0),
            100.0 * overlap
        );
    }
}

#[test]
fn neighbouring_parts_share_their_surface_exactly() {
    let m = sphere(Vec3::ZERO, 12.0, 48, 96);
    let vl = bands(&m, 2);
    let (_, parts) = pipeline(&m, &vl, 0.5, 1, None);
    // Every triangle of part 0 whose vertices all appear in part 1 must appear there reversed.
    let key = |p: Vec3| p.to_array().map(f32::to_bits);
    let in1: std::collections::HashSet<[[u32; 3]; 3]> = parts[1]
        .mesh
        .faces
        .iter()
        .map(|f| f.map(|v| key(parts[1].mesh.positions[v as usize])))
        .collect();
    let mut shared = 0;
    for f in &parts[0].mesh.faces {
        let [a, b, c] = f.map(|v| key(parts[0].mesh.positions[v as usize]));
        if in1.contains(&[a, c, b]) || in1.contains(&[c, b, a]) || in1.contains(&[b, a, c]) {
            shared += 1;
        }
    }
    // The shared disc has an area of about pi r²; at 0.5 mm voxels that is over 1000 triangles.
    assert!(shared > 1000, "only {shared} shared triangles");
}

#[test]
fn simplification_keeps_parts_closed_and_shared_surfaces_shared() {
    let m = torus(Vec3::ZERO, 16.0, 6.0, 96, 48);
    let vl = bands(&m, 3);
    let (_, full) = pipeline(&m, &vl, 0.4, 2, None);
    let (_, simple) = pipeline(&m, &vl, 0.4, 2, Some(0.05));
    let before: usize = full.iter().map(|p| p.mesh.faces.len()).sum();
    let after: usize = simple.iter().map(|p| p.mesh.faces.len()).sum();
    assert!(after * 10 < before * 7, "{before} -> {after} triangles");
    for (f, s) in full.iter().zip(&simple) {
        assert_part_is_solid(s, "simplified");
        assert!(s.simplify_error_mm.is_some_and(|e| e <= 0.05));
        // No surface moved more than the bound, so the volume changed by at most area x bound.
        let change = (s.volume_mm3 - f.volume_mm3).abs();
        assert!(
            change <= f.surface_area_mm2 * 0.05,
            "volume changed by {change} mm³"
        );
    }
    let sum_full: f64 = full.iter().map(|p| p.volume_mm3).sum();
    let sum_simple: f64 = simple.iter().map(|p| p.volume_mm3).sum();
    assert!((sum_full - sum_simple).abs() / sum_full < 0.01);
    assert!(overlap_fraction(&simple, 0.4) < 0.005);
}

#[test]
fn re_meshing_is_deterministic() {
    let m = screwdriver();
    let vl = bands(&m, 3);
    let (_, a) = pipeline(&m, &vl, 0.8, 1, Some(0.1));
    let (_, b) = pipeline(&m, &vl, 0.8, 1, Some(0.1));
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.mesh, y.mesh);
    }
}
