//! The model file: a trained network with everything needed to use it the way it was trained.
//!
//! JSON (serde_json with lossless float round trips), one object:
//!
//! ```json
//! {
//!   "format": "tactile-saliency-model",
//!   "version": 1,
//!   "modality": "grasp",
//!   "network": {"kind": "mlp", "hidden_activation": "tanh", "output_activation": "sigmoid",
//!               "sizes": [225, 100, 100, 50, 20, 1],
//!               "layers": [{"weights": [...out x in, row-major...], "biases": [...]}, ...]},
//!   "views": {"directions": {"kind": "cube14"}, "image_px": 300,
//!             "scale": {"mode": "fit", "margin": 0.05},
//!             "visibility_tolerance_px": 1.5, "fallback_views": 3},
//!   "patch": {"window_px": 75, "stride_px": 5, "background": 2.0},
//!   "blend": {"iterations": 2, "neighbour_weight": 0.5, "radius": 0.08},
//!   "training": {"rankings_sha256": "...", "passes": 100, "seed": 1, "final_loss": 12.5,
//!                "loss_per_pass": [...], ...}
//! }
//! ```
//!
//! `blend` (optional) is the blending the model is meant to be used with (chosen with it, by
//! held-out error; `tactile train --blend-radius`, and `--blend-crease-deg` for the optional
//! `"crease": {"angle_deg": 30.0, "share": 0.5}` in it): inference uses it unless told otherwise,
//! and the paper's two one-ring passes where a file has none.
//!
//! Reading checks the format name and version first (so a file from a future version says so
//! instead of failing on a missing field), then the network's shape against its sizes and the
//! patch size, and that every weight is finite. Nothing time-dependent is stored, so the same
//! training run writes the same bytes.

use crate::blend::BlendOptions;
use crate::network::{Layer, Network};
use crate::patches::PatchOptions;
use crate::train::Optimizer;
use crate::views::ViewOptions;
use serde::{Deserialize, Serialize};
use std::io::{Read, Write};

/// The `format` value of every model file.
pub const FORMAT: &str = "tactile-saliency-model";
/// The format version this build reads and writes.
pub const VERSION: u32 = 1;

/// Why a model file cannot be used. Each message says what to do.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    #[error("cannot read the model: {0}")]
    Io(String),
    #[error("not a model file: {0}")]
    NotAModel(String),
    #[error(
        "model format version {found}, but this tactile reads version {supported}: retrain the model with this version (`tactile train`) or use the tactile that wrote it"
    )]
    Version { found: u64, supported: u32 },
    #[error("the model file is damaged: {0}")]
    Damaged(String),
    #[error("the network does not fit its settings: {0}")]
    Shape(String),
    #[error(
        "layer {layer} has a non-finite {what} at index {index}: the model is damaged or training diverged"
    )]
    NonFinite {
        layer: usize,
        what: &'static str,
        index: usize,
    },
}

/// The network as stored.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NetworkSpec {
    /// "mlp": fully connected layers.
    pub kind: String,
    /// "tanh".
    pub hidden_activation: String,
    /// "sigmoid".
    pub output_activation: String,
    pub sizes: Vec<usize>,
    pub layers: Vec<Layer<f32>>,
}

/// How a model was trained.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrainingInfo {
    /// SHA-256 of the rankings file's bytes, when trained from one.
    pub rankings_sha256: Option<String>,
    pub comparisons: usize,
    pub inequalities: usize,
    pub equalities: usize,
    pub meshes: usize,
    pub patch_pairs_per_pass: usize,
    pub optimizer: Optimizer,
    pub learning_rate: f32,
    /// See [`crate::TrainOptions::final_lr_fraction`] (files without it trained at a constant rate).
    #[serde(default = "one")]
    pub final_lr_fraction: f32,
    pub batch: u32,
    pub c: f32,
    pub margin: f32,
    pub passes: u32,
    pub seed: u64,
    pub view_pairs: u32,
    pub rotations: u32,
    pub init_std: f32,
    pub final_loss: f64,
    pub loss_per_pass: Vec<f64>,
    pub error_per_pass: Vec<f64>,
}

fn one() -> f32 {
    1.0
}

/// A trained saliency model for one modality.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Model {
    pub format: String,
    pub version: u32,
    pub modality: String,
    pub network: NetworkSpec,
    pub views: ViewOptions,
    pub patch: PatchOptions,
    /// The blending inference uses unless told otherwise (absent: [`BlendOptions::default`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub blend: Option<BlendOptions>,
    pub training: Option<TrainingInfo>,
}

