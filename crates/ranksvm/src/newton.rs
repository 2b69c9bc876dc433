//! Primal Newton for the squared-hinge ranking loss with equality terms.

/// Training pairs as difference vectors, row-major with `dims` columns:
/// `inequality[i] = x_A − x_B` (A more salient), `equality[j] = x_C − x_D`.
#[derive(Clone, Debug, Default)]
pub struct Pairs {
    pub dims: usize,
    pub inequality: Vec<f64>,
    pub equality: Vec<f64>,
}

impl Pairs {
    pub fn new(dims: usize) -> Pairs {
        Pairs {
            dims,
            inequality: Vec::new(),
            equality: Vec::new(),
        }
    }

    pub fn push_inequality(&mut self, a: &[f64], b: &[f64]) {
        self.inequality.extend(a.iter().zip(b).map(|(x, y)| x - y));
    }

    pub fn push_equality(&mut self, c: &[f64], d: &[f64]) {
        self.equality.extend(c.iter().zip(d).map(|(x, y)| x - y));
    }

    pub fn n_inequality(&self) -> usize {
        self.inequality.len() / self.dims.max(1)
    }

    pub fn n_equality(&self) -> usize {
        self.equality.len() / self.dims.max(1)
    }
}

/// Settings for [`train_newton`].
#[derive(Clone, Debug, PartialEq)]
pub struct NewtonOptions {
    /// The loss's C (the paper chooses it from 0.01 to 10⁴ by cross-validation). Default 1000.
    pub c: f64,
    /// Stop when the gradient norm falls below this times its starting value. Default 1e-10.
    pub tolerance: f64,
    /// At most this many Newton steps. Default 50.
    pub max_steps: usize,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        NewtonOptions {
            c: 1000.0,
            tolerance: 1e-10,
            max_steps: 50,
        }
    }
}

/// How training went.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct NewtonReport {
    pub steps: usize,
    pub loss: f64,
    pub gradient_norm: f64,
    /// Loss after each step (the first entry is at w = 0).
    pub losses: Vec<f64>,
    pub converged: bool,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The loss (equation 1 with a linear h) at `w`.
pub fn loss(p: &Pairs, w: &[f64], c: f64) -> f64 {
    let d = p.dims;
    let ci = if p.n_inequality() > 0 {
        c / p.n_inequality() as f64
    } else {
        0.0
    };
    let ce = if p.n_equality() > 0 {
        c / p.n_equality() as f64
    } else {
        0.0
    };
    let reg = 0.5 * dot(w, w);
    let ineq: f64 = p
        .inequality
        .chunks_exact(d)
        .map(|u| (1.0 - dot(w, u)).max(0.0).powi(2))
        .sum();
    let eq: f64 = p.equality.chunks_exact(d).map(|v| dot(w, v).powi(2)).sum();
    reg + ci * ineq + ce * eq
}

/// The gradient of [`loss`] at `w`.
pub fn gradient(p: &Pairs, w: &[f64], c: f64) -> Vec<f64> {
    let d = p.dims;
    let ci = if p.n_inequality() > 0 {
        c / p.n_inequality() as f64
    } else {
        0.0
    };
    let ce = if p.n_equality() > 0 {
        c / p.n_equality() as f64
    } else {
        0.0
    };
    let mut g = w.to_vec();
    for u in p.inequality.chunks_exact(d) {
        let m = 1.0 - dot(w, u);
        if m > 0.0 {
            for k in 0..d {
                g[k] -= 2.0 * ci * m * u[k];
            }
        }
    }
    for v in p.equality.chunks_exact(d) {
        let t = dot(w, v);
        for k in 0..d {
            g[k] += 2.0 * ce * t * v[k];
        }
    }
    g
}

/// Solves `a x = b` for a symmetric positive definite `a` (row-major n x n) by Cholesky.
fn cholesky_solve(a: &[f64], b: &[f64], n: usize) -> Vec<f64> {
    let mut l = vec![0f64; n * n];
    for i in 0..n {
        for j in 0..=i {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= l[i * n + k] * l[j * n + k];
            }
            l[i * n + j] = if i == j {
                s.max(1e-300).sqrt()
            } else {
                s / l[j * n + j]
            };
        }
    }
    let mut y = vec![0f64; n];
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i * n + k] * y[k];
        }
        y[i] = s / l[i * n + i];
    }
    let mut x = vec![0f64; n];
    for i in (0..n).rev() {
        let mut s = y[i];
        for k in i + 1..n {
            s -= l[k * n + i] * x[k];
        }
        x[i] = s / l[i * n + i];
    }
    x
}

