//! The viewpoints around a mesh (paper section 4.1: "multiple depth images from various
//! viewpoints").
//!
//! The paper does not list its views; it says each vertex is typically visible in six to fourteen
//! of them. The default here is 14 orthographic views: the 6 axis directions and the 8 cube
//! corners ([`Directions::Cube14`]), all looking at the centre of the mesh's bounding sphere.
//! Other sets are settings: evenly spread directions ([`Directions::Spread`]) or a list of your
//! own ([`Directions::Custom`]).
//!
//! Screen "up" ([`ScreenUp`], stored in the model file) is, in the frame where the mesh's up is
//! +Z ([`crate::pose`]):
//! - [`ScreenUp::Up`]: +Z projected onto the image plane, or +Y for the two views along Z, so
//!   the twelve side and corner views see the object upright, as a person looks at it, and a
//!   patch's "down" is down the object in every one of them (not in the paper, which does not
//!   say; chosen on the held-out fifth: grasp 5.7% and 6.6% -> 5.1% and 5.0%, the desk lamp and
//!   the teapot gaining most);
//! - [`ScreenUp::FrameY`]: +Y projected, or +Z for the two views along Y, the convention of the
//!   models trained before the setting (files without the field mean it): the side views along
//!   X and the corner views then see the object on its side, and the views along Y upright.
//!
//! Either way a patch's orientation means the same thing on every mesh (see
//! [`crate::train::TrainOptions::rotations`]).
//!
//! Two scale modes ([`ScaleMode`]): `fit` scales each mesh to fit the image (the paper), and
//! `physical` uses a fixed number of millimetres per pixel, so a toy car and a real car give
//! different patches (paper figure 5); the image then grows to hold the whole mesh.

use crate::SaliencyError;
use glam::{Quat, Vec3};
use mesh::Mesh;
use raster::Camera;
use serde::{Deserialize, Serialize};

/// Which directions the views look from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Directions {
    /// The 6 axis directions and the 8 cube corners (14 views).
    Cube14,
    /// `count` directions spread evenly over the sphere (a Fibonacci lattice).
    Spread { count: u32 },
    /// Explicit directions from the mesh towards the viewer (any length, not zero).
    Custom { directions: Vec<[f32; 3]> },
}

impl Directions {
    /// The unit directions (from the target towards the viewer), in a fixed order.
    pub fn unit_vectors(&self) -> Vec<Vec3> {
        match self {
            Directions::Cube14 => {
                let mut v = vec![Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
                for i in 0..8 {
                    let s = |b: u32| if i & b != 0 { -1.0 } else { 1.0 };
                    v.push(Vec3::new(s(1), s(2), s(4)).normalize());
                }
                v
            }
            Directions::Spread { count } => {
                let n = *count as usize;
                let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
                (0..n)
                    .map(|i| {
                        let y = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
                        let r = (1.0 - y * y).max(0.0).sqrt();
                        let t = golden * i as f64;
                        Vec3::new((r * t.cos()) as f32, y as f32, (r * t.sin()) as f32)
                    })
                    .collect()
            }
            Directions::Custom { directions } => directions
                .iter()
                .map(|d| Vec3::from_array(*d).normalize_or_zero())
                .collect(),
        }
    }

    /// How many views.
    pub fn count(&self) -> usize {
        match self {
            Directions::Cube14 => 14,
            Directions::Spread { count } => *count as usize,
            Directions::Custom { directions } => directions.len(),
        }
    }
}

/// How mesh millimetres map to pixels.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "snake_case")]
pub enum ScaleMode {
    /// The bounding sphere fills the image, leaving `margin` (a fraction of the image width,
    /// default 0.05) on each side. Sizes do not matter: a mug and a bucket look alike.
    Fit { margin: f32 },
    /// A fixed `mm_per_pixel`. The image grows beyond `image_px` as needed to hold the whole
    /// mesh (with the same margin), up to `max_image_px`; a larger mesh is an error that says
    /// which scale would fit.
    Physical {
        mm_per_pixel: f32,
        margin: f32,
        max_image_px: u32,
    },
}

impl Default for ScaleMode {
    fn default() -> ScaleMode {
        ScaleMode::Fit { margin: 0.05 }
    }
}

impl ScaleMode {
    /// Physical scale with the default margin and size cap.
    pub fn physical(mm_per_pixel: f32) -> ScaleMode {
        ScaleMode::Physical {
            mm_per_pixel,
            margin: 0.05,
            max_image_px: 2048,
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            ScaleMode::Fit { .. } => "fit",
            ScaleMode::Physical { .. } => "physical",
        }
    }
}

/// Which way is screen up in each view (see the module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScreenUp {
    /// The frame's +Y (+Z for the views along Y): the models trained before the setting.
    #[default]
    FrameY,
    /// The mesh's up (+Y for the views along it): the side and corner views see it upright.
    Up,
}

