//! The deep ranking (section 4) as a cross-validatable [`Ranker`].
//!
//! The depth patches of every labelled vertex are rendered once ([`saliency::train::build_pool`])
//! and shared by every fit: a fit trains a network on its comparisons' patch pairs
//! ([`saliency::train::train`]) and scores a vertex as the mean network output over the vertex's
//! patches in the pool (its visible views in the standard and the rotated view sets), which is
//! the paper's per-vertex saliency before blending (section 4.3).

use crate::cv::{Ranker, Scorer};
use progress::Silent;
use rankings::Pair;
use saliency::network::{Workspace, forward};
use saliency::train::{Comparison, PatchPool, build_pool, train};
use saliency::{SaliencyError, TrainOptions};
use std::collections::HashMap;

pub struct DeepRanker {
    pub options: TrainOptions,
    /// Training settings used when choosing C in the inner folds (fewer passes keep the
    /// paper's 7 x 5 inner fits per outer fold affordable); `None` uses `options`.
    pub search_options: Option<TrainOptions>,
    pool: PatchPool,
    /// The meshes, for scoring blended maps.
    meshes: Vec<mesh::Mesh>,
}

impl DeepRanker {
    /// Renders the patches of every vertex `pairs` name.
    pub fn new(
        meshes: &[mesh::Mesh],
        pairs: &[Pair],
        options: TrainOptions,
        progress: &dyn progress::Progress,
    ) -> Result<DeepRanker, SaliencyError> {
        let comps: Vec<Comparison> = pairs.iter().map(to_comparison).collect();
        let pool = build_pool(meshes, &comps, &options, progress)?;
        Ok(DeepRanker {
            options,
            search_options: None,
            pool,
            meshes: meshes.to_vec(),
        })
    }

    fn fit_with(
        &self,
        options: &TrainOptions,
        train_pairs: &[&Pair],
        score: &[(u32, u32)],
    ) -> Result<Box<dyn Scorer>, String> {
        let comps: Vec<Comparison> = train_pairs.iter().map(|p| to_comparison(p)).collect();
        let trained = train(&self.pool, &comps, options, &Silent).map_err(|e| e.to_string())?;
        let net = trained.network;
        if let Some(blend) = options.blend {
            return self.blended_scores(&net, options, blend, score);
        }
        // Gather the rows of every vertex to score, run them through the network in one
        // batch per fixed-size chunk, and average per vertex.
        let mut rows: Vec<f32> = Vec::new();
        let mut spans = Vec::with_capacity(score.len());
        for &(m, v) in score {
            let (start, count) = self.pool.rows_of(m, v);
            spans.push((rows.len() / self.pool.inputs, count as usize));
            for r in start..start + count {
                rows.extend_from_slice(self.pool.patch(r));
            }
        }
        let n = rows.len() / self.pool.inputs.max(1);
        let mut out = vec![0f32; n];
        const CHUNK: usize = 2048;
        use rayon::prelude::*;
        out.par_chunks_mut(CHUNK).enumerate().for_each(|(c, o)| {
            let mut ws = Workspace::new();
            let first = c * CHUNK;
            let input = &rows[first * self.pool.inputs..(first + o.len()) * self.pool.inputs];
            forward(&net, input, o.len(), &mut ws);
            o.copy_from_slice(&ws.outputs()[..o.len()]);
        });
        let scores = score
            .iter()
            .zip(&spans)
            .map(|(&k, &(first, count))| {
                let mean = if count == 0 {
                    0.0
                } else {
                    out[first..first + count].iter().sum::<f32>() / count as f32
                };
                (k, mean)
            })
            .collect();
        Ok(Box::new(DeepScores(scores)))
    }

    /// Scores as the blended per-vertex map of every mesh `score` names.
    fn blended_scores(
        &self,
        net: &saliency::network::Network<f32>,
        options: &TrainOptions,
        blend: saliency::blend::BlendOptions,
        score: &[(u32, u32)],
    ) -> Result<Box<dyn Scorer>, String> {
        let mut model = saliency::Model::new("eval", net, &options.views, &options.patch, None);
        model.blend = Some(blend);
        let mut by_mesh: std::collections::BTreeMap<u32, Vec<u32>> = Default::default();
        for &(m, v) in score {
            by_mesh.entry(m).or_default().push(v);
        }
        let infer = saliency::InferOptions::default();
        let mut scores = HashMap::with_capacity(score.len());
        for (m, vertices) in by_mesh {
            let mesh = self
                .meshes
                .get(m as usize)
                .ok_or_else(|| format!("no mesh {m} to score"))?;
            let s = saliency::vertex_saliency(mesh, &model, &infer, &Silent)
                .map_err(|e| e.to_string())?;
            for v in vertices {
                scores.insert((m, v), s.values[v as usize]);
            }
        }
        Ok(Box::new(DeepScores(scores)))
    }
}

fn to_comparison(p: &Pair) -> Comparison {
    Comparison {
        mesh: p.mesh,
        a: p.a,
        b: p.b,
        relation: p.relation,
    }
}

struct DeepScores(HashMap<(u32, u32), f32>);

impl Scorer for DeepScores {
    fn score(&self, mesh: u32, vertex: u32) -> f32 {
        self.0.get(&(mesh, vertex)).copied().unwrap_or(0.0)
    }
}

impl Ranker for DeepRanker {
    fn name(&self) -> &str {
        "deep"
    }

    fn fit(
        &self,
        train_pairs: &[&Pair],
        c: f64,
        seed: u64,
        score: &[(u32, u32)],
    ) -> Result<Box<dyn Scorer>, String> {
        let mut o = self.options.clone();
        o.loss.c = c as f32;
        o.seed = seed;
        self.fit_with(&o, train_pairs, score)
    }
}

/// The same ranker with the inner-search settings, for [`crate::cv::CvOptions`] runs that choose
/// C with cheaper fits.
pub struct SearchView<'a>(pub &'a DeepRanker);

impl Ranker for SearchView<'_> {
    fn name(&self) -> &str {
        "deep"
    }

    fn fit(
        &self,
        train_pairs: &[&Pair],
        c: f64,
        seed: u64,
        score: &[(u32, u32)],
    ) -> Result<Box<dyn Scorer>, String> {
        let mut o = self
            .0
            .search_options
            .clone()
            .unwrap_or_else(|| self.0.options.clone());
        o.loss.c = c as f32;
        o.seed = seed;
        self.0.fit_with(&o, train_pairs, score)
    }
}
