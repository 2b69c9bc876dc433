//! Which pairs of vertices people are shown (paper section 3).
//!
//! HIT images: the mesh rendered from a random direction with two labelled vertices that are both
//! visible in that view and far enough apart on screen to tell apart ([`image_pair`]); vertices
//! are drawn by surface area, so dense triangulations do not draw more questions. The selection
//! tool: users were "asked to select vertices over the whole mesh", so its pairs are spread over
//! regions covering the surface ([`Regions`]).

use glam::Vec3;
use mesh::Mesh;
use rand::{Rng, RngExt};
use serde::Serialize;

/// A mesh being labelled: its surface (as written to the data set) and latent saliency.
#[derive(Clone, Copy, Debug)]
pub struct Subject<'a> {
    pub mesh: &'a Mesh,
    pub latent: &'a [f32],
    /// Area around each vertex (a third of its faces' areas), mm²: how HIT images draw vertices.
    pub vertex_area: &'a [f64],
    /// How the selection tool draws vertices: people clicking "over the whole mesh" pick out
    /// small distinct parts (buttons, knobs) more often than their area alone would.
    pub tool_weight: &'a [f64],
}

/// Tool weights: each vertex's area divided by the square root of its part's area, so a part's
/// share of clicks grows with the square root of its area rather than with its area.
pub fn tool_weights(vertex_area: &[f64], vertex_part: &[u32]) -> Vec<f64> {
    let parts = vertex_part
        .iter()
        .map(|&p| p as usize + 1)
        .max()
        .unwrap_or(0);
    let mut part_area = vec![0.0f64; parts];
    for (a, &p) in vertex_area.iter().zip(vertex_part) {
        part_area[p as usize] += a;
    }
    vertex_area
        .iter()
        .zip(vertex_part)
        .map(|(a, &p)| a / part_area[p as usize].sqrt().max(1e-9))
        .collect()
}

/// Settings of the rendered HIT images.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ImageOptions {
    /// Image size in pixels (square). Default 160.
    pub pixels: u32,
    /// The two marked vertices are at least this many pixels apart. Default 14.
    pub min_pixels_apart: f32,
    /// A vertex is visible when it is at most this many pixels' worth of depth behind the
    /// surface seen at its pixel. Default 1.5.
    pub depth_tolerance_pixels: f32,
}

impl Default for ImageOptions {
    fn default() -> Self {
        ImageOptions {
            pixels: 160,
            min_pixels_apart: 14.0,
            depth_tolerance_pixels: 1.5,
        }
    }
}

/// A uniformly random unit vector.
pub fn random_direction(rng: &mut impl Rng) -> Vec3 {
    let z: f32 = rng.random_range(-1.0..1.0);
    let a: f32 = rng.random_range(0.0..std::f32::consts::TAU);
    let r = (1.0 - z * z).max(0.0).sqrt();
    Vec3::new(r * a.cos(), r * a.sin(), z)
}

/// Draws an index from `weights` (not all zero) in proportion to them.
fn weighted(indices: &[u32], weights: &[f64], rng: &mut impl Rng) -> u32 {
    let total: f64 = indices.iter().map(|&i| weights[i as usize]).sum();
    if total <= 0.0 {
        return indices[rng.random_range(0..indices.len())];
    }
    let mut t = rng.random::<f64>() * total;
    for &i in indices {
        t -= weights[i as usize];
        if t <= 0.0 {
            return i;
        }
    }
    *indices.last().unwrap()
}

/// One rendered view of a mesh: the vertices visible in it and where they are on screen (px).
#[derive(Clone, Debug, PartialEq)]
pub struct View {
    pub visible: Vec<u32>,
    pub screen: Vec<glam::Vec2>,
}

