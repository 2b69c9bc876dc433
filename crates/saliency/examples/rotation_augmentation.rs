//! The experiment behind `TrainOptions::rotations` (default 2): train on upright box-with-handle
//! meshes with 0, 2 and 4 randomly turned copies of the view set, and measure the pairwise error
//! (handle vertex ranked above body vertex) on held-out meshes, upright and in random poses.
//!
//! `cargo run --release -p saliency --example rotation_augmentation` (about a minute). Measured:
//!
//! | rotations | upright held-out | rotated held-out |
//! |---|---|---|
//! | 0 | 0.50% | 16.58% |
//! | 2 | 0.84% | 2.08% |
//! | 4 | 1.59% | 2.76% |
//!
//! Without rotations the network learns the pose of the training meshes, not their shape.

use progress::Silent;
use saliency::synthetic::{comparisons, handle_box};
use saliency::{
    Comparison, InferOptions, Optimizer, TrainOptions, TrainingSource, train_model, vertex_saliency,
};
fn main() {
    let tasks: Vec<_> = (1..=6).map(|s| handle_box(s, false)).collect();
    let mut cmp = Vec::new();
    for (m, t) in tasks.iter().enumerate() {
        for (a, b, relation) in comparisons(t, 250, 0.2, 1000 + m as u64) {
            cmp.push(Comparison {
                mesh: m as u32,
                a,
                b,
                relation,
            });
        }
    }
    let meshes: Vec<_> = tasks.iter().map(|t| t.mesh.clone()).collect();
    for rotations in [0u32, 2, 4] {
        let o = TrainOptions {
            optimizer: Optimizer::adam(),
            learning_rate: 1e-3,
            passes: 20,
            rotations,
            seed: 3,
            ..TrainOptions::default()
        };
        let src = TrainingSource {
            modality: "grasp".into(),
            rankings_sha256: None,
        };
        let (model, _) = train_model(&meshes, &cmp, &o, &src, &Silent).unwrap();
        for rot in [false, true] {
            let (mut wrong, mut total) = (0, 0);
            for s in 100..106 {
                let t = handle_box(s, rot);
                let r =
                    vertex_saliency(&t.mesh, &model, &InferOptions::default(), &Silent).unwrap();
                for (a, b, _) in comparisons(&t, 2000, 0.0, 77 + s) {
                    total += 1;
                    if r.values[a as usize] <= r.values[b as usize] {
                        wrong += 1;
                    }
                }
            }
            println!(
                "rotations {rotations}: held-out {} meshes: error {:.2}%",
                if rot { "rotated" } else { "upright" },
                100.0 * wrong as f64 / total as f64
            );
        }
    }
}
