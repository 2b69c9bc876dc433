//! `tactile papercraft` end to end on generated meshes: files, report, SVGs that render, and
//! bad input (exit code 2 with a message that says what to do).

use std::path::Path;
use std::process::{Command, Output};

fn tactile(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tactile"))
        .args(args)
        .output()
        .expect("run tactile")
}

/// A closed UV sphere of radius 40 mm as OBJ text.
fn sphere_obj(rings: usize, segments: usize, open: bool) -> String {
    let r = 40.0f64;
    let mut v = vec![(0.0, 0.0, r)];
    for i in 1..rings {
        let t = std::f64::consts::PI * i as f64 / rings as f64;
        for j in 0..segments {
            let a = std::f64::consts::TAU * j as f64 / segments as f64;
            v.push((r * t.sin() * a.cos(), r * t.sin() * a.sin(), r * t.cos()));
        }
    }
    v.push((0.0, 0.0, -r));
    let south = v.len();
    let id = |i: usize, j: usize| 2 + (i - 1) * segments + j % segments;
    let mut f = Vec::new();
    for j in 0..segments {
        if !open {
            f.push((1, id(1, j), id(1, j + 1)));
        }
        f.push((south, id(rings - 1, j + 1), id(rings - 1, j)));
    }
    for i in 1..rings - 1 {
        for j in 0..segments {
            f.push((id(i, j), id(i + 1, j), id(i + 1, j + 1)));
            f.push((id(i, j), id(i + 1, j + 1), id(i, j + 1)));
        }
    }
    let mut s = String::new();
    for (x, y, z) in v {
        s += &format!("v {x} {y} {z}\n");
    }
    for (a, b, c) in f {
        s += &format!("f {a} {b} {c}\n");
    }
    s
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// `tactile papercraft MESH --units mm --saliency SAL EXTRA... -o OUT`.
fn papercraft(mesh: &str, sal: &str, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["papercraft", mesh, "--units", "mm", "--saliency", sal];
    args.extend_from_slice(extra);
    args.extend(["-o", out.to_str().unwrap()]);
    tactile(&args)
}

/// A saliency CSV for the OBJ file `obj` (its height, in the canonical numbering tactile reads),
/// written beside it.
fn height_saliency(obj: &str) -> String {
    let mesh = meshio::read_canonical(&std::fs::read(obj).unwrap(), Some("obj"))
        .unwrap()
        .mesh;
    let mut csv = String::from("saliency\n");
    for p in &mesh.positions {
        csv += &format!("{}\n", p.z);
    }
    let path = format!("{obj}.saliency.csv");
    std::fs::write(&path, csv).unwrap();
    path
}

#[test]
fn a_sphere_with_saliency_becomes_pages_per_stock_and_a_report() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = write(dir.path(), "ball.obj", &sphere_obj(16, 24, false));
    // Saliency: height (canonical numbering = file order here).
    let n = 2 + 15 * 24;
    let mut csv = String::from("x,y,z,saliency\n");
    let text = sphere_obj(16, 24, false);
    for l in text.lines().filter(|l| l.starts_with("v ")).take(n) {
        let z: f64 = l.split_whitespace().nth(3).unwrap().parse().unwrap();
        csv += &format!("0,0,{z},{}\n", z / 40.0);
    }
    let sal = write(dir.path(), "ball.csv", &csv);
    let out = dir.path().join("net");
    let o = papercraft(
        &mesh,
        &sal,
        &out,
        &["--faces", "300", "--clusters", "3", "--height-mm", "120"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
    let pc = &report["papercraft"];
    assert!(pc["faces"].as_u64().unwrap() <= 300);
    assert_eq!(pc["clusters"], 3);
    assert_eq!(pc["overlaps"], 0);
    assert_eq!(pc["tabs"], pc["cut_edges"]);
    let stocks = pc["stocks"].as_array().unwrap();
    let used: Vec<&str> = stocks
        .iter()
        .filter(|s| s["pages"].as_u64().unwrap() > 0)
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    // Three clusters over four stocks: flimsiest, one middle, sturdiest.
    assert_eq!(used, vec!["80 gsm paper", "160 gsm card", "300 gsm card"]);
    let files: Vec<String> = report["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap().to_string())
        .collect();
    assert_eq!(files.len() as u64, pc["pages"].as_u64().unwrap());
    for f in &files {
        let svg = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(svg.contains("width=\"210mm\"") && svg.contains("height=\"297mm\""));
    }
    assert!(out.join("simplified.obj").exists());
    assert!(out.join("report.html").exists());
    // Every page renders.
    if Command::new("rsvg-convert")
        .arg("--version")
        .output()
        .is_err()
    {
        eprintln!("note: rsvg-convert not installed; skipping the render check");
        return;
    }
    for f in &files {
        let png = dir.path().join(format!("{f}.png"));
        let r = Command::new("rsvg-convert")
            .args([
                "-d",
                "50",
                "-p",
                "50",
                "-o",
                png.to_str().unwrap(),
                out.join(f).to_str().unwrap(),
            ])
            .output()
            .unwrap();
        assert!(
            r.status.success(),
            "{f}: {}",
            String::from_utf8_lossy(&r.stderr)
        );
        let bytes = std::fs::read(&png).unwrap();
        assert!(bytes.starts_with(b"\x89PNG") && bytes.len() > 1000);
    }
}

#[test]
fn same_inputs_give_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = write(dir.path(), "ball.obj", &sphere_obj(12, 16, false));
    let sal = height_saliency(&mesh);
    let run = |name: &str| {
        let out = dir.path().join(name);
        let o = papercraft(&mesh, &sal, &out, &["--faces", "200"]);
        assert!(o.status.success());
        let mut files: Vec<_> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        files.sort();
        files
            .iter()
            .filter(|p| p.extension().is_some_and(|e| e == "svg" || e == "html"))
            .map(|p| std::fs::read(p).unwrap())
            .collect::<Vec<_>>()
    };
    assert_eq!(run("a"), run("b"));
}

#[test]
fn open_meshes_are_capped_and_say_so() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = write(dir.path(), "cup.obj", &sphere_obj(10, 16, true));
    let sal = height_saliency(&mesh);
    let out = dir.path().join("net");
    let o = papercraft(&mesh, &sal, &out, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("the mesh is open") && err.contains("--keep-holes"),
        "{err}"
    );
    // Regression: "capped 1 holes".
    assert!(err.contains("capped 1 hole with"), "{err}");
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["simplify"]["holes"]["holes"], 1);
    assert_eq!(report["papercraft"]["free_edges"], 0);
}

