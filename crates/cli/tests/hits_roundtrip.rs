//! The crowd round trip (issue 9): `tactile hits make` on generated shapes (`shapes` crate, with
//! their latent saliency beside them for the known answers), a results CSV written by the
//! simulated crowd's workers (`crowd` crate: diligent ones with perception noise, careless ones
//! and spammers clicking at random), `tactile hits ingest`, then `tactile train`: the model's
//! held-out error is within 2 points of a model trained on the same answers written to a rankings
//! file directly (the simulation scores its own answers against the latent truth instead of
//! reading the results back through the manifest).
//!
//! Held-out error: the share of vertex pairs on unseen shapes, at least 0.3 apart in latent
//! saliency, that the model orders wrongly.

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

/// The crowd's answer, in the HIT format.
fn answer(
    w: &crowd::Worker,
    setting: crowd::worker::Setting,
    s: &[f32],
    a: u32,
    b: u32,
    rng: &mut impl rand::Rng,
) -> Answer {
    match crowd::worker::answer_in(w, setting, s[a as usize], s[b as usize], rng) {
        crowd::Answer::A => Answer::A,
        crowd::Answer::B => Answer::B,
        crowd::Answer::Same => Answer::Same,
    }
}

/// Held-out pairwise error of a model on shapes it never saw.
fn held_out_error(dir: &Path, model: &str, held: &[(String, Vec<f32>)]) -> f64 {
    let (mut wrong, mut total) = (0usize, 0usize);
    for (name, latent) in held {
        let csv = tactile(
            &[
                "saliency",
                &format!("held/{name}.obj"),
                "--model",
                model,
                "--quiet",
            ],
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
            "hits",
            "make",
            "meshes",
            "--modality",
            "grasp",
            "--units",
            "mm",
            "--known-saliency",
            "--pairs-per-mesh",
            "60",
            "--view-px",
            "120",
            "--seed",
            "2",
            "-o",
            "hits",
            "--quiet",
        ],
        d,
    );
    let m = Manifest::from_json(&std::fs::read(d.join("hits/manifest.json")).unwrap()).unwrap();
    // Manifest meshes are in file-name order, as `latent` is.
    let sal = |mesh: usize| &latent[mesh].1;

    // The simulated crowd's population (diligent, careless and spammers, with their perception
    // noise and `same` thresholds); each HIT answered by three workers.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let population = crowd::worker::PopulationOptions {
        applicants: 16,
        spammer_share: 0.15,
        careless_share: 0.25,
        ..Default::default()
    };
    let workers = crowd::worker::recruit(&population, &mut rng);
    use crowd::worker::Setting;
    // The direct path scores the same answers against the latent truth (not the manifest):
    // qualification items and controls are right when they match the noiseless observer.
    let right = |im: &hits::manifest::ImageEntry, a: Answer| {
        let s = sal(im.mesh);
        let t = crowd::worker::truth(s[im.a as usize], s[im.b as usize], 0.0);
        matches!(
            (t, a),
            (crowd::Answer::A, Answer::A) | (crowd::Answer::B, Answer::B)
        )
    };
    let mut submitted = Vec::new();
    let mut direct = Vec::new();
    let mut qualified = Vec::new();
    for w in &workers {
        let answers: Vec<Option<Answer>> = m
            .qualification
            .items
            .iter()
            .map(|&i| {
                let im = &m.images[i];
                Some(answer(
                    w,
                    Setting::Qualification,
                    sal(im.mesh),
                    im.a,
                    im.b,
                    &mut rng,
                ))
            })
            .collect();
        let score = m
            .qualification
            .items
            .iter()
            .zip(&answers)
            .filter(|&(&i, a)| right(&m.images[i], a.unwrap()))
            .count();
        qualified.push(score >= 4);
        submitted.push(Submitted {
            worker: w.id.clone(),
            hit: QUALIFICATION_ID.into(),
            answers,
        });
    }
    for (h, hit) in m.hits.iter().enumerate() {
        for k in 0..3 {
            let wi = (h * 3 + k) % workers.len();
            let w = &workers[wi];
            let answers: Vec<Option<Answer>> = hit
                .items
                .iter()
                .map(|&i| {
                    let im = &m.images[i];
                    Some(answer(w, Setting::Task, sal(im.mesh), im.a, im.b, &mut rng))
                })
                .collect();
            let controls = hit
                .items
                .iter()
                .zip(&answers)
                .filter(|&(&i, a)| {
                    m.images[i].role == Role::Control && right(&m.images[i], a.unwrap())
                })
                .count();
            if qualified[wi] && controls >= 3 {
                for (s, &i) in hit.items.iter().enumerate() {
                    let im = &m.images[i];
                    if im.role == Role::Pair {
                        direct.push((im.mesh, im.a, im.b, answers[s].unwrap(), w.id.clone()));
                    }
                }
            }
            submitted.push(Submitted {
                worker: w.id.clone(),
                hit: hit.id.clone(),
                answers,
            });
        }
    }
    std::fs::write(d.join("results.csv"), results_csv(&m, &submitted)).unwrap();
    let report = tactile(
        &[
            "hits",
            "ingest",
            "results.csv",
            "--hits",
            "hits",
            "-o",
            "ingested.jsonl",
            "--quiet",
        ],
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
                (
                    c.mesh.clone(),
                    c.a,
                    c.b,
                    c.relation == rankings::Relation::More,
                    c.worker.clone(),
                )
            })
            .collect();
        k.sort();
        k
    };
    assert_eq!(key("ingested.jsonl"), key("direct.jsonl"));

    let train = [
        "--passes",
        "20",
        "--optimizer",
        "adam",
        "--seed",
        "4",
        "--quiet",
    ];
    tactile(
        &[
            &["train", "ingested.jsonl", "-o", "ingested.model.json"],
            &train[..],
        ]
        .concat(),
        d,
    );
    tactile(
        &[
            &["train", "direct.jsonl", "-o", "direct.model.json"],
            &train[..],
        ]
        .concat(),
        d,
    );
    let e_hits = held_out_error(d, "ingested.model.json", &held);
    let e_direct = held_out_error(d, "direct.model.json", &held);
    eprintln!("held-out error: through HITs {e_hits:.4}, direct {e_direct:.4}");
    assert!((e_hits - e_direct).abs() <= 0.02, "{e_hits} vs {e_direct}");
    assert!(e_hits < 0.25, "the model learned something: {e_hits}");
}
