//! The deep-ranking network (paper section 4.2, figure 3): fully connected, tanh hidden layers and
//! a sigmoid output, mapping a depth patch x to the saliency y = h(x) of its centre.
//!
//! The activations follow from the paper's deltas: equation 4's `y (1 - y)` is the derivative of
//! a sigmoid output and equation 5's `1 - a^2` that of tanh. Layer sizes are a setting; the
//! default is 225-100-100-50-20-1. The paper prints only the first layer's size (225 inputs, 100
//! nodes, figure 3) and says the network has 6 layers; the later widths are this project's choice.
//! Weights and biases start from N(0, 0.1) (section 5), drawn from a seeded ChaCha generator.
//!
//! Forward and backward propagation run on a whole batch at once as matrix products
//! ([`crate::matmul`]). Weights are stored row-major, out x in: `W[i][j]` connects input j to
//! node i, the paper's `w_ij`.

use crate::matmul;
use crate::real::Real;
use rand::SeedableRng;
use rand_chacha::ChaCha20Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

/// One fully connected layer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Layer<T = f32> {
    /// out x in, row-major.
    pub weights: Vec<T>,
    pub biases: Vec<T>,
}

/// A fully connected network. `sizes[0]` is the input size and the last size is 1.
#[derive(Clone, Debug, PartialEq)]
pub struct Network<T = f32> {
    pub sizes: Vec<usize>,
    pub layers: Vec<Layer<T>>,
}

/// The default layer sizes.
pub const DEFAULT_SIZES: [usize; 6] = [225, 100, 100, 50, 20, 1];

impl Network<f32> {
    /// A network with weights and biases drawn from N(0, `std`) by a ChaCha20 generator seeded
    /// with `seed`, layer by layer, weights (row by row) before biases.
    pub fn init(sizes: &[usize], std: f32, seed: u64) -> Network<f32> {
        let mut rng = ChaCha20Rng::seed_from_u64(seed);
        let normal = Normal::new(0.0f64, std as f64).expect("a finite, non-negative std");
        let layers = sizes
            .windows(2)
            .map(|w| {
                let (i, o) = (w[0], w[1]);
                let weights = (0..o * i).map(|_| normal.sample(&mut rng) as f32).collect();
                let biases = (0..o).map(|_| normal.sample(&mut rng) as f32).collect();
                Layer { weights, biases }
            })
            .collect();
        Network {
            sizes: sizes.to_vec(),
            layers,
        }
    }
}

impl<T: Real> Network<T> {
    /// A network of the same shape with every parameter zero (a gradient accumulator).
    pub fn zeros_like(&self) -> Network<T> {
        Network {
            sizes: self.sizes.clone(),
            layers: self
                .layers
                .iter()
                .map(|l| Layer {
                    weights: vec![T::ZERO; l.weights.len()],
                    biases: vec![T::ZERO; l.biases.len()],
                })
                .collect(),
        }
    }

    /// The same network in another float type.
    pub fn cast<U: Real>(&self) -> Network<U> {
        let c = |v: &Vec<T>| v.iter().map(|x| U::from_f64(x.to_f64())).collect();
        Network {
            sizes: self.sizes.clone(),
            layers: self
                .layers
                .iter()
                .map(|l| Layer {
                    weights: c(&l.weights),
                    biases: c(&l.biases),
                })
                .collect(),
        }
    }

    pub fn inputs(&self) -> usize {
        self.sizes[0]
    }

    /// Weights and biases in all.
    pub fn parameter_count(&self) -> usize {
        self.layers
            .iter()
            .map(|l| l.weights.len() + l.biases.len())
            .sum()
    }

    /// Floating-point operations of one forward pass of one patch (a multiply-add counts 2).
    pub fn forward_flops(&self) -> u64 {
        self.sizes
            .windows(2)
            .map(|w| 2 * (w[0] * w[1]) as u64)
            .sum()
    }

    /// Floating-point operations of one backward pass of one patch (weight gradients for every
    /// layer, input gradients for all but the first).
    pub fn backward_flops(&self) -> u64 {
        self.sizes
            .windows(2)
            .enumerate()
            .map(|(l, w)| {
                let p = 2 * (w[0] * w[1]) as u64;
                if l == 0 { p } else { 2 * p }
            })
            .sum()
    }

    /// Applies `f` to every parameter with the matching parameter of `other`.
    pub fn zip_apply(&mut self, other: &Network<T>, mut f: impl FnMut(&mut T, T)) {
        for (a, b) in self.layers.iter_mut().zip(&other.layers) {
            for (x, &y) in a.weights.iter_mut().zip(&b.weights) {
                f(x, y);
            }
            for (x, &y) in a.biases.iter_mut().zip(&b.biases) {
                f(x, y);
            }
        }
    }

