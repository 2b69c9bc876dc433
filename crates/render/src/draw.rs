//! Drawing one view: the raster crate's z-buffer at a supersampled resolution, then per-pixel
//! shading (Lambert diffuse plus Blinn-Phong specular from lights fixed to the camera), optional
//! outlines and wireframe, and a box-filter downsample in linear light (antialiasing).
//!
//! Stages: project the vertices, rasterize (faces and depths per sample), find outline samples
//! (depth jumps and silhouettes, on the near side), shade every covered sample and average each
//! pixel's samples, composite over the background.

use crate::color::{linear_rgb, linear_to_srgb};
use crate::image::Image;
use crate::surface::{ColorSource, Interpolation, Surface, apply_grime, knurl};
use glam::{Vec2, Vec3};
use mesh::Mesh;
use raster::{Camera, NO_FACE, ZBuffer, barycentric, rasterize};
use rayon::prelude::*;

/// Geometry derived once per mesh and shared by all its views: face normals and per-corner
/// shading normals (the vertex normal, or the face normal across a crease).
#[derive(Clone, Debug)]
pub struct Geometry<'a> {
    pub mesh: &'a Mesh,
    pub face_normals: Vec<Vec3>,
    pub corner_normals: Vec<[Vec3; 3]>,
    /// Bounding-box diagonal in mm.
    pub diagonal: f32,
    /// Every component is closed, consistently wound and outward, so no back face can ever be
    /// seen: views rasterize only the faces turned towards the camera (about half).
    pub closed_outward: bool,
}

impl<'a> Geometry<'a> {
    /// Prepares `mesh`; corners whose vertex normal is more than `crease_deg` from the face normal
    /// shade flat (hard edges of CAD parts stay hard; smooth scans stay smooth).
    pub fn new(mesh: &'a Mesh, crease_deg: f32) -> Geometry<'a> {
        let face_normals = mesh::normals::face_normals(mesh);
        let vertex_normals = mesh::normals::vertex_normals(mesh);
        let cos = crease_deg.to_radians().cos();
        let corner_normals = mesh
            .faces
            .par_iter()
            .zip(face_normals.par_iter())
            .map(|(f, &n)| {
                f.map(|v| {
                    let vn = vertex_normals[v as usize];
                    if vn.dot(n) >= cos || n == Vec3::ZERO {
                        vn
                    } else {
                        n
                    }
                })
            })
            .collect();
        Geometry {
            mesh,
            face_normals,
            corner_normals,
            diagonal: mesh::bounding_box(&mesh.positions).diagonal(),
            closed_outward: closed_outward(mesh),
        }
    }
}

/// True when every component is closed (two faces on every edge, wound consistently) and
/// encloses a positive volume.
fn closed_outward(mesh: &Mesh) -> bool {
    let edges = mesh::topology::Edges::build(&mesh.faces);
    if (0..edges.len()).any(|e| edges.is_degenerate(e) || !edges.is_consistent(&mesh.faces, e)) {
        return false;
    }
    let components = mesh::components::connected_components(&mesh.faces, &edges);
    components
        .faces()
        .iter()
        .all(|f| mesh::volume::signed_volume_of(mesh, f) > 0.0)
}

/// A directional light fixed to the camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// Towards the light in camera space: x right, y up, z towards the viewer.
    pub direction: Vec3,
    pub intensity: f32,
    /// Whether it makes highlights.
    pub specular: bool,
}

/// Ambient light and a set of lights that move with the camera, so every view reads the same.
#[derive(Clone, Debug, PartialEq)]
pub struct Lighting {
    pub ambient: f32,
    pub lights: Vec<Light>,
}

impl Default for Lighting {
    /// A three-point studio set: a key light from the upper left front (with highlights), a
    /// weaker fill from the right, and a rim light from behind above.
    fn default() -> Self {
        Lighting {
            ambient: 0.16,
            lights: vec![
                Light {
                    direction: Vec3::new(-0.45, 0.6, 0.8),
                    intensity: 0.78,
                    specular: true,
                },
                Light {
                    direction: Vec3::new(0.7, -0.1, 0.55),
                    intensity: 0.28,
                    specular: false,
                },
                Light {
                    direction: Vec3::new(0.1, 0.8, -0.5),
                    intensity: 0.18,
                    specular: false,
                },
            ],
        }
    }
}

