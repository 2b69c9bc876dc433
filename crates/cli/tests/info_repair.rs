//! `tactile info` and `tactile repair` end to end.

use std::process::Command;

fn tactile() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tactile"))
}

fn corpus(name: &str) -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/corpus")
        .join(name)
}

#[test]
fn info_json_reports_the_corpus_facts() {
    let out = tactile()
        .args(["info", "--json", "--units", "mm"])
        .arg(corpus("open_box.obj"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["report"]["boundary_edges"], 4);
    assert_eq!(v["report"]["watertight"], false);
    assert_eq!(v["units"], "mm");
    assert_eq!(v["sha256"].as_str().unwrap().len(), 64);
}

#[test]
fn auto_units_say_what_they_assumed() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("small.off");
    // A 0.1-unit tetrahedron: read as metres, reported on stderr, 100 mm inside.
    std::fs::write(
        &p,
        "OFF\n4 4 0\n0 0 0\n0.1 0 0\n0 0.1 0\n0 0 0.1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
    )
    .unwrap();
    let out = tactile().args(["info", "--json"]).arg(&p).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("assuming metres"), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["units_guessed"], true);
    let size = v["report"]["bounds"]["max"][0].as_f64().unwrap();
    assert!((size - 100.0).abs() < 1e-3, "{size}");
    // --quiet silences the note.
    let out = tactile()
        .args(["info", "--quiet"])
        .arg(&p)
        .output()
        .unwrap();
    assert!(out.stderr.is_empty());
}

#[test]
fn repair_fixes_a_flipped_face_and_writes_every_format() {
    let dir = tempfile::tempdir().unwrap();
    for ext in ["stl", "ply", "obj", "off"] {
        let out_path = dir.path().join(format!("fixed.{ext}"));
        let out = tactile()
            .args(["repair", "--units", "mm"])
            .arg(corpus("flipped_face_cube.obj"))
            .arg(&out_path)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let info = tactile()
            .args(["info", "--json", "--units", "mm"])
            .arg(&out_path)
            .output()
            .unwrap();
        let v: serde_json::Value = serde_json::from_slice(&info.stdout).unwrap();
        assert_eq!(v["report"]["watertight"], true, "{ext}");
        assert!((v["report"]["volume_mm3"].as_f64().unwrap() - 8000.0).abs() < 1e-3);
        // Nothing but the output is left in the folder (no temporary files).
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert!(
            names
                .iter()
                .all(|n| !n.to_string_lossy().contains("tactile-tmp")),
            "{names:?}"
        );
    }
}

#[test]
fn a_failed_repair_leaves_no_file() {
    let dir = tempfile::tempdir().unwrap();
    // A name the file system takes (240 bytes) but whose temporary name beside it is too long
    // (over 255), so writing fails after the repair (missing folders would be made; the tests
    // run as root, which no permission stops).
    let out_path = dir.path().join(format!("{}.stl", "x".repeat(240)));
    let out = tactile()
        .args(["repair", "--units", "mm"])
        .arg(corpus("cube.obj"))
        .arg(&out_path)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!out_path.exists());
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "nothing left"
    );
}

/// Regression: a unit given other than millimetres was taken without a word (only a guessed
/// unit was reported), so an inch model given `--units m` showed its wrong size only in the
/// outputs. Now the note gives the size in millimetres; millimetres given say nothing.
#[test]
fn a_unit_given_says_the_size_it_makes() {
    let run = |units: &str| {
        let out = tactile()
            .args(["info", "--units", units])
            .arg(corpus("cube.obj"))
            .output()
            .unwrap();
        assert!(out.status.success());
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let mm = |err: &str| -> f64 {
        err.split("size ")
            .nth(1)
            .and_then(|t| t.split(' ').next())
            .and_then(|n| n.parse().ok())
            .unwrap_or_else(|| panic!("no size in: {err}"))
    };
    let inches = run("in");
    assert!(inches.contains("read in inches (--units)"), "{inches}");
    let cm = run("cm");
    assert!(cm.contains("read in centimetres (--units)"), "{cm}");
    assert!((mm(&inches) / mm(&cm) - 2.54).abs() < 1e-3, "{inches} {cm}");
    assert_eq!(run("mm"), "");
}

/// Regression: `repair --weld-tolerance 1e30` merged every vertex into one and wrote an empty OBJ
/// with exit code 0 ("0 vertices, 0 faces, watertight: yes"); NaN and infinity were taken (and
/// welded nothing). Now the empty result is refused, a weld that collapses real faces is said,
/// and a tolerance that is not a distance is refused.
#[test]
fn a_weld_tolerance_that_collapses_the_mesh_is_refused_or_said() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.obj");
    let repair = |tolerance: &str| {
        tactile()
            .args(["repair", "--units", "mm", "--weld-tolerance", tolerance])
            .arg(corpus("cube.obj"))
            .arg(&out)
            .output()
            .unwrap()
    };
    for bad in ["nan", "inf", "1e30"] {
        let r = repair(bad);
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{bad}: {err}");
        assert!(err.contains("--weld-tolerance"), "{bad}: {err}");
        assert!(!out.exists(), "{bad}: nothing written");
    }
    assert!(String::from_utf8_lossy(&repair("1e30").stderr).contains("nothing would be left"));
    // The bundled screwdriver's median edge is about 2.5 mm: welding within 2 mm collapses most
    // of its faces, and says so.
    let screwdriver = corpus("../../examples/screwdriver.obj");
    let r = tactile()
        .args(["repair", "--units", "mm", "--weld-tolerance", "2"])
        .arg(&screwdriver)
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(r.status.success(), "{err}");
    assert!(
        err.contains("collapsed") && err.contains("give a smaller --weld-tolerance"),
        "{err}"
    );
    // The default collapses nothing and says nothing of it.
    let r = repair("0.001");
    assert!(r.status.success());
    assert!(!String::from_utf8_lossy(&r.stderr).contains("tolerance is for merging"));
}
