//! Connected components of the surface.

use crate::topology::{Edges, UnionFind};

/// Connected components of faces joined through shared edges.
#[derive(Clone, Debug)]
pub struct Components {
    /// Component of every face, numbered in order of each component's first face.
    pub face_component: Vec<u32>,
    pub count: usize,
}

impl Components {
    /// The faces of each component, in increasing order.
    pub fn faces(&self) -> Vec<Vec<u32>> {
        let mut out = vec![Vec::new(); self.count];
        for (f, &c) in self.face_component.iter().enumerate() {
            out[c as usize].push(f as u32);
        }
        out
    }
}

/// Face components: two faces are connected when they share an edge that has exactly those two
/// faces. Shells that touch along a non-manifold edge (three or more faces) stay separate, as in
/// trimesh's face adjacency, so two cubes glued at an edge count as two closed components.
pub fn connected_components(faces: &[[u32; 3]], edges: &Edges) -> Components {
    let mut uf = UnionFind::new(faces.len());
    for e in 0..edges.len() {
        if edges.valence(e) == 2 && !edges.is_degenerate(e) {
            let h = edges.half_edges(e);
            uf.union(h[0] / 3, h[1] / 3);
        }
    }
    let (face_component, count) = uf.labels();
    Components {
        face_component,
        count,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_triangles_touching_at_a_vertex_are_two_components() {
        let faces = [[0, 1, 2], [2, 3, 4], [3, 5, 4]];
        let c = connected_components(&faces, &Edges::build(&faces));
        assert_eq!(c.count, 2);
        assert_eq!(c.face_component, vec![0, 1, 1]);
    }
}
