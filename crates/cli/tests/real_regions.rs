//! The default profiles on real meshes, as a person judges them (corpus tier: the shared real
//! meshes, research-only fixtures read from `$TACTILE_SHARED_MESHES`, else
//! `<repo>/../shared/meshes`; skipped with a note when absent).
//!
//! `bench/real_regions.json` names, per mesh, a region a person says is high for the modality
//! (a handle, a button, the top of a head) and one they say is low (a blade, a spout, the
//! feet). Here each default profile's saliency (`tactile saliency`, as users run it) must rank
//! the first above the second: the AUC (the chance a random vertex of the high region scores
//! above a random vertex of the low one) at least [`MIN_AUC`] on every mesh and at least
//! [`MIN_MEAN_AUC`] on average per modality. The generated training data cannot show these
//! failures (cross-validation on it is blind to how real scans are posed and shaped); this is
//! the check that can.
//!
//! `make real-check` runs this test alone and prints its table; with
//! `TACTILE_REAL_CHECK_PROFILES=DIR` it measures the models in DIR (`grasp.model.json`,
//! `press.model.json`, `touch.model.json`) instead of the committed profiles.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

/// No mesh near chance or inverted.
const MIN_AUC: f64 = 0.6;
/// Per modality, the mean over its meshes.
const MIN_MEAN_AUC: f64 = 0.85;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// One limit of a box: the position along `along`, as a fraction of the mesh's extent `lo..hi`
/// along it, within `min..=max`.
struct Limit {
    along: [f64; 3],
    min: f64,
    max: f64,
    lo: f64,
    hi: f64,
}

impl Limit {
    fn holds(&self, p: [f64; 3]) -> bool {
        let d = self.along;
        let t = (p[0] * d[0] + p[1] * d[1] + p[2] * d[2] - self.lo) / (self.hi - self.lo);
        (self.min..=self.max).contains(&t)
    }
}

/// Vertices inside a union of boxes; a box limits the position along directions, as fractions
/// of the mesh's extent along each (see `bench/real_regions.json`).
fn region(points: &[[f64; 3]], boxes: &Value) -> Vec<usize> {
    let extent = |d: [f64; 3]| {
        let t = points
            .iter()
            .map(|p| p[0] * d[0] + p[1] * d[1] + p[2] * d[2]);
        t.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        })
    };
    let boxes: Vec<Vec<Limit>> = boxes
        .as_array()
        .unwrap()
        .iter()
        .map(|b| {
            b.as_array()
                .unwrap()
                .iter()
                .map(|lim| {
                    let a = lim["along"].as_array().unwrap();
                    let along = [0, 1, 2].map(|k| a[k].as_f64().unwrap());
                    let (lo, hi) = extent(along);
                    Limit {
                        along,
                        min: lim.get("min").and_then(Value::as_f64).unwrap_or(0.0),
                        max: lim.get("max").and_then(Value::as_f64).unwrap_or(1.0),
                        lo,
                        hi,
                    }
                })
                .collect()
        })
        .collect();
    (0..points.len())
        .filter(|&i| boxes.iter().any(|b| b.iter().all(|l| l.holds(points[i]))))
        .collect()
}

/// The chance a random value of `more` exceeds a random value of `less` (ties count half).
fn auc(more: &[f64], less: &[f64]) -> f64 {
    let mut all: Vec<(f64, bool)> = more
        .iter()
        .map(|&v| (v, true))
        .chain(less.iter().map(|&v| (v, false)))
        .collect();
    all.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut rank_sum = 0.0;
    let mut i = 0;
    while i < all.len() {
        let mut j = i;
        while j < all.len() && all[j].0 == all[i].0 {
            j += 1;
        }
        let rank = (i + 1 + j) as f64 / 2.0;
        rank_sum += rank * all[i..j].iter().filter(|x| x.1).count() as f64;
        i = j;
    }
    let (n1, n0) = (more.len() as f64, less.len() as f64);
    (rank_sum - n1 * (n1 + 1.0) / 2.0) / (n1 * n0)
}

#[test]
fn auc_counts_pairs_in_order_and_ties_as_half() {
    assert_eq!(auc(&[3.0, 4.0], &[1.0, 2.0]), 1.0);
    assert_eq!(auc(&[1.0, 2.0], &[3.0, 4.0]), 0.0);
    assert_eq!(auc(&[1.0], &[1.0]), 0.5);
    // 3 > 1, 3 > 2, 0 < 1, 0 < 2: half the pairs.
    assert_eq!(auc(&[3.0, 0.0], &[1.0, 2.0]), 0.5);
}

#[test]
fn default_profiles_rank_what_people_handle_above_what_they_do_not_on_real_meshes() {
    let Some(dir) = testmeshes::shared::shared_meshes_dir() else {
        eprintln!("note: no shared meshes found (set TACTILE_SHARED_MESHES); test skipped");
        return;
    };
    let spec: Value = serde_json::from_slice(
        &std::fs::read(repo().join("bench/real_regions.json")).expect("bench/real_regions.json"),
    )
    .expect("bench/real_regions.json is JSON");
    let profiles = std::env::var_os("TACTILE_REAL_CHECK_PROFILES")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo().join("profiles"));
    let tmp = tempfile::tempdir().unwrap();
    eprintln!("profiles: {}", profiles.display());
    eprintln!("| mesh | model | high | low | AUC |\n|---|---|---|---|---:|");
    let mut by_model: std::collections::BTreeMap<String, Vec<f64>> = Default::default();
    let mut failures = Vec::new();
    for m in spec["meshes"].as_array().unwrap() {
        let name = m["mesh"].as_str().unwrap();
        let model = m["model"].as_str().unwrap();
        let path = dir.join(name);
        if !path.exists() {
            eprintln!("note: {} missing, skipped", path.display());
            continue;
        }
        let csv = tmp.path().join(format!("{name}.csv"));
        let out = Command::new(env!("CARGO_BIN_EXE_tactile"))
            .args(["-q", "saliency"])
            .arg(&path)
            .args(["--model", model, "-o"])
            .arg(&csv)
            .env("TACTILE_PROFILES", &profiles)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = std::fs::read_to_string(&csv).unwrap();
        let (mut points, mut values) = (Vec::new(), Vec::new());
        for line in text.lines().skip(1) {
            let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            points.push([f[0], f[1], f[2]]);
            values.push(f[3]);
        }
        let more = region(&points, &m["more_boxes"]);
        let less = region(&points, &m["less_boxes"]);
        assert!(
            !more.is_empty() && !less.is_empty(),
            "{name}: an empty region"
        );
        let a = auc(
            &more.iter().map(|&i| values[i]).collect::<Vec<_>>(),
            &less.iter().map(|&i| values[i]).collect::<Vec<_>>(),
        );
        eprintln!(
            "| {name} | {model} | {} ({}) | {} ({}) | {a:.3} |",
            m["more"].as_str().unwrap(),
            more.len(),
            m["less"].as_str().unwrap(),
            less.len()
        );
        if a < MIN_AUC {
            failures.push(format!("{name} ({model}): AUC {a:.3} < {MIN_AUC}"));
        }
        by_model.entry(model.to_string()).or_default().push(a);
    }
    for (model, v) in &by_model {
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        eprintln!("{model}: mean AUC {mean:.3} over {} meshes", v.len());
        if mean < MIN_MEAN_AUC {
            failures.push(format!("{model}: mean AUC {mean:.3} < {MIN_MEAN_AUC}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
