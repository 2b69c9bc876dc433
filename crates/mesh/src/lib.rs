//! The mesh core: plain, index-based triangle meshes in millimetres.
//!
//! [`Mesh`] holds only positions, `[u32; 3]` faces and optional per-vertex part labels. Everything
//! else (adjacency, normals, areas, components, volume) is derived on demand by free functions in
//! the modules below, so no stage pays for data it does not use and no object owns every algorithm.
//!
//! Invariants of a [`Mesh`] returned by [`Mesh::new`]: every face index is below the vertex count,
//! every coordinate is finite, and part labels (when present) cover every vertex. Coordinates are
//! millimetres; conversion from other units happens at the edges ([`Units`]).

pub mod aabb;
pub mod check;
pub mod components;
pub mod normals;
pub mod repair;
pub mod topology;
pub mod units;
pub mod volume;
pub mod weld;

pub use aabb::{Aabb, bounding_box};
pub use glam::Vec3;
pub use units::{ExtentError, Units, check_extent};

use std::collections::BTreeMap;

/// Per-vertex part labels: the index into `names` of each vertex's part (OBJ groups, shape parts).
#[derive(Clone, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub struct PartLabels {
    /// Part names, in first-seen order.
    pub names: Vec<String>,
    /// For each vertex, an index into `names`.
    pub vertex_part: Vec<u32>,
}

/// A triangle mesh: positions in millimetres, counter-clockwise faces seen from outside.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Mesh {
    pub positions: Vec<Vec3>,
    pub faces: Vec<[u32; 3]>,
    pub parts: Option<PartLabels>,
}

/// Extra per-vertex data carried beside a mesh through readers and writers (PLY properties).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Attributes {
    /// Named per-vertex scalars, such as `saliency` or `confidence`, each as long as the vertex list.
    pub scalars: BTreeMap<String, Vec<f32>>,
    /// Per-vertex RGB colours.
    pub colors: Option<Vec<[u8; 3]>>,
}

impl Attributes {
    /// Keeps only the entries of `keep` (a map from new vertex to old vertex), in that order.
    pub fn remap(&self, new_to_old: &[u32]) -> Attributes {
        let pick = |v: &Vec<f32>| new_to_old.iter().map(|&o| v[o as usize]).collect();
        Attributes {
            scalars: self
                .scalars
                .iter()
                .map(|(k, v)| (k.clone(), pick(v)))
                .collect(),
            colors: self
                .colors
                .as_ref()
                .map(|c| new_to_old.iter().map(|&o| c[o as usize]).collect()),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.scalars.is_empty() && self.colors.is_none()
    }
}

/// Why a set of arrays is not a valid [`Mesh`]. Each variant says how to fix the input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    #[error(
        "the mesh has no faces (an empty file, or only points and lines): give a mesh with triangles"
    )]
    NoFaces,
    #[error(
        "vertex {vertex} has a coordinate that is not a finite number ({value}): remove or fix it in the source file"
    )]
    NonFinite { vertex: usize, value: f32 },
    #[error(
        "face {face} names vertex {index}, but the mesh has only {vertex_count} vertices (indices start at 0 here)"
    )]
    IndexOutOfRange {
        face: usize,
        index: u32,
        vertex_count: usize,
    },
    #[error(
        "the mesh has {vertex_count} vertices, more than the 2^32 - 1 that u32 face indices can address"
    )]
    TooManyVertices { vertex_count: usize },
    #[error(
        "part labels cover {labels} vertices but the mesh has {vertex_count}: every vertex needs a part"
    )]
    PartsLength { labels: usize, vertex_count: usize },
    #[error("a vertex names part {part}, but only {count} part names exist")]
    PartOutOfRange { part: u32, count: usize },
}

impl Mesh {
    /// Builds a mesh and checks its invariants (finite coordinates, indices in range, labels cover
    /// every vertex). Faces with repeated indices are allowed here: [`check`] reports them and
    /// [`repair`] removes them.
    pub fn new(
        positions: Vec<Vec3>,
        faces: Vec<[u32; 3]>,
        parts: Option<PartLabels>,
    ) -> Result<Mesh, MeshError> {
        let mesh = Mesh {
            positions,
            faces,
            parts,
        };
        mesh.validate()?;
        Ok(mesh)
    }

    /// Checks the invariants listed on [`Mesh`].
    pub fn validate(&self) -> Result<(), MeshError> {
        if self.faces.is_empty() {
            return Err(MeshError::NoFaces);
        }
        let n = self.positions.len();
        if n > u32::MAX as usize {
            return Err(MeshError::TooManyVertices { vertex_count: n });
        }
        for (vertex, p) in self.positions.iter().enumerate() {
            for value in p.to_array() {
                if !value.is_finite() {
                    return Err(MeshError::NonFinite { vertex, value });
                }
            }
        }
        for (face, f) in self.faces.iter().enumerate() {
            for &index in f {
                if index as usize >= n {
                    return Err(MeshError::IndexOutOfRange {
                        face,
                        index,
                        vertex_count: n,
                    });
                }
            }
        }
        if let Some(parts) = &self.parts {
            if parts.vertex_part.len() != n {
                return Err(MeshError::PartsLength {
                    labels: parts.vertex_part.len(),
                    vertex_count: n,
                });
            }
            if let Some(&part) = parts
                .vertex_part
                .iter()
                .find(|&&p| p as usize >= parts.names.len())
            {
                return Err(MeshError::PartOutOfRange {
                    part,
                    count: parts.names.len(),
                });
            }
        }
        Ok(())
    }

    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    pub fn face_count(&self) -> usize {
        self.faces.len()
    }

