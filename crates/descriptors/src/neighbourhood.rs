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
    pub face_centroids: Vec<Vec3>,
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
            face_centroids: (0..mesh.faces.len())
                .map(|f| mesh.triangle(f).iter().sum::<Vec3>() / 3.0)
                .collect(),
        }
    }

    /// The vertices within `radius` (mm) of `v`, reached through edges; always contains `v`.
    pub fn ball(&self, v: u32, radius: f32) -> Ball {
        let c = self.positions[v as usize];
        let r2 = radius * radius;
        STAMPS.with(|cell| {
            let mut pool = cell.borrow_mut();
            let seen = pool.get(self.positions.len());
            let mut vertices = vec![v];
            seen.mark(v);
            let mut i = 0;
            while i < vertices.len() {
                let u = vertices[i];
                i += 1;
                for &w in self.rings.row(u as usize) {
                    if !seen.is_marked(w) && self.positions[w as usize].distance_squared(c) <= r2 {
                        seen.mark(w);
                        vertices.push(w);
                    }
                }
            }
            Ball {
                vertices,
                center: c,
                radius,
            }
        })
    }

    /// Balls of several radii around `v` from one walk at the largest: a smaller ball is the
    /// part of the largest within its radius (so its vertices are connected to `v` within the
    /// largest radius).
    pub fn balls(&self, v: u32, radii: &[f32]) -> Vec<Ball> {
        let largest = radii.iter().cloned().fold(0.0, f32::max);
        let big = self.ball(v, largest);
        radii
            .iter()
            .map(|&r| {
                let r2 = r * r;
                let vertices = big
                    .vertices
                    .iter()
                    .copied()
                    .filter(|&u| self.positions[u as usize].distance_squared(big.center) <= r2)
                    .collect();
                Ball {
                    vertices,
                    center: big.center,
                    radius: r,
                }
            })
            .collect()
    }
}

/// Visit marks reused across walks: a generation counter instead of clearing.
pub(crate) struct Stamps {
    marks: Vec<u32>,
    generation: u32,
}

impl Stamps {
    pub(crate) fn mark(&mut self, i: u32) {
        self.marks[i as usize] = self.generation;
    }
    pub(crate) fn is_marked(&self, i: u32) -> bool {
        self.marks[i as usize] == self.generation
    }
}

#[derive(Default)]
pub(crate) struct StampPool {
    stamps: Option<Stamps>,
}

impl StampPool {
    /// Fresh marks for `n` items (all unmarked).
    pub(crate) fn get(&mut self, n: usize) -> &mut Stamps {
        let s = self.stamps.get_or_insert_with(|| Stamps {
            marks: Vec::new(),
            generation: 0,
        });
        if s.marks.len() < n || s.generation == u32::MAX {
            s.marks = vec![0; n];
            s.generation = 0;
        }
        s.generation += 1;
        s
    }
}

thread_local! {
    pub(crate) static STAMPS: std::cell::RefCell<StampPool> = std::cell::RefCell::new(StampPool::default());
    pub(crate) static FACE_STAMPS: std::cell::RefCell<StampPool> = std::cell::RefCell::new(StampPool::default());
}

/// A set of vertices around a centre (the centre first), reached within `radius` mm.
#[derive(Clone, Debug)]
pub struct Ball {
    pub vertices: Vec<u32>,
    pub center: Vec3,
    pub radius: f32,
}