/// Lines drawn over the shading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edges {
    /// Silhouettes and depth jumps (where one part passes in front of another).
    pub outline: bool,
    /// Every triangle edge.
    pub wireframe: bool,
    /// Line width in output pixels.
    pub width_px: f32,
    /// sRGB line colour.
    pub color: [u8; 3],
    /// A depth jump between neighbouring samples counts as an outline when larger than this
    /// fraction of the mesh's bounding-box diagonal.
    pub depth_jump: f32,
}

impl Default for Edges {
    fn default() -> Self {
        Edges {
            outline: true,
            wireframe: false,
            width_px: 1.0,
            color: [40, 40, 44],
            depth_jump: 0.02,
        }
    }
}

/// The largest side of the supersampled grid (8 bytes per sample: 512 MiB at this size).
pub const MAX_SAMPLES_SIDE: u32 = 8192;

/// Settings for one view.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewOptions {
    /// Samples per pixel along each axis (antialiasing: n x n samples averaged). `None` picks 3
    /// for images up to 600 pixels tall and 2 above.
    pub supersample: Option<u32>,
    /// sRGB background; `None` for transparent.
    pub background: Option<[u8; 3]>,
    pub lighting: Lighting,
    pub edges: Edges,
}

impl Default for ViewOptions {
    fn default() -> Self {
        ViewOptions {
            supersample: None,
            background: Some([255, 255, 255]),
            lighting: Lighting::default(),
            edges: Edges::default(),
        }
    }
}

impl ViewOptions {
    /// The supersampling factor used for an image `height` pixels tall; lowered so that the
    /// sample grid stays within [`MAX_SAMPLES_SIDE`] (memory).
    pub fn samples_per_axis(&self, height: u32) -> u32 {
        self.supersample
            .unwrap_or(if height <= 600 { 3 } else { 2 })
            .clamp(1, 8)
            .min((MAX_SAMPLES_SIDE / height.max(1)).max(1))
    }
}

/// Draws `surface` on the mesh of `geometry` as `camera` sees it, at the camera's image size.
pub fn render_view(
    geometry: &Geometry,
    surface: &Surface,
    camera: &Camera,
    options: &ViewOptions,
) -> Image {
    let mesh = geometry.mesh;
    assert!(
        surface.covers(mesh.positions.len()),
        "surface attributes must cover every vertex"
    );
    let (w, h) = (camera.width, camera.height);
    let ss = options.samples_per_axis(h.max(w));
    let (sw, sh) = (w * ss, h * ss);
    let cam = Camera::new(
        camera.target,
        camera.eye_dir,
        camera.up,
        camera.half_height,
        sw,
        sh,
    );

    // Stage 1-2: project and rasterize at the sample resolution.
    let screen: Vec<Vec3> = mesh.positions.par_iter().map(|&p| cam.project(p)).collect();
    let z = if geometry.closed_outward {
        // Back faces of closed outward surfaces are always hidden: draw the front faces only
        // and map the buffer back to mesh face numbers.
        let front: Vec<u32> = (0..mesh.faces.len() as u32)
            .filter(|&f| geometry.face_normals[f as usize].dot(cam.eye_dir) > 0.0)
            .collect();
        let faces: Vec<[u32; 3]> = front.iter().map(|&f| mesh.faces[f as usize]).collect();
        let mut z = rasterize(&screen, &faces, sw, sh);
        z.face.par_iter_mut().for_each(|f| {
            if *f != NO_FACE {
                *f = front[*f as usize];
            }
        });
        z
    } else {
        rasterize(&screen, &mesh.faces, sw, sh)
    };

    // Stage 3: outline samples.
    let outline = if options.edges.outline {
        let radius = ((options.edges.width_px * ss as f32).round() as i64 - 1).max(0) as usize;
        Some(outline_mask(
            &z,
            options.edges.depth_jump * geometry.diagonal,
            radius,
        ))
    } else {
        None
    };

    // Stage 4: shade and average.
    let lights: Vec<(Vec3, f32, bool)> = options
        .lighting
        .lights
        .iter()
        .map(|l| {
            let d =
                (cam.right * l.direction.x + cam.up * l.direction.y + cam.eye_dir * l.direction.z)
                    .normalize_or_zero();
            (d, l.intensity, l.specular)
        })
        .collect();
    let shader = Shader {
        geometry,
        surface,
        screen: &screen,
        eye: cam.eye_dir,
        ambient: options.lighting.ambient,
        lights: &lights,
        wire: options.edges.wireframe.then(|| {
            (
                options.edges.width_px * ss as f32 * 0.5,
                linear_rgb(options.edges.color),
            )
        }),
    };
    let line = linear_rgb(options.edges.color);
    let bg = options.background.map(linear_rgb);
    let inv = 1.0 / (ss * ss) as f32;
    let per_sample = options.edges.wireframe;
    let mut img = Image::new(w, h, [0, 0, 0, 0]);
    img.rgba
        .par_chunks_mut(w as usize * 4)
        .enumerate()
        .for_each(|(y, row)| {
            // Samples of one face inside a pixel are shaded once, at their mean position (as
            // multisampling does): edges and silhouettes keep every sample, flat interiors cost
            // one shading per pixel. The wireframe needs its per-sample test, so it shades each.
            let mut groups: Vec<(u32, u32, Vec2)> = Vec::with_capacity((ss * ss) as usize);
            for x in 0..w as usize {
                let mut acc = Vec3::ZERO;
                let mut cover = 0u32;
                groups.clear();
                for sy in 0..ss as usize {
                    let py = y * ss as usize + sy;
                    for sx in 0..ss as usize {
                        let px = x * ss as usize + sx;
                        let i = py * sw as usize + px;
                        let f = z.face[i];
                        if f == NO_FACE {
                            continue;
                        }
                        cover += 1;
                        if outline.as_ref().is_some_and(|m| m[i]) {
                            acc += line;
                            continue;
                        }
                        let p = Vec2::new(px as f32 + 0.5, py as f32 + 0.5);
                        if per_sample {
                            acc += shader.shade(f as usize, p);
                        } else if let Some(g) = groups.iter_mut().find(|g| g.0 == f) {
                            g.1 += 1;
                            g.2 += p;
                        } else {
                            groups.push((f, 1, p));
                        }
                    }
                }
                for &(f, count, sum) in &groups {
                    acc += shader.shade(f as usize, sum / count as f32) * count as f32;
                }
                let a = cover as f32 * inv;
                let c = acc * inv; // premultiplied by coverage
                let o = x * 4;
                match bg {
                    Some(b) => {
                        let out = c + b * (1.0 - a);
                        row[o] = linear_to_srgb(out.x);
                        row[o + 1] = linear_to_srgb(out.y);
                        row[o + 2] = linear_to_srgb(out.z);
                        row[o + 3] = 255;
                    }
                    None if cover > 0 => {
                        let out = c / a;
                        row[o] = linear_to_srgb(out.x);
                        row[o + 1] = linear_to_srgb(out.y);
                        row[o + 2] = linear_to_srgb(out.z);
                        row[o + 3] = (a * 255.0 + 0.5) as u8;
                    }
                    None => {}
                }
            }
        });
    img
}

