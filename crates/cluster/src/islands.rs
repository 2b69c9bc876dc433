//! Spatial clean-up of clusters: small surface islands join a neighbouring cluster.
//!
//! An island is a set of vertices with the same cluster label connected by mesh edges. One whose
//! area (the sum of its barycentric vertex areas) is below the minimum takes the label of the
//! neighbouring cluster it shares the most edges with (ties: the cluster with the nearer label,
//! then the lower one). Rounds repeat until no island is too small; inside a round islands are
//! merged from the smallest up, skipping any that touch an island already changed in that round,
//! so two small neighbours never swap labels.

use mesh::Mesh;
use mesh::normals::vertex_areas;
use mesh::topology::{Edges, UnionFind, vertex_rings};

/// How small an island may be.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MinArea {
    /// A fraction of the total surface area.
    Fraction(f64),
    /// An absolute area in mm².
    Mm2(f64),
}

/// Settings for [`merge_small_islands`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IslandOptions {
    /// Islands below this area are merged. Default: 1% of the surface area.
    pub min_area: MinArea,
    /// At most this many rounds. Default 64.
    pub max_rounds: usize,
}

impl Default for IslandOptions {
    fn default() -> Self {
        IslandOptions {
            min_area: MinArea::Fraction(0.01),
            max_rounds: 64,
        }
    }
}

/// What the clean-up did.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct IslandReport {
    pub islands_before: usize,
    pub islands_after: usize,
    pub merged: usize,
    pub rounds: usize,
}

struct Islands {
    of_vertex: Vec<u32>,
    area: Vec<f64>,
    label: Vec<u32>,
}

fn find_islands(labels: &[u32], rings: &mesh::topology::Rows, areas: &[f64]) -> Islands {
    let n = labels.len();
    let mut uf = UnionFind::new(n);
    for v in 0..n {
        for &u in rings.row(v) {
            if labels[u as usize] == labels[v] {
                uf.union(v as u32, u);
            }
        }
    }
    let (of_vertex, count) = uf.labels();
    let mut area = vec![0.0; count];
    let mut label = vec![0; count];
    for v in 0..n {
        area[of_vertex[v] as usize] += areas[v];
        label[of_vertex[v] as usize] = labels[v];
    }
    Islands {
        of_vertex,
        area,
        label,
    }
}

/// Relabels small islands in place; see the module docs.
pub fn merge_small_islands(
    mesh: &Mesh,
    labels: &mut [u32],
    options: &IslandOptions,
) -> IslandReport {
    assert_eq!(labels.len(), mesh.positions.len(), "one label per vertex");
    let edges = Edges::build(&mesh.faces);
    let rings = vertex_rings(mesh.positions.len(), &edges);
    let areas = vertex_areas(mesh);
    let total: f64 = areas.iter().sum();
    let min_area = match options.min_area {
        MinArea::Fraction(f) => f * total,
        MinArea::Mm2(a) => a,
    };
    let mut report = IslandReport::default();
    for round in 0..options.max_rounds {
        let islands = find_islands(labels, &rings, &areas);
        if round == 0 {
            report.islands_before = islands.area.len();
        }
        let mut small: Vec<u32> = (0..islands.area.len() as u32)
            .filter(|&i| islands.area[i as usize] < min_area)
            .collect();
        small.sort_by(|&a, &b| {
            islands.area[a as usize]
                .total_cmp(&islands.area[b as usize])
                .then(a.cmp(&b))
        });
        // Vertices of each island.
        let mut members: Vec<Vec<u32>> = vec![Vec::new(); islands.area.len()];
        for (v, &i) in islands.of_vertex.iter().enumerate() {
            members[i as usize].push(v as u32);
        }
        let mut changed = vec![false; islands.area.len()];
        let mut merged_now = 0;
        for &isl in &small {
            let own = islands.label[isl as usize];
            let mut counts: Vec<(u32, usize)> = Vec::new();
            let mut touches_changed = false;
            for &v in &members[isl as usize] {
                for &u in rings.row(v as usize) {
                    let other = islands.of_vertex[u as usize];
                    if other == isl {
                        continue;
                    }
                    touches_changed |= changed[other as usize];
                    let l = labels[u as usize];
                    match counts.iter_mut().find(|c| c.0 == l) {
                        Some(c) => c.1 += 1,
                        None => counts.push((l, 1)),
                    }
                }
            }
            if counts.is_empty() || touches_changed {
                continue;
            }
            let best = counts
                .iter()
                .max_by(|a, b| {
                    a.1.cmp(&b.1)
                        .then_with(|| own.abs_diff(b.0).cmp(&own.abs_diff(a.0)))
                        .then_with(|| b.0.cmp(&a.0))
                })
                .unwrap()
                .0;
            for &v in &members[isl as usize] {
                labels[v as usize] = best;
            }
            changed[isl as usize] = true;
            merged_now += 1;
        }
        report.rounds = round + 1;
        report.merged += merged_now;
        if merged_now == 0 {
            report.islands_after = islands.area.len();
            return report;
        }
    }
    report.islands_after = find_islands(labels, &rings, &areas).area.len();
    report
}

/// One label per face from per-vertex labels: the label two or three corners share, else the
/// highest of the three (the more salient material wins a contested face).
pub fn face_labels(faces: &[[u32; 3]], vertex_labels: &[u32]) -> Vec<u32> {
    faces
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|v| vertex_labels[v as usize]);
            if a == b || a == c {
                a
            } else if b == c {
                b
            } else {
                a.max(b).max(c)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// An n x n grid of unit squares in the plane.
    fn grid(n: usize) -> Mesh {
        let mut positions = Vec::new();
        for i in 0..=n {
            for j in 0..=n {
                positions.push(Vec3::new(i as f32, j as f32, 0.0));
            }
        }
        let id = |i: usize, j: usize| (i * (n + 1) + j) as u32;
        let mut faces = Vec::new();
        for i in 0..n {
            for j in 0..n {
                faces.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                faces.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        Mesh::new(positions, faces, None).unwrap()
    }

    #[test]
    fn a_single_vertex_island_joins_its_surroundings() {
        let m = grid(10);
        let mut labels = vec![0u32; m.positions.len()];
        labels[5 * 11 + 5] = 2;
        let r = merge_small_islands(&m, &mut labels, &IslandOptions::default());
        assert!(labels.iter().all(|&l| l == 0));
        assert_eq!((r.islands_before, r.islands_after, r.merged), (2, 1, 1));
    }

    #[test]
    fn large_islands_stay() {
        let m = grid(10);
        let mut labels: Vec<u32> = (0..m.positions.len())
            .map(|v| u32::from(v / 11 >= 5))
            .collect();
        let before = labels.clone();
        merge_small_islands(&m, &mut labels, &IslandOptions::default());
        assert_eq!(labels, before);
    }

    #[test]
    fn face_labels_take_the_majority() {
        assert_eq!(
            face_labels(&[[0, 1, 2], [0, 1, 3]], &[1, 1, 0, 2]),
            vec![1, 1]
        );
        assert_eq!(face_labels(&[[0, 2, 3]], &[1, 1, 0, 2]), vec![2]);
    }
}
