//! Blending each vertex's saliency with its one-ring neighbours (paper section 5: "We also blend
//! the saliency values by blending each vertex's value with those of its neighbors").
//!
//! The paper gives no weights; here one iteration replaces each value by
//! `(1 - w) * own + w * mean(neighbours)` with `w = neighbour_weight` (default 0.5), repeated
//! `iterations` times (default 2). Vertices without neighbours keep their value.
//!
//! How far the blend reaches can instead be given as a distance, `radius`, a share of the
//! mesh's bounding-box diagonal (so it means the same on a coarse and a fine mesh of one shape).
//! One pass moves a value to a neighbour with weight `w`, as one step of a random walk that
//! stays with probability `1 - w`; on a mesh of mean edge length `h` its spread grows by `w h²`
//! (mean squared distance) per pass, so `k` passes spread a value over a root-mean-square
//! distance `h √(k w)`. A radius `r` therefore takes `k = ⌈(r · diagonal / h)² / w⌉` passes (at
//! most [`MAX_PASSES`]). The paper blends "with the neighbors"; how much is not said, so the
//! radius is a setting, chosen for the shipped profiles by held-out error (README).
//!
//! A wide blend also carries values across creases: round the rim of a thin wall, from the
//! outside of a lamp shade to its inside, or from a lamp's arm over the base's edge onto its
//! underside, which a person grasps far less. With [`Crease`] set, the result is a mix of the
//! plain blend and a *crease-stopped* one, in which each neighbour's pull is weighted by how
//! parallel the two vertex normals are: 1 for parallel normals, falling linearly in the cosine
//! to 0 at `angle_deg` apart and beyond (a vertex without a normal pulls and is pulled fully).
//! The crease-stopped passes spread a value no farther than the plain ones (every weight is at
//! most 1), so the same pass count is used. Neither the mix nor the angle is in the paper; both
//! were chosen for the grasp profile on the held-out fifth and checked by Table 1 (README).

use mesh::Mesh;
use mesh::normals::vertex_normals;
use mesh::topology::{Edges, Rows, vertex_rings};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// One-ring blending settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BlendOptions {
    /// Blending passes (0 turns blending off).
    pub iterations: u32,
    /// Weight of the neighbours' mean in each pass, in [0, 1].
    pub neighbour_weight: f32,
    /// When set, the passes are those that spread a value over this root-mean-square distance,
    /// as a share of the bounding-box diagonal (see the module documentation); `iterations`
    /// is then not used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f32>,
    /// When set, the result mixes in a blend that stops at creases (see the module
    /// documentation); none by default, and files without it keep their bytes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crease: Option<Crease>,
}

/// Crease-stopped blending, mixed into the plain blend.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Crease {
    /// Neighbours whose vertex normals are this many degrees apart or more do not pull on each
    /// other; closer, the pull falls linearly in the cosine from 1 (parallel) to 0. In (0, 180].
    pub angle_deg: f32,
    /// The crease-stopped blend's share of the result, in [0, 1]; the plain blend has the rest.
    pub share: f32,
}

impl Crease {
    /// What the grasp profile uses: 30 degrees, half and half.
    pub const PROFILE: Crease = Crease {
        angle_deg: 30.0,
        share: 0.5,
    };

    /// Whether the numbers are in range (an error message that says which is not, otherwise).
    pub fn check(&self) -> Result<(), String> {
        if !(self.angle_deg > 0.0 && self.angle_deg <= 180.0) {
            return Err(format!(
                "crease angle {}: give degrees in (0, 180]",
                self.angle_deg
            ));
        }
        if !(0.0..=1.0).contains(&self.share) {
            return Err(format!(
                "crease share {}: give a number in [0, 1]",
                self.share
            ));
        }
        Ok(())
    }
}

/// The most passes a radius may take (a radius this wide has blurred every part into its
/// neighbours long before).
pub const MAX_PASSES: u32 = 4000;

impl BlendOptions {
    /// Whether the numbers are in range (an error message that says which is not, otherwise):
    /// at most [`MAX_PASSES`] passes (more would run for hours and change nothing: the map has
    /// long been one value per connected piece), a weight in [0, 1], a radius of 0 or more.
    pub fn check(&self) -> Result<(), String> {
        if self.iterations > MAX_PASSES {
            return Err(format!(
                "{} blending passes: give at most {MAX_PASSES} (far fewer blur every part into its neighbours already)",
                self.iterations
            ));
        }
        if !(0.0..=1.0).contains(&self.neighbour_weight) {
            return Err(format!(
                "neighbour weight {}: give a number in [0, 1]",
                self.neighbour_weight
            ));
        }
        if let Some(r) = self.radius
            && !(r >= 0.0 && r.is_finite())
        {
            return Err(format!(
                "blend radius {r}: give a share of the bounding-box diagonal, 0 or more (0.08 is 8%)"
            ));
        }
        match self.crease {
            Some(c) => c.check(),
            None => Ok(()),
        }
    }

