//! The principal axes of a mesh's surface, for the axis inputs
//! ([`crate::patches::PatchOptions::axis_inputs`]; not in the paper, whose section 8 asks for
//! "more global information").
//!
//! The surface is taken as a uniform sheet: its centroid and second moments are the exact
//! area-weighted ones of its triangles (a triangle `a, b, c` of area `A` contributes
//! `A / 12 * (a aᵀ + b bᵀ + c cᵀ + s sᵀ)` with `s = a + b + c`), so how finely a part is
//! meshed does not move the axes. The directions are the eigenvectors of the covariance, the
//! widest spread first (cyclic Jacobi rotations, in `f64`). The first direction is given the
//! sign that makes the surface's third moment along it positive (the side where more surface
//! lies far out: a screwdriver's grip, a pan's handle), so it does not flip with how the mesh
//! was stored; the other two are used only through signless values.
//!
//! Unlike the up inputs, nothing here depends on a pose: a tool standing up and the same tool
//! lying on its side have the same axes and give each surface point the same values.

use glam::{DMat3, DVec3, Vec3};
use mesh::Mesh;

/// A mesh's centroid, principal directions and extents along them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeAxes {
    /// The surface's area-weighted centroid, mm.
    pub centroid: Vec3,
    /// Unit principal directions, widest spread first (see the module docs for the first's
    /// sign).
    pub directions: [Vec3; 3],
    /// The largest distance of a vertex from the centroid along each direction, mm.
    pub half_extents_mm: [f32; 3],
    /// The largest distance of a vertex from the first axis (the line through the centroid
    /// along the first direction), mm.
    pub radial_mm: f32,
}

/// The principal axes of `mesh`'s surface (the coordinate axes about its bounding-box centre
/// when it has no area).
pub fn shape_axes(mesh: &Mesh) -> ShapeAxes {
    let areas = mesh::normals::face_areas(mesh);
    // Faces with area, as (area, corners).
    let faces = || {
        areas
            .iter()
            .enumerate()
            .filter(|(_, w)| **w > 0.0 && w.is_finite())
            .map(|(f, &w)| (w, mesh.triangle(f).map(|p| p.as_dvec3())))
    };
    let mut area = 0.0f64;
    let mut first = DVec3::ZERO;
    let mut second = DMat3::ZERO;
    for (w, [a, b, c]) in faces() {
        let s = a + b + c;
        area += w;
        first += w / 3.0 * s;
        second += (w / 12.0) * (outer(a, a) + outer(b, b) + outer(c, c) + outer(s, s));
    }
    if area <= 0.0 || mesh.positions.is_empty() {
        let b = mesh::bounding_box(&mesh.positions);
        let h = 0.5 * (b.max - b.min);
        return ShapeAxes {
            centroid: b.center(),
            directions: [Vec3::X, Vec3::Y, Vec3::Z],
            half_extents_mm: [h.x, h.y, h.z],
            radial_mm: h.y.hypot(h.z),
        };
    }
    let mean = first / area;
    let cov = second * (1.0 / area) - outer(mean, mean);
    let (values, vectors) = symmetric_eigen(cov);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| values[j].total_cmp(&values[i]));
    let mut dirs = order.map(|k| vectors.col(k).normalize_or(DVec3::Z));
    // The third moment along the first direction (by triangle centroids, area-weighted).
    let third: f64 = faces()
        .map(|(w, [a, b, c])| w * ((a + b + c) / 3.0 - mean).dot(dirs[0]).powi(3))
        .sum();
    if third < 0.0 {
        dirs[0] = -dirs[0];
    }
    let mut half = [0.0f64; 3];
    let mut radial = 0.0f64;
    for q in &mesh.positions {
        let d = q.as_dvec3() - mean;
        let t = dirs.map(|e| d.dot(e));
        for k in 0..3 {
            half[k] = half[k].max(t[k].abs());
        }
        radial = radial.max((d.length_squared() - t[0] * t[0]).max(0.0).sqrt());
    }
    ShapeAxes {
        centroid: mean.as_vec3(),
        directions: dirs.map(|e| e.as_vec3()),
        half_extents_mm: half.map(|h| h as f32),
        radial_mm: radial as f32,
    }
}

fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// Eigenvalues and eigenvectors (columns) of a symmetric 3 x 3 matrix, by cyclic Jacobi
/// rotations.
fn symmetric_eigen(m: DMat3) -> ([f64; 3], DMat3) {
    let mut a = m.to_cols_array_2d();
    let mut v = DMat3::IDENTITY.to_cols_array_2d();
    for _sweep in 0..50 {
        let off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
        let scale = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
        if off <= 1e-30 * scale.max(1e-300) {
            break;
        }
        for (p, q) in [(0usize, 1usize), (0, 2), (1, 2)] {
            if a[p][q].abs() < 1e-300 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            // a <- Jᵀ a J, with J the rotation in the (p, q) plane.
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for row in v.iter_mut() {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    // `v` holds the eigenvectors as its columns in row-major indexing: v[row][col].
    let cols = [0, 1, 2].map(|k| DVec3::new(v[0][k], v[1][k], v[2][k]));
    (
        [a[0][0], a[1][1], a[2][2]],
        DMat3::from_cols(cols[0], cols[1], cols[2]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Quat;

    #[test]
    fn eigenvectors_diagonalise_a_symmetric_matrix() {
        let m = DMat3::from_cols(
            DVec3::new(4.0, 1.0, 0.5),
            DVec3::new(1.0, 3.0, -0.7),
            DVec3::new(0.5, -0.7, 1.0),
        );
        let (vals, vecs) = symmetric_eigen(m);
        for k in 0..3 {
            let e = vecs.col(k);
            assert!((e.length() - 1.0).abs() < 1e-9);
            let r = m * e - vals[k] * e;
            assert!(r.length() < 1e-9, "column {k}: residual {r}");
        }
    }

    #[test]
    fn a_box_turned_anywhere_keeps_its_axes_and_extents() {
        // A 40 x 20 x 10 box, turned: the first axis runs along its 40 mm side, half extents
        // 20, 10 and 5 mm, whichever way it was stored.
        let cube = crate::synthetic::grid_box(Vec3::new(40.0, 20.0, 10.0), 3);
        for q in [
            Quat::IDENTITY,
            Quat::from_euler(glam::EulerRot::XYZ, 0.3, 1.1, -0.4),
        ] {
            let mut m = cube.clone();
            for p in &mut m.positions {
                *p = q * (*p + Vec3::new(5.0, -3.0, 2.0));
            }
            let a = shape_axes(&m);
            let along = q * Vec3::X;
            assert!(
                a.directions[0].dot(along).abs() > 0.999,
                "{:?}",
                a.directions
            );
            assert!(a.directions[2].dot(q * Vec3::Z).abs() > 0.999);
            for (h, want) in a.half_extents_mm.iter().zip([20.0, 10.0, 5.0]) {
                assert!((h - want).abs() < 1e-3, "{h} against {want}");
            }
        }
    }
}
