//! Making a surface-nets part manifold.
//!
//! Surface nets is manifold except in two voxel configurations (Latecki's critical
//! configurations):
//! - two part voxels touching only along an edge: on the cell face between them the four corner
//!   samples alternate inside/outside, so the dual edge between the two cells gets four faces;
//! - two part voxels touching only at a corner (or two sheets through one cell): a vertex whose
//!   faces form two fans.
//!
//! Both are repaired topologically, keeping the part's voxels as separate pieces where they only
//! touch (the inside is 6-connected; the same rule for every part keeps neighbours from
//! overlapping):
//! 1. [`split_non_manifold_edges`]: the four faces on such an edge pair up around the two inside
//!    corners of the cell face; each pair gets its own new vertex splitting the edge, placed
//!    halfway towards the pair's side, so each pair bounds its own piece.
//! 2. [`fans`]: every vertex whose faces form several fans becomes one vertex
//!    per fan.
//! 3. The copies of a split vertex (and any other vertices that share a position) move a fraction
//!    of the way to the centroid of their own ring, into their own piece, so the pieces no longer
//!    touch (a slicer or `admesh` matching edges by coordinates then sees each edge exactly
//!    twice).

use crate::PartsError;
use crate::extract::RawSurface;
use glam::Vec3;
use mesh::topology::{Edges, UnionFind, half_edge_ends};

/// What the repair changed.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct RepairStats {
    /// Edges with four faces, split into two.
    pub split_edges: usize,
    /// Vertices with several fans, split into one vertex per fan.
    pub split_vertices: usize,
}

/// The repaired surface: vertices `[0, raw)` are the surface-nets vertices (possibly moved),
/// then the edge-splitting vertices, then the copies of split vertices.
pub(crate) struct Repaired {
    pub positions: Vec<Vec3>,
    pub faces: Vec<[u32; 3]>,
    /// For each vertex, the surface-nets vertex it comes from (`u32::MAX` for edge splits).
    pub origin: Vec<u32>,
    pub stats: RepairStats,
}

/// Runs the whole repair; `inside(sample)` says whether a sample belongs to the part.
pub(crate) fn repair(
    raw: RawSurface,
    inside: impl Fn([usize; 3]) -> bool,
    pull: f32,
) -> Result<Repaired, PartsError> {
    let n_raw = raw.positions.len();
    let (mut positions, faces, split_edges) = split_non_manifold_edges(&raw, &inside)?;
    let mut origin: Vec<u32> = (0..n_raw as u32).collect();
    origin.resize(positions.len(), u32::MAX);
    let copies = fans(positions.len(), &faces);
    let split_vertices = copies.iter().filter(|c| c.len() > 1).count();
    let mut faces = faces;
    // 2. One vertex per fan; the first fan keeps the original vertex.
    for (v, fan_list) in copies.iter().enumerate() {
        for fan in fan_list.iter().skip(1) {
            positions.push(positions[v]);
            origin.push(origin[v]);
            let id = (positions.len() - 1) as u32;
            for &c in fan {
                faces[(c / 3) as usize][(c % 3) as usize] = id;
            }
        }
    }
    // 3. Separate vertices that share a position (the copies, and rarely two edge splits that
    // land on the same point): each moves towards the centroid of its own ring.
    let mut fraction = pull;
    for _ in 0..4 {
        let groups = coincident(&positions);
        if groups.is_empty() {
            break;
        }
        let rings = ring_sums(positions.len(), &faces, &positions);
        for g in groups {
            for v in g {
                let (sum, n) = rings[v as usize];
                let p = positions[v as usize];
                positions[v as usize] = p + (sum / n.max(1) as f32 - p) * fraction;
            }
        }
        fraction *= 0.5;
    }
    if !coincident(&positions).is_empty() {
        return Err(PartsError::Topology(
            "vertices at one position could not be separated".into(),
        ));
    }
    Ok(Repaired {
        positions,
        faces,
        origin,
        stats: RepairStats {
            split_edges,
            split_vertices,
        },
    })
}

/// Positions with the edge-splitting vertices appended, the new faces, the number of split edges.
type EdgeSplit = (Vec<Vec3>, Vec<[u32; 3]>, usize);

