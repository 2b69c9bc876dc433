//! Signed distance functions: the primitives and operators every family is built from.
//!
//! A [`Node`] is a tree of primitives (leaves, each tagged with the part it belongs to) and
//! operators (union, smooth union, subtraction, intersection, rigid transforms, rounding,
//! mirroring, limited repetition). [`Node::eval`] returns the signed distance in millimetres
//! (negative inside) and the part of the leaf that decides the surface there, which is how every
//! vertex of the meshed surface gets its part label.
//!
//! Every primitive is an exact distance or a bound (never larger than the true distance by more
//! than a few per cent), and the operators keep that property, so the mesher can skip blocks of
//! the grid whose centre is far from the surface (see `mesher`). The formulas are the standard ones
//! for these primitives (sphere, capsule, round cone, rounded box, capped cylinder, torus,
//! lathes and extrusions of 2-D polygons, polynomial smooth minimum).

use glam::{Quat, Vec2, Vec3};

/// The part a leaf belongs to: an index into the blueprint's part list.
pub type PartId = u16;

/// A 2-D profile (x = distance from the axis or first extrusion axis, y = second axis), in mm.
#[derive(Clone, Debug, PartialEq)]
pub enum Profile {
    /// A closed polygon (any winding, no self-intersections).
    Polygon(Vec<Vec2>),
    /// A rectangle centred on the origin with half sizes `half` and corners rounded by `radius`.
    RoundedRect { half: Vec2, radius: f32 },
    /// An open polyline thickened by `half_thickness` on each side (a wall with rounded ends).
    Stroke {
        points: Vec<Vec2>,
        half_thickness: f32,
    },
}

impl Profile {
    /// Signed distance to the profile in its plane.
    pub fn distance(&self, p: Vec2) -> f32 {
        match self {
            Profile::Polygon(v) => polygon_distance(v, p),
            Profile::RoundedRect { half, radius } => {
                let q = p.abs() - (*half - Vec2::splat(*radius));
                q.max(Vec2::ZERO).length() + q.max_element().min(0.0) - radius
            }
            Profile::Stroke {
                points,
                half_thickness,
            } => polyline_distance(points, p) - half_thickness,
        }
    }

    fn extent(&self) -> (Vec2, Vec2) {
        let (pts, pad) = match self {
            Profile::RoundedRect { half, .. } => return (-*half, *half),
            Profile::Polygon(v) => (v, 0.0),
            Profile::Stroke {
                points,
                half_thickness,
            } => (points, *half_thickness),
        };
        let mut lo = Vec2::splat(f32::MAX);
        let mut hi = Vec2::splat(f32::MIN);
        for &q in pts {
            lo = lo.min(q);
            hi = hi.max(q);
        }
        (lo - pad, hi + pad)
    }
}

/// A leaf shape, in its own coordinates (place it with [`Node::transform`]).
#[derive(Clone, Debug, PartialEq)]
pub enum Prim {
    Sphere {
        center: Vec3,
        radius: f32,
    },
    /// Axis-aligned ellipsoid (a close bound, not exact).
    Ellipsoid {
        center: Vec3,
        radii: Vec3,
    },
    /// A segment swept by a sphere whose radius goes linearly from `ra` at `a` to `rb` at `b`.
    RoundCone {
        a: Vec3,
        b: Vec3,
        ra: f32,
        rb: f32,
    },
    /// A chain of round cones through `points` with per-point radii (a tube along a curve).
    Tube {
        points: Vec<Vec3>,
        radii: Vec<f32>,
    },
    /// An axis-aligned box centred at `center` with half sizes `half` and edges rounded by `round`
    /// (the rounding lies inside the half sizes).
    RoundBox {
        center: Vec3,
        half: Vec3,
        round: f32,
    },
    /// A solid cylinder between `a` and `b`, edges rounded by `round` (inside the radius).
    Cylinder {
        a: Vec3,
        b: Vec3,
        radius: f32,
        round: f32,
    },
    /// A torus around the z axis through `center`: ring radius `major`, tube radius `minor`.
    Torus {
        center: Vec3,
        major: f32,
        minor: f32,
    },
    /// A profile in the (distance from the z axis, z) half plane, revolved around the z axis.
    Lathe(Profile),
    /// A profile in the xy plane, extruded over z in [-half_height, half_height], edges rounded
    /// by `round`.
    Extrusion {
        profile: Profile,
        half_height: f32,
        round: f32,
    },
    /// The half space `dot(normal, p) <= offset` (`normal` unit length).
    HalfSpace {
        normal: Vec3,
        offset: f32,
    },
}