/// Regression: with stderr read by a reader that quits (`tactile papercraft ... 2>&1 | head
/// -1`), the first note written after it quit panicked (exit 101) and no file was written.
#[test]
fn notes_to_a_closed_pipe_do_not_stop_the_work() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = write(dir.path(), "cup.obj", &sphere_obj(10, 16, true));
    let sal = height_saliency(&mesh);
    let out = dir.path().join("net");
    let mut child = Command::new(env!("CARGO_BIN_EXE_tactile"))
        .args([
            "papercraft",
            &mesh,
            "--units",
            "mm",
            "--saliency",
            &sal,
            "-o",
        ])
        .arg(&out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run tactile");
    // The reader goes away before the command has read its mesh, so every note meets a closed
    // pipe.
    drop(child.stderr.take());
    let status = child.wait().unwrap();
    assert!(status.success(), "{status}");
    assert!(out.join("report.json").exists());
    assert!(
        std::fs::read_dir(&out).unwrap().any(|e| e
            .unwrap()
            .path()
            .extension()
            .is_some_and(|x| x == "svg"))
    );
}

#[test]
fn bad_requests_exit_2_with_the_fix() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = write(dir.path(), "ball.obj", &sphere_obj(8, 10, false));
    let sal = height_saliency(&mesh);
    let out = dir.path().join("net");
    let o = out.to_str().unwrap();
    let check = |args: &[&str], needle: &str| {
        let mut args = args.to_vec();
        if !args.contains(&"--saliency") {
            args.extend(["--saliency", sal.as_str()]);
        }
        let r = tactile(&args);
        assert_eq!(r.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    };
    check(
        &[
            "papercraft",
            &mesh,
            "--units",
            "mm",
            "--faces",
            "3",
            "-o",
            o,
        ],
        "at least 4",
    );
    check(
        &[
            "papercraft",
            &mesh,
            "--units",
            "mm",
            "--faces",
            "100000",
            "-o",
            o,
        ],
        "or fewer",
    );
    check(
        &[
            "papercraft",
            &mesh,
            "--units",
            "mm",
            "--page",
            "40x40",
            "-o",
            o,
        ],
        "use --scale",
    );
    check(
        &[
            "papercraft",
            &mesh,
            "--units",
            "mm",
            "--page",
            "bogus",
            "-o",
            o,
        ],
        "a4, a3, letter",
    );
    let sal = write(dir.path(), "short.json", "[1, 2, 3]");
    check(
        &[
            "papercraft",
            &mesh,
            "--units",
            "mm",
            "--saliency",
            &sal,
            "-o",
            o,
        ],
        "one value per vertex",
    );
    let stocks = write(
        dir.path(),
        "s.toml",
        "name = \"x\"\n[[stock]]\nname = \"card\"\ngrammage_gsm = 300\n[[stock]]\nname = \"paper\"\ngrammage_gsm = 80\n",
    );
    check(
        &[
            "papercraft",
            &mesh,
            "--units",
            "mm",
            "--stocks",
            &stocks,
            "-o",
            o,
        ],
        "flimsiest to sturdiest",
    );
    // Regression: tabs taller than the page allows were "the page is too small ... use --scale
    // 0 or less", and a lowest tab above the full tab height was taken without a word.
    check(
        &[
            "papercraft",
            &mesh,
            "--units",
            "mm",
            "--tab-height-mm",
            "1e9",
            "-o",
            o,
        ],
        "leave no room on the printable area",
    );
    check(
        &[
            "papercraft",
            &mesh,
            "--units",
            "mm",
            "--min-tab-mm",
            "8",
            "-o",
            o,
        ],
        "--min-tab-mm 8 is above --tab-height-mm 5",
    );
    assert!(
        !out.exists() || std::fs::read_dir(&out).unwrap().next().is_none(),
        "no partial output"
    );
}

