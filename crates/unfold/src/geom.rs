//! Plane geometry for nets, in f64: rigid motions, convex hulls, oriented bounding boxes.

use glam::DVec2;

/// A proper rigid motion of the plane: rotate by (cos, sin), then translate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rigid {
    pub cos: f64,
    pub sin: f64,
    pub t: DVec2,
}

impl Rigid {
    pub const IDENTITY: Rigid = Rigid {
        cos: 1.0,
        sin: 0.0,
        t: DVec2::ZERO,
    };

    /// A rotation by `angle` radians about the origin, then a translation.
    pub fn new(angle: f64, t: DVec2) -> Rigid {
        Rigid {
            cos: angle.cos(),
            sin: angle.sin(),
            t,
        }
    }

    #[inline]
    pub fn rotate(&self, v: DVec2) -> DVec2 {
        DVec2::new(
            self.cos * v.x - self.sin * v.y,
            self.sin * v.x + self.cos * v.y,
        )
    }

    #[inline]
    pub fn apply(&self, p: DVec2) -> DVec2 {
        self.rotate(p) + self.t
    }

    /// The motion taking `from0` to `to0` and the direction `from1 - from0` to `to1 - to0`
    /// (the two segments have the same length when both are copies of one mesh edge).
    pub fn from_segments(from0: DVec2, from1: DVec2, to0: DVec2, to1: DVec2) -> Rigid {
        let a = (to1 - to0).to_angle() - (from1 - from0).to_angle();
        let r = Rigid::new(a, DVec2::ZERO);
        Rigid {
            t: to0 - r.rotate(from0),
            ..r
        }
    }

    /// `self` after `first`.
    pub fn after(&self, first: &Rigid) -> Rigid {
        Rigid {
            cos: self.cos * first.cos - self.sin * first.sin,
            sin: self.sin * first.cos + self.cos * first.sin,
            t: self.apply(first.t),
        }
    }

    /// The motion that undoes `self`.
    pub fn inverse(&self) -> Rigid {
        let r = Rigid {
            cos: self.cos,
            sin: -self.sin,
            t: DVec2::ZERO,
        };
        Rigid {
            t: -r.rotate(self.t),
            ..r
        }
    }

    pub fn angle(&self) -> f64 {
        self.sin.atan2(self.cos)
    }
}

/// Twice the signed area of (a, b, c): positive when counter-clockwise.
#[inline]
pub fn cross(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    (b - a).perp_dot(c - a)
}

/// The convex hull (Andrew's monotone chain), counter-clockwise, without collinear points.
pub fn convex_hull(points: &[DVec2]) -> Vec<DVec2> {
    let mut p: Vec<DVec2> = points.to_vec();
    p.sort_unstable_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let mut hull: Vec<DVec2> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &DVec2>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
}

/// An orientation of a point set and the size of its bounding box in it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Oriented {
    /// Rotate the points by this many radians to make the box axis-aligned.
    pub angle: f64,
    pub width: f64,
    pub height: f64,
}

/// Bounding boxes of a convex hull aligned with each of its edges (the minimum-area box is one of
/// them), plus the unrotated box.
pub fn hull_boxes(hull: &[DVec2]) -> Vec<Oriented> {
    let mut out = Vec::with_capacity(hull.len() + 1);
    let boxed = |angle: f64| {
        let r = Rigid::new(angle, DVec2::ZERO);
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for &p in hull {
            let q = r.rotate(p);
            lo = lo.min(q);
            hi = hi.max(q);
        }
        Oriented {
            angle,
            width: hi.x - lo.x,
            height: hi.y - lo.y,
        }
    };
    out.push(boxed(0.0));
    for i in 0..hull.len() {
        let e = hull[(i + 1) % hull.len()] - hull[i];
        if e.length_squared() > 0.0 {
            out.push(boxed(-e.to_angle()));
        }
    }
    out
}

/// The smallest bounding box of `points` that fits a `w` x `h` box (turned by a quarter or not),
/// among the boxes aligned with the hull's edges and with `extra_angles` (radians); None when none
/// fits. The returned box is the one to place; turn it by 90 degrees when `width > w`.
pub fn fitting_box(points: &[DVec2], extra_angles: &[f64], w: f64, h: f64) -> Option<Oriented> {
    let hull = convex_hull(points);
    let mut boxes = hull_boxes(&hull);
    for &a in extra_angles {
        let r = Rigid::new(a, DVec2::ZERO);
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for &p in &hull {
            let q = r.rotate(p);
            lo = lo.min(q);
            hi = hi.max(q);
        }
        boxes.push(Oriented {
            angle: a,
            width: hi.x - lo.x,
            height: hi.y - lo.y,
        });
    }
    boxes
        .into_iter()
        .filter(|o| (o.width <= w && o.height <= h) || (o.height <= w && o.width <= h))
        .min_by(|a, b| (a.width * a.height).total_cmp(&(b.width * b.height)))
}

/// Whether a hull fits a `w` x `h` box in one of the orientations of [`hull_boxes`], turned by
/// 90 degrees or not.
pub fn hull_fits(hull: &[DVec2], w: f64, h: f64) -> bool {
    if hull.is_empty() {
        return true;
    }
    let (lo, hi) = hull.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(l, u), &p| (l.min(p), u.max(p)),
    );
    let s = hi - lo;
    if (s.x <= w && s.y <= h) || (s.y <= w && s.x <= h) {
        return true;
    }
    hull_boxes(hull)
        .iter()
        .any(|o| (o.width <= w && o.height <= h) || (o.height <= w && o.width <= h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rigid_from_segments_maps_both_ends() {
        let (a, b) = (DVec2::new(1.0, 2.0), DVec2::new(4.0, 6.0));
        let (c, d) = (DVec2::new(-3.0, 0.5), DVec2::new(-3.0, 5.5));
        let r = Rigid::from_segments(a, b, c, d);
        assert!((r.apply(a) - c).length() < 1e-12);
        assert!((r.apply(b) - d).length() < 1e-12);
        let q = Rigid::new(0.3, DVec2::new(1.0, -1.0));
        let p = DVec2::new(2.0, 7.0);
        assert!((q.after(&r).apply(p) - q.apply(r.apply(p))).length() < 1e-12);
        assert!((q.inverse().apply(q.apply(p)) - p).length() < 1e-12);
    }

    #[test]
    fn hull_of_a_square_with_inner_points() {
        let pts: Vec<DVec2> = [
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 2.0),
            (0.0, 2.0),
            (1.0, 1.0),
            (1.0, 0.0),
        ]
        .iter()
        .map(|&(x, y)| DVec2::new(x, y))
        .collect();
        let h = convex_hull(&pts);
        assert_eq!(h.len(), 4);
        for i in 0..4 {
            assert!(cross(h[i], h[(i + 1) % 4], h[(i + 2) % 4]) > 0.0);
        }
    }

    #[test]
    fn a_rotated_long_box_fits_only_when_aligned() {
        let r = Rigid::new(0.7, DVec2::ZERO);
        let pts: Vec<DVec2> = [(0.0, 0.0), (10.0, 0.0), (10.0, 1.0), (0.0, 1.0)]
            .iter()
            .map(|&(x, y)| r.apply(DVec2::new(x, y)))
            .collect();
        let h = convex_hull(&pts);
        assert!(hull_fits(&h, 10.001, 1.001));
        assert!(hull_fits(&h, 1.001, 10.001));
        assert!(!hull_fits(&h, 9.9, 0.99));
        assert!(!hull_fits(&h, 9.9, 1.001));
    }
}
