//! Labels for colour bars and legends: the public-domain 8 x 8 bitmap glyphs of `font8x8`, drawn
//! at an integer scale so they stay crisp. ASCII only; other characters draw as `?`.

use crate::image::Image;
use font8x8::legacy::BASIC_LEGACY;

/// Glyph cell size in pixels at scale 1.
pub const CELL: u32 = 8;

/// Width in pixels of `text` at `scale`.
pub fn text_width(text: &str, scale: u32) -> u32 {
    text.chars().count() as u32 * CELL * scale
}

/// Height in pixels of a line at `scale`.
pub fn line_height(scale: u32) -> u32 {
    CELL * scale
}

/// Draws `text` with its top-left corner at (x, y).
pub fn draw_text(img: &mut Image, x: i64, y: i64, text: &str, scale: u32, color: [u8; 3]) {
    let s = scale.max(1) as i64;
    for (i, ch) in text.chars().enumerate() {
        let code = if ch.is_ascii() && !ch.is_ascii_control() {
            ch as usize
        } else {
            '?' as usize
        };
        let glyph = BASIC_LEGACY[code];
        let gx = x + i as i64 * CELL as i64 * s;
        for (row, bits) in glyph.iter().enumerate() {
            for col in 0..8 {
                if bits & (1 << col) != 0 {
                    img.fill_rect(gx + col * s, y + row as i64 * s, s, s, color);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_draws_inside_its_box() {
        let mut img = Image::new(40, 10, [255, 255, 255, 255]);
        draw_text(&mut img, 1, 1, "Ab1", 1, [0, 0, 0]);
        let dark: Vec<(u32, u32)> = (0..10)
            .flat_map(|y| (0..40).map(move |x| (x, y)))
            .filter(|&(x, y)| img.pixel(x, y)[0] == 0)
            .collect();
        assert!(dark.len() > 20);
        assert!(
            dark.iter()
                .all(|&(x, y)| (1..25).contains(&x) && (1..9).contains(&y))
        );
        assert_eq!(text_width("Ab1", 2), 48);
    }
}