/// An SDF tree.
#[derive(Clone, Debug, PartialEq)]
pub enum Node {
    Leaf {
        prim: Prim,
        part: PartId,
    },
    /// Minimum of the children (the part of the nearest child).
    Union(Vec<Node>),
    /// Polynomial smooth minimum with blend radius `k` mm (the part of the nearest child).
    SmoothUnion {
        k: f32,
        children: Vec<Node>,
    },
    /// `base` minus `cut`; where the cut decides the surface, the surface takes the cut's part.
    Subtract {
        base: Box<Node>,
        cut: Box<Node>,
        /// Smooth blend radius of the cut edge, mm (0 = sharp).
        k: f32,
    },
    /// Both children; the surface takes the part of the child that decides it.
    Intersect(Box<Node>, Box<Node>),
    /// The child rotated by `rotation` and then moved by `translation`.
    Transform {
        rotation: Quat,
        translation: Vec3,
        child: Box<Node>,
    },
    /// The child grown by `radius` mm (rounds its edges).
    Round {
        radius: f32,
        child: Box<Node>,
    },
    /// A wall of `thickness` mm centred on the child's surface (`|d| - thickness / 2`).
    Shell {
        thickness: f32,
        child: Box<Node>,
    },
    /// The child mirrored across the plane x = 0 (its x >= 0 half copied to x < 0).
    MirrorX(Box<Node>),
    /// The child with a bounding sphere (added by [`Node::prepare`]): unions and cuts skip a child
    /// whose sphere is farther than the distance found so far.
    Bounded {
        center: Vec3,
        radius: f32,
        child: Box<Node>,
    },
    /// The child repeated on an `nx` x `ny` grid in the xy plane with pitch `pitch`, centred on the
    /// origin (the child must fit within one cell around the origin).
    Repeat {
        pitch: Vec2,
        nx: u32,
        ny: u32,
        child: Box<Node>,
    },
}

/// Axis-aligned bounds of a node, mm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub min: Vec3,
    pub max: Vec3,
}

impl Bounds {
    fn empty() -> Bounds {
        Bounds {
            min: Vec3::splat(f32::MAX),
            max: Vec3::splat(f32::MIN),
        }
    }
    fn point(p: Vec3, r: f32) -> Bounds {
        Bounds {
            min: p - r,
            max: p + r,
        }
    }
    fn union(self, o: Bounds) -> Bounds {
        Bounds {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }
    fn grow(self, r: f32) -> Bounds {
        Bounds {
            min: self.min - r,
            max: self.max + r,
        }
    }
    fn corners(&self) -> [Vec3; 8] {
        let (a, b) = (self.min, self.max);
        [
            Vec3::new(a.x, a.y, a.z),
            Vec3::new(b.x, a.y, a.z),
            Vec3::new(a.x, b.y, a.z),
            Vec3::new(b.x, b.y, a.z),
            Vec3::new(a.x, a.y, b.z),
            Vec3::new(b.x, a.y, b.z),
            Vec3::new(a.x, b.y, b.z),
            Vec3::new(b.x, b.y, b.z),
        ]
    }
    pub fn size(&self) -> Vec3 {
        self.max - self.min
    }
    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }
}