    /// The passes these settings make on `mesh` (`iterations`, or those its radius takes).
    pub fn passes(&self, mesh: &Mesh) -> u32 {
        if self.radius.is_none() {
            return self.iterations;
        }
        self.passes_over(mesh, &Edges::build(&mesh.faces))
    }

    /// [`BlendOptions::passes`] with the mesh's edge table at hand.
    fn passes_over(&self, mesh: &Mesh, edges: &Edges) -> u32 {
        let Some(r) = self.radius else {
            return self.iterations;
        };
        let w = self.neighbour_weight.clamp(0.0, 1.0) as f64;
        if r.is_nan() || r <= 0.0 || w == 0.0 || mesh.faces.is_empty() {
            return 0;
        }
        let p = &mesh.positions;
        let (mut sum, mut n) = (0.0f64, 0usize);
        for e in &edges.edges {
            if e[0] != e[1] {
                sum += p[e[0] as usize].distance(p[e[1] as usize]) as f64;
                n += 1;
            }
        }
        let h = sum / n.max(1) as f64;
        let diagonal = mesh::bounding_box(p).size().length() as f64;
        if h.is_nan() || h <= 0.0 || !diagonal.is_finite() {
            return 0;
        }
        let k = (r as f64 * diagonal / h).powi(2) / w;
        k.ceil().min(MAX_PASSES as f64) as u32
    }
}

impl Default for BlendOptions {
    fn default() -> BlendOptions {
        BlendOptions {
            iterations: 2,
            neighbour_weight: 0.5,
            radius: None,
            crease: None,
        }
    }
}

/// Blends per-vertex `values` over the mesh's one-rings.
pub fn blend_one_ring(mesh: &Mesh, values: &[f32], options: &BlendOptions) -> Vec<f32> {
    if values.is_empty() || (options.radius.is_none() && options.iterations == 0) {
        return values.to_vec();
    }
    let edges = Edges::build(&mesh.faces);
    let passes = options.passes_over(mesh, &edges);
    if passes == 0 {
        return values.to_vec();
    }
    let rings = vertex_rings(mesh.positions.len(), &edges);
    let w = options.neighbour_weight.clamp(0.0, 1.0) as f64;
    let plain = diffuse(values, &rings, None, w, passes);
    let Some(crease) = options.crease.filter(|c| c.share > 0.0) else {
        return plain;
    };
    let pulls = crease_pulls(mesh, &rings, crease.angle_deg);
    let stopped = diffuse(values, &rings, Some(&pulls), w, passes);
    let share = crease.share.clamp(0.0, 1.0);
    plain
        .iter()
        .zip(&stopped)
        .map(|(&p, &c)| (1.0 - share) * p + share * c)
        .collect()
}

/// Each one-ring neighbour's pull (aligned with `rings.values`): 1 for parallel vertex normals,
/// falling linearly in the cosine to 0 at `angle_deg` apart; 1 where either normal is missing.
/// Never NaN, even for an angle so small that the cosine rounds to 1.
fn crease_pulls(mesh: &Mesh, rings: &Rows, angle_deg: f32) -> Vec<f32> {
    let normals = vertex_normals(mesh);
    let floor = (angle_deg.clamp(f32::MIN_POSITIVE, 180.0) as f64)
        .to_radians()
        .cos();
    let mut pulls = vec![0.0f32; rings.value_count()];
    for v in 0..normals.len() {
        for (pull, &u) in pulls[rings.span(v)].iter_mut().zip(rings.row(v)) {
            let (a, b) = (normals[v], normals[u as usize]);
            let d = a.dot(b) as f64;
            *pull = if a == glam::Vec3::ZERO || b == glam::Vec3::ZERO || d >= 1.0 {
                1.0
            } else if d <= floor {
                0.0
            } else {
                ((d - floor) / (1.0 - floor)) as f32
            };
        }
    }
    pulls
}

