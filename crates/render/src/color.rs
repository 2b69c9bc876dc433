//! sRGB <-> linear conversions. Shading and antialiasing happen in linear light; images and vertex
//! colours are stored as 8-bit sRGB.

use glam::Vec3;
use std::sync::OnceLock;

/// Linear value in [0, 1] of an 8-bit sRGB channel.
pub fn srgb_to_linear(c: u8) -> f32 {
    static LUT: OnceLock<[f32; 256]> = OnceLock::new();
    LUT.get_or_init(|| {
        let mut t = [0.0; 256];
        for (i, v) in t.iter_mut().enumerate() {
            let s = i as f32 / 255.0;
            *v = if s <= 0.04045 {
                s / 12.92
            } else {
                ((s + 0.055) / 1.055).powf(2.4)
            };
        }
        t
    })[c as usize]
}

const OUT_STEPS: usize = 4096;

/// 8-bit sRGB of a linear value (clamped to [0, 1]).
#[inline]
pub fn linear_to_srgb(v: f32) -> u8 {
    static LUT: OnceLock<Vec<u8>> = OnceLock::new();
    let lut = LUT.get_or_init(|| {
        (0..=OUT_STEPS)
            .map(|i| {
                let l = i as f32 / OUT_STEPS as f32;
                let s = if l <= 0.003_130_8 {
                    l * 12.92
                } else {
                    1.055 * l.powf(1.0 / 2.4) - 0.055
                };
                (s * 255.0 + 0.5).clamp(0.0, 255.0) as u8
            })
            .collect()
    });
    let i = (v.clamp(0.0, 1.0) * OUT_STEPS as f32 + 0.5) as usize;
    lut[i.min(OUT_STEPS)]
}

/// Linear RGB of an sRGB triple.
pub fn linear_rgb(c: [u8; 3]) -> Vec3 {
    Vec3::new(
        srgb_to_linear(c[0]),
        srgb_to_linear(c[1]),
        srgb_to_linear(c[2]),
    )
}

/// sRGB triple of a linear RGB colour.
pub fn srgb(c: Vec3) -> [u8; 3] {
    [
        linear_to_srgb(c.x),
        linear_to_srgb(c.y),
        linear_to_srgb(c.z),
    ]
}

/// Parses `#RRGGBB` (the `#` optional).
pub fn parse_hex(s: &str) -> Option<[u8; 3]> {
    let h = s.trim().trim_start_matches('#');
    if h.len() != 6 || !h.is_ascii() {
        return None;
    }
    let byte = |i: usize| u8::from_str_radix(&h[i..i + 2], 16).ok();
    Some([byte(0)?, byte(2)?, byte(4)?])
}

/// `#rrggbb` of an sRGB triple.
pub fn hex(c: [u8; 3]) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_every_byte() {
        for c in 0..=255u8 {
            assert_eq!(linear_to_srgb(srgb_to_linear(c)), c);
        }
    }

    #[test]
    fn hex_round_trip() {
        assert_eq!(parse_hex("#1a2B3c"), Some([0x1a, 0x2b, 0x3c]));
        assert_eq!(hex([0x1a, 0x2b, 0x3c]), "#1a2b3c");
        assert_eq!(parse_hex("#12345"), None);
        assert_eq!(parse_hex("#12345g"), None);
    }
}
