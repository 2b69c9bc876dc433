//! What a surface looks like at each vertex: base colour (or a scalar looked up in a colour map
//! per pixel), specular strength and shininess, and two procedural layers for the section 7.3
//! rendering suggestions: grime (darkening where handled) and a grip texture (a bumped knurl).
//!
//! All colours here are linear RGB. Attributes are per vertex and interpolated inside a face
//! either smoothly (barycentric) or by the nearest corner (flat regions with crisp borders).

use crate::colormap::Lut;
use glam::Vec3;

/// Where a pixel's base colour comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum ColorSource {
    /// One linear RGB colour per vertex.
    Vertex(Vec<Vec3>),
    /// One value in [0, 1] per vertex, interpolated, then looked up per pixel (so a coarse mesh
    /// still shows the map's true colours between vertices).
    Scalar { values: Vec<f32>, lut: Lut },
}

/// How per-vertex attributes vary inside a face.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Interpolation {
    #[default]
    Smooth,
    /// Flat regions with crisp borders (clusters): corners with the same colour form a region,
    /// and a pixel takes the region with the largest summed barycentric weight, so a border runs
    /// straight through each face, half-way between its corners, and continues across faces.
    Regions,
}

/// Dirt where the object is handled (the paper's "dirt effect for the mug").
#[derive(Clone, Debug, PartialEq)]
pub struct Grime {
    /// How dirty each vertex is, 0 to 1.
    pub amount: Vec<f32>,
    /// The colour dirt tends to (linear RGB).
    pub color: Vec3,
    /// Feature size of the blotchy noise that breaks the dirt up, in mm.
    pub scale_mm: f32,
}

/// A procedural grip texture: a solid (UV-free) egg-crate knurl that bumps the normal and
/// darkens the grooves, on the vertices marked in `mask`.
#[derive(Clone, Debug, PartialEq)]
pub struct Grip {
    /// 1 where the grip is, 0 elsewhere (per vertex; a pixel takes the grip when the interpolated
    /// mask is at least 0.5, so the border is crisp).
    pub mask: Vec<f32>,
    /// Rubber colour (linear RGB).
    pub color: Vec3,
    /// Knurl period in mm.
    pub period_mm: f32,
    /// Bump strength (tilt of the normal at the steepest point of a bump; about 0.3 to 1).
    pub depth: f32,
    pub specular: f32,
    pub shininess: f32,
}

/// Everything the shader needs per vertex.
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    pub color: ColorSource,
    pub interpolation: Interpolation,
    /// Specular strength per vertex (0 = matte, 1 = a bright highlight).
    pub specular: Vec<f32>,
    /// Blinn-Phong exponent per vertex (higher = smaller, sharper highlight).
    pub shininess: Vec<f32>,
    pub grime: Option<Grime>,
    pub grip: Option<Grip>,
}

impl Surface {
    /// A uniform material: one colour (sRGB), one specular strength and shininess.
    pub fn uniform(vertex_count: usize, color: [u8; 3], specular: f32, shininess: f32) -> Surface {
        Surface {
            color: ColorSource::Vertex(vec![crate::color::linear_rgb(color); vertex_count]),
            interpolation: Interpolation::Smooth,
            specular: vec![specular; vertex_count],
            shininess: vec![shininess; vertex_count],
            grime: None,
            grip: None,
        }
    }

    /// Vertex colours as sRGB bytes (for PLY and glTF export): the base colour with grime and the
    /// grip colour baked in at each vertex.
    pub fn vertex_srgb(&self, positions: &[Vec3]) -> Vec<[u8; 3]> {
        (0..positions.len())
            .map(|v| {
                let mut c = match &self.color {
                    ColorSource::Vertex(c) => c[v],
                    ColorSource::Scalar { values, lut } => lut.get(values[v]),
                };
                if let Some(g) = &self.grime {
                    c = apply_grime(c, g.amount[v], g, positions[v]);
                }
                if let Some(g) = &self.grip
                    && g.mask[v] >= 0.5
                {
                    c = g.color;
                }
                crate::color::srgb(c)
            })
            .collect()
    }

