//! A light-field-like descriptor around a vertex (after Chen, Tian, Shen and Ouhyoung 2003).
//!
//! Chen et al. describe a whole model by its silhouettes from many views. Relative to a vertex:
//! render depth images from the 14 standard views (the 6 axis directions and the 8 cube corners,
//! the mesh fitted to each image), and in every view where the vertex is visible look at a window
//! around its projection split into concentric rings. Per ring: the fraction of pixels covered by
//! the mesh (the local silhouette) and the mean depth of the covered pixels relative to the
//! vertex, divided by the diagonal (positive = farther from the viewer). Both are averaged over
//! the views, and the fraction of views that see the vertex is the last feature. Rings make it
//! invariant to rotation in the image plane. A vertex seen in no view uses every view.

use glam::{Vec2, Vec3};
use mesh::Mesh;
use raster::{Camera, NO_FACE, ZBuffer, rasterize};

/// The 14 view directions: 6 axes and 8 cube corners.
pub fn view_directions() -> Vec<Vec3> {
    let mut d = vec![
        Vec3::X,
        Vec3::NEG_X,
        Vec3::Y,
        Vec3::NEG_Y,
        Vec3::Z,
        Vec3::NEG_Z,
    ];
    for i in 0..8 {
        let s = |b: usize| if i >> b & 1 == 1 { 1.0 } else { -1.0 };
        d.push(Vec3::new(s(0), s(1), s(2)).normalize());
    }
    d
}

/// Depth images of a mesh from the standard views, with each vertex's screen position.
pub struct Views {
    views: Vec<(Camera, ZBuffer, Vec<Vec3>)>,
    window: f32,
}

impl Views {
    pub fn new(mesh: &Mesh, size: u32) -> Views {
        let b = mesh::bounding_box(&mesh.positions);
        let (center, radius) = (b.center(), (b.diagonal() * 0.5).max(1e-6));
        let views = view_directions()
            .into_iter()
            .map(|d| {
                let cam = Camera::fit_sphere(center, radius, d, Vec3::Z, size, size, 0.02);
                let screen: Vec<Vec3> = mesh.positions.iter().map(|&p| cam.project(p)).collect();
                let z = rasterize(&screen, &mesh.faces, size, size);
                (cam, z, screen)
            })
            .collect();
        Views {
            views,
            window: 0.08 * size as f32,
        }
    }

    /// The descriptor of vertex `v`: (cover, depth) per ring, then the visible-view fraction.
    pub fn descriptor(&self, _mesh: &Mesh, v: u32, rings: usize, diagonal: f32) -> Vec<f32> {
        let visible: Vec<usize> = (0..self.views.len())
            .filter(|&i| self.visible(i, v))
            .collect();
        let use_views: Vec<usize> = if visible.is_empty() {
            (0..self.views.len()).collect()
        } else {
            visible.clone()
        };
        let mut acc = vec![0f32; 2 * rings];
        for &i in &use_views {
            let (_, z, screen) = &self.views[i];
            for (k, (c, d)) in ring_stats(z, screen[v as usize], self.window, rings)
                .into_iter()
                .enumerate()
            {
                acc[2 * k] += c;
                acc[2 * k + 1] += d / diagonal;
            }
        }
        let n = use_views.len() as f32;
        let mut out: Vec<f32> = acc.into_iter().map(|x| x / n).collect();
        out.push(visible.len() as f32 / self.views.len() as f32);
        out
    }

    /// A vertex is visible when the covered pixel nearest to its projection (within one pixel,
    /// for vertices on a silhouette) shows a surface at about its depth.
    fn visible(&self, view: usize, v: u32) -> bool {
        let (cam, z, screen) = &self.views[view];
        let s = screen[v as usize];
        let (cx, cy) = (s.x.floor() as i64, s.y.floor() as i64);
        let mut best: Option<(f32, f32)> = None;
        for dy in -1..=1 {
            for dx in -1..=1 {
                let (x, y) = (cx + dx, cy + dy);
                if x < 0 || y < 0 || x >= z.width as i64 || y >= z.height as i64 {
                    continue;
                }
                let i = z.index(x as u32, y as u32);
                if z.face[i] == NO_FACE {
                    continue;
                }
                let d2 = (x as f32 + 0.5 - s.x).powi(2) + (y as f32 + 0.5 - s.y).powi(2);
                if best.is_none_or(|(bd, _)| d2 < bd) {
                    best = Some((d2, z.depth[i]));
                }
            }
        }
        best.is_some_and(|(_, d)| s.z <= d + 2.0 * cam.mm_per_pixel())
    }
}

