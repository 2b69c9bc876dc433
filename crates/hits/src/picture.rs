//! HIT images (paper figure 2b): two views of the shape side by side, the two vertices marked
//! A (red) and B (blue) with a ring on the point and a lettered badge beside it, and the object's
//! real size written under the views when it is known.
//!
//! The views are drawn by the shared renderer (`render::render_view`: the raster crate's
//! z-buffer, supersampled, Lambert and Blinn-Phong shading from camera-fixed lights, outlines),
//! in one neutral grey material. Whether a marked vertex shows in a view is decided by
//! [`views::visible`] on a z-buffer at the view's own resolution, the same test the pairs were
//! chosen with. Markers and text are drawn on top in image space.

use crate::views;
use glam::Vec2;
use mesh::Mesh;
use render::Image;

/// The surface colour of the shape (sRGB).
pub const SHAPE_COLOR: [u8; 3] = [196, 198, 204];

/// What drawing needs of a mesh, prepared once: the renderer's geometry, a grey material and
/// the mesh's up axis.
pub struct Prepared<'a> {
    pub geometry: render::Geometry<'a>,
    pub surface: render::Surface,
    pub up: glam::Vec3,
}

impl<'a> Prepared<'a> {
    pub fn new(mesh: &'a Mesh, up: glam::Vec3) -> Prepared<'a> {
        Prepared {
            geometry: render::Geometry::new(mesh, 40.0),
            surface: render::Surface::uniform(mesh.positions.len(), SHAPE_COLOR, 0.15, 24.0),
            up,
        }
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
    p: &Prepared,
    view: usize,
    marks: &[u32],
    o: &PictureOptions,
) -> (Image, Vec<MarkerSpot>) {
    let mesh = p.geometry.mesh;
    let cam = views::camera(&mesh.positions, view, o.view_px, p.up);
    let options = render::ViewOptions {
        supersample: Some(o.supersample.max(1)),
        ..render::ViewOptions::default()
    };
    let pic = render::render_view(&p.geometry, &p.surface, &cam, &options);
    let (_, radius) = views::framing(&mesh.positions);
    let tol = views::tolerance(radius, o.view_px);
    let (screen, z) = views::zbuffer(mesh, &cam);
    let spots = marks
        .iter()
        .map(|&m| {
            let q = screen[m as usize];
            MarkerSpot {
                x: q.x,
                y: q.y,
                visible: views::visible(&z, q, tol, 1),
            }
        })
        .collect();
    (pic, spots)
}

/// Marker colours: A red, B blue.
pub const COLOR_A: [u8; 3] = [205, 32, 38];
pub const COLOR_B: [u8; 3] = [28, 94, 204];
const WHITE: [u8; 3] = [255, 255, 255];

/// Draws a filled, antialiased disc.
fn disc(p: &mut Image, c: Vec2, r: f32, color: [u8; 3]) {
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
fn ring(p: &mut Image, c: Vec2, r: f32, t: f32, color: [u8; 3]) {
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
fn segment(p: &mut Image, a: Vec2, b: Vec2, t: f32, color: [u8; 3]) {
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

/// Marks a vertex: a ring on the point and a lettered badge beside it. The badge goes up and
/// to the right, or away from the other marker when that is near (so neither hides the other),
/// and is mirrored back inside the picture at its edges.
pub fn marker(p: &mut Image, at: Vec2, other: Option<Vec2>, letter: char, color: [u8; 3]) {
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
    render::font::draw_text(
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
    p: &Prepared,
    views: [usize; 2],
    a: u32,
    b: u32,
    caption: Option<&str>,
    o: &PictureOptions,
) -> (Image, [[MarkerSpot; 2]; 2]) {
    let gap = 4u32;
    let strip = if caption.is_some() {
        8 * o.text_scale + 16
    } else {
        0
    };
    let width = 2 * o.view_px + gap;
    let mut img = Image::new(width, o.view_px + strip, [255, 255, 255, 255]);
    let mut spots = [[MarkerSpot {
        x: 0.0,
        y: 0.0,
        visible: false,
    }; 2]; 2];
    for (k, &v) in views.iter().enumerate() {
        let (mut pic, s) = draw_view(p, v, &[a, b], o);
        // B first, so A's badge is on top where they are close.
        let at = |m: usize| Vec2::new(s[m].x, s[m].y);
        for (m, letter, color) in [(1, 'B', COLOR_B), (0, 'A', COLOR_A)] {
            if s[m].visible {
                let other = s[1 - m].visible.then(|| at(1 - m));
                marker(&mut pic, at(m), other, letter, color);
            }
        }
        let x0 = k as u32 * (o.view_px + gap);
        img.draw_image(&pic, x0 as i64, 0);
        for m in 0..2 {
            spots[k][m] = MarkerSpot {
                x: s[m].x + x0 as f32,
                ..s[m]
            };
        }
    }
    img.fill_rect(
        o.view_px as i64,
        0,
        gap as i64,
        o.view_px as i64,
        [200, 200, 200],
    );
    if let Some(c) = caption {
        let y = o.view_px as i64 + 8;
        render::font::draw_text(&mut img, 12, y, c, o.text_scale, [40, 40, 40]);
    }
    (img, spots)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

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
        let p = Prepared::new(&m, Vec3::Y);
        let o = PictureOptions {
            view_px: 200,
            supersample: 2,
            text_scale: 2,
        };
        // Vertices 4 and 7 are front corners (z = +5) seen from +Z (view 0).
        let (img, spots) = pair_image(&p, [0, 6], 4, 7, Some("Real size: 4.0 x 2.0 x 1.0 cm"), &o);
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
        assert_eq!(img.pixel(2, 2), [255, 255, 255, 255]);
        assert!((0..img.width).any(|x| img.pixel(x, 200 + 14)[0] < 100));
        // PNG encodes.
        assert_eq!(&img.to_png()[1..4], b"PNG");
    }

    #[test]
    fn same_inputs_same_pixels() {
        let m = box_mesh();
        let p = Prepared::new(&m, Vec3::Y);
        let o = PictureOptions {
            view_px: 120,
            supersample: 2,
            text_scale: 1,
        };
        let a = pair_image(&p, [6, 9], 7, 0, None, &o).0;
        let b = pair_image(&p, [6, 9], 7, 0, None, &o).0;
        assert_eq!(a, b);
    }
}
