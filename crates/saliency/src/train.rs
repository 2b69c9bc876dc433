//! Training the deep-ranking network (paper sections 4.1, 4.2 and 5).
//!
//! 1. [`build_pool`]: each mesh is rendered from every view (and, with `rotations` > 0, from
//!    that many randomly turned copies of the view set), and every labelled vertex gets one depth
//!    patch per view that sees it (or its least-occluded views, section 4.3).
//! 2. Every pass, each comparison (vA, vB) becomes up to `view_pairs` patch pairs
//!    (x_A^(view i), x_B^(view j)), drawn without repetition from the views where each vertex is
//!    visible; the two vertices may use different views (section 4.1). The pairs are shuffled and
//!    cut into batches of `batch`.
//! 3. Each batch runs forward and backward as batched matrix products, its two halves on two
//!    cores, and updates W and b with the paper's batch gradient descent (equations 10 and 11,
//!    learning rate 1e-4) or with Adam (an option; learning rate 1e-3 by default).
//!
//! Deterministic for a seed: the initial weights, the view rotations, the view pairs and their
//! order come from seeded ChaCha generators, each batch is split into the same two halves
//! whatever the thread count, and the halves' gradients are summed in a fixed order.

use crate::SaliencyError;
use crate::depth::render_views;
use crate::loss::{LossOptions, PairStats, add_regulariser_gradient, batch_gradient, count};
use crate::network::{DEFAULT_SIZES, Network, Workspace};
use crate::patches::{PatchOptions, Sampler, UpAxis};
use crate::synthetic::random_rotation;
use crate::views::{Frame, ViewOptions, viewpoints};
use crate::visibility::vertex_views;
use glam::Quat;
use mesh::Mesh;
use progress::Progress;
use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rankings::Relation;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// One comparison: vertex `a` of mesh `mesh` against vertex `b` (`More`: a is more salient).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Comparison {
    pub mesh: u32,
    pub a: u32,
    pub b: u32,
    pub relation: Relation,
}

/// How the weights are updated.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Optimizer {
    /// The paper's batch gradient descent: w -= lr * dL/dw (equations 10, 11).
    Paper,
    /// Adam (Kingma and Ba 2015) on the same gradient; not in the paper.
    Adam {
        beta1: f32,
        beta2: f32,
        epsilon: f32,
    },
}

impl Optimizer {
    pub fn adam() -> Optimizer {
        Optimizer::Adam {
            beta1: 0.9,
            beta2: 0.999,
            epsilon: 1e-8,
        }
    }

    /// The default learning rate: 1e-4 for the paper's descent, 1e-3 for Adam.
    pub fn default_learning_rate(&self) -> f32 {
        match self {
            Optimizer::Paper => 1e-4,
            Optimizer::Adam { .. } => 1e-3,
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            Optimizer::Paper => "paper",
            Optimizer::Adam { .. } => "adam",
        }
    }
}

