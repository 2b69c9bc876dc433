//! Labels: edge numbers on both sides of every cut edge, and a short id per island, sized to fit.
//!
//! A number sits along its edge, its baseline parallel to the edge and a small gap from it,
//! inside the face (or on the tab when that side has one), reading with its top away from the
//! edge. Its size is the largest up to the requested one whose text box (digit width 0.62 em,
//! cap height 0.72 em, the proportions of common sans-serif faces) fits the convex face or tab
//! and keeps clear of the labels already on the page ([`LabelSpace`]): it slides along its side
//! and shrinks, down to the minimum size, to find room ([`place_along_side`]); on a face too small
//! even at the minimum it may reach out of its face, still along its side, to where no other label
//! is. Numbers that read as another number upside down (6, 9, 66, 89, ...) get a trailing dot.
//! Island ids are letters (A..Z, AA..), centred in the island's face with the largest incircle.

use crate::overlap::Grid;
use glam::DVec2;

/// Digit advance and cap height as fractions of the font size.
pub const DIGIT_WIDTH: f64 = 0.62;
pub const CAP_HEIGHT: f64 = 0.72;

/// The text of edge number `n` (see the module docs).
pub fn edge_number_text(n: usize) -> String {
    let s = n.to_string();
    let turned: Option<String> = s
        .chars()
        .rev()
        .map(|c| match c {
            '0' | '1' | '8' => Some(c),
            '6' => Some('9'),
            '9' => Some('6'),
            _ => None,
        })
        .collect();
    match turned {
        Some(t) if t != s && !t.starts_with('0') => format!("{s}."),
        _ => s,
    }
}

/// The short id of island `k` (0-based): A..Z, AA..AZ, BA..
pub fn island_id(mut k: usize) -> String {
    let mut out = Vec::new();
    loop {
        out.push(b'A' + (k % 26) as u8);
        if k < 26 {
            break;
        }
        k = k / 26 - 1;
    }
    out.reverse();
    String::from_utf8(out).unwrap()
}

/// A placed label in a plane frame: baseline middle, reading direction (unit), size.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placed {
    pub at: DVec2,
    pub dir: DVec2,
    pub size: f64,
}

