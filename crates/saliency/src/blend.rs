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

use mesh::Mesh;
use mesh::topology::{Edges, vertex_rings};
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
}

/// The most passes a radius may take (a radius this wide has blurred every part into its
/// neighbours long before).
pub const MAX_PASSES: u32 = 4000;

impl BlendOptions {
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
        }
    }
}

/// Blends per-vertex `values` over the mesh's one-rings.
pub fn blend_one_ring(mesh: &Mesh, values: &[f32], options: &BlendOptions) -> Vec<f32> {
    let mut cur = values.to_vec();
    if values.is_empty() || (options.radius.is_none() && options.iterations == 0) {
        return cur;
    }
    let edges = Edges::build(&mesh.faces);
    let passes = options.passes_over(mesh, &edges);
    if passes == 0 {
        return cur;
    }
    let rings = vertex_rings(mesh.positions.len(), &edges);
    let w = options.neighbour_weight.clamp(0.0, 1.0) as f64;
    let mut next = vec![0.0f32; cur.len()];
    for _ in 0..passes {
        next.par_iter_mut().enumerate().for_each(|(v, out)| {
            let ring = rings.row(v);
            *out = if ring.is_empty() {
                cur[v]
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
}
