//! The RankSVM baseline as a cross-validatable [`Ranker`]: descriptors are computed once for
//! every vertex any comparison names, then each fit standardises on its training vertices and
//! runs primal Newton.

use crate::cv::{Ranker, Scorer};
use descriptors::{FeatureOptions, vertex_features};
use mesh::Mesh;
use rankings::{Pair, Relation};
use ranksvm::{LinearModel, NewtonOptions, NewtonReport, Pairs, train_newton};
use std::collections::HashMap;

/// Cached features of the vertices the comparisons name.
pub struct LinearRanker {
    pub options: FeatureOptions,
    dims: usize,
    features: HashMap<(u32, u32), Vec<f64>>,
}

impl LinearRanker {
    /// Computes features for every vertex named in `pairs` (`meshes[p.mesh]`).
    pub fn new(meshes: &[Mesh], pairs: &[Pair], options: FeatureOptions) -> LinearRanker {
        let dims = options.dims();
        let mut wanted: Vec<Vec<u32>> = vec![Vec::new(); meshes.len()];
        for p in pairs {
            wanted[p.mesh as usize].push(p.a);
            wanted[p.mesh as usize].push(p.b);
        }
        let mut features = HashMap::new();
        for (m, list) in wanted.iter_mut().enumerate() {
            list.sort_unstable();
            list.dedup();
            if list.is_empty() {
                continue;
            }
            let rows = vertex_features(&meshes[m], list, &options);
            for (v, row) in list.iter().zip(rows.chunks_exact(dims)) {
                features.insert((m as u32, *v), row.iter().map(|&x| x as f64).collect());
            }
        }
        LinearRanker {
            options,
            dims,
            features,
        }
    }

    /// Trains a model file on all of `pairs` with `c`.
    pub fn train_model(
        &self,
        pairs: &[&Pair],
        c: f64,
        modality: &str,
    ) -> (LinearModel, NewtonReport) {
        let (mean, scale) = self.standardisation(pairs);
        let (w, report) = self.solve(pairs, c, &mean, &scale);
        let model = LinearModel {
            format: ranksvm::model::FORMAT.into(),
            version: ranksvm::model::VERSION,
            kind: ranksvm::MODEL_KIND.into(),
            modality: modality.into(),
            feature_names: self.options.names(),
            features: self.options.clone(),
            mean,
            scale,
            weights: w,
            c,
            training: serde_json::json!({
                "pairs": pairs.len(),
                "newton_steps": report.steps,
                "final_loss": report.loss,
                "converged": report.converged,
            }),
        };
        (model, report)
    }

    fn standardisation(&self, pairs: &[&Pair]) -> (Vec<f64>, Vec<f64>) {
        let mut keys: Vec<(u32, u32)> = pairs
            .iter()
            .flat_map(|p| [(p.mesh, p.a), (p.mesh, p.b)])
            .collect();
        keys.sort_unstable();
        keys.dedup();
        let rows: Vec<f64> = keys
            .iter()
            .flat_map(|k| self.features[k].iter().copied())
            .collect();
        LinearModel::standardisation(&rows, self.dims)
    }

    fn standardised(&self, key: (u32, u32), mean: &[f64], scale: &[f64]) -> Vec<f64> {
        self.features[&key]
            .iter()
            .zip(mean)
            .zip(scale)
            .map(|((x, m), s)| (x - m) / s)
            .collect()
    }

    fn solve(
        &self,
        pairs: &[&Pair],
        c: f64,
        mean: &[f64],
        scale: &[f64],
    ) -> (Vec<f64>, NewtonReport) {
        let mut d = Pairs::new(self.dims);
        for p in pairs {
            let a = self.standardised((p.mesh, p.a), mean, scale);
            let b = self.standardised((p.mesh, p.b), mean, scale);
            match p.relation {
                Relation::More => d.push_inequality(&a, &b),
                Relation::Same => d.push_equality(&a, &b),
            }
        }
        train_newton(
            &d,
            &NewtonOptions {
                c,
                ..Default::default()
            },
        )
    }
}

/// One linear score per cached vertex.
struct LinearScores(HashMap<(u32, u32), f32>);

impl Scorer for LinearScores {
    fn score(&self, mesh: u32, vertex: u32) -> f32 {
        self.0.get(&(mesh, vertex)).copied().unwrap_or(0.0)
    }
}

impl Ranker for LinearRanker {
    fn name(&self) -> &str {
        "ranksvm"
    }

    fn fit(
        &self,
        train: &[&Pair],
        c: f64,
        _seed: u64,
        score: &[(u32, u32)],
    ) -> Result<Box<dyn Scorer>, String> {
        let (mean, scale) = self.standardisation(train);
        let (w, _) = self.solve(train, c, &mean, &scale);
        let scores = score
            .iter()
            .filter(|k| self.features.contains_key(k))
            .map(|&k| {
                let s: f64 = self
                    .standardised(k, &mean, &scale)
                    .iter()
                    .zip(&w)
                    .map(|(x, w)| x * w)
                    .sum();
                (k, s as f32)
            })
            .collect();
        Ok(Box::new(LinearScores(scores)))
    }
}
