//! `tactile render` and `tactile report` end to end: every output kind, and bad inputs give exit
//! code 2 with a message naming the file, leaving no output behind.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn tactile(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tactile"))
        .args(args)
        .arg("--quiet")
        .output()
        .unwrap()
}

/// A capped cylinder (40 segments) with a box-like handle, as OBJ, and a saliency CSV that rises
/// towards the handle, with a confidence column.
fn fixture(dir: &Path) -> (PathBuf, PathBuf, usize) {
    let (seg, rows) = (40, 6);
    let mut obj = String::new();
    let mut v = Vec::new();
    for j in 0..=rows {
        for i in 0..seg {
            let u = i as f32 / seg as f32 * std::f32::consts::TAU;
            v.push([30.0 * u.cos(), j as f32 * 12.0, -30.0 * u.sin()]);
        }
    }
    v.push([0.0, 0.0, 0.0]);
    v.push([0.0, rows as f32 * 12.0, 0.0]);
    for p in &v {
        writeln!(obj, "v {} {} {}", p[0], p[1], p[2]).unwrap();
    }
    let id = |i: usize, j: usize| j * seg + i % seg + 1;
    for j in 0..rows {
        for i in 0..seg {
            writeln!(obj, "f {} {} {}", id(i, j), id(i + 1, j), id(i + 1, j + 1)).unwrap();
            writeln!(obj, "f {} {} {}", id(i, j), id(i + 1, j + 1), id(i, j + 1)).unwrap();
        }
    }
    let (bottom, top) = (v.len() - 1, v.len());
    for i in 0..seg {
        writeln!(obj, "f {} {} {}", bottom, id(i + 1, 0), id(i, 0)).unwrap();
        writeln!(obj, "f {} {} {}", top, id(i, rows), id(i + 1, rows)).unwrap();
    }
    let mesh = dir.join("cup.obj");
    std::fs::write(&mesh, obj).unwrap();
    let mut csv = String::from("x,y,z,saliency,confidence\n");
    for p in &v {
        let s = ((p[0] + 30.0) / 60.0).powi(2);
        writeln!(csv, "{},{},{},{s},{}", p[0], p[1], p[2], p[1] / 72.0).unwrap();
    }
    let sal = dir.join("cup.csv");
    std::fs::write(&sal, csv).unwrap();
    (mesh, sal, v.len())
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn render_writes_png_ply_and_glb() {
    let dir = tempfile::tempdir().unwrap();
    let (mesh, sal, n) = fixture(dir.path());
    for (style, ext) in [
        ("heat", "png"),
        ("clusters", "png"),
        ("wear", "ply"),
        ("grip", "glb"),
    ] {
        let out = dir.path().join(format!("{style}.{ext}"));
        let mut args = vec![
            "render",
            s(&mesh),
            "--saliency",
            s(&sal),
            "--style",
            style,
            "--view",
            "front,30:20",
            "--size",
            "120",
        ];
        // Only where clusters are drawn (heat and wear shade by the saliency itself).
        if matches!(style, "clusters" | "grip") {
            args.extend(["--clusters", "3"]);
        }
        args.extend(["-o", s(&out)]);
        let r = tactile(&args);
        assert!(
            r.status.success(),
            "{style}: {}",
            String::from_utf8_lossy(&r.stderr)
        );
        let bytes = std::fs::read(&out).unwrap();
        match ext {
            "png" => assert_eq!(&bytes[1..4], b"PNG"),
            "glb" => assert_eq!(&bytes[..4], b"glTF"),
            _ => {
                let text = String::from_utf8_lossy(&bytes[..400]);
                assert!(text.contains(&format!("element vertex {n}")), "{text}");
                assert!(
                    text.contains("property uchar red") && text.contains("saliency"),
                    "{text}"
                );
            }
        }
    }
}

/// Regression: `--clusters` with the heat or wear style on a PNG or PLY was taken and ignored
/// without a word (those styles shade by the saliency, not by clusters).
#[test]
fn clusters_where_no_style_draws_them_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (mesh, sal, _) = fixture(dir.path());
    let run = |style: &str, out: &Path| {
        tactile(&[
            "render",
            s(&mesh),
            "--saliency",
            s(&sal),
            "--style",
            style,
            "--size",
            "64",
            "--clusters",
            "3",
            "-o",
            s(out),
        ])
    };
    for (style, ext) in [("heat", "png"), ("wear", "png"), ("heat", "ply")] {
        let out = dir.path().join(format!("{style}.{ext}"));
        let r = run(style, &out);
        assert_bad(&r, &format!("--clusters with --style {style}"), &out);
    }
    // A .glb's materials are clusters in every style.
    let out = dir.path().join("heat.glb");
    let r = run("heat", &out);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
}