/// Regression: with `--tabs none` a page too small still blamed "its tabs" and offered "smaller
/// tabs", and a scale from `--height-mm` was printed with 17 digits.
#[test]
fn a_page_too_small_names_tabs_only_when_there_are_tabs_and_a_short_scale() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = write(dir.path(), "ball.obj", &sphere_obj(8, 10, false));
    let sal = height_saliency(&mesh);
    let out = dir.path().join("net");
    let run = |extra: &[&str]| {
        let args = [&["--page", "40x40"], extra].concat();
        let r = papercraft(&mesh, &sal, &out, &args);
        assert_eq!(r.status.code(), Some(2), "{args:?}");
        String::from_utf8_lossy(&r.stderr).into_owned()
    };
    let none = run(&["--tabs", "none", "--height-mm", "333.333"]);
    assert!(none.contains("page is too small"), "{none}");
    assert!(!none.contains("tabs"), "{none}");
    let scale = none
        .split("at scale ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .unwrap_or_else(|| panic!("no scale in: {none}"));
    let digits = scale.chars().filter(|c| c.is_ascii_digit()).count();
    assert!(
        scale.parse::<f64>().is_ok() && digits <= 4,
        "scale `{scale}` in: {none}"
    );
    let one = run(&[]);
    assert!(
        one.contains("with its tabs") && one.contains("or tabs"),
        "{one}"
    );
}

