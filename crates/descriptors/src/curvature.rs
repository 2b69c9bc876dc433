//! Gaussian and mean curvature per vertex (the discrete estimators compared by Surazhsky, Magid,
//! Soldea, Elber and Rivlin 2003), then averaged over a neighbourhood.
//!
//! - Gaussian curvature by the angle deficit: K = (2π − Σ corner angles) / A, with A the vertex's
//!   mixed Voronoi area (Meyer, Desbrun, Schröder and Barr 2003; π instead of 2π on a boundary
//!   vertex).
//! - Mean curvature by the cotangent Laplacian: Δx = 1/(2A) Σ_j (cot α_ij + cot β_ij)(x_j − x_i)
//!   and H = −(Δx · n) / 2, positive where the surface is convex with outward normals (a sphere of
//!   radius R has K = 1/R² and H = 1/R).
//!
//! As features, the curvatures are averaged (area-weighted) over a neighbourhood ball, made
//! scale-free (K × diagonal², H × diagonal) and compressed with asinh, because raw curvatures of
//! scanned meshes have very heavy tails that a linear model cannot use.

use crate::neighbourhood::{Ball, Context};
use mesh::Mesh;

/// Per-vertex curvatures and areas.
pub struct Curvatures {
    pub gaussian: Vec<f64>,
    pub mean: Vec<f64>,
    pub area: Vec<f64>,
}

/// The angle deficit of every vertex (2π − Σ angles, or π − Σ on the boundary), in radians.
pub fn angle_deficits(mesh: &Mesh) -> Vec<f64> {
    let edges = mesh::topology::Edges::build(&mesh.faces);
    let mut boundary = vec![false; mesh.positions.len()];
    for e in 0..edges.len() {
        if edges.valence(e) == 1 {
            for v in edges.edges[e] {
                boundary[v as usize] = true;
            }
        }
    }
    let mut sum = vec![0f64; mesh.positions.len()];
    for f in 0..mesh.faces.len() {
        let p = mesh.triangle(f).map(|x| x.as_dvec3());
        for i in 0..3 {
            let (a, b) = (p[(i + 1) % 3] - p[i], p[(i + 2) % 3] - p[i]);
            sum[mesh.faces[f][i] as usize] += a.angle_between(b);
        }
    }
    sum.iter()
        .zip(&boundary)
        .map(|(s, &b)| {
            if b {
                std::f64::consts::PI - s
            } else {
                std::f64::consts::TAU - s
            }
        })
        .collect()
}

/// The mixed Voronoi area of every vertex (Meyer et al. 2003): the Voronoi region inside
/// non-obtuse triangles, and half (at the obtuse corner) or a quarter (elsewhere) of an obtuse
/// triangle's area. They sum to the surface area.
pub fn mixed_areas(mesh: &Mesh) -> Vec<f64> {
    let mut a = vec![0f64; mesh.positions.len()];
    for f in 0..mesh.faces.len() {
        let p = mesh.triangle(f).map(|x| x.as_dvec3());
        let idx = mesh.faces[f];
        let area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).length();
        if area <= 0.0 {
            continue;
        }
        let cot = |i: usize| {
            let (u, v) = (p[(i + 1) % 3] - p[i], p[(i + 2) % 3] - p[i]);
            u.dot(v) / u.cross(v).length()
        };
        let obtuse = (0..3).find(|&i| {
            let (u, v) = (p[(i + 1) % 3] - p[i], p[(i + 2) % 3] - p[i]);
            u.dot(v) < 0.0
        });
        for i in 0..3 {
            a[idx[i] as usize] += match obtuse {
                None => {
                    let (j, k) = ((i + 1) % 3, (i + 2) % 3);
                    (p[j].distance_squared(p[i]) * cot(k) + p[k].distance_squared(p[i]) * cot(j))
                        / 8.0
                }
                Some(o) if o == i => area / 2.0,
                Some(_) => area / 4.0,
            };
        }
    }
    a
}

/// Gaussian and mean curvature of every vertex.
pub fn vertex_curvatures(mesh: &Mesh, ctx: &Context) -> Curvatures {
    let n = mesh.positions.len();
    let deficit = angle_deficits(mesh);
    let areas = mixed_areas(mesh);
    let mut lap = vec![glam::DVec3::ZERO; n];
    for f in 0..mesh.faces.len() {
        let p = mesh.triangle(f).map(|x| x.as_dvec3());
        let idx = mesh.faces[f];
        for i in 0..3 {
            // The angle at corner i is opposite edge (i+1, i+2).
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let (u, v) = (p[j] - p[i], p[k] - p[i]);
            let cross = u.cross(v).length();
            if cross <= 0.0 {
                continue;
            }
            let cot = u.dot(v) / cross;
            let d = p[k] - p[j];
            lap[idx[j] as usize] += cot * d;
            lap[idx[k] as usize] -= cot * d;
        }
    }
    let mut gaussian = vec![0f64; n];
    let mut mean = vec![0f64; n];
    for v in 0..n {
        let a = areas[v];
        if a <= 0.0 {
            continue;
        }
        gaussian[v] = deficit[v] / a;
        let delta = lap[v] / (2.0 * a);
        mean[v] = -0.5 * delta.dot(ctx.vertex_normals[v].as_dvec3());
    }
    Curvatures {
        gaussian,
        mean,
        area: ctx.vertex_areas.clone(),
    }
}

