//! The ranking loss and its gradient (paper section 4.2, equations 1 to 9):
//!
//! L(W, b) = (1/2) ||W||^2 + C / |I| sum_I max(0, margin - (yA - yB))^2 + C / |E| sum_E (yC - yD)^2
//!
//! with C = 1000 and margin 1 by default (both settings). The derivative with respect to each
//! output is formed here; [`crate::network::backward`] carries it through the layers, which with
//! the `y (1 - y)` and `1 - a^2` deltas is exactly equations 6 and 9. An inequality pair with
//! `yA - yB >= margin` has chk = 0 (equation 7) and contributes nothing: its rows get a zero
//! output gradient and skip the backward pass.
//!
//! Note on the paper's defaults: with a sigmoid output both values lie in (0, 1), so `yA - yB < 1`
//! always and with margin 1 no pair ever passes the margin (only saturated outputs do); the loss
//! keeps pulling every labelled pair apart. A smaller margin (for example 0.5) stops pushing pairs
//! that are already well separated, and then the skip saves real work.
//!
//! A batch is laid out as rows 2p (the first vertex, A or C) and 2p + 1 (the second, B or D) for
//! pair p. Each pair carries a weight: for the whole training set that is C / |I| or C / |E|; for a
//! batch of B pairs drawn from N, training uses C N / (B |I|) and C N / (B |E|), so that the
//! batch loss is an unbiased estimate of the full loss.

use crate::network::{Network, Workspace, backward, forward};
use crate::real::Real;
use rankings::Relation;
use serde::{Deserialize, Serialize};

/// The loss settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LossOptions {
    /// C_param (default 1000, the paper's choice).
    pub c: f32,
    /// The margin of the inequality loss max(0, margin - t)^2 (default 1, the paper's).
    pub margin: f32,
}

impl Default for LossOptions {
    fn default() -> LossOptions {
        LossOptions {
            c: 1000.0,
            margin: 1.0,
        }
    }
}

/// What a batch's pairs did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairStats {
    /// The data terms of the loss (without the regulariser).
    pub data_loss: f64,
    /// Inequality pairs in the batch.
    pub inequalities: usize,
    /// Inequality pairs ranked wrong or tied (yA <= yB).
    pub wrong: usize,
    /// Inequality pairs past the margin (no backward pass).
    pub past_margin: usize,
}

impl PairStats {
    pub fn add(&mut self, o: &PairStats) {
        self.data_loss += o.data_loss;
        self.inequalities += o.inequalities;
        self.wrong += o.wrong;
        self.past_margin += o.past_margin;
    }
}

/// The loss of each pair and the derivative dL/dy of every row (written to `g`, rows 2p and
/// 2p + 1 per pair). `weights` are the per-kind pair weights (more, same).
pub fn output_gradients<T: Real>(
    y: &[T],
    relations: &[Relation],
    weights: (T, T),
    margin: T,
    g: &mut [T],
) -> PairStats {
    let mut s = PairStats::default();
    let two = T::from_f64(2.0);
    for (p, rel) in relations.iter().enumerate() {
        let (a, b) = (2 * p, 2 * p + 1);
        let t = y[a] - y[b];
        match rel {
            Relation::More => {
                s.inequalities += 1;
                if t <= T::ZERO {
                    s.wrong += 1;
                }
                let h = margin - t;
                if h > T::ZERO {
                    let w = weights.0;
                    s.data_loss += (w * h * h).to_f64();
                    // chk = -1: dL/dyA = -2 w h, dL/dyB = +2 w h.
                    g[a] = -(two * w * h);
                    g[b] = two * w * h;
                } else {
                    s.past_margin += 1;
                    g[a] = T::ZERO;
                    g[b] = T::ZERO;
                }
            }
            Relation::Same => {
                let w = weights.1;
                s.data_loss += (w * t * t).to_f64();
                g[a] = two * w * t;
                g[b] = -(two * w * t);
            }
        }
    }
    s
}

/// Forward and backward over one batch: adds the data terms' gradient to `grad` and returns
/// the pair statistics. `input` holds `2 * relations.len()` patches.
pub fn batch_gradient<T: Real>(
    net: &Network<T>,
    input: &[T],
    relations: &[Relation],
    weights: (T, T),
    margin: T,
    ws: &mut Workspace<T>,
    g: &mut Vec<T>,
    grad: &mut Network<T>,
) -> PairStats {
    let rows = 2 * relations.len();
    if rows == 0 {
        return PairStats::default();
    }
    forward(net, input, rows, ws);
    g.clear();
    g.resize(rows, T::ZERO);
    let stats = output_gradients(ws.outputs(), relations, weights, margin, g);
    backward(net, input, g, ws, grad);
    stats
}

/// Adds the regulariser's gradient (the weights themselves; biases are not regularised, as in
/// equation 9) to `grad`.
pub fn add_regulariser_gradient<T: Real>(net: &Network<T>, grad: &mut Network<T>) {
    for (g, l) in grad.layers.iter_mut().zip(&net.layers) {
        for (a, &w) in g.weights.iter_mut().zip(&l.weights) {
            *a += w;
        }
    }
}