    /// (1/2) ||W||^2 over the weights (not the biases), the regulariser of equation 1.
    pub fn half_weight_norm2(&self) -> f64 {
        0.5 * self
            .layers
            .iter()
            .flat_map(|l| &l.weights)
            .map(|w| w.to_f64() * w.to_f64())
            .sum::<f64>()
    }

    /// Checks the shapes; the message says what is wrong.
    pub fn check_shape(&self) -> Result<(), String> {
        if self.sizes.len() < 2 {
            return Err(format!(
                "{} layer sizes: give at least an input and an output size",
                self.sizes.len()
            ));
        }
        if self.sizes.contains(&0) {
            return Err(format!("a layer size is 0 in {:?}", self.sizes));
        }
        if *self.sizes.last().unwrap() != 1 {
            return Err(format!(
                "the last layer has {} nodes; the network outputs one saliency value, so it must be 1",
                self.sizes.last().unwrap()
            ));
        }
        if self.layers.len() != self.sizes.len() - 1 {
            return Err(format!(
                "{} layer sizes need {} layers of weights, found {}",
                self.sizes.len(),
                self.sizes.len() - 1,
                self.layers.len()
            ));
        }
        for (l, (layer, w)) in self.layers.iter().zip(self.sizes.windows(2)).enumerate() {
            if layer.weights.len() != w[0] * w[1] || layer.biases.len() != w[1] {
                return Err(format!(
                    "layer {} ({} -> {}) needs {} weights and {} biases, found {} and {}",
                    l + 1,
                    w[0],
                    w[1],
                    w[0] * w[1],
                    w[1],
                    layer.weights.len(),
                    layer.biases.len()
                ));
            }
        }
        Ok(())
    }
}

/// Buffers for one batch's forward and backward passes, reused between batches.
#[derive(Clone, Debug, Default)]
pub struct Workspace<T> {
    /// Activations a^(l) of layers 1..=L, each rows x size.
    acts: Vec<Vec<T>>,
    rows: usize,
    // Compacted copies for the rows that need a backward pass.
    active: Vec<usize>,
    c_input: Vec<T>,
    c_acts: Vec<Vec<T>>,
    delta: Vec<T>,
    delta_prev: Vec<T>,
}

impl<T: Real> Workspace<T> {
    pub fn new() -> Workspace<T> {
        Workspace {
            acts: Vec::new(),
            rows: 0,
            active: Vec::new(),
            c_input: Vec::new(),
            c_acts: Vec::new(),
            delta: Vec::new(),
            delta_prev: Vec::new(),
        }
    }

    /// The outputs y of the last forward pass.
    pub fn outputs(&self) -> &[T] {
        match self.acts.last() {
            Some(a) => &a[..self.rows],
            None => &[],
        }
    }
}

fn resize<T: Real>(v: &mut Vec<T>, n: usize) {
    if v.len() < n {
        v.resize(n, T::ZERO);
    }
}

/// Forward propagation of `rows` patches (`input` is rows x inputs, row-major); the outputs are
/// in `ws.outputs()`.
pub fn forward<T: Real>(net: &Network<T>, input: &[T], rows: usize, ws: &mut Workspace<T>) {
    let depth = net.layers.len();
    ws.acts.resize_with(depth, Vec::new);
    ws.rows = rows;
    for l in 0..depth {
        let (inp, out) = (net.sizes[l], net.sizes[l + 1]);
        let (before, after) = ws.acts.split_at_mut(l);
        let a = &mut after[0];
        resize(a, rows * out);
        let prev: &[T] = if l == 0 { input } else { &before[l - 1] };
        matmul::a_bt(rows, out, inp, prev, &net.layers[l].weights, a, false);
        let b = &net.layers[l].biases;
        let last = l + 1 == depth;
        for row in a[..rows * out].chunks_exact_mut(out) {
            if last {
                for (z, &bi) in row.iter_mut().zip(b) {
                    *z = (*z + bi).sigmoid();
                }
            } else {
                for (z, &bi) in row.iter_mut().zip(b) {
                    *z = (*z + bi).tanh_act();
                }
            }
        }
    }
}

