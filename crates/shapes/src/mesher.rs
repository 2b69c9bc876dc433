//! From an SDF tree to a closed, manifold, outward-oriented triangle mesh of a few thousand faces.
//!
//! Stages, in order:
//! 1. [`sample_grid`]: the distance on a regular grid of `voxel_mm` spacing around the tree's
//!    bounds, padded by [`PAD`] voxels on every side (fast-surface-nets emits no faces on the
//!    high-side border, so the solid must stay clear of it). Blocks of 8³ samples whose centre is
//!    farther from the surface than the block's half diagonal plus a margin get the centre's value
//!    (the right sign is all surface nets needs there); the others are evaluated sample by sample.
//!    Ambiguous voxel faces (corner signs alternating around the face), where surface nets would
//!    put four faces on one edge, are removed by flipping the corner nearest the surface.
//! 2. Naive surface nets (`fast-surface-nets`), scaled back to millimetres.
//! 3. Orientation: surface nets winds all quads one way; the signed volume says which, and the
//!    mesh is flipped if it came out inside out.
//! 4. Repair: vertices where two sheets touch (two cones meeting at a tip) are split into one
//!    vertex per fan and each copy is nudged a hundredth of a voxel towards its own fan, so the
//!    canonical numbering (exact duplicates merged) keeps them apart. Specks (components other
//!    than the largest) are dropped and counted.
//! 5. Simplification with meshoptimizer to about `target_faces`, within `max_error_mm`; zero-area
//!    faces the collapses leave are flipped away (`mesh::repair`); then every vertex is projected
//!    onto the exact surface ([`project_to_surface`]), which removes surface nets' terraces.
//! 6. Verification of the result: closed, manifold at every edge and vertex, consistently
//!    oriented, one component, positive volume, no zero-area faces, no duplicate positions. A
//!    simplification that breaks a check is retried with a larger face target, and a grid whose
//!    surface still has an edge with more than two faces is retried shifted by a fraction of a
//!    voxel.

use crate::sdf::{Bounds, Node};
use glam::Vec3;
use mesh::Mesh;
use mesh::check::{CheckOptions, check_mesh};
use mesh::topology::Edges;
use rayon::prelude::*;

/// Empty voxels kept around the solid on every side.
pub const PAD: u32 = 3;
/// Edge of the blocks the narrow-band sampling classifies at once, in samples.
const BLOCK: u32 = 8;
/// The largest grid sampled (samples); a finer voxel is coarsened to fit.
pub const MAX_SAMPLES: usize = 24_000_000;

/// Settings for [`mesh_sdf`].
#[derive(Clone, Debug, PartialEq)]
pub struct MeshOptions {
    /// Grid spacing, mm. Features thinner than about 2.5 voxels may be lost or pinched.
    pub voxel_mm: f32,
    /// Faces to simplify down to (meshoptimizer may stop above it to keep the error bound).
    pub target_faces: usize,
    /// The largest geometric error simplification may introduce, mm.
    pub max_error_mm: f32,
    /// Grids tried (each shifted by a fraction of a voxel) before giving up.
    pub attempts: u32,
}

impl Default for MeshOptions {
    fn default() -> Self {
        MeshOptions {
            voxel_mm: 1.0,
            target_faces: 6000,
            max_error_mm: 0.4,
            attempts: 6,
        }
    }
}

/// Facts about one meshing run.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct MeshStats {
    /// Grid dimensions sampled.
    pub grid: [u32; 3],
    /// The voxel actually used, mm (coarser than asked when the grid would exceed [`MAX_SAMPLES`]).
    pub voxel_mm: f32,
    /// Faces straight out of surface nets.
    pub raw_faces: usize,
    /// Grid samples whose sign was flipped to remove ambiguous voxel faces.
    pub flipped_samples: usize,
    /// Non-manifold vertices split.
    pub split_vertices: usize,
    /// Faces in components other than the largest, dropped.
    pub dropped_faces: usize,
    /// Which grid (0-based) produced the mesh.
    pub attempt: u32,
}

/// Why a tree could not be meshed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshingError {
    #[error("the shape has no surface inside its bounds (an empty or inside-out tree)")]
    Empty,
    #[error("no grid gave a clean closed manifold surface after {attempts} tries: {last}")]
    NotManifold { attempts: u32, last: String },
}