/// Every training setting, with the paper's defaults where it gives them.
#[derive(Clone, Debug, PartialEq)]
pub struct TrainOptions {
    /// Layer sizes, input first (default 225-100-100-50-20-1; the input must equal the patch's
    /// value count).
    pub sizes: Vec<usize>,
    /// Standard deviation of the initial weights and biases (default 0.1, section 5).
    pub init_std: f32,
    pub views: ViewOptions,
    pub patch: PatchOptions,
    pub loss: LossOptions,
    pub optimizer: Optimizer,
    pub learning_rate: f32,
    /// The learning rate falls along a half cosine from `learning_rate` on the first pass to
    /// this fraction of it on the last (default 1: constant, as the paper; not in the paper).
    pub final_lr_fraction: f32,
    /// Keep a copy of the network every this many passes (0, the default: none), for showing
    /// how the saliency map develops over training (paper figure 9).
    pub snapshot_every: u32,
    /// Passes over all comparisons (default 100: "at least 100 times", section 5).
    pub passes: u32,
    /// Patch pairs per batch (default 150; the paper uses 100 to 200).
    pub batch: u32,
    /// Patch pairs drawn per comparison per pass (default 8), without repetition among the
    /// view combinations; all of them when there are fewer.
    pub view_pairs: u32,
    /// Randomly turned copies of the view set rendered per mesh besides the standard one
    /// (default 2; not in the paper): turned about the mesh's up when the views find up
    /// ([`crate::pose::PoseMode::AutoUp`], the default), so the network does not depend on the
    /// yaw, or turned at random altogether (`AsIs`), so it cannot learn the pose instead of the
    /// shape: trained on upright meshes, the
    /// synthetic handle task's error on meshes in random poses falls from 16.6% with 0 to 2.1%
    /// with 2 (`examples/rotation_augmentation.rs`). Training time per pass does not change
    /// (`view_pairs` are drawn from all view sets); rendering and pool memory grow with it.
    pub rotations: u32,
    pub seed: u64,
    /// The blending recorded in the model file for inference (default `None`: the paper's two
    /// one-ring passes); training itself does not use it, evaluation scores the blended map.
    pub blend: Option<crate::blend::BlendOptions>,
}

impl Default for TrainOptions {
    fn default() -> TrainOptions {
        TrainOptions {
            sizes: DEFAULT_SIZES.to_vec(),
            init_std: 0.1,
            views: ViewOptions::default(),
            patch: PatchOptions::default(),
            loss: LossOptions::default(),
            optimizer: Optimizer::Paper,
            learning_rate: Optimizer::Paper.default_learning_rate(),
            final_lr_fraction: 1.0,
            snapshot_every: 0,
            passes: 100,
            batch: 150,
            view_pairs: 8,
            rotations: 2,
            seed: 1,
            blend: None,
        }
    }
}

/// The most weights (biases included) a network may have: 50 million, 0.8 GB in training. The
/// default profiles have about 160,000; `--hidden 100000000` asked for 90 GB and the allocation
/// aborted the process instead of failing with a message.
pub const MAX_WEIGHTS: u64 = 50_000_000;

impl TrainOptions {
    /// Checks the settings against each other.
    pub fn validate(&self) -> Result<(), SaliencyError> {
        self.views.validate()?;
        self.patch.validate()?;
        let bad = |m: String| Err(SaliencyError::Options(m));
        if self.sizes.len() < 2 || self.sizes.contains(&0) || *self.sizes.last().unwrap() != 1 {
            return bad(format!(
                "layer sizes {:?}: give at least two positive sizes ending in 1",
                self.sizes
            ));
        }
        let weights: u128 = self
            .sizes
            .windows(2)
            .map(|w| (w[0] as u128 + 1) * w[1] as u128)
            .sum();
        if weights > MAX_WEIGHTS as u128 {
            return bad(format!(
                "layer sizes {:?}: {weights} weights, more than the {MAX_WEIGHTS} a network may have here (each weight takes 16 bytes in training with its gradient and Adam's moments, so these would need {:.0} GB); use smaller --hidden layers, or a coarser patch (a larger --stride-px)",
                self.sizes,
                weights as f64 * 16.0 / 1e9
            ));
        }
        if self.sizes[0] != self.patch.inputs() {
            return bad(format!(
                "the first layer takes {} inputs but a {} px window with stride {} gives {} x {} = {} values",
                self.sizes[0],
                self.patch.window_px,
                self.patch.stride_px,
                self.patch.side(),
                self.patch.side(),
                self.patch.inputs()
            ));
        }
        if let Some(b) = self.blend {
            b.check().map_err(SaliencyError::Options)?;
        }
        if !(self.final_lr_fraction > 0.0 && self.final_lr_fraction <= 1.0) {
            return Err(SaliencyError::Options(format!(
                "final learning-rate fraction {}: give a number in (0, 1]",
                self.final_lr_fraction
            )));
        }
        if !(self.learning_rate > 0.0 && self.learning_rate.is_finite()) {
            return bad(format!(
                "learning rate {}: give a positive number",
                self.learning_rate
            ));
        }
        if !(self.loss.c > 0.0 && self.loss.c.is_finite()) {
            return bad(format!("C = {}: give a positive number", self.loss.c));
        }
        if !(self.loss.margin > 0.0 && self.loss.margin.is_finite()) {
            return bad(format!(
                "margin {}: give a positive number",
                self.loss.margin
            ));
        }
        if !(self.init_std >= 0.0 && self.init_std.is_finite()) {
            return bad(format!("initial std {}: give a number >= 0", self.init_std));
        }
        if self.passes == 0 || self.batch == 0 || self.view_pairs == 0 {
            return bad("passes, batch and view pairs must each be at least 1".into());
        }
        Ok(())
    }
}

