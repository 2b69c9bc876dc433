//! Saliency benchmarks (issue 3): inference on a 100,000-vertex mesh with 14 views end to end,
//! the network's share of it against what the measured GEMM speed allows, and training
//! throughput in patch pairs (forward and backward) per second.
//!
//! `cargo bench -p saliency` runs the divan benchmarks, then prints a summary with the FLOP count
//! of the inference, the GEMM speed measured on the network's own layer shapes, and the ratio.
//! Throughputs in the divan table: `gemm_*` and `network_*` count FLOPs as items (so Gitem/s
//! reads as GFLOP/s), `train_*` counts patch pairs, `infer_*` counts vertices.

use divan::counter::ItemsCount;
use glam::Quat;
use mesh::Mesh;
use progress::Silent;
use rayon::prelude::*;
use saliency::depth::render_views;
use saliency::infer::{Centre, evaluate, grids, unique_centres};
use saliency::matmul;
use saliency::network::{DEFAULT_SIZES, Network};
use saliency::patches::{Grid, Sampler, UpAxis};
use saliency::synthetic::{bumpy_sphere, comparisons, handle_box};
use saliency::train::{PatchPool, build_pool, train};
use saliency::views::{Frame, viewpoints};
use saliency::visibility::vertex_views;
use saliency::{Comparison, InferOptions, Model, Optimizer, TrainOptions, vertex_saliency};
use std::sync::OnceLock;
use std::time::Instant;

fn main() {
    divan::main();
    summary();
}

fn big_mesh() -> &'static Mesh {
    static M: OnceLock<Mesh> = OnceLock::new();
    // 316 x 316 rings and segments + 2 poles = 99,858 vertices, 199,712 faces.
    M.get_or_init(|| bumpy_sphere(50.0, 316, 316))
}

fn model() -> &'static Model {
    static M: OnceLock<Model> = OnceLock::new();
    M.get_or_init(|| {
        let net = Network::init(&DEFAULT_SIZES, 0.1, 1);
        Model::new(
            "bench",
            &net,
            &Default::default(),
            &Default::default(),
            None,
        )
    })
}

/// The views, samplers and distinct patch centres of the big mesh.
struct Prepared {
    grids: Vec<Grid>,
    centres: Vec<Centre>,
    sampler: Sampler,
}

fn prepared() -> &'static Prepared {
    static P: OnceLock<Prepared> = OnceLock::new();
    P.get_or_init(|| {
        let m = big_mesh();
        let md = model();
        let frame = Frame::new(m, &md.views).unwrap();
        let views = render_views(m, &frame, &viewpoints(&md.views, Quat::IDENTITY));
        let all: Vec<u32> = (0..m.positions.len() as u32).collect();
        let vv = vertex_views(m, &views, &all, &md.views);
        let (centres, _) = unique_centres(&views, &vv);
        let sampler = Sampler::new(&md.patch, frame.depth_unit_mm, UpAxis::of(m, glam::Vec3::Z));
        Prepared {
            grids: grids(&sampler, &views),
            centres,
            sampler,
        }
    })
}

#[divan::bench(sample_count = 10)]
fn infer_100k_vertices_14_views_end_to_end(b: divan::Bencher) {
    let (m, md) = (big_mesh(), model());
    b.counter(ItemsCount::new(m.positions.len()))
        .bench(|| vertex_saliency(m, md, &InferOptions::default(), &Silent).unwrap());
}

/// The shipped grasp profile (its network and patch options, context patch included), read from
/// `profiles/`: what `tactile saliency --model grasp` costs on the big mesh.
fn grasp_profile() -> &'static Model {
    static M: OnceLock<Model> = OnceLock::new();
    M.get_or_init(|| {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../profiles/grasp.model.json"
        );
        let bytes = std::fs::read(path).expect("profiles/grasp.model.json");
        Model::from_bytes(&bytes).expect("a valid grasp profile")
    })
}

#[divan::bench(sample_count = 10)]
fn infer_100k_vertices_with_the_shipped_grasp_profile(b: divan::Bencher) {
    let (m, md) = (big_mesh(), grasp_profile());
    b.counter(ItemsCount::new(m.positions.len()))
        .bench(|| vertex_saliency(m, md, &InferOptions::default(), &Silent).unwrap());
}