/// A sampled distance grid.
#[derive(Clone, Debug)]
pub struct Grid {
    /// World position of sample (0, 0, 0), mm.
    pub origin: Vec3,
    pub voxel_mm: f32,
    pub dims: [u32; 3],
    /// x fastest, then y, then z.
    pub values: Vec<f32>,
    /// For each 8³ block (x fastest), whether any sample in it was evaluated exactly (only such
    /// blocks can hold a sign change).
    pub near_blocks: Vec<bool>,
}

/// A top-level block of the grid: one value for all of it, or its samples.
enum Block {
    Far(f32),
    Near(Vec<f32>),
}

/// Samples `root` on a padded grid around `bounds` (stage 1), shifted by `shift` voxels.
///
/// Blocks of 8³ samples are refined hierarchically (8, 4, 2, 1): a cube whose centre is farther
/// from the surface than its half diagonal plus 1.5 voxels (with 25 % slack for distance bounds)
/// is filled with the centre's value, which has the right sign everywhere in it; exact values
/// are only needed within a voxel of the surface, where an edge can change sign.
pub fn sample_grid(root: &Node, bounds: Bounds, voxel_mm: f32, shift: Vec3) -> Grid {
    let mut h = voxel_mm;
    let dims_for = |h: f32| {
        let s = bounds.size() / h;
        [
            s.x.ceil() as u32 + 2 * PAD + 1,
            s.y.ceil() as u32 + 2 * PAD + 1,
            s.z.ceil() as u32 + 2 * PAD + 1,
        ]
    };
    let mut dims = dims_for(h);
    while dims.iter().map(|&d| d as usize).product::<usize>() > MAX_SAMPLES {
        h *= 1.1;
        dims = dims_for(h);
    }
    let origin = bounds.min - Vec3::splat(PAD as f32 * h) + shift * h;
    let [nx, ny, nz] = dims;
    let b = [nx.div_ceil(BLOCK), ny.div_ceil(BLOCK), nz.div_ceil(BLOCK)];
    let blocks: Vec<Block> = (0..b[0] * b[1] * b[2])
        .into_par_iter()
        .map(|i| {
            let base = [i % b[0], (i / b[0]) % b[1], i / (b[0] * b[1])].map(|c| c * BLOCK);
            let mut buf = Vec::new();
            let far = refine(root, origin, h, base, [0; 3], BLOCK, &mut buf);
            match far {
                Some(v) => Block::Far(v),
                None => Block::Near(buf),
            }
        })
        .collect();
    let mut values = vec![0f32; (nx * ny * nz) as usize];
    let mut near = vec![false; blocks.len()];
    for (i, block) in blocks.iter().enumerate() {
        let i = i as u32;
        let base = [i % b[0], (i / b[0]) % b[1], i / (b[0] * b[1])].map(|c| c * BLOCK);
        near[i as usize] = matches!(block, Block::Near(_));
        for lz in 0..BLOCK.min(nz - base[2]) {
            for ly in 0..BLOCK.min(ny - base[1]) {
                let row = (base[0] + nx * (base[1] + ly + ny * (base[2] + lz))) as usize;
                let len = BLOCK.min(nx - base[0]) as usize;
                match block {
                    Block::Far(v) => values[row..row + len].fill(*v),
                    Block::Near(buf) => {
                        let at = (BLOCK * (ly + BLOCK * lz)) as usize;
                        values[row..row + len].copy_from_slice(&buf[at..at + len]);
                    }
                }
            }
        }
    }
    Grid {
        origin,
        voxel_mm: h,
        dims,
        values,
        near_blocks: near,
    }
}