/// Samples on the near side of a silhouette or of a depth jump larger than `jump` mm, widened by
/// `radius` samples.
fn outline_mask(z: &ZBuffer, jump: f32, radius: usize) -> Vec<bool> {
    let (w, h) = (z.width as usize, z.height as usize);
    let mut mask = vec![false; w * h];
    mask.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
        for x in 0..w {
            let i = y * w + x;
            if z.face[i] == NO_FACE {
                continue;
            }
            let d = z.depth[i];
            let far = |j: usize| z.face[j] == NO_FACE || z.depth[j] - d > jump;
            row[x] = (x > 0 && far(i - 1))
                || (x + 1 < w && far(i + 1))
                || (y > 0 && far(i - w))
                || (y + 1 < h && far(i + w));
        }
    });
    if radius == 0 {
        return mask;
    }
    // Separable dilation (a square of side 2 radius + 1), only onto covered samples.
    let mut horiz = vec![false; w * h];
    horiz.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
        let src = &mask[y * w..(y + 1) * w];
        for x in 0..w {
            let lo = x.saturating_sub(radius);
            let hi = (x + radius).min(w - 1);
            row[x] = src[lo..=hi].iter().any(|&b| b);
        }
    });
    let mut out = vec![false; w * h];
    out.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
        let lo = y.saturating_sub(radius);
        let hi = (y + radius).min(h - 1);
        for x in 0..w {
            row[x] = z.face[y * w + x] != NO_FACE && (lo..=hi).any(|yy| horiz[yy * w + x]);
        }
    });
    out
}

/// The corner of the region (corners with equal colour) with the largest summed weight.
#[inline]
fn region_corner(color: &ColorSource, corners: [usize; 3], b: Vec3) -> usize {
    let same = |a: usize, c: usize| match color {
        ColorSource::Vertex(v) => v[a] == v[c],
        ColorSource::Scalar { values, .. } => values[a] == values[c],
    };
    let w = [b.x, b.y, b.z];
    let mut best = (0, f32::NEG_INFINITY);
    for j in 0..3 {
        let g: f32 = (0..3)
            .filter(|&k| same(corners[j], corners[k]))
            .map(|k| w[k])
            .sum();
        if g > best.1 {
            best = (j, g);
        }
    }
    corners[best.0]
}