/// Every labelled vertex's depth patches.
#[derive(Clone, Debug, Default)]
pub struct PatchPool {
    /// Values per patch.
    pub inputs: usize,
    /// All patches, row-major (patch count x inputs).
    pub patches: Vec<f32>,
    ranges: HashMap<(u32, u32), (u32, u32)>,
    /// Labelled vertices visible in no view (they use their least-occluded views).
    pub occluded_vertices: usize,
}

impl PatchPool {
    /// Patches in the pool.
    pub fn len(&self) -> usize {
        self.patches.len() / self.inputs.max(1)
    }

    pub fn is_empty(&self) -> bool {
        self.patches.is_empty()
    }

    /// The patch rows of a vertex: first row and count.
    pub fn rows_of(&self, mesh: u32, vertex: u32) -> (u32, u32) {
        self.ranges.get(&(mesh, vertex)).copied().unwrap_or((0, 0))
    }

    /// One patch.
    pub fn patch(&self, row: u32) -> &[f32] {
        let i = self.inputs;
        &self.patches[row as usize * i..(row as usize + 1) * i]
    }
}

/// Renders every mesh and extracts the patches of every vertex some comparison names, in
/// parallel over meshes. Meshes are in millimetres; comparisons index into `meshes`.
pub fn build_pool(
    meshes: &[Mesh],
    comparisons: &[Comparison],
    options: &TrainOptions,
    progress: &dyn Progress,
) -> Result<PatchPool, SaliencyError> {
    options.validate()?;
    let mut needed: Vec<Vec<u32>> = vec![Vec::new(); meshes.len()];
    for (i, c) in comparisons.iter().enumerate() {
        let m = meshes
            .get(c.mesh as usize)
            .ok_or(SaliencyError::MeshIndex {
                comparison: i,
                mesh: c.mesh,
                meshes: meshes.len(),
            })?;
        for v in [c.a, c.b] {
            if v as usize >= m.positions.len() {
                return Err(SaliencyError::Vertex {
                    comparison: i,
                    mesh: c.mesh,
                    vertex: v,
                    vertex_count: m.positions.len(),
                });
            }
            needed[c.mesh as usize].push(v);
        }
    }
    for n in &mut needed {
        n.sort_unstable();
        n.dedup();
    }
    progress.start("render views", meshes.len() as u64);
    let per_mesh: Vec<Result<MeshPatches, SaliencyError>> = meshes
        .par_iter()
        .enumerate()
        .map(|(mi, mesh)| {
            let r = mesh_patches(mesh, mi as u64, &needed[mi], options);
            progress.advance(1);
            r
        })
        .collect();
    progress.finish();
    let inputs = options.patch.inputs();
    let mut pool = PatchPool {
        inputs,
        ..PatchPool::default()
    };
    for (mi, r) in per_mesh.into_iter().enumerate() {
        let (patches, counts, occluded) = r.map_err(|e| SaliencyError::InMesh {
            mesh: mi as u32,
            error: Box::new(e),
        })?;
        let mut row = pool.len() as u32;
        for (&v, &c) in needed[mi].iter().zip(&counts) {
            pool.ranges.insert((mi as u32, v), (row, c));
            row += c;
        }
        pool.patches.extend_from_slice(&patches);
        pool.occluded_vertices += occluded;
    }
    Ok(pool)
}

