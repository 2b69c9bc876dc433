//! Legends drawn beside the views: a colour bar for continuous maps (ticks with values, a title,
//! "less"/"more" at the ends) or swatches for discrete ones (clusters, wear, grip).

use crate::colormap::Colormap;
use crate::font::{draw_text, line_height, text_width};
use crate::image::Image;

/// What a legend shows.
#[derive(Clone, Debug, PartialEq)]
pub enum Legend {
    ColorBar {
        colormap: Colormap,
        /// The values at the bottom and top of the bar.
        lo: f32,
        hi: f32,
        title: String,
    },
    Swatches {
        title: String,
        /// sRGB colour and label, listed top to bottom.
        entries: Vec<([u8; 3], String)>,
    },
}

const INK: [u8; 3] = [30, 30, 34];
const GREY: [u8; 3] = [95, 95, 100];

/// Formats a tick value with as few decimals as its range needs.
pub fn tick_label(v: f32, span: f32) -> String {
    let decimals = if span >= 50.0 {
        0
    } else if span >= 5.0 {
        1
    } else if span >= 0.05 {
        2
    } else {
        4
    };
    format!("{v:.decimals$}")
}

/// Round tick values inside [lo, hi] (steps of 1, 2 or 5 times a power of ten, at most 7 ticks)
/// and their labels. Equal ends give one tick.
pub fn ticks(lo: f32, hi: f32) -> Vec<(f32, String)> {
    let span = (hi - lo) as f64;
    if span.is_nan() || span <= 0.0 || !span.is_finite() {
        return vec![(lo, tick_label(lo, 1.0))];
    }
    let raw = span / 4.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|&s| span / s <= 6.0)
        .unwrap_or(10.0 * mag);
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    let first = (lo as f64 / step).ceil() as i64;
    let last = (hi as f64 / step + 1e-9).floor() as i64;
    (first..=last)
        .map(|i| {
            let v = i as f64 * step;
            let v = if v.abs() < step * 1e-9 { 0.0 } else { v };
            (v as f32, format!("{v:.decimals$}"))
        })
        .collect()
}

/// Text scale for an image `height` pixels tall.
pub fn text_scale(height: u32) -> u32 {
    ((height as f32 / 300.0).round() as u32).max(1)
}

impl Legend {
    /// Width in pixels the legend needs beside a tile `height` pixels tall.
    pub fn width(&self, height: u32) -> u32 {
        let s = text_scale(height);
        let pad = 6 * s;
        match self {
            Legend::ColorBar { lo, hi, title, .. } => {
                let ticks = ticks(*lo, *hi)
                    .iter()
                    .map(|(_, l)| text_width(l, s))
                    .max()
                    .unwrap_or(0);
                let bar = bar_width(height);
                (pad + bar + 6 * s + ticks + pad)
                    .max(text_width(title, s) + 2 * pad)
                    .max(text_width("more", s) + 2 * pad)
            }
            Legend::Swatches { title, entries } => {
                let sw = line_height(s) + 4 * s;
                entries
                    .iter()
                    .map(|(_, t)| pad + sw + 4 * s + text_width(t, s) + pad)
                    .max()
                    .unwrap_or(0)
                    .max(text_width(title, s) + 2 * pad)
            }
        }
    }

    /// Draws the legend into the rectangle at (x, y) of `w` x `h` pixels.
    pub fn draw(&self, img: &mut Image, x: i64, y: i64, w: u32, h: u32) {
        let s = text_scale(h);
        let lh = line_height(s) as i64;
        let pad = 6 * s as i64;
        match self {
            Legend::ColorBar {
                colormap,
                lo,
                hi,
                title,
            } => {
                let bar_w = bar_width(h) as i64;
                let top = y + (h as f64 * 0.2) as i64;
                let bottom = y + (h as f64 * 0.82) as i64;
                let bx = x + pad;
                // Tick labels reach half a line past the bar's ends: "more" and "less" sit clear.
                let more_y = top - lh / 2 - lh - 3 * s as i64;
                draw_text(img, x + pad, more_y - lh - 3 * s as i64, title, s, INK);
                draw_text(img, bx, more_y, "more", s, GREY);
                draw_text(img, bx, bottom + lh / 2 + 3 * s as i64, "less", s, GREY);
                let span = (bottom - top).max(1);
                for yy in top..bottom {
                    let t = 1.0 - (yy - top) as f32 / (span - 1).max(1) as f32;
                    img.fill_rect(bx, yy, bar_w, 1, colormap.srgb(t));
                }
                img.stroke_rect(bx - 1, top - 1, bar_w + 2, span + 2, 1, INK);
                for (value, label) in ticks(*lo, *hi) {
                    let t = if hi > lo {
                        (value - lo) / (hi - lo)
                    } else {
                        0.5
                    };
                    let yy = bottom - 1 - ((span - 1) as f32 * t).round() as i64;
                    img.fill_rect(bx + bar_w, yy, 2 * s as i64, s as i64, INK);
                    draw_text(img, bx + bar_w + 6 * s as i64, yy - lh / 2, &label, s, INK);
                }
                let _ = w;
            }
            Legend::Swatches { title, entries } => {
                let sw = lh + 4 * s as i64;
                let row = sw + 4 * s as i64;
                let total = lh + 2 * s as i64 + row * entries.len() as i64;
                let mut yy = y + ((h as i64 - total) / 2).max(pad);
                draw_text(img, x + pad, yy, title, s, INK);
                yy += lh + 3 * s as i64;
                for (color, label) in entries {
                    img.fill_rect(x + pad, yy, sw, sw, *color);
                    img.stroke_rect(x + pad, yy, sw, sw, 1, INK);
                    draw_text(
                        img,
                        x + pad + sw + 4 * s as i64,
                        yy + (sw - lh) / 2,
                        label,
                        s,
                        INK,
                    );
                    yy += row;
                }
            }
        }
    }
}

fn bar_width(height: u32) -> u32 {
    ((height as f32 * 0.035) as u32).max(10)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_fit_the_range() {
        assert_eq!(tick_label(0.5, 1.0), "0.50");
        assert_eq!(tick_label(12.34, 20.0), "12.3");
        assert_eq!(tick_label(120.0, 200.0), "120");
        let t: Vec<String> = ticks(-0.1, 1.0).into_iter().map(|t| t.1).collect();
        assert_eq!(t, ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
        let t: Vec<String> = ticks(0.0, 1.0).into_iter().map(|t| t.1).collect();
        assert_eq!(t, ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
        let t: Vec<String> = ticks(-30.0, 30.0).into_iter().map(|t| t.1).collect();
        assert_eq!(t, ["-30", "-20", "-10", "0", "10", "20", "30"]);
        assert_eq!(ticks(0.5, 0.5).len(), 1);
    }

    #[test]
    fn colour_bar_shows_the_map_top_to_bottom() {
        let legend = Legend::ColorBar {
            colormap: Colormap::Jet,
            lo: 0.0,
            hi: 1.0,
            title: "saliency".into(),
        };
        let (w, h) = (legend.width(400), 400);
        let mut img = Image::new(w, h, [255, 255, 255, 255]);
        legend.draw(&mut img, 0, 0, w, h);
        let x = 6 + 7;
        let top = img.pixel(x, (h as f32 * 0.27) as u32);
        let bottom = img.pixel(x, (h as f32 * 0.76) as u32);
        assert!(top[0] > 150 && top[2] < 50, "top is red: {top:?}");
        assert!(
            bottom[2] > 150 && bottom[0] < 50,
            "bottom is blue: {bottom:?}"
        );
    }
}
