//! HIT images (paper figure 2b): two views of the shape side by side, the two vertices marked
//! A (red) and B (blue) with a ring on the point and a lettered badge beside it, and the object's
//! real size written under the views when it is known.
//!
//! Drawing goes through [`draw_view`], the one place that turns a mesh and a camera into shaded
//! pixels: today it shades the raster crate's z-buffer itself (supersampled, interpolated vertex
//! normals, a camera-fixed key light and a head light, dark silhouette and crease-depth edges);
//! when the shared `render` crate lands it is the function to switch over. Markers and text are
//! drawn on top in image space.

use crate::views;
use glam::{Vec2, Vec3};
use mesh::Mesh;
use raster::NO_FACE;

/// An 8-bit RGB image, row-major from the top-left.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Picture {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<u8>,
}

impl Picture {
    pub fn new(width: u32, height: u32, color: [u8; 3]) -> Picture {
        Picture {
            width,
            height,
            rgb: color.repeat(width as usize * height as usize),
        }
    }

    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        let i = 3 * (y as usize * self.width as usize + x as usize);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// Mixes `color` into pixel (x, y) with weight `alpha` in [0, 1]; outside pixels are ignored.
    pub fn blend(&mut self, x: i64, y: i64, color: [u8; 3], alpha: f32) {
        if x < 0 || y < 0 || x >= self.width as i64 || y >= self.height as i64 || alpha <= 0.0 {
            return;
        }
        let a = alpha.min(1.0);
        let i = 3 * (y as usize * self.width as usize + x as usize);
        for k in 0..3 {
            let v = self.rgb[i + k] as f32 * (1.0 - a) + color[k] as f32 * a;
            self.rgb[i + k] = v.round() as u8;
        }
    }

    /// Copies `src` with its top-left corner at (x, y).
    pub fn paste(&mut self, src: &Picture, x: u32, y: u32) {
        for row in 0..src.height.min(self.height.saturating_sub(y)) {
            let w = src.width.min(self.width.saturating_sub(x)) as usize;
            let s = 3 * (row as usize * src.width as usize);
            let d = 3 * ((y + row) as usize * self.width as usize + x as usize);
            self.rgb[d..d + 3 * w].copy_from_slice(&src.rgb[s..s + 3 * w]);
        }
    }

    /// Encodes as PNG.
    pub fn to_png(&self) -> Vec<u8> {
        let mut out = Vec::new();
        {
            let mut e = png::Encoder::new(&mut out, self.width, self.height);
            e.set_color(png::ColorType::Rgb);
            e.set_depth(png::BitDepth::Eight);
            let mut w = e.write_header().expect("in-memory PNG header");
            w.write_image_data(&self.rgb).expect("in-memory PNG data");
        }
        out
    }
}

/// Image settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PictureOptions {
    /// Side of each square view in pixels (default 400).
    pub view_px: u32,
    /// Samples per pixel along each axis for antialiasing (default 2).
    pub supersample: u32,
    /// Scale of the 8 x 8 glyphs of the caption (default 2: 16 px letters).
    pub text_scale: u32,
}

impl Default for PictureOptions {
    fn default() -> PictureOptions {
        PictureOptions {
            view_px: 400,
            supersample: 2,
            text_scale: 2,
        }
    }
}

/// Where a marker landed in one view (pixels from the view's top-left corner).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MarkerSpot {
    pub x: f32,
    pub y: f32,
    pub visible: bool,
}