struct Shader<'a> {
    geometry: &'a Geometry<'a>,
    surface: &'a Surface,
    screen: &'a [Vec3],
    eye: Vec3,
    ambient: f32,
    lights: &'a [(Vec3, f32, bool)],
    /// Half line width in samples and line colour, when drawing the wireframe.
    wire: Option<(f32, Vec3)>,
}

impl Shader<'_> {
    #[inline]
    fn shade(&self, f: usize, p: Vec2) -> Vec3 {
        let mesh = self.geometry.mesh;
        let tri = &mesh.faces[f];
        let b = barycentric(self.screen, tri, p).max(Vec3::ZERO);
        let b = b / (b.x + b.y + b.z).max(1e-12);
        if let Some((half, color)) = self.wire
            && self.wire_distance(tri, b) < half
        {
            return color;
        }
        let [i0, i1, i2] = tri.map(|v| v as usize);
        let s = self.surface;
        let nearest = match s.interpolation {
            Interpolation::Smooth => None,
            Interpolation::Regions => Some(region_corner(&s.color, [i0, i1, i2], b)),
        };
        let mix = |a: &[f32]| match nearest {
            Some(k) => a[k],
            None => a[i0] * b.x + a[i1] * b.y + a[i2] * b.z,
        };
        let mut base = match &s.color {
            ColorSource::Vertex(c) => match nearest {
                Some(k) => c[k],
                None => c[i0] * b.x + c[i1] * b.y + c[i2] * b.z,
            },
            ColorSource::Scalar { values, lut } => lut.get(mix(values)),
        };
        let mut spec = mix(&s.specular);
        let mut shin = mix(&s.shininess);
        let cn = &self.geometry.corner_normals[f];
        let mut n = (cn[0] * b.x + cn[1] * b.y + cn[2] * b.z).normalize_or_zero();
        if n == Vec3::ZERO {
            n = self.geometry.face_normals[f];
        }
        // Both sides are lit: a back face seen through a hole or an inside-out part shades like
        // a front face.
        if self.geometry.face_normals[f].dot(self.eye) < 0.0 {
            n = -n;
        }
        if s.grime.is_some() || s.grip.is_some() {
            let pos =
                mesh.positions[i0] * b.x + mesh.positions[i1] * b.y + mesh.positions[i2] * b.z;
            if let Some(g) = &s.grime {
                base = apply_grime(base, mix(&g.amount), g, pos);
            }
            if let Some(g) = &s.grip
                && mix(&g.mask) >= 0.5
            {
                let (height, grad) = knurl(pos, g.period_mm);
                let tangential = grad - n * grad.dot(n);
                let bumped = (n - tangential * (g.depth * g.period_mm / std::f32::consts::TAU))
                    .normalize_or_zero();
                if bumped != Vec3::ZERO {
                    n = bumped;
                }
                base = g.color * (0.55 + 0.45 * (0.5 + 0.5 * height));
                spec = g.specular;
                shin = g.shininess;
            }
        }
        let mut diffuse = self.ambient;
        let mut highlight = 0.0;
        for &(l, intensity, specular) in self.lights {
            let ndl = n.dot(l);
            if ndl <= 0.0 {
                continue;
            }
            diffuse += intensity * ndl;
            if specular && spec > 0.0 {
                let hv = (l + self.eye).normalize();
                let ndh = n.dot(hv).max(0.0);
                highlight += intensity * spec * ndh.powf(shin.max(1.0));
            }
        }
        base * diffuse + Vec3::splat(highlight)
    }

    /// Distance in samples from the sample with weights `b` to the nearest edge of `tri`.
    #[inline]
    fn wire_distance(&self, tri: &[u32; 3], b: Vec3) -> f32 {
        let [a, c0, c1] = tri.map(|v| self.screen[v as usize].truncate());
        let area2 = ((c0 - a).perp_dot(c1 - a)).abs();
        // The height over edge i is the weight of the opposite corner times 2A / |edge|.
        let d0 = b.x * area2 / (c1 - c0).length().max(1e-12);
        let d1 = b.y * area2 / (a - c1).length().max(1e-12);
        let d2 = b.z * area2 / (c0 - a).length().max(1e-12);
        d0.min(d1).min(d2)
    }
}
