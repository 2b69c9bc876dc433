//! Neighbourhoods of a vertex: the vertices within a Euclidean radius that are connected to it
//! through the mesh (a breadth-first walk over edges that stops at the radius), so the two sides
//! of a thin wall are not mixed.

use glam::Vec3;
use mesh::Mesh;
use mesh::normals::{face_areas, face_normals, vertex_areas, vertex_normals};
use mesh::topology::{Edges, Rows, vertex_faces, vertex_rings};

/// Derived data the descriptors share, built once per mesh.
pub struct Context {
    pub diagonal: f32,
    pub rings: Rows,
    pub vertex_faces: Rows,
    pub face_normals: Vec<Vec3>,
    pub face_areas: Vec<f64>,
    pub vertex_normals: Vec<Vec3>,
    pub vertex_areas: Vec<f64>,
    pub positions: Vec<Vec3>,
    pub faces: Vec<[u32; 3]>,
}

impl Context {
    pub fn new(mesh: &Mesh) -> Context {
        let edges = Edges::build(&mesh.faces);
        Context {
            diagonal: mesh::bounding_box(&mesh.positions).diagonal().max(1e-12),
            rings: vertex_rings(mesh.positions.len(), &edges),
            vertex_faces: vertex_faces(mesh.positions.len(), &mesh.faces),
            face_normals: face_normals(mesh),
            face_areas: face_areas(mesh),
            vertex_normals: vertex_normals(mesh),
            vertex_areas: vertex_areas(mesh),
            positions: mesh.positions.clone(),
            faces: mesh.faces.clone(),
        }
    }

    /// The vertices within `radius` (mm) of `v`, reached through edges; always contains `v`.
    pub fn ball(&self, v: u32, radius: f32) -> Ball {
        let c = self.positions[v as usize];
        let r2 = radius * radius;
        let mut seen = std::collections::HashSet::new();
        let mut vertices = vec![v];
        seen.insert(v);
        let mut i = 0;
        while i < vertices.len() {
            let u = vertices[i];
            i += 1;
            for &w in self.rings.row(u as usize) {
                if self.positions[w as usize].distance_squared(c) <= r2 && seen.insert(w) {
                    vertices.push(w);
                }
            }
        }
        Ball {
            vertices,
            center: c,
            radius,
        }
    }
}

/// A set of vertices around a centre (the centre first), reached within `radius` mm.
#[derive(Clone, Debug)]
pub struct Ball {
    pub vertices: Vec<u32>,
    pub center: Vec3,
    pub radius: f32,
}