/// One mesh's share of the pool: the patch values, the patch count per vertex, and how many
/// vertices no view sees.
type MeshPatches = (Vec<f32>, Vec<u32>, usize);

/// The patches of `vertices` (sorted) of one mesh over every view set.
fn mesh_patches(
    mesh: &Mesh,
    mesh_index: u64,
    vertices: &[u32],
    options: &TrainOptions,
) -> Result<MeshPatches, SaliencyError> {
    if vertices.is_empty() {
        return Ok((Vec::new(), Vec::new(), 0));
    }
    let frame = Frame::new(mesh, &options.views)?;
    // The standard view set sees the mesh with its up as screen up; each augmented set turns
    // it about up by a random angle (AutoUp), or at random altogether (AsIs, where there is no
    // up to keep).
    let (up, base) = crate::views::up_rotation(mesh, &options.views, None);
    let sampler = Sampler::new(
        &options.patch,
        frame.depth_unit_mm,
        UpAxis::of(mesh, up.vector()),
    );
    let inputs = sampler.inputs();
    let mut rng = ChaCha8Rng::seed_from_u64(
        options.seed ^ 0x005E_ED0F_F1E5 ^ mesh_index.wrapping_mul(0x9E37_79B9_7F4A_7C15),
    );
    let mut rotations = vec![base];
    for _ in 0..options.rotations {
        rotations.push(match options.views.pose {
            crate::pose::PoseMode::AutoUp | crate::pose::PoseMode::AutoUpFlat => {
                base * Quat::from_rotation_z(rng.random::<f32>() * std::f32::consts::TAU)
            }
            crate::pose::PoseMode::AsIs => random_rotation(&mut rng),
        });
    }
    // Per vertex, its patches from every view set, in view-set order.
    let mut per_vertex: Vec<Vec<f32>> = vec![Vec::new(); vertices.len()];
    let mut occluded = vec![true; vertices.len()];
    for q in rotations {
        let vp = viewpoints(&options.views, q);
        let views = render_views(mesh, &frame, &vp);
        let vv = vertex_views(mesh, &views, vertices, &options.views);
        let grids: Vec<_> = views.iter().map(|v| sampler.grid(v)).collect();
        for (i, &v) in vertices.iter().enumerate() {
            let samples = vv.of(i);
            if samples.iter().any(|s| !s.occluded) {
                occluded[i] = false;
            }
            let out = &mut per_vertex[i];
            for s in samples {
                let view = &views[s.view as usize];
                let zr =
                    Sampler::center_depth(view, s.x as u32, s.y as u32, view.screen[v as usize].z);
                let start = out.len();
                out.resize(start + inputs, 0.0);
                sampler.extract(
                    &grids[s.view as usize],
                    s.x as u32,
                    s.y as u32,
                    zr,
                    &mut out[start..],
                );
            }
        }
    }
    let counts = per_vertex
        .iter()
        .map(|p| (p.len() / inputs) as u32)
        .collect();
    let patches = per_vertex.concat();
    Ok((patches, counts, occluded.iter().filter(|&&o| o).count()))
}

/// A pair of pool rows and what the comparison says about them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PatchPair {
    pub a: u32,
    pub b: u32,
    pub relation: Relation,
}

