//! Rigid flattening: each face is laid in the plane congruent to its 3D triangle, and islands are
//! put together by rigid motions only, so no face is ever stretched.
//!
//! A face `(a, b, c)` is placed with `a` at the origin, `b` on the positive x axis at `|ab|`, and
//! `c` from the law of cosines on the side that keeps the triangle counter-clockwise (the outside
//! of the surface faces the reader). Two islands are joined along a glued edge by the rigid motion
//! that lays one copy of the edge on the other, reversed (the faces on either side run along the
//! edge in opposite directions). Everything is f64; a triangle's edge lengths differ from its 3D
//! face's by rounding only.

use crate::geom::Rigid;
use glam::{DVec2, DVec3};

/// A face's canonical plane placement (see the module docs).
pub fn place_face(a: DVec3, b: DVec3, c: DVec3) -> [DVec2; 3] {
    let ab = (b - a).length();
    let ac = (c - a).length();
    let bc = (c - b).length();
    if ab == 0.0 {
        return [DVec2::ZERO, DVec2::ZERO, DVec2::new(ac, 0.0)];
    }
    let x = (ab * ab + ac * ac - bc * bc) / (2.0 * ab);
    let y = (ac * ac - x * x).max(0.0).sqrt();
    [DVec2::ZERO, DVec2::new(ab, 0.0), DVec2::new(x, y)]
}

/// The motion that lays side `(q0, q1)` of one island onto side `(p0, p1)` of another, reversed:
/// `q1` onto `p0` and `q0` onto `p1` (the two sides are one mesh edge seen from its two faces).
pub fn join_motion(p0: DVec2, p1: DVec2, q0: DVec2, q1: DVec2) -> Rigid {
    Rigid::from_segments(q1, q0, p0, p1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn placement_is_congruent_and_counter_clockwise() {
        let (a, b, c) = (
            DVec3::new(1.0, 2.0, 3.0),
            DVec3::new(4.0, -1.0, 2.0),
            DVec3::new(0.5, 0.5, 7.0),
        );
        let t = place_face(a, b, c);
        assert!(((t[1] - t[0]).length() - (b - a).length()).abs() < 1e-12);
        assert!(((t[2] - t[1]).length() - (c - b).length()).abs() < 1e-12);
        assert!(((t[0] - t[2]).length() - (a - c).length()).abs() < 1e-12);
        assert!((t[1] - t[0]).perp_dot(t[2] - t[0]) > 0.0);
    }
}
