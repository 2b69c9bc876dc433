use glam::{Vec2, Vec3};
use rayon::prelude::*;

/// Marks a pixel no face covers.
pub const NO_FACE: u32 = u32::MAX;

/// Depth and face index per pixel, row-major from the top-left.
#[derive(Clone, Debug, PartialEq)]
pub struct ZBuffer {
    pub width: u32,
    pub height: u32,
    /// Nearest depth (mm along the view direction); `f32::INFINITY` where empty.
    pub depth: Vec<f32>,
    /// The face seen at each pixel, or [`NO_FACE`].
    pub face: Vec<u32>,
}

impl ZBuffer {
    pub fn new(width: u32, height: u32) -> ZBuffer {
        let n = width as usize * height as usize;
        ZBuffer {
            width,
            height,
            depth: vec![f32::INFINITY; n],
            face: vec![NO_FACE; n],
        }
    }

    #[inline]
    pub fn index(&self, x: u32, y: u32) -> usize {
        y as usize * self.width as usize + x as usize
    }

    /// Depth at the pixel containing screen point (x, y), if inside the image.
    pub fn depth_at(&self, x: f32, y: f32) -> Option<f32> {
        if x < 0.0 || y < 0.0 || x >= self.width as f32 || y >= self.height as f32 {
            return None;
        }
        Some(self.depth[self.index(x as u32, y as u32)])
    }

    /// How many pixels show a face.
    pub fn covered(&self) -> usize {
        self.face.iter().filter(|&&f| f != NO_FACE).count()
    }
}

/// Rasterizes faces given in screen space (see [`crate::Camera::project`]) into a new buffer.
pub fn rasterize(screen: &[Vec3], faces: &[[u32; 3]], width: u32, height: u32) -> ZBuffer {
    let mut z = ZBuffer::new(width, height);
    rasterize_into(&mut z, screen, faces);
    z
}

/// Like [`rasterize`] but on the calling thread only (same result): for callers that already
/// render many images in parallel, where banding would only add binning work.
pub fn rasterize_serial(screen: &[Vec3], faces: &[[u32; 3]], width: u32, height: u32) -> ZBuffer {
    let mut z = ZBuffer::new(width, height);
    let (w, h) = (width as usize, height as usize);
    if w > 0 && h > 0 {
        for (f, tri) in faces.iter().enumerate() {
            draw(&mut z.depth, &mut z.face, w, 0, h, screen, tri, f as u32);
        }
    }
    z
}

/// Rows per parallel band.
const BAND: usize = 64;

/// Rasterizes into an existing buffer (keeping what is nearer already).
pub fn rasterize_into(z: &mut ZBuffer, screen: &[Vec3], faces: &[[u32; 3]]) {
    let (w, h) = (z.width as usize, z.height as usize);
    if w == 0 || h == 0 {
        return;
    }
    let bands = h.div_ceil(BAND);
    if bands == 1 || faces.len() < 256 {
        let (depth, face) = (&mut z.depth[..], &mut z.face[..]);
        for (f, tri) in faces.iter().enumerate() {
            draw(depth, face, w, 0, h, screen, tri, f as u32);
        }
        return;
    }
    // Bin faces by the bands their bounding boxes touch, then draw bands in parallel; each band
    // writes only its own rows, and faces are drawn in index order within a band, so the result is
    // the same for any thread count.
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); bands];
    for (f, tri) in faces.iter().enumerate() {
        let ys = tri.map(|v| screen[v as usize].y);
        let lo = ys
            .iter()
            .cloned()
            .fold(f32::INFINITY, f32::min)
            .floor()
            .max(0.0) as usize;
        let hi = ys.iter().cloned().fold(f32::NEG_INFINITY, f32::max).ceil();
        if hi.is_nan() || hi < 0.0 || lo >= h {
            continue;
        }
        let hi = (hi as usize).min(h - 1);
        for b in lo / BAND..=hi / BAND {
            bins[b].push(f as u32);
        }
    }
    z.depth
        .par_chunks_mut(BAND * w)
        .zip(z.face.par_chunks_mut(BAND * w))
        .zip(bins.par_iter())
        .enumerate()
        .for_each(|(b, ((depth, face), bin))| {
            let y0 = b * BAND;
            let y1 = (y0 + BAND).min(h);
            for &f in bin {
                draw(depth, face, w, y0, y1, screen, &faces[f as usize], f);
            }
        });
}

#[inline]
fn edge(a: Vec2, b: Vec2, p: Vec2) -> f32 {
    (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x)
}

