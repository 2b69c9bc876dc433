//! Progress reporting for long stages, without a terminal dependency in the libraries.
//!
//! Library functions that run for more than a moment take `&dyn Progress`; the CLI passes an
//! indicatif bar on a terminal and [`Silent`] when piped or `--quiet`. Calls must be cheap:
//! implementations are called from rayon workers (hence `Sync`).

/// A sink for progress of one stage at a time.
pub trait Progress: Sync {
    /// A new stage begins with `total` steps (0 when unknown).
    fn start(&self, stage: &str, total: u64);
    /// `n` more steps of the current stage are done.
    fn advance(&self, n: u64);
    /// Replaces the stage's message (for example the current loss).
    fn message(&self, _message: &str) {}
    /// The current stage is over.
    fn finish(&self);
}

/// Reports nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct Silent;

impl Progress for Silent {
    fn start(&self, _: &str, _: u64) {}
    fn advance(&self, _: u64) {}
    fn finish(&self) {}
}

/// One stage shared by several jobs running side by side: forwards their steps to `0` and
/// ignores their own starts, messages and finishes (the caller starts and finishes the stage
/// with the jobs' total).
#[derive(Clone, Copy)]
pub struct StepsOnly<'a>(pub &'a dyn Progress);

impl Progress for StepsOnly<'_> {
    fn start(&self, _: &str, _: u64) {}
    fn advance(&self, n: u64) {
        self.0.advance(n);
    }
    fn finish(&self) {}
}
