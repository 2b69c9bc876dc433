//! Mesh repair: weld, remove degenerate and duplicate faces, orient every component consistently
//! and outward. Voxelizing and unfolding depend on the result being clean.

use crate::Mesh;
use crate::components::connected_components;
use crate::normals::face_height;
use crate::topology::{Edges, UnionFind, half_edge_ends};
use crate::volume::signed_volume_of;
use crate::{bounding_box, weld};
use std::collections::{HashMap, HashSet, VecDeque};

/// Settings for [`repair_mesh`].
#[derive(Clone, Debug)]
pub struct RepairOptions {
    /// Vertices closer than this are merged, in mm. Default 0.001 mm (1 µm).
    pub weld_tolerance_mm: f32,
    /// A face is degenerate when its smallest height is below this ratio times the bounding-box
    /// diagonal. Default 1e-7 (as [`crate::check::CheckOptions`]).
    pub degenerate_height_ratio: f64,
    /// Reorient faces so each component is consistently wound. Default true.
    pub orient: bool,
    /// Flip components whose signed volume is negative so normals point outward. Default true.
    pub outward: bool,
}

impl Default for RepairOptions {
    fn default() -> Self {
        RepairOptions {
            weld_tolerance_mm: 1e-3,
            degenerate_height_ratio: 1e-7,
            orient: true,
            outward: true,
        }
    }
}

/// What [`repair_mesh`] changed.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct RepairReport {
    pub welded_vertices: usize,
    pub dropped_collapsed_faces: usize,
    /// Zero-area faces removed by flipping their longest edge with the neighbouring face, which
    /// keeps a closed surface closed.
    pub flipped_zero_area_faces: usize,
    /// Zero-area faces that could not be flipped away and were dropped (this can open the surface).
    pub dropped_zero_area_faces: usize,
    pub dropped_duplicate_faces: usize,
    pub removed_unreferenced_vertices: usize,
    /// Faces whose winding was reversed to agree with their neighbours.
    pub reoriented_faces: usize,
    /// Components turned inside out because their signed volume was negative.
    pub inverted_components: usize,
}

/// Repairs a mesh; see [`RepairOptions`]. The stages run in this order: weld, drop collapsed faces,
/// flip away zero-area faces, drop duplicate faces, drop unreferenced vertices, orient, outward.
pub fn repair_mesh(mesh: &Mesh, options: &RepairOptions) -> (Mesh, RepairReport) {
    let mut report = RepairReport::default();
    let (mut m, map) = weld::weld(mesh, options.weld_tolerance_mm);
    report.welded_vertices = map.merged();

    let before = m.faces.len();
    m.faces
        .retain(|f| f[0] != f[1] && f[1] != f[2] && f[0] != f[2]);
    report.dropped_collapsed_faces = before - m.faces.len();

    let eps = options.degenerate_height_ratio * bounding_box(&m.positions).diagonal() as f64;
    let (flipped, dropped) = remove_zero_area_faces(&mut m, eps);
    report.flipped_zero_area_faces = flipped;
    report.dropped_zero_area_faces = dropped;

    let before = m.faces.len();
    m.faces = drop_duplicate_faces(&m.faces);
    report.dropped_duplicate_faces = before - m.faces.len();

    let before = m.positions.len();
    m.remove_unreferenced();
    report.removed_unreferenced_vertices = before - m.positions.len();

    if options.orient {
        report.reoriented_faces = orient_consistently(&mut m.faces);
    }
    if options.outward {
        report.inverted_components = orient_outward(&mut m);
    }
    (m, report)
}

