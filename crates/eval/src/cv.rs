//! Cross-validation with per-fold hyper-parameter search (section 6.1: "C_param is chosen from
//! {0.01, 0.1, 1, 10, 10², 10³, 10⁴} ... For validation, we used only inequality constraints").
//!
//! For each outer fold, every C in the grid is scored by an inner k-fold cross-validation over the
//! outer training pairs (split by comparison; the inner models train on inequality and equality
//! pairs and are validated on inequality pairs only). The C with the lowest inner error (the
//! smaller C on a tie) trains the fold's model on all its training pairs, which is then scored on
//! the held-out fold.

use crate::metrics::{ErrorCount, pairwise_error};
use crate::splits::{Split, assign_folds};
use progress::Progress;
use rankings::Pair;
use std::collections::BTreeMap;

/// Per-vertex saliency from a trained model.
pub trait Scorer: Sync {
    fn score(&self, mesh: u32, vertex: u32) -> f32;
}

/// A learning method that can be cross-validated.
pub trait Ranker: Sync {
    fn name(&self) -> &str;
    /// Trains on `train` with hyper-parameter `c`; the scorer must answer for the vertices in
    /// `score` (pairs of mesh and vertex), and may answer 0 for any other.
    fn fit(
        &self,
        train: &[&Pair],
        c: f64,
        seed: u64,
        score: &[(u32, u32)],
    ) -> Result<Box<dyn Scorer>, String>;
}

/// Settings for [`cross_validate`].
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CvOptions {
    /// Outer folds. Default 5.
    pub folds: usize,
    /// Inner folds for choosing C. Default 5.
    pub inner_folds: usize,
    /// Candidate C values; with one value there is no inner search. Default the paper's grid.
    pub c_grid: Vec<f64>,
    pub split: Split,
    pub seed: u64,
}

impl Default for CvOptions {
    fn default() -> Self {
        CvOptions {
            folds: 5,
            inner_folds: 5,
            c_grid: vec![0.01, 0.1, 1.0, 10.0, 100.0, 1000.0, 10000.0],
            split: Split::Comparison,
            seed: 1,
        }
    }
}

/// One outer fold's outcome.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FoldResult {
    pub fold: usize,
    pub chosen_c: f64,
    /// Inner-validation error (percent) for each C tried.
    pub inner_error: Vec<(f64, f64)>,
    pub test: ErrorCount,
}

/// The cross-validated error of one method.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CvResult {
    pub method: String,
    pub split: Split,
    pub folds: Vec<FoldResult>,
    pub per_family: BTreeMap<String, ErrorCount>,
    pub overall: ErrorCount,
}

/// Cross-validates `ranker` over `pairs` (meshes `0..families.len()`, `families[m]` naming each
/// mesh's object family). `search` (default: `ranker`) fits the inner-fold models that choose C,
/// so a method can search with cheaper settings than its final fits.
pub fn cross_validate(
    ranker: &dyn Ranker,
    search: Option<&dyn Ranker>,
    pairs: &[Pair],
    families: &[String],
    options: &CvOptions,
    progress: &dyn Progress,
) -> Result<CvResult, String> {
    let fold = assign_folds(
        pairs,
        families.len(),
        options.folds,
        options.split,
        options.seed,
    );
    let inner_runs = if options.c_grid.len() > 1 {
        options.c_grid.len() * options.inner_folds
    } else {
        0
    };
    progress.start(
        &format!("{} {:?}", ranker.name(), options.split).to_lowercase(),
        (options.folds * (inner_runs + 1)) as u64,
    );
    let mut per_family: BTreeMap<String, ErrorCount> = BTreeMap::new();
    let mut overall = ErrorCount::default();
    let mut folds = Vec::new();
    for k in 0..options.folds as u32 {
        let train: Vec<&Pair> = pairs
            .iter()
            .zip(&fold)
            .filter(|(_, f)| **f != k)
            .map(|(p, _)| p)
            .collect();
        let test: Vec<&Pair> = pairs
            .iter()
            .zip(&fold)
            .filter(|(_, f)| **f == k)
            .map(|(p, _)| p)
            .collect();
        if test.is_empty() || train.is_empty() {
            continue;
        }
        let seed = options.seed.wrapping_mul(1000).wrapping_add(k as u64);
        let (chosen_c, inner_error) =
            choose_c(search.unwrap_or(ranker), &train, options, seed, progress)?;
        let model = ranker.fit(&train, chosen_c, seed, &vertices_of(&test))?;
        progress.advance(1);
        let score = |m: u32, v: u32| model.score(m, v);
        let e = pairwise_error(&test, &score);
        overall.add(e);
        for p in &test {
            let fam = families[p.mesh as usize].clone();
            per_family
                .entry(fam)
                .or_default()
                .add(pairwise_error(&[p], &score));
        }
        folds.push(FoldResult {
            fold: k as usize,
            chosen_c,
            inner_error,
            test: e,
        });
    }
    progress.finish();
    Ok(CvResult {
        method: ranker.name().to_string(),
        split: options.split,
        folds,
        per_family,
        overall,
    })
}

/// The distinct (mesh, vertex) keys of some pairs.
fn vertices_of(pairs: &[&Pair]) -> Vec<(u32, u32)> {
    let mut v: Vec<(u32, u32)> = pairs
        .iter()
        .flat_map(|p| [(p.mesh, p.a), (p.mesh, p.b)])
        .collect();
    v.sort_unstable();
    v.dedup();
    v
}

fn choose_c(
    ranker: &dyn Ranker,
    train: &[&Pair],
    options: &CvOptions,
    seed: u64,
    progress: &dyn Progress,
) -> Result<(f64, Vec<(f64, f64)>), String> {
    if options.c_grid.len() <= 1 {
        return Ok((
            options.c_grid.first().copied().unwrap_or(1000.0),
            Vec::new(),
        ));
    }
    let owned: Vec<Pair> = train.iter().map(|p| **p).collect();
    let inner = assign_folds(
        &owned,
        0,
        options.inner_folds,
        Split::Comparison,
        seed ^ 0x5eed,
    );
    let mut errors = Vec::new();
    for &c in &options.c_grid {
        let mut e = ErrorCount::default();
        for j in 0..options.inner_folds as u32 {
            let fit: Vec<&Pair> = train
                .iter()
                .zip(&inner)
                .filter(|(_, f)| **f != j)
                .map(|(p, _)| *p)
                .collect();
            let val: Vec<&Pair> = train
                .iter()
                .zip(&inner)
                .filter(|(_, f)| **f == j)
                .map(|(p, _)| *p)
                .collect();
            if !fit.is_empty() && !val.is_empty() {
                let m = ranker.fit(&fit, c, seed.wrapping_add(j as u64), &vertices_of(&val))?;
                e.add(pairwise_error(&val, &|mm, v| m.score(mm, v)));
            }
            progress.advance(1);
        }
        errors.push((c, e.percent()));
    }
    let best = errors
        .iter()
        .fold(errors[0], |b, &x| if x.1 < b.1 { x } else { b });
    Ok((best.0, errors))
}