/// Fills the cube of `size` samples at `local` (inside the block at `base`) into `buf` (a full
/// block, allocated on first need). Returns the cube's value when the whole top-level block is
/// far from the surface (nothing allocated).
fn refine(
    root: &Node,
    origin: Vec3,
    h: f32,
    base: [u32; 3],
    local: [u32; 3],
    size: u32,
    buf: &mut Vec<f32>,
) -> Option<f32> {
    let at = |l: [u32; 3]| (l[0] + BLOCK * (l[1] + BLOCK * l[2])) as usize;
    let point = |l: [f32; 3]| {
        origin
            + Vec3::new(
                base[0] as f32 + l[0],
                base[1] as f32 + l[1],
                base[2] as f32 + l[2],
            ) * h
    };
    if size == 1 {
        buf[at(local)] = root.distance(point(local.map(|c| c as f32)));
        return None;
    }
    let half = (size as f32 - 1.0) * 0.5;
    let c = root.distance(point(local.map(|c| c as f32 + half)));
    let far = 1.25 * 3f32.sqrt() * half * h + 1.5 * h;
    if c.abs() > far {
        if size == BLOCK {
            return Some(c);
        }
        for z in 0..size {
            for y in 0..size {
                let i = at([local[0], local[1] + y, local[2] + z]);
                buf[i..i + size as usize].fill(c);
            }
        }
        return None;
    }
    if buf.is_empty() {
        buf.resize((BLOCK * BLOCK * BLOCK) as usize, 0.0);
    }
    let s = size / 2;
    for k in 0..8u32 {
        let l = [
            local[0] + (k & 1) * s,
            local[1] + ((k >> 1) & 1) * s,
            local[2] + ((k >> 2) & 1) * s,
        ];
        refine(root, origin, h, base, l, s, buf);
    }
    None
}

