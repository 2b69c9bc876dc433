//! HITs made from shapes with a known latent saliency, answered by simulated workers (careful
//! ones with perception noise, careless ones at random, one who always says A), written as an
//! MTurk results file and read back: the filters of paper section 3 keep the careful and drop the
//! careless, and the report's figures match what happened.

use glam::Vec3;
use hits::csv::Table;
use hits::manifest::QUALIFICATION_ID;
use hits::results::{Submitted, results_csv};
use hits::{Answer, IngestOptions, MakeOptions, Manifest, MeshInput, ResultsFile, Role};
use rand::{RngExt, SeedableRng};
use rankings::Relation;

/// An ellipsoid with semi-axes `s`, as a UV sphere.
fn ellipsoid(s: Vec3, u: u32, v: u32) -> mesh::Mesh {
    let mut p = vec![Vec3::new(0.0, s.y, 0.0)];
    for j in 1..v {
        let t = j as f32 / v as f32 * std::f32::consts::PI;
        for i in 0..u {
            let a = i as f32 / u as f32 * std::f32::consts::TAU;
            p.push(s * Vec3::new(t.sin() * a.cos(), t.cos(), t.sin() * a.sin()));
        }
    }
    p.push(Vec3::new(0.0, -s.y, 0.0));
    let last = (p.len() - 1) as u32;
    let ring = |j: u32, i: u32| 1 + j * u + i % u;
    let mut f = Vec::new();
    for i in 0..u {
        f.push([0, ring(0, i + 1), ring(0, i)]);
        for j in 0..v - 2 {
            f.push([ring(j, i), ring(j, i + 1), ring(j + 1, i + 1)]);
            f.push([ring(j, i), ring(j + 1, i + 1), ring(j + 1, i)]);
        }
        f.push([last, ring(v - 2, i), ring(v - 2, i + 1)]);
    }
    mesh::Mesh::new(p, f, None).unwrap()
}

/// Latent saliency: height, normalised to [0, 1] (the top is grasped, the bottom not).
fn height_saliency(m: &mesh::Mesh) -> Vec<f32> {
    let b = mesh::bounding_box(&m.positions);
    m.positions
        .iter()
        .map(|p| (p.y - b.min.y) / (b.max.y - b.min.y))
        .collect()
}

fn inputs() -> Vec<MeshInput> {
    [
        Vec3::new(30.0, 45.0, 30.0),
        Vec3::new(50.0, 20.0, 35.0),
        Vec3::new(20.0, 60.0, 25.0),
    ]
    .iter()
    .enumerate()
    .map(|(i, &s)| {
        let mesh = ellipsoid(s, 24, 12);
        MeshInput {
            path: format!("shape{i}.obj"),
            sha256: rankings::sha256_hex(format!("shape{i}").as_bytes()),
            saliency: Some(height_saliency(&mesh)),
            up: Vec3::Y,
            size_text: None,
            mesh,
        }
    })
    .collect()
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Careful,
    Careless,
    AlwaysA,
}

