//! `--model` in the fabrication and seeing commands (print, papercraft, render, report) and the
//! report.html that print and papercraft write beside their outputs.
//!
//! A tiny model is trained once per test run with `tactile train` (a few passes on two generated
//! meshes, small views and patches so it runs in seconds); nothing depends on the default
//! profiles existing.

use base64::Engine;
use rankings::{Comparison, sha256_hex, write_line};
use saliency::synthetic::{comparisons, handle_box};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

fn tactile(args: &[&str]) -> Output {
    tactile_env(args, &[])
}

fn tactile_env(args: &[&str], env: &[(&str, &Path)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_tactile"));
    c.args(args).arg("--quiet");
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().expect("run tactile")
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "tactile failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Exit code 2 and a message containing `needle`.
fn bad(o: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "stderr: {err}");
    assert!(err.contains(needle), "expected `{needle}` in: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The rankings file the tiny model is trained on, and the trained model file.
struct Tiny {
    rankings: PathBuf,
    model: PathBuf,
}

/// Trains the tiny grasp model once (in Cargo's per-target scratch folder).
fn tiny() -> &'static Tiny {
    static TINY: OnceLock<Tiny> = OnceLock::new();
    TINY.get_or_init(|| {
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("model_reports");
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("meshes")).unwrap();
        let mut lines = Vec::new();
        for m in 0..2u64 {
            let task = handle_box(40 + m, false);
            let name = format!("meshes/box_{m}.obj");
            let mut bytes = Vec::new();
            meshio::obj::write_obj(&mut bytes, &task.mesh).unwrap();
            std::fs::write(dir.join(&name), &bytes).unwrap();
            for (a, b, relation) in comparisons(&task, 40, 0.2, m) {
                let c = Comparison {
                    mesh: name.clone(),
                    sha256: sha256_hex(&bytes),
                    modality: "grasp".into(),
                    a,
                    b,
                    relation,
                    worker: None,
                    source: Some("simulated".into()),
                };
                write_line(&mut lines, &c).unwrap();
            }
        }
        let rankings = dir.join("rankings.jsonl");
        std::fs::write(&rankings, lines).unwrap();
        let model = dir.join("grasp.model.json");
        ok(&tactile(&[
            "train",
            s(&rankings),
            "-o",
            s(&model),
            "--passes",
            "2",
            "--optimizer",
            "adam",
            "--views",
            "6",
            "--image-px",
            "96",
            "--window-px",
            "25",
            "--stride-px",
            "5",
            "--hidden",
            "16,8",
            "--rotations",
            "0",
            "--view-pairs",
            "2",
        ]));
        Tiny { rankings, model }
    })
}

fn profile(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../profiles/materials")
        .join(name)
        .display()
        .to_string()
}

/// A 50 mm capsule as OBJ.
fn capsule(dir: &Path) -> PathBuf {
    let mesh = testmeshes::capsule(glam::Vec3::ZERO, 10.0, 30.0, 12, 48);
    let obj = dir.join("capsule.obj");
    let mut bytes = Vec::new();
    meshio::obj::write_obj(&mut bytes, &mesh).unwrap();
    std::fs::write(&obj, bytes).unwrap();
    obj
}

/// A closed 80 mm sphere of 16 x 24 quads as OBJ.
fn sphere(dir: &Path) -> PathBuf {
    let mesh = testmeshes::sphere(glam::Vec3::ZERO, 40.0, 16, 24);
    let obj = dir.join("ball.obj");
    let mut bytes = Vec::new();
    meshio::obj::write_obj(&mut bytes, &mesh).unwrap();
    std::fs::write(&obj, bytes).unwrap();
    obj
}

fn vertex_count(path: &Path) -> usize {
    meshio::read_canonical(&std::fs::read(path).unwrap(), Some("obj"))
        .unwrap()
        .mesh
        .positions
        .len()
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Every inline image of a report: (mime, decoded bytes).
fn images(html: &str) -> Vec<(String, Vec<u8>)> {
    let engine = base64::engine::general_purpose::STANDARD;
    html.split("src=\"data:")
        .skip(1)
        .map(|rest| {
            let (mime, after) = rest.split_once(";base64,").unwrap();
            let b64 = &after[..after.find('"').unwrap()];
            (mime.to_string(), engine.decode(b64).unwrap())
        })
        .collect()
}

/// A report that is one self-contained file: nothing to fetch, no scripts.
fn self_contained(html: &str) {
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.contains("Content-Security-Policy"));
    assert!(!html.contains("http://") && !html.contains("https://") && !html.contains("<script"));
}

fn print(obj: &Path, from: &[&str], out: &Path) -> Output {
    let mut args = vec![
        "print",
        s(obj),
        "--units",
        "mm",
        "--materials",
        // profile() returns an owned string: leak one per call (a handful per test run).
        Box::leak(profile("tpu-petg-pla.toml").into_boxed_str()),
        "--voxel",
        "1",
        "-o",
        s(out),
    ];
    args.extend_from_slice(from);
    tactile(&args)
}

#[test]
fn print_with_a_model_matches_print_with_that_models_saliency_and_writes_a_report() {
    let t = tiny();
    let dir = tempfile::tempdir().unwrap();
    let obj = capsule(dir.path());
    // The model's saliency of the input mesh, as a file.
    let csv = dir.path().join("capsule-saliency.csv");
    ok(&tactile(&[
        "saliency",
        s(&obj),
        "--units",
        "mm",
        "--model",
        s(&t.model),
        "-o",
        s(&csv),
    ]));
    let a = dir.path().join("a");
    let b = dir.path().join("b");
    ok(&print(&obj, &["--model", s(&t.model)], &a));
    ok(&print(&obj, &["--saliency", s(&csv)], &b));
    // The model runs on the input mesh (paper 7.2): the same parts as from its saliency file.
    let files = files_in(&a);
    assert_eq!(files, files_in(&b));
    let stls: Vec<&String> = files.iter().filter(|f| f.ends_with(".stl")).collect();
    assert_eq!(stls.len(), 4, "{files:?}");
    for f in stls.iter().map(|f| f.as_str()).chain(["capsule.3mf"]) {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f}"
        );
    }
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(a.join("report.json")).unwrap()).unwrap();
    assert_eq!(json["saliency"]["modality"], "grasp");
    assert_eq!(
        json["saliency"]["vertices"].as_u64().unwrap() as usize,
        vertex_count(&obj)
    );

    // report.html: parts with thumbnails, the model's metadata, settings; all inline.
    let html = std::fs::read_to_string(a.join("report.html")).unwrap();
    self_contained(&html);
    for section in [
        "Summary",
        "Parts",
        "Saliency",
        "Distribution",
        "Confidence",
        "Model",
        "Settings",
    ] {
        assert!(html.contains(&format!(">{section}</h2>")), "{section}");
    }
    let parts = json["parts"].as_array().unwrap();
    for p in parts {
        let stl = p["stl"].as_str().unwrap();
        assert!(html.contains(&format!("href=\"{stl}\"")), "{stl} linked");
        assert!(html.contains(p["material"].as_str().unwrap()));
        assert!(html.contains(&format!(
            "{:.2} cm³",
            p["volume_mm3"].as_f64().unwrap() / 1000.0
        )));
        assert!(html.contains(&format!("{:.1} g", p["mass_g"].as_f64().unwrap())));
    }
    let rankings_hash = sha256_hex(&std::fs::read(&t.rankings).unwrap());
    assert!(html.contains(&rankings_hash), "training data hash shown");
    assert!(
        html.contains("80 comparisons"),
        "training data counts shown"
    );
    assert!(html.contains("mlp 25-16-8-1"), "model kind shown");
    assert!(
        html.contains("2 one-ring passes (weight 0.5; the model file names none)"),
        "the blending shown"
    );
    assert!(html.contains("grasp saliency"));
    assert!(
        !html.contains("No confidence values"),
        "the model gives confidence"
    );
    // Heat, clusters, confidence, the assembled parts and one thumbnail per part: all PNGs that
    // decode to something other than a blank.
    let imgs = images(&html);
    assert_eq!(imgs.len(), 4 + parts.len());
    for (mime, bytes) in &imgs {
        assert_eq!(mime, "image/png");
        let img = render::Image::read_png(&bytes[..]).unwrap();
        assert!(!img.is_uniform());
    }
    // The report from a file names the file and has no model metadata.
    let from_file = std::fs::read_to_string(b.join("report.html")).unwrap();
    assert!(from_file.contains("capsule-saliency.csv"));
    assert!(!from_file.contains(&rankings_hash));
}

