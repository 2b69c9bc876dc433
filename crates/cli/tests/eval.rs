//! `tactile eval`: model scoring, cross-validation of deep and RankSVM with C search, NDCG, and
//! the RankSVM model file it writes being usable with --model. On a small generated data set.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

fn tactile(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tactile"))
        .args(args)
        .output()
        .unwrap()
}

fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// A small simulated data set, made once per test process (the tests' outputs go beside it).
///
/// It lives under Cargo's target directory, not the system's temporary one: a static is never
/// dropped, so nothing removes it when the process ends, and each test run (one process per test
/// under nextest) used to leave about 9 MB in /tmp. Sets left by processes that ended more than
/// an hour ago are removed here instead.
fn data() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let base = Path::new(env!("CARGO_TARGET_TMPDIR")).join("eval-data");
        remove_stale(&base, std::time::Duration::from_secs(3600));
        std::fs::create_dir_all(&base).unwrap();
        let dir = base.join(std::process::id().to_string());
        let d = dir.display().to_string();
        ok(&tactile(&[
            "crowd",
            "--out",
            &d,
            "--grasp",
            "200",
            "--press",
            "60",
            "--touch",
            "300",
            "--grasp-meshes",
            "1",
            "--press-meshes",
            "1",
            "--touch-meshes",
            "2",
            "--force",
            "-q",
        ]));
        dir
    })
}