/// Exact minimisation of the piecewise-quadratic loss along `w + t s`, t >= 0: Newton's method
/// on the 1-D convex function, whose second derivative only changes where a pair crosses the
/// margin, converges in a few iterations.
fn line_search(p: &Pairs, w: &[f64], s: &[f64], c: f64) -> f64 {
    let d = p.dims;
    let ci = if p.n_inequality() > 0 {
        c / p.n_inequality() as f64
    } else {
        0.0
    };
    let ce = if p.n_equality() > 0 {
        c / p.n_equality() as f64
    } else {
        0.0
    };
    let ou: Vec<(f64, f64)> = p
        .inequality
        .chunks_exact(d)
        .map(|u| (dot(w, u), dot(s, u)))
        .collect();
    let ov: Vec<(f64, f64)> = p
        .equality
        .chunks_exact(d)
        .map(|v| (dot(w, v), dot(s, v)))
        .collect();
    let (ws, ss) = (dot(w, s), dot(s, s));
    let mut t = 1.0;
    for _ in 0..50 {
        // f(t) = ½|w + t s|² + ci Σ max(0, 1 − (a + t b))² + ce Σ (a + t b)²
        let mut g1 = ws + t * ss;
        let mut g2 = ss;
        for &(a, b) in &ou {
            let m = 1.0 - (a + t * b);
            if m > 0.0 {
                g1 -= 2.0 * ci * m * b;
                g2 += 2.0 * ci * b * b;
            }
        }
        for &(a, b) in &ov {
            g1 += 2.0 * ce * (a + t * b) * b;
            g2 += 2.0 * ce * b * b;
        }
        let step = g1 / g2;
        t -= step;
        if t < 0.0 {
            t = 0.0;
        }
        if step.abs() < 1e-12 * t.abs().max(1.0) {
            break;
        }
    }
    t
}

/// Minimises [`loss`] from w = 0 by primal Newton steps with exact line search.
pub fn train_newton(p: &Pairs, options: &NewtonOptions) -> (Vec<f64>, NewtonReport) {
    let d = p.dims;
    let c = options.c;
    let ci = if p.n_inequality() > 0 {
        c / p.n_inequality() as f64
    } else {
        0.0
    };
    let ce = if p.n_equality() > 0 {
        c / p.n_equality() as f64
    } else {
        0.0
    };
    let mut w = vec![0f64; d];
    let mut losses = vec![loss(p, &w, c)];
    let g0 = norm(&gradient(p, &w, c)).max(1e-300);
    // The equality part of the Hessian never changes.
    let mut he = vec![0f64; d * d];
    for v in p.equality.chunks_exact(d) {
        outer_add(&mut he, v, 2.0 * ce);
    }
    let mut steps = 0;
    let mut converged = false;
    let mut gn = g0;
    while steps < options.max_steps {
        let g = gradient(p, &w, c);
        gn = norm(&g);
        if gn <= options.tolerance * g0 {
            converged = true;
            break;
        }
        let mut h = he.clone();
        for k in 0..d {
            h[k * d + k] += 1.0;
        }
        for u in p.inequality.chunks_exact(d) {
            if 1.0 - dot(&w, u) > 0.0 {
                outer_add(&mut h, u, 2.0 * ci);
            }
        }
        let neg: Vec<f64> = g.iter().map(|x| -x).collect();
        let s = cholesky_solve(&h, &neg, d);
        let t = line_search(p, &w, &s, c);
        for k in 0..d {
            w[k] += t * s[k];
        }
        steps += 1;
        losses.push(loss(p, &w, c));
    }
    if !converged {
        gn = norm(&gradient(p, &w, c));
        converged = gn <= options.tolerance * g0;
    }
    let report = NewtonReport {
        steps,
        loss: *losses.last().unwrap(),
        gradient_norm: gn,
        losses,
        converged,
    };
    (w, report)
}

fn norm(v: &[f64]) -> f64 {
    dot(v, v).sqrt()
}