/// The x-range of convex polygon `poly` (local coordinates) at height `y`.
fn slice(poly: &[DVec2], y: f64) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for i in 0..poly.len() {
        let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
        if (p.y - y) * (q.y - y) > 0.0 {
            continue;
        }
        if p.y == q.y {
            lo = lo.min(p.x.min(q.x));
            hi = hi.max(p.x.max(q.x));
        } else {
            let x = p.x + (q.x - p.x) * (y - p.y) / (q.y - p.y);
            lo = lo.min(x);
            hi = hi.max(x);
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// How far from its side a number of size `s` mm reaches into the polygon it sits in, mm (the
/// gap of [`along_side`] plus the cap height).
pub fn band(s: f64) -> f64 {
    0.25 + 0.12 * s + CAP_HEIGHT * s
}

/// A number to place along a side of a face or tab.
#[derive(Clone, Copy, Debug)]
pub struct SideLabel<'a> {
    /// The convex face or tab it sits in, to the left of the side (at most 8 corners).
    pub poly: &'a [DVec2],
    /// The side: from `o` along the unit direction `u`, `length` mm long.
    pub o: DVec2,
    pub u: DVec2,
    pub length: f64,
    /// Characters in the text.
    pub chars: usize,
    /// Largest and smallest size, mm.
    pub max: f64,
    pub min: f64,
}

/// Places a number along its side inside its polygon, as large as fits up to `max` (at least
/// `min`): the first candidate of [`place_along_side`], with nothing else on the paper to avoid.
pub fn along_side(label: &SideLabel) -> Placed {
    place_along_side(label, |_| true, |_, _| 0)
}

/// Tries the places a number can take along its side, best first, and returns the first that
/// `accept` takes (for example: whose box collides with no label placed before it).
///
/// Candidates: for each size from `max` down to `min` (steps of 10%) whose text box fits inside
/// `poly`, the position nearest the middle of the side, then the other positions the box can
/// slide to along the side, nearest the middle first. Then, at `min`, positions along the side
/// where the box reaches out of `poly` (a face too small for any number): the middle, then
/// towards either end, then the same up to three cap heights further from the side: the first
/// of those for which `crowding` (how many labels it would overlap or come near; it may stop
/// counting at the bound it is given, the least so far) is 0, else the one for which it is least.
pub fn place_along_side(
    label: &SideLabel,
    mut accept: impl FnMut(&Placed) -> bool,
    mut crowding: impl FnMut(&Placed, usize) -> usize,
) -> Placed {
    let SideLabel {
        poly,
        o,
        u,
        length,
        chars,
        max,
        min,
    } = *label;
    let v = u.perp();
    let mut local = [DVec2::ZERO; 8];
    let n = poly.len().min(8);
    for (l, &p) in local.iter_mut().zip(&poly[..n]) {
        *l = DVec2::new((p - o).dot(u), (p - o).dot(v));
    }
    let local = &local[..n];
    let gap = |s: f64| 0.25 + 0.12 * s;
    let mid = 0.5 * length;
    let at = |x: f64, s: f64| Placed {
        at: o + x * u + gap(s) * v,
        dir: u,
        size: s,
    };
    let mut s = max;
    while s >= min {
        let (w, y0) = (DIGIT_WIDTH * s * chars as f64, gap(s));
        let y1 = y0 + CAP_HEIGHT * s;
        if let (Some(a), Some(b)) = (slice(local, y0), slice(local, y1)) {
            let (lo, hi) = (a.0.max(b.0), a.1.min(b.1));
            if hi - lo >= w {
                let (first, last) = (lo + 0.5 * w, hi - 0.5 * w);
                let centre = mid.clamp(first, last);
                let p = at(centre, s);
                if accept(&p) {
                    return p;
                }
                // Slide along the side in steps of a third of the box (or a twelfth of the room,
                // on long sides), nearest the middle first.
                let step = (w / 3.0).max((last - first) / 12.0).max(1e-3);
                let mut k = 1;
                loop {
                    let (l, r) = (centre - k as f64 * step, centre + k as f64 * step);
                    if l < first && r > last {
                        break;
                    }
                    for x in [l, r] {
                        if (first..=last).contains(&x) {
                            let p = at(x, s);
                            if accept(&p) {
                                return p;
                            }
                        }
                    }
                    k += 1;
                }
            }
        }
        s *= 0.9;
    }
    // Too small a face: along the side, then a little deeper in (still parallel to the side,
    // so it reads as this side's number).
    let crowded = || {
        [0.0, 0.5, 1.0, 1.5, 2.0, 3.0]
            .into_iter()
            .flat_map(move |deeper| {
                [0.5, 0.4, 0.6, 0.3, 0.7, 0.2, 0.8, 0.1, 0.9, 0.0, 1.0]
                    .into_iter()
                    .map(move |t| {
                        let mut p = at(t * length, min);
                        p.at += deeper * CAP_HEIGHT * min * v;
                        p
                    })
            })
    };
    // The first that comes near no label, else the one near the fewest (the first of those).
    let mut best = (usize::MAX, at(mid, min));
    for p in crowded() {
        let n = crowding(&p, best.0);
        if n == 0 {
            return p;
        }
        if n < best.0 {
            best = (n, p);
        }
    }
    best.1
}

/// The corners of a placed number's text box (`chars` characters): along the side from the
/// baseline, up to the cap height on the side's inner side.
pub fn number_box(p: &Placed, chars: usize) -> [DVec2; 4] {
    let w = DIGIT_WIDTH * p.size * chars as f64;
    let up = p.dir.perp() * (CAP_HEIGHT * p.size);
    let a = p.at - 0.5 * w * p.dir;
    let b = p.at + 0.5 * w * p.dir;
    [a, b, b + up, a + up]
}

/// Labels already on the paper of one island, to keep new ones clear of them: text boxes
/// (convex quadrilaterals) and discs (island ids, which fit a disc whatever their turn), in a
/// uniform grid of 4 mm cells.
pub struct LabelSpace {
    /// Each box and its bounds.
    boxes: Vec<(Rect, DVec2, DVec2)>,
    discs: Vec<(DVec2, f64)>,
    grid: Grid,
}

impl Default for LabelSpace {
    fn default() -> Self {
        LabelSpace {
            boxes: Vec::new(),
            discs: Vec::new(),
            grid: Grid::new(CELL_MM),
        }
    }
}

const CELL_MM: f64 = 4.0;
/// Clearance between two labels, mm.
const CLEAR_MM: f64 = 0.15;

fn bounds(q: &[DVec2]) -> (DVec2, DVec2) {
    q.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    )
}

