//! Signed volume by the divergence theorem.

use crate::{Mesh, bounding_box};
use rayon::prelude::*;

/// Signed volume enclosed by the faces (mm³): positive for a closed, outward-oriented surface.
///
/// Each face contributes the signed volume of the tetrahedron it spans with a reference point; the
/// reference is the bounding-box centre, which keeps the sum accurate far from the origin. Summed
/// in fixed-size chunks in f64, so the result does not depend on the thread count.
pub fn signed_volume(mesh: &Mesh) -> f64 {
    signed_volume_of(mesh, &(0..mesh.faces.len() as u32).collect::<Vec<_>>())
}

/// Signed volume of a subset of faces (for example one connected component).
pub fn signed_volume_of(mesh: &Mesh, faces: &[u32]) -> f64 {
    let o = bounding_box(&mesh.positions).center().as_dvec3();
    faces
        .par_chunks(4096)
        .map(|chunk| {
            chunk
                .iter()
                .map(|&f| {
                    let [a, b, c] = mesh.triangle(f as usize).map(|p| p.as_dvec3() - o);
                    a.dot(b.cross(c)) / 6.0
                })
                .sum::<f64>()
        })
        .collect::<Vec<f64>>()
        .iter()
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn unit_tetrahedron_has_volume_one_sixth() {
        let m = Mesh::new(
            vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z]
                .into_iter()
                .map(|p| p + 1000.0)
                .collect(),
            vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
            None,
        )
        .unwrap();
        assert!((signed_volume(&m) - 1.0 / 6.0).abs() < 1e-6);
        let mut f = m.clone();
        f.flip();
        assert!((signed_volume(&f) + 1.0 / 6.0).abs() < 1e-6);
    }
}
