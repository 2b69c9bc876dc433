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
//! 2. [`pinched`]: every vertex whose faces form several fans becomes one vertex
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
    let edges = Edges::build(&faces);
    let copies = pinched(positions.len(), &faces, &edges);
    let split_vertices = copies.len();
    let mut faces = faces;
    // 2. One vertex per fan; the first fan keeps the original vertex.
    for (v, fan_list) in &copies {
        for fan in fan_list.iter().skip(1) {
            positions.push(positions[*v as usize]);
            origin.push(origin[*v as usize]);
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

/// For each corner (`3 * face + i`), a representative of its fan: corners around one vertex are
/// joined across every edge with exactly two faces.
pub(crate) fn fan_roots(faces: &[[u32; 3]], edges: &Edges) -> Vec<u32> {
    let mut uf = UnionFind::new(faces.len() * 3);
    let next = |h: u32| 3 * (h / 3) + (h % 3 + 1) % 3;
    for e in 0..edges.len() {
        let h = edges.half_edges(e);
        if h.len() != 2 || edges.is_degenerate(e) {
            continue;
        }
        let (h0, h1) = (h[0], h[1]);
        // A half-edge's start corner sits at its first end, the next corner at its second.
        if half_edge_ends(faces, h0).0 == half_edge_ends(faces, h1).0 {
            uf.union(h0, h1);
            uf.union(next(h0), next(h1));
        } else {
            uf.union(h0, next(h1));
            uf.union(next(h0), h1);
        }
    }
    (0..(faces.len() * 3) as u32).map(|c| uf.find(c)).collect()
}

/// The vertices whose corners form more than one fan, each with its fans (lists of corners, in
/// order of their first corner).
pub(crate) fn pinched(n: usize, faces: &[[u32; 3]], edges: &Edges) -> Vec<(u32, Vec<Vec<u32>>)> {
    let roots = fan_roots(faces, edges);
    let vertex = |c: usize| faces[c / 3][c % 3] as usize;
    let mut first = vec![u32::MAX; n];
    let mut multi = vec![false; n];
    for (c, &r) in roots.iter().enumerate() {
        let v = vertex(c);
        if first[v] == u32::MAX {
            first[v] = r;
        } else if first[v] != r {
            multi[v] = true;
        }
    }
    let mut out: Vec<(u32, Vec<Vec<u32>>)> = Vec::new();
    let mut slot = vec![usize::MAX; n];
    for (c, &r) in roots.iter().enumerate() {
        let v = vertex(c);
        if !multi[v] {
            continue;
        }
        if slot[v] == usize::MAX {
            slot[v] = out.len();
            out.push((v as u32, Vec::new()));
        }
        let fans = &mut out[slot[v]].1;
        match fans
            .iter()
            .position(|f: &Vec<u32>| roots[f[0] as usize] == r)
        {
            Some(i) => fans[i].push(c as u32),
            None => fans.push(vec![c as u32]),
        }
    }
    out.sort_by_key(|x| x.0);
    out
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
