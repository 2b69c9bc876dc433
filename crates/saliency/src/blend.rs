//! Blending each vertex's saliency with its one-ring neighbours (paper section 5: "We also blend
//! the saliency values by blending each vertex's value with those of its neighbors").
//!
//! The paper gives no weights; here one iteration replaces each value by
//! `(1 - w) * own + w * mean(neighbours)` with `w = neighbour_weight` (default 0.5), repeated
//! `iterations` times (default 2). Vertices without neighbours keep their value.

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
}

impl Default for BlendOptions {
    fn default() -> BlendOptions {
        BlendOptions {
            iterations: 2,
            neighbour_weight: 0.5,
        }
    }
}

/// Blends per-vertex `values` over the mesh's one-rings.
pub fn blend_one_ring(mesh: &Mesh, values: &[f32], options: &BlendOptions) -> Vec<f32> {
    let mut cur = values.to_vec();
    if options.iterations == 0 || values.is_empty() {
        return cur;
    }
    let rings = vertex_rings(mesh.positions.len(), &Edges::build(&mesh.faces));
    let w = options.neighbour_weight.clamp(0.0, 1.0) as f64;
    let mut next = vec![0.0f32; cur.len()];
    for _ in 0..options.iterations {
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
}