/// Draws one pass's patch pairs: for each comparison, up to `view_pairs` distinct
/// (view of a, view of b) combinations. Comparisons whose vertices have no patch are skipped.
pub fn sample_pairs(
    pool: &PatchPool,
    comparisons: &[Comparison],
    view_pairs: u32,
    rng: &mut ChaCha8Rng,
) -> Vec<PatchPair> {
    let mut out = Vec::with_capacity(comparisons.len() * view_pairs as usize);
    let mut chosen: Vec<u64> = Vec::with_capacity(view_pairs as usize);
    for c in comparisons {
        let (ra, na) = pool.rows_of(c.mesh, c.a);
        let (rb, nb) = pool.rows_of(c.mesh, c.b);
        if na == 0 || nb == 0 {
            continue;
        }
        let combos = na as u64 * nb as u64;
        if combos <= view_pairs as u64 {
            for i in 0..na {
                for j in 0..nb {
                    out.push(PatchPair {
                        a: ra + i,
                        b: rb + j,
                        relation: c.relation,
                    });
                }
            }
            continue;
        }
        chosen.clear();
        while chosen.len() < view_pairs as usize {
            let k = rng.random_range(0..combos);
            if !chosen.contains(&k) {
                chosen.push(k);
            }
        }
        for &k in &chosen {
            out.push(PatchPair {
                a: ra + (k / nb as u64) as u32,
                b: rb + (k % nb as u64) as u32,
                relation: c.relation,
            });
        }
    }
    out
}

/// What training produced.
#[derive(Clone, Debug)]
pub struct Trained {
    pub network: Network<f32>,
    /// The loss of equation 1 per pass: the mean over the pass's batches of the batch loss
    /// (regulariser plus the batch's unbiased estimate of the data terms), measured before each
    /// batch's update.
    pub loss_per_pass: Vec<f64>,
    /// Per pass, the share of inequality patch pairs ranked wrong (yA <= yB) during the pass.
    pub error_per_pass: Vec<f64>,
    /// Patch pairs in each pass.
    pub patch_pairs_per_pass: usize,
    /// Comparisons used (those whose vertices have patches).
    pub comparisons_used: usize,
    /// The network after every `snapshot_every` passes, with the pass number (1-based).
    pub snapshots: Vec<(u32, Network<f32>)>,
    pub inequalities: usize,
    pub equalities: usize,
}

/// The generator every pass's sampling draws from (the first pass can be reproduced for peer
/// comparisons with [`first_pass_pairs`]).
fn sampling_rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed.wrapping_mul(0x2545_F491_4F6C_DD1D) ^ 0x7061_6972)
}

/// The patch pairs of the first pass, in training order (for exporting the training set).
pub fn first_pass_pairs(
    pool: &PatchPool,
    comparisons: &[Comparison],
    options: &TrainOptions,
) -> Vec<PatchPair> {
    let mut rng = sampling_rng(options.seed);
    let mut pairs = sample_pairs(pool, comparisons, options.view_pairs, &mut rng);
    pairs.shuffle(&mut rng);
    pairs
}