/// A shaded view and where vertices `marks` project in it.
pub fn draw_view(
    mesh: &Mesh,
    normals: &[Vec3],
    view: usize,
    marks: &[u32],
    o: &PictureOptions,
) -> (Picture, Vec<MarkerSpot>) {
    let s = o.supersample.max(1);
    let big = o.view_px * s;
    let cam = views::camera(&mesh.positions, view, big);
    let (_, radius) = views::framing(&mesh.positions);
    let (screen, z) = views::zbuffer(mesh, &cam);
    // Light from the upper left, fixed to the camera, plus a weaker head light.
    let key = (cam.eye_dir * 0.8 + cam.up * 0.5 - cam.right * 0.35).normalize();
    let w = big as usize;
    // Linear light; the white background is 1.
    let mut lum = vec![1.0f32; w * w];
    for y in 0..w {
        for x in 0..w {
            let i = y * w + x;
            let f = z.face[i];
            if f == NO_FACE {
                continue;
            }
            let tri = mesh.faces[f as usize];
            let bc = raster::barycentric(&screen, &tri, Vec2::new(x as f32 + 0.5, y as f32 + 0.5));
            let mut n = (normals[tri[0] as usize] * bc.x
                + normals[tri[1] as usize] * bc.y
                + normals[tri[2] as usize] * bc.z)
                .normalize_or_zero();
            if n.dot(cam.eye_dir) < 0.0 {
                n = -n;
            }
            // Linear radiance of a grey (albedo 0.6) surface.
            let l = 0.12 + 0.62 * n.dot(key).max(0.0) + 0.26 * n.dot(cam.eye_dir).max(0.0);
            lum[i] = 0.6 * l;
            // Silhouettes and depth steps (a handle in front of a body) drawn dark.
            let d = z.depth[i];
            let step = 0.04 * radius;
            let edge = [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)]
                .iter()
                .any(|&(dx, dy)| {
                    let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                    if nx < 0 || ny < 0 || nx >= w as i64 || ny >= w as i64 {
                        return true;
                    }
                    let j = ny as usize * w + nx as usize;
                    z.face[j] == NO_FACE || (z.depth[j] - d) > step
                });
            if edge {
                lum[i] = 0.012;
            }
        }
    }
    // Box-filter down to the output size in linear light, then encode as sRGB.
    let px = o.view_px as usize;
    let mut pic = Picture::new(o.view_px, o.view_px, [255, 255, 255]);
    let ss = s as usize;
    for y in 0..px {
        for x in 0..px {
            let mut acc = 0.0;
            for sy in 0..ss {
                for sx in 0..ss {
                    acc += lum[(y * ss + sy) * w + x * ss + sx];
                }
            }
            let v = (linear_to_srgb(acc / (ss * ss) as f32) * 255.0).round() as u8;
            let i = 3 * (y * px + x);
            // A faint blue-grey tint, so the shape reads as an object, not as paper.
            pic.rgb[i] = v;
            pic.rgb[i + 1] = v;
            pic.rgb[i + 2] = ((v as f32 * 1.02).min(255.0)) as u8;
        }
    }
    let spots = marks
        .iter()
        .map(|&m| {
            let q = screen[m as usize];
            MarkerSpot {
                x: q.x / s as f32,
                y: q.y / s as f32,
                visible: views::visible(&z, q, views::tolerance(radius, o.view_px), s as i64),
            }
        })
        .collect();
    (pic, spots)
}