impl ScreenUp {
    fn is_frame_y(&self) -> bool {
        *self == ScreenUp::FrameY
    }

    /// The up hint of a view looking from `d` (unit, in the frame where the mesh's up is +Z).
    fn hint(self, d: Vec3) -> Vec3 {
        match self {
            ScreenUp::FrameY if d.y.abs() > 0.99 => Vec3::Z,
            ScreenUp::FrameY => Vec3::Y,
            ScreenUp::Up if d.z.abs() > 0.99 => Vec3::Y,
            ScreenUp::Up => Vec3::Z,
        }
    }
}

/// The view settings a model is trained with and used with (stored in the model file).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ViewOptions {
    pub directions: Directions,
    /// Width and height of each depth image in pixels (default 300, as in the paper). In
    /// physical mode the minimum size.
    pub image_px: u32,
    pub scale: ScaleMode,
    /// A vertex is visible in a view when nothing lies in front of it by more than this many
    /// pixels' worth of depth (default 1.5 pixel widths in mm; the face covering its pixel
    /// being one of its own also counts as visible).
    pub visibility_tolerance_px: f32,
    /// A vertex visible in no view uses this many views where it is least occluded (paper
    /// section 4.3). Default 3.
    pub fallback_views: u32,
    /// How each mesh's up is found before rendering ([`crate::pose`]). New models use
    /// `AutoUp`; files without the field were trained as `AsIs`.
    #[serde(default)]
    pub pose: crate::pose::PoseMode,
    /// Which way is screen up in each view (default [`ScreenUp::FrameY`], which files without
    /// the field were trained with; the profiles use [`ScreenUp::Up`]).
    #[serde(default, skip_serializing_if = "ScreenUp::is_frame_y")]
    pub screen_up: ScreenUp,
}

impl Default for ViewOptions {
    fn default() -> ViewOptions {
        ViewOptions {
            directions: Directions::Cube14,
            image_px: 300,
            scale: ScaleMode::default(),
            visibility_tolerance_px: 1.5,
            fallback_views: 3,
            pose: crate::pose::PoseMode::AutoUp,
            screen_up: ScreenUp::FrameY,
        }
    }
}

impl ViewOptions {
    /// Checks the settings; the error says which one is wrong.
    pub fn validate(&self) -> Result<(), SaliencyError> {
        let bad = |m: String| Err(SaliencyError::Options(m));
        let n = self.directions.count();
        if n == 0 || n > u16::MAX as usize {
            return bad(format!("{n} view directions: give between 1 and 65535"));
        }
        if self
            .directions
            .unit_vectors()
            .iter()
            .any(|d| *d == Vec3::ZERO || !d.is_finite())
        {
            return bad("a view direction is zero or not finite".into());
        }
        if !(8..=8192).contains(&self.image_px) {
            return bad(format!(
                "image size {} px: give between 8 and 8192",
                self.image_px
            ));
        }
        let margin = match self.scale {
            ScaleMode::Fit { margin } => margin,
            ScaleMode::Physical {
                mm_per_pixel,
                margin,
                max_image_px,
            } => {
                if !(mm_per_pixel > 0.0 && mm_per_pixel.is_finite()) {
                    return bad(format!(
                        "{mm_per_pixel} mm per pixel: give a positive number"
                    ));
                }
                if max_image_px < self.image_px || max_image_px > 16384 {
                    return bad(format!(
                        "largest image {max_image_px} px: give between the image size ({}) and 16384",
                        self.image_px
                    ));
                }
                margin
            }
        };
        if !(0.0..0.45).contains(&margin) {
            return bad(format!("margin {margin}: give a fraction in [0, 0.45)"));
        }
        if !(self.visibility_tolerance_px >= 0.0 && self.visibility_tolerance_px.is_finite()) {
            return bad(format!(
                "visibility tolerance {} px: give a number >= 0",
                self.visibility_tolerance_px
            ));
        }
        if self.fallback_views == 0 {
            return bad("fallback views 0: give at least 1".into());
        }
        Ok(())
    }
}

