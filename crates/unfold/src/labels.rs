//! Labels: edge numbers on both sides of every cut edge, and a short id per island, sized to fit.
//!
//! A number sits along its edge, its baseline parallel to the edge and a small gap from it,
//! inside the face (or on the tab when that side has one), reading with its top away from the
//! edge. Its size is the largest up to the requested one whose text box (digit width 0.62 em,
//! cap height 0.72 em, the proportions of common sans-serif faces) fits the convex face or tab;
//! below the minimum size the minimum is used anyway, centred on the edge. Numbers that read as
//! another number upside down (6, 9, 66, 89, ...) get a trailing dot. Island ids are letters
//! (A..Z, AA..), centred in the island's face with the largest incircle.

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

/// Places `chars` characters along the side from `o` in direction `u` (unit), inside convex
/// `poly` (which lies to the left of the side), at most `max` and at least `min` mm.
pub fn along_side(
    poly: &[DVec2],
    o: DVec2,
    u: DVec2,
    length: f64,
    chars: usize,
    max: f64,
    min: f64,
) -> Placed {
    let v = u.perp();
    let local: Vec<DVec2> = poly
        .iter()
        .map(|&p| DVec2::new((p - o).dot(u), (p - o).dot(v)))
        .collect();
    let gap = |s: f64| 0.25 + 0.12 * s;
    let mut s = max;
    while s >= min {
        let (w, y0) = (DIGIT_WIDTH * s * chars as f64, gap(s));
        let y1 = y0 + CAP_HEIGHT * s;
        if let (Some(a), Some(b)) = (slice(&local, y0), slice(&local, y1)) {
            let (lo, hi) = (a.0.max(b.0), a.1.min(b.1));
            if hi - lo >= w {
                let cx = (0.5 * length).clamp(lo + 0.5 * w, hi - 0.5 * w);
                return Placed {
                    at: o + cx * u + y0 * v,
                    dir: u,
                    size: s,
                };
            }
        }
        s *= 0.9;
    }
    Placed {
        at: o + 0.5 * length * u + gap(min) * v,
        dir: u,
        size: min,
    }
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
    fn a_number_fits_inside_its_face() {
        let t = [DVec2::ZERO, DVec2::new(20.0, 0.0), DVec2::new(10.0, 15.0)];
        let p = along_side(&t, t[0], DVec2::X, 20.0, 2, 3.0, 1.0);
        assert_eq!(p.size, 3.0);
        let small = [DVec2::ZERO, DVec2::new(4.0, 0.0), DVec2::new(2.0, 2.0)];
        let q = along_side(&small, small[0], DVec2::X, 4.0, 3, 3.0, 0.5);
        assert!(q.size < 3.0 && q.size >= 0.5);
        let w = DIGIT_WIDTH * q.size * 3.0;
        assert!(q.at.x - w / 2.0 >= 0.0 && q.at.x + w / 2.0 <= 4.0);
    }
}