impl Prim {
    /// Signed distance, mm.
    pub fn distance(&self, p: Vec3) -> f32 {
        match self {
            Prim::Sphere { center, radius } => (p - *center).length() - radius,
            Prim::Ellipsoid { center, radii } => {
                let q = p - *center;
                let k0 = (q / *radii).length();
                let k1 = (q / (*radii * *radii)).length();
                if k1 < 1e-12 {
                    -radii.min_element()
                } else {
                    k0 * (k0 - 1.0) / k1
                }
            }
            Prim::RoundCone { a, b, ra, rb } => round_cone(p, *a, *b, *ra, *rb),
            Prim::Tube { points, radii } => {
                let mut d = f32::MAX;
                for i in 0..points.len().saturating_sub(1) {
                    // A segment's bounding sphere gives a cheap lower bound: skip segments that
                    // cannot be nearer than the best so far.
                    let (a, b) = (points[i], points[i + 1]);
                    let r = radii[i].max(radii[i + 1]);
                    let reach = 0.5 * (b - a).length() + r;
                    if (p - 0.5 * (a + b)).length() - reach >= d {
                        continue;
                    }
                    d = d.min(round_cone(p, a, b, radii[i], radii[i + 1]));
                }
                d
            }
            Prim::RoundBox {
                center,
                half,
                round,
            } => {
                let q = (p - *center).abs() - (*half - Vec3::splat(*round));
                q.max(Vec3::ZERO).length() + q.max_element().min(0.0) - round
            }
            Prim::Cylinder {
                a,
                b,
                radius,
                round,
            } => {
                let ba = *b - *a;
                let len = ba.length();
                let axis = ba / len;
                let pa = p - *a;
                let t = pa.dot(axis);
                let radial = (pa - axis * t).length();
                let d = Vec2::new(
                    radial - (radius - round),
                    (t - len * 0.5).abs() - (len * 0.5 - round),
                );
                d.max(Vec2::ZERO).length() + d.max_element().min(0.0) - round
            }
            Prim::Torus {
                center,
                major,
                minor,
            } => {
                let q = p - *center;
                Vec2::new(Vec2::new(q.x, q.y).length() - major, q.z).length() - minor
            }
            Prim::Lathe(profile) => {
                let q = Vec2::new(Vec2::new(p.x, p.y).length(), p.z);
                match profile {
                    // Edges on the axis are no surface once revolved: leave them out of the
                    // distance (they still count for inside/outside).
                    Profile::Polygon(v) => polygon_distance_off_axis(v, q),
                    other => other.distance(q),
                }
            }
            Prim::Extrusion {
                profile,
                half_height,
                round,
            } => {
                let d2 = profile.distance(Vec2::new(p.x, p.y)) + round;
                let w = Vec2::new(d2, p.z.abs() - (half_height - round));
                w.max_element().min(0.0) + w.max(Vec2::ZERO).length() - round
            }
            Prim::HalfSpace { normal, offset } => normal.dot(p) - offset,
        }
    }

    fn bounds(&self) -> Bounds {
        match self {
            Prim::Sphere { center, radius } => Bounds::point(*center, *radius),
            Prim::Ellipsoid { center, radii } => Bounds {
                min: *center - *radii,
                max: *center + *radii,
            },
            Prim::RoundCone { a, b, ra, rb } => {
                Bounds::point(*a, *ra).union(Bounds::point(*b, *rb))
            }
            Prim::Tube { points, radii } => points
                .iter()
                .zip(radii)
                .fold(Bounds::empty(), |acc, (p, r)| {
                    acc.union(Bounds::point(*p, *r))
                }),
            Prim::RoundBox { center, half, .. } => Bounds {
                min: *center - *half,
                max: *center + *half,
            },
            Prim::Cylinder { a, b, radius, .. } => {
                Bounds::point(*a, *radius).union(Bounds::point(*b, *radius))
            }
            Prim::Torus {
                center,
                major,
                minor,
            } => Bounds {
                min: *center - Vec3::new(major + minor, major + minor, *minor),
                max: *center + Vec3::new(major + minor, major + minor, *minor),
            },
            Prim::Lathe(profile) => {
                let (lo, hi) = profile.extent();
                let r = hi.x.max(-lo.x).max(0.0);
                Bounds {
                    min: Vec3::new(-r, -r, lo.y),
                    max: Vec3::new(r, r, hi.y),
                }
            }
            Prim::Extrusion {
                profile,
                half_height,
                ..
            } => {
                let (lo, hi) = profile.extent();
                Bounds {
                    min: Vec3::new(lo.x, lo.y, -half_height),
                    max: Vec3::new(hi.x, hi.y, *half_height),
                }
            }
            // Only ever used as a cutter or an intersection clip: its bounds do not limit anything.
            Prim::HalfSpace { .. } => Bounds {
                min: Vec3::splat(-1e6),
                max: Vec3::splat(1e6),
            },
        }
    }
}

