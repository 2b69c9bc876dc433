//! Closest surface points for the voxels at the surface (a BVH query per voxel, parry3d).
//!
//! Paper section 7.2: "each voxel is assigned to the cluster of its closest surface point". The
//! voxels on either side of the surface (those with a face neighbour on the other side) get an
//! exact query: the distance gives the signed field the re-mesher interpolates, and for inside
//! voxels the closest point's cluster (the cluster of the triangle corner nearest to the point,
//! by barycentric weight) seeds [`crate::feature`], which carries it to the deeper voxels.

use crate::grid::Grid;
use glam::Vec3;
use mesh::Mesh;
use parry3d::query::PointQueryWithLocation;
use parry3d::shape::TriMesh;
use rayon::prelude::*;

/// Samples with at least one face neighbour on the other side of the surface, in index order.
pub(crate) fn band(grid: &Grid, inside: &[bool]) -> Vec<u32> {
    let [nx, ny, nz] = grid.dims;
    let slice = nx * ny;
    (0..nz)
        .into_par_iter()
        .flat_map_iter(|k| {
            let mut out = Vec::new();
            for j in 0..ny {
                for i in 0..nx {
                    let s = i + nx * j + slice * k;
                    let me = inside[s];
                    let differs = (i > 0 && inside[s - 1] != me)
                        || (i + 1 < nx && inside[s + 1] != me)
                        || (j > 0 && inside[s - nx] != me)
                        || (j + 1 < ny && inside[s + nx] != me)
                        || (k > 0 && inside[s - slice] != me)
                        || (k + 1 < nz && inside[s + slice] != me);
                    if differs {
                        out.push(s as u32);
                    }
                }
            }
            out
        })
        .collect()
}

/// The result of one query: unsigned distance (mm) and the cluster of the closest point.
pub(crate) struct Closest {
    pub distance: f32,
    pub label: u8,
}

/// A BVH over the mesh's non-degenerate faces.
pub(crate) struct SurfaceIndex<'a> {
    mesh: &'a Mesh,
    trimesh: TriMesh,
    /// Mesh face of each BVH triangle.
    face_of: Vec<u32>,
}

impl<'a> SurfaceIndex<'a> {
    /// `None` when the mesh has no face with an area.
    pub(crate) fn build(mesh: &'a Mesh) -> Option<SurfaceIndex<'a>> {
        let face_of: Vec<u32> = (0..mesh.faces.len() as u32)
            .filter(|&f| {
                let [a, b, c] = mesh.triangle(f as usize);
                (b - a).cross(c - a).length_squared() > 0.0
            })
            .collect();
        let indices: Vec<[u32; 3]> = face_of.iter().map(|&f| mesh.faces[f as usize]).collect();
        let trimesh = TriMesh::new(mesh.positions.clone(), indices).ok()?;
        Some(SurfaceIndex {
            mesh,
            trimesh,
            face_of,
        })
    }

    /// The closest surface point to `p`, searched within `near` mm first and everywhere if none.
    pub(crate) fn closest(&self, p: Vec3, near: f32, vertex_labels: Option<&[u32]>) -> Closest {
        let found = self
            .trimesh
            .project_local_point_and_get_location_with_max_dist(p, false, near)
            .or_else(|| {
                self.trimesh
                    .project_local_point_and_get_location_with_max_dist(p, false, f32::MAX)
            });
        let Some((proj, (tri, location))) = found else {
            return Closest {
                distance: f32::MAX,
                label: 0,
            };
        };
        let label = match vertex_labels {
            None => 0,
            Some(labels) => {
                let face = self.mesh.faces[self.face_of[tri as usize] as usize];
                let w = location
                    .barycentric_coordinates()
                    .unwrap_or([1.0, 0.0, 0.0]);
                let corner = if w[0] >= w[1] && w[0] >= w[2] {
                    0
                } else if w[1] >= w[2] {
                    1
                } else {
                    2
                };
                labels[face[corner] as usize] as u8
            }
        };
        Closest {
            distance: (proj.point - p).length(),
            label,
        }
    }
}
