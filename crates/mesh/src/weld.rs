//! Welding: merging vertices that share a position (exactly, or within a tolerance).
//!
//! Triangle-soup formats (STL) store every corner separately, and OBJ readers split vertices at
//! texture seams, so a mesh must be welded before its topology means anything.
//!
//! Both welds are deterministic: the representative of a group is its lowest-index vertex, it keeps
//! its own position (no averaging), and new vertices are numbered in order of their representative.

use crate::Mesh;
use crate::topology::UnionFind;
use glam::Vec3;
use rayon::prelude::*;
use std::collections::HashMap;

/// The result of a weld: how old vertices map to new ones.
#[derive(Clone, Debug, PartialEq)]
pub struct WeldMap {
    /// For each old vertex, its new index.
    pub old_to_new: Vec<u32>,
    /// For each new vertex, the old vertex it was taken from (the group's representative).
    pub new_to_old: Vec<u32>,
}

impl WeldMap {
    /// How many vertices disappeared.
    pub fn merged(&self) -> usize {
        self.old_to_new.len() - self.new_to_old.len()
    }

    /// Builds the map from a representative per vertex (`rep[i] <= i`, `rep[rep[i]] == rep[i]`).
    fn from_representatives(rep: &[u32]) -> WeldMap {
        let mut old_to_new = vec![0u32; rep.len()];
        let mut new_to_old = Vec::new();
        for (i, &r) in rep.iter().enumerate() {
            if r as usize == i {
                old_to_new[i] = new_to_old.len() as u32;
                new_to_old.push(i as u32);
            } else {
                old_to_new[i] = old_to_new[r as usize];
            }
        }
        WeldMap {
            old_to_new,
            new_to_old,
        }
    }

    /// Applies the map to a mesh: positions and parts from representatives, faces renumbered
    /// (faces may become degenerate; [`crate::repair`] drops those).
    pub fn apply(&self, mesh: &Mesh) -> Mesh {
        Mesh {
            positions: self
                .new_to_old
                .iter()
                .map(|&o| mesh.positions[o as usize])
                .collect(),
            faces: mesh
                .faces
                .par_iter()
                .map(|f| f.map(|v| self.old_to_new[v as usize]))
                .collect(),
            parts: mesh.parts.as_ref().map(|p| crate::PartLabels {
                names: p.names.clone(),
                vertex_part: self
                    .new_to_old
                    .iter()
                    .map(|&o| p.vertex_part[o as usize])
                    .collect(),
            }),
        }
    }
}

#[inline]
fn bits(p: Vec3) -> [u32; 3] {
    // +0.0 and -0.0 are the same position.
    p.to_array().map(|c| if c == 0.0 { 0 } else { c.to_bits() })
}

/// Merges vertices with bit-identical positions (treating -0 as 0).
pub fn weld_exact_map(positions: &[Vec3]) -> WeldMap {
    let mut keyed: Vec<([u32; 3], u32)> = positions
        .par_iter()
        .enumerate()
        .map(|(i, &p)| (bits(p), i as u32))
        .collect();
    keyed.par_sort_unstable();
    let mut rep = vec![0u32; positions.len()];
    let mut start = 0;
    while start < keyed.len() {
        let mut end = start + 1;
        while end < keyed.len() && keyed[end].0 == keyed[start].0 {
            end += 1;
        }
        let first = keyed[start].1; // sorted by (key, index): the lowest index leads
        for &(_, i) in &keyed[start..end] {
            rep[i as usize] = first;
        }
        start = end;
    }
    WeldMap::from_representatives(&rep)
}