/// The faces on one side of a four-face edge: the new vertex, the inside corner of the cell face
/// they wrap around (its two in-face coordinates), and the faces with the side on the edge.
struct Pair {
    vertex: usize,
    corner: [usize; 2],
    faces: Vec<(usize, usize)>,
}

/// Splits every four-face edge into two; see the module docs.
fn split_non_manifold_edges(
    raw: &RawSurface,
    inside: &impl Fn([usize; 3]) -> bool,
) -> Result<EdgeSplit, PartsError> {
    let faces = &raw.faces;
    let edges = Edges::build(faces);
    let mut positions = raw.positions.clone();
    // For each face and side, the vertex splitting that side (u32::MAX: none).
    let mut side_split = vec![[u32::MAX; 3]; faces.len()];
    let mut split = 0;
    for e in 0..edges.len() {
        match edges.valence(e) {
            2 => continue,
            4 => {}
            n => {
                return Err(PartsError::Topology(format!(
                    "an edge with {n} faces; surface nets gives 2 or 4"
                )));
            }
        }
        let [u, v] = edges.edges[e];
        let (cu, cv) = (raw.cells[u as usize], raw.cells[v as usize]);
        let axis = (0..3)
            .find(|&a| cu[a] != cv[a])
            .ok_or_else(|| PartsError::Topology("a four-face edge inside one cell".into()))?;
        let c1 = if cu[axis] < cv[axis] { cu } else { cv };
        let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
        let corner = |ob: usize, oc: usize| {
            let mut s = c1;
            s[axis] += 1;
            s[b] += ob;
            s[c] += oc;
            s
        };
        // Group the four faces by the inside corner of the cell face they wrap around.
        let mut groups: Vec<Pair> = Vec::with_capacity(2);
        for &h in edges.half_edges(e) {
            let f = (h / 3) as usize;
            let side = (h % 3) as usize;
            let w = faces[f][(side + 2) % 3];
            let cw = raw.cells[w as usize];
            let d = |a: usize| cw[a] as isize - c1[a] as isize;
            let pair = match (d(b), d(c)) {
                (0, -1) => [corner(0, 0), corner(1, 0)],
                (0, 1) => [corner(0, 1), corner(1, 1)],
                (-1, 0) => [corner(0, 0), corner(0, 1)],
                (1, 0) => [corner(1, 0), corner(1, 1)],
                _ => {
                    return Err(PartsError::Topology(
                        "a four-face edge whose faces do not leave along the cell face".into(),
                    ));
                }
            };
            let key = match (inside(pair[0]), inside(pair[1])) {
                (true, false) => pair[0],
                (false, true) => pair[1],
                _ => {
                    return Err(PartsError::Topology(
                        "a four-face edge on a cell face without alternating corners".into(),
                    ));
                }
            };
            let key = [key[b], key[c]];
            let g = match groups.iter().position(|g| g.corner == key) {
                Some(g) => g,
                None if groups.len() < 2 => {
                    groups.push(Pair {
                        vertex: 0,
                        corner: key,
                        faces: Vec::new(),
                    });
                    groups.len() - 1
                }
                None => {
                    return Err(PartsError::Topology(
                        "a four-face edge with three sides".into(),
                    ));
                }
            };
            groups[g].faces.push((f, side));
        }
        let mid = (positions[u as usize] + positions[v as usize]) * 0.5;
        if groups.len() != 2 {
            return Err(PartsError::Topology(
                "a four-face edge whose faces do not pair up".into(),
            ));
        }
        for g in &mut groups {
            if g.faces.len() != 2 {
                return Err(PartsError::Topology(
                    "a four-face edge whose faces do not pair up".into(),
                ));
            }
            let mut towards = Vec3::ZERO;
            for &(f, side) in &g.faces {
                towards += raw.positions[faces[f][(side + 2) % 3] as usize] * 0.5;
            }
            positions.push(mid * 0.5 + towards * 0.5);
            g.vertex = positions.len() - 1;
            for &(f, side) in &g.faces {
                side_split[f][side] = g.vertex as u32;
            }
        }
        split += 1;
    }
    if split == 0 {
        return Ok((positions, faces.clone(), 0));
    }
    let mut out = Vec::with_capacity(faces.len() + 4 * split);
    for (f, face) in faces.iter().enumerate() {
        let s = side_split[f];
        let count = s.iter().filter(|&&m| m != u32::MAX).count();
        match count {
            0 => out.push(*face),
            1 => {
                let i = (0..3).find(|&i| s[i] != u32::MAX).unwrap();
                let (a, b, c) = (face[i], face[(i + 1) % 3], face[(i + 2) % 3]);
                let m = s[i];
                out.push([a, m, c]);
                out.push([m, b, c]);
            }
            2 => {
                // Sides i and i + 1 share corner i + 1.
                let i = (0..3)
                    .find(|&i| s[i] != u32::MAX && s[(i + 1) % 3] != u32::MAX)
                    .unwrap();
                let (a, b, c) = (face[i], face[(i + 1) % 3], face[(i + 2) % 3]);
                let (m1, m2) = (s[i], s[(i + 1) % 3]);
                out.push([a, m1, c]);
                out.push([m1, b, m2]);
                out.push([m1, m2, c]);
            }
            _ => {
                return Err(PartsError::Topology(
                    "a face with three four-face edges".into(),
                ));
            }
        }
    }
    Ok((positions, out, split))
}