fn linear_to_srgb(v: f32) -> f32 {
    let v = v.clamp(0.0, 1.0);
    if v <= 0.0031308 {
        v * 12.92
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// Marker colours: A red, B blue.
pub const COLOR_A: [u8; 3] = [205, 32, 38];
pub const COLOR_B: [u8; 3] = [28, 94, 204];
const WHITE: [u8; 3] = [255, 255, 255];

/// Draws a filled, antialiased disc.
fn disc(p: &mut Picture, c: Vec2, r: f32, color: [u8; 3]) {
    let (x0, x1) = (
        (c.x - r - 1.0).floor() as i64,
        (c.x + r + 1.0).ceil() as i64,
    );
    let (y0, y1) = (
        (c.y - r - 1.0).floor() as i64,
        (c.y + r + 1.0).ceil() as i64,
    );
    for y in y0..=y1 {
        for x in x0..=x1 {
            let d = Vec2::new(x as f32 + 0.5, y as f32 + 0.5).distance(c);
            p.blend(x, y, color, r + 0.5 - d);
        }
    }
}

/// Draws an antialiased ring of radius `r` and thickness `t`.
fn ring(p: &mut Picture, c: Vec2, r: f32, t: f32, color: [u8; 3]) {
    let o = r + t;
    let (x0, x1) = (
        (c.x - o - 1.0).floor() as i64,
        (c.x + o + 1.0).ceil() as i64,
    );
    let (y0, y1) = (
        (c.y - o - 1.0).floor() as i64,
        (c.y + o + 1.0).ceil() as i64,
    );
    for y in y0..=y1 {
        for x in x0..=x1 {
            let d = Vec2::new(x as f32 + 0.5, y as f32 + 0.5).distance(c);
            p.blend(x, y, color, t * 0.5 + 0.5 - (d - r).abs());
        }
    }
}

/// Draws a line segment `t` pixels wide.
fn segment(p: &mut Picture, a: Vec2, b: Vec2, t: f32, color: [u8; 3]) {
    let (x0, x1) = (a.x.min(b.x) as i64 - 2, a.x.max(b.x) as i64 + 2);
    let (y0, y1) = (a.y.min(b.y) as i64 - 2, a.y.max(b.y) as i64 + 2);
    let ab = b - a;
    let len2 = ab.length_squared().max(1e-6);
    for y in y0..=y1 {
        for x in x0..=x1 {
            let q = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            let h = ((q - a).dot(ab) / len2).clamp(0.0, 1.0);
            let d = q.distance(a + ab * h);
            p.blend(x, y, color, t * 0.5 + 0.5 - d);
        }
    }
}

/// Width in pixels of `text` at `scale`.
pub fn text_width(text: &str, scale: u32) -> u32 {
    text.chars().count() as u32 * 8 * scale
}

/// Draws ASCII text (the font8x8 glyphs; other characters as `?`) with its top-left at (x, y).
pub fn text(p: &mut Picture, x: i64, y: i64, s: &str, scale: u32, color: [u8; 3]) {
    let k = scale.max(1) as i64;
    for (i, ch) in s.chars().enumerate() {
        let code = if ch.is_ascii() && !ch.is_ascii_control() {
            ch as usize
        } else {
            '?' as usize
        };
        let glyph = font8x8::legacy::BASIC_LEGACY[code];
        for (row, bits) in glyph.iter().enumerate() {
            for col in 0..8 {
                if bits >> col & 1 == 1 {
                    for dy in 0..k {
                        for dx in 0..k {
                            p.blend(
                                x + (i as i64 * 8 + col) * k + dx,
                                y + row as i64 * k + dy,
                                color,
                                1.0,
                            );
                        }
                    }
                }
            }
        }
    }
}

/// Marks a vertex: a ring on the point and a lettered badge beside it. The badge goes up and
/// to the right, or away from the other marker when that is near (so neither hides the other),
/// and is mirrored back inside the picture at its edges.
pub fn marker(p: &mut Picture, at: Vec2, other: Option<Vec2>, letter: char, color: [u8; 3]) {
    let (w, h) = (p.width as f32, p.height as f32);
    let mut dir = Vec2::new(1.0, -1.0).normalize();
    if let Some(o) = other {
        let d = at - o;
        if d.length() > 1e-3 && d.length() < 90.0 {
            dir = (d.normalize() + Vec2::new(0.0, -0.3)).normalize();
        }
    }
    let reach = 37.0;
    let mut badge = at + dir * reach;
    if badge.x < 16.0 || badge.x > w - 16.0 {
        badge.x = at.x - dir.x * reach;
    }
    if badge.y < 16.0 || badge.y > h - 16.0 {
        badge.y = at.y - dir.y * reach;
    }
    let dir = (badge - at).normalize();
    segment(p, at + dir * 8.0, badge - dir * 12.0, 3.5, WHITE);
    segment(p, at + dir * 8.0, badge - dir * 12.0, 2.0, color);
    ring(p, at, 6.5, 4.5, WHITE);
    ring(p, at, 6.5, 2.5, color);
    disc(p, at, 1.8, color);
    disc(p, badge, 14.0, WHITE);
    disc(p, badge, 12.0, color);
    let mut s = [0u8; 4];
    let l = letter.encode_utf8(&mut s);
    text(
        p,
        (badge.x - 8.0).round() as i64,
        (badge.y - 8.0).round() as i64,
        l,
        2,
        WHITE,
    );
}

/// One HIT image: views `views` of the mesh side by side, vertex `a` marked A and `b` marked B
/// where each view shows them, and `caption` (the size) under them. Returns the image and, per
/// view, where A and B landed (in image pixels).
pub fn pair_image(
    mesh: &Mesh,
    normals: &[Vec3],
    views: [usize; 2],
    a: u32,
    b: u32,
    caption: Option<&str>,
    o: &PictureOptions,
) -> (Picture, [[MarkerSpot; 2]; 2]) {
    let gap = 4u32;
    let strip = if caption.is_some() {
        8 * o.text_scale + 16
    } else {
        0
    };
    let width = 2 * o.view_px + gap;
    let mut img = Picture::new(width, o.view_px + strip, [255, 255, 255]);
    let mut spots = [[MarkerSpot {
        x: 0.0,
        y: 0.0,
        visible: false,
    }; 2]; 2];
    for (k, &v) in views.iter().enumerate() {
        let (mut pic, s) = draw_view(mesh, normals, v, &[a, b], o);
        // B first, so A's badge is on top where they are close.
        let at = |m: usize| Vec2::new(s[m].x, s[m].y);
        for (m, letter, color) in [(1, 'B', COLOR_B), (0, 'A', COLOR_A)] {
            if s[m].visible {
                let other = s[1 - m].visible.then(|| at(1 - m));
                marker(&mut pic, at(m), other, letter, color);
            }
        }
        let x0 = k as u32 * (o.view_px + gap);
        img.paste(&pic, x0, 0);
        for m in 0..2 {
            spots[k][m] = MarkerSpot {
                x: s[m].x + x0 as f32,
                ..s[m]
            };
        }
    }
    for y in 0..o.view_px {
        for x in o.view_px..o.view_px + gap {
            img.blend(x as i64, y as i64, [200, 200, 200], 1.0);
        }
    }
    if let Some(c) = caption {
        let y = o.view_px as i64 + 8;
        text(&mut img, 12, y, c, o.text_scale, [40, 40, 40]);
    }
    (img, spots)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn box_mesh() -> Mesh {
        let p: Vec<Vec3> = (0..8)
            .map(|i| {
                Vec3::new(
                    (i & 1) as f32 * 40.0 - 20.0,
                    ((i >> 1) & 1) as f32 * 20.0 - 10.0,
                    ((i >> 2) & 1) as f32 * 10.0 - 5.0,
                )
            })
            .collect();
        let mut f = Vec::new();
        for q in [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [1, 3, 7, 5],
            [0, 4, 6, 2],
        ] {
            f.push([q[0], q[1], q[2]]);
            f.push([q[0], q[2], q[3]]);
        }
        Mesh::new(p, f, None).unwrap()
    }

    #[test]
    fn markers_sit_on_their_vertices_in_their_colours() {
        let m = box_mesh();
        let n = mesh::normals::vertex_normals(&m);
        let o = PictureOptions {
            view_px: 200,
            supersample: 2,
            text_scale: 2,
        };
        // Vertices 4 and 7 are front corners (z = +5) seen from +Z (view 0).
        let (img, spots) = pair_image(
            &m,
            &n,
            [0, 6],
            4,
            7,
            Some("Real size: 4.0 x 2.0 x 1.0 cm"),
            &o,
        );
        assert_eq!((img.width, img.height), (404, 200 + 32));
        let [a, b] = spots[0];
        assert!(a.visible && b.visible);
        // The ring around each point is in the marker's colour.
        let near = |s: MarkerSpot, c: [u8; 3]| {
            (0..32).any(|k| {
                let t = k as f32 / 32.0 * std::f32::consts::TAU;
                let (x, y) = (s.x + 6.5 * t.cos(), s.y + 6.5 * t.sin());
                let p = img.pixel(x as u32, y as u32);
                (0..3).all(|i| (p[i] as i32 - c[i] as i32).abs() < 40)
            })
        };
        assert!(near(a, COLOR_A));
        assert!(near(b, COLOR_B));
        assert!(!near(a, COLOR_B));
        // The shape is shaded grey, the background white, and the caption is dark text.
        let centre = img.pixel(100, 100);
        assert!(centre[0] < 235 && centre[0] > 60, "{centre:?}");
        assert_eq!(img.pixel(2, 2), [255, 255, 255]);
        assert!((0..img.width).any(|x| img.pixel(x, 200 + 14)[0] < 100));
        // PNG encodes.
        assert_eq!(&img.to_png()[1..4], b"PNG");
    }

    #[test]
    fn same_inputs_same_pixels() {
        let m = box_mesh();
        let n = mesh::normals::vertex_normals(&m);
        let o = PictureOptions {
            view_px: 120,
            supersample: 2,
            text_scale: 1,
        };
        let a = pair_image(&m, &n, [6, 9], 7, 0, None, &o).0;
        let b = pair_image(&m, &n, [6, 9], 7, 0, None, &o).0;
        assert_eq!(a, b);
    }
}
