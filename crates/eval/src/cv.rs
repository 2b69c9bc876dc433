//! Cross-validation with per-fold hyper-parameter search (section 6.1: "C_param is chosen from
//! {0.01, 0.1, 1, 10, 10², 10³, 10⁴} ... For validation, we used only inequality constraints").
//!
//! For each outer fold, every C in the grid is scored by an inner k-fold cross-validation over the
//! outer training pairs (split by comparison; the inner models train on inequality and equality
//! pairs and are validated on inequality pairs only). The C with the lowest inner error (the
//! smaller C on a tie) trains the fold's model on all its training pairs, which is then scored on
//! the held-out fold.

use crate::metrics::{ErrorCount, pairwise_error};
use crate::splits::{Split, assign_folds, most_folds};
use progress::Progress;
use rankings::Pair;
use rayon::prelude::*;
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

/// The most inner folds the search for C can fill under `options` (its folds, split and seed):
/// the comparisons of the smallest outer training set, which the inner search splits by
/// comparison. `mesh_count` as for [`cross_validate`] (its families' length).
pub fn most_inner_folds(pairs: &[Pair], mesh_count: usize, options: &CvOptions) -> usize {
    let fold = assign_folds(
        pairs,
        mesh_count,
        options.folds,
        options.split,
        options.seed,
    );
    (0..options.folds as u32)
        .filter(|&k| fold.contains(&k))
        .map(|k| fold.iter().filter(|&&f| f != k).count())
        .min()
        .unwrap_or(0)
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
///
/// The fits are independent, so they run side by side in two stages: every inner fit of every
/// outer fold at once, then every outer fold's final fit. Each fit depends only on its pairs, C
/// and seed (and a fit's own training gives the same bytes on any number of threads), so the
/// result is the same as one fit after another; running whole fits on the cores beats splitting
/// each small batch between them.
pub fn cross_validate(
    ranker: &dyn Ranker,
    search: Option<&dyn Ranker>,
    pairs: &[Pair],
    families: &[String],
    options: &CvOptions,
    progress: &dyn Progress,
) -> Result<CvResult, String> {
    let most = most_folds(pairs, options.split);
    if options.folds > most {
        let by = match options.split {
            Split::Comparison => "comparison",
            Split::Mesh => "mesh",
        };
        return Err(format!(
            "{} folds split by {by} leave folds empty: there is enough to hold out for {most} at most",
            options.folds
        ));
    }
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
    let outer: Vec<OuterFold> = (0..options.folds as u32)
        .filter_map(|k| {
            let (test, train) = split_off(pairs.iter(), &fold, k);
            let seed = options.seed.wrapping_mul(1000).wrapping_add(k as u64);
            (!test.is_empty() && !train.is_empty()).then_some(OuterFold {
                k,
                train,
                test,
                seed,
            })
        })
        .collect();
    if options.c_grid.len() > 1 {
        if options.inner_folds < 2 {
            return Err(format!(
                "{} inner folds cannot choose among {} C values: give at least 2",
                options.inner_folds,
                options.c_grid.len()
            ));
        }
        let smallest = most_inner_folds(pairs, families.len(), options);
        if options.inner_folds > smallest {
            return Err(format!(
                "{} inner folds leave folds empty: the smallest training set holds {smallest} comparisons",
                options.inner_folds
            ));
        }
    }
    let searcher = search.unwrap_or(ranker);
    let chosen: Vec<Chosen> = choose_c_all(searcher, &outer, options, progress)?;
    let finals: Vec<Result<ErrorCountsOfFold, String>> = outer
        .par_iter()
        .zip(&chosen)
        .map(|(o, chosen)| {
            let test = &o.test;
            let model = ranker.fit(&o.train, chosen.c, o.seed, &vertices_of(test))?;
            progress.advance(1);
            let score = |m: u32, v: u32| model.score(m, v);
            let each: Vec<ErrorCount> = test.iter().map(|p| pairwise_error(&[p], &score)).collect();
            Ok(ErrorCountsOfFold {
                all: pairwise_error(test, &score),
                each,
            })
        })
        .collect();
    let mut per_family: BTreeMap<String, ErrorCount> = BTreeMap::new();
    let mut overall = ErrorCount::default();
    let mut folds = Vec::new();
    for ((o, chosen), result) in outer.iter().zip(chosen).zip(finals) {
        let result = result?;
        overall.add(result.all);
        for (p, e) in o.test.iter().zip(result.each) {
            per_family
                .entry(families[p.mesh as usize].clone())
                .or_default()
                .add(e);
        }
        folds.push(FoldResult {
            fold: o.k as usize,
            chosen_c: chosen.c,
            inner_error: chosen.inner_error,
            test: result.all,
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

/// An outer fold: its number, training and held-out pairs, and training seed.
struct OuterFold<'a> {
    k: u32,
    train: Vec<&'a Pair>,
    test: Vec<&'a Pair>,
    seed: u64,
}

/// The C chosen for an outer fold and the inner error (percent) of every C tried.
struct Chosen {
    c: f64,
    inner_error: Vec<(f64, f64)>,
}

/// The items whose fold is `k`, and the others, each in their order.
fn split_off<'a, T: 'a>(
    items: impl Iterator<Item = &'a T>,
    fold: &[u32],
    k: u32,
) -> (Vec<&'a T>, Vec<&'a T>) {
    let mut inside = Vec::new();
    let mut outside = Vec::new();
    for (item, &f) in items.zip(fold) {
        if f == k {
            inside.push(item);
        } else {
            outside.push(item);
        }
    }
    (inside, outside)
}

/// A fold's test error, overall and per held-out pair.
struct ErrorCountsOfFold {
    all: ErrorCount,
    each: Vec<ErrorCount>,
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

/// Chooses C for every outer fold: all inner fits (folds x grid x inner folds) run side by side.
/// Returns per fold the chosen C (the lowest inner error, the smaller C on a tie) and the inner
/// error of every C tried.
fn choose_c_all(
    ranker: &dyn Ranker,
    outer: &[OuterFold],
    options: &CvOptions,
    progress: &dyn Progress,
) -> Result<Vec<Chosen>, String> {
    if options.c_grid.len() <= 1 {
        let c = options.c_grid.first().copied().unwrap_or(1000.0);
        return Ok(outer
            .iter()
            .map(|_| Chosen {
                c,
                inner_error: Vec::new(),
            })
            .collect());
    }
    // Each outer fold's inner split of its training pairs.
    let inner: Vec<Vec<u32>> = outer
        .iter()
        .map(|o| {
            let owned: Vec<Pair> = o.train.iter().map(|p| **p).collect();
            assign_folds(
                &owned,
                0,
                options.inner_folds,
                Split::Comparison,
                o.seed ^ 0x5eed,
            )
        })
        .collect();
    let jobs: Vec<(usize, usize, u32)> = (0..outer.len())
        .flat_map(|o| {
            (0..options.c_grid.len())
                .flat_map(move |c| (0..options.inner_folds as u32).map(move |j| (o, c, j)))
        })
        .collect();
    let errors: Vec<Result<ErrorCount, String>> = jobs
        .par_iter()
        .map(|&(o, ci, j)| {
            let (val, fit) = split_off(outer[o].train.iter().copied(), &inner[o], j);
            let seed = outer[o].seed;
            let mut e = ErrorCount::default();
            if !fit.is_empty() && !val.is_empty() {
                let m = ranker.fit(
                    &fit,
                    options.c_grid[ci],
                    seed.wrapping_add(j as u64),
                    &vertices_of(&val),
                )?;
                e.add(pairwise_error(&val, &|mm, v| m.score(mm, v)));
            }
            progress.advance(1);
            Ok(e)
        })
        .collect();
    let mut sums = vec![vec![ErrorCount::default(); options.c_grid.len()]; outer.len()];
    for (&(o, ci, _), e) in jobs.iter().zip(errors) {
        sums[o][ci].add(e?);
    }
    Ok(sums
        .into_iter()
        .map(|per_c| {
            let errors: Vec<(f64, f64)> = options
                .c_grid
                .iter()
                .zip(per_c)
                .map(|(&c, e)| (c, e.percent()))
                .collect();
            let best = errors
                .iter()
                .fold(errors[0], |b, &x| if x.1 < b.1 { x } else { b });
            Chosen {
                c: best.0,
                inner_error: errors,
            }
        })
        .collect())
}