/// A rectangle as centre, unit side direction and half extents (along `u` and its normal).
#[derive(Clone, Copy, Debug)]
struct Rect {
    c: DVec2,
    u: DVec2,
    hu: f64,
    hv: f64,
}

impl Rect {
    /// From corners `[a, b, b + up, a + up]` with `up` normal to `b - a` (a text box).
    fn of(q: &[DVec2; 4]) -> Rect {
        let e = q[1] - q[0];
        let len = e.length();
        Rect {
            c: 0.25 * (q[0] + q[1] + q[2] + q[3]),
            u: if len > 0.0 { e / len } else { DVec2::X },
            hu: 0.5 * len,
            hv: 0.5 * (q[3] - q[0]).length(),
        }
    }

    /// Half its extent along unit `axis`.
    fn reach(&self, axis: DVec2) -> f64 {
        self.hu * self.u.dot(axis).abs() + self.hv * self.u.perp().dot(axis).abs()
    }
}

/// Whether rectangles `p` and `q` come closer than `clear` (separating axes: their side
/// directions are all the axes two rectangles need).
#[cfg(test)]
fn rects_meet(p: &Rect, q: &Rect, clear: f64) -> bool {
    rects_meet_and_overlap(p, q, clear).0
}

/// `(rects_meet(p, q, clear), rects_meet(p, q, 0.0))` from one set of projections.
fn rects_meet_and_overlap(p: &Rect, q: &Rect, clear: f64) -> (bool, bool) {
    let d = q.c - p.c;
    let mut over = true;
    for axis in [p.u, p.u.perp(), q.u, q.u.perp()] {
        let lhs = d.dot(axis).abs();
        let reach = p.reach(axis) + q.reach(axis);
        if lhs >= reach + clear {
            return (false, false);
        }
        over &= lhs < reach;
    }
    (true, over)
}

/// Whether the disc (`c`, `r`) comes within `clear` of rectangle `q`.
fn disc_meets_rect(c: DVec2, r: f64, q: &Rect, clear: f64) -> bool {
    disc_meets_and_overlaps_rect(c, r, q, clear).0
}

/// `(disc_meets_rect(c, r, q, clear), disc_meets_rect(c, r, q, 0.0))` from one distance.
fn disc_meets_and_overlaps_rect(c: DVec2, r: f64, q: &Rect, clear: f64) -> (bool, bool) {
    let d = c - q.c;
    let x = (d.dot(q.u).abs() - q.hu).max(0.0);
    let y = (d.dot(q.u.perp()).abs() - q.hv).max(0.0);
    let dd = x * x + y * y;
    (dd < (r + clear) * (r + clear), dd < r * r)
}

/// Whether bounds `alo`..`ahi` lie farther than `clear` from `lo`..`hi` along x or y.
fn bounds_apart(alo: DVec2, ahi: DVec2, lo: DVec2, hi: DVec2, clear: f64) -> bool {
    alo.x > hi.x + clear || alo.y > hi.y + clear || ahi.x + clear < lo.x || ahi.y + clear < lo.y
}

impl LabelSpace {
    /// Calls `f` with each label that may come within the clearance of `lo`..`hi`, until it
    /// returns true; returns whether it did.
    fn any_near(&self, lo: DVec2, hi: DVec2, f: impl FnMut(u32) -> bool) -> bool {
        self.grid.any(lo - CLEAR_MM, hi + CLEAR_MM, f)
    }

    /// Whether label `id` comes within the clearance of box `q` (bounds `lo`..`hi`), and
    /// whether it overlaps it (the second only when the first).
    fn meets_box(&self, id: u32, q: &Rect, lo: DVec2, hi: DVec2) -> (bool, bool) {
        let id = id as usize;
        let (alo, ahi, (near, over)) = if id < DISC {
            let (b, blo, bhi) = &self.boxes[id];
            if bounds_apart(*blo, *bhi, lo, hi, CLEAR_MM) {
                return (false, false);
            }
            (*blo, *bhi, rects_meet_and_overlap(q, b, CLEAR_MM))
        } else {
            let (c, r) = self.discs[id - DISC];
            if bounds_apart(c - r, c + r, lo, hi, CLEAR_MM) {
                return (false, false);
            }
            (
                c - r,
                c + r,
                disc_meets_and_overlaps_rect(c, r, q, CLEAR_MM),
            )
        };
        (near, near && over && !bounds_apart(alo, ahi, lo, hi, 0.0))
    }

