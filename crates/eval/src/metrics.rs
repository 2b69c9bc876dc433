//! The pairwise error (section 6.2): among the inequality pairs ("A more salient than B"), the
//! share a model gets wrong, i.e. predicts s(A) < s(B). A tie s(A) = s(B) counts half. Equality
//! pairs are not scored ("it is difficult to numerically determine if two saliency values are
//! exactly equal").

use rankings::{Pair, Relation};

/// Wrong and total counts (ties count 0.5 wrong).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct ErrorCount {
    pub wrong: f64,
    pub total: usize,
}

impl ErrorCount {
    pub fn add(&mut self, other: ErrorCount) {
        self.wrong += other.wrong;
        self.total += other.total;
    }

    /// Percent wrong (0 when there is nothing to score).
    pub fn percent(&self) -> f64 {
        if self.total == 0 {
            0.0
        } else {
            100.0 * self.wrong / self.total as f64
        }
    }
}

/// Scores the inequality pairs among `pairs` with per-vertex saliency `score(mesh, vertex)`.
pub fn pairwise_error(pairs: &[&Pair], score: &dyn Fn(u32, u32) -> f32) -> ErrorCount {
    let mut e = ErrorCount::default();
    for p in pairs.iter().filter(|p| p.relation == Relation::More) {
        let (a, b) = (score(p.mesh, p.a), score(p.mesh, p.b));
        e.total += 1;
        if a < b {
            e.wrong += 1.0;
        } else if a == b {
            e.wrong += 0.5;
        }
    }
    e
}
