//! An 8-bit sRGB RGBA image, with PNG encoding and decoding at the edge (the `png` crate).

use crate::RenderError;
use std::io::{Read, Write};

/// Row-major RGBA pixels from the top-left, sRGB, straight (not premultiplied) alpha.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<u8>,
}

impl Image {
    /// An image filled with `color`.
    pub fn new(width: u32, height: u32, color: [u8; 4]) -> Image {
        let mut rgba = Vec::with_capacity(width as usize * height as usize * 4);
        for _ in 0..width as usize * height as usize {
            rgba.extend_from_slice(&color);
        }
        Image {
            width,
            height,
            rgba,
        }
    }

    #[inline]
    fn offset(&self, x: u32, y: u32) -> usize {
        (y as usize * self.width as usize + x as usize) * 4
    }

    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let o = self.offset(x, y);
        [
            self.rgba[o],
            self.rgba[o + 1],
            self.rgba[o + 2],
            self.rgba[o + 3],
        ]
    }

    /// Draws `color` over the pixel with coverage `alpha` in [0, 1] (ignored outside the image).
    pub fn blend(&mut self, x: i64, y: i64, color: [u8; 3], alpha: f32) {
        if x < 0 || y < 0 || x >= self.width as i64 || y >= self.height as i64 {
            return;
        }
        let o = self.offset(x as u32, y as u32);
        let a = alpha.clamp(0.0, 1.0);
        let dst_a = self.rgba[o + 3] as f32 / 255.0;
        let out_a = a + dst_a * (1.0 - a);
        for c in 0..3 {
            let d = self.rgba[o + c] as f32;
            let v = if out_a > 0.0 {
                (color[c] as f32 * a + d * dst_a * (1.0 - a)) / out_a
            } else {
                0.0
            };
            self.rgba[o + c] = (v + 0.5).clamp(0.0, 255.0) as u8;
        }
        self.rgba[o + 3] = (out_a * 255.0 + 0.5) as u8;
    }

    /// Fills a rectangle (clipped to the image).
    pub fn fill_rect(&mut self, x: i64, y: i64, w: i64, h: i64, color: [u8; 3]) {
        for yy in y.max(0)..(y + h).min(self.height as i64) {
            for xx in x.max(0)..(x + w).min(self.width as i64) {
                let o = self.offset(xx as u32, yy as u32);
                self.rgba[o..o + 3].copy_from_slice(&color);
                self.rgba[o + 3] = 255;
            }
        }
    }

    /// Draws a rectangle outline `t` pixels thick.
    pub fn stroke_rect(&mut self, x: i64, y: i64, w: i64, h: i64, t: i64, color: [u8; 3]) {
        self.fill_rect(x, y, w, t, color);
        self.fill_rect(x, y + h - t, w, t, color);
        self.fill_rect(x, y, t, h, color);
        self.fill_rect(x + w - t, y, t, h, color);
    }

    /// Copies `src` with its top-left corner at (x, y), compositing by its alpha.
    pub fn draw_image(&mut self, src: &Image, x: i64, y: i64) {
        for sy in 0..src.height {
            for sx in 0..src.width {
                let p = src.pixel(sx, sy);
                if p[3] == 255 {
                    let (dx, dy) = (x + sx as i64, y + sy as i64);
                    if dx >= 0 && dy >= 0 && dx < self.width as i64 && dy < self.height as i64 {
                        let o = self.offset(dx as u32, dy as u32);
                        self.rgba[o..o + 4].copy_from_slice(&p);
                    }
                } else if p[3] > 0 {
                    self.blend(
                        x + sx as i64,
                        y + sy as i64,
                        [p[0], p[1], p[2]],
                        p[3] as f32 / 255.0,
                    );
                }
            }
        }
    }

    /// True when every pixel is the same.
    pub fn is_uniform(&self) -> bool {
        self.rgba.chunks_exact(4).all(|p| p == &self.rgba[..4])
    }

    /// Encodes as an 8-bit RGBA PNG.
    pub fn write_png(&self, w: impl Write) -> std::io::Result<()> {
        let mut enc = png::Encoder::new(w, self.width, self.height);
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        let mut writer = enc.write_header().map_err(std::io::Error::other)?;
        writer
            .write_image_data(&self.rgba)
            .map_err(std::io::Error::other)?;
        writer.finish().map_err(std::io::Error::other)
    }

    /// The PNG bytes.
    pub fn to_png(&self) -> Vec<u8> {
        let mut out = Vec::new();
        self.write_png(&mut out)
            .expect("PNG encoding into memory cannot fail");
        out
    }

    /// Decodes an 8-bit RGB or RGBA PNG (for goldens and round trips).
    pub fn read_png(mut r: impl Read) -> Result<Image, RenderError> {
        let bad = |e: String| RenderError::Png(e);
        let mut bytes = Vec::new();
        r.read_to_end(&mut bytes).map_err(|e| bad(e.to_string()))?;
        let mut dec = png::Decoder::new(std::io::Cursor::new(bytes));
        dec.set_transformations(png::Transformations::EXPAND);
        let mut reader = dec.read_info().map_err(|e| bad(e.to_string()))?;
        let mut buf = vec![0; reader.output_buffer_size().unwrap_or(0)];
        let info = reader
            .next_frame(&mut buf)
            .map_err(|e| bad(e.to_string()))?;
        if info.bit_depth != png::BitDepth::Eight {
            return Err(bad(format!(
                "{:?}-bit PNG: only 8-bit images are read",
                info.bit_depth
            )));
        }
        let px = info.width as usize * info.height as usize;
        let rgba = match info.color_type {
            png::ColorType::Rgba => buf[..px * 4].to_vec(),
            png::ColorType::Rgb => buf[..px * 3]
                .chunks_exact(3)
                .flat_map(|c| [c[0], c[1], c[2], 255])
                .collect(),
            png::ColorType::Grayscale => buf[..px].iter().flat_map(|&g| [g, g, g, 255]).collect(),
            png::ColorType::GrayscaleAlpha => buf[..px * 2]
                .chunks_exact(2)
                .flat_map(|c| [c[0], c[0], c[0], c[1]])
                .collect(),
            other => return Err(bad(format!("unsupported PNG colour type {other:?}"))),
        };
        Ok(Image {
            width: info.width,
            height: info.height,
            rgba,
        })
    }
}

/// How two images of the same size differ: pixels whose largest channel difference exceeds
/// `tolerance`, and the largest difference seen.
pub fn count_differing_pixels(a: &Image, b: &Image, tolerance: u8) -> Option<(usize, u8)> {
    if a.width != b.width || a.height != b.height {
        return None;
    }
    let mut count = 0;
    let mut worst = 0;
    for (p, q) in a.rgba.chunks_exact(4).zip(b.rgba.chunks_exact(4)) {
        let d = p
            .iter()
            .zip(q)
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap_or(0);
        worst = worst.max(d);
        if d > tolerance {
            count += 1;
        }
    }
    Some((count, worst))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_round_trip() {
        let mut img = Image::new(7, 5, [10, 20, 30, 255]);
        img.fill_rect(1, 1, 3, 2, [200, 100, 0]);
        img.blend(6, 4, [255, 255, 255], 0.5);
        let back = Image::read_png(&img.to_png()[..]).unwrap();
        assert_eq!(back, img);
    }

    #[test]
    fn broken_png_is_an_error() {
        assert!(Image::read_png(&b"\x89PNG\r\n\x1a\nnot really"[..]).is_err());
    }
}