/// Removes the entries of `base` last modified longer ago than `age` (best effort: another test
/// process may be removing the same ones).
fn remove_stale(base: &Path, age: std::time::Duration) {
    let Ok(entries) = std::fs::read_dir(base) else {
        return;
    };
    for e in entries.flatten() {
        let old = e
            .metadata()
            .and_then(|m| m.modified())
            .ok()
            .and_then(|t| t.elapsed().ok())
            .is_some_and(|d| d > age);
        if old {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

/// Fast deep-training settings for tests.
const TRAIN_FAST: &[&str] = &[
    "--optimizer",
    "adam",
    "--passes",
    "3",
    "--image-px",
    "96",
    "--views",
    "6",
    "--rotations",
    "0",
    "-q",
];
/// The same for eval, whose inner C search fits run one pass.
const FAST: &[&str] = &[
    "--optimizer",
    "adam",
    "--passes",
    "3",
    "--image-px",
    "96",
    "--views",
    "6",
    "--rotations",
    "0",
    "-q",
    "--search-passes",
    "1",
];

/// Trains a deep model on the touch rankings into `model` with the fast settings and `extra`.
fn train_touch(model: &Path, extra: &[&str]) {
    let rankings = data().join("touch/rankings.jsonl");
    let mut args = vec![
        "train",
        rankings.to_str().unwrap(),
        "-o",
        model.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    args.extend_from_slice(TRAIN_FAST);
    ok(&tactile(&args));
}

/// The first touch mesh of the data set.
fn touch_mesh() -> PathBuf {
    std::fs::read_dir(data().join("touch/meshes"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|e| e == "obj"))
        .unwrap()
}

/// `tactile saliency MESH --model MODEL EXTRA`: the saliency column of its CSV.
fn saliency_of(mesh: &Path, model: &Path, extra: &[&str]) -> Vec<f64> {
    let mut args = vec![
        "saliency",
        mesh.to_str().unwrap(),
        "--model",
        model.to_str().unwrap(),
        "-q",
    ];
    args.extend_from_slice(extra);
    ok(&tactile(&args))
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(3).unwrap().parse().unwrap())
        .collect()
}

/// With a blend radius the deep ranking is scored on the blended map of every mesh: the same
/// held-out pairs are scored, the table says how, and a model trained with the radius carries
/// it into `tactile saliency`, whose map it smooths.
#[test]
fn a_blend_radius_scores_the_blended_map_and_travels_in_the_model() {
    let rankings = data().join("touch/rankings.jsonl");
    let r = rankings.to_str().unwrap();
    let mut totals = Vec::new();
    for (name, extra) in [
        ("plain", &[][..]),
        ("blended", &["--blend-radius", "0.1"][..]),
    ] {
        let out_dir = data().join(format!("cv-{name}"));
        let mut args = vec![
            "eval",
            r,
            "--folds",
            "2",
            "--methods",
            "deep",
            "--split",
            "comparison",
            "--c-grid",
            "1000",
            "-o",
            out_dir.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        args.extend_from_slice(FAST);
        let md = ok(&tactile(&args));
        assert_eq!(
            md.contains("scored on its blended map (radius 0.1"),
            name == "blended",
            "{md}"
        );
        let results: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out_dir.join("results.json")).unwrap()).unwrap();
        let folds: Vec<(u64, f64)> = results["splits"][0]["results"][0]["folds"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| {
                (
                    f["test"]["total"].as_u64().unwrap(),
                    f["test"]["wrong"].as_f64().unwrap(),
                )
            })
            .collect();
        assert!(
            folds.iter().all(|&(t, w)| t > 0 && w <= t as f64),
            "{folds:?}"
        );
        totals.push(folds.iter().map(|f| f.0).collect::<Vec<_>>());
    }
    assert_eq!(totals[0], totals[1]);
    // Trained with the radius, the model file carries it, and saliency uses it.
    let model = data().join("blended.model.json");
    train_touch(&model, &["--blend-radius", "0.1"]);
    let file: serde_json::Value = serde_json::from_slice(&std::fs::read(&model).unwrap()).unwrap();
    assert_eq!(file["blend"]["radius"].as_f64().unwrap() as f32, 0.1);
    let mesh = touch_mesh();
    let m = mesh.to_str().unwrap();
    let run = |extra: &[&str]| saliency_of(&mesh, &model, extra);
    let own = run(&[]);
    let paper = run(&["--blend-iterations", "2"]);
    assert_eq!(own, run(&["--blend-radius", "0.1"]));
    // The wider blend moves the map further from the unblended one than the paper's two passes.
    let raw = run(&["--blend-iterations", "0"]);
    let from_raw = |v: &[f64]| v.iter().zip(&raw).map(|(a, b)| (a - b).abs()).sum::<f64>();
    assert!(
        from_raw(&own) > from_raw(&paper) && from_raw(&paper) > 0.0,
        "{} {}",
        from_raw(&own),
        from_raw(&paper)
    );
    // Both ways of saying how far at once is refused.
    let out = tactile(&[
        "saliency",
        m,
        "--model",
        model.to_str().unwrap(),
        "--blend-iterations",
        "2",
        "--blend-radius",
        "0.1",
    ]);
    assert!(!out.status.success());
}

/// A crease setting travels in the model file like the radius: `tactile saliency` uses it,
/// `--blend-crease-deg 0` turns it off and gives the plain blend, and bad values are refused
/// with the flag named.
#[test]
fn a_crease_blend_travels_in_the_model_and_can_be_turned_off() {
    let plain = data().join("crease-plain.model.json");
    let creased = data().join("crease.model.json");
    train_touch(&plain, &["--blend-radius", "0.2"]);
    train_touch(
        &creased,
        &["--blend-radius", "0.2", "--blend-crease-deg", "30"],
    );
    let file: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&creased).unwrap()).unwrap();
    assert_eq!(file["blend"]["crease"]["angle_deg"].as_f64(), Some(30.0));
    assert_eq!(file["blend"]["crease"]["share"].as_f64(), Some(0.5));
    let file: serde_json::Value = serde_json::from_slice(&std::fs::read(&plain).unwrap()).unwrap();
    assert!(file["blend"].get("crease").is_none(), "{}", file["blend"]);
    let mesh = touch_mesh();
    let m = mesh.to_str().unwrap();
    let run = |model: &Path, extra: &[&str]| saliency_of(&mesh, model, extra);
    // The two trainings differ only in the recorded blend, so their raw maps agree.
    let with = run(&creased, &[]);
    let without = run(&plain, &[]);
    assert_ne!(
        with, without,
        "a statue has creases for the blend to stop at"
    );
    assert_eq!(run(&creased, &["--blend-crease-deg", "0"]), without);
    assert_eq!(run(&plain, &["--blend-crease-deg", "30"]), with);
    assert_eq!(run(&creased, &["--blend-crease-share", "0"]), without);
    for (flag, value) in [("--blend-crease-deg", "200"), ("--blend-crease-share", "2")] {
        let out = tactile(&[
            "saliency",
            m,
            "--model",
            creased.to_str().unwrap(),
            flag,
            value,
        ]);
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(flag), "{err}");
    }
    // Without a radius there is nothing to stop at creases: refused at training.
    let rankings = data().join("touch/rankings.jsonl");
    let mut args = vec![
        "train",
        rankings.to_str().unwrap(),
        "-o",
        "unused.model.json",
        "--blend-crease-deg",
        "30",
    ];
    args.extend_from_slice(TRAIN_FAST);
    assert!(!tactile(&args).status.success());
    // A share alone, for a model whose blend has no crease to share out: refused, not ignored.
    let out = tactile(&[
        "saliency",
        m,
        "--model",
        plain.to_str().unwrap(),
        "--blend-crease-share",
        "0.3",
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--blend-crease-deg"), "{err}");
}

#[test]
fn cross_validation_writes_both_tables_and_a_usable_ranksvm_model() {
    let rankings = data().join("touch/rankings.jsonl");
    let out_dir = data().join("cv");
    let mut args = vec![
        "eval",
        rankings.to_str().unwrap(),
        "--folds",
        "2",
        "--methods",
        "deep,ranksvm",
        "--split",
        "both",
        "--c-grid",
        "1,1000",
        "--inner-folds",
        "2",
        "-o",
        out_dir.to_str().unwrap(),
    ];
    args.extend_from_slice(FAST);
    let md = ok(&tactile(&args));
    assert!(
        md.contains("Split by comparison") && md.contains("Split by mesh"),
        "{md}"
    );
    assert!(
        md.contains("RankSVM (% error)") && md.contains("deep ranking (% error)"),
        "{md}"
    );
    for f in ["dog", "human", "rabbit"] {
        assert!(md.contains(&format!("| {f} |")), "{md}");
    }
    let results: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out_dir.join("results.json")).unwrap()).unwrap();
    // Every fold chose its C from the grid, by an inner search that tried both values.
    for split in results["splits"].as_array().unwrap() {
        for r in split["results"].as_array().unwrap() {
            for f in r["folds"].as_array().unwrap() {
                let c = f["chosen_c"].as_f64().unwrap();
                assert!(c == 1.0 || c == 1000.0, "{c}");
                assert_eq!(f["inner_error"].as_array().unwrap().len(), 2);
                let e = &f["test"];
                assert!(
                    e["total"].as_u64().unwrap() > 0
                        && e["wrong"].as_f64().unwrap() <= e["total"].as_f64().unwrap()
                );
            }
        }
    }
    let newton = &results["ranksvm_newton"];
    assert_eq!(newton["converged"], true);
    assert!(newton["steps"].as_u64().unwrap() < 20, "{newton}");
    // The RankSVM model scores a mesh through --model like a deep model.
    let model = out_dir.join("ranksvm.model.json");
    let mesh = touch_mesh();
    let csv = data().join("ranksvm.csv");
    ok(&tactile(&[
        "saliency",
        mesh.to_str().unwrap(),
        "--model",
        model.to_str().unwrap(),
        "-o",
        csv.to_str().unwrap(),
        "-q",
    ]));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.lines().count() > 100);
    // ...and so does `eval --model`.
    let md = ok(&tactile(&[
        "eval",
        rankings.to_str().unwrap(),
        "--model",
        model.to_str().unwrap(),
        "-q",
    ]));
    assert!(
        md.contains("ranksvm (% error)") || md.contains("RankSVM (% error)"),
        "{md}"
    );
}