    /// Whether a text box `q` would keep clear of every label here.
    pub fn box_is_free(&self, q: &[DVec2; 4]) -> bool {
        let (lo, hi) = bounds(q);
        let q = &Rect::of(q);
        !self.any_near(lo, hi, |id| self.meets_box(id, q, lo, hi).0)
    }

    /// How crowded a text box `q` would be: the labels here it would overlap, times 2^16, plus
    /// those it would come nearer than the clearance to. 0 when it keeps clear of all; counting
    /// may stop anywhere at or past `bound` (the labels are visited in no particular order).
    pub fn box_crowding(&self, q: &[DVec2; 4], bound: usize) -> usize {
        let (lo, hi) = bounds(q);
        let q = &Rect::of(q);
        let mut sum = 0;
        self.any_near(lo, hi, |id| {
            let (near, over) = self.meets_box(id, q, lo, hi);
            if near {
                sum += if over { 1 << 16 } else { 1 };
            }
            sum >= bound
        });
        sum
    }

    /// Whether a disc would keep clear of every label here.
    pub fn disc_is_free(&self, c: DVec2, r: f64) -> bool {
        !self.any_near(c - r, c + r, |id| {
            let id = id as usize;
            if id < DISC {
                disc_meets_rect(c, r, &self.boxes[id].0, CLEAR_MM)
            } else {
                let (d, s) = self.discs[id - DISC];
                d.distance(c) < r + s + CLEAR_MM
            }
        })
    }

    pub fn add_box(&mut self, q: [DVec2; 4]) {
        let (lo, hi) = bounds(&q);
        let id = self.boxes.len() as u32;
        self.boxes.push((Rect::of(&q), lo, hi));
        self.grid.insert(lo, hi, id);
    }

    pub fn add_disc(&mut self, c: DVec2, r: f64) {
        let id = (DISC + self.discs.len()) as u32;
        self.discs.push((c, r));
        self.grid.insert(c - r, c + r, id);
    }
}

/// Ids at and above this are discs.
const DISC: usize = 1 << 30;

/// The radius of the disc a horizontal label of `chars` characters at `size` mm fits in.
pub fn disc_radius(size: f64, chars: usize) -> f64 {
    0.5 * size * ((DIGIT_WIDTH * chars as f64).powi(2) + CAP_HEIGHT * CAP_HEIGHT).sqrt()
}

/// Incentre and inradius of a triangle.
pub fn incircle(t: &[DVec2; 3]) -> (DVec2, f64) {
    let a = (t[1] - t[2]).length();
    let b = (t[2] - t[0]).length();
    let c = (t[0] - t[1]).length();
    let p = a + b + c;
    if p == 0.0 {
        return (t[0], 0.0);
    }
    let centre = (a * t[0] + b * t[1] + c * t[2]) / p;
    let area = 0.5 * (t[1] - t[0]).perp_dot(t[2] - t[0]).abs();
    (centre, 2.0 * area / p)
}

