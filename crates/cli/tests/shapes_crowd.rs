//! `tactile shapes` and `tactile crowd` end to end: files written, formats read back, exit codes.

use std::path::Path;
use std::process::Command;

fn tactile() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tactile"))
}

#[test]
fn shapes_lists_families_and_writes_deterministic_files() {
    let out = tactile().args(["shapes", "--list"]).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for f in ["mug", "controller", "alarm_clock", "rabbit"] {
        assert!(
            text.lines().any(|l| l.starts_with(f)),
            "{f} missing from\n{text}"
        );
    }
    assert_eq!(text.lines().count(), shapes::Family::ALL.len() + 1);

    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a/mug.obj");
    let b = dir.path().join("b.obj");
    for p in [&a, &b] {
        let s = tactile()
            .args(["shapes", "mug", "--seed", "3", "-q", "-o"])
            .arg(p)
            .status()
            .unwrap();
        assert!(s.success());
    }
    let bytes = std::fs::read(&a).unwrap();
    assert_eq!(bytes, std::fs::read(&b).unwrap());
    let c = meshio::read_canonical(&bytes, Some("obj")).unwrap();
    let names = &c.mesh.parts.as_ref().unwrap().names;
    assert!(names.iter().any(|n| n == "handle"), "{names:?}");

    // PLY carries the latent saliency for `--saliency` and the part of every vertex.
    let ply = dir.path().join("dog.ply");
    assert!(
        tactile()
            .args(["shapes", "dog", "-q", "-o"])
            .arg(&ply)
            .status()
            .unwrap()
            .success()
    );
    let c = meshio::read_canonical(&std::fs::read(&ply).unwrap(), Some("ply")).unwrap();
    let n = c.mesh.positions.len();
    for key in ["saliency", "latent_touch", "part"] {
        assert_eq!(c.attributes.scalars[key].len(), n, "{key}");
    }
}

#[test]
fn shapes_rejects_bad_input_with_exit_code_2() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("x.obj");
    let unknown = tactile()
        .args(["shapes", "frog", "-o"])
        .arg(&o)
        .output()
        .unwrap();
    assert_eq!(unknown.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&unknown.stderr).contains("unknown shape family `frog`"));
    let no_output = tactile().args(["shapes", "mug"]).output().unwrap();
    assert_eq!(no_output.status.code(), Some(2));
    let bad_ext = tactile()
        .args(["shapes", "mug", "-o"])
        .arg(dir.path().join("x.xyz"))
        .output()
        .unwrap();
    assert_eq!(bad_ext.status.code(), Some(2));
    assert!(!o.exists());
}

fn crowd(out: &Path, extra: &[&str]) -> std::process::Output {
    tactile()
        .args([
            "crowd",
            "-q",
            "--grasp",
            "0",
            "--press",
            "0",
            "--touch",
            "150",
            "--touch-meshes",
            "1",
            "--out",
        ])
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn crowd_writes_rankings_that_resolve_and_refuses_to_overwrite() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("data");
    let first = crowd(&out, &[]);
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let rankings_path = out.join("touch/rankings.jsonl");
    let text = std::fs::read(&rankings_path).unwrap();
    let (lines, _) = rankings::read(&text[..]).unwrap();
    assert_eq!(lines.len(), 150);
    let base = rankings_path.parent().unwrap();
    let resolved = rankings::resolve(&lines, |p| {
        let bytes = std::fs::read(base.join(p)).map_err(|e| e.to_string())?;
        let c = meshio::read_canonical(&bytes, Some("obj")).map_err(|e| e.to_string())?;
        Ok(rankings::MeshFacts {
            sha256: rankings::sha256_hex(&bytes),
            vertex_count: c.mesh.positions.len(),
        })
    })
    .unwrap();
    assert_eq!(resolved.meshes.len(), 3);
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["comparisons"], 150);
    assert!(summary["rejection_rate"].as_f64().is_some());
    assert!(out.join("touch/meshes/dog_00.latent.csv").exists());
    // No stale staging folder is left behind.
    assert!(
        std::fs::read_dir(&out).unwrap().all(|e| !e
            .unwrap()
            .file_name()
            .to_string_lossy()
            .starts_with('.'))
    );

    let again = crowd(&out, &[]);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    let forced = crowd(&out, &["--force"]);
    assert!(forced.status.success());
    assert_eq!(
        std::fs::read(&rankings_path).unwrap(),
        text,
        "same seed, same bytes"
    );

    let bad = crowd(&dir.path().join("other"), &["--hit-share", "2"]);
    assert_eq!(bad.status.code(), Some(2));
}