#[divan::bench(sample_count = 10)]
fn infer_100k_render_and_visibility(b: divan::Bencher) {
    let (m, md) = (big_mesh(), model());
    b.bench(|| {
        let frame = Frame::new(m, &md.views).unwrap();
        let views = render_views(m, &frame, &viewpoints(&md.views, Quat::IDENTITY));
        let all: Vec<u32> = (0..m.positions.len() as u32).collect();
        let vv = vertex_views(m, &views, &all, &md.views);
        unique_centres(&views, &vv).0.len()
    });
}

#[divan::bench(sample_count = 10)]
fn network_100k_patches_extract_and_forward(b: divan::Bencher) {
    let p = prepared();
    let net = model().network();
    let flops = p.centres.len() as u64 * net.forward_flops();
    b.counter(ItemsCount::new(flops))
        .bench(|| evaluate(&net, &p.grids, &p.centres, &p.sampler, &Silent));
}

/// The network's matrix products alone on the same patch count and chunking, both cores: the
/// speed the GEMMs allow.
fn gemm_only(net: &Network<f32>, rows: usize) -> f32 {
    const CHUNK: usize = 1024;
    let chunks = rows.div_ceil(CHUNK);
    (0..chunks)
        .into_par_iter()
        .map_init(
            || {
                let bufs: Vec<Vec<f32>> = net
                    .sizes
                    .iter()
                    .map(|&s| vec![0.01f32; CHUNK * s])
                    .collect();
                bufs
            },
            |bufs, c| {
                let m = (rows - c * CHUNK).min(CHUNK);
                for l in 0..net.layers.len() {
                    let (i, o) = (net.sizes[l], net.sizes[l + 1]);
                    let (a, rest) = bufs.split_at_mut(l + 1);
                    matmul::a_bt(m, o, i, &a[l], &net.layers[l].weights, &mut rest[0], false);
                }
                bufs.last().unwrap()[0]
            },
        )
        .sum()
}

#[divan::bench(sample_count = 10)]
fn gemm_only_100k_patches_network_shapes(b: divan::Bencher) {
    let p = prepared();
    let net = model().network();
    let flops = p.centres.len() as u64 * net.forward_flops();
    b.counter(ItemsCount::new(flops))
        .bench(|| gemm_only(&net, p.centres.len()));
}

#[divan::bench(sample_count = 20)]
fn gemm_single_thread_1024x225x100(b: divan::Bencher) {
    let a = vec![0.5f32; 1024 * 225];
    let w = vec![0.25f32; 100 * 225];
    let mut c = vec![0.0f32; 1024 * 100];
    b.counter(ItemsCount::new(2u64 * 1024 * 225 * 100))
        .bench_local(|| matmul::a_bt(1024, 100, 225, &a, &w, &mut c, false));
}

fn train_pool() -> &'static (Vec<Comparison>, PatchPool, TrainOptions) {
    static P: OnceLock<(Vec<Comparison>, PatchPool, TrainOptions)> = OnceLock::new();
    P.get_or_init(|| {
        let tasks: Vec<_> = (0..8).map(|s| handle_box(s, true)).collect();
        let mut cmp = Vec::new();
        for (m, t) in tasks.iter().enumerate() {
            for (a, b, relation) in comparisons(t, 1000, 0.2, m as u64) {
                cmp.push(Comparison {
                    mesh: m as u32,
                    a,
                    b,
                    relation,
                });
            }
        }
        let meshes: Vec<Mesh> = tasks.into_iter().map(|t| t.mesh).collect();
        let options = TrainOptions {
            passes: 1,
            ..TrainOptions::default()
        };
        let pool = build_pool(&meshes, &cmp, &options, &Silent).unwrap();
        (cmp, pool, options)
    })
}

#[divan::bench(args = ["paper", "adam"], sample_count = 10)]
fn train_one_pass_patch_pairs(b: divan::Bencher, optimizer: &str) {
    let (cmp, pool, options) = train_pool();
    let mut o = options.clone();
    if optimizer == "adam" {
        o.optimizer = Optimizer::adam();
        o.learning_rate = 1e-3;
    }
    let pairs = saliency::train::first_pass_pairs(pool, cmp, &o).len();
    b.counter(ItemsCount::new(pairs))
        .bench(|| train(pool, cmp, &o, &Silent).unwrap());
}

