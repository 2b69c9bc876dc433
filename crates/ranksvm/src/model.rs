//! The RankSVM model file and scoring.
//!
//! The file is JSON in the same family as the deep-ranking model files: a `format` tag, a
//! `version`, and a `kind` (`"ranksvm"` here) that `tactile saliency --model` dispatches on.

use descriptors::{FeatureOptions, vertex_features};
use mesh::Mesh;

pub const MODEL_KIND: &str = "ranksvm";
pub const FORMAT: &str = "tactile-ranksvm-model";
pub const VERSION: u32 = 1;

/// A trained linear saliency `w · ((f(v) − mean) / scale)`.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LinearModel {
    pub format: String,
    pub version: u32,
    pub kind: String,
    pub modality: String,
    pub features: FeatureOptions,
    pub feature_names: Vec<String>,
    pub mean: Vec<f64>,
    pub scale: Vec<f64>,
    pub weights: Vec<f64>,
    pub c: f64,
    /// Free-form training metadata (rankings hash, pairs, Newton steps, loss).
    pub training: serde_json::Value,
}

/// Why a model file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error("not a tactile model file: {0}")]
    Json(#[from] serde_json::Error),
    #[error("format `{0}` is not a tactile model file")]
    Format(String),
    #[error("model kind `{found}`, expected `{MODEL_KIND}`")]
    Kind { found: String },
    #[error(
        "model file version {found}; this tactile reads version {VERSION}: retrain the model or use a matching tactile"
    )]
    Version { found: u32 },
    #[error(
        "the model has {weights} weights, {mean} means and {scale} scales but its features have {dims} dimensions"
    )]
    Sizes {
        weights: usize,
        mean: usize,
        scale: usize,
        dims: usize,
    },
}

impl LinearModel {
    /// Standardisation from the feature rows of the training vertices (row-major, `dims` wide).
    pub fn standardisation(rows: &[f64], dims: usize) -> (Vec<f64>, Vec<f64>) {
        let n = (rows.len() / dims).max(1) as f64;
        let mut mean = vec![0.0; dims];
        for r in rows.chunks_exact(dims) {
            for k in 0..dims {
                mean[k] += r[k] / n;
            }
        }
        let mut var = vec![0.0; dims];
        for r in rows.chunks_exact(dims) {
            for k in 0..dims {
                var[k] += (r[k] - mean[k]).powi(2) / n;
            }
        }
        let scale = var
            .iter()
            .map(|v| if v.sqrt() > 1e-12 { v.sqrt() } else { 1.0 })
            .collect();
        (mean, scale)
    }

    pub fn standardise(&self, row: &[f32]) -> Vec<f64> {
        row.iter()
            .zip(&self.mean)
            .zip(&self.scale)
            .map(|((x, m), s)| (*x as f64 - m) / s)
            .collect()
    }

    /// The linear saliency of every vertex of a mesh.
    pub fn score_mesh(&self, mesh: &Mesh) -> Vec<f32> {
        let all: Vec<u32> = (0..mesh.positions.len() as u32).collect();
        let f = vertex_features(mesh, &all, &self.features);
        f.chunks_exact(self.features.dims())
            .map(|row| {
                self.standardise(row)
                    .iter()
                    .zip(&self.weights)
                    .map(|(x, w)| x * w)
                    .sum::<f64>() as f32
            })
            .collect()
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a model serialises")
    }

    /// Reads and checks a model file.
    pub fn from_json(text: &str) -> Result<LinearModel, ModelError> {
        let m: LinearModel = serde_json::from_str(text)?;
        if m.format != FORMAT {
            return Err(ModelError::Format(m.format));
        }
        if m.kind != MODEL_KIND {
            return Err(ModelError::Kind { found: m.kind });
        }
        if m.version != VERSION {
            return Err(ModelError::Version { found: m.version });
        }
        let dims = m.features.dims();
        if m.weights.len() != dims || m.mean.len() != dims || m.scale.len() != dims {
            return Err(ModelError::Sizes {
                weights: m.weights.len(),
                mean: m.mean.len(),
                scale: m.scale.len(),
                dims,
            });
        }
        Ok(m)
    }
}