    /// Checks that every per-vertex array covers `n` vertices.
    pub fn covers(&self, n: usize) -> bool {
        let color = match &self.color {
            ColorSource::Vertex(c) => c.len(),
            ColorSource::Scalar { values, .. } => values.len(),
        };
        color == n
            && self.specular.len() == n
            && self.shininess.len() == n
            && self.grime.as_ref().is_none_or(|g| g.amount.len() == n)
            && self.grip.as_ref().is_none_or(|g| g.mask.len() == n)
    }
}

/// Dirty colour: blotchy noise modulates how much of the grime colour shows.
#[inline]
pub(crate) fn apply_grime(base: Vec3, amount: f32, g: &Grime, p: Vec3) -> Vec3 {
    if amount <= 0.0 {
        return base;
    }
    let n = fbm(p / g.scale_mm.max(1e-6));
    let k = (amount * (0.55 + 0.9 * n)).clamp(0.0, 0.95);
    base.lerp(g.color, k)
}

/// Height of the knurl at `p` (in [-1, 1]) and its gradient per mm.
#[inline]
pub(crate) fn knurl(p: Vec3, period_mm: f32) -> (f32, Vec3) {
    let w = std::f32::consts::TAU / period_mm.max(1e-6);
    let q = p * w;
    let (sx, cx) = q.x.sin_cos();
    let (sy, cy) = q.y.sin_cos();
    let (sz, cz) = q.z.sin_cos();
    let h = sx * sy * sz;
    (h, Vec3::new(cx * sy * sz, sx * cy * sz, sx * sy * cz) * w)
}

#[inline]
fn hash3(x: i32, y: i32, z: i32) -> f32 {
    let mut h = (x as u32).wrapping_mul(0x8da6_b343)
        ^ (y as u32).wrapping_mul(0xd816_3841)
        ^ (z as u32).wrapping_mul(0xcb1a_b31f);
    h ^= h >> 15;
    h = h.wrapping_mul(0x2c1b_3c6d);
    h ^= h >> 12;
    h = h.wrapping_mul(0x297a_2d39);
    h ^= h >> 15;
    (h >> 8) as f32 / (1u32 << 24) as f32
}

/// Trilinear value noise with smoothstep weights, in [0, 1].
fn value_noise(p: Vec3) -> f32 {
    let f = p.floor();
    let t = p - f;
    let s = t * t * (Vec3::splat(3.0) - 2.0 * t);
    let (x, y, z) = (f.x as i32, f.y as i32, f.z as i32);
    let mut acc = 0.0;
    for dz in 0..2 {
        for dy in 0..2 {
            for dx in 0..2 {
                let w = (if dx == 1 { s.x } else { 1.0 - s.x })
                    * (if dy == 1 { s.y } else { 1.0 - s.y })
                    * (if dz == 1 { s.z } else { 1.0 - s.z });
                acc += w * hash3(x + dx, y + dy, z + dz);
            }
        }
    }
    acc
}

/// Two octaves of value noise, in [0, 1].
pub(crate) fn fbm(p: Vec3) -> f32 {
    (value_noise(p) * 2.0 + value_noise(p * 2.03 + Vec3::splat(17.1))) / 3.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn knurl_gradient_matches_finite_differences() {
        let p = Vec3::new(1.3, -0.7, 2.2);
        let (h, g) = knurl(p, 3.0);
        let e = 1e-3;
        for (i, axis) in [Vec3::X, Vec3::Y, Vec3::Z].into_iter().enumerate() {
            let d = (knurl(p + axis * e, 3.0).0 - knurl(p - axis * e, 3.0).0) / (2.0 * e);
            assert!((d - g[i]).abs() < 1e-2, "axis {i}: {d} vs {}", g[i]);
        }
        assert!(h.abs() <= 1.0);
    }

    #[test]
    fn noise_is_deterministic_and_bounded() {
        let mut seen = Vec::new();
        for i in 0..200 {
            let p = Vec3::new(i as f32 * 0.37, i as f32 * 0.11, -(i as f32) * 0.23);
            let n = fbm(p);
            assert!((0.0..=1.0).contains(&n));
            assert_eq!(n, fbm(p));
            seen.push(n);
        }
        let mean = seen.iter().sum::<f32>() / seen.len() as f32;
        assert!((0.3..0.7).contains(&mean), "{mean}");
    }
}
