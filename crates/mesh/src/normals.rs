//! Face and vertex normals and areas.

use crate::Mesh;
use glam::{DVec3, Vec3};
use rayon::prelude::*;

/// Twice-area-weighted face normal (the un-normalised cross product) in f64.
#[inline]
pub fn face_cross(mesh: &Mesh, f: usize) -> DVec3 {
    let [a, b, c] = mesh.triangle(f).map(|p| p.as_dvec3());
    (b - a).cross(c - a)
}

/// The smallest height of face `f` (twice its area over its longest edge), in mm; 0 when two
/// corners coincide.
pub fn face_height(mesh: &Mesh, f: usize) -> f64 {
    let [a, b, c] = mesh.triangle(f).map(|p| p.as_dvec3());
    let longest = (b - a).length().max((c - b).length()).max((a - c).length());
    if longest == 0.0 {
        0.0
    } else {
        (b - a).cross(c - a).length() / longest
    }
}

/// The area of every face, in mm².
pub fn face_areas(mesh: &Mesh) -> Vec<f64> {
    (0..mesh.faces.len())
        .into_par_iter()
        .map(|f| 0.5 * face_cross(mesh, f).length())
        .collect()
}

/// Unit normal of every face; a degenerate face gets the zero vector.
pub fn face_normals(mesh: &Mesh) -> Vec<Vec3> {
    (0..mesh.faces.len())
        .into_par_iter()
        .map(|f| face_cross(mesh, f).normalize_or_zero().as_vec3())
        .collect()
}

/// Area-weighted unit vertex normals; a vertex with no (non-degenerate) face gets the zero vector.
pub fn vertex_normals(mesh: &Mesh) -> Vec<Vec3> {
    let mut acc = vec![DVec3::ZERO; mesh.positions.len()];
    for (f, face) in mesh.faces.iter().enumerate() {
        let n = face_cross(mesh, f);
        for &v in face {
            acc[v as usize] += n;
        }
    }
    acc.into_par_iter()
        .map(|n| n.normalize_or_zero().as_vec3())
        .collect()
}

/// Barycentric vertex areas: each vertex gets a third of the area of every face around it (mm²).
/// They sum to the surface area.
pub fn vertex_areas(mesh: &Mesh) -> Vec<f64> {
    let areas = face_areas(mesh);
    let mut out = vec![0.0; mesh.positions.len()];
    for (face, a) in mesh.faces.iter().zip(&areas) {
        for &v in face {
            out[v as usize] += a / 3.0;
        }
    }
    out
}

/// Total surface area in mm².
pub fn surface_area(mesh: &Mesh) -> f64 {
    face_areas(mesh).iter().sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tetra() -> Mesh {
        Mesh::new(
            vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z],
            vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
            None,
        )
        .unwrap()
    }

    #[test]
    fn vertex_areas_sum_to_surface_area() {
        let m = tetra();
        let total: f64 = vertex_areas(&m).iter().sum();
        assert!((total - surface_area(&m)).abs() < 1e-12);
        assert!((surface_area(&m) - (1.5 + 3f64.sqrt() / 2.0)).abs() < 1e-9);
    }

    #[test]
    fn normals_point_outward_on_a_ccw_tetrahedron() {
        let m = tetra();
        let n = face_normals(&m);
        assert!((n[0] - Vec3::NEG_Z).length() < 1e-6);
        let vn = vertex_normals(&m);
        assert!(vn[0].dot(Vec3::NEG_ONE) > 0.0);
    }
}
