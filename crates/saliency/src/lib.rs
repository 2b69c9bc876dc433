//! Tactile saliency: the method of *Tactile Mesh Saliency* (Lau et al., SIGGRAPH 2016), section 4
//! (multi-view deep ranking) with section 5's blending and mapping.
//!
//! The pipeline, one module per stage:
//!
//! | stage | module | paper |
//! |---|---|---|
//! | resting pose: base down, yaw from the footprint (not in the paper) | [`pose`] | |
//! | viewpoints, scale modes, framing | [`views`] | 4.1 |
//! | depth images (the `raster` crate), parallel over views | [`depth`] | 4.1 |
//! | which views see each vertex, occlusion fallback | [`visibility`] | 4.1, 4.3 |
//! | depth patches (75 x 75 window, stride 5, 15 x 15) | [`patches`] | 4.1, fig. 3 |
//! | the network (tanh hidden, sigmoid output), batched GEMMs | [`network`], [`matmul`] | 4.2, fig. 3 |
//! | the ranking loss and its gradient | [`loss`] | 4.2, eqs. 1-9 |
//! | training: patch pool, view pairs, batch GD or Adam | [`train`] | 4.1, 4.2, 5 |
//! | the model file | [`model`] | |
//! | inference: mean over views, confidence | [`infer`] | 4.3, 8 |
//! | one-ring blending | [`blend`] | 5 |
//! | mapping to [0, 1] keeping the order | [`rank`] | 5 |
//! | loss curve CSV and SVG | [`plot`] | fig. 8 |
//!
//! Entry points: [`train::build_pool`] + [`train::train`] (or [`train_model`]) to learn a model
//! from meshes and comparisons, [`infer::vertex_saliency`] to use one. Meshes are in millimetres;
//! vertex indices are the canonical numbering (`meshio::canonical`). The library does no file
//! I/O: readers take `impl Read`, writers `impl Write`.

pub mod axes;
pub mod blend;
pub mod denormals;
pub mod depth;
pub mod infer;
pub mod loss;
pub mod matmul;
pub mod model;
pub mod network;
pub mod patches;
pub mod plot;
pub mod pose;
pub mod rank;
pub mod real;
pub mod synthetic;
pub mod train;
pub mod views;
pub mod visibility;

pub use infer::{InferOptions, VertexSaliency, vertex_saliency};
pub use model::{Model, ModelError, TrainingInfo};
pub use train::{Comparison, Optimizer, TrainOptions, Trained};

use mesh::Mesh;
use progress::Progress;

/// Why saliency could not be computed or trained. Each message says how to fix the input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SaliencyError {
    #[error("the mesh has no vertices")]
    EmptyMesh,
    #[error("the mesh has no extent (all vertices at one point): give a mesh with some size")]
    DegenerateMesh,
    #[error(
        "the mesh is {diameter_mm:.1} mm across: at {mm_per_pixel} mm per pixel its depth images would need {needed_px} px, more than the {max_px} px allowed; use --mm-per-pixel {fitting_mm_per_pixel:.3} or more, or fit scale"
    )]
    ImageTooLarge {
        diameter_mm: f32,
        mm_per_pixel: f32,
        needed_px: u64,
        max_px: u32,
        fitting_mm_per_pixel: f32,
    },
    #[error("invalid setting: {0}")]
    Options(String),
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error("no comparison has patches for both its vertices: nothing to train on")]
    NoComparisons,
    #[error("comparison {comparison} names mesh {mesh}, but only {meshes} meshes were given")]
    MeshIndex {
        comparison: usize,
        mesh: u32,
        meshes: usize,
    },
    #[error(
        "comparison {comparison} names vertex {vertex} of mesh {mesh}, which has {vertex_count} vertices"
    )]
    Vertex {
        comparison: usize,
        mesh: u32,
        vertex: u32,
        vertex_count: usize,
    },
    #[error("mesh {mesh}: {error}")]
    InMesh {
        mesh: u32,
        error: Box<SaliencyError>,
    },
    #[error(
        "training diverged (the loss became infinite or NaN) in pass {pass}: lower the learning rate (now {learning_rate})"
    )]
    Diverged { pass: u32, learning_rate: f32 },
}

/// Facts about the training run that the model file records but training itself does not know.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrainingSource {
    pub modality: String,
    /// SHA-256 of the rankings file, when there is one.
    pub rankings_sha256: Option<String>,
}

/// Trains a model end to end: builds the patch pool, trains, and packs the model file with its
/// training metadata.
pub fn train_model(
    meshes: &[Mesh],
    comparisons: &[Comparison],
    options: &TrainOptions,
    source: &TrainingSource,
    progress: &dyn Progress,
) -> Result<(Model, Trained), SaliencyError> {
    let pool = train::build_pool(meshes, comparisons, options, progress)?;
    let trained = train::train(&pool, comparisons, options, progress)?;
    let model = pack_model(meshes.len(), options, source, &trained);
    Ok((model, trained))
}

/// The model file for a finished training run.
pub fn pack_model(
    meshes: usize,
    options: &TrainOptions,
    source: &TrainingSource,
    trained: &Trained,
) -> Model {
    let info = TrainingInfo {
        rankings_sha256: source.rankings_sha256.clone(),
        comparisons: trained.comparisons_used,
        inequalities: trained.inequalities,
        equalities: trained.equalities,
        meshes,
        patch_pairs_per_pass: trained.patch_pairs_per_pass,
        optimizer: options.optimizer,
        learning_rate: options.learning_rate,
        final_lr_fraction: options.final_lr_fraction,
        batch: options.batch,
        c: options.loss.c,
        margin: options.loss.margin,
        passes: options.passes,
        seed: options.seed,
        view_pairs: options.view_pairs,
        rotations: options.rotations,
        init_std: options.init_std,
        final_loss: trained.loss_per_pass.last().copied().unwrap_or(f64::NAN),
        loss_per_pass: trained.loss_per_pass.clone(),
        error_per_pass: trained.error_per_pass.clone(),
    };
    let mut model = Model::new(
        &source.modality,
        &trained.network,
        &options.views,
        &options.patch,
        Some(info),
    );
    model.blend = options.blend;
    model
}