/// A worker's answer to image `i`.
fn answer(
    kind: Kind,
    m: &Manifest,
    sal: &[Vec<f32>],
    i: usize,
    rng: &mut impl rand::Rng,
) -> Answer {
    let im = &m.images[i];
    match kind {
        Kind::AlwaysA => Answer::A,
        Kind::Careless => [Answer::A, Answer::B, Answer::Same][rng.random_range(0..3)],
        Kind::Careful => {
            let s = &sal[im.mesh];
            let noise = (rng.random::<f32>() - 0.5) * 0.1;
            let d = s[im.a as usize] - s[im.b as usize] + noise;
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

struct Crowd {
    manifest: Manifest,
    sal: Vec<Vec<f32>>,
    submitted: Vec<Submitted>,
    kinds: Vec<(String, Kind)>,
}

fn crowd() -> Crowd {
    let inputs = inputs();
    let sal: Vec<Vec<f32>> = inputs.iter().map(|m| m.saliency.clone().unwrap()).collect();
    let options = MakeOptions {
        pairs_per_mesh: 20,
        view_px: 160,
        seed: 5,
        ..MakeOptions::default()
    };
    let manifest = hits::plan(&inputs, &[], &options, &progress::Silent).unwrap();
    let mut kinds: Vec<(String, Kind)> = (0..8)
        .map(|i| (format!("careful{i}"), Kind::Careful))
        .collect();
    kinds.extend((0..4).map(|i| (format!("careless{i}"), Kind::Careless)));
    kinds.push(("alwaysA".into(), Kind::AlwaysA));
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let mut submitted = Vec::new();
    for (w, kind) in &kinds {
        let qual = &manifest.qualification.items;
        submitted.push(Submitted {
            worker: w.clone(),
            hit: QUALIFICATION_ID.into(),
            answers: qual
                .iter()
                .map(|&i| Some(answer(*kind, &manifest, &sal, i, &mut rng)))
                .collect(),
        });
        // Every worker does every HIT (careless workers try even when unqualified).
        for h in &manifest.hits {
            submitted.push(Submitted {
                worker: w.clone(),
                hit: h.id.clone(),
                answers: h
                    .items
                    .iter()
                    .map(|&i| Some(answer(*kind, &manifest, &sal, i, &mut rng)))
                    .collect(),
            });
        }
    }
    Crowd {
        manifest,
        sal,
        submitted,
        kinds,
    }
}

fn file(name: &str, text: &str) -> ResultsFile {
    ResultsFile {
        name: name.into(),
        table: Table::parse(text.as_bytes()).unwrap(),
    }
}

#[test]
fn the_plan_has_the_papers_shape() {
    let c = crowd();
    let m = &c.manifest;
    assert_eq!(m.qualification.items.len(), 5);
    assert_eq!(m.examples.len(), 2);
    // 3 meshes x 20 pairs = 60 pairs = 3 HITs of 20 pairs and 4 controls.
    assert_eq!(m.hits.len(), 3);
    for h in &m.hits {
        assert_eq!(h.items.len(), 24);
        let controls: Vec<_> = h
            .items
            .iter()
            .filter(|&&i| m.images[i].role == Role::Control)
            .collect();
        assert_eq!(controls.len(), 4);
        let a = controls
            .iter()
            .filter(|&&&i| m.images[i].answer == Some(Answer::A))
            .count();
        assert_eq!(a, 2, "half the controls are A");
    }
    // Known answers agree with the latent saliency by a wide margin.
    for im in m.images.iter().filter(|i| i.role != Role::Pair) {
        let s = &c.sal[im.mesh];
        let d = s[im.a as usize] - s[im.b as usize];
        match im.answer.unwrap() {
            Answer::A => assert!(d >= 0.5, "{im:?}"),
            Answer::B => assert!(d <= -0.5, "{im:?}"),
            Answer::Same => panic!("no same known answers"),
        }
    }
    // The qualification has both answers, so "always A" fails it.
    let qa: Vec<_> = m
        .qualification
        .items
        .iter()
        .map(|&i| m.images[i].answer.unwrap())
        .collect();
    assert!(qa.contains(&Answer::A) && qa.contains(&Answer::B));
    // Same seed, same plan.
    let again = crowd().manifest;
    assert_eq!(&again, m);
}

#[test]
fn careless_workers_are_filtered_and_the_report_adds_up() {
    let c = crowd();
    let csv = results_csv(&c.manifest, &c.submitted);
    let (kept, report) = hits::ingest(
        &c.manifest,
        &[file("results.csv", &csv)],
        &IngestOptions::default(),
    )
    .unwrap();
    let kind = |w: &str| c.kinds.iter().find(|(n, _)| n == w).unwrap().1;
    // Careful workers pass; always-A fails the qualification (3 A and 2 B).
    for w in &report.workers {
        match kind(&w.worker) {
            Kind::Careful => {
                assert!(w.qualified, "{w:?}");
                assert_eq!(w.hits_kept, w.hits_submitted, "{w:?}");
                assert!(w.agreement.unwrap() > 0.8, "{w:?}");
            }
            Kind::AlwaysA => assert!(!w.qualified && w.hits_kept == 0, "{w:?}"),
            Kind::Careless => assert!(w.agreement.unwrap_or(0.0) < 0.7, "{w:?}"),
        }
    }
    // Nothing from always-A is kept; careless answers are at most a small share.
    assert!(kept.iter().all(|k| k.worker != "alwaysA"));
    let careless = kept
        .iter()
        .filter(|k| kind(&k.worker) == Kind::Careless)
        .count();
    assert!(careless * 10 <= kept.len(), "{careless} of {}", kept.len());
    // The report's figures are what happened.
    let hit_rows = c
        .submitted
        .iter()
        .filter(|s| s.hit != QUALIFICATION_ID)
        .count();
    assert_eq!(report.hit_assignments, hit_rows);
    assert_eq!(report.rejected, report.rejections.len());
    assert_eq!(
        report.rejected,
        report.rejected_unqualified + report.rejected_controls
    );
    assert!((report.rejection_rate - report.rejected as f64 / hit_rows as f64).abs() < 1e-12);
    let kept_hits: usize = report.workers.iter().map(|w| w.hits_kept).sum();
    assert_eq!(kept_hits + report.rejected, hit_rows);
    assert_eq!(kept.len(), kept_hits * 20, "20 pairs per kept HIT");
    assert_eq!(report.kept_answers, kept.len());
    assert_eq!(report.qualification_takers, c.kinds.len());
    // Kept careful answers follow the latent saliency.
    let mut right = 0;
    let mut more = 0;
    for k in kept.iter().filter(|k| kind(&k.worker) == Kind::Careful) {
        if k.relation == Relation::More {
            more += 1;
            right += usize::from(c.sal[k.mesh][k.a as usize] > c.sal[k.mesh][k.b as usize]);
        }
    }
    assert!(right as f64 >= 0.95 * more as f64, "{right} of {more}");
    eprintln!("{}", report.markdown());
    assert!(report.markdown().contains("careful0"));
}

#[test]
fn thresholds_are_settings() {
    let c = crowd();
    let csv = results_csv(&c.manifest, &c.submitted);
    let f = [file("results.csv", &csv)];
    let strict = IngestOptions {
        min_qualification_right: Some(5),
        min_controls_right: Some(4),
        ..Default::default()
    };
    let lax = IngestOptions {
        min_qualification_right: Some(0),
        min_controls_right: Some(0),
        ..Default::default()
    };
    let (_, s) = hits::ingest(&c.manifest, &f, &strict).unwrap();
    let (_, l) = hits::ingest(&c.manifest, &f, &lax).unwrap();
    let (_, d) = hits::ingest(&c.manifest, &f, &IngestOptions::default()).unwrap();
    assert_eq!(l.rejected, 0);
    assert!(s.rejected >= d.rejected && d.rejected > 0);
    // Regression: a threshold above what the HITs hold (`--min-controls 100` on 4 controls) was
    // applied, rejecting every HIT; it is refused with the most that could pass.
    for (options, needle) in [
        (
            IngestOptions {
                min_controls_right: Some(5),
                ..Default::default()
            },
            "--min-controls 5: the HITs were made with 4 controls per HIT",
        ),
        (
            IngestOptions {
                min_qualification_right: Some(6),
                ..Default::default()
            },
            "--min-qualification 6: the HITs were made with 5 qualification items",
        ),
    ] {
        let e = hits::ingest(&c.manifest, &f, &options).unwrap_err();
        assert!(e.to_string().contains(needle), "{e}");
    }
}

#[test]
fn qualification_results_may_come_in_their_own_file() {
    let c = crowd();
    let (q, h): (Vec<Submitted>, Vec<Submitted>) = c
        .submitted
        .iter()
        .cloned()
        .partition(|s| s.hit == QUALIFICATION_ID);
    let both = [
        file("hits.csv", &results_csv(&c.manifest, &h)),
        file("qual.csv", &results_csv(&c.manifest, &q)),
    ];
    let (kept, _) = hits::ingest(&c.manifest, &both, &IngestOptions::default()).unwrap();
    let all = [file("all.csv", &results_csv(&c.manifest, &c.submitted))];
    let (kept_all, _) = hits::ingest(&c.manifest, &all, &IngestOptions::default()).unwrap();
    assert_eq!(kept.len(), kept_all.len());
    // Without them it is an error, unless MTurk's own test screened the workers.
    let only_hits = [file("hits.csv", &results_csv(&c.manifest, &h))];
    let e = hits::ingest(&c.manifest, &only_hits, &IngestOptions::default()).unwrap_err();
    assert!(e.to_string().contains("qualified-by-mturk"), "{e}");
    let trusted = IngestOptions {
        qualified_by_mturk: true,
        ..Default::default()
    };
    let (_, r) = hits::ingest(&c.manifest, &only_hits, &trusted).unwrap();
    assert_eq!(r.rejected_unqualified, 0);
}

#[test]
fn bad_results_files_name_the_row() {
    let c = crowd();
    let csv = results_csv(&c.manifest, &c.submitted[..3]);
    let unknown = csv.replacen(",hit-0001,", ",hit-9999,", 1);
    let e = hits::ingest(&c.manifest, &[file("r.csv", &unknown)], &Default::default()).unwrap_err();
    assert!(
        e.to_string().contains("row 3") && e.to_string().contains("hit-9999"),
        "{e}"
    );
    let no_worker = csv.replacen("WorkerId", "Worker", 1);
    let e = hits::ingest(
        &c.manifest,
        &[file("r.csv", &no_worker)],
        &Default::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("WorkerId"), "{e}");
    // The same assignment twice with different answers.
    let twice = [
        file("a.csv", &csv),
        file("b.csv", &csv.replace(",A\r\n", ",B\r\n")),
    ];
    let e = hits::ingest(&c.manifest, &twice, &Default::default()).unwrap_err();
    assert!(e.to_string().contains("twice"), "{e}");
    // The same file twice is fine.
    let same = [file("a.csv", &csv), file("a.csv", &csv)];
    assert!(hits::ingest(&c.manifest, &same, &Default::default()).is_ok());
}

#[test]
fn crowd_form_task_answers_are_read() {
    let c = crowd();
    let one = &c.submitted[1];
    let h = c.manifest.hits.iter().find(|h| h.id == one.hit).unwrap();
    let json: serde_json::Map<String, serde_json::Value> = one
        .answers
        .iter()
        .enumerate()
        .map(|(s, a)| {
            (
                hits::mturk::field(s + 1),
                serde_json::Value::from(a.unwrap().as_str()),
            )
        })
        .collect();
    let task = serde_json::Value::Array(vec![serde_json::Value::Object(json)]).to_string();
    let rows = vec![
        vec![
            "AssignmentId".into(),
            "WorkerId".into(),
            "Input.hit_id".into(),
            "Answer.taskAnswers".into(),
        ],
        vec!["X1".into(), one.worker.clone(), h.id.clone(), task],
    ];
    let qual_csv = results_csv(&c.manifest, &c.submitted[..1]);
    let files = [
        file("task.csv", &hits::csv::write(&rows)),
        file("q.csv", &qual_csv),
    ];
    let (kept, r) = hits::ingest(&c.manifest, &files, &Default::default()).unwrap();
    assert_eq!(r.hit_assignments, 1);
    assert_eq!(kept.len(), 20);
}

#[test]
fn pairs_are_rounded_up_to_whole_hits() {
    // One mesh, 30 pairs wanted: two full HITs of 20 pairs.
    let inputs = &inputs()[..1];
    let options = MakeOptions {
        pairs_per_mesh: 30,
        view_px: 120,
        known_per_mesh: 12,
        ..MakeOptions::default()
    };
    let m = hits::plan(inputs, &[], &options, &progress::Silent).unwrap();
    assert_eq!(m.hits.len(), 2);
    assert!(m.hits.iter().all(|h| h.items.len() == 24), "{:?}", m.hits);
}

/// Regression: `--view-px 100000` aborted the process on a 40 GB allocation (and `--view-px 0`
/// was reported as "only 0 known pairs usable"), `--pairs-per-mesh 100000000` and `--per-hit
/// 1000000` ran for hours drawing pairs. Each is refused at once, naming the option and the range.
#[test]
fn sizes_past_what_a_hit_can_use_are_refused_before_the_views() {
    let inputs = inputs();
    for (options, needle) in [
        (
            MakeOptions {
                view_px: 100_000,
                ..MakeOptions::default()
            },
            "--view-px 100000: give 32 to 2048",
        ),
        (
            MakeOptions {
                view_px: 0,
                ..MakeOptions::default()
            },
            "--view-px 0",
        ),
        (
            MakeOptions {
                pairs_per_mesh: 100_000_000,
                ..MakeOptions::default()
            },
            "--pairs-per-mesh 100000000: give 1 to 10000",
        ),
        (
            MakeOptions {
                pairs_per_mesh: 0,
                ..MakeOptions::default()
            },
            "--pairs-per-mesh 0",
        ),
        (
            MakeOptions {
                per_hit: 1_000_000,
                ..MakeOptions::default()
            },
            "--per-hit 1000000: give at most 200",
        ),
    ] {
        let e = hits::plan(&inputs, &[], &options, &progress::Silent).unwrap_err();
        assert!(e.to_string().contains(needle), "{needle}: {e}");
    }
    // The smallest view allowed still makes HITs.
    let options = MakeOptions {
        view_px: hits::plan::MIN_VIEW_PX,
        known_per_mesh: 12,
        ..MakeOptions::default()
    };
    assert!(hits::plan(&inputs, &[], &options, &progress::Silent).is_ok());
}