/// One viewpoint: where it looks from and its screen up hint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viewpoint {
    /// Unit direction from the mesh towards the viewer.
    pub direction: Vec3,
    pub up_hint: Vec3,
}

/// The viewpoints of `views` (its directions, with its screen up), turned by `rotation`
/// (identity for the standard views; a random rotation for augmented training views). Turning
/// the views by R is the same as turning the mesh by R^-1.
pub fn viewpoints(views: &ViewOptions, rotation: Quat) -> Vec<Viewpoint> {
    views
        .directions
        .unit_vectors()
        .into_iter()
        .map(|d| Viewpoint {
            direction: rotation * d,
            up_hint: rotation * views.screen_up.hint(d),
        })
        .collect()
}

/// The rotation that turns the views so they see `mesh` with `up` (or, when `None`, the up its
/// pose mode chooses) as screen up: turning the views by R^-1 is turning the mesh by R.
pub fn up_rotation(
    mesh: &Mesh,
    options: &ViewOptions,
    up: Option<crate::pose::Up>,
) -> (crate::pose::Up, Quat) {
    let up = up.unwrap_or_else(|| crate::pose::choose_up(mesh, options.pose).0);
    (up, up.to_z().inverse())
}

/// The framing of one mesh: where the cameras look, how large the images are, and the depth
/// unit patches are measured in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Centre of the bounding sphere (mm).
    pub center: Vec3,
    /// Radius of the bounding sphere around `center` (mm).
    pub radius: f32,
    /// Half the image height in mm.
    pub half_height_mm: f32,
    /// Image width and height in pixels.
    pub image_px: u32,
    /// Patch depths are divided by this (mm): the bounding-sphere radius in fit mode; in
    /// physical mode half the nominal image (`image_px / 2 * mm_per_pixel`), the radius a mesh
    /// filling the nominal image would have, so depth and image plane keep one scale.
    pub depth_unit_mm: f32,
}

