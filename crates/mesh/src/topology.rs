//! Derived connectivity: edge-face incidence, vertex one-rings and vertex-face incidence.
//!
//! All three are compressed sparse rows (an offsets array and a flat array), built in O(n log n)
//! from the face list alone and never stored inside [`crate::Mesh`].

use rayon::prelude::*;

/// A half-edge id: `3 * face + corner`, the directed edge from corner `corner` to the next corner.
pub type HalfEdge = u32;

#[inline]
pub fn half_edge_face(h: HalfEdge) -> u32 {
    h / 3
}

/// The directed endpoints (from, to) of half-edge `h`.
#[inline]
pub fn half_edge_ends(faces: &[[u32; 3]], h: HalfEdge) -> (u32, u32) {
    let f = &faces[(h / 3) as usize];
    let i = (h % 3) as usize;
    (f[i], f[(i + 1) % 3])
}

/// Undirected edges and the half-edges (hence faces) on each.
#[derive(Clone, Debug)]
pub struct Edges {
    /// Unique undirected edges `[lo, hi]`, sorted; `lo == hi` for an edge of a degenerate face.
    pub edges: Vec<[u32; 2]>,
    /// For each face, the edge index of its half-edge from corner i to corner i+1.
    pub face_edges: Vec<[u32; 3]>,
    offsets: Vec<u32>,
    half_edges: Vec<HalfEdge>,
}

impl Edges {
    /// Builds the edge table of a face list.
    pub fn build(faces: &[[u32; 3]]) -> Edges {
        let mut keyed: Vec<(u64, HalfEdge)> = faces
            .par_iter()
            .enumerate()
            .flat_map_iter(|(f, face)| {
                (0..3).map(move |i| {
                    let (a, b) = (face[i], face[(i + 1) % 3]);
                    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
                    (((lo as u64) << 32) | hi as u64, (3 * f + i) as u32)
                })
            })
            .collect();
        keyed.par_sort_unstable();
        let mut edges = Vec::with_capacity(keyed.len() / 2 + 1);
        let mut offsets = Vec::with_capacity(keyed.len() / 2 + 2);
        let mut face_edges = vec![[0u32; 3]; faces.len()];
        let mut half_edges = Vec::with_capacity(keyed.len());
        let mut last = u64::MAX;
        for &(key, h) in &keyed {
            if key != last {
                offsets.push(half_edges.len() as u32);
                edges.push([(key >> 32) as u32, key as u32]);
                last = key;
            }
            face_edges[(h / 3) as usize][(h % 3) as usize] = (edges.len() - 1) as u32;
            half_edges.push(h);
        }
        offsets.push(half_edges.len() as u32);
        Edges {
            edges,
            face_edges,
            offsets,
            half_edges,
        }
    }

    pub fn len(&self) -> usize {
        self.edges.len()
    }

    pub fn is_empty(&self) -> bool {
        self.edges.is_empty()
    }

    /// The half-edges on edge `e`, in increasing order.
    #[inline]
    pub fn half_edges(&self, e: usize) -> &[HalfEdge] {
        &self.half_edges[self.offsets[e] as usize..self.offsets[e + 1] as usize]
    }

    /// How many face sides lie on edge `e`.
    #[inline]
    pub fn valence(&self, e: usize) -> usize {
        (self.offsets[e + 1] - self.offsets[e]) as usize
    }

    /// The faces on edge `e` (a face appears twice if two of its sides lie on the edge).
    pub fn faces(&self, e: usize) -> impl Iterator<Item = u32> + '_ {
        self.half_edges(e).iter().map(|&h| h / 3)
    }

    pub fn is_degenerate(&self, e: usize) -> bool {
        self.edges[e][0] == self.edges[e][1]
    }

    pub fn is_boundary(&self, e: usize) -> bool {
        self.valence(e) == 1
    }

    /// Edges with more than two face sides on them.
    pub fn is_non_manifold(&self, e: usize) -> bool {
        self.valence(e) > 2
    }

    /// For a two-sided edge: whether its two faces traverse it in opposite directions.
    pub fn is_consistent(&self, faces: &[[u32; 3]], e: usize) -> bool {
        let h = self.half_edges(e);
        h.len() == 2 && half_edge_ends(faces, h[0]).0 != half_edge_ends(faces, h[1]).0
    }
}

/// Compressed rows: for each row (vertex), a slice of u32 values.
#[derive(Clone, Debug, Default)]
pub struct Rows {
    offsets: Vec<u32>,
    values: Vec<u32>,
}