/// The size of a horizontal label of `chars` characters whose box fits a circle of radius `r`.
pub fn size_in_circle(r: f64, chars: usize) -> f64 {
    let w = DIGIT_WIDTH * chars as f64;
    1.7 * r / (w * w + CAP_HEIGHT * CAP_HEIGHT).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn upside_down_numbers_get_a_dot() {
        assert_eq!(edge_number_text(6), "6.");
        assert_eq!(edge_number_text(9), "9.");
        assert_eq!(edge_number_text(69), "69");
        assert_eq!(edge_number_text(68), "68.");
        assert_eq!(edge_number_text(8), "8");
        assert_eq!(edge_number_text(10), "10");
        assert_eq!(edge_number_text(12), "12");
    }

    #[test]
    fn island_ids_are_bijective_base_26() {
        assert_eq!(island_id(0), "A");
        assert_eq!(island_id(25), "Z");
        assert_eq!(island_id(26), "AA");
        assert_eq!(island_id(27), "AB");
        assert_eq!(island_id(26 * 27), "AAA");
    }

    #[test]
    fn rectangles_meet_by_their_gap_whatever_their_turn() {
        let boxed = |c: DVec2, deg: f64, w: f64, h: f64| {
            let u = DVec2::from_angle(deg.to_radians());
            let a = c - 0.5 * w * u - 0.5 * h * u.perp();
            let b = a + w * u;
            [a, b, b + h * u.perp(), a + h * u.perp()]
        };
        let p = Rect::of(&boxed(DVec2::ZERO, 0.0, 2.0, 1.0));
        // 0.1 mm apart side by side.
        let q = Rect::of(&boxed(DVec2::new(2.1, 0.0), 0.0, 2.0, 1.0));
        assert!(rects_meet(&p, &q, 0.15) && !rects_meet(&p, &q, 0.05));
        // A diamond whose corner reaches 0.05 into p's right side (p ends at x = 1), then one
        // 0.2 short of it.
        let r = 0.5f64.sqrt();
        let d = Rect::of(&boxed(DVec2::new(0.95 + r, 0.0), 45.0, 1.0, 1.0));
        assert!(rects_meet(&p, &d, 0.0));
        let d = Rect::of(&boxed(DVec2::new(1.05 + r, 0.0), 45.0, 1.0, 1.0));
        assert!(!rects_meet(&p, &d, 0.0));
        let d = Rect::of(&boxed(DVec2::new(1.2 + r, 0.0), 45.0, 1.0, 1.0));
        assert!(!rects_meet(&p, &d, 0.1) && rects_meet(&p, &d, 0.25));
        // Discs: inside, off a side, off a corner.
        assert!(disc_meets_rect(DVec2::ZERO, 0.1, &p, 0.0));
        assert!(!disc_meets_rect(DVec2::new(0.0, 0.9), 0.3, &p, 0.0));
        assert!(disc_meets_rect(DVec2::new(0.0, 0.9), 0.3, &p, 0.15));
        let corner = DVec2::new(1.0, 0.5) + DVec2::splat(0.3 / 2f64.sqrt());
        assert!(!disc_meets_rect(corner, 0.29, &p, 0.0) && disc_meets_rect(corner, 0.31, &p, 0.0));
    }

    #[test]
    fn a_number_slides_off_a_label_already_there() {
        let t = [DVec2::ZERO, DVec2::new(30.0, 0.0), DVec2::new(15.0, 20.0)];
        let mut space = LabelSpace::default();
        let side = SideLabel {
            poly: &t,
            o: t[0],
            u: DVec2::X,
            length: 30.0,
            chars: 2,
            max: 3.0,
            min: 1.2,
        };
        let first = along_side(&side);
        space.add_box(number_box(&first, 2));
        let second = place_along_side(&side, |p| space.box_is_free(&number_box(p, 2)), |_, _| 0);
        assert!(second.at.distance(first.at) > DIGIT_WIDTH * 2.0 * 1.2);
        assert!(space.box_is_free(&number_box(&second, 2)));
        assert!(!space.box_is_free(&number_box(&first, 2)));
    }

    #[test]
    fn a_number_fits_inside_its_face() {
        let t = [DVec2::ZERO, DVec2::new(20.0, 0.0), DVec2::new(10.0, 15.0)];
        let p = along_side(&SideLabel {
            poly: &t,
            o: t[0],
            u: DVec2::X,
            length: 20.0,
            chars: 2,
            max: 3.0,
            min: 1.0,
        });
        assert_eq!(p.size, 3.0);
        let small = [DVec2::ZERO, DVec2::new(4.0, 0.0), DVec2::new(2.0, 2.0)];
        let q = along_side(&SideLabel {
            poly: &small,
            o: small[0],
            u: DVec2::X,
            length: 4.0,
            chars: 3,
            max: 3.0,
            min: 0.5,
        });
        assert!(q.size < 3.0 && q.size >= 0.5);
        let w = DIGIT_WIDTH * q.size * 3.0;
        assert!(q.at.x - w / 2.0 >= 0.0 && q.at.x + w / 2.0 <= 4.0);
    }
}
