//! Training end to end: learning a task with a known answer (handle vertices of a generated
//! box-with-handle must rank above body vertices; issue 3: "a tiny synthetic training task ...
//! drives the pairwise error on held-out pairs to under 5%, in a test that runs in seconds"),
//! and reproducibility (same seed, same model bytes, whatever the thread count).

use progress::Silent;
use rankings::Relation;
use saliency::pose::PoseMode;
use saliency::synthetic::{Task, comparisons, handle_box};
use saliency::views::ViewOptions;
use saliency::{
    Comparison, InferOptions, Optimizer, TrainOptions, TrainingSource, train_model, vertex_saliency,
};
use std::time::Instant;

fn training_set(seeds: &[u64], per_mesh: usize) -> (Vec<Task>, Vec<Comparison>) {
    let tasks: Vec<Task> = seeds.iter().map(|&s| handle_box(s, false)).collect();
    let mut cmp = Vec::new();
    for (m, t) in tasks.iter().enumerate() {
        for (a, b, relation) in comparisons(t, per_mesh, 0.2, 1000 + m as u64) {
            cmp.push(Comparison {
                mesh: m as u32,
                a,
                b,
                relation,
            });
        }
    }
    (tasks, cmp)
}

/// How the held-out meshes are posed.
#[derive(Clone, Copy)]
enum Posed {
    Upright,
    /// Turned at random altogether.
    Random,
    /// +Y up (a quarter turn about X) after a random turn about up: a modelling tool's file.
    YUp,
}

/// Held-out pairwise error: the share of (handle, body) vertex pairs of unseen meshes where
/// the handle vertex does not come out more salient.
fn held_out_error(model: &saliency::Model, seeds: &[u64], posed: Posed) -> f64 {
    let mut wrong = 0;
    let mut total = 0;
    for &s in seeds {
        let mut t = handle_box(s, matches!(posed, Posed::Random));
        if let Posed::YUp = posed {
            let q = saliency::pose::Up::PosY.to_z().inverse()
                * glam::Quat::from_rotation_z(0.7 + s as f32);
            for p in &mut t.mesh.positions {
                *p = q * *p;
            }
        }
        let r = vertex_saliency(&t.mesh, model, &InferOptions::default(), &Silent).unwrap();
        for (a, b, rel) in comparisons(&t, 2000, 0.0, 77 + s) {
            assert_eq!(rel, Relation::More);
            total += 1;
            if r.values[a as usize] <= r.values[b as usize] {
                wrong += 1;
            }
        }
    }
    wrong as f64 / total as f64
}

#[test]
fn training_on_a_handle_task_ranks_held_out_handles_first() {
    let (tasks, cmp) = training_set(&[1, 2, 3, 4], 250);
    let meshes: Vec<mesh::Mesh> = tasks.into_iter().map(|t| t.mesh).collect();
    // The paper's pose handling (meshes as stored) with randomly rotated view sets.
    let options = TrainOptions {
        optimizer: Optimizer::adam(),
        learning_rate: 1e-3,
        passes: 20,
        seed: 3,
        views: ViewOptions {
            pose: PoseMode::AsIs,
            ..ViewOptions::default()
        },
        ..TrainOptions::default()
    };
    let t0 = Instant::now();
    let source = TrainingSource {
        modality: "grasp".into(),
        rankings_sha256: None,
    };
    let (model, trained) = train_model(&meshes, &cmp, &options, &source, &Silent).unwrap();
    let secs = t0.elapsed().as_secs_f64();
    let err = held_out_error(&model, &[100, 101], Posed::Upright);
    let err_rotated = held_out_error(&model, &[102, 103], Posed::Random);
    eprintln!(
        "rotated held-out error {err_rotated:.4}; trained {} passes of {} patch pairs in {secs:.2} s; loss {:.3} -> {:.3}; training error {:.3}; held-out error {err:.4}",
        options.passes,
        trained.patch_pairs_per_pass,
        trained.loss_per_pass[0],
        trained.loss_per_pass.last().unwrap(),
        trained.error_per_pass.last().unwrap()
    );
    assert!(trained.loss_per_pass.last() < trained.loss_per_pass.first());
    assert!(err < 0.05, "held-out pairwise error {err}");
    // Trained on upright meshes only, the rotated view sets carry it to meshes in any pose.
    assert!(
        err_rotated < 0.05,
        "held-out pairwise error on turned meshes {err_rotated}"
    );
}