impl Rows {
    /// Builds rows from (row, value) pairs; values in a row keep their input order.
    pub fn from_pairs(rows: usize, pairs: impl Iterator<Item = (u32, u32)> + Clone) -> Rows {
        let mut offsets = vec![0u32; rows + 1];
        for (r, _) in pairs.clone() {
            offsets[r as usize + 1] += 1;
        }
        for i in 0..rows {
            offsets[i + 1] += offsets[i];
        }
        let mut fill = offsets.clone();
        let mut values = vec![0u32; offsets[rows] as usize];
        for (r, v) in pairs {
            values[fill[r as usize] as usize] = v;
            fill[r as usize] += 1;
        }
        Rows { offsets, values }
    }

    #[inline]
    pub fn row(&self, r: usize) -> &[u32] {
        &self.values[self.span(r)]
    }

    /// Where row `r` lies among all rows' values (for data kept beside them, one per value).
    #[inline]
    pub fn span(&self, r: usize) -> std::ops::Range<usize> {
        self.offsets[r] as usize..self.offsets[r + 1] as usize
    }

    /// The number of values in all rows.
    pub fn value_count(&self) -> usize {
        self.values.len()
    }

    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The one-ring of every vertex: its distinct edge neighbours in increasing order.
pub fn vertex_rings(vertex_count: usize, edges: &Edges) -> Rows {
    let it = edges
        .edges
        .iter()
        .filter(|e| e[0] != e[1])
        .flat_map(|&[a, b]| [(a, b), (b, a)]);
    let mut rows = Rows::from_pairs(vertex_count, it);
    for r in 0..vertex_count {
        let (s, e) = (rows.offsets[r] as usize, rows.offsets[r + 1] as usize);
        rows.values[s..e].sort_unstable();
    }
    rows
}

/// The faces around every vertex, in increasing face order.
pub fn vertex_faces(vertex_count: usize, faces: &[[u32; 3]]) -> Rows {
    let it = faces.iter().enumerate().flat_map(|(f, face)| {
        let mut corners = [
            (face[0], f as u32),
            (face[1], f as u32),
            (face[2], f as u32),
        ];
        // A repeated index lists the face once for that vertex.
        if face[1] == face[0] {
            corners[1].0 = u32::MAX;
        }
        if face[2] == face[0] || face[2] == face[1] {
            corners[2].0 = u32::MAX;
        }
        corners.into_iter().filter(|c| c.0 != u32::MAX)
    });
    Rows::from_pairs(vertex_count, it)
}

/// Union-find with path halving and union by index (deterministic: the smaller root wins).
#[derive(Clone, Debug)]
pub struct UnionFind {
    parent: Vec<u32>,
}

impl UnionFind {
    pub fn new(n: usize) -> UnionFind {
        UnionFind {
            parent: (0..n as u32).collect(),
        }
    }

    pub fn find(&mut self, mut x: u32) -> u32 {
        while self.parent[x as usize] != x {
            let p = self.parent[self.parent[x as usize] as usize];
            self.parent[x as usize] = p;
            x = p;
        }
        x
    }

    pub fn union(&mut self, a: u32, b: u32) -> bool {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra == rb {
            return false;
        }
        let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
        self.parent[hi as usize] = lo;
        true
    }

    /// Dense labels 0..k in order of first appearance, and k.
    pub fn labels(&mut self) -> (Vec<u32>, usize) {
        let n = self.parent.len();
        let mut map = vec![u32::MAX; n];
        let mut out = vec![0u32; n];
        let mut k = 0u32;
        for i in 0..n as u32 {
            let r = self.find(i);
            if map[r as usize] == u32::MAX {
                map[r as usize] = k;
                k += 1;
            }
            out[i as usize] = map[r as usize];
        }
        (out, k as usize)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two triangles sharing edge 1-2, plus a dangling third on edge 1-2 (non-manifold).
    #[test]
    fn edges_count_faces_per_edge() {
        let faces = [[0, 1, 2], [2, 1, 3], [1, 2, 4]];
        let e = Edges::build(&faces);
        let shared = e.edges.iter().position(|&x| x == [1, 2]).unwrap();
        assert_eq!(e.valence(shared), 3);
        assert!(e.is_non_manifold(shared));
        let boundary = (0..e.len()).filter(|&i| e.is_boundary(i)).count();
        assert_eq!(boundary, 6);
        for (f, fe) in e.face_edges.iter().enumerate() {
            for i in 0..3 {
                let [a, b] = e.edges[fe[i] as usize];
                let (x, y) = (faces[f][i], faces[f][(i + 1) % 3]);
                assert!((a, b) == (x.min(y), x.max(y)));
            }
        }
    }

    #[test]
    fn rings_are_sorted_neighbours() {
        let faces = [[0, 1, 2], [0, 2, 3]];
        let e = Edges::build(&faces);
        let r = vertex_rings(4, &e);
        assert_eq!(r.row(0), &[1, 2, 3]);
        assert_eq!(r.row(1), &[0, 2]);
        let vf = vertex_faces(4, &faces);
        assert_eq!(vf.row(2), &[0, 1]);
    }
}
