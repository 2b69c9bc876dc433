//! The bundled examples (`examples/`): each mesh there is still what `tactile shapes` writes for
//! its family and seed (the project's own meshes, never a copy of someone else's), and
//! `examples/run.sh`, which `make examples` runs and examples/README.md walks through, runs
//! with the shipped profiles and writes what the README says it writes.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// (file, family, seed) of every line of examples/meshes.tsv.
fn manifest() -> Vec<(String, String, String)> {
    let text = std::fs::read_to_string(repo().join("examples/meshes.tsv")).unwrap();
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            assert_eq!(
                f.len(),
                3,
                "examples/meshes.tsv: {l:?} is not FILE<tab>FAMILY<tab>SEED"
            );
            (f[0].to_string(), f[1].to_string(), f[2].to_string())
        })
        .collect()
}

/// How many files in `dir` have extension `ext`.
fn files_ending(dir: &Path, ext: &str) -> usize {
    std::fs::read_dir(dir)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == ext)
        })
        .count()
}

#[test]
fn every_example_mesh_is_what_tactile_shapes_writes_for_its_family_and_seed() {
    let dir = tempfile::tempdir().unwrap();
    let listed = manifest();
    assert!(listed.len() >= 3, "{listed:?}");
    for (file, family, seed) in &listed {
        let out = dir.path().join(file);
        let s = Command::new(env!("CARGO_BIN_EXE_tactile"))
            .args(["-q", "shapes", family, "--seed", seed, "-o"])
            .arg(&out)
            .status()
            .unwrap();
        assert!(s.success(), "tactile shapes {family} --seed {seed}");
        let bundled = std::fs::read(repo().join("examples").join(file)).unwrap();
        assert!(
            bundled == std::fs::read(&out).unwrap(),
            "examples/{file} is no longer what `tactile shapes {family} --seed {seed}` writes: \
             write it again with that command (and say why the shapes changed)"
        );
    }
    // Every mesh in the folder is listed (none is a stray copy of a fixture).
    for entry in std::fs::read_dir(repo().join("examples")).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        if [".obj", ".stl", ".ply", ".off"]
            .iter()
            .any(|e| name.ends_with(e))
        {
            assert!(
                listed.iter().any(|(f, _, _)| *f == name),
                "examples/{name} is not in examples/meshes.tsv"
            );
        }
    }
}

#[test]
fn the_examples_script_runs_with_the_shipped_profiles_and_writes_every_output() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("examples");
    let run = Command::new("bash")
        .arg(repo().join("examples/run.sh"))
        .arg(&out)
        .env("TACTILE", env!("CARGO_BIN_EXE_tactile"))
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "examples/run.sh failed:\n{}",
        String::from_utf8_lossy(&run.stderr)
    );
    for f in [
        "print/screwdriver.3mf",
        "print/report.html",
        "print/report.json",
        "papercraft/report.json",
        "papercraft/report.html",
        "alarm_clock.html",
        "screwdriver-grasp.png",
        "screwdriver-grasp.ply",
    ] {
        let p = out.join(f);
        assert!(
            p.metadata().is_ok_and(|m| m.len() > 0),
            "{f} missing or empty"
        );
    }
    // The print has one STL per material part, the papercraft at least one SVG page per stock
    // it reports.
    let stls = files_ending(&out.join("print"), "stl");
    let print: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("print/report.json")).unwrap()).unwrap();
    let parts = print["parts"].as_array().map(|a| a.len());
    assert_eq!(Some(stls), parts, "one STL per part");
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("papercraft/report.json")).unwrap())
            .unwrap();
    let pages = report["papercraft"]["pages"].as_u64().unwrap() as usize;
    let svgs = files_ending(&out.join("papercraft"), "svg");
    assert!(
        pages >= 1 && svgs == pages,
        "{svgs} SVG files for {pages} pages"
    );
}
