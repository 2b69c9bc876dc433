//! `tactile train`, `tactile saliency` and `tactile views` end to end through the binary: the
//! outputs read back, reproducibility, `--model` profile resolution, and exit code 2 with a
//! message naming the problem for every kind of bad input.

use rankings::{Comparison, sha256_hex, write_line};
use saliency::synthetic::{comparisons, handle_box};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn tactile(args: &[&str], env: &[(&str, &Path)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_tactile"));
    c.args(args);
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().expect("run tactile")
}

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "tactile failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Exit code 2 and a message containing `needle`.
fn bad(out: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert!(err.contains(needle), "expected `{needle}` in: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// Two generated meshes and a rankings file; returns the rankings path.
fn dataset(dir: &Path, per_mesh: usize) -> PathBuf {
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    let mut lines = Vec::new();
    for m in 0..2u64 {
        let task = handle_box(20 + m, false);
        let name = format!("meshes/box_{m}.obj");
        let mut bytes = Vec::new();
        meshio::obj::write_obj(&mut bytes, &task.mesh).unwrap();
        std::fs::write(dir.join(&name), &bytes).unwrap();
        for (a, b, relation) in comparisons(&task, per_mesh, 0.2, m) {
            let c = Comparison {
                mesh: name.clone(),
                sha256: sha256_hex(&bytes),
                modality: "grasp".into(),
                a,
                b,
                relation,
                worker: Some("w1".into()),
                source: Some("simulated".into()),
            };
            write_line(&mut lines, &c).unwrap();
        }
    }
    let path = dir.join("rankings.jsonl");
    std::fs::write(&path, lines).unwrap();
    path
}

fn train(rankings: &Path, model: &Path, seed: u64) -> Output {
    tactile(
        &[
            "train",
            rankings.to_str().unwrap(),
            "-o",
            model.to_str().unwrap(),
            "--passes",
            "2",
            "--optimizer",
            "adam",
            "--seed",
            &seed.to_string(),
            "--quiet",
        ],
        &[],
    )
}

/// A model trained on [`dataset`] in a fresh folder: (folder, model, a mesh of the data, an
/// output CSV path that does not exist yet).
fn trained_box() -> (tempfile::TempDir, PathBuf, PathBuf, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let rankings = dataset(dir.path(), 30);
    let model = dir.path().join("m.model.json");
    ok(&train(&rankings, &model, 1));
    let mesh = dir.path().join("meshes/box_0.obj");
    let out = dir.path().join("out.csv");
    (dir, model, mesh, out)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn train_then_saliency_and_views_write_files_that_read_back() {
    let dir = tempfile::tempdir().unwrap();
    let rankings = dataset(dir.path(), 80);
    let model = dir.path().join("grasp.model.json");
    ok(&train(&rankings, &model, 1));
    assert!(dir.path().join("grasp.loss.csv").is_file());
    let svg = std::fs::read_to_string(dir.path().join("grasp.loss.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("</svg>"));
    let csv = std::fs::read_to_string(dir.path().join("grasp.loss.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3);
    let m = saliency::Model::from_bytes(&std::fs::read(&model).unwrap()).unwrap();
    let info = m.training.as_ref().unwrap();
    assert_eq!(m.modality, "grasp");
    assert_eq!(info.passes, 2);
    assert_eq!(info.loss_per_pass.len(), 2);
    assert_eq!(
        info.rankings_sha256.as_deref(),
        Some(sha256_hex(&std::fs::read(&rankings).unwrap()).as_str())
    );

    let mesh_path = dir.path().join("meshes/box_0.obj");
    let n = meshio::read_canonical(&std::fs::read(&mesh_path).unwrap(), Some("obj"))
        .unwrap()
        .mesh
        .positions
        .len();
    // CSV: header, one row per vertex, values in [0, 1].
    let out_csv = dir.path().join("s.csv");
    ok(&tactile(
        &[
            "saliency",
            s(&mesh_path),
            "--model",
            s(&model),
            "-o",
            s(&out_csv),
            "--units",
            "mm",
        ],
        &[],
    ));
    let text = std::fs::read_to_string(&out_csv).unwrap();
    let mut rows = text.lines();
    assert_eq!(rows.next(), Some("x,y,z,saliency,confidence"));
    let values: Vec<(f32, f32)> = rows
        .map(|r| {
            let c: Vec<f32> = r.split(',').map(|x| x.parse().unwrap()).collect();
            assert_eq!(c.len(), 5);
            (c[3], c[4])
        })
        .collect();
    assert_eq!(values.len(), n);
    assert!(
        values
            .iter()
            .all(|&(v, c)| (0.0..=1.0).contains(&v) && (0.0..=1.0).contains(&c))
    );
    // Stdout without -o is the same CSV.
    let out = tactile(
        &[
            "saliency",
            s(&mesh_path),
            "--model",
            s(&model),
            "--units",
            "mm",
        ],
        &[],
    );
    ok(&out);
    assert_eq!(String::from_utf8(out.stdout).unwrap(), text);
    // CSV coordinates are in the input's units: centimetres give a tenth of the millimetres.
    let out = tactile(
        &[
            "saliency",
            s(&mesh_path),
            "--model",
            s(&model),
            "--units",
            "cm",
        ],
        &[],
    );
    ok(&out);
    let cm = String::from_utf8(out.stdout).unwrap();
    let x_mm: f32 = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let x_cm: f32 = cm
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        (x_mm - x_cm).abs() < 1e-4 * x_mm.abs().max(1.0),
        "{x_mm} {x_cm}"
    );

    // PLY: saliency and confidence properties and jet colours, in canonical order.
    let out_ply = dir.path().join("s.ply");
    ok(&tactile(
        &[
            "saliency",
            s(&mesh_path),
            "--model",
            s(&model),
            "-o",
            s(&out_ply),
            "--units",
            "mm",
        ],
        &[],
    ));
    let ply = meshio::read_canonical(&std::fs::read(&out_ply).unwrap(), Some("ply")).unwrap();
    assert_eq!(ply.mesh.positions.len(), n);
    let sal = &ply.attributes.scalars["saliency"];
    let conf = &ply.attributes.scalars["confidence"];
    for (i, &(v, c)) in values.iter().enumerate() {
        assert!((sal[i] - v).abs() < 1e-6 && (conf[i] - c).abs() < 1e-6);
    }
    assert_eq!(ply.attributes.colors.as_ref().unwrap().len(), n);

    // JSON: an object with a `saliency` array (what --saliency FILE reads).
    let out_json = dir.path().join("s.json");
    ok(&tactile(
        &[
            "saliency",
            s(&mesh_path),
            "--model",
            s(&model),
            "-o",
            s(&out_json),
            "--units",
            "mm",
        ],
        &[],
    ));
    let doc: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&out_json).unwrap()).unwrap();
    assert_eq!(doc["saliency"].as_array().unwrap().len(), n);
    assert_eq!(doc["modality"], "grasp");

    // Views: a depth and a saliency PNG per view, 300 x 300, and an index.
    let views = dir.path().join("views");
    ok(&tactile(
        &[
            "views",
            s(&mesh_path),
            "--model",
            s(&model),
            "-o",
            s(&views),
            "--units",
            "mm",
        ],
        &[],
    ));
    let index: serde_json::Value =
        serde_json::from_slice(&std::fs::read(views.join("views.json")).unwrap()).unwrap();
    assert_eq!(index["views"].as_array().unwrap().len(), 14);
    for k in [0, 13] {
        for kind in ["depth", "saliency"] {
            let bytes = std::fs::read(views.join(format!("view_{k:02}_{kind}.png"))).unwrap();
            let dec = png::Decoder::new(std::io::Cursor::new(bytes));
            let mut r = dec.read_info().unwrap();
            let mut buf = vec![0; r.output_buffer_size().unwrap()];
            let info = r.next_frame(&mut buf).unwrap();
            assert_eq!((info.width, info.height), (300, 300));
            // Something is drawn: not all background.
            assert!(buf.iter().any(|&p| p > 0));
        }
    }

    // Profiles: --model grasp finds $TACTILE_PROFILES/grasp.model.json.
    let profiles = dir.path().join("profiles");
    std::fs::create_dir_all(&profiles).unwrap();
    std::fs::copy(&model, profiles.join("grasp.model.json")).unwrap();
    let out = tactile(
        &[
            "saliency",
            s(&mesh_path),
            "--model",
            "grasp",
            "--units",
            "mm",
        ],
        &[("TACTILE_PROFILES", &profiles)],
    );
    ok(&out);
    assert_eq!(String::from_utf8(out.stdout).unwrap(), text);
}

#[test]
fn training_is_reproducible_through_the_cli() {
    let dir = tempfile::tempdir().unwrap();
    let rankings = dataset(dir.path(), 40);
    let (a, b, c) = (
        dir.path().join("a.model.json"),
        dir.path().join("b.model.json"),
        dir.path().join("c.model.json"),
    );
    ok(&train(&rankings, &a, 4));
    ok(&train(&rankings, &b, 4));
    ok(&train(&rankings, &c, 5));
    let (a, b, c) = (
        std::fs::read(a).unwrap(),
        std::fs::read(b).unwrap(),
        std::fs::read(c).unwrap(),
    );
    assert_eq!(a, b, "same seed, different bytes");
    assert_ne!(a, c, "different seeds, same bytes");
}

#[test]
fn bad_rankings_exit_2_naming_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let rankings = dataset(dir.path(), 5);
    let text = std::fs::read_to_string(&rankings).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let model = dir.path().join("m.model.json");
    let write = |name: &str, body: String| {
        let p = dir.path().join(name);
        std::fs::write(&p, body).unwrap();
        p
    };
    let run = |p: &Path| {
        tactile(
            &["train", s(p), "-o", s(&model), "--passes", "1", "--quiet"],
            &[],
        )
    };

    // A vertex past the end of its mesh, on line 3.
    let mut l = lines.clone();
    let v: serde_json::Value = serde_json::from_str(lines[2]).unwrap();
    let mut v = v.as_object().unwrap().clone();
    v.insert("a".into(), serde_json::json!(999_999));
    let bad_vertex = serde_json::to_string(&v).unwrap();
    l[2] = &bad_vertex;
    bad(&run(&write("vertex.jsonl", l.join("\n") + "\n")), "line 3");
    bad(&run(&dir.path().join("vertex.jsonl")), "vertex 999999");

    // A mesh whose bytes changed since it was labelled.
    let first: serde_json::Value = serde_json::from_str(lines[0]).unwrap();
    let wrong_sha = text.replace(
        first["sha256"].as_str().unwrap(),
        &sha256_hex(b"something else"),
    );
    bad(&run(&write("sha.jsonl", wrong_sha)), "changed");

    // A mesh file that does not exist.
    let missing = text.replace("meshes/box_1.obj", "meshes/nope.obj");
    bad(&run(&write("missing.jsonl", missing)), "no such file");

    // A line that is not a comparison.
    let mut l = lines.clone();
    l[1] = "{\"mesh\": 3}";
    bad(&run(&write("shape.jsonl", l.join("\n") + "\n")), "line 2");

    // No comparisons at all.
    bad(
        &run(&write("empty.jsonl", "# nothing\n".into())),
        "no comparisons",
    );
    // Two modalities in one file.
    let mut l = lines.clone();
    let press = lines[3].replace("\"grasp\"", "\"press\"");
    l[3] = &press;
    bad(
        &run(&write("modality.jsonl", l.join("\n") + "\n")),
        "line 4",
    );
    // The rankings file itself is missing.
    bad(&run(&dir.path().join("absent.jsonl")), "no such file");
    // Bad settings.
    bad(
        &tactile(
            &["train", s(&rankings), "-o", s(&model), "--hidden", "100,x"],
            &[],
        ),
        "--hidden",
    );
    bad(
        &tactile(&["train", s(&rankings), "-o", s(&model), "--lr=0"], &[]),
        "learning rate",
    );
    bad(
        &tactile(
            &["train", s(&rankings), "-o", s(&model), "--stride-px", "0"],
            &[],
        ),
        "stride",
    );
    // Nothing was written by any failed run.
    assert!(!model.exists());
}

#[test]
fn bad_models_and_meshes_exit_2() {
    let (dir, model, mesh, out) = trained_box();
    let text = std::fs::read_to_string(&model).unwrap();

    let v2 = dir.path().join("v2.model.json");
    std::fs::write(&v2, text.replacen("\"version\":1", "\"version\":2", 1)).unwrap();
    bad(
        &tactile(
            &["saliency", s(&mesh), "--model", s(&v2), "-o", s(&out)],
            &[],
        ),
        "version 2",
    );
    let cut = dir.path().join("cut.model.json");
    std::fs::write(&cut, &text[..text.len() / 3]).unwrap();
    bad(
        &tactile(&["saliency", s(&mesh), "--model", s(&cut)], &[]),
        "cut.model.json",
    );
    let shape = dir.path().join("shape.model.json");
    std::fs::write(
        &shape,
        text.replacen("\"stride_px\":5", "\"stride_px\":3", 1),
    )
    .unwrap();
    bad(
        &tactile(&["saliency", s(&mesh), "--model", s(&shape)], &[]),
        "225 inputs",
    );
    bad(
        &tactile(
            &[
                "saliency",
                s(&mesh),
                "--model",
                s(&dir.path().join("none.model.json")),
            ],
            &[],
        ),
        "no such file",
    );
    // A default profile that is not built says how to build it.
    let empty = dir.path().join("no-profiles");
    std::fs::create_dir_all(&empty).unwrap();
    bad(
        &tactile(
            &["saliency", s(&mesh), "--model", "touch"],
            &[("TACTILE_PROFILES", &empty)],
        ),
        "make profiles",
    );
    bad(
        &tactile(
            &[
                "views",
                s(&mesh),
                "--model",
                "grasp",
                "-o",
                s(&dir.path().join("v")),
            ],
            &[("TACTILE_PROFILES", &empty)],
        ),
        "make profiles",
    );
    // Broken meshes.
    let broken = dir.path().join("broken.obj");
    std::fs::write(&broken, "v 0 0 0\nv 1 0 0\nf 1 2 7\n").unwrap();
    bad(
        &tactile(
            &["saliency", s(&broken), "--model", s(&model), "-o", s(&out)],
            &[],
        ),
        "broken.obj",
    );
    let empty_mesh = dir.path().join("empty.stl");
    std::fs::write(&empty_mesh, "").unwrap();
    bad(
        &tactile(&["saliency", s(&empty_mesh), "--model", s(&model)], &[]),
        "empty.stl",
    );
    let nan = dir.path().join("nan.obj");
    std::fs::write(&nan, "v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n").unwrap();
    bad(
        &tactile(&["saliency", s(&nan), "--model", s(&model)], &[]),
        "nan.obj",
    );
    // An output format it cannot write.
    bad(
        &tactile(
            &[
                "saliency",
                s(&mesh),
                "--model",
                s(&model),
                "-o",
                s(&dir.path().join("x.txt")),
            ],
            &[],
        ),
        "extension",
    );
    assert!(!out.exists());
}

/// Regression: `--blend-iterations 1000000000`, or a model file whose blend asks for that many
/// passes, ran for days (the radius was capped at `MAX_PASSES`, the pass count was not); a model
/// file's blend weight outside [0, 1] was taken (and clamped) without a word.
#[test]
fn blends_of_endless_passes_are_refused() {
    let (dir, model, mesh, out) = trained_box();
    bad(
        &tactile(
            &[
                "saliency",
                s(&mesh),
                "--model",
                s(&model),
                "--blend-iterations",
                "1000000000",
                "-o",
                s(&out),
            ],
            &[],
        ),
        "--blend-iterations 1000000000: give at most 4000",
    );
    let mut json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&model).unwrap()).unwrap();
    for (blend, needle) in [
        (
            serde_json::json!({"iterations": 1000000000u32, "neighbour_weight": 0.5}),
            "1000000000 blending passes",
        ),
        (
            serde_json::json!({"iterations": 2, "neighbour_weight": 7.0}),
            "neighbour weight 7",
        ),
    ] {
        json["blend"] = blend;
        let damaged = dir.path().join("blend.model.json");
        std::fs::write(&damaged, json.to_string()).unwrap();
        let r = tactile(
            &["saliency", s(&mesh), "--model", s(&damaged), "-o", s(&out)],
            &[],
        );
        bad(&r, "blend.model.json");
        bad(&r, needle);
    }
    assert!(!out.exists());
    // The most passes allowed still run.
    ok(&tactile(
        &[
            "saliency",
            s(&mesh),
            "--model",
            s(&model),
            "--blend-iterations",
            "4000",
            "-o",
            s(&out),
        ],
        &[],
    ));
}
