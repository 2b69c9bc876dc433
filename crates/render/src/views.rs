//! Where the camera looks from: named views (front, back, left, right, top, bottom,
//! three-quarter), an orbit angle, or a camera given outright; and framing a mesh in a view.
//!
//! Mesh files do not say which way is up. A [`Frame`] names the up and front axes: Y up with +Z
//! at the front (the OBJ, PLY and glTF convention) or Z up with -Y at the front (CAD, STL and
//! printing, Blender). The CLI picks Z up for STL files and Y up otherwise unless told (`--up`).

use glam::Vec3;
use raster::Camera;

/// The up and front axes of a mesh (unit, orthogonal).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub up: Vec3,
    /// Points from the object towards a viewer standing in front of it.
    pub front: Vec3,
}

impl Frame {
    /// Y up, +Z front (OBJ, PLY, glTF).
    pub const Y_UP: Frame = Frame {
        up: Vec3::Y,
        front: Vec3::Z,
    };
    /// Z up, -Y front (CAD, STL, Blender).
    pub const Z_UP: Frame = Frame {
        up: Vec3::Z,
        front: Vec3::NEG_Y,
    };

    /// Screen right in the front view.
    pub fn right(&self) -> Vec3 {
        self.up.cross(self.front)
    }
}

impl Default for Frame {
    fn default() -> Self {
        Frame::Y_UP
    }
}

/// The named views.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum View {
    Front,
    Back,
    Left,
    Right,
    Top,
    Bottom,
    /// From the front right, 35 degrees round and 25 degrees above.
    ThreeQuarter,
}

impl View {
    pub const ALL: [View; 7] = [
        View::Front,
        View::Back,
        View::Left,
        View::Right,
        View::Top,
        View::Bottom,
        View::ThreeQuarter,
    ];

    pub fn name(self) -> &'static str {
        match self {
            View::Front => "front",
            View::Back => "back",
            View::Left => "left",
            View::Right => "right",
            View::Top => "top",
            View::Bottom => "bottom",
            View::ThreeQuarter => "three-quarter",
        }
    }

    /// Azimuth (degrees from the front towards the right) and elevation (degrees above the
    /// horizon) of this view.
    pub fn angles(self) -> (f32, f32) {
        match self {
            View::Front => (0.0, 0.0),
            View::Back => (180.0, 0.0),
            View::Left => (-90.0, 0.0),
            View::Right => (90.0, 0.0),
            View::Top => (0.0, 90.0),
            View::Bottom => (0.0, -90.0),
            View::ThreeQuarter => (35.0, 25.0),
        }
    }
}

/// A view: named, an orbit angle, or a camera given outright (whose image size is then replaced
/// by the tile's, keeping its centre and scale).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ViewSpec {
    Named(View),
    Orbit {
        azimuth_deg: f32,
        elevation_deg: f32,
    },
    Camera(Camera),
}

impl ViewSpec {
    /// A short label for captions.
    pub fn label(&self) -> String {
        match self {
            ViewSpec::Named(v) => v.name().to_string(),
            ViewSpec::Orbit {
                azimuth_deg,
                elevation_deg,
            } => format!("az {azimuth_deg:.0} el {elevation_deg:.0}"),
            ViewSpec::Camera(_) => "camera".to_string(),
        }
    }

    /// The direction towards the viewer and the screen-up hint in `frame`.
    pub fn direction(&self, frame: &Frame) -> (Vec3, Vec3) {
        let (az, el) = match *self {
            ViewSpec::Named(v) => v.angles(),
            ViewSpec::Orbit {
                azimuth_deg,
                elevation_deg,
            } => (azimuth_deg, elevation_deg),
            ViewSpec::Camera(c) => return (c.eye_dir, c.up),
        };
        let (az, el) = (az.to_radians(), el.to_radians());
        let horizontal = frame.front * az.cos() + frame.right() * az.sin();
        let dir = (horizontal * el.cos() + frame.up * el.sin()).normalize();
        // Looking straight down or up, screen up is the horizontal direction away from the
        // viewer's side (the back of the object at the top of a top view).
        let up = if el.cos().abs() < 1e-3 {
            -horizontal * el.sin().signum()
        } else {
            frame.up
        };
        (dir, up)
    }
}

impl std::str::FromStr for ViewSpec {
    type Err = String;
    /// `front`, `back`, `left`, `right`, `top`, `bottom`, `three-quarter` (or `3q`), or
    /// `AZ:EL` in degrees (azimuth from the front towards the right, elevation above).
    fn from_str(s: &str) -> Result<Self, String> {
        let t = s.trim().to_ascii_lowercase();
        if t == "3q" || t == "threequarter" || t == "three_quarter" {
            return Ok(ViewSpec::Named(View::ThreeQuarter));
        }
        if let Some(v) = View::ALL.into_iter().find(|v| v.name() == t) {
            return Ok(ViewSpec::Named(v));
        }
        if let Some((a, e)) = t.split_once(':') {
            let a: f32 = a.trim().parse().map_err(|_| bad_view(s))?;
            let e: f32 = e.trim().parse().map_err(|_| bad_view(s))?;
            if a.is_finite() && e.is_finite() && (-90.0..=90.0).contains(&e) {
                return Ok(ViewSpec::Orbit {
                    azimuth_deg: a,
                    elevation_deg: e,
                });
            }
        }
        Err(bad_view(s))
    }
}