/// Regression: `--tab-height-mm` and `--min-tab-mm` with `--tabs none` were taken and ignored
/// without a word (a net without tabs, whatever size was asked for).
#[test]
fn tab_sizes_without_tabs_are_refused_not_ignored() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = write(dir.path(), "ball.obj", &sphere_obj(8, 10, false));
    let sal = height_saliency(&mesh);
    let out = dir.path().join("net");
    for flag in ["--tab-height-mm", "--min-tab-mm"] {
        let r = papercraft(&mesh, &sal, &out, &["--tabs", "none", flag, "3"]);
        assert_eq!(r.status.code(), Some(2), "{flag}");
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(
            err.contains(flag) && err.contains("--tabs none") && err.contains("leave"),
            "{flag}: {err}"
        );
        assert!(!out.exists(), "{flag}: no output after a refusal");
    }
    // Without tabs and without sizes the net is made; with tabs the sizes are taken.
    let r = papercraft(&mesh, &sal, &out, &["--tabs", "none"]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let r = papercraft(
        &mesh,
        &sal,
        &out,
        &["--tabs", "both", "--tab-height-mm", "3"],
    );
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
}

/// Regression: a mesh of 3 faces kept open, with no `--faces` given, was refused as "asked for 3
/// faces", a request the user never made.
#[test]
fn a_mesh_too_small_names_its_size_not_a_request() {
    let dir = tempfile::tempdir().unwrap();
    let open = "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\nf 1 3 2\nf 1 2 4\nf 2 3 4\n";
    let mesh = write(dir.path(), "corner.obj", open);
    let sal = height_saliency(&mesh);
    let out = dir.path().join("net");
    let r = papercraft(&mesh, &sal, &out, &["--keep-holes"]);
    assert_eq!(r.status.code(), Some(2));
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(
        err.contains("has only 3 faces") && !err.contains("asked for"),
        "{err}"
    );
}

/// Regression: a mesh with nothing to simplify was reported as "simplified 4 -> 8 faces", and the
/// free rims left by splitting an edge of four faces told the user to drop a `--keep-holes`
/// they had not given.
#[test]
fn notes_say_what_happened_when_nothing_is_simplified_and_sheets_stay_open() {
    let dir = tempfile::tempdir().unwrap();
    // Four triangles round one edge (from (0,0,0) to (10,0,0)).
    let fan = "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\nv 0 0 -10\nv 5 5 5\n\
               f 1 2 3\nf 1 2 4\nf 1 2 5\nf 1 2 6\n";
    let mesh = write(dir.path(), "fan.obj", fan);
    let sal = height_saliency(&mesh);
    let out = dir.path().join("net");
    let r = papercraft(&mesh, &sal, &out, &[]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(r.status.success(), "{err}");
    assert!(
        err.contains("not simplified: all") && !err.contains("simplified 4 ->"),
        "{err}"
    );
    assert!(
        err.contains("free edges stay open") && err.contains("edges with more than two faces"),
        "{err}"
    );
    assert!(!err.contains("drop --keep-holes"), "{err}");
}

/// Regression: one page or one island was "1 pages", "1 islands" (and "of 1 stocks" in the
/// report) in the final note and report.html.
#[test]
fn counts_of_one_are_singular_in_the_note_and_the_report() {
    let dir = tempfile::tempdir().unwrap();
    let tet = "v 0 0 0\nv 30 0 0\nv 0 30 0\nv 0 0 30\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";
    let mesh = write(dir.path(), "tet.obj", tet);
    let sal = height_saliency(&mesh);
    let out = dir.path().join("net");
    let r = papercraft(&mesh, &sal, &out, &["--clusters", "1"]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(r.status.success(), "{err}");
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
    let p = &report["papercraft"];
    let count = |key: &str, noun: &str| {
        let n = p[key].as_u64().unwrap();
        if n == 1 {
            format!("1 {noun}")
        } else {
            format!("{n} {noun}s")
        }
    };
    let (islands, pages) = (count("islands", "island"), count("pages", "page"));
    assert!(
        err.contains(&format!("4 faces in {islands} on {pages}")),
        "{err}"
    );
    assert!(err.contains(&count("tabs", "tab")), "{err}");
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains(&format!("in {islands} on {pages} of 1 stock")),
        "{html:.2000}"
    );
    for text in [&*err, &*html] {
        for wrong in ["1 pages", "1 islands", "1 stocks", " 1 tabs"] {
            assert!(!text.contains(wrong), "{wrong} in {text:.2000}");
        }
    }
}

/// Regression: a net scaled to a speck (`--height-mm 0.5`, edges a fifth of a millimetre on
/// paper) was written without a word; nobody can cut or fold it.
#[test]
fn a_net_too_small_to_build_by_hand_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = write(dir.path(), "ball.obj", &sphere_obj(8, 10, false));
    let sal = height_saliency(&mesh);
    let note = |height: &str| {
        let out = dir.path().join(format!("net-{height}"));
        let r = papercraft(&mesh, &sal, &out, &["--height-mm", height]);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        String::from_utf8_lossy(&r.stderr).into_owned()
    };
    let speck = note("0.5");
    assert!(
        speck.contains("mm long on paper (the median): too small to cut, fold and number by hand"),
        "{speck}"
    );
    let handy = note("150");
    assert!(!handy.contains("too small to cut"), "{handy}");
}

