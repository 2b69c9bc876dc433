//! Cross-validating the RankSVM baseline on generated data with a learnable rule.

use glam::Vec3;
use mesh::Mesh;
use rand::{RngExt, SeedableRng};
use rankings::{Pair, Relation};

/// A capsule-like ellipsoid of half-length `len` along x, radius `r`, as a latitude-longitude mesh.
fn ellipsoid(len: f32, r: f32, n: usize) -> Mesh {
    let mut p = vec![Vec3::new(-len, 0.0, 0.0)];
    for i in 1..n {
        let t = i as f32 / n as f32 * std::f32::consts::PI;
        for j in 0..2 * n {
            let u = j as f32 / (2 * n) as f32 * std::f32::consts::TAU;
            p.push(Vec3::new(
                -len * t.cos(),
                r * t.sin() * u.cos(),
                r * t.sin() * u.sin(),
            ));
        }
    }
    p.push(Vec3::new(len, 0.0, 0.0));
    let ring = |i: usize, j: usize| (1 + (i - 1) * 2 * n + j % (2 * n)) as u32;
    let mut f = Vec::new();
    for j in 0..2 * n {
        f.push([0, ring(1, j + 1), ring(1, j)]);
    }
    for i in 1..n - 1 {
        for j in 0..2 * n {
            f.push([ring(i, j), ring(i, j + 1), ring(i + 1, j + 1)]);
            f.push([ring(i, j), ring(i + 1, j + 1), ring(i + 1, j)]);
        }
    }
    let last = (p.len() - 1) as u32;
    for j in 0..2 * n {
        f.push([last, ring(n - 1, j), ring(n - 1, j + 1)]);
    }
    let m = Mesh::new(p, f, None).unwrap();
    assert!(mesh::volume::signed_volume(&m) > 0.0);
    m
}

/// Six ellipsoids in two families and 600 comparisons whose rule is "nearer an end is more".
fn ends_above_middles() -> (Vec<Mesh>, Vec<String>, Vec<Pair>) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let meshes: Vec<Mesh> = (0..6)
        .map(|i| ellipsoid(40.0 + 8.0 * i as f32, 10.0 + i as f32, 16))
        .collect();
    let families: Vec<String> = (0..6)
        .map(|i| {
            if i % 2 == 0 {
                "even".to_string()
            } else {
                "odd".to_string()
            }
        })
        .collect();
    // Latent saliency: |x| relative to the half-length (the ends are "handles").
    let mut pairs = Vec::new();
    while pairs.len() < 600 {
        let m = rng.random_range(0..6u32);
        let mesh = &meshes[m as usize];
        let n = mesh.positions.len() as u32;
        let (a, b) = (rng.random_range(0..n), rng.random_range(0..n));
        let len = mesh::bounding_box(&mesh.positions).size().x / 2.0;
        let (sa, sb) = (
            mesh.positions[a as usize].x.abs() / len,
            mesh.positions[b as usize].x.abs() / len,
        );
        if a == b {
            continue;
        }
        let relation = if (sa - sb).abs() < 0.1 {
            Relation::Same
        } else {
            Relation::More
        };
        let (a, b) = if sa >= sb { (a, b) } else { (b, a) };
        pairs.push(Pair {
            mesh: m,
            a,
            b,
            relation,
            line: pairs.len() as u32 + 1,
        });
    }
    (meshes, families, pairs)
}

#[test]
fn ranksvm_learns_ends_above_middles_and_reports_a_table() {
    let (meshes, families, pairs) = ends_above_middles();
    let ranker =
        eval::linear::LinearRanker::new(&meshes, &pairs, descriptors::FeatureOptions::default());
    let options = eval::cv::CvOptions {
        c_grid: vec![1.0, 100.0],
        inner_folds: 3,
        ..Default::default()
    };
    let result = eval::cv::cross_validate(
        &ranker,
        None,
        &pairs,
        &families,
        &options,
        &progress::Silent,
    )
    .unwrap();
    assert_eq!(result.folds.len(), 5);
    assert!(
        result.overall.percent() < 10.0,
        "held-out error {}%",
        result.overall.percent()
    );
    let table = eval::table::Table::from_results(&[result]);
    assert_eq!(table.rows.len(), 2);
    let md = table.markdown();
    assert!(md.contains("| even |") && md.contains("RankSVM"), "{md}");
    // Training a model file on everything: it scores a new, unseen mesh's ends above its middle.
    let all: Vec<&Pair> = pairs.iter().collect();
    let (model, report) = ranker.train_model(&all, 100.0, "grasp");
    assert!(report.converged && report.steps < 20, "{report:?}");
    let fresh = ellipsoid(55.0, 9.0, 20);
    let s = model.score_mesh(&fresh);
    let end = 0;
    let middle = (1..fresh.positions.len())
        .min_by(|&a, &b| {
            fresh.positions[a]
                .x
                .abs()
                .total_cmp(&fresh.positions[b].x.abs())
        })
        .unwrap();
    assert!(s[end] > s[middle]);
    let back = ranksvm::LinearModel::from_json(&model.to_json()).unwrap();
    assert_eq!(back, model);
}

/// The folds' fits run side by side (eval::cv): the result must not depend on how many threads
/// run them, or the Table 1 numbers would change from machine to machine.
#[test]
fn cross_validation_is_the_same_on_one_thread_and_on_several() {
    let (meshes, families, pairs) = ends_above_middles();
    let ranker =
        eval::linear::LinearRanker::new(&meshes, &pairs, descriptors::FeatureOptions::default());
    let options = eval::cv::CvOptions {
        c_grid: vec![0.1, 1.0, 100.0],
        inner_folds: 3,
        ..Default::default()
    };
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                eval::cv::cross_validate(
                    &ranker,
                    None,
                    &pairs,
                    &families,
                    &options,
                    &progress::Silent,
                )
                .unwrap()
            })
    };
    let one = run(1);
    assert_eq!(one.folds.len(), 5);
    assert!(one.folds.iter().all(|f| f.inner_error.len() == 3));
    assert_eq!(one, run(3));
}

/// Regression: 0 or 1 inner folds "chose" the grid's first C without fitting anything (every C
/// scored 0 errors on no samples), and more inner folds than a training set has comparisons ran
/// fits on empty folds for hours. Both are refused; the most inner folds that fill is the
/// smallest outer training set, and exactly that many runs.
#[test]
fn inner_folds_that_cannot_choose_c_are_refused() {
    let (meshes, families, pairs) = ends_above_middles();
    let pairs = &pairs[..60];
    let ranker =
        eval::linear::LinearRanker::new(&meshes, pairs, descriptors::FeatureOptions::default());
    let run = |inner_folds: usize| {
        let options = eval::cv::CvOptions {
            c_grid: vec![1.0, 100.0],
            inner_folds,
            ..Default::default()
        };
        eval::cv::cross_validate(&ranker, None, pairs, &families, &options, &progress::Silent)
    };
    for few in [0, 1] {
        let e = run(few).unwrap_err();
        assert!(e.contains("give at least 2"), "{few}: {e}");
    }
    let most = eval::cv::most_inner_folds(pairs, families.len(), &eval::cv::CvOptions::default());
    assert!((40..60).contains(&most), "{most}");
    let e = run(most + 1).unwrap_err();
    assert!(e.contains(&format!("holds {most} comparisons")), "{e}");
    let done = run(most).unwrap();
    assert!(done.folds.iter().all(|f| f.inner_error.len() == 2));
}