/// Merges vertices closer than `tolerance` (mm), transitively: two vertices end up together when a
/// chain of vertices, each within the tolerance of the next, joins them. `tolerance <= 0` welds
/// exact duplicates only.
pub fn weld_map(positions: &[Vec3], tolerance: f32) -> WeldMap {
    let exact = weld_exact_map(positions);
    if tolerance <= 0.0 || !tolerance.is_finite() {
        return exact;
    }
    // Cluster the distinct positions on a grid of cells one tolerance wide: a vertex can only be
    // within the tolerance of vertices in its own or the 26 neighbouring cells.
    let unique: Vec<Vec3> = exact
        .new_to_old
        .iter()
        .map(|&o| positions[o as usize])
        .collect();
    let cell = |p: Vec3| -> [i64; 3] { (p / tolerance).floor().to_array().map(|c| c as i64) };
    let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    for (i, &p) in unique.iter().enumerate() {
        grid.entry(cell(p)).or_default().push(i as u32);
    }
    let tol2 = tolerance * tolerance;
    let mut uf = UnionFind::new(unique.len());
    for (i, &p) in unique.iter().enumerate() {
        let c = cell(p);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    if let Some(list) = grid.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) {
                        for &j in list {
                            if (j as usize) < i && unique[j as usize].distance_squared(p) <= tol2 {
                                uf.union(i as u32, j);
                            }
                        }
                    }
                }
            }
        }
    }
    // Representative of each unique point = lowest unique index in its set, which maps back to
    // the lowest original index because unique points are numbered by first occurrence.
    let (labels, _) = uf.labels();
    let mut first_of_label = vec![u32::MAX; unique.len()];
    let mut rep = vec![0u32; positions.len()];
    for (u, &l) in labels.iter().enumerate() {
        if first_of_label[l as usize] == u32::MAX {
            first_of_label[l as usize] = exact.new_to_old[u];
        }
    }
    for (i, &u) in exact.old_to_new.iter().enumerate() {
        rep[i] = first_of_label[labels[u as usize] as usize];
    }
    WeldMap::from_representatives(&rep)
}

/// Welds a mesh within `tolerance` mm (0 = exact duplicates only).
pub fn weld(mesh: &Mesh, tolerance: f32) -> (Mesh, WeldMap) {
    let map = weld_map(&mesh.positions, tolerance);
    (map.apply(mesh), map)
}

/// The median length of the mesh's face sides (each face's three), mm; `None` without faces. The
/// scale a weld tolerance should stay far below: one near it merges real vertices, not duplicates.
pub fn median_edge_length(mesh: &Mesh) -> Option<f32> {
    let p = &mesh.positions;
    let mut lengths: Vec<f32> = mesh
        .faces
        .iter()
        .flat_map(|f| (0..3).map(move |k| p[f[k] as usize].distance(p[f[(k + 1) % 3] as usize])))
        .collect();
    if lengths.is_empty() {
        return None;
    }
    let mid = lengths.len() / 2;
    Some(*lengths.select_nth_unstable_by(mid, f32::total_cmp).1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_weld_merges_identical_and_signed_zero() {
        let p = vec![
            Vec3::new(0.0, 1.0, 2.0),
            Vec3::new(-0.0, 1.0, 2.0),
            Vec3::X,
            Vec3::new(0.0, 1.0, 2.0),
        ];
        let w = weld_exact_map(&p);
        assert_eq!(w.old_to_new, vec![0, 0, 1, 0]);
        assert_eq!(w.new_to_old, vec![0, 2]);
        assert_eq!(w.merged(), 2);
    }

    #[test]
    fn tolerance_weld_is_transitive_and_keeps_representative_position() {
        let p = vec![
            Vec3::ZERO,
            Vec3::new(0.009, 0.0, 0.0),
            Vec3::new(0.018, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
        ];
        let w = weld_map(&p, 0.01);
        assert_eq!(w.old_to_new, vec![0, 0, 0, 1]);
        assert_eq!(w.new_to_old, vec![0, 3]);
    }

    #[test]
    fn tolerance_weld_crosses_cell_borders() {
        // 0.0999 and 0.1001 fall in different 0.01-wide cells but are 0.0002 apart.
        let p = vec![Vec3::splat(0.0999), Vec3::splat(0.1001)];
        assert_eq!(weld_map(&p, 0.01).new_to_old.len(), 1);
    }

    #[test]
    fn median_edge_length_of_a_triangle_and_of_nothing() {
        let m = Mesh::new(
            vec![
                Vec3::ZERO,
                Vec3::new(3.0, 0.0, 0.0),
                Vec3::new(0.0, 4.0, 0.0),
            ],
            vec![[0, 1, 2]],
            None,
        )
        .unwrap();
        assert_eq!(median_edge_length(&m), Some(4.0));
        assert_eq!(median_edge_length(&Mesh::default()), None);
    }
}