impl Model {
    /// A model from a network and the settings it was trained with.
    pub fn new(
        modality: &str,
        network: &Network<f32>,
        views: &ViewOptions,
        patch: &PatchOptions,
        training: Option<TrainingInfo>,
    ) -> Model {
        Model {
            format: FORMAT.into(),
            version: VERSION,
            modality: modality.into(),
            network: NetworkSpec {
                kind: "mlp".into(),
                hidden_activation: "tanh".into(),
                output_activation: "sigmoid".into(),
                sizes: network.sizes.clone(),
                layers: network.layers.clone(),
            },
            views: views.clone(),
            patch: *patch,
            blend: None,
            training,
        }
    }

    /// The network, ready to run.
    pub fn network(&self) -> Network<f32> {
        Network {
            sizes: self.network.sizes.clone(),
            layers: self.network.layers.clone(),
        }
    }

    /// Writes the model as one line of JSON and a newline.
    pub fn write(&self, mut w: impl Write) -> std::io::Result<()> {
        serde_json::to_writer(&mut w, self).map_err(std::io::Error::other)?;
        w.write_all(b"\n")
    }

    /// The model as bytes (what [`Model::write`] writes).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut v = Vec::new();
        self.write(&mut v).expect("writing to memory");
        v
    }

    /// Reads and checks a model.
    pub fn read(mut r: impl Read) -> Result<Model, ModelError> {
        let mut bytes = Vec::new();
        r.read_to_end(&mut bytes)
            .map_err(|e| ModelError::Io(e.to_string()))?;
        Model::from_bytes(&bytes)
    }

    /// Parses and checks a model.
    pub fn from_bytes(bytes: &[u8]) -> Result<Model, ModelError> {
        let value: serde_json::Value = serde_json::from_slice(bytes)
            .map_err(|e| ModelError::NotAModel(format!("not JSON ({e})")))?;
        let obj = value
            .as_object()
            .ok_or_else(|| ModelError::NotAModel("expected a JSON object".into()))?;
        match obj.get("format").and_then(|f| f.as_str()) {
            Some(FORMAT) => {}
            Some(other) => {
                return Err(ModelError::NotAModel(format!(
                    "its format is `{other}`, expected `{FORMAT}`"
                )));
            }
            None => {
                return Err(ModelError::NotAModel(format!(
                    "no `format` field (a tactile model has \"format\": \"{FORMAT}\")"
                )));
            }
        }
        let version = obj
            .get("version")
            .and_then(|v| v.as_u64())
            .ok_or_else(|| ModelError::Damaged("no numeric `version` field".into()))?;
        if version != VERSION as u64 {
            return Err(ModelError::Version {
                found: version,
                supported: VERSION,
            });
        }
        let model: Model =
            serde_json::from_value(value).map_err(|e| ModelError::Damaged(e.to_string()))?;
        model.check()?;
        Ok(model)
    }

    /// Checks the network against its declared sizes, activations and the patch settings.
    pub fn check(&self) -> Result<(), ModelError> {
        let n = &self.network;
        if n.kind != "mlp" || n.hidden_activation != "tanh" || n.output_activation != "sigmoid" {
            return Err(ModelError::Shape(format!(
                "a `{}` network with `{}` hidden and `{}` output activations; this tactile runs `mlp` networks with `tanh` and `sigmoid`",
                n.kind, n.hidden_activation, n.output_activation
            )));
        }
        self.network().check_shape().map_err(ModelError::Shape)?;
        if n.sizes[0] != self.patch.inputs() {
            return Err(ModelError::Shape(format!(
                "the first layer takes {} inputs but the patch settings ({} px window, stride {}) give {}",
                n.sizes[0],
                self.patch.window_px,
                self.patch.stride_px,
                self.patch.inputs()
            )));
        }
        self.views
            .validate()
            .and_then(|_| self.patch.validate())
            .map_err(|e| ModelError::Shape(e.to_string()))?;
        if self.modality.trim().is_empty() {
            return Err(ModelError::Damaged("the modality is empty".into()));
        }
        if let Some(b) = self.blend {
            b.check()
                .map_err(|e| ModelError::Damaged(format!("its blend: {e}")))?;
        }
        for (l, layer) in n.layers.iter().enumerate() {
            if let Some(i) = layer.weights.iter().position(|w| !w.is_finite()) {
                return Err(ModelError::NonFinite {
                    layer: l + 1,
                    what: "weight",
                    index: i,
                });
            }
            if let Some(i) = layer.biases.iter().position(|w| !w.is_finite()) {
                return Err(ModelError::NonFinite {
                    layer: l + 1,
                    what: "bias",
                    index: i,
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::network::DEFAULT_SIZES;

    fn model() -> Model {
        let net = Network::init(&DEFAULT_SIZES, 0.1, 3);
        Model::new(
            "grasp",
            &net,
            &ViewOptions::default(),
            &PatchOptions::default(),
            None,
        )
    }

    #[test]
    fn round_trip_is_lossless() {
        let mut m = model();
        // Awkward floats: subnormals, extremes, values near rounding boundaries.
        let w = &mut m.network.layers[0].weights;
        w[0] = f32::MIN_POSITIVE / 3.0;
        w[1] = f32::MAX;
        w[2] = -1.0e-38;
        w[3] = 0.1 + 0.2;
        w[4] = 16777217.0;
        w[5] = -0.0;
        let bytes = m.to_bytes();
        let back = Model::from_bytes(&bytes).unwrap();
        for (a, b) in m.network.layers.iter().zip(&back.network.layers) {
            for (x, y) in a
                .weights
                .iter()
                .zip(&b.weights)
                .chain(a.biases.iter().zip(&b.biases))
            {
                assert_eq!(x.to_bits(), y.to_bits());
            }
        }
        assert_eq!(back, m);
        assert_eq!(back.to_bytes(), bytes);
    }

    /// A model's blending travels with it; a file without one reads as none and keeps its bytes.
    #[test]
    fn the_blending_round_trips_and_files_without_it_keep_their_bytes() {
        let plain = model();
        let bytes = plain.to_bytes();
        assert!(!String::from_utf8_lossy(&bytes).contains("\"blend\""));
        assert_eq!(Model::from_bytes(&bytes).unwrap().blend, None);
        let mut blended = model();
        blended.blend = Some(BlendOptions {
            radius: Some(0.1),
            ..BlendOptions::default()
        });
        let back = Model::from_bytes(&blended.to_bytes()).unwrap();
        assert_eq!(back.blend, blended.blend);
        assert_eq!(back.to_bytes(), blended.to_bytes());
        assert!(!String::from_utf8_lossy(&back.to_bytes()).contains("crease"));
        // A crease setting travels too, and one out of range is refused on reading.
        let mut creased = blended.clone();
        creased.blend.as_mut().unwrap().crease = Some(crate::blend::Crease::PROFILE);
        let back = Model::from_bytes(&creased.to_bytes()).unwrap();
        assert_eq!(back.blend, creased.blend);
        creased.blend.as_mut().unwrap().crease = Some(crate::blend::Crease {
            angle_deg: 30.0,
            share: 1.5,
        });
        let err = Model::from_bytes(&creased.to_bytes())
            .unwrap_err()
            .to_string();
        assert!(err.contains("crease share 1.5"), "{err}");
    }

    #[test]
    fn a_million_random_floats_survive_the_round_trip() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let v: Vec<f32> = (0..1_000_000)
            .map(|_| {
                f32::from_bits(
                    rng.random::<u32>() & 0x7F7F_FFFF | (rng.random::<u32>() & 0x8000_0000),
                )
            })
            .collect();
        let s = serde_json::to_string(&v).unwrap();
        let back: Vec<f32> = serde_json::from_str(&s).unwrap();
        for (a, b) in v.iter().zip(&back) {
            assert_eq!(a.to_bits(), b.to_bits(), "{a}");
        }
    }

    #[test]
    fn wrong_version_and_shapes_are_clear_errors() {
        let text = String::from_utf8(model().to_bytes()).unwrap();
        let e = Model::from_bytes(
            text.replacen("\"version\":1", "\"version\":7", 1)
                .as_bytes(),
        )
        .unwrap_err();
        assert_eq!(
            e,
            ModelError::Version {
                found: 7,
                supported: 1
            }
        );
        assert!(e.to_string().contains("version 7"));
        let e = Model::from_bytes(b"{\"a\": 1}").unwrap_err();
        assert!(matches!(e, ModelError::NotAModel(_)), "{e}");
        let e = Model::from_bytes(b"[1, 2").unwrap_err();
        assert!(matches!(e, ModelError::NotAModel(_)), "{e}");

        let mut m = model();
        m.network.layers[2].biases.push(0.0);
        let e = Model::from_bytes(&m.to_bytes()).unwrap_err();
        assert!(
            matches!(e, ModelError::Shape(_)) && e.to_string().contains("layer 3"),
            "{e}"
        );

        let mut m = model();
        m.patch.stride_px = 3; // 25 x 25 inputs, but the network takes 225
        let e = Model::from_bytes(&m.to_bytes()).unwrap_err();
        assert!(e.to_string().contains("225 inputs"), "{e}");

        let mut m = model();
        m.network.sizes[2] = 99;
        assert!(matches!(
            Model::from_bytes(&m.to_bytes()).unwrap_err(),
            ModelError::Shape(_)
        ));

        let text = String::from_utf8(model().to_bytes()).unwrap();
        let cut = &text[..text.len() / 2];
        assert!(Model::from_bytes(cut.as_bytes()).is_err());
    }
}