/// Removes zero-area faces (smallest height below `eps` mm). For each one, the longest edge is flipped with the
/// face across it: the vertex opposite the longest edge of a flat triangle lies on that edge, so
/// the two new faces cover the same surface and the mesh stays closed. Faces that cannot be flipped
/// (the longest edge is not shared by exactly two faces, or the new edge exists already) are
/// dropped. Returns (flipped, dropped).
fn remove_zero_area_faces(m: &mut Mesh, eps: f64) -> (usize, usize) {
    let area = |m: &Mesh, f: usize| face_height(m, f);
    let mut flipped = 0;
    for _round in 0..8 {
        let bad: Vec<usize> = (0..m.faces.len()).filter(|&f| area(m, f) < eps).collect();
        if bad.is_empty() {
            return (flipped, 0);
        }
        let mut edge_faces: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
        for (f, face) in m.faces.iter().enumerate() {
            for i in 0..3 {
                let (a, b) = (face[i], face[(i + 1) % 3]);
                edge_faces.entry((a.min(b), a.max(b))).or_default().push(f);
            }
        }
        let mut touched = HashSet::new();
        let mut progress = false;
        for f in bad {
            if touched.contains(&f) {
                continue;
            }
            let face = m.faces[f];
            // The longest edge, from corner i to i+1; the opposite corner is i+2.
            let len = |i: usize| {
                m.positions[face[i] as usize]
                    .distance_squared(m.positions[face[(i + 1) % 3] as usize])
            };
            let i = (0..3).max_by(|&x, &y| len(x).total_cmp(&len(y))).unwrap();
            let (a, b, c) = (face[i], face[(i + 1) % 3], face[(i + 2) % 3]);
            let Some(list) = edge_faces.get(&(a.min(b), a.max(b))) else {
                continue;
            };
            if list.len() != 2 {
                continue;
            }
            let g = if list[0] == f { list[1] } else { list[0] };
            if touched.contains(&g) {
                continue;
            }
            let other = m.faces[g];
            // g must traverse b -> a (consistent winding) and its third vertex d.
            let Some(j) = (0..3).find(|&j| other[j] == b && other[(j + 1) % 3] == a) else {
                continue;
            };
            let d = other[(j + 2) % 3];
            if d == c || edge_faces.contains_key(&(c.min(d), c.max(d))) {
                continue;
            }
            // Quad a-c... : faces (a, b, c) and (b, a, d) become (c, a, d) and (c, d, b).
            m.faces[f] = [c, a, d];
            m.faces[g] = [c, d, b];
            touched.insert(f);
            touched.insert(g);
            flipped += 1;
            progress = true;
        }
        if !progress {
            break;
        }
    }
    let before = m.faces.len();
    let keep: Vec<bool> = (0..m.faces.len()).map(|f| area(m, f) >= eps).collect();
    let mut it = keep.iter();
    m.faces.retain(|_| *it.next().unwrap());
    (flipped, before - m.faces.len())
}

/// Removes duplicate faces (the same three vertices). Copies with the same winding are dropped
/// but the first; a pair with opposite windings is an internal wall between two shells (or a
/// zero-thickness fin) and both faces go, which joins the shells into one closed surface.
pub fn drop_duplicate_faces(faces: &[[u32; 3]]) -> Vec<[u32; 3]> {
    // Canonical form: rotate so the smallest index comes first; the winding is then the order of
    // the other two.
    let canon = |f: &[u32; 3]| {
        let i = (0..3).min_by_key(|&i| f[i]).unwrap();
        let r = [f[i], f[(i + 1) % 3], f[(i + 2) % 3]];
        if r[1] < r[2] {
            ([r[0], r[1], r[2]], true)
        } else {
            ([r[0], r[2], r[1]], false)
        }
    };
    let mut groups: HashMap<[u32; 3], (u32, u32)> = HashMap::with_capacity(faces.len());
    for f in faces {
        let (key, positive) = canon(f);
        let g = groups.entry(key).or_insert((0, 0));
        if positive { g.0 += 1 } else { g.1 += 1 }
    }
    // Keep |positive - negative| copies (at most one), with the majority's winding: the first
    // face of that winding in input order.
    let mut emitted: HashSet<[u32; 3]> = HashSet::new();
    let mut out = Vec::with_capacity(faces.len());
    for f in faces {
        let (key, positive) = canon(f);
        let (p, n) = groups[&key];
        if p == n || (p > n) != positive {
            continue;
        }
        if emitted.insert(key) {
            out.push(*f);
        }
    }
    out
}