#[test]
fn the_papers_batch_gradient_descent_learns_the_task_too() {
    let (tasks, cmp) = training_set(&[1, 2, 3, 4], 250);
    let meshes: Vec<mesh::Mesh> = tasks.into_iter().map(|t| t.mesh).collect();
    let options = TrainOptions {
        passes: 20,
        seed: 3,
        views: ViewOptions {
            pose: PoseMode::AsIs,
            ..ViewOptions::default()
        },
        ..TrainOptions::default()
    };
    assert_eq!(options.optimizer, Optimizer::Paper);
    assert_eq!(options.learning_rate, 1e-4);
    let source = TrainingSource {
        modality: "grasp".into(),
        rankings_sha256: None,
    };
    let (model, trained) = train_model(&meshes, &cmp, &options, &source, &Silent).unwrap();
    let err = held_out_error(&model, &[100, 101], Posed::Upright);
    eprintln!(
        "paper optimizer: loss {:.1} -> {:.1}, held-out error {err:.4}",
        trained.loss_per_pass[0],
        trained.loss_per_pass.last().unwrap()
    );
    assert!(err < 0.05, "held-out pairwise error {err}");
}

#[test]
fn auto_up_carries_a_z_up_model_to_y_up_files_in_any_yaw() {
    let (tasks, cmp) = training_set(&[1, 2, 3, 4], 250);
    let meshes: Vec<mesh::Mesh> = tasks.into_iter().map(|t| t.mesh).collect();
    let options = TrainOptions {
        optimizer: Optimizer::adam(),
        learning_rate: 1e-3,
        passes: 20,
        seed: 3,
        ..TrainOptions::default()
    };
    assert_eq!(options.views.pose, PoseMode::AutoUp);
    let source = TrainingSource {
        modality: "grasp".into(),
        rankings_sha256: None,
    };
    let (model, _) = train_model(&meshes, &cmp, &options, &source, &Silent).unwrap();
    let upright = held_out_error(&model, &[100, 101], Posed::Upright);
    let y_up = held_out_error(&model, &[100, 101], Posed::YUp);
    eprintln!("auto-up: held-out error {upright:.4} upright, {y_up:.4} as +Y-up files");
    assert!(upright < 0.05, "{upright}");
    assert!(y_up < 0.05, "{y_up}");
}

fn small_run(seed: u64, rotations: u32, margin: f32) -> (Vec<u8>, saliency::Trained) {
    let (tasks, cmp) = training_set(&[7, 8], 60);
    let meshes: Vec<mesh::Mesh> = tasks.into_iter().map(|t| t.mesh).collect();
    let mut options = TrainOptions {
        optimizer: Optimizer::adam(),
        learning_rate: 1e-3,
        passes: 3,
        batch: 40,
        rotations,
        seed,
        ..TrainOptions::default()
    };
    options.loss.margin = margin;
    let source = TrainingSource {
        modality: "press".into(),
        rankings_sha256: Some("ab".repeat(32)),
    };
    let (model, trained) = train_model(&meshes, &cmp, &options, &source, &Silent).unwrap();
    (model.to_bytes(), trained)
}

#[test]
fn same_seed_same_model_bytes_whatever_the_thread_count() {
    let (a, _) = small_run(5, 1, 1.0);
    let (b, _) = small_run(5, 1, 1.0);
    assert_eq!(a, b);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let (c, _) = one.install(|| small_run(5, 1, 1.0));
    assert_eq!(a, c, "one thread gave other bytes than the default pool");
    let three = rayon::ThreadPoolBuilder::new()
        .num_threads(3)
        .build()
        .unwrap();
    let (d, _) = three.install(|| small_run(5, 1, 1.0));
    assert_eq!(a, d, "three threads gave other bytes than the default pool");
}

#[test]
fn different_seeds_give_different_weights() {
    let (a, _) = small_run(5, 0, 1.0);
    let (b, _) = small_run(6, 0, 1.0);
    let ma = saliency::Model::from_bytes(&a).unwrap();
    let mb = saliency::Model::from_bytes(&b).unwrap();
    assert_ne!(ma.network.layers[0].weights, mb.network.layers[0].weights);
    assert_eq!(ma.training.as_ref().unwrap().seed, 5);
    assert_eq!(mb.training.as_ref().unwrap().seed, 6);
}

#[test]
fn rotated_view_sets_add_patches_and_a_small_margin_still_trains() {
    let (tasks, cmp) = training_set(&[7, 8], 60);
    let meshes: Vec<mesh::Mesh> = tasks.into_iter().map(|t| t.mesh).collect();
    let pool = |rotations| {
        let o = TrainOptions {
            rotations,
            ..TrainOptions::default()
        };
        saliency::train::build_pool(&meshes, &cmp, &o, &Silent).unwrap()
    };
    let (plain, rotated) = (pool(0), pool(2));
    // Three view sets instead of one: about three times the patches per labelled vertex.
    assert!(
        rotated.len() > 2 * plain.len(),
        "{} vs {}",
        rotated.len(),
        plain.len()
    );
    let (bytes, small) = small_run(5, 0, 0.05);
    let m = saliency::Model::from_bytes(&bytes).unwrap();
    assert_eq!(m.training.unwrap().margin, 0.05);
    assert!(small.loss_per_pass.iter().all(|l| l.is_finite()));
}
