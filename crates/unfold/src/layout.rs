//! Layout: islands turned to their smallest bounding box and packed onto pages, one stock at a
//! time.
//!
//! Each island (faces, tabs and all) is rotated so its convex hull's minimum-area bounding box is
//! axis-aligned (that box is aligned with a hull edge), then the boxes, padded by the spacing
//! between islands, are packed by MaxRects with the best-short-side-fit rule (Jylänki, "A
//! Thousand Ways to Pack the Bin", 2010), largest first, each box allowed a quarter turn. A new
//! page opens when no page of the island's stock has room. Packing starts at the top-left corner. Layout coordinates are page
//! millimetres with y up from the bottom-left corner; the printable area excludes the margin on
//! every side and the legend band at the bottom.

use crate::geom::{Rigid, convex_hull, fitting_box, hull_boxes};
use glam::DVec2;

/// A sheet of paper and how it is used.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PageSpec {
    pub width_mm: f64,
    pub height_mm: f64,
    /// Blank border on every side, mm. Default 10 (most printers cannot print the outer 5 mm).
    pub margin_mm: f64,
    /// Height of the legend band above the bottom margin, mm. Default 8.
    pub legend_mm: f64,
    /// Clear paper between islands, mm. Default 3 (room for the knife).
    pub spacing_mm: f64,
}

impl PageSpec {
    pub fn new(width_mm: f64, height_mm: f64) -> PageSpec {
        PageSpec {
            width_mm,
            height_mm,
            margin_mm: 10.0,
            legend_mm: 8.0,
            spacing_mm: 3.0,
        }
    }
    pub fn a4() -> PageSpec {
        PageSpec::new(210.0, 297.0)
    }
    pub fn a3() -> PageSpec {
        PageSpec::new(297.0, 420.0)
    }
    pub fn letter() -> PageSpec {
        PageSpec::new(215.9, 279.4)
    }
    /// Width and height of the printable area, mm.
    pub fn printable(&self) -> (f64, f64) {
        (
            self.width_mm - 2.0 * self.margin_mm,
            self.height_mm - 2.0 * self.margin_mm - self.legend_mm,
        )
    }
    /// Bottom-left corner of the printable area.
    pub fn origin(&self) -> DVec2 {
        DVec2::new(self.margin_mm, self.margin_mm + self.legend_mm)
    }
}

impl Default for PageSpec {
    fn default() -> Self {
        PageSpec::a4()
    }
}

/// Where an island goes: its page and the motion from its frame to page coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placement {
    pub page: usize,
    pub motion: Rigid,
}

/// One page of the layout.
#[derive(Clone, Debug, PartialEq)]
pub struct PageLayout {
    pub stock: usize,
    /// Islands on this page, in placing order.
    pub islands: Vec<usize>,
}

/// An island larger than the printable area.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("island {island} is {width:.1} x {height:.1} mm, larger than the printable area")]
pub struct TooBig {
    pub island: usize,
    pub width: f64,
    pub height: f64,
}

#[derive(Clone, Copy, Debug)]
struct Rect {
    x: f64,
    y: f64,
    w: f64,
    h: f64,
}

impl Rect {
    fn contains(&self, o: &Rect) -> bool {
        o.x >= self.x
            && o.y >= self.y
            && o.x + o.w <= self.x + self.w
            && o.y + o.h <= self.y + self.h
    }
}

struct Bin {
    free: Vec<Rect>,
}

impl Bin {
    fn new(w: f64, h: f64) -> Bin {
        Bin {
            free: vec![Rect {
                x: 0.0,
                y: 0.0,
                w,
                h,
            }],
        }
    }

    /// Best short side fit: (short leftover, long leftover, x, y, turned); ties go to the
    /// lowest, then leftmost, free rectangle.
    fn find(&self, w: f64, h: f64) -> Option<(f64, f64, f64, f64, bool)> {
        type Key = (f64, f64, f64, f64);
        let mut best: Option<(Key, f64, f64, bool)> = None;
        for r in &self.free {
            for (rw, rh, turned) in [(w, h, false), (h, w, true)] {
                if rw <= r.w && rh <= r.h {
                    let (a, b) = (r.w - rw, r.h - rh);
                    let key = (a.min(b), a.max(b), r.y, r.x);
                    if best.is_none_or(|(k, ..)| key < k) {
                        best = Some((key, r.x, r.y, turned));
                    }
                }
            }
        }
        best.map(|(k, x, y, t)| (k.0, k.1, x, y, t))
    }

