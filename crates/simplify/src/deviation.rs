//! Measured geometric error of a simplification: the distance from every vertex of the original
//! surface to the nearest point of the simplified one (a one-sided, vertex-sampled Hausdorff
//! distance), in mm.
//!
//! Nearest triangles are found through a uniform grid of the simplified triangles' bounding
//! boxes, searched in growing shells of cells until no closer triangle can exist; the closest
//! point on a triangle follows Ericson, *Real-Time Collision Detection*, section 5.1.5.

use glam::DVec3;
use mesh::Mesh;
use rayon::prelude::*;
use std::collections::HashMap;

/// Distances from the original vertices to the simplified surface, mm.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Deviation {
    pub max_mm: f64,
    pub mean_mm: f64,
}

/// The closest point to `p` on triangle `(a, b, c)`.
pub fn closest_point_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = va + vb + vc;
    if denom.abs() < f64::MIN_POSITIVE {
        return a;
    }
    a + ab * (vb / denom) + ac * (vc / denom)
}

/// Measures how far `original` points lie from the surface of `simplified`.
pub fn surface_deviation(original: &[mesh::Vec3], simplified: &Mesh) -> Deviation {
    if original.is_empty() || simplified.faces.is_empty() {
        return Deviation::default();
    }
    let tris: Vec<[DVec3; 3]> = (0..simplified.faces.len())
        .map(|f| simplified.triangle(f).map(|p| p.as_dvec3()))
        .collect();
    let area: f64 = tris
        .iter()
        .map(|t| 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).length())
        .sum();
    let bounds = mesh::bounding_box(&simplified.positions);
    let cell = (2.0 * (area / tris.len() as f64).sqrt())
        .max(bounds.diagonal() as f64 * 1e-3)
        .max(1e-9);
    let cell_of = |p: DVec3| (p / cell).floor().as_ivec3();
    let mut grid: HashMap<glam::IVec3, Vec<u32>> = HashMap::new();
    for (i, t) in tris.iter().enumerate() {
        let lo = cell_of(t[0].min(t[1]).min(t[2]));
        let hi = cell_of(t[0].max(t[1]).max(t[2]));
        for x in lo.x..=hi.x {
            for y in lo.y..=hi.y {
                for z in lo.z..=hi.z {
                    grid.entry(glam::IVec3::new(x, y, z))
                        .or_default()
                        .push(i as u32);
                }
            }
        }
    }
    let (glo, ghi) = (
        cell_of(bounds.min.as_dvec3()),
        cell_of(bounds.max.as_dvec3()),
    );
    let max_ring = (ghi - glo).abs().max_element() + 2;
    let nearest = |p: DVec3| -> f64 {
        let c = cell_of(p);
        let mut best = f64::INFINITY;
        for r in 0i32..=max_ring + (c - glo).abs().max_element() + (c - ghi).abs().max_element() {
            // Every triangle in shell r is at least (r - 1) cells away.
            if best.is_finite() && (r as f64 - 1.0) * cell > best {
                break;
            }
            for x in -r..=r {
                for y in -r..=r {
                    for z in -r..=r {
                        if x.abs().max(y.abs()).max(z.abs()) != r {
                            continue;
                        }
                        if let Some(list) = grid.get(&(c + glam::IVec3::new(x, y, z))) {
                            for &t in list {
                                let [a, b, cc] = tris[t as usize];
                                let d = closest_point_on_triangle(p, a, b, cc).distance(p);
                                best = best.min(d);
                            }
                        }
                    }
                }
            }
        }
        best
    };
    let d: Vec<f64> = original.par_iter().map(|p| nearest(p.as_dvec3())).collect();
    let max_mm = d.iter().copied().fold(0.0, f64::max);
    let mean_mm = d.iter().sum::<f64>() / d.len() as f64;
    Deviation { max_mm, mean_mm }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_points_in_each_region() {
        let (a, b, c) = (DVec3::ZERO, DVec3::X, DVec3::Y);
        assert!(
            (closest_point_on_triangle(DVec3::new(0.2, 0.2, 3.0), a, b, c)
                - DVec3::new(0.2, 0.2, 0.0))
            .length()
                < 1e-12
        );
        assert_eq!(
            closest_point_on_triangle(DVec3::new(-1.0, -1.0, 0.0), a, b, c),
            a
        );
        assert_eq!(
            closest_point_on_triangle(DVec3::new(0.5, -2.0, 0.0), a, b, c),
            DVec3::new(0.5, 0.0, 0.0)
        );
        let q = closest_point_on_triangle(DVec3::new(1.0, 1.0, 0.0), a, b, c);
        assert!((q - DVec3::new(0.5, 0.5, 0.0)).length() < 1e-12);
    }

    #[test]
    fn deviation_of_a_surface_from_itself_is_zero_and_offset_is_measured() {
        let m = crate::test_meshes::uv_sphere(10.0, 12, 16);
        assert!(surface_deviation(&m.positions, &m).max_mm < 1e-5);
        let far: Vec<mesh::Vec3> = m.positions.iter().map(|p| *p * 1.2).collect();
        let d = surface_deviation(&far, &m);
        // Vertices pushed out by 20 % of the radius lie about 2 mm from the sphere.
        assert!((d.max_mm - 2.0).abs() < 0.05, "{d:?}");
    }
}
