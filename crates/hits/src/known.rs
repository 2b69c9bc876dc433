//! Pairs with known answers, for the worked examples, the qualification test and the control
//! items (paper section 3: "For each HIT, we have four control images"). They must be obvious:
//! a careful person never gets them wrong, a careless one gets them right only by chance.
//!
//! Two sources:
//! - a trusted rankings file (for example labelled by the researcher with `tactile label`): its
//!   `more` comparisons are taken as they are (`same` ones are not used: "equally salient" is
//!   rarely obvious);
//! - a trusted per-vertex saliency map (for generated shapes, their latent saliency):
//!   [`obvious_pairs`] pairs a vertex from the top of the range with one from the bottom, at
//!   least [`ObviousOptions::min_gap`] of the range apart.

use rand::RngExt;

/// A pair whose answer is known: `more` is more salient than `less`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct KnownPair {
    pub mesh: usize,
    pub more: u32,
    pub less: u32,
}

/// Settings for [`obvious_pairs`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObviousOptions {
    /// The share of vertices at each end of the saliency order that pairs are drawn from
    /// (default 0.2: the top and bottom fifths).
    pub tail: f32,
    /// The least difference in saliency, as a fraction of the map's range (default 0.5).
    pub min_gap: f32,
}

impl Default for ObviousOptions {
    fn default() -> ObviousOptions {
        ObviousOptions {
            tail: 0.2,
            min_gap: 0.5,
        }
    }
}

/// Up to `count` obvious pairs from one mesh's saliency, among vertices `usable` allows (for
/// example those some view shows). Deterministic for a given `rng` state.
pub fn obvious_pairs(
    mesh: usize,
    saliency: &[f32],
    usable: impl Fn(u32, u32) -> bool,
    count: usize,
    options: &ObviousOptions,
    rng: &mut impl rand::Rng,
) -> Vec<KnownPair> {
    let mut order: Vec<u32> = (0..saliency.len() as u32)
        .filter(|&i| saliency[i as usize].is_finite())
        .collect();
    if order.len() < 2 {
        return Vec::new();
    }
    order.sort_by(|&x, &y| {
        saliency[x as usize]
            .total_cmp(&saliency[y as usize])
            .then(x.cmp(&y))
    });
    let lo = saliency[order[0] as usize];
    let hi = saliency[*order.last().expect("non-empty") as usize];
    let range = hi - lo;
    if range.is_nan() || range <= 0.0 {
        return Vec::new();
    }
    let tail = ((order.len() as f32 * options.tail).ceil() as usize).clamp(1, order.len() / 2);
    let bottom = &order[..tail];
    let top = &order[order.len() - tail..];
    let mut out: Vec<KnownPair> = Vec::new();
    for _ in 0..count * 50 {
        if out.len() >= count {
            break;
        }
        let more = top[rng.random_range(0..top.len())];
        let less = bottom[rng.random_range(0..bottom.len())];
        let gap = saliency[more as usize] - saliency[less as usize];
        if gap < options.min_gap * range || !usable(more, less) {
            continue;
        }
        let p = KnownPair { mesh, more, less };
        if !out.contains(&p) {
            out.push(p);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn obvious_pairs_are_far_apart_in_saliency() {
        let s: Vec<f32> = (0..100).map(|i| (i as f32 / 99.0).powi(2)).collect();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let p = obvious_pairs(3, &s, |_, _| true, 10, &ObviousOptions::default(), &mut rng);
        assert_eq!(p.len(), 10);
        for k in &p {
            assert_eq!(k.mesh, 3);
            assert!(s[k.more as usize] - s[k.less as usize] >= 0.5, "{k:?}");
        }
        // Nothing obvious in a flat map.
        let flat = vec![0.5; 50];
        assert!(obvious_pairs(0, &flat, |_, _| true, 5, &Default::default(), &mut rng).is_empty());
        // The filter is honoured.
        let none = obvious_pairs(0, &s, |_, _| false, 5, &Default::default(), &mut rng);
        assert!(none.is_empty());
    }
}