    fn place(&mut self, p: Rect) {
        let mut out = Vec::with_capacity(self.free.len() + 4);
        for r in &self.free {
            if p.x >= r.x + r.w || p.x + p.w <= r.x || p.y >= r.y + r.h || p.y + p.h <= r.y {
                out.push(*r);
                continue;
            }
            if p.x > r.x {
                out.push(Rect { w: p.x - r.x, ..*r });
            }
            if p.x + p.w < r.x + r.w {
                out.push(Rect {
                    x: p.x + p.w,
                    w: r.x + r.w - (p.x + p.w),
                    ..*r
                });
            }
            if p.y > r.y {
                out.push(Rect { h: p.y - r.y, ..*r });
            }
            if p.y + p.h < r.y + r.h {
                out.push(Rect {
                    y: p.y + p.h,
                    h: r.y + r.h - (p.y + p.h),
                    ..*r
                });
            }
        }
        // Drop free rectangles inside others (keep the first of equal ones).
        let mut keep = vec![true; out.len()];
        for i in 0..out.len() {
            if !keep[i] {
                continue;
            }
            for j in 0..out.len() {
                if i != j
                    && keep[j]
                    && out[j].contains(&out[i])
                    && (j < i || !out[i].contains(&out[j]))
                {
                    keep[i] = false;
                    break;
                }
            }
        }
        self.free = out
            .into_iter()
            .zip(keep)
            .filter(|(_, k)| *k)
            .map(|(r, _)| r)
            .collect();
    }
}

/// The turn that gives `points` their smallest bounding box, and that box's size.
pub fn best_orientation(points: &[DVec2]) -> (f64, f64, f64) {
    let hull = convex_hull(points);
    let boxes = hull_boxes(&hull);
    let b = boxes
        .iter()
        .min_by(|a, b| (a.width * a.height).total_cmp(&(b.width * b.height)))
        .copied()
        .unwrap_or(crate::geom::Oriented {
            angle: 0.0,
            width: 0.0,
            height: 0.0,
        });
    (b.angle, b.width, b.height)
}

