//! Which way is up (not in the paper: its meshes came upright from 3D Warehouse; ours come from
//! scanners, which put +Z up, and from modelling tools, which often put +Y up).
//!
//! What people say about an object depends on up (the crowd puts the top of a mug handle above
//! its bottom, the top of a statue's head above its feet), and the network sees depth patches in
//! images whose screen up follows the mesh's up ([`crate::views::ScreenUp`]): it can only learn
//! that if up means the same on every mesh. So before its views are rendered every mesh is
//! turned so its up is +Z, in training and in use:
//!
//! - [`PoseMode::AutoUp`] chooses between the two conventions, +Z and +Y, by where the mesh
//!   stands: for each, the footprint is the convex hull (in the ground plane) of the vertices
//!   within [`FOOTPRINT_SLAB`] of the extent of the lowest point, and its score is the footprint's
//!   area over the bounding box's cross-section. A mug on its foot ring, a statue on its feet or
//!   pedestal, a cow on four hooves cover much of their cross-section; the same objects on their
//!   sides touch the ground along a line. The higher score wins (+Z on a tie).
//! - [`PoseMode::AutoUpFlat`] is the same test with a slab of [`FOOTPRINT_SLAB`] of the
//!   bounding-box diagonal for both candidates. A share of each candidate's own extent gives a
//!   thin object's back a slab a few times thinner than its edges', so a phone, a watch or a knife
//!   with a gently rounded back was found standing on a narrow flat edge (the ContactDB cell
//!   phone: footprint 0.05 on its back against 0.53 on its side; with the diagonal slab 0.86
//!   against 0.65, keypad up). A separate mode, not a change to `AutoUp`, because a model must be
//!   used with the rule it was trained with: the model file stores its mode.
//! - [`PoseMode::AsIs`] keeps the file's +Z up (the paper's behaviour; model files from before
//!   this setting mean this).
//!
//! Commands that run a model can override the choice (`--up`). Yaw (the turn about up) is not
//! fixed: training renders every mesh also turned about up by random angles
//! ([`crate::train::TrainOptions::rotations`]), so the network does not depend on it.

use glam::{DVec2, Quat, Vec3};
use mesh::Mesh;
use serde::{Deserialize, Serialize};

/// How a mesh's up is found before its views are rendered (stored in the model file).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PoseMode {
    /// The file's +Z is up.
    #[default]
    AsIs,
    /// +Z or +Y, whichever the mesh stands on (see the module docs).
    AutoUp,
    /// As `AutoUp`, the ground slab a share of the bounding-box diagonal (see the module docs).
    AutoUpFlat,
}

/// A signed axis of the mesh's file frame that is up.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Up {
    #[serde(rename = "+x")]
    PosX,
    #[serde(rename = "-x")]
    NegX,
    #[serde(rename = "+y")]
    PosY,
    #[serde(rename = "-y")]
    NegY,
    #[serde(rename = "+z")]
    PosZ,
    #[serde(rename = "-z")]
    NegZ,
}

impl Up {
    pub fn vector(self) -> Vec3 {
        match self {
            Up::PosX => Vec3::X,
            Up::NegX => Vec3::NEG_X,
            Up::PosY => Vec3::Y,
            Up::NegY => Vec3::NEG_Y,
            Up::PosZ => Vec3::Z,
            Up::NegZ => Vec3::NEG_Z,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Up::PosX => "+x",
            Up::NegX => "-x",
            Up::PosY => "+y",
            Up::NegY => "-y",
            Up::PosZ => "+z",
            Up::NegZ => "-z",
        }
    }

    /// The rotation that turns this axis to +Z (a quarter or half turn, so axis-aligned meshes
    /// stay axis-aligned).
    pub fn to_z(self) -> Quat {
        use std::f32::consts::{FRAC_PI_2, PI};
        match self {
            Up::PosZ => Quat::IDENTITY,
            Up::NegZ => Quat::from_rotation_x(PI),
            Up::PosY => Quat::from_rotation_x(FRAC_PI_2),
            Up::NegY => Quat::from_rotation_x(-FRAC_PI_2),
            Up::PosX => Quat::from_rotation_y(-FRAC_PI_2),
            Up::NegX => Quat::from_rotation_y(FRAC_PI_2),
        }
    }
}

impl std::str::FromStr for Up {
    type Err = String;
    fn from_str(s: &str) -> Result<Up, String> {
        Ok(match s.to_ascii_lowercase().as_str() {
            "+x" | "x" => Up::PosX,
            "-x" => Up::NegX,
            "+y" | "y" => Up::PosY,
            "-y" => Up::NegY,
            "+z" | "z" => Up::PosZ,
            "-z" => Up::NegZ,
            other => return Err(format!("`{other}`: give +x, -x, +y, -y, +z or -z")),
        })
    }
}

/// Share of the extent along up within which a vertex counts as touching the ground.
pub const FOOTPRINT_SLAB: f32 = 0.02;