/// The whole loss of equation 1 over a set of pairs (weights C / |I| and C / |E|) and its
/// gradient, in one pass. Used by the gradient check and by evaluation.
pub fn loss_and_gradient<T: Real>(
    net: &Network<T>,
    input: &[T],
    relations: &[Relation],
    options: &LossOptions,
) -> (f64, Network<T>) {
    let (ni, ne) = count(relations);
    let c = options.c as f64;
    let weights = (
        T::from_f64(if ni > 0 { c / ni as f64 } else { 0.0 }),
        T::from_f64(if ne > 0 { c / ne as f64 } else { 0.0 }),
    );
    let mut grad = net.zeros_like();
    let mut ws = Workspace::new();
    let mut g = Vec::new();
    let s = batch_gradient(
        net,
        input,
        relations,
        weights,
        T::from_f64(options.margin as f64),
        &mut ws,
        &mut g,
        &mut grad,
    );
    add_regulariser_gradient(net, &mut grad);
    (net.half_weight_norm2() + s.data_loss, grad)
}

/// Inequality and equality pairs in a list.
pub fn count(relations: &[Relation]) -> (usize, usize) {
    let ni = relations.iter().filter(|r| **r == Relation::More).count();
    (ni, relations.len() - ni)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Central differences of the loss in f64 against the analytic gradient, for every
    /// parameter of random small networks on random pairs of both kinds, with a margin that
    /// leaves some inequality pairs past it.
    #[test]
    fn gradients_match_central_differences() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut past_margin_seen = 0;
        for trial in 0..6 {
            let sizes: Vec<usize> = match trial % 3 {
                0 => vec![9, 6, 4, 1],
                1 => vec![16, 8, 8, 5, 3, 1],
                _ => vec![5, 7, 1],
            };
            // Large initial weights spread the outputs so that pairs land on both sides of the
            // margin.
            let net = Network::init(&sizes, 1.0, trial).cast::<f64>();
            let pairs = 24;
            let x: Vec<f64> = (0..2 * pairs * sizes[0])
                .map(|_| rng.random_range(-2.0..2.0))
                .collect();
            let rel: Vec<Relation> = (0..pairs)
                .map(|_| {
                    if rng.random_bool(0.7) {
                        Relation::More
                    } else {
                        Relation::Same
                    }
                })
                .collect();
            let opts = LossOptions {
                c: 10.0,
                margin: if trial < 3 { 0.05 } else { 1.0 },
            };
            let (_, grad) = loss_and_gradient(&net, &x, &rel, &opts);
            {
                let mut ws = Workspace::new();
                forward(&net, &x, 2 * pairs, &mut ws);
                let y = ws.outputs();
                past_margin_seen += rel
                    .iter()
                    .enumerate()
                    .filter(|(p, r)| {
                        **r == Relation::More && y[2 * p] - y[2 * p + 1] >= opts.margin as f64
                    })
                    .count();
            }
            let eps = 1e-6;
            let mut worst = 0.0f64;
            for l in 0..net.layers.len() {
                for which in 0..2 {
                    let len = if which == 0 {
                        net.layers[l].weights.len()
                    } else {
                        net.layers[l].biases.len()
                    };
                    for i in 0..len {
                        let mut p = net.clone();
                        let mut m = net.clone();
                        let (pv, mv) = if which == 0 {
                            (&mut p.layers[l].weights[i], &mut m.layers[l].weights[i])
                        } else {
                            (&mut p.layers[l].biases[i], &mut m.layers[l].biases[i])
                        };
                        *pv += eps;
                        *mv -= eps;
                        let (lp, _) = loss_and_gradient(&p, &x, &rel, &opts);
                        let (lm, _) = loss_and_gradient(&m, &x, &rel, &opts);
                        let numeric = (lp - lm) / (2.0 * eps);
                        let analytic = if which == 0 {
                            grad.layers[l].weights[i]
                        } else {
                            grad.layers[l].biases[i]
                        };
                        let rel_err = (numeric - analytic).abs()
                            / numeric.abs().max(analytic.abs()).max(1e-3);
                        worst = worst.max(rel_err);
                    }
                }
            }
            assert!(worst < 1e-4, "trial {trial}: worst relative error {worst}");
        }
        assert!(
            past_margin_seen > 5,
            "only {past_margin_seen} pairs past the margin: the test must cover them"
        );
    }

    #[test]
    fn pairs_past_the_margin_have_zero_gradient_and_loss() {
        let y = [0.9f64, 0.1, 0.2, 0.6, 0.5, 0.5];
        let rel = [Relation::More, Relation::More, Relation::Same];
        let mut g = vec![0.0; 6];
        let s = output_gradients(&y, &rel, (1.0, 1.0), 0.5, &mut g);
        assert_eq!(s.past_margin, 1);
        assert_eq!(s.wrong, 1);
        assert_eq!(&g[..2], &[0.0, 0.0]);
        // Second pair: t = -0.4, h = 0.9: loss 0.81, dL/dyA = -1.8.
        assert!((g[2] + 1.8).abs() < 1e-12 && (g[3] - 1.8).abs() < 1e-12);
        assert!((s.data_loss - 0.81).abs() < 1e-12);
        assert_eq!(&g[4..], &[0.0, 0.0]);
    }
}