/// True when edge a->b is a top or left edge of a triangle with positive area in this orientation
/// (y grows downwards, so "positive" means clockwise on screen).
#[inline]
fn top_left(a: Vec2, b: Vec2) -> bool {
    let d = b - a;
    (d.y == 0.0 && d.x > 0.0) || d.y < 0.0
}

#[inline(always)]
fn min3(a: f32, b: f32, c: f32) -> f32 {
    let m = if a < b { a } else { b };
    if m < c { m } else { c }
}

#[inline(always)]
fn max3(a: f32, b: f32, c: f32) -> f32 {
    let m = if a > b { a } else { b };
    if m > c { m } else { c }
}

/// The pixels `lo..=hi` (clipped to `start..end`) whose centres `i + 0.5` lie in `[lo_f, hi_f]`:
/// `ceil(lo_f - 0.5)` and `floor(hi_f - 0.5)`, computed without libm calls. Rounding can only
/// widen the span by a pixel, which the exact inside test then rejects, so the output is the
/// same as with exact rounding.
#[inline(always)]
fn pixel_span(lo_f: f32, hi_f: f32, start: i64, end: i64) -> (i64, i64) {
    const OFF: f32 = 4.0;
    let (s, e) = (start as f32 - 2.0, end as f32 + 2.0);
    // Clamp into [start - 2, end + 2] (comparisons also turn NaN into the bounds) and shift
    // positive so truncation is floor.
    let l = if lo_f - 0.5 > s { lo_f - 0.5 } else { s };
    let l = if l < e { l } else { e } + OFF;
    let h = if hi_f - 0.5 > s { hi_f - 0.5 } else { s };
    let h = if h < e { h } else { e } + OFF;
    let lt = l as i64;
    let first = lt + ((lt as f32) < l) as i64 - OFF as i64;
    let last = h as i64 - OFF as i64;
    (first.max(start), last.min(end - 1))
}

/// Draws one triangle into rows `y0..y1` of the buffer slices (which start at row `y0`).
#[inline]
fn draw(
    depth: &mut [f32],
    face: &mut [u32],
    w: usize,
    y0: usize,
    y1: usize,
    screen: &[Vec3],
    tri: &[u32; 3],
    f: u32,
) {
    let [mut a, mut b, c] = tri.map(|v| screen[v as usize]);
    // Only pixels whose centres (x + 0.5, y + 0.5) lie inside the bounding box can be covered:
    // this tight box makes most sub-pixel triangles of dense meshes exit here, before any other
    // work.
    let (minx, maxx) = pixel_span(min3(a.x, b.x, c.x), max3(a.x, b.x, c.x), 0, w as i64);
    if minx > maxx {
        return;
    }
    let (miny, maxy) = pixel_span(
        min3(a.y, b.y, c.y),
        max3(a.y, b.y, c.y),
        y0 as i64,
        y1 as i64,
    );
    if miny > maxy {
        return;
    }
    let mut area = edge(a.truncate(), b.truncate(), c.truncate());
    if area == 0.0 || !area.is_finite() {
        return;
    }
    if area < 0.0 {
        std::mem::swap(&mut a, &mut b);
        area = -area;
    }
    let (a2, b2, c2) = (a.truncate(), b.truncate(), c.truncate());
    // Edge functions: w0 for edge b->c (weight of a), w1 for c->a (weight of b), w2 for a->b.
    // A pixel centre exactly on an edge belongs to the triangle only for top and left edges.
    let (tl0, tl1, tl2) = (top_left(b2, c2), top_left(c2, a2), top_left(a2, b2));
    let inside = |e: f32, tl: bool| e > 0.0 || (e == 0.0 && tl);
    let inv = 1.0 / area;
    for y in miny..=maxy {
        let py = y as f32 + 0.5;
        let row = (y as usize - y0) * w;
        for x in minx..=maxx {
            let p = Vec2::new(x as f32 + 0.5, py);
            let w0 = edge(b2, c2, p);
            let w1 = edge(c2, a2, p);
            let w2 = edge(a2, b2, p);
            if inside(w0, tl0) && inside(w1, tl1) && inside(w2, tl2) {
                let d = (w0 * a.z + w1 * b.z + w2 * c.z) * inv;
                let i = row + x as usize;
                if d < depth[i] {
                    depth[i] = d;
                    face[i] = f;
                }
            }
        }
    }
}