/// The footprint score of standing with `up` up: the area of the convex hull of the lowest
/// vertices (those within [`FOOTPRINT_SLAB`] of the extent along up, or with `flat` of the
/// bounding-box diagonal) over the bounding box's cross-section (0 to 1).
pub fn footprint_score(mesh: &Mesh, up: Up, flat: bool) -> f64 {
    let u = up.vector();
    let q = up.to_z();
    let heights: Vec<f32> = mesh.positions.iter().map(|p| p.dot(u)).collect();
    let (lo, hi) = heights
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), &h| {
            (a.min(h), b.max(h))
        });
    // Also when the heights are NaN (no ordering).
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        return 0.0;
    }
    let slab = if flat {
        let b = mesh::bounding_box(&mesh.positions);
        (b.max - b.min).length()
    } else {
        hi - lo
    };
    let cut = lo + FOOTPRINT_SLAB * slab;
    let ground: Vec<DVec2> = mesh
        .positions
        .iter()
        .zip(&heights)
        .filter(|(_, h)| **h <= cut)
        .map(|(p, _)| {
            let r = q * *p;
            DVec2::new(r.x as f64, r.y as f64)
        })
        .collect();
    let all: Vec<DVec2> = mesh
        .positions
        .iter()
        .map(|p| {
            let r = q * *p;
            DVec2::new(r.x as f64, r.y as f64)
        })
        .collect();
    let (min, max) = all.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(a, b), p| (a.min(*p), b.max(*p)),
    );
    let section = (max.x - min.x) * (max.y - min.y);
    if section <= 0.0 {
        return 0.0;
    }
    hull_area(ground) / section
}

/// The area of the convex hull of 2-D points (Andrew's monotone chain).
fn hull_area(mut p: Vec<DVec2>) -> f64 {
    if p.len() < 3 {
        return 0.0;
    }
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    let cross = |o: DVec2, a: DVec2, b: DVec2| (a - o).perp_dot(b - o);
    let mut h: Vec<DVec2> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = h.len();
        let iter: Box<dyn Iterator<Item = &DVec2>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in iter {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
    }
    let n = h.len();
    (0..n)
        .map(|i| h[i].perp_dot(h[(i + 1) % n]))
        .sum::<f64>()
        .abs()
        * 0.5
}

/// The up of a mesh under `mode`, with the scores that chose it (for the CLI to report).
pub fn choose_up(mesh: &Mesh, mode: PoseMode) -> (Up, Vec<(Up, f64)>) {
    match mode {
        PoseMode::AsIs => (Up::PosZ, Vec::new()),
        PoseMode::AutoUp | PoseMode::AutoUpFlat => {
            let flat = mode == PoseMode::AutoUpFlat;
            let scores = vec![
                (Up::PosZ, footprint_score(mesh, Up::PosZ, flat)),
                (Up::PosY, footprint_score(mesh, Up::PosY, flat)),
            ];
            let best = if scores[1].1 > scores[0].1 {
                Up::PosY
            } else {
                Up::PosZ
            };
            (best, scores)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A round "mug" standing on z = 0 with a handle bar on the +x side.
    fn mug() -> Mesh {
        let mut m = crate::synthetic::revolve(
            &[
                (0.0, 0.0),
                (0.0, 30.0),
                (70.0, 30.0),
                (80.0, 15.0),
                (82.0, 0.0),
            ],
            48,
        );
        let mut handle = crate::synthetic::capsule(5.0, 40.0, 8, 12);
        for p in &mut handle.positions {
            *p += Vec3::new(38.0, 0.0, 20.0);
        }
        m.append(&handle);
        m
    }

    #[test]
    fn a_z_up_mug_is_z_up_and_a_y_up_mug_is_y_up() {
        let m = mug();
        assert_eq!(choose_up(&m, PoseMode::AutoUp).0, Up::PosZ);
        let mut y = m.clone();
        let to_y = Up::PosY.to_z().inverse();
        for p in &mut y.positions {
            *p = to_y * *p;
        }
        let (up, scores) = choose_up(&y, PoseMode::AutoUp);
        assert_eq!(up, Up::PosY, "{scores:?}");
        assert_eq!(choose_up(&y, PoseMode::AsIs).0, Up::PosZ);
    }

    #[test]
    fn a_flat_phone_with_a_rounded_back_lies_on_its_back_under_auto_up_flat() {
        // 140 x 70 x 10 mm with its back bulging 2 mm down in the middle (zero at the ends),
        // flat sides: the ContactDB phone's case. AutoUp's slab (2% of each extent) holds only
        // a strip of the back but the whole flat side, so it stands the phone on its side;
        // AutoUpFlat's slab (2% of the diagonal, 3.1 mm) holds the whole back.
        let mut m = crate::synthetic::grid_box(Vec3::new(140.0, 70.0, 10.0), 16);
        for p in &mut m.positions {
            if p.z < -4.99 {
                p.z -= 2.0 * (1.0 - (p.x / 70.0).powi(2));
            }
        }
        let (up, scores) = choose_up(&m, PoseMode::AutoUp);
        assert_eq!(up, Up::PosY, "{scores:?}");
        let (up, scores) = choose_up(&m, PoseMode::AutoUpFlat);
        assert_eq!(up, Up::PosZ, "{scores:?}");
        assert!(scores[0].1 > 0.95 && scores[1].1 < 0.95, "{scores:?}");
        // Objects that stand on a base stand the same way under both.
        for mode in [PoseMode::AutoUp, PoseMode::AutoUpFlat] {
            assert_eq!(choose_up(&mug(), mode).0, Up::PosZ);
        }
    }

    #[test]
    fn to_z_turns_each_axis_to_z() {
        for up in [Up::PosX, Up::NegX, Up::PosY, Up::NegY, Up::PosZ, Up::NegZ] {
            assert!(
                (up.to_z() * up.vector() - Vec3::Z).length() < 1e-6,
                "{up:?}"
            );
            assert_eq!(up.name().parse::<Up>().unwrap(), up);
        }
    }

    #[test]
    fn hull_area_of_a_square_with_inner_points() {
        let p = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(0.0, 2.0),
            DVec2::new(1.0, 1.0),
        ];
        assert!((hull_area(p) - 4.0).abs() < 1e-12);
    }
}