/// `--rejoin-faces` sets how large an island may be to be taken apart and rejoined: 0 moves no
/// branch, a larger bound moves branches of islands the default leaves alone, and with
/// `--tabs both` (never rejoined) it is refused rather than ignored.
#[test]
fn rejoin_faces_bounds_the_islands_taken_apart() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = write(dir.path(), "ball.obj", &sphere_obj(16, 24, false));
    let sal = height_saliency(&mesh);
    let report = |extra: &[&str], name: &str| {
        let out = dir.path().join(name);
        let mut args = vec!["--faces", "600", "--clusters", "1"];
        args.extend_from_slice(extra);
        let r = papercraft(&mesh, &sal, &out, &args);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        let json: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
        let html = std::fs::read_to_string(out.join("report.html")).unwrap();
        (json["papercraft"].clone(), html)
    };
    let moved = |p: &serde_json::Value| p["merges"]["branches_moved"].as_u64().unwrap();
    let (none, none_html) = report(&["--rejoin-faces", "0"], "none");
    let (default, default_html) = report(&[], "default");
    let (all, all_html) = report(&["--rejoin-faces", "600"], "all");
    assert_eq!(moved(&none), 0, "{none}");
    assert!(moved(&default) > 0, "{default}");
    assert!(none_html.contains("whole islands only"));
    assert!(default_html.contains("islands of up to 100 faces"));
    assert!(all_html.contains("islands of up to 600 faces"));
    // The default leaves this ball's larger islands whole; at 600 their branches move too (the
    // flag is used, not just reported).
    assert!(moved(&all) > moved(&default), "{default}\n{all}");
    let out = dir.path().join("both");
    let r = papercraft(
        &mesh,
        &sal,
        &out,
        &["--tabs", "both", "--rejoin-faces", "200"],
    );
    assert_eq!(r.status.code(), Some(2));
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(
        err.contains("--rejoin-faces") && err.contains("--tabs both"),
        "{err}"
    );
    assert!(!out.exists(), "no output after a refusal");
}

/// Regression: the simplification's deviation was given only in the mesh's own millimetres, so
/// a model drawn at another size (`--scale`, `--height-mm`, a mesh read in metres) showed a
/// figure that was not what a builder finds on the paper. report.html now gives both, the one on
/// paper at the net's scale.
#[test]
fn the_deviation_is_also_given_on_paper_at_the_nets_scale() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = write(dir.path(), "ball.obj", &sphere_obj(12, 16, false));
    let sal = height_saliency(&mesh);
    let out = dir.path().join("net");
    let r = papercraft(&mesh, &sal, &out, &["--faces", "60", "--scale", "0.5"]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(r.status.success(), "{err}");
    assert!(err.contains("deviation on the mesh as read: max"), "{err}");
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let number_after = |key: &str| -> f64 {
        let at = html
            .find(key)
            .unwrap_or_else(|| panic!("{key} not in report.html"))
            + key.len();
        let s: String = html[at..]
            .chars()
            .take_while(|c| c.is_ascii_digit() || *c == '.')
            .collect();
        s.parse().unwrap()
    };
    let on_mesh = number_after("(deviation: max ");
    let on_paper = number_after("on the mesh as read; max ");
    assert!(on_mesh > 0.01, "{on_mesh}");
    assert!(
        (on_paper - 0.5 * on_mesh).abs() <= 0.001,
        "{on_paper} against {on_mesh}"
    );
    assert!(html.contains("on paper at scale 0.5000"));
}