/// Backward propagation after [`forward`] on the same `input`: adds to `grad` the gradient of
/// sum_r g[r] * y[r] with respect to every weight and bias (equations 6 and 9 without the
/// regulariser, which the caller adds once per batch). Rows with g[r] = 0 (pairs past the
/// margin, paper equation 7) are skipped: only the others are gathered and propagated.
pub fn backward<T: Real>(
    net: &Network<T>,
    input: &[T],
    g: &[T],
    ws: &mut Workspace<T>,
    grad: &mut Network<T>,
) {
    let Workspace {
        acts,
        rows,
        active,
        c_input,
        c_acts,
        delta,
        delta_prev,
    } = ws;
    let rows = *rows;
    let depth = net.layers.len();
    active.clear();
    active.extend((0..rows).filter(|&r| g[r] != T::ZERO));
    let m = active.len();
    if m == 0 {
        return;
    }
    let compact = m < rows;
    if compact {
        let n0 = net.sizes[0];
        resize(c_input, m * n0);
        for (k, &r) in active.iter().enumerate() {
            c_input[k * n0..(k + 1) * n0].copy_from_slice(&input[r * n0..(r + 1) * n0]);
        }
        c_acts.resize_with(depth, Vec::new);
        for l in 0..depth {
            let s = net.sizes[l + 1];
            resize(&mut c_acts[l], m * s);
            for (k, &r) in active.iter().enumerate() {
                c_acts[l][k * s..(k + 1) * s].copy_from_slice(&acts[l][r * s..(r + 1) * s]);
            }
        }
    }
    let (x, acts): (&[T], &[Vec<T>]) = if compact {
        (c_input, c_acts)
    } else {
        (input, acts)
    };
    // Output delta (equation 4, times dL/dy): g * y (1 - y).
    resize(delta, m);
    let y = &acts[depth - 1];
    for k in 0..m {
        let gk = g[active[k]];
        delta[k] = gk * y[k] * (T::ONE - y[k]);
    }
    for l in (0..depth).rev() {
        let (inp, out) = (net.sizes[l], net.sizes[l + 1]);
        let prev: &[T] = if l == 0 { x } else { &acts[l - 1] };
        // dW (out x in) += delta^T (out x m) * a^(l-1) (m x in).
        matmul::at_b(out, inp, m, delta, prev, &mut grad.layers[l].weights, true);
        let gb = &mut grad.layers[l].biases;
        for row in delta[..m * out].chunks_exact(out) {
            for (b, &d) in gb.iter_mut().zip(row) {
                *b += d;
            }
        }
        if l > 0 {
            // Equation 5: delta^(l-1) = (delta^(l) W^(l)) * (1 - a^2).
            resize(delta_prev, m * inp);
            matmul::a_b(m, inp, out, delta, &net.layers[l].weights, delta_prev);
            for (d, &a) in delta_prev[..m * inp].iter_mut().zip(&prev[..m * inp]) {
                *d *= T::ONE - a * a;
            }
            std::mem::swap(delta, delta_prev);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn init_is_seeded_and_has_the_paper_spread() {
        let a = Network::init(&DEFAULT_SIZES, 0.1, 7);
        let b = Network::init(&DEFAULT_SIZES, 0.1, 7);
        let c = Network::init(&DEFAULT_SIZES, 0.1, 8);
        assert_eq!(a, b);
        assert_ne!(a.layers[0].weights, c.layers[0].weights);
        assert_eq!(
            a.parameter_count(),
            225 * 100 + 100 + 100 * 100 + 100 + 100 * 50 + 50 + 50 * 20 + 20 + 21
        );
        let w = &a.layers[0].weights;
        let mean = w.iter().map(|&x| x as f64).sum::<f64>() / w.len() as f64;
        let sd =
            (w.iter().map(|&x| (x as f64 - mean).powi(2)).sum::<f64>() / w.len() as f64).sqrt();
        assert!(
            mean.abs() < 0.005 && (sd - 0.1).abs() < 0.005,
            "{mean} {sd}"
        );
        a.check_shape().unwrap();
    }

    #[test]
    fn batched_forward_matches_one_patch_at_a_time() {
        let net = Network::init(&[9, 5, 3, 1], 0.5, 1).cast::<f64>();
        let x: Vec<f64> = (0..4 * 9)
            .map(|i| ((i * 37 % 11) as f64 - 5.0) / 5.0)
            .collect();
        let mut ws = Workspace::new();
        forward(&net, &x, 4, &mut ws);
        let batched = ws.outputs().to_vec();
        for r in 0..4 {
            // A plain loop over the layers.
            let mut a: Vec<f64> = x[r * 9..(r + 1) * 9].to_vec();
            for (l, layer) in net.layers.iter().enumerate() {
                let (i, o) = (net.sizes[l], net.sizes[l + 1]);
                a = (0..o)
                    .map(|k| {
                        let z: f64 = (0..i).map(|j| layer.weights[k * i + j] * a[j]).sum::<f64>()
                            + layer.biases[k];
                        if l + 1 == net.layers.len() {
                            1.0 / (1.0 + (-z).exp())
                        } else {
                            z.tanh()
                        }
                    })
                    .collect();
            }
            assert!((a[0] - batched[r]).abs() < 1e-12);
        }
    }

    #[test]
    fn shape_errors_say_what_is_wrong() {
        let mut n = Network::init(&[4, 2, 1], 0.1, 0);
        n.layers[1].weights.pop();
        assert!(n.check_shape().unwrap_err().contains("layer 2"));
        let n = Network::init(&[4, 2, 2], 0.1, 0);
        assert!(n.check_shape().unwrap_err().contains("must be 1"));
    }
}