/// Makes the winding of each orientable patch agree with its lowest-numbered face, walking across
/// edges shared by exactly two faces. Returns how many faces were reversed.
pub fn orient_consistently(faces: &mut [[u32; 3]]) -> usize {
    let edges = Edges::build(faces);
    let n = faces.len();
    let mut visited = vec![false; n];
    let mut flip = vec![false; n];
    let mut queue = VecDeque::new();
    for start in 0..n {
        if visited[start] {
            continue;
        }
        visited[start] = true;
        queue.push_back(start as u32);
        while let Some(f) = queue.pop_front() {
            for i in 0..3 {
                let e = edges.face_edges[f as usize][i] as usize;
                let h = edges.half_edges(e);
                if h.len() != 2 || edges.is_degenerate(e) {
                    continue;
                }
                let (mine, theirs) = if h[0] / 3 == f {
                    (h[0], h[1])
                } else {
                    (h[1], h[0])
                };
                let g = theirs / 3;
                if g == f || visited[g as usize] {
                    continue;
                }
                // Same direction along the shared edge means opposite windings, unless exactly
                // one of the two faces is (to be) flipped.
                let same = half_edge_ends(faces, mine).0 == half_edge_ends(faces, theirs).0;
                flip[g as usize] = flip[f as usize] ^ same;
                visited[g as usize] = true;
                queue.push_back(g);
            }
        }
    }
    let mut count = 0;
    for (f, face) in faces.iter_mut().enumerate() {
        if flip[f] {
            face.swap(1, 2);
            count += 1;
        }
    }
    count
}

/// Flips every connected component whose signed volume is negative. Returns how many were flipped.
pub fn orient_outward(m: &mut Mesh) -> usize {
    let edges = Edges::build(&m.faces);
    let comps = connected_components(&m.faces, &edges);
    let mut flipped = 0;
    for list in comps.faces() {
        if signed_volume_of(m, &list) < 0.0 {
            for &f in &list {
                m.faces[f as usize].swap(1, 2);
            }
            flipped += 1;
        }
    }
    flipped
}