/// Distance to a round cone (a capsule with different end radii). Exact.
fn round_cone(p: Vec3, a: Vec3, b: Vec3, r1: f32, r2: f32) -> f32 {
    let ba = b - a;
    let l2 = ba.dot(ba);
    if l2 < 1e-12 {
        return (p - a).length() - r1.max(r2);
    }
    let rr = r1 - r2;
    let a2 = l2 - rr * rr;
    if a2 <= 0.0 {
        // One sphere contains the other.
        return if r1 > r2 {
            (p - a).length() - r1
        } else {
            (p - b).length() - r2
        };
    }
    let il2 = 1.0 / l2;
    let pa = p - a;
    let y = pa.dot(ba);
    let z = y - l2;
    let x2v = pa * l2 - ba * y;
    let x2 = x2v.dot(x2v);
    let y2 = y * y * l2;
    let z2 = z * z * l2;
    let k = rr.signum() * rr * rr * x2;
    if z.signum() * a2 * z2 > k {
        return (x2 + z2).sqrt() * il2 - r2;
    }
    if y.signum() * a2 * y2 < k {
        return (x2 + y2).sqrt() * il2 - r1;
    }
    ((x2 * a2 * il2).sqrt() + y * rr) * il2 - r1
}

fn polyline_distance(points: &[Vec2], p: Vec2) -> f32 {
    let mut d2 = f32::MAX;
    if points.len() == 1 {
        return (p - points[0]).length();
    }
    for w in points.windows(2) {
        let e = w[1] - w[0];
        let q = p - w[0];
        let t = (q.dot(e) / e.dot(e).max(1e-12)).clamp(0.0, 1.0);
        d2 = d2.min((q - e * t).length_squared());
    }
    d2.sqrt()
}

/// [`polygon_distance`] ignoring edges that lie on the line x = 0 (the axis of a lathe).
fn polygon_distance_off_axis(v: &[Vec2], p: Vec2) -> f32 {
    let n = v.len();
    let mut d = f32::MAX;
    let mut s = 1.0f32;
    let mut j = n - 1;
    for i in 0..n {
        let e = v[j] - v[i];
        let w = p - v[i];
        if v[i].x.abs() > 1e-6 || v[j].x.abs() > 1e-6 {
            let b = w - e * (w.dot(e) / e.dot(e).max(1e-12)).clamp(0.0, 1.0);
            d = d.min(b.length_squared());
        }
        let c1 = p.y >= v[i].y;
        let c2 = p.y < v[j].y;
        let c3 = e.x * w.y > e.y * w.x;
        if (c1 && c2 && c3) || (!c1 && !c2 && !c3) {
            s = -s;
        }
        j = i;
    }
    s * d.sqrt()
}

fn polygon_distance(v: &[Vec2], p: Vec2) -> f32 {
    let n = v.len();
    let mut d = (p - v[0]).length_squared();
    let mut s = 1.0f32;
    let mut j = n - 1;
    for i in 0..n {
        let e = v[j] - v[i];
        let w = p - v[i];
        let b = w - e * (w.dot(e) / e.dot(e).max(1e-12)).clamp(0.0, 1.0);
        d = d.min(b.length_squared());
        let c1 = p.y >= v[i].y;
        let c2 = p.y < v[j].y;
        let c3 = e.x * w.y > e.y * w.x;
        if (c1 && c2 && c3) || (!c1 && !c2 && !c3) {
            s = -s;
        }
        j = i;
    }
    s * d.sqrt()
}

/// Polynomial smooth minimum (blend width `k`).
#[inline]
fn smin(a: f32, b: f32, k: f32) -> f32 {
    if k <= 0.0 {
        return a.min(b);
    }
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.min(b) - h * h * k * 0.25
}

impl Node {
    pub fn leaf(prim: Prim, part: PartId) -> Node {
        Node::Leaf { prim, part }
    }

    /// This node rotated by `rotation` (about the origin) and then moved by `translation`.
    pub fn transform(self, rotation: Quat, translation: Vec3) -> Node {
        Node::Transform {
            rotation,
            translation,
            child: Box::new(self),
        }
    }

    pub fn translate(self, t: Vec3) -> Node {
        self.transform(Quat::IDENTITY, t)
    }

    pub fn subtract(self, cut: Node, k: f32) -> Node {
        Node::Subtract {
            base: Box::new(self),
            cut: Box::new(cut),
            k,
        }
    }

