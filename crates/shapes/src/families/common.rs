//! Pieces several families share.

use crate::mesher::MeshOptions;
use crate::sdf::{Node, PartId, build::*};
use glam::{Vec2, Vec3};

/// Meshing settings: the voxel (mm) that resolves the family's thinnest feature in about three
/// samples, and the face count to simplify to (within half a voxel of error).
pub fn mesh_options(voxel_mm: f32, target_faces: usize) -> MeshOptions {
    MeshOptions {
        voxel_mm,
        target_faces,
        max_error_mm: 0.5 * voxel_mm,
        ..MeshOptions::default()
    }
}

/// As [`mesh_options`] with a larger error budget (a fraction of a voxel), for boxy objects with
/// many small features whose flat faces need few triangles.
pub fn mesh_options_coarse(voxel_mm: f32, target_faces: usize, error_voxels: f32) -> MeshOptions {
    MeshOptions {
        max_error_mm: error_voxels * voxel_mm,
        ..mesh_options(voxel_mm, target_faces)
    }
}

/// The centre line of a loop handle in the xz plane (y = `top.y`), from `top` out to `reach` mm
/// beyond the attachment line and back to `bottom`. `squareness` 2 gives an ellipse and 5 or more a
/// D; `skew` in [-0.5, 0.5] moves the farthest point up (positive) or down, for ear shapes.
pub fn loop_handle(top: Vec3, bottom: Vec3, reach: f32, squareness: f32, skew: f32) -> Vec<Vec3> {
    let n = 24;
    let zc = 0.5 * (top.z + bottom.z);
    let hh = 0.5 * (top.z - bottom.z);
    let e = 2.0 / squareness;
    (0..=n)
        .map(|i| {
            // theta from +90 degrees (top) to -90 (bottom).
            let t = std::f32::consts::FRAC_PI_2 - std::f32::consts::PI * i as f32 / n as f32;
            let (s, c) = t.sin_cos();
            let sx = c.abs().powf(e);
            let sz = s.signum() * s.abs().powf(e);
            let x0 = top.x + (bottom.x - top.x) * (0.5 - 0.5 * s);
            Vec3::new(x0 + reach * sx, top.y, zc + hh * sz + skew * hh * sx)
        })
        .collect()
}

/// Radii along a handle of `points.len()` points, tapering from `r_top` to `r_bottom`.
pub fn taper(n: usize, r_top: f32, r_bottom: f32) -> Vec<f32> {
    (0..n)
        .map(|i| r_top + (r_bottom - r_top) * i as f32 / (n - 1).max(1) as f32)
        .collect()
}

/// A lathe profile (r, z) for a body: bottom radius `rb`, top radius `rt`, height `h`, with a
/// barrel `bulge` (fraction of the radius added at mid height) and `round` mm corner rounding at
/// the bottom. Returns the outer polyline from the axis at z = 0 to the top edge.
pub fn body_outline(rb: f32, rt: f32, h: f32, bulge: f32, round: f32) -> Vec<Vec2> {
    let mut pts = vec![Vec2::new(0.0, 0.0), Vec2::new(rb - round, 0.0)];
    let steps = 4;
    for i in 1..=steps {
        let a = std::f32::consts::FRAC_PI_2 * i as f32 / steps as f32;
        pts.push(Vec2::new(
            rb - round + round * a.sin(),
            round - round * a.cos(),
        ));
    }
    let n = 24;
    for i in 1..=n {
        let t = i as f32 / n as f32;
        let z = round + (h - round) * t;
        let r = rb + (rt - rb) * t + bulge * 0.5 * (rb + rt) * (std::f32::consts::PI * t).sin();
        pts.push(Vec2::new(r, z));
    }
    pts
}

/// Closes an outline from [`body_outline`] back along the axis (a solid polygon).
pub fn close_on_axis(mut outline: Vec<Vec2>) -> Vec<Vec2> {
    let top = outline.last().copied().unwrap();
    outline.push(Vec2::new(0.0, top.y));
    outline
}