/// Groups the corners (`3 * face + i`) of every vertex into fans joined across two-face edges:
/// for each vertex, its fans (in order of their first corner).
pub(crate) fn fans(n: usize, faces: &[[u32; 3]]) -> Vec<Vec<Vec<u32>>> {
    let edges = Edges::build(faces);
    let mut uf = UnionFind::new(faces.len() * 3);
    let corner_of = |f: u32, v: u32| {
        faces[f as usize]
            .iter()
            .position(|&x| x == v)
            .map(|i| f * 3 + i as u32)
    };
    for e in 0..edges.len() {
        let h = edges.half_edges(e);
        if h.len() != 2 {
            continue;
        }
        let (f0, f1) = (h[0] / 3, h[1] / 3);
        let (a, b) = half_edge_ends(faces, h[0]);
        for v in [a, b] {
            if let (Some(x), Some(y)) = (corner_of(f0, v), corner_of(f1, v)) {
                uf.union(x, y);
            }
        }
    }
    let mut fans: Vec<Vec<Vec<u32>>> = vec![Vec::new(); n];
    let mut root_of: Vec<Vec<u32>> = vec![Vec::new(); n];
    for c in 0..(faces.len() * 3) as u32 {
        let v = faces[(c / 3) as usize][(c % 3) as usize] as usize;
        let r = uf.find(c);
        match root_of[v].iter().position(|&x| x == r) {
            Some(i) => fans[v][i].push(c),
            None => {
                root_of[v].push(r);
                fans[v].push(vec![c]);
            }
        }
    }
    fans
}

/// Groups of two or more vertices at exactly the same position (each group in index order, the
/// groups in order of their first vertex).
fn coincident(positions: &[Vec3]) -> Vec<Vec<u32>> {
    let mut order: Vec<u32> = (0..positions.len() as u32).collect();
    let key = |v: u32| positions[v as usize].to_array().map(f32::to_bits);
    order.sort_by_key(|&v| (key(v), v));
    let mut groups = Vec::new();
    let mut i = 0;
    while i < order.len() {
        let mut j = i + 1;
        while j < order.len() && key(order[j]) == key(order[i]) {
            j += 1;
        }
        if j - i > 1 {
            groups.push(order[i..j].to_vec());
        }
        i = j;
    }
    groups.sort_by_key(|g| g[0]);
    groups
}

/// For each vertex, the sum of the positions of the other corners of its faces and their count
/// (each ring vertex counted twice, which keeps the mean).
fn ring_sums(n: usize, faces: &[[u32; 3]], positions: &[Vec3]) -> Vec<(Vec3, u32)> {
    let mut out = vec![(Vec3::ZERO, 0u32); n];
    for f in faces {
        for i in 0..3 {
            let o = &mut out[f[i] as usize];
            o.0 += positions[f[(i + 1) % 3] as usize] + positions[f[(i + 2) % 3] as usize];
            o.1 += 2;
        }
    }
    out
}