#[test]
fn ndcg_scores_a_model_against_ranked_points_and_checks_the_file() {
    // Train a tiny deep model on the touch data, then rank 6 points of one mesh by its latent
    // saliency (the ground truth the crowd answered from).
    let model = data().join("touch-tiny.model.json");
    train_touch(&model, &[]);
    let mesh = touch_mesh();
    let latent_path = mesh.with_extension("latent.csv");
    let latent: Vec<f32> = std::fs::read_to_string(&latent_path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    let n = latent.len() as u32;
    let picks: Vec<u32> = (0..6).map(|k| k * (n / 6)).collect();
    let mut order = picks.clone();
    order.sort_by(|a, b| latent[*b as usize].total_cmp(&latent[*a as usize]));
    let points: Vec<serde_json::Value> = order
        .iter()
        .enumerate()
        .map(|(i, &v)| serde_json::json!({"vertex": v, "rank": i + 1}))
        .collect();
    let sha = rankings::sha256_hex(&std::fs::read(&mesh).unwrap());
    let rel = format!("meshes/{}", mesh.file_name().unwrap().to_string_lossy());
    let file = serde_json::json!({"format": "tactile-ndcg", "version": 1, "modality": "touch",
        "rankings": [{"mesh": rel, "sha256": sha, "user": "u1", "points": points}]});
    let ranks = data().join("touch/ranks.json");
    std::fs::write(&ranks, file.to_string()).unwrap();
    let md = ok(&tactile(&[
        "eval",
        "--ndcg",
        ranks.to_str().unwrap(),
        "--model",
        model.to_str().unwrap(),
        "-q",
    ]));
    let mean: f64 = md
        .lines()
        .find(|l| l.contains("**mean**"))
        .unwrap()
        .rsplit('|')
        .nth(1)
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    assert!((0.0..=1.0).contains(&mean), "{md}");
    // A wrong version, a vertex that does not exist, a changed mesh: clear errors, exit 2.
    for (bad, needle) in [
        (
            file.to_string().replace("\"version\":1", "\"version\":7"),
            "version 7",
        ),
        (
            file.to_string().replacen(
                &format!("\"vertex\":{}", order[0]),
                "\"vertex\":99999999",
                1,
            ),
            "does not exist",
        ),
        (file.to_string().replace(&sha, &"0".repeat(64)), "changed"),
    ] {
        let p = data().join("touch/bad-ranks.json");
        std::fs::write(&p, bad).unwrap();
        let out = tactile(&[
            "eval",
            "--ndcg",
            p.to_str().unwrap(),
            "--model",
            model.to_str().unwrap(),
            "-q",
        ]);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(needle),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn bad_eval_arguments_exit_2() {
    let rankings = data().join("touch/rankings.jsonl");
    let r = rankings.to_str().unwrap();
    for args in [
        vec!["eval", r, "--folds", "1"],
        vec!["eval", r],
        vec!["eval", r, "--folds", "2", "--model", "grasp"],
        vec!["eval", r, "--folds", "2", "--c-grid", "0,1"],
        vec!["eval", "--ndcg", r],
    ] {
        let out = tactile(&args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

/// Regression: `--folds 1000` on 40 comparisons of one mesh ran, and its split by mesh reported
/// "0.0%" error on no samples at all.
#[test]
fn more_folds_than_there_is_to_hold_out_is_refused_with_the_most_that_works() {
    let rankings = data().join("touch/rankings.jsonl");
    let r = rankings.to_str().unwrap();
    // The meshes the file names, as `tactile eval` counts them.
    let meshes = std::fs::read_to_string(&rankings)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap()["mesh"].to_string())
        .collect::<std::collections::BTreeSet<_>>()
        .len();
    let refused = |args: &[&str]| {
        let out = tactile(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let too_many = format!("{}", meshes + 1);
    let by_mesh = refused(&["eval", r, "--folds", &too_many, "--split", "mesh"]);
    assert!(
        by_mesh.contains(&format!(
            "--folds {too_many} needs {too_many} meshes to hold out"
        )) && by_mesh.contains(&format!(
            "the file has {meshes} meshes: use --folds {meshes} or --split comparison"
        )),
        "{by_mesh}"
    );
    let by_comparison = refused(&["eval", r, "--folds", "100000", "--split", "comparison"]);
    assert!(
        by_comparison
            .contains("--folds 100000 is more than its 300 comparisons: use --folds 300 or fewer"),
        "{by_comparison}"
    );
}

/// Regression: `--inner-folds 0` chose the grid's first C with no fit at all, `--inner-folds
/// 100000` fitted empty folds for hours, `--search-passes 0` was quietly taken as 1, and a
/// `--c-grid` of 1e300 printed a 300-digit C and loss. Each is refused, before the patches are
/// rendered, with what works.
#[test]
fn inner_searches_that_cannot_choose_c_are_refused_with_what_works() {
    let rankings = data().join("touch/rankings.jsonl");
    let r = rankings.to_str().unwrap();
    let refused = |extra: &[&str], needle: &str| {
        let args = [&["eval", r, "--folds", "5"], extra].concat();
        let out = tactile(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        err.into_owned()
    };
    refused(&["--inner-folds", "0"], "at least 2 inner folds");
    refused(&["--inner-folds", "1"], "at least 2 inner folds");
    refused(&["--search-passes", "0"], "need at least 1 of each");
    refused(&["--search-view-pairs", "0"], "need at least 1 of each");
    refused(&["--c-grid", "1,1e300"], "give numbers from 1e-9 to 1e9");
    let err = refused(
        &["--inner-folds", "100000", "--split", "comparison"],
        "comparisons of the smallest training set: use --inner-folds",
    );
    // The most that works is a fifth fewer than the file's 300 comparisons, about.
    let most: usize = err
        .split("use --inner-folds ")
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no count in: {err}"));
    assert!((230..=250).contains(&most), "{err}");
    refused(
        &[
            "--inner-folds",
            &(most + 1).to_string(),
            "--split",
            "comparison",
        ],
        &format!("use --inner-folds {most} or fewer"),
    );
    // One C value needs no inner search, so no inner folds.
    let out = tactile(&[
        "eval",
        r,
        "--folds",
        "5",
        "--methods",
        "ranksvm",
        "--c-grid",
        "10",
        "--inner-folds",
        "0",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // And the table says so (it said "C from [10.0] by 0-fold inner search").
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(
        table.contains("C 10 in every fold (no inner search)"),
        "{table}"
    );
}

/// Regression: `--mm-per-pixel` without `--scale physical` was taken and ignored without a word
/// (`--mm-per-pixel 0` trained a model as if it were not there).
#[test]
fn mm_per_pixel_without_physical_scale_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("m.model.json");
    let rankings = data().join("touch/rankings.jsonl");
    let args = [
        "train",
        rankings.to_str().unwrap(),
        "-o",
        model.to_str().unwrap(),
        "--mm-per-pixel",
        "0.5",
    ];
    let out = tactile(&[&args[..], TRAIN_FAST].concat());
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--mm-per-pixel 0.5 applies with --scale physical only"),
        "{err}"
    );
    assert!(!model.exists());
    // With the scale it asks for, it trains.
    train_touch(&model, &["--scale", "physical", "--mm-per-pixel", "0.5"]);
    assert!(model.exists());
}