impl Frame {
    /// Frames `mesh` for `options`.
    pub fn new(mesh: &Mesh, options: &ViewOptions) -> Result<Frame, SaliencyError> {
        if mesh.positions.is_empty() {
            return Err(SaliencyError::EmptyMesh);
        }
        let b = mesh::bounding_box(&mesh.positions);
        let center = b.center();
        let radius = mesh
            .positions
            .iter()
            .map(|p| p.distance(center))
            .fold(0.0f32, f32::max);
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(SaliencyError::DegenerateMesh);
        }
        let px = options.image_px;
        match options.scale {
            ScaleMode::Fit { margin } => {
                let cam = Camera::fit_sphere(center, radius, Vec3::Z, Vec3::Y, px, px, margin);
                Ok(Frame {
                    center,
                    radius,
                    half_height_mm: cam.half_height,
                    image_px: px,
                    depth_unit_mm: radius,
                })
            }
            ScaleMode::Physical {
                mm_per_pixel,
                margin,
                max_image_px,
            } => {
                let needed = (2.0 * radius / (1.0 - 2.0 * margin) / mm_per_pixel).ceil();
                let size = needed.max(px as f32);
                if size > max_image_px as f32 {
                    let fits = 2.0 * radius / (1.0 - 2.0 * margin) / max_image_px as f32;
                    return Err(SaliencyError::ImageTooLarge {
                        diameter_mm: 2.0 * radius,
                        mm_per_pixel,
                        needed_px: needed as u64,
                        max_px: max_image_px,
                        fitting_mm_per_pixel: fits,
                    });
                }
                let size = size as u32;
                Ok(Frame {
                    center,
                    radius,
                    half_height_mm: size as f32 * 0.5 * mm_per_pixel,
                    image_px: size,
                    depth_unit_mm: px as f32 * 0.5 * mm_per_pixel,
                })
            }
        }
    }

    /// The camera of one viewpoint.
    pub fn camera(&self, view: &Viewpoint) -> Camera {
        Camera::new(
            self.center,
            view.direction,
            view.up_hint,
            self.half_height_mm,
            self.image_px,
            self.image_px,
        )
    }

    /// Millimetres per pixel.
    pub fn mm_per_pixel(&self) -> f32 {
        2.0 * self.half_height_mm / self.image_px as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Screen up of each view of `up_axis`-up meshes under `screen_up`, in mesh coordinates.
    fn screen_ups(up_axis: crate::pose::Up, screen_up: ScreenUp) -> Vec<(Vec3, Vec3)> {
        let turn = up_axis.to_z().inverse();
        let views = ViewOptions {
            screen_up,
            ..ViewOptions::default()
        };
        viewpoints(&views, turn)
            .into_iter()
            .map(|v| {
                let c = Camera::new(Vec3::ZERO, v.direction, v.up_hint, 1.0, 8, 8);
                (v.direction, c.up)
            })
            .collect()
    }

    #[test]
    fn upright_views_see_the_mesh_up_as_screen_up_in_every_side_and_corner_view() {
        for axis in [crate::pose::Up::PosZ, crate::pose::Up::PosY] {
            let up = axis.vector();
            let views = screen_ups(axis, ScreenUp::Up);
            let mut upright = 0;
            for (d, screen) in &views {
                if d.dot(up).abs() > 0.99 {
                    continue;
                }
                // Screen up is the mesh's up as far as the view allows: its projection.
                let want = (up - *d * d.dot(up)).normalize();
                assert!(
                    screen.dot(want) > 0.999,
                    "{axis:?} view {d}: screen up {screen}"
                );
                upright += 1;
            }
            assert_eq!(upright, 12);
            // The earlier convention saw the views along the frame's x on their side.
            let side = screen_ups(axis, ScreenUp::FrameY);
            let along_x = side
                .iter()
                .find(|(d, _)| d.dot(up).abs() < 0.01 && d.x.abs() > 0.99);
            let (_, s) = along_x.expect("a view along x");
            assert!(s.dot(up).abs() < 1e-3, "{axis:?}: {s}");
        }
    }

    #[test]
    fn screen_up_is_left_out_of_files_when_it_is_the_earlier_convention() {
        let old = serde_json::to_string(&ViewOptions::default()).unwrap();
        assert!(!old.contains("screen_up"), "{old}");
        let back: ViewOptions = serde_json::from_str(&old).unwrap();
        assert_eq!(back.screen_up, ScreenUp::FrameY);
        let new = ViewOptions {
            screen_up: ScreenUp::Up,
            ..ViewOptions::default()
        };
        let json = serde_json::to_string(&new).unwrap();
        assert!(json.contains("\"screen_up\":\"up\""), "{json}");
        assert_eq!(serde_json::from_str::<ViewOptions>(&json).unwrap(), new);
    }

    #[test]
    fn cube14_has_axes_and_corners_all_distinct() {
        let v = Directions::Cube14.unit_vectors();
        assert_eq!(v.len(), 14);
        for (i, a) in v.iter().enumerate() {
            assert!((a.length() - 1.0).abs() < 1e-6);
            for b in &v[i + 1..] {
                assert!(a.dot(*b) < 0.99);
            }
        }
    }

    #[test]
    fn spread_directions_cover_the_sphere() {
        let v = Directions::Spread { count: 40 }.unit_vectors();
        // Every direction on a fine test grid is within 30 degrees of some view.
        for i in 0..20 {
            for j in 0..40 {
                let (t, p) = (
                    i as f32 / 19.0 * std::f32::consts::PI,
                    j as f32 / 40.0 * std::f32::consts::TAU,
                );
                let d = Vec3::new(t.sin() * p.cos(), t.cos(), t.sin() * p.sin());
                let best = v.iter().map(|u| u.dot(d)).fold(-1.0, f32::max);
                assert!(best > 30f32.to_radians().cos(), "{d}");
            }
        }
    }

    #[test]
    fn physical_scale_grows_the_image_and_refuses_huge_meshes() {
        let m = Mesh::new(
            vec![
                Vec3::ZERO,
                Vec3::new(400.0, 0.0, 0.0),
                Vec3::new(0.0, 400.0, 0.0),
            ],
            vec![[0, 1, 2]],
            None,
        )
        .unwrap();
        let mut o = ViewOptions {
            scale: ScaleMode::physical(1.0),
            ..ViewOptions::default()
        };
        let f = Frame::new(&m, &o).unwrap();
        assert!((f.mm_per_pixel() - 1.0).abs() < 1e-6);
        assert!(f.image_px > 300 && f.half_height_mm > f.radius);
        assert_eq!(f.depth_unit_mm, 150.0);
        o.scale = ScaleMode::physical(0.1);
        let e = Frame::new(&m, &o).unwrap_err();
        assert!(e.to_string().contains("mm per pixel"), "{e}");
    }
}