#[test]
fn papercraft_runs_the_model_on_the_simplified_mesh_and_reports_its_pages() {
    let t = tiny();
    let dir = tempfile::tempdir().unwrap();
    let obj = sphere(dir.path());
    let out = dir.path().join("net");
    ok(&tactile(&[
        "papercraft",
        s(&obj),
        "--units",
        "mm",
        "--model",
        s(&t.model),
        "--faces",
        "200",
        "--clusters",
        "3",
        "--height-mm",
        "100",
        "-o",
        s(&out),
    ]));
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
    // Paper 7.1: "We compute the saliency map for the simplified shape".
    let simplified = vertex_count(&out.join("simplified.obj"));
    assert_eq!(json["saliency_on"], "simplified mesh");
    assert_eq!(
        json["saliency"]["vertices"].as_u64().unwrap() as usize,
        simplified
    );
    assert!(simplified < vertex_count(&obj));
    assert_eq!(json["saliency"]["modality"], "grasp");

    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    self_contained(&html);
    for section in ["Pages", "Paper stocks", "Saliency", "Confidence", "Model"] {
        assert!(html.contains(&format!(">{section}</h2>")), "{section}");
    }
    // Each page's thumbnail is that page's SVG file, byte for byte.
    let pages: Vec<String> = json["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap().to_string())
        .collect();
    assert_eq!(
        pages.len() as u64,
        json["papercraft"]["pages"].as_u64().unwrap()
    );
    let imgs = images(&html);
    let svgs: Vec<&Vec<u8>> = imgs
        .iter()
        .filter(|(m, _)| m == "image/svg+xml")
        .map(|(_, b)| b)
        .collect();
    assert_eq!(svgs.len(), pages.len());
    for (page, bytes) in pages.iter().zip(&svgs) {
        assert_eq!(&std::fs::read(out.join(page)).unwrap(), *bytes, "{page}");
        assert!(html.contains(&format!("href=\"{page}\"")));
    }
    // Heat, the stock of every face, the confidence map.
    assert_eq!(imgs.len() - svgs.len(), 3);
    // Per stock: pages and paper; the used stocks' masses are shown.
    for st in json["papercraft"]["stocks"].as_array().unwrap() {
        assert!(html.contains(st["name"].as_str().unwrap()));
    }
    assert!(html.contains(" g</td>"));
    assert!(html.contains(&sha256_hex(&std::fs::read(&t.rankings).unwrap())));
}

#[test]
fn render_and_report_take_a_model_and_show_its_metadata() {
    let t = tiny();
    let dir = tempfile::tempdir().unwrap();
    let obj = capsule(dir.path());
    let png = dir.path().join("heat.png");
    ok(&tactile(&[
        "render",
        s(&obj),
        "--model",
        s(&t.model),
        "--size",
        "96",
        "-o",
        s(&png),
    ]));
    let img = render::Image::read_png(&std::fs::read(&png).unwrap()[..]).unwrap();
    assert!(!img.is_uniform());
    let html = dir.path().join("report.html");
    ok(&tactile(&[
        "report",
        s(&obj),
        "--model",
        s(&t.model),
        "--size",
        "128",
        "-o",
        s(&html),
    ]));
    let text = std::fs::read_to_string(&html).unwrap();
    self_contained(&text);
    assert!(text.contains("grasp saliency"));
    assert!(text.contains("80 comparisons") && text.contains("on 2 meshes"));
    assert!(text.contains(&sha256_hex(&std::fs::read(&t.rankings).unwrap())));
    assert!(text.contains(&sha256_hex(&std::fs::read(&t.model).unwrap())));
    assert!(
        text.contains("not recorded in the model file"),
        "no date in the file"
    );
    assert!(!text.contains("No confidence values"));
}

#[test]
fn exactly_one_of_model_and_saliency_and_a_missing_profile_says_make_profiles() {
    let dir = tempfile::tempdir().unwrap();
    let obj = capsule(dir.path());
    let csv = dir.path().join("s.csv");
    std::fs::write(&csv, "saliency\n1\n").unwrap();
    let mats = profile("tpu-pla.toml");
    let out = dir.path().join("out");
    let html = dir.path().join("r.html");
    let png = dir.path().join("r.png");
    let commands: [Vec<&str>; 4] = [
        vec!["print", s(&obj), "--materials", &mats, "-o", s(&out)],
        vec!["papercraft", s(&obj), "-o", s(&out)],
        vec!["render", s(&obj), "-o", s(&png)],
        vec!["report", s(&obj), "-o", s(&html)],
    ];
    let empty = dir.path().join("no-profiles");
    std::fs::create_dir(&empty).unwrap();
    for cmd in &commands {
        // Neither.
        bad(&tactile(cmd), "--model");
        // Both.
        let mut both = cmd.clone();
        both.extend(["--model", "grasp", "--saliency", s(&csv)]);
        bad(&tactile(&both), "cannot be used with");
        // A default profile that is not built.
        let mut missing = cmd.clone();
        missing.extend(["--model", "grasp"]);
        bad(
            &tactile_env(&missing, &[("TACTILE_PROFILES", &empty)]),
            "make profiles",
        );
        // A model file that is not one.
        let mut broken = cmd.clone();
        broken.extend(["--model", s(&csv)]);
        bad(&tactile(&broken), "s.csv");
    }
    assert!(!out.exists() && !html.exists() && !png.exists());
}

fn browser_tools() -> Result<PathBuf, String> {
    if !Path::new("/usr/bin/chromium").exists() {
        return Err("chromium not installed".into());
    }
    if Command::new("node").arg("--version").output().is_err() {
        return Err("node not installed".into());
    }
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tools/js");
    if !dir.join("node_modules/playwright-core").exists() {
        return Err(format!(
            "playwright-core missing in {} (run make test-deps)",
            dir.display()
        ));
    }
    Ok(dir)
}

/// Opens `html` in headless Chromium: no console errors, no network requests, every image loads.
fn opens_cleanly(tools: &Path, html: &Path, images: usize) {
    let shot = html.with_extension("png");
    let o = Command::new("node")
        .arg(tools.join("check_report.mjs"))
        .arg(html)
        .arg(&shot)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "browser check failed:\n{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        r["errors"].as_array().unwrap().len(),
        0,
        "console errors: {r}"
    );
    assert_eq!(r["requests"].as_array().unwrap().len(), 0, "network: {r}");
    let imgs = r["images"].as_array().unwrap();
    assert_eq!(imgs.len(), images, "{r}");
    assert!(imgs.iter().all(|i| i["ok"] == true), "an image failed: {r}");
    let img = render::Image::read_png(&std::fs::read(&shot).unwrap()[..]).unwrap();
    assert!(!img.is_uniform(), "blank screenshot");
}

#[test]
fn print_and_papercraft_reports_open_in_headless_chromium() {
    let tools = match browser_tools() {
        Ok(d) => d,
        Err(why) => {
            eprintln!("skipped: {why}");
            return;
        }
    };
    let t = tiny();
    let dir = tempfile::tempdir().unwrap();
    let obj = capsule(dir.path());
    let p = dir.path().join("print");
    ok(&print(&obj, &["--model", s(&t.model)], &p));
    let parts = files_in(&p).iter().filter(|f| f.ends_with(".stl")).count();
    opens_cleanly(&tools, &p.join("report.html"), 4 + parts);

    let ball = sphere(dir.path());
    let n = dir.path().join("net");
    ok(&tactile(&[
        "papercraft",
        s(&ball),
        "--units",
        "mm",
        "--model",
        s(&t.model),
        "--faces",
        "200",
        "--height-mm",
        "100",
        "-o",
        s(&n),
    ]));
    let pages = files_in(&n).iter().filter(|f| f.ends_with(".svg")).count();
    opens_cleanly(&tools, &n.join("report.html"), 3 + pages);
}