/// Area-weighted mean curvatures over a ball, as scale-free, asinh-compressed features.
pub fn averaged(c: &Curvatures, ball: &Ball, diagonal: f32) -> (f32, f32) {
    let (mut k, mut h, mut a) = (0.0, 0.0, 0.0);
    for &v in &ball.vertices {
        let w = c.area[v as usize];
        k += w * c.gaussian[v as usize];
        h += w * c.mean[v as usize];
        a += w;
    }
    if a <= 0.0 {
        return (0.0, 0.0);
    }
    let d = diagonal as f64;
    (
        ((k / a) * d * d).asinh() as f32,
        ((h / a) * d).asinh() as f32,
    )
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use glam::Vec3;

    /// An icosphere of radius `r` after `level` subdivisions.
    pub fn sphere(r: f32, level: usize) -> Mesh {
        testmeshes::icosphere(Vec3::ZERO, r, level as u32)
    }

    /// A closed cube [0, s]³ with each face split into an n x n grid, outward.
    pub fn cube(s: f32, n: usize) -> Mesh {
        let mut m = Mesh::default();
        for axis in 0..3 {
            for side in [0.0f32, 1.0] {
                let mut face = Mesh::default();
                for i in 0..=n {
                    for j in 0..=n {
                        let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
                        let mut c = [0f32; 3];
                        c[axis] = side;
                        c[(axis + 1) % 3] = u;
                        c[(axis + 2) % 3] = v;
                        face.positions.push(Vec3::from_array(c) * s);
                    }
                }
                let id = |i: usize, j: usize| (i * (n + 1) + j) as u32;
                for i in 0..n {
                    for j in 0..n {
                        let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                        if side == 1.0 {
                            face.faces.extend([[a, b, c], [a, c, d]]);
                        } else {
                            face.faces.extend([[a, c, b], [a, d, c]]);
                        }
                    }
                }
                m.append(&face);
            }
        }
        let (w, _) = mesh::weld::weld(&m, 1e-4);
        assert!(mesh::volume::signed_volume(&w) > 0.0);
        w
    }

    #[test]
    fn a_cube_corner_has_an_angle_deficit_of_half_pi() {
        let m = cube(10.0, 3);
        let d = angle_deficits(&m);
        let corner = m.positions.iter().position(|p| *p == Vec3::ZERO).unwrap();
        assert!(
            (d[corner] - std::f64::consts::FRAC_PI_2).abs() < 1e-9,
            "{}",
            d[corner]
        );
        // Edge and face-interior vertices are flat: no deficit. The total is 4π (Gauss-Bonnet).
        let total: f64 = d.iter().sum();
        assert!((total - 4.0 * std::f64::consts::PI).abs() < 1e-9);
        let mid = m
            .positions
            .iter()
            .position(|p| p.x == 0.0 && p.y > 0.0 && p.y < 10.0 && p.z > 0.0 && p.z < 10.0)
            .unwrap();
        assert!(d[mid].abs() < 1e-9);
    }

    #[test]
    fn mixed_areas_sum_to_the_surface_area() {
        for m in [sphere(3.0, 2), cube(4.0, 3)] {
            let total: f64 = mixed_areas(&m).iter().sum();
            assert!((total - mesh::normals::surface_area(&m)).abs() < 1e-9 * total);
        }
    }

    #[test]
    fn a_sphere_has_k_one_over_r_squared_and_h_one_over_r() {
        let r = 7.0;
        let m = sphere(r, 4);
        let ctx = Context::new(&m);
        let c = vertex_curvatures(&m, &ctx);
        let k = c.gaussian.iter().sum::<f64>() / c.gaussian.len() as f64;
        for v in 0..m.positions.len() {
            assert!(
                (c.gaussian[v] * (r * r) as f64 - 1.0).abs() < 0.05,
                "vertex {v}: K R² = {}",
                c.gaussian[v] * (r * r) as f64
            );
        }
        let h = c.mean.iter().sum::<f64>() / c.mean.len() as f64;
        assert!(
            (k * (r * r) as f64 - 1.0).abs() < 0.02,
            "K R² = {}",
            k * (r * r) as f64
        );
        assert!((h * r as f64 - 1.0).abs() < 0.02, "H R = {}", h * r as f64);
        for v in 0..m.positions.len() {
            assert!(
                (c.mean[v] * r as f64 - 1.0).abs() < 0.03,
                "vertex {v}: H R = {}",
                c.mean[v] * r as f64
            );
        }
    }

    #[test]
    fn an_inside_out_sphere_has_negative_mean_curvature() {
        let mut m = sphere(5.0, 3);
        m.flip();
        let ctx = Context::new(&m);
        let c = vertex_curvatures(&m, &ctx);
        assert!(c.mean.iter().all(|&h| h < 0.0));
    }
}