/// Packs islands (each given by its outline points in its own frame, tabs included) onto pages;
/// `island_stock` is each island's stock and `stocks` their number; `extra_angles` are more
/// orientations to try per island (radians) besides its hull's edges. Pages come stock by stock.
pub fn layout(
    outlines: &[Vec<DVec2>],
    extra_angles: &[Vec<f64>],
    island_stock: &[usize],
    stocks: usize,
    page: &PageSpec,
) -> Result<(Vec<PageLayout>, Vec<Placement>), TooBig> {
    let (pw, ph) = page.printable();
    let sp = page.spacing_mm;
    let mut placements = vec![
        Placement {
            page: 0,
            motion: Rigid::IDENTITY,
        };
        outlines.len()
    ];
    let mut pages: Vec<PageLayout> = Vec::new();
    let mut oriented: Vec<(f64, f64, f64)> = Vec::with_capacity(outlines.len());
    for (i, o) in outlines.iter().enumerate() {
        match fitting_box(
            o,
            extra_angles.get(i).map_or(&[][..], Vec::as_slice),
            pw,
            ph,
        ) {
            Some(b) => oriented.push((b.angle, b.width, b.height)),
            None => {
                let (_, width, height) = best_orientation(o);
                return Err(TooBig {
                    island: i,
                    width,
                    height,
                });
            }
        }
    }
    for stock in 0..stocks {
        let mut order: Vec<usize> = (0..outlines.len())
            .filter(|&i| island_stock[i] == stock)
            .collect();
        order.sort_by(|&a, &b| {
            let (_, aw, ah) = oriented[a];
            let (_, bw, bh) = oriented[b];
            (bw.max(bh), bw * bh)
                .partial_cmp(&(aw.max(ah), aw * ah))
                .unwrap()
                .then(a.cmp(&b))
        });
        let first_page = pages.len();
        let mut bins: Vec<Bin> = Vec::new();
        for i in order {
            let (angle, w, h) = oriented[i];
            let mut found = None;
            for (b, bin) in bins.iter().enumerate() {
                if let Some((_, _, x, y, turned)) = bin.find(w + sp, h + sp) {
                    found = Some((b, x, y, turned));
                    break;
                }
            }
            if found.is_none() {
                let bin = Bin::new(pw + sp, ph + sp);
                match bin.find(w + sp, h + sp) {
                    Some((_, _, x, y, turned)) => {
                        bins.push(bin);
                        pages.push(PageLayout {
                            stock,
                            islands: Vec::new(),
                        });
                        found = Some((bins.len() - 1, x, y, turned));
                    }
                    None => {
                        return Err(TooBig {
                            island: i,
                            width: w,
                            height: h,
                        });
                    }
                }
            }
            let (b, x, y, turned) = found.unwrap();
            let (rw, rh) = if turned { (h, w) } else { (w, h) };
            bins[b].place(Rect {
                x,
                y,
                w: rw + sp,
                h: rh + sp,
            });
            let turn = if turned {
                angle + std::f64::consts::FRAC_PI_2
            } else {
                angle
            };
            let rot = Rigid::new(turn, DVec2::ZERO);
            let lo = outlines[i]
                .iter()
                .fold(DVec2::splat(f64::INFINITY), |l, &p| l.min(rot.rotate(p)));
            // Pack from the top of the page down (y counts down from the printable top edge).
            let target = page.origin() + DVec2::new(x, ph + sp - y - (rh + sp));
            placements[i] = Placement {
                page: first_page + b,
                motion: Rigid {
                    t: target - lo,
                    ..rot
                },
            };
            pages[first_page + b].islands.push(i);
        }
    }
    Ok((pages, placements))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(s: f64) -> Vec<DVec2> {
        vec![
            DVec2::ZERO,
            DVec2::new(s, 0.0),
            DVec2::new(s, s),
            DVec2::new(0.0, s),
        ]
    }

    #[test]
    fn packed_boxes_stay_inside_the_printable_area_and_apart() {
        let page = PageSpec::a4();
        let outlines: Vec<Vec<DVec2>> = (0..30)
            .map(|i| square(20.0 + (i % 7) as f64 * 9.0))
            .collect();
        let stock = vec![0; outlines.len()];
        let (pages, places) = layout(&outlines, &[], &stock, 1, &page).unwrap();
        assert!(pages.len() >= 2);
        let (pw, ph) = page.printable();
        let o = page.origin();
        let mut boxes: Vec<(usize, DVec2, DVec2)> = Vec::new();
        for (i, pl) in places.iter().enumerate() {
            let pts: Vec<DVec2> = outlines[i].iter().map(|&p| pl.motion.apply(p)).collect();
            let lo = pts
                .iter()
                .fold(DVec2::splat(f64::INFINITY), |l, &p| l.min(p));
            let hi = pts
                .iter()
                .fold(DVec2::splat(f64::NEG_INFINITY), |l, &p| l.max(p));
            assert!(lo.x >= o.x - 1e-9 && lo.y >= o.y - 1e-9);
            assert!(hi.x <= o.x + pw + 1e-9 && hi.y <= o.y + ph + 1e-9, "{hi:?}");
            boxes.push((pl.page, lo, hi));
        }
        for a in 0..boxes.len() {
            for b in a + 1..boxes.len() {
                let (pa, la, ha) = boxes[a];
                let (pb, lb, hb) = boxes[b];
                if pa != pb {
                    continue;
                }
                let apart = la.x >= hb.x + 3.0 - 1e-9
                    || lb.x >= ha.x + 3.0 - 1e-9
                    || la.y >= hb.y + 3.0 - 1e-9
                    || lb.y >= ha.y + 3.0 - 1e-9;
                assert!(apart, "{a} and {b}");
            }
        }
    }

    #[test]
    fn an_island_larger_than_the_page_is_refused() {
        let page = PageSpec::a4();
        assert!(layout(&[square(250.0)], &[], &[0], 1, &page).is_err());
    }
}