/// This process's CPU time (user + system) in seconds, from /proc/self/stat (Linux; 0 elsewhere).
fn cpu_secs() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    let Some(rest) = stat.rsplit(')').next() else {
        return 0.0;
    };
    let f: Vec<&str> = rest.split_whitespace().collect();
    // After the command name: state is field 3, utime 14 and stime 15 (1-based, in clock ticks
    // of 1/100 s on Linux).
    let tick = |i: usize| {
        f.get(i - 3)
            .and_then(|x| x.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    (tick(14) + tick(15)) / 100.0
}

/// Median wall time of `reps` runs, and the mean CPU time per run.
fn median_secs(reps: usize, mut f: impl FnMut()) -> (f64, f64) {
    f();
    let c0 = cpu_secs();
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64()
        })
        .collect();
    let cpu = (cpu_secs() - c0) / reps as f64;
    t.sort_by(f64::total_cmp);
    (t[reps / 2], cpu)
}

fn summary() {
    let (m, md) = (big_mesh(), model());
    let p = prepared();
    let net = md.network();
    let patches = p.centres.len();
    let flops = patches as u64 * net.forward_flops();
    let (end_to_end, end_to_end_cpu) = median_secs(5, || {
        vertex_saliency(m, md, &InferOptions::default(), &Silent).unwrap();
    });
    let profile = grasp_profile();
    let (shipped, shipped_cpu) = median_secs(5, || {
        vertex_saliency(m, profile, &InferOptions::default(), &Silent).unwrap();
    });
    let (network, network_cpu) = median_secs(5, || {
        evaluate(&net, &p.grids, &p.centres, &p.sampler, &Silent);
    });
    let (gemm, gemm_cpu) = median_secs(5, || {
        gemm_only(&net, patches);
    });
    let (cmp, pool, options) = train_pool();
    let pairs = saliency::train::first_pass_pairs(pool, cmp, options).len();
    let (train_s, train_cpu) = median_secs(3, || {
        train(pool, cmp, options, &Silent).unwrap();
    });
    let train_flops = pairs as u64 * 2 * (net.forward_flops() + net.backward_flops());
    println!();
    println!(
        "summary (median of 5 runs, {} rayon threads)",
        rayon::current_num_threads()
    );
    println!(
        "  inference: {} vertices, {} faces, 14 views of 300 x 300 px -> {} distinct patches",
        m.positions.len(),
        m.faces.len(),
        patches
    );
    println!(
        "  network: {} FLOP per patch, {:.2} GFLOP in all",
        net.forward_flops(),
        flops as f64 / 1e9
    );
    let cores = rayon::current_num_threads() as f64;
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "  machine load average (1, 5, 15 min): {}; CPU time / {cores} cores is what an idle machine would take",
        load.split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" ")
    );
    println!(
        "  end to end: {:.3} s wall, {:.3} s CPU (= {:.3} s on {cores} idle cores; goal < 1 s)",
        end_to_end,
        end_to_end_cpu,
        end_to_end_cpu / cores
    );
    println!(
        "  with the shipped grasp profile ({} inputs, {} FLOP per patch): {:.3} s wall, {:.3} s CPU (= {:.3} s on {cores} idle cores; goal < 1 s)",
        profile.patch.inputs(),
        profile.network().forward_flops(),
        shipped,
        shipped_cpu,
        shipped_cpu / cores
    );
    println!(
        "  network (patch extraction + forward): {:.3} s wall ({:.0}% of end to end), {:.3} s CPU; {:.1} GFLOP/s wall, {:.1} GFLOP/s per CPU-second x {cores}",
        network,
        100.0 * network / end_to_end,
        network_cpu,
        flops as f64 / network / 1e9,
        flops as f64 / network_cpu * cores / 1e9
    );
    println!(
        "  the same GEMMs alone: {:.3} s wall, {:.3} s CPU; {:.1} GFLOP/s wall, {:.1} GFLOP/s per CPU-second x {cores}; network / GEMM-only = {:.2} wall, {:.2} CPU (goal <= 2)",
        gemm,
        gemm_cpu,
        flops as f64 / gemm / 1e9,
        flops as f64 / gemm_cpu * cores / 1e9,
        network / gemm,
        network_cpu / gemm_cpu
    );
    println!(
        "  training: {} patch pairs in {:.3} s wall, {:.3} s CPU: {:.0} pairs/s wall, {:.0} pairs/s on {cores} idle cores (goal >= 50,000); {:.1} GFLOP/s wall",
        pairs,
        train_s,
        train_cpu,
        pairs as f64 / train_s,
        pairs as f64 / train_cpu * cores,
        train_flops as f64 / train_s / 1e9
    );
}