fn outer_add(h: &mut [f64], u: &[f64], s: f64) {
    let d = u.len();
    for i in 0..d {
        let ui = s * u[i];
        if ui == 0.0 {
            continue;
        }
        for j in 0..d {
            h[i * d + j] += ui * u[j];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// Features and pairs ranked by a known linear function.
    fn synthetic(
        seed: u64,
        dims: usize,
        n: usize,
        pairs: usize,
    ) -> (Vec<Vec<f64>>, Vec<f64>, Pairs) {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let w_true: Vec<f64> = (0..dims).map(|_| rng.random::<f64>() * 2.0 - 1.0).collect();
        let x: Vec<Vec<f64>> = (0..n)
            .map(|_| (0..dims).map(|_| rng.random::<f64>() * 2.0 - 1.0).collect())
            .collect();
        let mut p = Pairs::new(dims);
        while p.n_inequality() < pairs {
            let (a, b) = (rng.random_range(0..n), rng.random_range(0..n));
            let (sa, sb) = (dot(&w_true, &x[a]), dot(&w_true, &x[b]));
            if (sa - sb).abs() < 0.05 {
                continue;
            }
            if sa > sb {
                p.push_inequality(&x[a], &x[b])
            } else {
                p.push_inequality(&x[b], &x[a])
            }
        }
        (x, w_true, p)
    }

    #[test]
    fn gradient_matches_finite_differences() {
        let (_, _, mut p) = synthetic(1, 6, 50, 80);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        for _ in 0..10 {
            let a: Vec<f64> = (0..6).map(|_| rng.random::<f64>()).collect();
            let b: Vec<f64> = (0..6).map(|_| rng.random::<f64>()).collect();
            p.push_equality(&a, &b);
        }
        let w: Vec<f64> = (0..6).map(|_| rng.random::<f64>() - 0.5).collect();
        let g = gradient(&p, &w, 10.0);
        for k in 0..6 {
            let h = 1e-6;
            let (mut a, mut b) = (w.clone(), w.clone());
            a[k] += h;
            b[k] -= h;
            let fd = (loss(&p, &a, 10.0) - loss(&p, &b, 10.0)) / (2.0 * h);
            assert!(
                (fd - g[k]).abs() < 1e-5 * fd.abs().max(1.0),
                "{k}: {fd} vs {}",
                g[k]
            );
        }
    }

    #[test]
    fn recovers_a_known_linear_ranking_with_zero_training_error() {
        let (x, _, p) = synthetic(3, 8, 400, 2000);
        let (w, r) = train_newton(
            &p,
            &NewtonOptions {
                c: 1e4,
                ..Default::default()
            },
        );
        assert!(r.converged && r.steps < 20, "{r:?}");
        let wrong = p
            .inequality
            .chunks_exact(8)
            .filter(|u| dot(&w, u) <= 0.0)
            .count();
        assert_eq!(wrong, 0);
        assert!(!x.is_empty());
    }

    #[test]
    fn matches_plain_gradient_descent_on_the_same_loss() {
        let (_, _, mut p) = synthetic(4, 5, 100, 150);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for _ in 0..30 {
            let a: Vec<f64> = (0..5).map(|_| rng.random::<f64>()).collect();
            let b: Vec<f64> = (0..5).map(|_| rng.random::<f64>()).collect();
            p.push_equality(&a, &b);
        }
        let c = 1.0;
        let (w_newton, r) = train_newton(
            &p,
            &NewtonOptions {
                c,
                ..Default::default()
            },
        );
        assert!(r.converged);
        // Gradient descent with a fixed step below 2 / L, where L bounds the Hessian's largest
        // eigenvalue: 1 + 2 C max |u|² + 2 C max |v|² (a trace bound on each averaged sum).
        let max2 = |data: &[f64]| data.chunks_exact(5).map(|u| dot(u, u)).fold(0.0, f64::max);
        let l = 1.0 + 2.0 * c * max2(&p.inequality) + 2.0 * c * max2(&p.equality);
        let mut w = vec![0.0; 5];
        for _ in 0..200_000 {
            let g = gradient(&p, &w, c);
            if norm(&g) < 1e-12 {
                break;
            }
            for k in 0..5 {
                w[k] -= g[k] / l;
            }
        }
        for k in 0..5 {
            assert!(
                (w[k] - w_newton[k]).abs() < 1e-6,
                "{k}: gd {} vs newton {}",
                w[k],
                w_newton[k]
            );
        }
    }

    #[test]
    fn the_loss_decreases_at_every_step() {
        let (_, _, p) = synthetic(6, 10, 300, 3000);
        let (_, r) = train_newton(&p, &NewtonOptions::default());
        assert!(
            r.losses.windows(2).all(|w| w[1] <= w[0] + 1e-9),
            "{:?}",
            r.losses
        );
    }
}
