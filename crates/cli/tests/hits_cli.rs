//! `tactile hits make` and `tactile hits ingest` end to end: generated meshes with a trusted
//! saliency map beside them, the HIT folder checked file by file (images, markers, batch CSV,
//! layout, qualification XML), the same bytes for the same seed, simulated workers' results
//! read back into a rankings file that resolves against the meshes, and bad inputs as exit 2.

mod label_support;

use glam::Vec3;
use hits::manifest::QUALIFICATION_ID;
use hits::results::{Submitted, results_csv};
use hits::{Answer, Manifest, Role};
use label_support::{TACTILE, TestMesh, decode_png, ellipsoid, torus};
use std::path::Path;
use std::process::Command;

fn tactile(args: &[&str], cwd: &Path) -> (i32, String, String) {
    let out = Command::new(TACTILE)
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Latent saliency: height along +Y, in [0, 1].
fn saliency(m: &TestMesh) -> Vec<f32> {
    let b = mesh::bounding_box(&m.positions);
    m.positions
        .iter()
        .map(|p| (p.y - b.min.y) / (b.max.y - b.min.y))
        .collect()
}

fn write_meshes(dir: &Path) -> Vec<(String, Vec<f32>)> {
    std::fs::create_dir_all(dir).unwrap();
    let mut tilted = torus(28, 10);
    for p in &mut tilted.positions {
        *p = Vec3::new(p.x, p.z * 0.8 + p.y * 0.6, p.y * 0.8 - p.z * 0.6);
    }
    let mut out = Vec::new();
    for (name, m) in [("a_egg.obj", ellipsoid(3)), ("b_ring.obj", tilted)] {
        m.write_obj(&dir.join(name));
        let s = saliency(&m);
        let mut csv = String::from("saliency\n");
        for v in &s {
            csv.push_str(&format!("{v}\n"));
        }
        let stem = name.trim_end_matches(".obj");
        std::fs::write(dir.join(format!("{stem}.saliency.csv")), csv).unwrap();
        out.push((name.to_string(), s));
    }
    out
}

const MAKE: &[&str] = &[
    "hits",
    "make",
    "meshes",
    "--modality",
    "grasp",
    "--units",
    "mm",
    "--known-saliency",
    "--pairs-per-mesh",
    "20",
    "--view-px",
    "200",
    "--seed",
    "3",
    "--base-url",
    "https://example.org/h/",
    "--quiet",
    "-o",
];

fn all_files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().display().to_string();
                out.push((rel, std::fs::read(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn make_then_ingest() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let sal = write_meshes(&d.join("meshes"));
    let (code, _, err) = tactile(&[MAKE, &["out"]].concat(), d);
    assert_eq!(code, 0, "{err}");
    let out = d.join("out");
    let m = Manifest::from_json(&std::fs::read(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(m.meshes.len(), 2);
    assert_eq!(m.meshes[0].path, "../meshes/a_egg.obj");
    assert_eq!(
        m.hits.len(),
        2,
        "40 pairs = 2 HITs of 20 pairs and 4 controls"
    );
    assert!(m.hits.iter().all(|h| h.items.len() == 24));

    // The batch: a header and one row per HIT, with the base URL.
    let batch =
        hits::csv::Table::parse(&std::fs::read(out.join("mturk/batch.csv")).unwrap()).unwrap();
    assert_eq!(batch.header.len(), 25);
    assert_eq!(batch.rows.len(), 2);
    for (_, row) in &batch.rows {
        assert!(
            row[1..]
                .iter()
                .all(|u| u.starts_with("https://example.org/h/img/")),
            "{row:?}"
        );
    }
    let qual =
        hits::csv::Table::parse(&std::fs::read(out.join("mturk/qualification.csv")).unwrap())
            .unwrap();
    assert_eq!(qual.rows[0].1[0], QUALIFICATION_ID);
    assert_eq!(qual.rows[0].1.iter().filter(|u| !u.is_empty()).count(), 6);

    // Every image exists, has the documented size, and shows its markers where the manifest says.
    let mut checked = 0;
    for im in &m.images {
        let png = std::fs::read(out.join("public/img").join(format!("{}.png", im.id))).unwrap();
        let (w, h, px) = decode_png(&png);
        assert_eq!((w, h), (404, 232), "two 200 px views and the size caption");
        let spots = im.markers.unwrap();
        assert!(
            spots[0][0].visible && spots[0][1].visible,
            "the first view shows both"
        );
        for view in spots {
            for (k, s) in view.iter().enumerate() {
                if !s.visible {
                    continue;
                }
                let want = if k == 0 {
                    hits::picture::COLOR_A
                } else {
                    hits::picture::COLOR_B
                };
                let hit = (0..24).any(|t| {
                    let a = t as f32 / 24.0 * std::f32::consts::TAU;
                    let (x, y) = (
                        (s.x + 6.5 * a.cos()) as usize,
                        (s.y + 6.5 * a.sin()) as usize,
                    );
                    let i = 4 * (y * w as usize + x);
                    (0..3).all(|c| (px[i + c] as i32 - want[c] as i32).abs() < 40)
                });
                assert!(hit, "image {} marker {k} at {s:?}", im.id);
                checked += 1;
            }
        }
    }
    assert!(checked >= 2 * m.images.len());

    // The other documents.
    let layout = std::fs::read_to_string(out.join("mturk/hit-layout.html")).unwrap();
    assert!(layout.contains("name=\"q24\"") && layout.contains("${image_24}"));
    assert!(layout.contains("https://example.org/h/instructions.html"));
    let instructions = std::fs::read_to_string(out.join("public/instructions.html")).unwrap();
    for &e in &m.examples {
        assert!(instructions.contains(&format!("img/{}.png", m.images[e].id)));
    }
    assert!(instructions.contains("as a whole"));
    let key = std::fs::read_to_string(out.join("mturk/qualification-answer-key.xml")).unwrap();
    assert_eq!(key.matches("<AnswerScore>1</AnswerScore>").count(), 5);
    for xml in ["qualification-test.xml", "qualification-answer-key.xml"] {
        let path = out.join("mturk").join(xml);
        match Command::new("python3")
            .args([
                "-c",
                "import sys, xml.dom.minidom; xml.dom.minidom.parse(sys.argv[1])",
            ])
            .arg(&path)
            .status()
        {
            Ok(s) => assert!(s.success(), "{xml} is not well-formed XML"),
            Err(_) => eprintln!("note: python3 missing; {xml} not parsed"),
        }
    }
    assert!(
        !all_files(&out.join("public"))
            .iter()
            .any(|(n, _)| n.contains("manifest"))
    );

    // Same inputs and seed, same bytes.
    let (code, _, err) = tactile(&[MAKE, &["out2"]].concat(), d);
    assert_eq!(code, 0, "{err}");
    assert!(
        all_files(&out) == all_files(&d.join("out2")),
        "a second run differs"
    );

    // Workers: five careful (by the latent saliency, a small dead band for `same`), two careless.
    let careful = |i: usize| {
        let im = &m.images[i];
        let s = &sal[im.mesh].1;
        let d = s[im.a as usize] - s[im.b as usize];
        Some(if d.abs() < 0.03 {
            Answer::Same
        } else if d > 0.0 {
            Answer::A
        } else {
            Answer::B
        })
    };
    let careless = |i: usize| Some([Answer::B, Answer::Same, Answer::A][i % 3]);
    let mut submitted = Vec::new();
    for w in 0..7 {
        let answer = |i: usize| if w < 5 { careful(i) } else { careless(i) };
        let worker = format!("W{w}");
        submitted.push(Submitted {
            worker: worker.clone(),
            hit: QUALIFICATION_ID.into(),
            answers: m.qualification.items.iter().map(|&i| answer(i)).collect(),
        });
        for h in &m.hits {
            submitted.push(Submitted {
                worker: worker.clone(),
                hit: h.id.clone(),
                answers: h.items.iter().map(|&i| answer(i)).collect(),
            });
        }
    }
    std::fs::write(d.join("results.csv"), results_csv(&m, &submitted)).unwrap();
    let (code, stdout, err) = tactile(
        &[
            "hits",
            "ingest",
            "results.csv",
            "--hits",
            "out",
            "-o",
            "rankings.jsonl",
            "--report",
            "report.json",
        ],
        d,
    );
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.contains("HIT assignments: 14 submitted, 4 rejected"),
        "{stdout}"
    );
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["rejected"], 4);

    // The rankings resolve against the meshes, relative to the rankings file.
    let bytes = std::fs::read(d.join("rankings.jsonl")).unwrap();
    let (lines, _) = rankings::read(&bytes[..]).unwrap();
    assert_eq!(lines.len(), 5 * 2 * 20);
    let resolved = rankings::resolve(&lines, |p| {
        let b = std::fs::read(d.join(p)).map_err(|e| e.to_string())?;
        let c = meshio::read_canonical(&b, Some("obj")).map_err(|e| e.to_string())?;
        Ok(rankings::MeshFacts {
            sha256: rankings::sha256_hex(&b),
            vertex_count: c.mesh.positions.len(),
        })
    })
    .unwrap();
    let mut meshes = resolved.meshes.clone();
    meshes.sort();
    assert_eq!(meshes, vec!["meshes/a_egg.obj", "meshes/b_ring.obj"]);
    for l in &lines {
        let c = &l.comparison;
        assert_eq!(c.source.as_deref(), Some("hit"));
        assert!(
            c.worker.as_deref().unwrap() < "W5",
            "careless answers dropped"
        );
        let s = &sal[meshes.iter().position(|p| *p == c.mesh).unwrap()].1;
        if c.relation == rankings::Relation::More {
            assert!(s[c.a as usize] > s[c.b as usize], "{c:?}");
        }
    }

    // Bad inputs are exit code 2 with the file named.
    let (code, _, err) = tactile(&[MAKE, &["out"]].concat(), d);
    assert_eq!(code, 2, "an existing folder: {err}");
    let (code, _, err) = tactile(
        &[
            "hits",
            "ingest",
            "results.csv",
            "--hits",
            "meshes",
            "-o",
            "x.jsonl",
        ],
        d,
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("manifest.json"), "{err}");
    std::fs::write(d.join("broken.csv"), "WorkerId,\"open\n").unwrap();
    let (code, _, err) = tactile(
        &[
            "hits",
            "ingest",
            "broken.csv",
            "--hits",
            "out",
            "-o",
            "x.jsonl",
        ],
        d,
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("broken.csv"), "{err}");
    std::fs::write(
        d.join("meshes/a_egg.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    let (code, _, err) = tactile(
        &[
            "hits",
            "ingest",
            "results.csv",
            "--hits",
            "out",
            "-o",
            "x.jsonl",
        ],
        d,
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("changed"), "{err}");
    assert!(!d.join("x.jsonl").exists(), "nothing half-written");
}

#[test]
fn known_answers_from_a_trusted_rankings_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let sal = write_meshes(&d.join("meshes"));
    for (name, _) in &sal {
        let stem = name.trim_end_matches(".obj");
        std::fs::remove_file(d.join(format!("meshes/{stem}.saliency.csv"))).unwrap();
    }
    // A researcher's labels: the highest vertices above the lowest, on both meshes.
    let mut known = String::new();
    for (name, s) in &sal {
        let bytes = std::fs::read(d.join("meshes").join(name)).unwrap();
        let mut order: Vec<usize> = (0..s.len()).collect();
        order.sort_by(|&x, &y| s[x].total_cmp(&s[y]));
        for k in 0..8 {
            let c = rankings::Comparison {
                mesh: format!("meshes/{name}"),
                sha256: rankings::sha256_hex(&bytes),
                modality: "grasp".into(),
                a: order[order.len() - 1 - 3 * k] as u32,
                b: order[3 * k] as u32,
                relation: rankings::Relation::More,
                worker: Some("me".into()),
                source: Some("tool".into()),
            };
            let mut line = Vec::new();
            rankings::write_line(&mut line, &c).unwrap();
            known.push_str(std::str::from_utf8(&line).unwrap());
        }
    }
    std::fs::write(d.join("known.jsonl"), known).unwrap();
    let (code, _, err) = tactile(
        &[
            "hits",
            "make",
            "meshes",
            "--modality",
            "grasp",
            "--known",
            "known.jsonl",
            "--pairs-per-mesh",
            "10",
            "--view-px",
            "120",
            "-o",
            "out",
            "--quiet",
        ],
        d,
    );
    assert_eq!(code, 0, "{err}");
    let m = Manifest::from_json(&std::fs::read(d.join("out/manifest.json")).unwrap()).unwrap();
    for im in m.images.iter().filter(|i| i.role != Role::Pair) {
        let s = &sal[im.mesh].1;
        let hi = if im.answer == Some(Answer::A) {
            im.a
        } else {
            im.b
        };
        let lo = if im.answer == Some(Answer::A) {
            im.b
        } else {
            im.a
        };
        assert!(s[hi as usize] > s[lo as usize] + 0.5, "{im:?}");
    }
    // Without units no size is drawn: the images are just the two views.
    let first = &m.images[0];
    let (_, h, _) =
        decode_png(&std::fs::read(d.join(format!("out/public/img/{}.png", first.id))).unwrap());
    assert_eq!(h, 120);
    // A different modality's file is refused; too few known pairs is a clear error.
    let (code, _, err) = tactile(
        &[
            "hits",
            "make",
            "meshes",
            "--modality",
            "press",
            "--known",
            "known.jsonl",
            "-o",
            "out2",
            "--quiet",
        ],
        d,
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("grasp"), "{err}");
    let few: String = std::fs::read_to_string(d.join("known.jsonl"))
        .unwrap()
        .lines()
        .take(5)
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(d.join("few.jsonl"), few).unwrap();
    let (code, _, err) = tactile(
        &[
            "hits",
            "make",
            "meshes",
            "--modality",
            "grasp",
            "--known",
            "few.jsonl",
            "-o",
            "out3",
            "--quiet",
        ],
        d,
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("known pairs"), "{err}");
    assert!(!d.join("out3/manifest.json").exists());
}
