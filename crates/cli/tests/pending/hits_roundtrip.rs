//! The crowd round trip (issue 9): `tactile hits make` on generated shapes, a results CSV written
//! by simulated workers (careful ones with perception noise, careless ones at random), `tactile
//! hits ingest`, then `tactile train`: the model's held-out error is within 2 points of a model
//! trained on the same answers written to a rankings file directly (filtered by the simulation's
//! own knowledge of who is careless, not by reading the results back).
//!
//! Held-out error: the share of vertex pairs on unseen shapes, at least 0.3 apart in latent
//! saliency, that the model orders wrongly.
//!
//! PENDING: this file lives in `tests/pending/` (which cargo does not build) until the `shapes`
//! crate (issue 4) and `tactile train` / `tactile saliency` (issue 3) are on main. Then move it to
//! `crates/cli/tests/hits_roundtrip.rs` and add to `crates/cli/Cargo.toml` `[dev-dependencies]`:
//! `shapes`, `rand`, `rand_chacha`, `rand_distr` (all `.workspace = true`). Checked on a scratch
//! merge of the `saliency` and `shapes` branches: passes in 19 s, held-out error 12.7% both ways.
//! The workers are a stand-in for the simulated crowd of issue 4; switch to its worker model
//! when it lands.

mod label_support;

use hits::manifest::QUALIFICATION_ID;
use hits::results::{Submitted, results_csv};
use hits::{Answer, Manifest, Role};
use label_support::TACTILE;
use rand::{RngExt, SeedableRng};
use std::path::Path;
use std::process::Command;

fn tactile(args: &[&str], cwd: &Path) -> String {
    let out = Command::new(TACTILE)
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "tactile {args:?}: {err}");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Writes a shape as OBJ and its latent grasp saliency beside it; returns the latent.
fn write_shape(dir: &Path, family: shapes::Family, seed: u64) -> (String, Vec<f32>) {
    let s = shapes::generate(family, seed).unwrap();
    let latent = s.latent(shapes::Modality::Grasp).unwrap().to_vec();
    let name = format!("{}_{seed:03}", family.name());
    let mut obj = Vec::new();
    meshio::obj::write_obj(&mut obj, &s.mesh).unwrap();
    std::fs::write(dir.join(format!("{name}.obj")), obj).unwrap();
    let mut csv = String::from("saliency\n");
    for v in &latent {
        csv.push_str(&format!("{v}\n"));
    }
    std::fs::write(dir.join(format!("{name}.saliency.csv")), csv).unwrap();
    (name, latent)
}

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Careful,
    Careless,
}

fn answer(kind: Kind, s: &[f32], a: u32, b: u32, rng: &mut impl rand::Rng) -> Answer {
    match kind {
        Kind::Careless => [Answer::A, Answer::B, Answer::Same][rng.random_range(0..3)],
        Kind::Careful => {
            let noise: f32 = rand_distr::Distribution::sample(
                &rand_distr::Normal::new(0.0, 0.05).unwrap(),
                rng,
            );
            let d = s[a as usize] - s[b as usize] + noise;
            if d.abs() < 0.05 {
                Answer::Same
            } else if d > 0.0 {
                Answer::A
            } else {
                Answer::B
            }
        }
    }
}

/// Held-out pairwise error of a model on shapes it never saw.
fn held_out_error(dir: &Path, model: &str, held: &[(String, Vec<f32>)]) -> f64 {
    let (mut wrong, mut total) = (0usize, 0usize);
    for (name, latent) in held {
        let csv = tactile(
            &["saliency", &format!("held/{name}.obj"), "--model", model, "--quiet"],
            dir,
        );
        let pred: Vec<f32> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(3).unwrap().parse().unwrap())
            .collect();
        assert_eq!(pred.len(), latent.len());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(99);
        let n = latent.len() as u32;
        while total < 4000 * (held.iter().position(|h| &h.0 == name).unwrap() + 1) {
            let (a, b) = (rng.random_range(0..n), rng.random_range(0..n));
            let d = latent[a as usize] - latent[b as usize];
            if d.abs() < 0.3 {
                continue;
            }
            total += 1;
            let p = pred[a as usize] - pred[b as usize];
            wrong += usize::from(p * d <= 0.0);
        }
    }
    wrong as f64 / total as f64
}