    pub fn intersect(self, other: Node) -> Node {
        Node::Intersect(Box::new(self), Box::new(other))
    }

    pub fn round(self, radius: f32) -> Node {
        Node::Round {
            radius,
            child: Box::new(self),
        }
    }

    /// Signed distance (mm, negative inside) and the part deciding the surface at `p`.
    pub fn eval(&self, p: Vec3) -> (f32, PartId) {
        match self {
            Node::Leaf { prim, part } => (prim.distance(p), *part),
            Node::Union(children) => {
                let mut best = (f32::MAX, 0);
                for c in children {
                    if c.lower_bound(p) >= best.0 {
                        continue;
                    }
                    let r = c.eval(p);
                    if r.0 < best.0 {
                        best = r;
                    }
                }
                best
            }
            Node::SmoothUnion { k, children } => {
                let mut d = f32::MAX;
                let mut best = (f32::MAX, 0);
                for c in children {
                    // smin(d, x) == d when x >= d + k.
                    if d != f32::MAX && c.lower_bound(p) >= d + k {
                        continue;
                    }
                    let r = c.eval(p);
                    d = if d == f32::MAX { r.0 } else { smin(d, r.0, *k) };
                    if r.0 < best.0 {
                        best = r;
                    }
                }
                (d, best.1)
            }
            Node::Subtract { base, cut, k } => {
                let a = base.eval(p);
                // max(a, -b) == a when b >= -a + k.
                if cut.lower_bound(p) >= -a.0 + k {
                    return a;
                }
                let b = cut.eval(p);
                let d = -smin(-a.0, b.0, *k);
                (d, if -b.0 > a.0 { b.1 } else { a.1 })
            }
            Node::Intersect(a, b) => {
                let a = a.eval(p);
                let b = b.eval(p);
                if a.0 >= b.0 { a } else { b }
            }
            Node::Transform {
                rotation,
                translation,
                child,
            } => child.eval(rotation.inverse() * (p - *translation)),
            Node::Round { radius, child } => {
                let (d, part) = child.eval(p);
                (d - radius, part)
            }
            Node::MirrorX(child) => child.eval(Vec3::new(p.x.abs(), p.y, p.z)),
            Node::Bounded { child, .. } => child.eval(p),
            Node::Shell { thickness, child } => {
                let (d, part) = child.eval(p);
                (d.abs() - thickness * 0.5, part)
            }
            Node::Repeat {
                pitch,
                nx,
                ny,
                child,
            } => {
                let cell = |x: f32, pitch: f32, n: u32| {
                    let half = (n as f32 - 1.0) * 0.5;
                    let i = (x / pitch + half).round().clamp(0.0, n as f32 - 1.0);
                    x - (i - half) * pitch
                };
                child.eval(Vec3::new(
                    cell(p.x, pitch.x, *nx),
                    cell(p.y, pitch.y, *ny),
                    p.z,
                ))
            }
        }
    }

    /// A lower bound of the distance at `p` that costs one square root (`-inf` without bounds).
    #[inline]
    fn lower_bound(&self, p: Vec3) -> f32 {
        match self {
            Node::Bounded { center, radius, .. } => (p - *center).length() - radius,
            _ => f32::NEG_INFINITY,
        }
    }

    /// The same tree with bounding spheres on the children of unions and on cuts, so evaluation
    /// skips what is far away. The distance is unchanged.
    pub fn prepare(self) -> Node {
        let wrap = |n: Node| {
            let n = n.prepare();
            if matches!(n, Node::Bounded { .. }) {
                return n;
            }
            let b = n.bounds();
            if b.size().max_element() > 1e5 {
                return n; // half spaces: unbounded
            }
            Node::Bounded {
                center: b.center(),
                radius: b.size().length() * 0.5,
                child: Box::new(n),
            }
        };
        match self {
            Node::Union(children) => Node::Union(children.into_iter().map(wrap).collect()),
            Node::SmoothUnion { k, children } => Node::SmoothUnion {
                k,
                children: children.into_iter().map(wrap).collect(),
            },
            Node::Subtract { base, cut, k } => Node::Subtract {
                base: Box::new(base.prepare()),
                cut: Box::new(wrap(*cut)),
                k,
            },
            Node::Intersect(a, b) => Node::Intersect(Box::new(a.prepare()), Box::new(b.prepare())),
            Node::Transform {
                rotation,
                translation,
                child,
            } => Node::Transform {
                rotation,
                translation,
                child: Box::new(child.prepare()),
            },
            Node::Round { radius, child } => Node::Round {
                radius,
                child: Box::new(child.prepare()),
            },
            Node::MirrorX(child) => Node::MirrorX(Box::new(child.prepare())),
            Node::Shell { thickness, child } => Node::Shell {
                thickness,
                child: Box::new(child.prepare()),
            },
            Node::Repeat {
                pitch,
                nx,
                ny,
                child,
            } => Node::Repeat {
                pitch,
                nx,
                ny,
                child: Box::new(child.prepare()),
            },
            other => other,
        }
    }