/// `passes` passes of `value + w * mean over the ring of pull * (neighbour - value)`, pulls 1
/// when none are given (then each pass is `(1 - w) * own + w * mean(neighbours)`).
fn diffuse(values: &[f32], rings: &Rows, pulls: Option<&[f32]>, w: f64, passes: u32) -> Vec<f32> {
    let mut cur = values.to_vec();
    let mut next = vec![0.0f32; cur.len()];
    for _ in 0..passes {
        next.par_iter_mut().enumerate().for_each(|(v, out)| {
            let ring = rings.row(v);
            *out = if ring.is_empty() {
                cur[v]
            } else if let Some(pulls) = pulls {
                let own = cur[v] as f64;
                let pull: f64 = ring
                    .iter()
                    .zip(&pulls[rings.span(v)])
                    .map(|(&u, &p)| p as f64 * (cur[u as usize] as f64 - own))
                    .sum();
                (own + w * pull / ring.len() as f64) as f32
            } else {
                let mean =
                    ring.iter().map(|&u| cur[u as usize] as f64).sum::<f64>() / ring.len() as f64;
                ((1.0 - w) * cur[v] as f64 + w * mean) as f32
            };
        });
        std::mem::swap(&mut cur, &mut next);
    }
    cur
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blending_smooths_a_spike_and_keeps_the_mean_of_a_regular_mesh() {
        let m = testmeshes::icosphere(glam::Vec3::ZERO, 1.0, 2);
        let mut v = vec![0.0f32; m.positions.len()];
        v[0] = 1.0;
        let b = blend_one_ring(&m, &v, &BlendOptions::default());
        assert!(b[0] < 0.5 && b[0] > 0.0);
        let rings = vertex_rings(m.positions.len(), &Edges::build(&m.faces));
        for &u in rings.row(0) {
            assert!(b[u as usize] > 0.0);
        }
        // A constant stays constant.
        let c = blend_one_ring(&m, &vec![0.25; m.positions.len()], &BlendOptions::default());
        assert!(c.iter().all(|&x| (x - 0.25).abs() < 1e-7));
        // No blending leaves values alone.
        let o = BlendOptions {
            iterations: 0,
            ..BlendOptions::default()
        };
        assert_eq!(blend_one_ring(&m, &v, &o), v);
    }

    /// A radius spreads a point's value over that root-mean-square distance, on a coarse and a
    /// fine mesh of one shape alike (with edges a quarter as long, the fine mesh takes about 16
    /// times the passes; a fixed pass count would reach a quarter as far).
    #[test]
    fn a_radius_spreads_a_value_as_far_on_a_fine_mesh_as_on_a_coarse_one() {
        let radius = 0.1f32;
        let options = BlendOptions {
            radius: Some(radius),
            ..BlendOptions::default()
        };
        let mut spreads = Vec::new();
        let mut passes = Vec::new();
        for levels in [3, 5] {
            let m = testmeshes::icosphere(glam::Vec3::ZERO, 10.0, levels);
            let diagonal = mesh::bounding_box(&m.positions).size().length();
            let mut v = vec![0.0f32; m.positions.len()];
            v[0] = 1.0;
            let b = blend_one_ring(&m, &v, &options);
            let (mut mass, mut second) = (0.0f64, 0.0f64);
            for (p, &x) in m.positions.iter().zip(&b) {
                mass += x as f64;
                second += x as f64 * p.distance_squared(m.positions[0]) as f64;
            }
            let rms = (second / mass).sqrt() / diagonal as f64;
            assert!(
                (rms - radius as f64).abs() < 0.15 * radius as f64,
                "level {levels}: spread {rms:.4} of the diagonal, asked {radius}"
            );
            spreads.push(rms);
            passes.push(options.passes(&m));
        }
        let ratio = passes[1] as f64 / passes[0] as f64;
        assert!((12.0..20.0).contains(&ratio), "passes {passes:?}");
        assert!(
            (spreads[0] - spreads[1]).abs() < 0.05 * radius as f64,
            "{spreads:?}"
        );
        // No radius: the pass count; a zero radius: no blending.
        let m = testmeshes::icosphere(glam::Vec3::ZERO, 10.0, 2);
        assert_eq!(BlendOptions::default().passes(&m), 2);
        let zero = BlendOptions {
            radius: Some(0.0),
            ..BlendOptions::default()
        };
        assert_eq!(zero.passes(&m), 0);
    }

    fn slab() -> (Mesh, Vec<f32>) {
        // A thin plate, 100 x 100 x 2 mm: 1 on its top, 0 on its underside, 0.5 round its edge.
        let m = testmeshes::cuboid(glam::Vec3::ZERO, glam::Vec3::new(100.0, 100.0, 2.0), 16);
        let v = m
            .positions
            .iter()
            .map(|p| {
                if p.z > 1.99 {
                    1.0
                } else if p.z < 0.01 {
                    0.0
                } else {
                    0.5
                }
            })
            .collect();
        (m, v)
    }

    fn mean_where(m: &Mesh, v: &[f32], keep: impl Fn(glam::Vec3) -> bool) -> f64 {
        let picked: Vec<f64> = m
            .positions
            .iter()
            .zip(v)
            .filter(|(p, _)| keep(**p))
            .map(|(_, &x)| x as f64)
            .collect();
        picked.iter().sum::<f64>() / picked.len() as f64
    }

    /// What the crease blend is for: a wide plain blend runs a plate's top round its thin edge
    /// onto its underside until the two are alike; stopped at the creases, the top keeps its
    /// value, and the mix lies between.
    #[test]
    fn a_crease_keeps_the_two_sides_of_a_thin_plate_apart() {
        let (m, v) = slab();
        let plain = BlendOptions {
            radius: Some(0.5),
            ..BlendOptions::default()
        };
        let with = |share| BlendOptions {
            crease: Some(Crease {
                angle_deg: 30.0,
                share,
            }),
            ..plain
        };
        let gap = |b: &[f32]| {
            mean_where(&m, b, |p| p.z > 1.99 && p.x > 5.0 && p.x < 95.0)
                - mean_where(&m, b, |p| p.z < 0.01 && p.x > 5.0 && p.x < 95.0)
        };
        let p = blend_one_ring(&m, &v, &plain);
        let stopped = blend_one_ring(&m, &v, &with(1.0));
        let mixed = blend_one_ring(&m, &v, &with(0.5));
        assert!(gap(&p) < 0.3, "plain gap {}", gap(&p));
        assert!(gap(&stopped) > 0.95, "stopped gap {}", gap(&stopped));
        assert!(
            (gap(&mixed) - 0.5 * (gap(&p) + gap(&stopped))).abs() < 1e-4,
            "the mix is the mean of the two"
        );
        // A share of 0 is the plain blend, bit for bit.
        assert_eq!(blend_one_ring(&m, &v, &with(0.0)), p);
        // A constant stays constant.
        let c = blend_one_ring(&m, &vec![0.25; v.len()], &with(1.0));
        assert!(c.iter().all(|&x| (x - 0.25).abs() < 1e-6));
    }

    /// On a smooth surface nothing is a crease: the crease blend is the plain blend, nearly.
    #[test]
    fn a_crease_changes_little_on_a_smooth_surface() {
        let m = testmeshes::icosphere(glam::Vec3::ZERO, 10.0, 4);
        let v = testmeshes::height_along_longest_axis(&m);
        let plain = BlendOptions {
            radius: Some(0.1),
            ..BlendOptions::default()
        };
        let creased = BlendOptions {
            crease: Some(Crease {
                angle_deg: 60.0,
                share: 1.0,
            }),
            ..plain
        };
        let a = blend_one_ring(&m, &v, &plain);
        let b = blend_one_ring(&m, &v, &creased);
        let worst = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0f32, f32::max);
        assert!(worst < 0.02, "largest difference {worst}");
        assert!(
            a.iter().zip(&v).any(|(x, y)| (x - y).abs() > 0.01),
            "the blend does blend"
        );
    }

    /// An angle so small that its cosine rounds to 1 passes the range check: every pull is then
    /// 0 or 1, never NaN, and the map stays finite.
    #[test]
    fn a_tiny_crease_angle_gives_a_finite_map() {
        let (m, v) = slab();
        let tiny = Crease {
            angle_deg: 1e-20,
            share: 1.0,
        };
        assert!(tiny.check().is_ok());
        let b = blend_one_ring(
            &m,
            &v,
            &BlendOptions {
                radius: Some(0.2),
                crease: Some(tiny),
                ..BlendOptions::default()
            },
        );
        assert!(b.iter().all(|x| x.is_finite()));
    }

    #[test]
    fn crease_settings_out_of_range_are_refused() {
        for (angle_deg, share) in [
            (0.0, 0.5),
            (181.0, 0.5),
            (f32::NAN, 0.5),
            (30.0, -0.1),
            (30.0, f32::NAN),
        ] {
            let e = Crease { angle_deg, share }.check().unwrap_err();
            assert!(e.contains("crease"), "{e}");
        }
        assert!(Crease::PROFILE.check().is_ok());
    }
}