#[test]
fn hits_round_trip_trains_like_the_answers_themselves() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir_all(d.join("meshes")).unwrap();
    std::fs::create_dir_all(d.join("held")).unwrap();
    let mut latent = Vec::new();
    for seed in 1..=6 {
        latent.push(write_shape(&d.join("meshes"), shapes::Family::Mug, seed));
    }
    let held: Vec<_> = [101, 102]
        .iter()
        .map(|&s| write_shape(&d.join("held"), shapes::Family::Mug, s))
        .collect();

    tactile(
        &[
            "hits", "make", "meshes", "--modality", "grasp", "--units", "mm", "--known-saliency",
            "--pairs-per-mesh", "60", "--view-px", "120", "--seed", "2", "-o", "hits", "--quiet",
        ],
        d,
    );
    let m = Manifest::from_json(&std::fs::read(d.join("hits/manifest.json")).unwrap()).unwrap();
    // Manifest meshes are in file-name order, as `latent` is.
    let sal = |mesh: usize| &latent[mesh].1;

    // Ten careful workers and three careless ones; each HIT answered by three workers.
    let kinds: Vec<(String, Kind)> = (0..13)
        .map(|i| (format!("W{i:02}"), if i % 4 == 3 { Kind::Careless } else { Kind::Careful }))
        .collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut submitted = Vec::new();
    let mut direct = Vec::new();
    for (w, kind) in &kinds {
        let answers: Vec<Option<Answer>> = m
            .qualification
            .items
            .iter()
            .map(|&i| Some(answer(*kind, sal(m.images[i].mesh), m.images[i].a, m.images[i].b, &mut rng)))
            .collect();
        submitted.push(Submitted {
            worker: w.clone(),
            hit: QUALIFICATION_ID.into(),
            answers,
        });
    }
    for (h, hit) in m.hits.iter().enumerate() {
        for k in 0..3 {
            let (w, kind) = &kinds[(h * 3 + k) % kinds.len()];
            let answers: Vec<Option<Answer>> = hit
                .items
                .iter()
                .map(|&i| {
                    let im = &m.images[i];
                    Some(answer(*kind, sal(im.mesh), im.a, im.b, &mut rng))
                })
                .collect();
            // The direct path: the simulation knows who is careful, so it keeps their answers
            // on the pairs without reading anything back.
            if *kind == Kind::Careful {
                for (s, &i) in hit.items.iter().enumerate() {
                    let im = &m.images[i];
                    if im.role == Role::Pair {
                        direct.push((im.mesh, im.a, im.b, answers[s].unwrap(), w.clone()));
                    }
                }
            }
            submitted.push(Submitted {
                worker: w.clone(),
                hit: hit.id.clone(),
                answers,
            });
        }
    }
    std::fs::write(d.join("results.csv"), results_csv(&m, &submitted)).unwrap();
    let report = tactile(
        &["hits", "ingest", "results.csv", "--hits", "hits", "-o", "ingested.jsonl", "--quiet"],
        d,
    );
    eprintln!("{report}");

    // The direct rankings file.
    let mut text = String::new();
    for (mesh, a, b, ans, w) in &direct {
        let bytes = std::fs::read(d.join(format!("meshes/{}.obj", latent[*mesh].0))).unwrap();
        let (a, b, relation) = match ans {
            Answer::A => (*a, *b, rankings::Relation::More),
            Answer::B => (*b, *a, rankings::Relation::More),
            Answer::Same => (*a, *b, rankings::Relation::Same),
        };
        let c = rankings::Comparison {
            mesh: format!("meshes/{}.obj", latent[*mesh].0),
            sha256: rankings::sha256_hex(&bytes),
            modality: "grasp".into(),
            a,
            b,
            relation,
            worker: Some(w.clone()),
            source: Some("simulated".into()),
        };
        let mut line = Vec::new();
        rankings::write_line(&mut line, &c).unwrap();
        text.push_str(std::str::from_utf8(&line).unwrap());
    }
    std::fs::write(d.join("direct.jsonl"), text).unwrap();

    // The same answers, whichever way they came.
    let key = |path: &str| {
        let (lines, _) = rankings::read(&std::fs::read(d.join(path)).unwrap()[..]).unwrap();
        let mut k: Vec<_> = lines
            .iter()
            .map(|l| {
                let c = &l.comparison;
                (c.mesh.clone(), c.a, c.b, c.relation == rankings::Relation::More, c.worker.clone())
            })
            .collect();
        k.sort();
        k
    };
    assert_eq!(key("ingested.jsonl"), key("direct.jsonl"));

    let train = ["--passes", "20", "--optimizer", "adam", "--seed", "4", "--quiet"];
    tactile(&[&["train", "ingested.jsonl", "-o", "ingested.model.json"], &train[..]].concat(), d);
    tactile(&[&["train", "direct.jsonl", "-o", "direct.model.json"], &train[..]].concat(), d);
    let e_hits = held_out_error(d, "ingested.model.json", &held);
    let e_direct = held_out_error(d, "direct.model.json", &held);
    eprintln!("held-out error: through HITs {e_hits:.4}, direct {e_direct:.4}");
    assert!((e_hits - e_direct).abs() <= 0.02, "{e_hits} vs {e_direct}");
    assert!(e_hits < 0.25, "the model learned something: {e_hits}");
}
