//! Colour maps from a value in [0, 1] to a colour.
//!
//! - `viridis` (the default): perceptually uniform and readable with the common colour-vision
//!   deficiencies and in greyscale (van der Walt and Smith, matplotlib's default; CC0 data, sampled
//!   here at 11 points and interpolated in sRGB).
//! - `jet`: the paper's map (figures 1, 4-7: blue = least, red = most salient), MATLAB's piecewise
//!   linear definition. Not perceptually uniform: its bright cyan and yellow bands read as edges.
//! - `cividis`: uniform and designed for colour-vision deficiency; used for the confidence map so it
//!   is never mistaken for saliency.

use crate::color::{linear_rgb, srgb_to_linear};
use glam::Vec3;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Hash)]
pub enum Colormap {
    #[default]
    Viridis,
    Jet,
    Cividis,
}

const VIRIDIS: [u32; 11] = [
    0x440154, 0x482475, 0x414487, 0x355f8d, 0x2a788e, 0x21918c, 0x22a884, 0x44bf70, 0x7ad151,
    0xbddf26, 0xfde725,
];

const CIVIDIS: [u32; 11] = [
    0x002051, 0x0a326a, 0x2b446e, 0x4d566d, 0x696970, 0x7f7c75, 0x948f78, 0xada476, 0xcaba6a,
    0xead156, 0xfdea45,
];

fn sample_anchors(anchors: &[u32], t: f32) -> [u8; 3] {
    let x = t * (anchors.len() - 1) as f32;
    let i = (x.floor() as usize).min(anchors.len() - 2);
    let f = x - i as f32;
    let ch = |c: u32, s: u32| ((c >> s) & 0xff) as f32;
    let mix = |s: u32| {
        let v = ch(anchors[i], s) * (1.0 - f) + ch(anchors[i + 1], s) * f;
        (v + 0.5).clamp(0.0, 255.0) as u8
    };
    [mix(16), mix(8), mix(0)]
}

impl Colormap {
    pub const ALL: [Colormap; 3] = [Colormap::Viridis, Colormap::Jet, Colormap::Cividis];

    pub fn name(self) -> &'static str {
        match self {
            Colormap::Viridis => "viridis",
            Colormap::Jet => "jet",
            Colormap::Cividis => "cividis",
        }
    }

    /// The sRGB colour at `t` (clamped to [0, 1]; NaN reads as 0).
    pub fn srgb(self, t: f32) -> [u8; 3] {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        match self {
            Colormap::Viridis => sample_anchors(&VIRIDIS, t),
            Colormap::Cividis => sample_anchors(&CIVIDIS, t),
            Colormap::Jet => {
                let c = |x: f32| ((1.5 - (4.0 * t - x).abs()).clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
                [c(3.0), c(2.0), c(1.0)]
            }
        }
    }

    /// The linear-light colour at `t`.
    pub fn linear(self, t: f32) -> Vec3 {
        linear_rgb(self.srgb(t))
    }

    /// A lookup table of `n` linear colours, for per-pixel sampling.
    pub fn lut(self) -> Lut {
        Lut {
            colors: (0..LUT_SIZE)
                .map(|i| {
                    let c = self.srgb(i as f32 / (LUT_SIZE - 1) as f32);
                    Vec3::new(
                        srgb_to_linear(c[0]),
                        srgb_to_linear(c[1]),
                        srgb_to_linear(c[2]),
                    )
                })
                .collect(),
        }
    }
}

impl std::str::FromStr for Colormap {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Colormap::ALL
            .into_iter()
            .find(|c| c.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| format!("unknown colour map `{s}`: use viridis, jet or cividis"))
    }
}

const LUT_SIZE: usize = 1024;

/// A colour map sampled finely in linear light.
#[derive(Clone, Debug, PartialEq)]
pub struct Lut {
    colors: Vec<Vec3>,
}

impl Lut {
    #[inline]
    pub fn get(&self, t: f32) -> Vec3 {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        self.colors[(t * (LUT_SIZE - 1) as f32 + 0.5) as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jet_runs_blue_to_red() {
        assert_eq!(Colormap::Jet.srgb(0.0), [0, 0, 128]);
        assert_eq!(Colormap::Jet.srgb(1.0), [128, 0, 0]);
        assert_eq!(Colormap::Jet.srgb(0.5), [128, 255, 128]);
    }

    #[test]
    fn viridis_ends_and_is_monotone_in_lightness() {
        assert_eq!(Colormap::Viridis.srgb(0.0), [0x44, 0x01, 0x54]);
        assert_eq!(Colormap::Viridis.srgb(1.0), [0xfd, 0xe7, 0x25]);
        // Perceptual uniformity implies lightness rises monotonically: check relative luminance.
        let lum = |t: f32| {
            let c = Colormap::Viridis.linear(t);
            0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
        };
        let mut last = lum(0.0);
        for i in 1..=100 {
            let l = lum(i as f32 / 100.0);
            assert!(l > last, "luminance falls at {i}");
            last = l;
        }
    }

    #[test]
    fn names_parse() {
        for c in Colormap::ALL {
            assert_eq!(c.name().parse::<Colormap>(), Ok(c));
        }
        assert!("rainbow".parse::<Colormap>().is_err());
    }
}