    /// The three corner positions of face `f`.
    #[inline]
    pub fn triangle(&self, f: usize) -> [Vec3; 3] {
        let [a, b, c] = self.faces[f];
        [
            self.positions[a as usize],
            self.positions[b as usize],
            self.positions[c as usize],
        ]
    }

    /// Multiplies every coordinate by `factor` (unit conversion at the edges).
    pub fn scale(&mut self, factor: f32) {
        for p in &mut self.positions {
            *p *= factor;
        }
    }

    /// Reverses the winding of every face (turns the surface inside out).
    pub fn flip(&mut self) {
        for f in &mut self.faces {
            f.swap(1, 2);
        }
    }

    /// Keeps the vertices listed in `new_to_old` (in that order) and renumbers the faces; faces that
    /// use a dropped vertex are dropped. Returns the old-to-new map (`u32::MAX` for dropped).
    pub fn keep_vertices(&mut self, new_to_old: &[u32]) -> Vec<u32> {
        let mut old_to_new = vec![u32::MAX; self.positions.len()];
        for (new, &old) in new_to_old.iter().enumerate() {
            old_to_new[old as usize] = new as u32;
        }
        self.positions = new_to_old
            .iter()
            .map(|&o| self.positions[o as usize])
            .collect();
        self.faces = self
            .faces
            .iter()
            .filter_map(|f| {
                let g = f.map(|v| old_to_new[v as usize]);
                (!g.contains(&u32::MAX)).then_some(g)
            })
            .collect();
        if let Some(parts) = &mut self.parts {
            parts.vertex_part = new_to_old
                .iter()
                .map(|&o| parts.vertex_part[o as usize])
                .collect();
        }
        old_to_new
    }

    /// Drops vertices that no face uses. Returns the kept vertices (new-to-old map).
    pub fn remove_unreferenced(&mut self) -> Vec<u32> {
        let mut used = vec![false; self.positions.len()];
        for f in &self.faces {
            for &v in f {
                used[v as usize] = true;
            }
        }
        let keep: Vec<u32> = (0..self.positions.len() as u32)
            .filter(|&v| used[v as usize])
            .collect();
        if keep.len() != self.positions.len() {
            self.keep_vertices(&keep);
        }
        keep
    }

    /// Appends another mesh's vertices and faces (parts are merged by name).
    pub fn append(&mut self, other: &Mesh) {
        let offset = self.positions.len() as u32;
        let before = self.positions.len();
        self.positions.extend_from_slice(&other.positions);
        self.faces
            .extend(other.faces.iter().map(|f| f.map(|v| v + offset)));
        if self.parts.is_none() && other.parts.is_none() {
            return;
        }
        let mut mine = self.parts.take().unwrap_or_else(|| PartLabels {
            names: vec!["default".into()],
            vertex_part: vec![0; before],
        });
        let theirs = other.parts.clone().unwrap_or_else(|| PartLabels {
            names: vec!["default".into()],
            vertex_part: vec![0; other.positions.len()],
        });
        let map: Vec<u32> = theirs
            .names
            .iter()
            .map(|n| match mine.names.iter().position(|m| m == n) {
                Some(i) => i as u32,
                None => {
                    mine.names.push(n.clone());
                    (mine.names.len() - 1) as u32
                }
            })
            .collect();
        mine.vertex_part
            .extend(theirs.vertex_part.iter().map(|&p| map[p as usize]));
        self.parts = Some(mine);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn new_rejects_out_of_range_and_nan() {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
        assert!(matches!(
            Mesh::new(p.clone(), vec![[0, 1, 3]], None),
            Err(MeshError::IndexOutOfRange { index: 3, .. })
        ));
        let mut q = p.clone();
        q[1].x = f32::NAN;
        assert!(matches!(
            Mesh::new(q, vec![[0, 1, 2]], None),
            Err(MeshError::NonFinite { vertex: 1, .. })
        ));
        assert_eq!(Mesh::new(p, vec![], None), Err(MeshError::NoFaces));
    }

    #[test]
    fn keep_vertices_drops_faces_on_removed_vertices() {
        let mut m = Mesh::new(
            vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z],
            vec![[0, 1, 2], [0, 2, 3]],
            None,
        )
        .unwrap();
        m.keep_vertices(&[0, 2, 3]);
        assert_eq!(m.faces, vec![[0, 1, 2]]);
        assert_eq!(m.positions, vec![Vec3::ZERO, Vec3::Y, Vec3::Z]);
    }

    #[test]
    fn append_merges_parts_by_name() {
        let a = Mesh {
            positions: vec![Vec3::ZERO; 3],
            faces: vec![[0, 1, 2]],
            parts: Some(PartLabels {
                names: vec!["handle".into()],
                vertex_part: vec![0; 3],
            }),
        };
        let b = Mesh {
            positions: vec![Vec3::ONE; 3],
            faces: vec![[0, 1, 2]],
            parts: Some(PartLabels {
                names: vec!["body".into(), "handle".into()],
                vertex_part: vec![0, 1, 1],
            }),
        };
        let mut m = a.clone();
        m.append(&b);
        let parts = m.parts.unwrap();
        assert_eq!(parts.names, vec!["handle", "body"]);
        assert_eq!(parts.vertex_part, vec![0, 0, 0, 1, 0, 0]);
        assert_eq!(m.faces[1], [3, 4, 5]);
    }
}