/// Renders the mesh from a random direction (random screen up) and lists the visible vertices:
/// those at most `depth_tolerance_pixels` behind the surface seen at their pixel.
pub fn render_view(subject: &Subject, options: &ImageOptions, rng: &mut impl Rng) -> View {
    let m = subject.mesh;
    let b = mesh::bounding_box(&m.positions);
    let radius = b.size().length() * 0.5;
    let dir = random_direction(rng);
    let up = random_direction(rng);
    let cam = raster::Camera::fit_sphere(
        b.center(),
        radius,
        dir,
        up,
        options.pixels,
        options.pixels,
        0.05,
    );
    let projected: Vec<Vec3> = m.positions.iter().map(|&p| cam.project(p)).collect();
    let z = raster::rasterize(&projected, &m.faces, options.pixels, options.pixels);
    let tol = options.depth_tolerance_pixels * cam.mm_per_pixel();
    let visible: Vec<u32> = (0..m.positions.len() as u32)
        .filter(|&v| {
            let s = projected[v as usize];
            z.depth_at(s.x, s.y).is_some_and(|d| s.z <= d + tol)
        })
        .collect();
    let screen = visible
        .iter()
        .map(|&v| projected[v as usize].truncate())
        .collect();
    View { visible, screen }
}

/// `per_mesh` random views of every subject, rendered in parallel; each subject's views come
/// from its own generator seeded by `seed` and its index, so the result does not depend on the
/// thread count.
pub fn render_views(
    subjects: &[Subject],
    per_mesh: usize,
    options: &ImageOptions,
    seed: u64,
) -> Vec<Vec<View>> {
    use rand::SeedableRng;
    use rayon::prelude::*;
    subjects
        .par_iter()
        .enumerate()
        .map(|(i, s)| {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(shapes::mix_seed(i as u64, seed));
            (0..per_mesh)
                .map(|_| render_view(s, options, &mut rng))
                .collect()
        })
        .collect()
}

/// Two vertices both visible in one of `views`, at least `min_pixels_apart` apart on screen,
/// drawn by surface area; `None` when the view drawn shows too little (the caller tries again).
pub fn image_pair(
    subject: &Subject,
    views: &[View],
    options: &ImageOptions,
    rng: &mut impl Rng,
) -> Option<(u32, u32)> {
    let view = &views[rng.random_range(0..views.len())];
    if view.visible.len() < 2 {
        return None;
    }
    let pick = |rng: &mut _| {
        let v = weighted(&view.visible, subject.vertex_area, rng);
        let i = view.visible.binary_search(&v).expect("drawn from the list");
        (v, view.screen[i])
    };
    let (a, sa) = pick(rng);
    for _ in 0..20 {
        let (b, sb) = pick(rng);
        if b != a && sa.distance(sb) >= options.min_pixels_apart {
            return Some((a, b));
        }
    }
    None
}

/// Regions covering a mesh, for spreading the selection tool's pairs over the whole surface:
/// `k` seeds by farthest-point sampling, every vertex in the region of its nearest seed.
#[derive(Clone, Debug)]
pub struct Regions {
    pub members: Vec<Vec<u32>>,
}

impl Regions {
    pub fn new(m: &Mesh, k: usize, rng: &mut impl Rng) -> Regions {
        let n = m.positions.len();
        let k = k.clamp(1, n);
        let mut seeds = vec![rng.random_range(0..n)];
        let mut dist: Vec<f32> = m
            .positions
            .iter()
            .map(|p| p.distance(m.positions[seeds[0]]))
            .collect();
        while seeds.len() < k {
            let next = (0..n).max_by(|&a, &b| dist[a].total_cmp(&dist[b])).unwrap();
            seeds.push(next);
            for (d, p) in dist.iter_mut().zip(&m.positions) {
                *d = d.min(p.distance(m.positions[next]));
            }
        }
        let mut members = vec![Vec::new(); k];
        for (v, p) in m.positions.iter().enumerate() {
            let r = (0..k)
                .min_by(|&a, &b| {
                    p.distance_squared(m.positions[seeds[a]])
                        .total_cmp(&p.distance_squared(m.positions[seeds[b]]))
                })
                .unwrap();
            members[r].push(v as u32);
        }
        members.retain(|r| !r.is_empty());
        Regions { members }
    }

    /// A vertex of region `r`, by surface area.
    pub fn draw(&self, r: usize, weights: &[f64], rng: &mut impl Rng) -> u32 {
        weighted(&self.members[r], weights, rng)
    }
}
