//! The dual graph of a mesh for unfolding: which face side is glued to which, and how sharply.
//!
//! Sides are half-edges (`3 * face + corner`, the side from corner `i` to corner `i + 1`). Two
//! sides on the same edge that run in opposite directions are glued: they may become a fold or a
//! cut with a tab. An edge with one side is a free edge of the model (cut, no tab). An edge with
//! more than two sides (non-manifold) is split into locally manifold sheets: its sides are sorted
//! by the angle of their face around the edge and neighbours that run opposite ways are paired;
//! a leftover side becomes a free edge. Two sides running the same way (a flipped face that
//! orientation could not fix) are not glued: unfolding both rigidly would need a mirror image.

use glam::DVec3;
use mesh::Mesh;
use mesh::topology::{Edges, half_edge_ends};

/// No partner.
pub const NONE: u32 = u32::MAX;

/// The gluing of a mesh's face sides.
#[derive(Clone, Debug)]
pub struct Gluing {
    /// For each half-edge, its glued partner or [`NONE`].
    pub partner: Vec<u32>,
    /// For each glued half-edge, the fold angle in radians: 0 flat, positive where the surface is
    /// convex (a mountain fold seen from the outside, the printed side), negative where concave.
    pub fold_angle: Vec<f64>,
    /// Length of every half-edge, mm.
    pub length: Vec<f64>,
    /// Edges with more than two faces, split into sheets, and some of them (vertex pairs).
    pub non_manifold_edges: usize,
    pub non_manifold_examples: Vec<[u32; 2]>,
    /// Half-edges left without a partner (free edges of the model).
    pub free_sides: usize,
    /// Example free edges (vertex pairs), for messages.
    pub free_examples: Vec<[u32; 2]>,
}

/// Face normals in f64 (unit; zero for degenerate faces).
pub fn face_normals(pos: &[DVec3], faces: &[[u32; 3]]) -> Vec<DVec3> {
    faces
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|v| pos[v as usize]);
            (b - a).cross(c - a).normalize_or_zero()
        })
        .collect()
}

/// Builds the gluing of `mesh` with positions `pos` (the mesh's, possibly scaled, in f64).
pub fn glue(mesh: &Mesh, pos: &[DVec3]) -> Gluing {
    let faces = &mesh.faces;
    let n = 3 * faces.len();
    let normals = face_normals(pos, faces);
    let edges = Edges::build(faces);
    let mut partner = vec![NONE; n];
    let mut non_manifold_edges = 0;
    let mut non_manifold_examples = Vec::new();
    let ends = |h: u32| half_edge_ends(faces, h);
    for e in 0..edges.len() {
        if edges.is_degenerate(e) {
            continue;
        }
        let hs = edges.half_edges(e);
        if hs.len() == 2 {
            if ends(hs[0]).0 != ends(hs[1]).0 {
                partner[hs[0] as usize] = hs[1];
                partner[hs[1] as usize] = hs[0];
            }
            continue;
        }
        if hs.len() < 2 {
            continue;
        }
        non_manifold_edges += 1;
        if non_manifold_examples.len() < 10 {
            non_manifold_examples.push(edges.edges[e]);
        }
        // Sort the sides by the angle of their face's third vertex around the edge.
        let [lo, hi] = edges.edges[e];
        let (o, axis) = (
            pos[lo as usize],
            (pos[hi as usize] - pos[lo as usize]).normalize_or_zero(),
        );
        let u = axis.any_orthonormal_vector();
        let v = axis.cross(u);
        let mut around: Vec<(f64, u32)> = hs
            .iter()
            .map(|&h| {
                let third = faces[(h / 3) as usize][((h % 3 + 2) % 3) as usize];
                let d = pos[third as usize] - o;
                (d.dot(v).atan2(d.dot(u)), h)
            })
            .collect();
        around.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let k = around.len();
        let pairs_from = |start: usize| -> Vec<(u32, u32)> {
            let mut out = Vec::new();
            let mut i = 0;
            while i + 1 < k {
                let (a, b) = (around[(start + i) % k].1, around[(start + i + 1) % k].1);
                if ends(a).0 != ends(b).0 {
                    out.push((a, b));
                    i += 2;
                } else {
                    i += 1;
                }
            }
            out
        };
        let (p0, p1) = (pairs_from(0), pairs_from(1));
        for (a, b) in if p1.len() > p0.len() { p1 } else { p0 } {
            partner[a as usize] = b;
            partner[b as usize] = a;
        }
    }
    let mut fold_angle = vec![0.0; n];
    let mut length = vec![0.0; n];
    let mut free_sides = 0;
    let mut free_examples = Vec::new();
    for h in 0..n as u32 {
        let (a, b) = ends(h);
        let t = pos[b as usize] - pos[a as usize];
        length[h as usize] = t.length();
        let p = partner[h as usize];
        if p == NONE {
            free_sides += 1;
            if free_examples.len() < 10 {
                free_examples.push([a, b]);
            }
            continue;
        }
        let (n1, n2) = (normals[(h / 3) as usize], normals[(p / 3) as usize]);
        fold_angle[h as usize] = n1.cross(n2).dot(t.normalize_or_zero()).atan2(n1.dot(n2));
    }
    Gluing {
        partner,
        fold_angle,
        length,
        non_manifold_edges,
        non_manifold_examples,
        free_sides,
        free_examples,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn tetra() -> Mesh {
        Mesh::new(
            vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z],
            vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
            None,
        )
        .unwrap()
    }

    #[test]
    fn a_tetrahedron_is_glued_everywhere_and_convex() {
        let m = tetra();
        let pos: Vec<DVec3> = m.positions.iter().map(|p| p.as_dvec3()).collect();
        let g = glue(&m, &pos);
        assert_eq!(g.free_sides, 0);
        for h in 0..12 {
            let p = g.partner[h] as usize;
            assert_eq!(g.partner[p] as usize, h);
            assert!(g.fold_angle[h] > 0.5, "{}", g.fold_angle[h]);
            assert!((g.fold_angle[h] - g.fold_angle[p]).abs() < 1e-12);
        }
    }

    #[test]
    fn a_concave_edge_has_a_negative_angle() {
        // Two faces folded into a valley along the x axis, normals up.
        let m = Mesh::new(
            vec![
                Vec3::ZERO,
                Vec3::X,
                Vec3::new(0.5, 1.0, 0.5),
                Vec3::new(0.5, -1.0, 0.5),
            ],
            vec![[0, 1, 2], [1, 0, 3]],
            None,
        )
        .unwrap();
        let pos: Vec<DVec3> = m.positions.iter().map(|p| p.as_dvec3()).collect();
        let g = glue(&m, &pos);
        assert!(g.fold_angle[0] < -0.5);
        assert_eq!(g.free_sides, 4);
    }

    #[test]
    fn a_non_manifold_edge_is_split_into_pairs() {
        // Two tetrahedra sharing the edge 0-1.
        let mut p = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
        p.extend([Vec3::new(0.5, -1.0, -0.2), Vec3::new(0.5, -0.3, -1.0)]);
        let faces = vec![
            [0, 2, 1],
            [0, 1, 3],
            [0, 3, 2],
            [1, 2, 3],
            [0, 5, 1],
            [0, 1, 4],
            [0, 4, 5],
            [1, 5, 4],
        ];
        let m = Mesh::new(p, faces, None).unwrap();
        let pos: Vec<DVec3> = m.positions.iter().map(|p| p.as_dvec3()).collect();
        let g = glue(&m, &pos);
        assert_eq!(g.non_manifold_edges, 1);
        assert_eq!(g.free_sides, 0);
    }
}