/// Stage 2: surface nets over the whole grid, in millimetres.
pub fn surface_nets(grid: &Grid) -> Option<Mesh> {
    use fast_surface_nets::ndshape::RuntimeShape;
    let [nx, ny, nz] = grid.dims;
    let shape = RuntimeShape::<u32, 3>::new([nx, ny, nz]);
    let mut buffer = fast_surface_nets::SurfaceNetsBuffer::default();
    fast_surface_nets::surface_nets(
        &grid.values,
        &shape,
        [0; 3],
        [nx - 1, ny - 1, nz - 1],
        &mut buffer,
    );
    if buffer.indices.is_empty() {
        return None;
    }
    let positions = buffer
        .positions
        .iter()
        .map(|p| grid.origin + Vec3::from_array(*p) * grid.voxel_mm)
        .collect();
    let faces = buffer
        .indices
        .chunks_exact(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    Some(Mesh {
        positions,
        faces,
        parts: None,
    })
}

/// Stage 1b: removes the grid's ambiguous faces (corner signs alternating +, -, +, - around a
/// voxel face), each of which would make surface nets put four faces on one edge. The corner
/// nearest the surface (smallest |distance|) takes the sign of its neighbours, which moves the
/// surface by less than a voxel there. Repeats until no face is ambiguous; returns the flips.
pub fn resolve_ambiguous_faces(grid: &mut Grid) -> usize {
    let [nx, ny, nz] = grid.dims.map(|d| d as usize);
    let bl = BLOCK as usize;
    let b = [nx.div_ceil(bl), ny.div_ceil(bl), nz.div_ceil(bl)];
    // Cells (lowest corners of faces) to check: every cell of a near block.
    let mut todo: Vec<[usize; 3]> = Vec::new();
    for (i, &near) in grid.near_blocks.iter().enumerate() {
        if !near {
            continue;
        }
        let base = [i % b[0], (i / b[0]) % b[1], i / (b[0] * b[1])].map(|c| c * bl);
        for z in base[2]..(base[2] + bl).min(nz) {
            for y in base[1]..(base[1] + bl).min(ny) {
                for x in base[0]..(base[0] + bl).min(nx) {
                    todo.push([x, y, z]);
                }
            }
        }
    }
    let mut flips = 0;
    // A sample is flipped at most once, so fixes cannot undo each other.
    let mut done: std::collections::HashSet<usize> = std::collections::HashSet::new();
    for _pass in 0..64 {
        let mut flipped: Vec<[usize; 3]> = Vec::new();
        for &[x, y, z] in &todo {
            flip_ambiguous_at(grid, x, y, z, &mut done, &mut flipped);
        }
        if flipped.is_empty() {
            break;
        }
        flips += flipped.len();
        // Next pass: the cells of every face that touches a flipped sample.
        todo.clear();
        for [x, y, z] in flipped {
            for dz in 0..2 {
                for dy in 0..2 {
                    for dx in 0..2 {
                        if x >= dx && y >= dy && z >= dz {
                            todo.push([x - dx, y - dy, z - dz]);
                        }
                    }
                }
            }
        }
        todo.sort_unstable();
        todo.dedup();
    }
    flips
}

/// Checks the three faces whose lowest corner is (x, y, z) and flips one corner of each
/// ambiguous one (see [`resolve_ambiguous_faces`]).
fn flip_ambiguous_at(
    grid: &mut Grid,
    x: usize,
    y: usize,
    z: usize,
    done: &mut std::collections::HashSet<usize>,
    flipped: &mut Vec<[usize; 3]>,
) {
    let [nx, ny, nz] = grid.dims.map(|d| d as usize);
    let idx = |x: usize, y: usize, z: usize| x + nx * (y + ny * z);
    let faces: [([usize; 3], [usize; 3], [usize; 3]); 3] = [
        ([1, 0, 0], [0, 1, 0], [0, 0, 0]),
        ([1, 0, 0], [0, 0, 1], [0, 0, 0]),
        ([0, 1, 0], [0, 0, 1], [0, 0, 0]),
    ];
    for (u, v, _) in faces {
        let far = [x + u[0] + v[0], y + u[1] + v[1], z + u[2] + v[2]];
        if far[0] >= nx || far[1] >= ny || far[2] >= nz {
            continue;
        }
        let corners = [
            [x, y, z],
            [x + u[0], y + u[1], z + u[2]],
            far,
            [x + v[0], y + v[1], z + v[2]],
        ];
        let c = corners.map(|q| idx(q[0], q[1], q[2]));
        let neg = c.map(|i| grid.values[i] < 0.0);
        if neg[0] != neg[1] && neg[1] != neg[2] && neg[2] != neg[3] {
            let Some(k) = (0..4)
                .filter(|&k| !done.contains(&c[k]))
                .min_by(|&a, &b| grid.values[c[a]].abs().total_cmp(&grid.values[c[b]].abs()))
            else {
                continue;
            };
            done.insert(c[k]);
            // A quarter of the distance on the other side: small, but never exactly zero, so
            // no two surface-nets vertices land on the same point.
            let v = grid.values[c[k]];
            grid.values[c[k]] = if v == 0.0 {
                1e-3 * grid.voxel_mm
            } else {
                -0.25 * v
            };
            flipped.push(corners[k]);
        }
    }
}

/// Meshes `root` (all stages; see the module docs).
pub fn mesh_sdf(root: &Node, options: &MeshOptions) -> Result<(Mesh, MeshStats), MeshingError> {
    let bounds = root.bounds();
    let mut last = String::new();
    for attempt in 0..options.attempts.max(1) {
        // Shifts along an irrational-looking sequence so no two grids line up.
        let k = attempt as f32;
        let shift = Vec3::new(
            (k * 0.618_034).fract(),
            (k * 0.414_214).fract(),
            (k * 0.732_051).fract(),
        );
        let mut grid = sample_grid(root, bounds, options.voxel_mm, shift);
        let flipped_samples = resolve_ambiguous_faces(&mut grid);
        let Some(mut raw) = surface_nets(&grid) else {
            return Err(MeshingError::Empty);
        };
        let mut stats = MeshStats {
            grid: grid.dims,
            voxel_mm: grid.voxel_mm,
            raw_faces: raw.faces.len(),
            flipped_samples,
            attempt,
            ..Default::default()
        };
        drop(grid);
        if mesh::volume::signed_volume(&raw) < 0.0 {
            raw.flip();
        }
        let edges = Edges::build(&raw.faces);
        if let Some(e) = (0..edges.len()).find(|&e| edges.valence(e) != 2) {
            last = format!(
                "grid {attempt}: surface nets gave edge {:?} at {} mm with {} faces",
                edges.edges[e],
                raw.positions[edges.edges[e][0] as usize],
                edges.valence(e)
            );
            continue;
        }
        stats.dropped_faces = keep_largest_component(&mut raw, &edges);
        stats.split_vertices = split_pinched_vertices(&mut raw, stats.voxel_mm);
        let mut target = options.target_faces;
        for _ in 0..3 {
            let simplified = simplify(&raw, target, options.max_error_mm);
            // Collapses can leave needle or cap triangles of zero area: flip them away (this
            // keeps the surface closed) and reorient, then check everything.
            let (simplified, _) = mesh::repair::repair_mesh(
                &simplified,
                &mesh::repair::RepairOptions {
                    weld_tolerance_mm: 0.0,
                    ..Default::default()
                },
            );
            let simplified = project_to_surface(root, simplified, stats.voxel_mm);
            match verify(&simplified) {
                Ok(()) => return Ok((simplified, stats)),
                Err(e) => {
                    last = format!("grid {attempt}: simplified to {target} faces: {e}");
                    target = target * 3 / 2;
                }
            }
        }
    }
    Err(MeshingError::NotManifold {
        attempts: options.attempts,
        last,
    })
}

/// Keeps the component with the most faces; returns how many faces were dropped.
fn keep_largest_component(m: &mut Mesh, edges: &Edges) -> usize {
    let comps = mesh::components::connected_components(&m.faces, edges);
    let lists = comps.faces();
    if lists.len() <= 1 {
        return 0;
    }
    let best = (0..lists.len()).max_by_key(|&i| lists[i].len()).unwrap();
    let before = m.faces.len();
    // The lists are in increasing face order, so the kept faces keep their order.
    m.faces = lists[best].iter().map(|&f| m.faces[f as usize]).collect();
    m.remove_unreferenced();
    before - m.faces.len()
}

/// Splits vertices shared by two fans, nudging every copy towards its own fan (stage 4).
fn split_pinched_vertices(m: &mut Mesh, voxel_mm: f32) -> usize {
    let before = m.positions.len();
    let added = mesh::repair::split_non_manifold_vertices(m);
    if added == 0 {
        return 0;
    }
    let map = mesh::weld::weld_exact_map(&m.positions);
    let edges = Edges::build(&m.faces);
    let rings = mesh::topology::vertex_rings(m.positions.len(), &edges);
    let mut moved = m.positions.clone();
    for (v, &group) in map.old_to_new.iter().enumerate() {
        // Every vertex whose position is shared (the original and its copies) moves.
        let first = map.new_to_old[group as usize] as usize;
        let shared = first != v || (before..m.positions.len()).any(|c| map.old_to_new[c] == group);
        if !shared {
            continue;
        }
        let ring = rings.row(v);
        if ring.is_empty() {
            continue;
        }
        let c: Vec3 =
            ring.iter().map(|&u| m.positions[u as usize]).sum::<Vec3>() / ring.len() as f32;
        moved[v] = m.positions[v] + (c - m.positions[v]).normalize_or_zero() * (0.01 * voxel_mm);
    }
    m.positions = moved;
    added
}

/// Stage 5: meshoptimizer edge collapses down to `target_faces`, keeping vertex positions (the
/// result uses a subset of the input's vertices, renumbered in their original order).
pub fn simplify(m: &Mesh, target_faces: usize, max_error_mm: f32) -> Mesh {
    if m.faces.len() <= target_faces {
        return m.clone();
    }
    let flat: Vec<[f32; 3]> = m.positions.iter().map(|p| p.to_array()).collect();
    let bytes = meshopt::typed_to_bytes(&flat);
    let adapter =
        meshopt::VertexDataAdapter::new(bytes, 12, 0).expect("12-byte positions always fit");
    let indices: Vec<u32> = m.faces.iter().flatten().copied().collect();
    let out = meshopt::simplify(
        &indices,
        &adapter,
        target_faces * 3,
        max_error_mm,
        meshopt::SimplifyOptions::ErrorAbsolute | meshopt::SimplifyOptions::RegularizeLight,
        None,
    );
    let mut s = Mesh {
        positions: m.positions.clone(),
        faces: out.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
        parts: None,
    };
    s.remove_unreferenced();
    s
}

/// Stage 5b: moves every vertex onto the exact surface (two Newton steps along the distance
/// gradient, at most half a voxel in all), which removes the terraces and ripples surface nets
/// leaves on gentle slopes. A vertex whose move would turn one of its faces over stays where it
/// was.
pub fn project_to_surface(root: &Node, mut m: Mesh, voxel_mm: f32) -> Mesh {
    let eps = 0.05 * voxel_mm;
    let gradient = |p: Vec3| {
        let dx = Vec3::X * eps;
        let dy = Vec3::Y * eps;
        let dz = Vec3::Z * eps;
        Vec3::new(
            root.distance(p + dx) - root.distance(p - dx),
            root.distance(p + dy) - root.distance(p - dy),
            root.distance(p + dz) - root.distance(p - dz),
        ) / (2.0 * eps)
    };
    let before = m.positions.clone();
    let moved: Vec<Vec3> = before
        .par_iter()
        .map(|&p0| {
            let mut p = p0;
            for _ in 0..2 {
                let g = gradient(p);
                let len2 = g.length_squared();
                if len2 < 1e-12 {
                    break;
                }
                p -= g * (root.distance(p) / len2);
            }
            let step = p - p0;
            let limit = 0.5 * voxel_mm;
            if step.length() > limit {
                p0 + step.normalize() * limit
            } else {
                p
            }
        })
        .collect();
    m.positions = moved;
    // Undo moves that turn faces over (a sliver whose corners crossed).
    let n0 = |f: &[u32; 3], pos: &[Vec3]| {
        let [a, b, c] = f.map(|v| pos[v as usize]);
        (b - a).cross(c - a)
    };
    for _ in 0..3 {
        let mut reverted = false;
        for f in &m.faces {
            if n0(f, &before).dot(n0(f, &m.positions)) <= 0.0 {
                for &v in f {
                    if m.positions[v as usize] != before[v as usize] {
                        m.positions[v as usize] = before[v as usize];
                        reverted = true;
                    }
                }
            }
        }
        if !reverted {
            break;
        }
    }
    m
}

/// Stage 6: every property a generated shape promises, or what is wrong.
pub fn verify(m: &Mesh) -> Result<(), String> {
    if m.faces.is_empty() {
        return Err("no faces".into());
    }
    let r = check_mesh(m, &CheckOptions::default());
    let problems = [
        (r.boundary_edges, "boundary edges"),
        (r.non_manifold_edges, "non-manifold edges"),
        (r.non_manifold_vertices, "non-manifold vertices"),
        (r.inconsistent_edges, "inconsistently wound edges"),
        (r.collapsed_faces, "collapsed faces"),
        (r.zero_area_faces, "zero-area faces"),
        (r.duplicate_faces, "duplicate faces"),
        (r.duplicate_vertices, "duplicate vertex positions"),
        (r.unreferenced_vertices, "unused vertices"),
    ];
    let mut text: Vec<String> = problems
        .iter()
        .filter(|(n, _)| *n > 0)
        .map(|(n, what)| format!("{n} {what}"))
        .collect();
    if r.components.len() != 1 {
        text.push(format!("{} components", r.components.len()));
    }
    if r.volume_mm3 <= 0.0 {
        text.push(format!("volume {} mm³ (inside out)", r.volume_mm3));
    }
    if text.is_empty() {
        Ok(())
    } else {
        Err(text.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sdf::Prim;

    fn torus() -> Node {
        Node::leaf(
            Prim::Torus {
                center: Vec3::ZERO,
                major: 20.0,
                minor: 6.0,
            },
            0,
        )
    }

    #[test]
    fn a_torus_meshes_closed_with_genus_one() {
        let (m, stats) = mesh_sdf(
            &torus(),
            &MeshOptions {
                voxel_mm: 1.0,
                target_faces: 2000,
                ..Default::default()
            },
        )
        .unwrap();
        assert!(stats.raw_faces > m.faces.len());
        // Euler characteristic 0 for a torus.
        let e = Edges::build(&m.faces).len() as i64;
        assert_eq!(m.positions.len() as i64 - e + m.faces.len() as i64, 0);
        let vol = mesh::volume::signed_volume(&m);
        let exact = 2.0 * std::f64::consts::PI.powi(2) * 20.0 * 36.0;
        assert!((vol - exact).abs() / exact < 0.03, "{vol} vs {exact}");
    }

    #[test]
    fn narrow_band_sampling_matches_full_sampling_near_the_surface() {
        let root = torus();
        let g = sample_grid(&root, root.bounds(), 1.5, Vec3::ZERO);
        let [nx, ny, _] = g.dims;
        for (i, &v) in g.values.iter().enumerate() {
            let i = i as u32;
            let p = g.origin
                + Vec3::new(
                    (i % nx) as f32,
                    ((i / nx) % ny) as f32,
                    (i / (nx * ny)) as f32,
                ) * g.voxel_mm;
            let exact = root.distance(p);
            assert_eq!(v.signum(), exact.signum());
            // Every sample an edge crossing can use (within a voxel of the surface) is exact.
            if exact.abs() < 1.2 * g.voxel_mm {
                assert_eq!(v, exact);
            }
        }
    }
}
