//! The material-suggestion report: its sections, its tables and its images, and that it opens
//! in headless Chromium with no console errors and no network requests (skipped with a note
//! when Chromium, node or playwright-core is missing; `make test-deps` installs them).

mod common;

use base64::Engine;
use report::*;
use std::process::Command;

fn build(with_confidence: bool, with_materials: bool) -> (Report, String) {
    let mug = common::mug();
    let s = common::saliency(&mug);
    let c = common::confidence(&mug);
    let materials = with_materials.then(|| parse_materials(common::MATERIALS, "four").unwrap());
    let input = SaliencyInput {
        values: &s,
        confidence: with_confidence.then_some(&c[..]),
        model: ModelInfo {
            modality: Some("grasp".into()),
            training_data: Some("simulated crowd on procedural objects".into()),
            trained: Some("2026-12-01".into()),
            source: "profiles/grasp.model.json".into(),
            extra: vec![("passes".into(), "200".into())],
        },
    };
    let options = SuggestionOptions {
        figure: render::FigureOptions {
            size: 300,
            ..SuggestionOptions::default().figure
        },
        thumbnail: 160,
        ..SuggestionOptions::default()
    };
    let info = MeshInfo {
        name: "mug.obj".into(),
        ..MeshInfo::default()
    };
    let r = material_report(
        &mug,
        &info,
        &input,
        materials.as_ref(),
        &options,
        &progress::Silent,
    )
    .unwrap();
    let mut out = Vec::new();
    write_html(&mut out, &r).unwrap();
    (r, String::from_utf8(out).unwrap())
}

fn section<'a>(r: &'a Report, title: &str) -> &'a Section {
    r.sections
        .iter()
        .find(|s| s.title == title)
        .unwrap_or_else(|| panic!("no section {title}"))
}

#[test]
fn report_has_every_section_and_a_row_per_cluster() {
    let (r, html) = build(true, true);
    for t in [
        "Summary",
        "Saliency",
        "Distribution",
        "Confidence",
        "Clusters and suggested materials",
        "Rendering suggestions",
        "Model",
        "Settings",
    ] {
        section(&r, t);
        assert!(
            html.contains(&format!(">{t}</h2>")),
            "{t} missing from the HTML"
        );
    }
    let table = section(&r, "Clusters and suggested materials")
        .blocks
        .iter()
        .find_map(|b| match b {
            Block::Table(t) => Some(t),
            _ => None,
        })
        .unwrap();
    assert_eq!(table.rows.len(), 4);
    // Most salient first, and it gets the softest material.
    let suggested = table.columns.iter().position(|c| c == "suggested").unwrap();
    assert!(matches!(&table.rows[0][suggested], Cell::Swatch { label, .. } if label == "TPU 85A"));
    assert!(matches!(&table.rows[3][suggested], Cell::Swatch { label, .. } if label == "PLA"));
    // Areas add up to the surface area.
    let area = table.columns.iter().position(|c| c == "area").unwrap();
    let total: f64 = table
        .rows
        .iter()
        .map(|row| match row[area] {
            Cell::Number { value, .. } => value,
            _ => panic!("area is a number"),
        })
        .sum();
    let expected = mesh::normals::surface_area(&common::mug());
    assert!(
        (total - expected).abs() / expected < 1e-9,
        "{total} vs {expected}"
    );
    // Model metadata is shown.
    assert!(html.contains("simulated crowd on procedural objects"));
    assert!(html.contains("2026-12-01"));
    // Every image is an inline PNG that decodes and is not blank.
    let engine = base64::engine::general_purpose::STANDARD;
    let mut n = 0;
    for part in html.split("src=\"data:image/png;base64,").skip(1) {
        let b64 = &part[..part.find('"').unwrap()];
        let img = render::Image::read_png(&engine.decode(b64).unwrap()[..]).unwrap();
        assert!(!img.is_uniform());
        n += 1;
    }
    // Heat, clusters, confidence, wear, grip, and a card per cluster.
    assert_eq!(n, 5 + 4);
    assert!(!html.contains("http://") && !html.contains("https://") && !html.contains("<script"));
}

#[test]
fn without_confidence_or_materials_the_report_says_so() {
    let (r, html) = build(false, false);
    let conf = section(&r, "Confidence");
    assert!(matches!(&conf.blocks[0], Block::Note(t) if t.contains("No confidence values")));
    assert!(html.contains("give --materials"));
}

#[test]
fn same_inputs_same_bytes() {
    assert_eq!(build(true, true).1, build(true, true).1);
}

#[test]
fn more_clusters_than_materials_is_an_error() {
    let mug = common::mug();
    let s = common::saliency(&mug);
    let two = parse_materials(
        "[[material]]\nname = \"TPU\"\n[[material]]\nname = \"PLA\"\n",
        "two",
    )
    .unwrap();
    let input = SaliencyInput {
        values: &s,
        confidence: None,
        model: ModelInfo::default(),
    };
    let options = SuggestionOptions {
        clusters: Some(3),
        ..SuggestionOptions::default()
    };
    let e = material_report(
        &mug,
        &MeshInfo::default(),
        &input,
        Some(&two),
        &options,
        &progress::Silent,
    )
    .unwrap_err();
    assert!(e.to_string().contains("--clusters 2"), "{e}");
}

fn browser_tools() -> Result<std::path::PathBuf, String> {
    let chromium = std::path::Path::new("/usr/bin/chromium");
    if !chromium.exists() {
        return Err("chromium not installed".into());
    }
    if Command::new("node").arg("--version").output().is_err() {
        return Err("node not installed".into());
    }
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tools/js");
    if !dir.join("node_modules/playwright-core").exists() {
        return Err(format!(
            "playwright-core missing in {} (run make test-deps)",
            dir.display()
        ));
    }
    Ok(dir)
}

#[test]
fn report_opens_in_headless_chromium_without_errors_or_network() {
    let dir = match browser_tools() {
        Ok(d) => d,
        Err(why) => {
            eprintln!("skipped: {why}");
            return;
        }
    };
    let (_, html) = build(true, true);
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("report.html");
    std::fs::write(&file, &html).unwrap();
    let shot = tmp.path().join("shot.png");
    let out = Command::new("node")
        .arg(dir.join("check_report.mjs"))
        .arg(&file)
        .arg(&shot)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "browser check failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        r["errors"].as_array().unwrap().len(),
        0,
        "console errors: {r}"
    );
    assert_eq!(
        r["requests"].as_array().unwrap().len(),
        0,
        "network requests: {r}"
    );
    let images = r["images"].as_array().unwrap();
    assert_eq!(images.len(), 9);
    assert!(
        images.iter().all(|i| i["ok"] == true),
        "an image failed to load: {r}"
    );
    let img = render::Image::read_png(&std::fs::read(&shot).unwrap()[..]).unwrap();
    assert!(img.width >= 1000 && img.height >= 800);
    // Not blank: many pixels differ from the background, in several colours.
    let non_white = img
        .rgba
        .chunks_exact(4)
        .filter(|p| p[0] < 235 || p[1] < 235 || p[2] < 235)
        .count();
    assert!(
        non_white > 20_000,
        "screenshot nearly blank: {non_white} non-white pixels"
    );
    if let Some(dest) = std::env::var_os("TACTILE_REPORT_SCREENSHOT") {
        std::fs::copy(&shot, dest).unwrap();
    }
}