/// A rectangle `w` x `h` centred on the origin with corners rounded by `r`, as a polygon.
pub fn rounded_rect(w: f32, h: f32, r: f32) -> Vec<Vec2> {
    let r = r.min(0.5 * w.min(h) - 1e-3).max(0.0);
    let (hw, hh) = (0.5 * w - r, 0.5 * h - r);
    let mut pts = Vec::new();
    let steps = 6;
    for (cx, cy, a0) in [
        (hw, hh, 0.0f32),
        (-hw, hh, 90.0),
        (-hw, -hh, 180.0),
        (hw, -hh, 270.0),
    ] {
        for i in 0..=steps {
            let a = (a0 + 90.0 * i as f32 / steps as f32).to_radians();
            pts.push(Vec2::new(cx + r * a.cos(), cy + r * a.sin()));
        }
    }
    pts
}

/// Points along a quadratic Bezier curve.
pub fn bezier(p0: Vec3, p1: Vec3, p2: Vec3, n: usize) -> Vec<Vec3> {
    (0..=n)
        .map(|i| {
            let t = i as f32 / n as f32;
            p0 * (1.0 - t) * (1.0 - t) + p1 * 2.0 * t * (1.0 - t) + p2 * t * t
        })
        .collect()
}

/// Points along a cubic Bezier curve.
pub fn bezier3(p0: Vec3, p1: Vec3, p2: Vec3, p3: Vec3, n: usize) -> Vec<Vec3> {
    (0..=n)
        .map(|i| {
            let t = i as f32 / n as f32;
            let u = 1.0 - t;
            p0 * u * u * u + p1 * 3.0 * u * u * t + p2 * 3.0 * u * t * t + p3 * t * t * t
        })
        .collect()
}

/// Radius of an outline at height `z` (linear between its points).
pub fn radius_at(outline: &[Vec2], z: f32) -> f32 {
    for w in outline.windows(2) {
        if (w[0].y <= z && z <= w[1].y) || (w[1].y <= z && z <= w[0].y) {
            let t = if (w[1].y - w[0].y).abs() < 1e-6 {
                0.0
            } else {
                (z - w[0].y) / (w[1].y - w[0].y)
            };
            return w[0].x + (w[1].x - w[0].x) * t;
        }
    }
    outline.last().unwrap().x
}

/// The height (z, mm) where a vertical ray from `from_z` down at (x, y) first meets `node`
/// (sphere tracing), for placing buttons on a curved top. `from_z` if it meets nothing.
pub fn surface_z(node: &crate::sdf::Node, x: f32, y: f32, from_z: f32) -> f32 {
    let mut z = from_z;
    for _ in 0..400 {
        let d = node.distance(Vec3::new(x, y, z));
        if d < 0.02 {
            return z;
        }
        z -= d.max(0.02);
        if z < from_z - 2000.0 {
            break;
        }
    }
    from_z
}

/// The parts of an open vessel.
#[derive(Clone, Copy)]
pub struct Vessel {
    pub body: PartId,
    pub interior: PartId,
    pub rim: PartId,
}

/// An open vessel: the solid of revolution of `outline` (see `body_outline`), hollowed to a wall
/// of `wall` mm with a rounded rim on top. `attach` (handles, stems) is blended onto the outside
/// before hollowing, so nothing pokes into the cavity.
pub fn open_vessel(outline: &[Vec2], wall: f32, attach: Vec<Node>, blend: f32, v: Vessel) -> Node {
    let top = *outline.last().unwrap();
    let solid = lathe(close_on_axis(outline.to_vec()), v.body);
    // The cavity is the solid eroded by the wall thickness (its distance plus `wall`), which
    // keeps the wall exactly `wall` thick wherever the profile curves; the profile is first
    // extended past the top along its last segment so the cavity opens upwards.
    let prev = outline[outline.len() - 2];
    let mut extended = outline.to_vec();
    extended.push(top + (top - prev).normalize_or_zero() * 60.0);
    let cavity = lathe(close_on_axis(extended), v.interior).round(-wall);
    let rim = torus(
        Vec3::new(0.0, 0.0, top.y),
        top.x - wall * 0.5,
        wall * 0.5,
        v.rim,
    );
    let mut outer = vec![solid];
    outer.extend(attach);
    union(vec![smooth(blend, outer).subtract(cavity, 0.0), rim])
}