/// Trains a network on a pool. Reports one progress step per pass with the loss as message.
pub fn train(
    pool: &PatchPool,
    comparisons: &[Comparison],
    options: &TrainOptions,
    progress: &dyn Progress,
) -> Result<Trained, SaliencyError> {
    options.validate()?;
    if pool.inputs != options.sizes[0] {
        return Err(SaliencyError::Options(format!(
            "the pool's patches have {} values but the network takes {}",
            pool.inputs, options.sizes[0]
        )));
    }
    let used: Vec<Comparison> = comparisons
        .iter()
        .filter(|c| pool.rows_of(c.mesh, c.a).1 > 0 && pool.rows_of(c.mesh, c.b).1 > 0)
        .copied()
        .collect();
    if used.is_empty() {
        return Err(SaliencyError::NoComparisons);
    }
    // Subnormal floats flushed to zero here and in each batch half (see crate::denormals).
    let _flush = crate::denormals::FlushDenormals::new();
    let mut net = Network::init(&options.sizes, options.init_std, options.seed);
    let mut opt = OptimizerState::new(&net, options.optimizer);
    let mut rng = sampling_rng(options.seed);
    let inputs = pool.inputs;
    let batch = options.batch as usize;
    let c = options.loss.c as f64;
    let margin = options.loss.margin;
    let mut halves = [Half::new(&net), Half::new(&net)];
    let mut loss_per_pass = Vec::with_capacity(options.passes as usize);
    let mut error_per_pass = Vec::with_capacity(options.passes as usize);
    let mut per_pass = 0;
    let mut grad = net.zeros_like();
    let mut snapshots = Vec::new();
    progress.start("train", options.passes as u64);
    for pass in 0..options.passes {
        let t = if options.passes > 1 {
            pass as f32 / (options.passes - 1) as f32
        } else {
            0.0
        };
        let f = options.final_lr_fraction;
        let lr = options.learning_rate
            * (f + (1.0 - f) * 0.5 * (1.0 + (std::f32::consts::PI * t).cos()));
        let mut pairs = sample_pairs(pool, &used, options.view_pairs, &mut rng);
        pairs.shuffle(&mut rng);
        per_pass = pairs.len();
        let relations: Vec<Relation> = pairs.iter().map(|p| p.relation).collect();
        let (ni, ne) = count(&relations);
        let total = pairs.len() as f64;
        let mut loss_sum = 0.0;
        let mut batches = 0usize;
        let mut stats = PairStats::default();
        for chunk in pairs.chunks(batch) {
            let b = chunk.len() as f64;
            // Unbiased weights for a batch of b pairs out of `total` (see crate::loss).
            let w_more = if ni > 0 {
                c * total / (b * ni as f64)
            } else {
                0.0
            };
            let w_same = if ne > 0 {
                c * total / (b * ne as f64)
            } else {
                0.0
            };
            let split = chunk.len().div_ceil(2);
            let (first, second) = chunk.split_at(split);
            let [h0, h1] = &mut halves;
            let net_ref = &net;
            let (s0, s1) = rayon::join(
                || {
                    h0.run(
                        net_ref,
                        pool,
                        first,
                        inputs,
                        (w_more as f32, w_same as f32),
                        margin,
                    )
                },
                || {
                    h1.run(
                        net_ref,
                        pool,
                        second,
                        inputs,
                        (w_more as f32, w_same as f32),
                        margin,
                    )
                },
            );
            // Fixed summation order: first half, then second half, then the regulariser.
            for (g, (a, b)) in grad
                .layers
                .iter_mut()
                .zip(halves[0].grad.layers.iter().zip(&halves[1].grad.layers))
            {
                for ((x, &p), &q) in g.weights.iter_mut().zip(&a.weights).zip(&b.weights) {
                    *x = p + q;
                }
                for ((x, &p), &q) in g.biases.iter_mut().zip(&a.biases).zip(&b.biases) {
                    *x = p + q;
                }
            }
            add_regulariser_gradient(&net, &mut grad);
            let mut s = s0;
            s.add(&s1);
            let batch_loss = net.half_weight_norm2() + s.data_loss;
            if !batch_loss.is_finite() {
                progress.finish();
                return Err(SaliencyError::Diverged {
                    pass: pass + 1,
                    learning_rate: options.learning_rate,
                });
            }
            loss_sum += batch_loss;
            batches += 1;
            stats.add(&s);
            opt.step(&mut net, &grad, lr);
        }
        let loss = loss_sum / batches.max(1) as f64;
        let err = if stats.inequalities > 0 {
            stats.wrong as f64 / stats.inequalities as f64
        } else {
            0.0
        };
        loss_per_pass.push(loss);
        error_per_pass.push(err);
        if options.snapshot_every > 0 && (pass + 1) % options.snapshot_every == 0 {
            snapshots.push((pass + 1, net.clone()));
        }
        progress.message(&format!("loss {loss:.4} error {:.1}%", 100.0 * err));
        progress.advance(1);
    }
    progress.finish();
    let relations: Vec<Relation> = used.iter().map(|c| c.relation).collect();
    let (inequalities, equalities) = count(&relations);
    Ok(Trained {
        network: net,
        loss_per_pass,
        error_per_pass,
        patch_pairs_per_pass: per_pass,
        comparisons_used: used.len(),
        snapshots,
        inequalities,
        equalities,
    })
}

/// One core's share of a batch: its input rows, workspace and gradient.
struct Half {
    input: Vec<f32>,
    relations: Vec<Relation>,
    ws: Workspace<f32>,
    g: Vec<f32>,
    grad: Network<f32>,
}