    /// Signed distance only.
    pub fn distance(&self, p: Vec3) -> f32 {
        self.eval(p).0
    }

    /// Axis-aligned bounds of the solid, mm (conservative).
    pub fn bounds(&self) -> Bounds {
        match self {
            Node::Leaf { prim, .. } => prim.bounds(),
            Node::Union(children) => children
                .iter()
                .fold(Bounds::empty(), |acc, c| acc.union(c.bounds())),
            Node::SmoothUnion { k, children } => children
                .iter()
                .fold(Bounds::empty(), |acc, c| acc.union(c.bounds()))
                .grow(*k * 0.25),
            Node::Subtract { base, .. } => base.bounds(),
            Node::Intersect(a, b) => {
                let (a, b) = (a.bounds(), b.bounds());
                Bounds {
                    min: a.min.max(b.min),
                    max: a.max.min(b.max),
                }
            }
            Node::Transform {
                rotation,
                translation,
                child,
            } => {
                let b = child.bounds();
                b.corners().iter().fold(Bounds::empty(), |acc, &c| {
                    acc.union(Bounds::point(*rotation * c + *translation, 0.0))
                })
            }
            Node::Round { radius, child } => child.bounds().grow(*radius),
            Node::Bounded { child, .. } => child.bounds(),
            Node::Shell { thickness, child } => child.bounds().grow(thickness * 0.5),
            Node::MirrorX(child) => {
                let b = child.bounds();
                let x = b.max.x.max(-b.min.x);
                Bounds {
                    min: Vec3::new(-x, b.min.y, b.min.z),
                    max: Vec3::new(x, b.max.y, b.max.z),
                }
            }
            Node::Repeat {
                pitch,
                nx,
                ny,
                child,
            } => {
                let b = child.bounds();
                let ex = pitch.x * (*nx as f32 - 1.0) * 0.5;
                let ey = pitch.y * (*ny as f32 - 1.0) * 0.5;
                Bounds {
                    min: b.min - Vec3::new(ex, ey, 0.0),
                    max: b.max + Vec3::new(ex, ey, 0.0),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f32, b: f32) -> bool {
        (a - b).abs() < 1e-4
    }

    #[test]
    fn primitives_have_the_right_zero_set() {
        let s = Prim::Sphere {
            center: Vec3::ONE,
            radius: 2.0,
        };
        assert!(close(s.distance(Vec3::new(3.0, 1.0, 1.0)), 0.0));
        let c = Prim::RoundCone {
            a: Vec3::ZERO,
            b: Vec3::new(10.0, 0.0, 0.0),
            ra: 2.0,
            rb: 1.0,
        };
        assert!(close(c.distance(Vec3::new(-2.0, 0.0, 0.0)), 0.0));
        assert!(close(c.distance(Vec3::new(11.0, 0.0, 0.0)), 0.0));
        assert!(c.distance(Vec3::new(5.0, 0.0, 0.0)) < -1.0);
        let b = Prim::RoundBox {
            center: Vec3::ZERO,
            half: Vec3::new(3.0, 2.0, 1.0),
            round: 0.5,
        };
        assert!(close(b.distance(Vec3::new(3.0, 0.0, 0.0)), 0.0));
        assert!(close(b.distance(Vec3::new(0.0, 0.0, 4.0)), 3.0));
        let cyl = Prim::Cylinder {
            a: Vec3::ZERO,
            b: Vec3::new(0.0, 0.0, 10.0),
            radius: 2.0,
            round: 0.0,
        };
        assert!(close(cyl.distance(Vec3::new(2.0, 0.0, 5.0)), 0.0));
        assert!(close(cyl.distance(Vec3::new(0.0, 0.0, 12.0)), 2.0));
        let t = Prim::Torus {
            center: Vec3::ZERO,
            major: 5.0,
            minor: 1.0,
        };
        assert!(close(t.distance(Vec3::new(6.0, 0.0, 0.0)), 0.0));
        let square = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(4.0, 0.0),
            Vec2::new(4.0, 4.0),
            Vec2::new(0.0, 4.0),
        ];
        let lathe = Prim::Lathe(Profile::Polygon(square.clone()));
        assert!(close(lathe.distance(Vec3::new(0.0, 4.0, 2.0)), 0.0));
        assert!(close(lathe.distance(Vec3::new(0.0, 1.0, 2.0)), -2.0));
        let ex = Prim::Extrusion {
            profile: Profile::Polygon(square),
            half_height: 1.0,
            round: 0.0,
        };
        assert!(close(ex.distance(Vec3::new(2.0, 2.0, 3.0)), 2.0));
    }

    /// Regression: the closing edge along the axis made lathes look like they had a surface on
    /// the axis, so an eroded lathe (a vessel's cavity) left a pin standing in the middle.
    #[test]
    fn lathes_have_no_surface_on_their_axis() {
        let cup = Prim::Lathe(Profile::Polygon(vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(30.0, 0.0),
            Vec2::new(30.0, 50.0),
            Vec2::new(0.0, 50.0),
        ]));
        assert!(close(cup.distance(Vec3::new(0.1, 0.0, 25.0)), -25.0));
        let cavity = Node::leaf(cup, 0).round(-4.0);
        assert!(cavity.distance(Vec3::new(0.1, 0.0, 25.0)) < -20.0);
    }

    #[test]
    fn subtraction_labels_the_cut_surface_with_the_cut_part() {
        let solid = Node::leaf(
            Prim::Sphere {
                center: Vec3::ZERO,
                radius: 10.0,
            },
            0,
        );
        let hole = Node::leaf(
            Prim::Sphere {
                center: Vec3::ZERO,
                radius: 5.0,
            },
            1,
        );
        let shell = solid.subtract(hole, 0.0);
        assert_eq!(shell.eval(Vec3::new(5.0, 0.0, 0.0)).1, 1);
        assert_eq!(shell.eval(Vec3::new(10.0, 0.0, 0.0)).1, 0);
        assert!(close(shell.distance(Vec3::new(7.5, 0.0, 0.0)), -2.5));
    }

    #[test]
    fn transforms_move_the_zero_set_and_bounds() {
        let n = Node::leaf(
            Prim::Sphere {
                center: Vec3::ZERO,
                radius: 1.0,
            },
            0,
        )
        .transform(Quat::from_rotation_z(1.0), Vec3::new(10.0, 0.0, 0.0));
        assert!(close(n.distance(Vec3::new(11.0, 0.0, 0.0)), 0.0));
        let b = n.bounds();
        assert!(b.min.x <= 9.0 && b.max.x >= 11.0);
    }

    #[test]
    fn repetition_copies_the_child_on_a_grid() {
        let key = Node::leaf(
            Prim::Sphere {
                center: Vec3::ZERO,
                radius: 1.0,
            },
            0,
        );
        let grid = Node::Repeat {
            pitch: Vec2::new(4.0, 4.0),
            nx: 4,
            ny: 1,
            child: Box::new(key),
        };
        // Centres at x = -6, -2, 2, 6.
        for x in [-6.0, -2.0, 2.0, 6.0] {
            assert!(close(grid.distance(Vec3::new(x, 0.0, 0.0)), -1.0));
        }
        assert!(grid.distance(Vec3::new(10.0, 0.0, 0.0)) > 2.9);
    }
}

/// Short constructors for family code: each returns a leaf tagged with `part`.
pub mod build {
    use super::{Node, PartId, Prim, Profile};
    use glam::{Vec2, Vec3};