fn bad_view(s: &str) -> String {
    format!(
        "unknown view `{s}`: use front, back, left, right, top, bottom, three-quarter, or AZ:EL in degrees (elevation -90 to 90)"
    )
}

/// The smallest half-height (mm) that shows every point seen from `dir` in a `width` x `height`
/// image with `margin` (a fraction of each side) left free, and the centre of the points' extent.
pub fn extent(
    points: &[Vec3],
    dir: Vec3,
    up: Vec3,
    width: u32,
    height: u32,
    margin: f32,
) -> (Vec3, f32) {
    let probe = Camera::new(Vec3::ZERO, dir, up, 1.0, 2, 2);
    let (mut lo, mut hi) = (
        glam::Vec2::splat(f32::INFINITY),
        glam::Vec2::splat(f32::NEG_INFINITY),
    );
    let (mut dlo, mut dhi) = (f32::INFINITY, f32::NEG_INFINITY);
    for &p in points {
        let q = glam::Vec2::new(p.dot(probe.right), p.dot(probe.up));
        lo = lo.min(q);
        hi = hi.max(q);
        let d = p.dot(probe.eye_dir);
        dlo = dlo.min(d);
        dhi = dhi.max(d);
    }
    if points.is_empty() {
        return (Vec3::ZERO, 1.0);
    }
    let c = (lo + hi) * 0.5;
    let centre = probe.right * c.x + probe.up * c.y + probe.eye_dir * (0.5 * (dlo + dhi));
    let free = (1.0 - 2.0 * margin).max(0.05);
    let aspect = width as f32 / height as f32;
    let half = ((hi.y - lo.y) * 0.5 / free).max((hi.x - lo.x) * 0.5 / free / aspect);
    (centre, half.max(1e-6))
}

/// A camera for `view` that frames `points` with `margin` free on each side. With
/// `half_height` given (mm), that scale is used instead of the tightest one (so several views can
/// share one scale).
pub fn frame_camera(
    points: &[Vec3],
    view: &ViewSpec,
    frame: &Frame,
    width: u32,
    height: u32,
    margin: f32,
    half_height: Option<f32>,
) -> Camera {
    if let ViewSpec::Camera(c) = view {
        let scale = c.half_height / c.height.max(1) as f32 * height as f32;
        return Camera::new(c.target, c.eye_dir, c.up, scale, width, height);
    }
    let (dir, up) = view.direction(frame);
    let (centre, tight) = extent(points, dir, up, width, height, margin);
    Camera::new(centre, dir, up, half_height.unwrap_or(tight), width, height)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn named_views_look_along_the_frame_axes() {
        let f = Frame::Y_UP;
        let dir = |v: View| ViewSpec::Named(v).direction(&f).0;
        assert!((dir(View::Front) - Vec3::Z).length() < 1e-6);
        assert!((dir(View::Back) + Vec3::Z).length() < 1e-6);
        assert!((dir(View::Right) - Vec3::X).length() < 1e-6);
        assert!((dir(View::Left) + Vec3::X).length() < 1e-6);
        assert!((dir(View::Top) - Vec3::Y).length() < 1e-6);
        let (d, up) = ViewSpec::Named(View::Top).direction(&f);
        let cam = Camera::new(Vec3::ZERO, d, up, 1.0, 10, 10);
        // From the top, the back of the object (-Z) is at the top of the image.
        assert!(cam.project(Vec3::NEG_Z * 0.5).y < 5.0);
        let z = Frame::Z_UP;
        assert!((ViewSpec::Named(View::Front).direction(&z).0 + Vec3::Y).length() < 1e-6);
        assert!((z.right() - Vec3::X).length() < 1e-6);
    }

    #[test]
    fn parse_views() {
        assert_eq!("3q".parse(), Ok(ViewSpec::Named(View::ThreeQuarter)));
        assert_eq!("Top".parse(), Ok(ViewSpec::Named(View::Top)));
        assert_eq!(
            "30:-10".parse(),
            Ok(ViewSpec::Orbit {
                azimuth_deg: 30.0,
                elevation_deg: -10.0
            })
        );
        assert!("30:100".parse::<ViewSpec>().is_err());
        assert!("sideways".parse::<ViewSpec>().is_err());
    }

    #[test]
    fn framing_fits_the_points_with_the_margin() {
        let pts = [Vec3::new(-10.0, -2.0, 0.0), Vec3::new(30.0, 6.0, 1.0)];
        let cam = frame_camera(
            &pts,
            &ViewSpec::Named(View::Front),
            &Frame::Y_UP,
            200,
            100,
            0.1,
            None,
        );
        let a = cam.project(pts[0]);
        let b = cam.project(pts[1]);
        // The wide extent fills 80% of the width.
        assert!(
            (a.x - 20.0).abs() < 1e-3 && (b.x - 180.0).abs() < 1e-3,
            "{a} {b}"
        );
        assert!((a.y + b.y - 100.0).abs() < 1e-3);
    }
}