impl Half {
    fn new(net: &Network<f32>) -> Half {
        Half {
            input: Vec::new(),
            relations: Vec::new(),
            ws: Workspace::new(),
            g: Vec::new(),
            grad: net.zeros_like(),
        }
    }

    fn run(
        &mut self,
        net: &Network<f32>,
        pool: &PatchPool,
        pairs: &[PatchPair],
        inputs: usize,
        weights: (f32, f32),
        margin: f32,
    ) -> PairStats {
        let _flush = crate::denormals::FlushDenormals::new();
        for l in &mut self.grad.layers {
            l.weights.fill(0.0);
            l.biases.fill(0.0);
        }
        self.input.clear();
        self.input.reserve(2 * pairs.len() * inputs);
        self.relations.clear();
        for p in pairs {
            self.input.extend_from_slice(pool.patch(p.a));
            self.input.extend_from_slice(pool.patch(p.b));
            self.relations.push(p.relation);
        }
        batch_gradient(
            net,
            &self.input,
            &self.relations,
            weights,
            margin,
            &mut self.ws,
            &mut self.g,
            &mut self.grad,
        )
    }
}

/// The optimiser's state between batches.
enum OptimizerState {
    Paper,
    Adam {
        beta1: f32,
        beta2: f32,
        epsilon: f32,
        m: Network<f32>,
        v: Network<f32>,
        t: i32,
    },
}

impl OptimizerState {
    fn new(net: &Network<f32>, o: Optimizer) -> OptimizerState {
        match o {
            Optimizer::Paper => OptimizerState::Paper,
            Optimizer::Adam {
                beta1,
                beta2,
                epsilon,
            } => OptimizerState::Adam {
                beta1,
                beta2,
                epsilon,
                m: net.zeros_like(),
                v: net.zeros_like(),
                t: 0,
            },
        }
    }

    fn step(&mut self, net: &mut Network<f32>, grad: &Network<f32>, lr: f32) {
        match self {
            OptimizerState::Paper => net.zip_apply(grad, |w, g| *w -= lr * g),
            OptimizerState::Adam {
                beta1,
                beta2,
                epsilon,
                m,
                v,
                t,
            } => {
                *t += 1;
                let (b1, b2, eps) = (*beta1, *beta2, *epsilon);
                let c1 = 1.0 / (1.0 - (b1 as f64).powi(*t)) as f32;
                let c2 = 1.0 / (1.0 - (b2 as f64).powi(*t)) as f32;
                m.zip_apply(grad, |m, g| *m = b1 * *m + (1.0 - b1) * g);
                v.zip_apply(grad, |v, g| *v = b2 * *v + (1.0 - b2) * g * g);
                for (l, (ml, vl)) in net.layers.iter_mut().zip(m.layers.iter().zip(&v.layers)) {
                    for ((w, &mm), &vv) in l.weights.iter_mut().zip(&ml.weights).zip(&vl.weights) {
                        *w -= lr * (mm * c1) / ((vv * c2).sqrt() + eps);
                    }
                    for ((w, &mm), &vv) in l.biases.iter_mut().zip(&ml.biases).zip(&vl.biases) {
                        *w -= lr * (mm * c1) / ((vv * c2).sqrt() + eps);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression: `tactile train --hidden 100000000` aborted on a 90 GB allocation.
    #[test]
    fn a_network_too_large_to_train_is_refused_with_its_size() {
        let mut o = TrainOptions::default();
        o.validate().unwrap();
        let inputs = o.sizes[0];
        o.sizes = vec![inputs, 100_000_000, 1];
        let message = o.validate().unwrap_err().to_string();
        assert!(
            message.contains("22700000001 weights, more than the 50000000")
                && message.contains("363 GB")
                && message.contains("smaller --hidden"),
            "{message}"
        );
        // Just under the cap is taken.
        let hidden = (MAX_WEIGHTS as usize - 1) / (inputs + 2);
        o.sizes = vec![inputs, hidden, 1];
        o.validate().unwrap();
    }
}