/// Per ring of a window of `radius` pixels around screen point `s`: (covered fraction, mean depth
/// of covered pixels minus the point's depth, in mm).
pub fn ring_stats(z: &ZBuffer, s: Vec3, radius: f32, rings: usize) -> Vec<(f32, f32)> {
    let mut count = vec![0u32; rings];
    let mut covered = vec![0u32; rings];
    let mut depth = vec![0f32; rings];
    // Samples every other pixel on a grid centred on the projection itself (offsets ±1, ±3, ...),
    // so the rings are symmetric around the vertex wherever it falls inside its pixel.
    let r = radius.ceil() as i32;
    let c = Vec2::new(s.x, s.y);
    for oy in (-r + 1..r).step_by(2) {
        for ox in (-r + 1..r).step_by(2) {
            let p = c + Vec2::new(ox as f32, oy as f32);
            let dist = p.distance(c);
            if dist >= radius {
                continue;
            }
            let k = ((dist / radius) * rings as f32) as usize;
            count[k] += 1;
            let (x, y) = (p.x.floor() as i64, p.y.floor() as i64);
            if x < 0 || y < 0 || x >= z.width as i64 || y >= z.height as i64 {
                continue;
            }
            let i = z.index(x as u32, y as u32);
            if z.face[i] != NO_FACE {
                covered[k] += 1;
                depth[k] += z.depth[i] - s.z;
            }
        }
    }
    (0..rings)
        .map(|k| {
            let cover = if count[k] > 0 {
                covered[k] as f32 / count[k] as f32
            } else {
                0.0
            };
            let d = if covered[k] > 0 {
                depth[k] / covered[k] as f32
            } else {
                0.0
            };
            (cover, d)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A flat 100 x 100 mm square at z = 0 split into a 10 x 10 grid.
    fn plate() -> Mesh {
        let n = 10;
        let mut p = Vec::new();
        for i in 0..=n {
            for j in 0..=n {
                p.push(Vec3::new(i as f32 * 10.0, j as f32 * 10.0, 0.0));
            }
        }
        let id = |i: usize, j: usize| (i * (n + 1) + j) as u32;
        let mut f = Vec::new();
        for i in 0..n {
            for j in 0..n {
                f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        Mesh::new(p, f, None).unwrap()
    }

    #[test]
    fn from_above_a_plate_centre_is_fully_covered_and_a_corner_a_quarter() {
        let m = plate();
        let cam = Camera::fit_sphere(
            Vec3::new(50.0, 50.0, 0.0),
            71.0,
            Vec3::Z,
            Vec3::Y,
            200,
            200,
            0.02,
        );
        let s: Vec<Vec3> = m.positions.iter().map(|&p| cam.project(p)).collect();
        let z = rasterize(&s, &m.faces, 200, 200);
        let centre = 5 * 11 + 5;
        for (c, d) in ring_stats(&z, s[centre], 16.0, 4) {
            assert!((c - 1.0).abs() < 1e-6 && d.abs() < 1e-4, "{c} {d}");
        }
        for (k, (c, _)) in ring_stats(&z, s[0], 16.0, 4).into_iter().enumerate() {
            assert!((c - 0.25).abs() < 0.08, "ring {k}: {c}");
        }
    }

    #[test]
    fn every_vertex_of_a_plate_is_seen_by_the_top_and_bottom_views() {
        let m = plate();
        let views = Views::new(&m, 100);
        for v in 0..m.positions.len() as u32 {
            let d = views.descriptor(&m, v, 4, 141.0);
            // Top and bottom always; edge-on side views never show a flat plate.
            assert!(
                d[8] >= 2.0 / 14.0 && d[8] <= 10.0 / 14.0,
                "vertex {v}: {}",
                d[8]
            );
        }
    }
}
