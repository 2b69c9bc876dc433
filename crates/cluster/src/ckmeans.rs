//! Optimal weighted 1-D k-means (Wang and Song 2011, "Ckmeans.1d.dp: Optimal k-means clustering in
//! one dimension by dynamic programming", The R Journal 3/2).
//!
//! Sort the values; `D[m][i]` is the least within-cluster sum of squares of the first `i + 1`
//! values in `m + 1` clusters: `D[m][i] = min_j D[m-1][j-1] + ssq(j, i)`. Because the optimal split
//! `j` never decreases as `i` grows, each row is filled by divide and conquer in O(n log n), so the
//! whole table costs O(k n log n). `ssq` comes from prefix sums of w, w x and w x² in f64 over
//! values centred on their median, which keeps the differences exact enough.

use crate::ClusterError;

/// The result of clustering: labels in the input order, ordered by centre.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Clustering {
    /// For each input value, its cluster (0 = lowest centre).
    pub labels: Vec<u32>,
    /// Weighted mean of each cluster, increasing.
    pub centers: Vec<f64>,
    /// Smallest and largest value of each cluster.
    pub ranges: Vec<[f64; 2]>,
    /// Total weight of each cluster (its count when unweighted).
    pub weights: Vec<f64>,
    /// Total weighted within-cluster sum of squares, the quantity minimised.
    pub within_ss: f64,
}

impl Clustering {
    pub fn k(&self) -> usize {
        self.centers.len()
    }
}

