//! D2 shape distribution relative to a vertex (Osada, Funkhouser, Chazelle and Dobkin 2001).
//!
//! Osada's D2 is the histogram of distances between random pairs of surface points. Relative to a
//! vertex, one end of every pair is the vertex: the histogram of distances from the vertex to
//! random points spread uniformly over the surface (area-weighted), divided by the bounding-box
//! diagonal, in equal bins over [0, 1], normalised to sum to 1. It tells whether a vertex sits at
//! an end of the object (a long tail of distances) or in its middle.
//!
//! Closed form used in the tests: from a point on a sphere of radius R, the distance to a uniform
//! random point of the sphere has density d / (2 R²) on [0, 2R].

use glam::Vec3;
use mesh::Mesh;
use mesh::normals::face_areas;
use rand::{RngExt, SeedableRng};

/// A fixed set of area-weighted random surface points.
pub struct SurfaceSamples {
    pub points: Vec<Vec3>,
}

impl SurfaceSamples {
    /// `count` points, uniform over the surface, from a seeded generator.
    pub fn new(mesh: &Mesh, count: usize, seed: u64) -> SurfaceSamples {
        let areas = face_areas(mesh);
        let mut cdf = Vec::with_capacity(areas.len());
        let mut acc = 0.0;
        for a in &areas {
            acc += a;
            cdf.push(acc);
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let points = (0..count)
            .map(|_| {
                let t = rng.random::<f64>() * acc;
                let f = cdf.partition_point(|&c| c < t).min(areas.len() - 1);
                let [a, b, c] = mesh.triangle(f);
                let (mut u, mut v) = (rng.random::<f32>(), rng.random::<f32>());
                if u + v > 1.0 {
                    (u, v) = (1.0 - u, 1.0 - v);
                }
                a + (b - a) * u + (c - a) * v
            })
            .collect();
        SurfaceSamples { points }
    }

    /// The normalised histogram of distances from `p` (divided by `diagonal`) in `bins` bins.
    pub fn histogram(&self, p: Vec3, diagonal: f32, bins: usize) -> Vec<f32> {
        let mut h = vec![0f32; bins];
        for q in &self.points {
            let d = q.distance(p) / diagonal;
            let b = ((d * bins as f32) as usize).min(bins - 1);
            h[b] += 1.0;
        }
        let n = self.points.len().max(1) as f32;
        h.iter_mut().for_each(|x| *x /= n);
        h
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curvature::tests::sphere;

    #[test]
    fn d2_of_a_sphere_follows_its_closed_form() {
        let r = 10.0;
        let m = sphere(r, 4);
        let s = SurfaceSamples::new(&m, 40_000, 1);
        let p = m.positions[0];
        // Bins over [0, 2R] by passing 2R as the "diagonal": CDF F(d) = d² / (4 R²).
        let bins = 10;
        let h = s.histogram(p, 2.0 * r, bins);
        for (b, &got) in h.iter().enumerate() {
            let (lo, hi) = (b as f32 / bins as f32, (b + 1) as f32 / bins as f32);
            let want = hi * hi - lo * lo;
            assert!((got - want).abs() < 0.012, "bin {b}: {got} vs {want}");
        }
    }
}