/// Barycentric weights of screen point `p` in the screen-space triangle `tri` (for interpolating
/// per-vertex values at a pixel). The weights sum to 1; they may be slightly outside [0, 1] at
/// edges.
pub fn barycentric(screen: &[Vec3], tri: &[u32; 3], p: Vec2) -> Vec3 {
    let [a, b, c] = tri.map(|v| screen[v as usize].truncate());
    let area = edge(a, b, c);
    if area == 0.0 {
        return Vec3::new(1.0, 0.0, 0.0);
    }
    Vec3::new(
        edge(b, c, p) / area,
        edge(c, a, p) / area,
        edge(a, b, p) / area,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Camera;

    /// A unit cube centred at the origin, 12 triangles.
    fn cube() -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let p: Vec<Vec3> = (0..8)
            .map(|i| {
                Vec3::new(
                    (i & 1) as f32 - 0.5,
                    ((i >> 1) & 1) as f32 - 0.5,
                    ((i >> 2) & 1) as f32 - 0.5,
                )
            })
            .collect();
        let quads = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [1, 3, 7, 5],
            [0, 4, 6, 2],
        ];
        let f = quads
            .iter()
            .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
            .collect();
        (p, f)
    }

    #[test]
    fn cube_from_the_front_has_flat_depth_and_exact_coverage() {
        let (p, f) = cube();
        let cam = Camera::new(Vec3::ZERO, Vec3::Z, Vec3::Y, 1.0, 100, 100);
        let s: Vec<Vec3> = p.iter().map(|&q| cam.project(q)).collect();
        let z = rasterize(&s, &f, 100, 100);
        // The cube spans [-0.5, 0.5] of a [-1, 1] view: 50 x 50 pixels, all at depth -0.5.
        assert_eq!(z.covered(), 2500);
        for (i, &d) in z.depth.iter().enumerate() {
            if z.face[i] != NO_FACE {
                assert!((d + 0.5).abs() < 1e-6, "depth {d}");
            }
        }
        assert_eq!(z.depth_at(50.0, 50.0), Some(-0.5));
        assert_eq!(z.depth_at(5.0, 5.0), Some(f32::INFINITY));
    }

    #[test]
    fn cube_corner_view_has_expected_depths() {
        let (p, f) = cube();
        let dir = Vec3::ONE.normalize();
        let cam = Camera::new(Vec3::ZERO, dir, Vec3::Y, 1.0, 201, 201);
        let s: Vec<Vec3> = p.iter().map(|&q| cam.project(q)).collect();
        let z = rasterize(&s, &f, 201, 201);
        // The nearest corner (0.5, 0.5, 0.5) projects to the centre at depth -sqrt(3)/2.
        let d = z.depth_at(100.5, 100.5).unwrap();
        assert!((d + 3f32.sqrt() / 2.0).abs() < 0.02, "{d}");
    }

    #[test]
    fn shared_edges_leave_no_gaps_and_no_double_cover() {
        // A square of two triangles covering exactly 10 x 10 pixels.
        let s = [
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(10.0, 0.0, 1.0),
            Vec3::new(10.0, 10.0, 1.0),
            Vec3::new(0.0, 10.0, 1.0),
        ];
        let z = rasterize(&s, &[[0, 1, 2], [0, 2, 3]], 10, 10);
        assert_eq!(z.covered(), 100);
        let first = z.face.iter().filter(|&&f| f == 0).count();
        assert_eq!(first, 55); // the diagonal belongs to exactly one of the two
    }

    #[test]
    fn banded_parallel_raster_equals_serial() {
        let n = 40;
        let mut s = Vec::new();
        let mut f = Vec::new();
        for i in 0..n {
            for j in 0..n {
                s.push(Vec3::new(
                    i as f32 * 7.3,
                    j as f32 * 7.1,
                    ((i * j) % 7) as f32,
                ));
            }
        }
        for i in 0..n - 1 {
            for j in 0..n - 1 {
                let id = |a: usize, b: usize| (a * n + b) as u32;
                f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        let par = rasterize(&s, &f, 300, 300);
        let mut ser = ZBuffer::new(300, 300);
        for (k, t) in f.iter().enumerate() {
            draw(&mut ser.depth, &mut ser.face, 300, 0, 300, &s, t, k as u32);
        }
        assert_eq!(par, ser);
        assert_eq!(rasterize_serial(&s, &f, 300, 300), ser);
    }

    #[test]
    fn barycentric_weights_interpolate_corners() {
        let s = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(10.0, 0.0, 0.0),
            Vec3::new(0.0, 10.0, 0.0),
        ];
        let b = barycentric(&s, &[0, 1, 2], Vec2::new(2.0, 3.0));
        assert!((b - Vec3::new(0.5, 0.2, 0.3)).length() < 1e-6);
    }
}