    pub fn sphere(center: Vec3, radius: f32, part: PartId) -> Node {
        Node::leaf(Prim::Sphere { center, radius }, part)
    }
    pub fn ellipsoid(center: Vec3, radii: Vec3, part: PartId) -> Node {
        Node::leaf(Prim::Ellipsoid { center, radii }, part)
    }
    pub fn capsule(a: Vec3, b: Vec3, radius: f32, part: PartId) -> Node {
        cone(a, b, radius, radius, part)
    }
    pub fn cone(a: Vec3, b: Vec3, ra: f32, rb: f32, part: PartId) -> Node {
        Node::leaf(Prim::RoundCone { a, b, ra, rb }, part)
    }
    pub fn tube(points: Vec<Vec3>, radii: Vec<f32>, part: PartId) -> Node {
        assert_eq!(points.len(), radii.len());
        Node::leaf(Prim::Tube { points, radii }, part)
    }
    pub fn rbox(center: Vec3, half: Vec3, round: f32, part: PartId) -> Node {
        let round = round.min(half.min_element() * 0.999);
        Node::leaf(
            Prim::RoundBox {
                center,
                half,
                round,
            },
            part,
        )
    }
    pub fn cylinder(a: Vec3, b: Vec3, radius: f32, round: f32, part: PartId) -> Node {
        let round = round.min(radius * 0.999).min((b - a).length() * 0.4999);
        Node::leaf(
            Prim::Cylinder {
                a,
                b,
                radius,
                round,
            },
            part,
        )
    }
    pub fn torus(center: Vec3, major: f32, minor: f32, part: PartId) -> Node {
        Node::leaf(
            Prim::Torus {
                center,
                major,
                minor,
            },
            part,
        )
    }
    /// A solid of revolution around z from a closed (r, z) polygon.
    pub fn lathe(polygon: Vec<Vec2>, part: PartId) -> Node {
        Node::leaf(Prim::Lathe(Profile::Polygon(polygon)), part)
    }
    /// A wall of revolution around z: the (r, z) polyline thickened to `thickness`.
    pub fn lathe_wall(points: Vec<Vec2>, thickness: f32, part: PartId) -> Node {
        Node::leaf(
            Prim::Lathe(Profile::Stroke {
                points,
                half_thickness: thickness * 0.5,
            }),
            part,
        )
    }
    /// An xy polygon extruded over z in [-half_height, half_height].
    pub fn extrude(polygon: Vec<Vec2>, half_height: f32, round: f32, part: PartId) -> Node {
        Node::leaf(
            Prim::Extrusion {
                profile: Profile::Polygon(polygon),
                half_height,
                round,
            },
            part,
        )
    }
    /// A `w` x `h` rectangle (corners rounded by `corner`) extruded over z in
    /// [-half_height, half_height], edges rounded by `round`.
    pub fn extrude_rect(
        w: f32,
        h: f32,
        corner: f32,
        half_height: f32,
        round: f32,
        part: PartId,
    ) -> Node {
        let corner = corner.clamp(0.0, 0.5 * w.min(h) - 1e-3);
        Node::leaf(
            Prim::Extrusion {
                profile: Profile::RoundedRect {
                    half: Vec2::new(w * 0.5, h * 0.5),
                    radius: corner,
                },
                half_height,
                round,
            },
            part,
        )
    }
    /// The half space below the plane through `point` with outward `normal`.
    pub fn half_space(normal: Vec3, point: Vec3, part: PartId) -> Node {
        let n = normal.normalize();
        Node::leaf(
            Prim::HalfSpace {
                normal: n,
                offset: n.dot(point),
            },
            part,
        )
    }
    pub fn union(children: Vec<Node>) -> Node {
        Node::Union(children)
    }
    pub fn smooth(k: f32, children: Vec<Node>) -> Node {
        Node::SmoothUnion { k, children }
    }
    pub fn shell(thickness: f32, child: Node) -> Node {
        Node::Shell {
            thickness,
            child: Box::new(child),
        }
    }
    pub fn mirror_x(child: Node) -> Node {
        Node::MirrorX(Box::new(child))
    }
    pub fn repeat(pitch: Vec2, nx: u32, ny: u32, child: Node) -> Node {
        Node::Repeat {
            pitch,
            nx,
            ny,
            child: Box::new(child),
        }
    }
    pub fn v2(x: f32, y: f32) -> Vec2 {
        Vec2::new(x, y)
    }
    pub fn v3(x: f32, y: f32, z: f32) -> Vec3 {
        Vec3::new(x, y, z)
    }
}
