//! Extended Gaussian image around a vertex (Horn 1984), made relative to the vertex.
//!
//! Horn's EGI maps each face's area to its normal's direction on the unit sphere. Relative to a
//! vertex and rotation-invariant: take the faces around the vertex (faces touching its
//! neighbourhood ball whose centroid lies within the ball's radius, which weighs the rim without
//! bias; the vertex's own faces always count) and histogram the angle between each face's normal and the vertex normal,
//! weighted by face area, in equal bins over [0, π], normalised to sum to 1. A flat region puts
//! all its weight in the first bin; a sharp ridge or a thin handle spreads it.
//!
//! Closed forms used in the tests: on a sphere the faces at polar angle θ from the vertex have
//! normals at angle θ, so a bin [θ1, θ2] of a cap holds (cos θ1 − cos θ2) / (1 − cos θmax) of the
//! area; at a cube corner all three faces' normals are at arccos(1/√3) ≈ 54.7° from the corner's.

use crate::neighbourhood::{Ball, Context};

/// The area-weighted histogram of normal angles around `v`.
pub fn histogram(ctx: &Context, v: u32, ball: &Ball, bins: usize) -> Vec<f32> {
    histograms(ctx, v, ball, &[ball.radius], bins)
        .pop()
        .unwrap()
}

/// Histograms for several radii (each at most `ball.radius`) in one pass over the ball's faces.
pub fn histograms(ctx: &Context, v: u32, ball: &Ball, radii: &[f32], bins: usize) -> Vec<Vec<f32>> {
    let n = ctx.vertex_normals[v as usize];
    let mut h = vec![vec![0f64; bins]; radii.len()];
    let mut add = |f: u32, own: bool| {
        let d2 = ctx.face_centroids[f as usize].distance_squared(ball.center);
        let a = ctx.face_areas[f as usize];
        let cos = ctx.face_normals[f as usize].dot(n).clamp(-1.0, 1.0);
        let b = ((cos.acos() as f64 / std::f64::consts::PI * bins as f64) as usize).min(bins - 1);
        for (k, &r) in radii.iter().enumerate() {
            if own || d2 <= r * r {
                h[k][b] += a;
            }
        }
    };
    crate::neighbourhood::FACE_STAMPS.with(|cell| {
        let mut pool = cell.borrow_mut();
        let seen = pool.get(ctx.faces.len());
        for &f in ctx.vertex_faces.row(v as usize) {
            seen.mark(f);
            add(f, true);
        }
        for &u in &ball.vertices {
            for &f in ctx.vertex_faces.row(u as usize) {
                if !seen.is_marked(f) {
                    seen.mark(f);
                    add(f, false);
                }
            }
        }
    });
    h.into_iter()
        .map(|row| {
            let total: f64 = row.iter().sum();
            row.iter()
                .map(|x| if total > 0.0 { (x / total) as f32 } else { 0.0 })
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curvature::tests::{cube, sphere};

    #[test]
    fn a_cube_corner_puts_everything_at_54_7_degrees() {
        let m = cube(10.0, 4);
        let ctx = Context::new(&m);
        let corner = m
            .positions
            .iter()
            .position(|p| p.x == 0.0 && p.y == 0.0 && p.z == 0.0)
            .unwrap() as u32;
        let ball = ctx.ball(corner, 1.0);
        let h = histogram(&ctx, corner, &ball, 18);
        // 54.7° falls in the 10°-wide bin [50°, 60°).
        assert!((h[5] - 1.0).abs() < 1e-6, "{h:?}");
    }

    #[test]
    fn a_sphere_cap_follows_the_closed_form() {
        let r = 10.0;
        let m = sphere(r, 5);
        let ctx = Context::new(&m);
        let v = (m.positions.len() / 2) as u32;
        let ball = ctx.ball(v, 6.0);
        let bins = 18;
        let h = histogram(&ctx, v, &ball, bins);
        let theta_max = 2.0 * (6.0f64 / (2.0 * r as f64)).asin();
        for (b, &got) in h.iter().enumerate() {
            let lo = (b as f64 / bins as f64 * std::f64::consts::PI).min(theta_max);
            let hi = ((b + 1) as f64 / bins as f64 * std::f64::consts::PI).min(theta_max);
            let want = (lo.cos() - hi.cos()) / (1.0 - theta_max.cos());
            assert!((got as f64 - want).abs() < 0.04, "bin {b}: {got} vs {want}");
        }
    }
}