/// Regression: 200 views at 4096 px were drawn side by side into one 820,000 px wide figure: the
/// process grew past 14 GB and ran on (`render` and `report` alike).
#[test]
fn figures_wider_than_viewers_open_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (mesh, sal, _) = fixture(dir.path());
    let views = vec!["front"; 200].join(",");
    for (command, out) in [("render", "wide.png"), ("report", "wide.html")] {
        let out = dir.path().join(out);
        let r = tactile(&[
            command,
            s(&mesh),
            "--saliency",
            s(&sal),
            "--view",
            &views,
            "--size",
            "4096",
            "-o",
            s(&out),
        ]);
        assert_bad(&r, "give at most 7 views at this --size", &out);
    }
    // As many views as fit at a small size are drawn.
    let out = dir.path().join("row.png");
    let r = tactile(&[
        "render",
        s(&mesh),
        "--saliency",
        s(&sal),
        "--view",
        &["front"; 12].join(","),
        "--size",
        "64",
        "-o",
        s(&out),
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
}

#[test]
fn report_writes_one_html_file() {
    let dir = tempfile::tempdir().unwrap();
    let (mesh, sal, _) = fixture(dir.path());
    let mats = dir.path().join("paper.toml");
    std::fs::write(
        &mats,
        "[[stock]]\nname = \"80 gsm\"\ngsm = 80\n[[stock]]\nname = \"300 gsm card\"\ngsm = 300\ncolor = \"#b08850\"\n",
    )
    .unwrap();
    let out = dir.path().join("report.html");
    let r = tactile(&[
        "report",
        s(&mesh),
        "--saliency",
        s(&sal),
        "--materials",
        s(&mats),
        "--size",
        "160",
        "-o",
        s(&out),
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let html = std::fs::read_to_string(&out).unwrap();
    assert!(html.contains("300 gsm card") && html.contains("Confidence"));
    assert!(
        !html.contains("No confidence values"),
        "the CSV has a confidence column"
    );
    assert!(html.contains(" g</td>"), "paper masses are known from gsm");
}

fn assert_bad(r: &Output, needle: &str, out: &Path) {
    assert_eq!(
        r.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.contains(needle), "`{needle}` not in: {err}");
    assert!(!out.exists(), "no output after a failure");
    let leftovers: Vec<_> = std::fs::read_dir(out.parent().unwrap())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("tactile-tmp"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn bad_inputs_exit_2_and_name_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let (mesh, sal, n) = fixture(dir.path());
    let out = dir.path().join("x.png");
    // Too few values.
    let short = dir.path().join("short.csv");
    std::fs::write(&short, "saliency\n0.1\n0.2\n").unwrap();
    let r = tactile(&["render", s(&mesh), "--saliency", s(&short), "-o", s(&out)]);
    assert_bad(&r, "short.csv", &out);
    // A NaN.
    let nan = dir.path().join("nan.json");
    let mut vals = vec!["0.5"; n];
    vals[3] = "\"x\"";
    std::fs::write(&nan, format!("[{}]", vals.join(","))).unwrap();
    let r = tactile(&["render", s(&mesh), "--saliency", s(&nan), "-o", s(&out)]);
    assert_bad(&r, "nan.json", &out);
    // An output kind it cannot write.
    let jpg = dir.path().join("x.jpg");
    let r = tactile(&["render", s(&mesh), "--saliency", s(&sal), "-o", s(&jpg)]);
    assert_bad(&r, ".png, .ply or .glb", &jpg);
    // Constant saliency cannot make 4 clusters.
    let flat = dir.path().join("flat.json");
    std::fs::write(&flat, format!("[{}]", vec!["0.5"; n].join(","))).unwrap();
    let r = tactile(&[
        "render",
        s(&mesh),
        "--saliency",
        s(&flat),
        "--style",
        "grip",
        "-o",
        s(&out),
    ]);
    assert_bad(&r, "distinct", &out);
    // More clusters than materials; a broken profile.
    let html = dir.path().join("r.html");
    let two = dir.path().join("two.toml");
    std::fs::write(
        &two,
        "[[material]]\nname = \"TPU\"\n[[material]]\nname = \"PLA\"\n",
    )
    .unwrap();
    let r = tactile(&[
        "report",
        s(&mesh),
        "--saliency",
        s(&sal),
        "--materials",
        s(&two),
        "--clusters",
        "3",
        "-o",
        s(&html),
    ]);
    assert_bad(&r, "--clusters 2", &html);
    let broken = dir.path().join("broken.toml");
    std::fs::write(&broken, "[[material]\nname = ").unwrap();
    let r = tactile(&[
        "report",
        s(&mesh),
        "--saliency",
        s(&sal),
        "--materials",
        s(&broken),
        "-o",
        s(&html),
    ]);
    assert_bad(&r, "broken.toml", &html);
    let r = tactile(&[
        "render",
        s(&mesh),
        "--saliency",
        s(&sal),
        "--size",
        "5",
        "-o",
        s(&out),
    ]);
    assert_bad(&r, "--size", &out);
}