/// Clusters `values` into exactly `k` groups minimising the weighted within-cluster sum of
/// squares. `weights` (for example vertex areas) default to 1.
pub fn ckmeans(
    values: &[f64],
    weights: Option<&[f64]>,
    k: usize,
) -> Result<Clustering, ClusterError> {
    if k == 0 {
        return Err(ClusterError::ZeroClusters);
    }
    if values.is_empty() {
        return Err(ClusterError::Empty);
    }
    if let Some((index, &value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(ClusterError::NonFinite { index, value });
    }
    if let Some(w) = weights {
        if w.len() != values.len() {
            return Err(ClusterError::WeightCount {
                values: values.len(),
                weights: w.len(),
            });
        }
        if let Some((index, &value)) = w
            .iter()
            .enumerate()
            .find(|(_, w)| !(**w >= 0.0 && w.is_finite()))
        {
            return Err(ClusterError::BadWeight { index, value });
        }
    }
    let mut order: Vec<u32> = (0..values.len() as u32).collect();
    order.sort_by(|&a, &b| {
        values[a as usize]
            .total_cmp(&values[b as usize])
            .then(a.cmp(&b))
    });
    let x: Vec<f64> = order.iter().map(|&i| values[i as usize]).collect();
    let distinct = 1 + x.windows(2).filter(|w| w[0] != w[1]).count();
    if k > distinct {
        return Err(ClusterError::TooFewDistinct { k, distinct });
    }
    // A weight of 0 everywhere would leave clusters without a mean: fall back to counts.
    let w: Vec<f64> = match weights {
        Some(w) if order.iter().any(|&i| w[i as usize] > 0.0) => {
            order.iter().map(|&i| w[i as usize].max(1e-300)).collect()
        }
        _ => vec![1.0; x.len()],
    };
    let n = x.len();
    let shift = x[n / 2];
    let (mut sw, mut swx, mut swxx) = (vec![0.0; n + 1], vec![0.0; n + 1], vec![0.0; n + 1]);
    for i in 0..n {
        let d = x[i] - shift;
        sw[i + 1] = sw[i] + w[i];
        swx[i + 1] = swx[i] + w[i] * d;
        swxx[i + 1] = swxx[i] + w[i] * d * d;
    }
    // Within-cluster sum of squares of sorted values j..=i.
    let ssq = |j: usize, i: usize| -> f64 {
        let ws = sw[i + 1] - sw[j];
        let s = swx[i + 1] - swx[j];
        (swxx[i + 1] - swxx[j] - s * s / ws).max(0.0)
    };
    let mut cost = vec![vec![0.0f64; n]; k];
    let mut split = vec![vec![0u32; n]; k];
    for i in 0..n {
        cost[0][i] = ssq(0, i);
    }
    for m in 1..k {
        let (prev, cur) = cost.split_at_mut(m);
        fill_row(
            &prev[m - 1],
            &mut cur[0],
            &mut split[m],
            m,
            n - 1,
            m,
            n - 1,
            &ssq,
        );
    }
    // Backtrack the splits; cluster m covers sorted values starts[m]..ends[m].
    let mut bounds = vec![(0usize, 0usize); k];
    let mut end = n - 1;
    for m in (0..k).rev() {
        let start = if m == 0 { 0 } else { split[m][end] as usize };
        bounds[m] = (start, end);
        if m > 0 {
            end = start - 1;
        }
    }
    let mut labels = vec![0u32; n];
    let mut centers = Vec::with_capacity(k);
    let mut ranges = Vec::with_capacity(k);
    let mut totals = Vec::with_capacity(k);
    let mut within_ss = 0.0;
    for (m, &(s, e)) in bounds.iter().enumerate() {
        for &i in &order[s..=e] {
            labels[i as usize] = m as u32;
        }
        let ws = sw[e + 1] - sw[s];
        centers.push(shift + (swx[e + 1] - swx[s]) / ws);
        ranges.push([x[s], x[e]]);
        totals.push(ws);
        within_ss += ssq(s, e);
    }
    Ok(Clustering {
        labels,
        centers,
        ranges,
        weights: totals,
        within_ss,
    })
}

/// Fills `cur[i]` for `i` in `lo..=hi`, knowing the optimal split lies in `jlo..=jhi`.
/// `cur[i] = min over j in max(m, jlo)..=min(i, jhi) of prev[j - 1] + ssq(j, i)`.
fn fill_row(
    prev: &[f64],
    cur: &mut [f64],
    split: &mut [u32],
    lo: usize,
    hi: usize,
    jlo: usize,
    jhi: usize,
    ssq: &dyn Fn(usize, usize) -> f64,
) {
    if lo > hi {
        return;
    }
    let mid = (lo + hi) / 2;
    let (mut best, mut arg) = (f64::INFINITY, jlo);
    for j in jlo..=jhi.min(mid) {
        let c = prev[j - 1] + ssq(j, mid);
        if c < best {
            best = c;
            arg = j;
        }
    }
    cur[mid] = best;
    split[mid] = arg as u32;
    if mid > lo {
        fill_row(prev, cur, split, lo, mid - 1, jlo, arg, ssq);
    }
    fill_row(prev, cur, split, mid + 1, hi, arg, jhi, ssq);
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// Exhaustive optimum over all split points for small inputs.
    fn brute(x: &[f64], k: usize) -> f64 {
        let mut s: Vec<f64> = x.to_vec();
        s.sort_by(f64::total_cmp);
        fn ss(v: &[f64]) -> f64 {
            let m = v.iter().sum::<f64>() / v.len() as f64;
            v.iter().map(|a| (a - m) * (a - m)).sum()
        }
        fn rec(s: &[f64], k: usize) -> f64 {
            if k == 1 {
                return ss(s);
            }
            (1..=s.len() - (k - 1))
                .map(|c| ss(&s[..c]) + rec(&s[c..], k - 1))
                .fold(f64::INFINITY, f64::min)
        }
        rec(&s, k)
    }

    #[test]
    fn matches_brute_force_on_random_inputs() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for trial in 0..200 {
            let n = 2 + trial % 11;
            let x: Vec<f64> = (0..n).map(|_| rng.random::<f64>()).collect();
            for k in 1..=n.min(4) {
                let c = ckmeans(&x, None, k).unwrap();
                assert!((c.within_ss - brute(&x, k)).abs() < 1e-9, "n={n} k={k}");
            }
        }
    }

    #[test]
    fn labels_are_ordered_by_centre_and_contiguous() {
        let x = [0.9, 0.1, 0.5, 0.11, 0.52, 0.91, 0.12];
        let c = ckmeans(&x, None, 3).unwrap();
        assert_eq!(c.labels, vec![2, 0, 1, 0, 1, 2, 0]);
        assert!(c.centers.windows(2).all(|w| w[0] < w[1]));
    }

    #[test]
    fn beats_a_lloyd_local_optimum() {
        // Lloyd started at the three smallest values stays at a worse split; the DP does not.
        let x = [0.0, 0.1, 0.2, 10.0, 10.1, 20.0, 20.1, 30.0];
        let c = ckmeans(&x, None, 3).unwrap();
        assert!((c.within_ss - brute(&x, 3)).abs() < 1e-9);
    }

    #[test]
    fn weights_move_the_centres() {
        let x = [0.0, 1.0, 10.0];
        let c = ckmeans(&x, Some(&[1.0, 3.0, 1.0]), 2).unwrap();
        assert_eq!(c.labels, vec![0, 0, 1]);
        assert!((c.centers[0] - 0.75).abs() < 1e-12);
    }

    #[test]
    fn errors_say_what_to_do() {
        assert_eq!(
            ckmeans(&[1.0, 1.0], None, 2),
            Err(ClusterError::TooFewDistinct { k: 2, distinct: 1 })
        );
        assert_eq!(ckmeans(&[1.0], None, 0), Err(ClusterError::ZeroClusters));
        assert!(matches!(
            ckmeans(&[f64::NAN], None, 1),
            Err(ClusterError::NonFinite { index: 0, .. })
        ));
    }

    #[test]
    fn large_input_is_fast_and_exact_on_separated_groups() {
        let mut x = Vec::new();
        for g in 0..5 {
            for i in 0..20_000 {
                x.push(g as f64 * 10.0 + (i % 100) as f64 * 0.01);
            }
        }
        let c = ckmeans(&x, None, 5).unwrap();
        for (i, &l) in c.labels.iter().enumerate() {
            assert_eq!(l as usize, i / 20_000);
        }
    }
}