/// Splits vertices whose faces form several fans into one vertex per fan, so every vertex is
/// manifold. Returns how many vertices were added.
pub fn split_non_manifold_vertices(m: &mut Mesh) -> usize {
    let edges = Edges::build(&m.faces);
    let faces = m.faces.clone();
    let mut uf = UnionFind::new(faces.len() * 3);
    let corner = |f: u32, v: u32| {
        faces[f as usize]
            .iter()
            .position(|&x| x == v)
            .map(|i| f * 3 + i as u32)
    };
    for e in 0..edges.len() {
        if edges.is_degenerate(e) || edges.valence(e) != 2 {
            continue;
        }
        let h = edges.half_edges(e);
        let (f0, f1) = (h[0] / 3, h[1] / 3);
        for v in edges.edges[e] {
            if let (Some(a), Some(b)) = (corner(f0, v), corner(f1, v)) {
                uf.union(a, b);
            }
        }
    }
    let mut first_root: Vec<u32> = vec![u32::MAX; m.positions.len()];
    let mut extra: HashMap<u32, u32> = HashMap::new();
    let before = m.positions.len();
    for f in 0..faces.len() {
        for i in 0..3 {
            let v = faces[f][i];
            let r = uf.find((f * 3 + i) as u32);
            if first_root[v as usize] == u32::MAX {
                first_root[v as usize] = r;
            } else if first_root[v as usize] != r {
                let nv = *extra.entry(r).or_insert_with(|| {
                    m.positions.push(m.positions[v as usize]);
                    if let Some(p) = &mut m.parts {
                        p.vertex_part.push(p.vertex_part[v as usize]);
                    }
                    (m.positions.len() - 1) as u32
                });
                m.faces[f][i] = nv;
            }
        }
    }
    m.positions.len() - before
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::{CheckOptions, check_mesh};
    use glam::Vec3;

    fn cube_soup() -> Mesh {
        // A unit cube as 12 separate triangles (36 vertices), some flipped.
        let c = [
            [0, 0, 0],
            [1, 0, 0],
            [1, 1, 0],
            [0, 1, 0],
            [0, 0, 1],
            [1, 0, 1],
            [1, 1, 1],
            [0, 1, 1],
        ];
        let quads = [
            [0, 3, 2, 1],
            [4, 5, 6, 7],
            [0, 1, 5, 4],
            [2, 3, 7, 6],
            [1, 2, 6, 5],
            [0, 4, 7, 3],
        ];
        let mut positions = Vec::new();
        let mut faces = Vec::new();
        for (qi, q) in quads.iter().enumerate() {
            for (ti, t) in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]].iter().enumerate() {
                let base = positions.len() as u32;
                for &v in t {
                    let p = c[v];
                    positions.push(Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32));
                }
                let flip = (qi + ti) % 3 == 0;
                faces.push(if flip {
                    [base, base + 2, base + 1]
                } else {
                    [base, base + 1, base + 2]
                });
            }
        }
        Mesh::new(positions, faces, None).unwrap()
    }

    #[test]
    fn repair_welds_orients_and_points_outward() {
        let (m, r) = repair_mesh(&cube_soup(), &RepairOptions::default());
        assert_eq!(m.positions.len(), 8);
        assert_eq!(r.welded_vertices, 28);
        assert!(r.reoriented_faces > 0 || r.inverted_components > 0);
        let c = check_mesh(&m, &CheckOptions::default());
        assert!(c.watertight, "{c}");
        assert!((c.volume_mm3 - 1.0).abs() < 1e-6);
    }

    #[test]
    fn inside_out_cube_is_inverted() {
        let (mut m, _) = repair_mesh(&cube_soup(), &RepairOptions::default());
        m.flip();
        let (m, r) = repair_mesh(&m, &RepairOptions::default());
        assert_eq!(r.inverted_components, 1);
        assert!(check_mesh(&m, &CheckOptions::default()).volume_mm3 > 0.0);
    }

    #[test]
    fn zero_area_cap_is_flipped_not_dropped() {
        // A square split into faces (0,1,4) (1,2,4) (2,3,4) (3,0,4) but with 4 moved onto edge 0-1
        // would be a cap; instead: square 0-1-2-3 with vertex 4 on edge 0-1 and faces that keep
        // the cap (0,4,1)-like sliver next to face (1,0,3)... Build a closed tetra-like solid with a
        // cap: a flat sliver (0, 4, 1) where 4 is the midpoint of 0-1, glued to a face (1, 0, 2).
        let p = vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(1.0, 2.0, 0.0),
            Vec3::new(1.0, 1.0, 2.0),
            Vec3::new(1.0, 0.0, 0.0),
        ];
        // Tetra 0,1,2,3 with the bottom (0,2,1) and the side (0,1,3) sharing edge 0-1. Split the
        // side (0,1,3) at 4 into (0,4,3), (4,1,3), and add the sliver (0,1,4) + bottom (1,0,2).
        let faces = vec![[0, 2, 1], [0, 4, 3], [4, 1, 3], [1, 2, 3], [0, 3, 2]];
        // That leaves edge 0-1 with one face (the bottom) and edges 0-4, 4-1 with one: close them
        // with the sliver (0, 1, 4).
        let mut faces = faces;
        faces.push([0, 1, 4]);
        let m = Mesh::new(p, faces, None).unwrap();
        let before = check_mesh(&m, &CheckOptions::default());
        assert_eq!(before.zero_area_faces, 1);
        assert!(before.watertight, "{before}");
        let (m, r) = repair_mesh(&m, &RepairOptions::default());
        assert_eq!(r.flipped_zero_area_faces, 1);
        assert_eq!(r.dropped_zero_area_faces, 0);
        let after = check_mesh(&m, &CheckOptions::default());
        assert!(after.watertight, "{after}");
        assert_eq!(after.zero_area_faces, 0);
    }

    #[test]
    fn split_non_manifold_vertex_of_two_touching_tetrahedra() {
        let mut p = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
        p.extend([Vec3::NEG_X, Vec3::NEG_Y, Vec3::NEG_Z]);
        let faces = vec![
            [0, 2, 1],
            [0, 1, 3],
            [0, 3, 2],
            [1, 2, 3],
            [0, 5, 4],
            [0, 4, 6],
            [0, 6, 5],
            [4, 5, 6],
        ];
        let mut m = Mesh::new(p, faces, None).unwrap();
        assert_eq!(
            check_mesh(&m, &CheckOptions::default()).non_manifold_vertices,
            1
        );
        assert_eq!(split_non_manifold_vertices(&mut m), 1);
        assert_eq!(
            check_mesh(&m, &CheckOptions::default()).non_manifold_vertices,
            0
        );
    }
}

#[cfg(test)]
mod duplicate_tests {
    use super::drop_duplicate_faces;

    #[test]
    fn same_winding_copies_collapse_to_one() {
        assert_eq!(
            drop_duplicate_faces(&[[0, 1, 2], [1, 2, 0], [2, 3, 0]]),
            vec![[0, 1, 2], [2, 3, 0]]
        );
    }

    #[test]
    fn opposite_windings_cancel() {
        assert_eq!(
            drop_duplicate_faces(&[[0, 1, 2], [0, 2, 1], [2, 3, 0]]),
            vec![[2, 3, 0]]
        );
        assert_eq!(
            drop_duplicate_faces(&[[0, 1, 2], [0, 2, 1], [2, 0, 1]]),
            vec![[0, 1, 2]]
        );
    }
}
