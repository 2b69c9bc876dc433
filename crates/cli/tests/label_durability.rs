//! `tactile label` durability (issue 9): a label acknowledged to the page is in the file even when
//! the server is killed with SIGKILL right after; so is an undo; a half-written last line from an
//! earlier crash is reported and skipped, never merged; bad files and arguments are exit code 2.

mod label_support;

use label::client;
use label_support::*;
use rankings::Relation;
use serde_json::json;
use std::process::Command;

fn setup() -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    ellipsoid(2).write_obj(&dir.path().join("shape.obj"));
    let labels = dir.path().join("labels.jsonl");
    (dir, labels)
}

const ARGS: &[&str] = &[
    "shape.obj",
    "--modality",
    "press",
    "--out",
    "labels.jsonl",
    "--quiet",
];

fn post_label(s: &Server, a: u32, b: u32, answer: &str) -> serde_json::Value {
    let r = client::request(
        s.addr,
        "POST",
        "/api/label",
        Some(&json!({"mesh": 0, "a": a, "b": b, "answer": answer})),
    )
    .unwrap();
    assert_eq!(r.status, 200, "{}", r.text());
    r.json().unwrap()
}

#[test]
fn an_acknowledged_label_survives_sigkill_and_the_next_session_resumes() {
    let (dir, labels) = setup();
    for round in 0..8u32 {
        let s = Server::start(ARGS, dir.path());
        let session = client::request(s.addr, "GET", "/api/session", None)
            .unwrap()
            .json()
            .unwrap();
        assert_eq!(session["total"], round, "resumed count");
        let ack = post_label(
            &s,
            round,
            round + 10,
            if round % 2 == 0 { "A" } else { "B" },
        );
        // Killed the moment the page would hear "saved".
        s.kill();
        assert_eq!(ack["line"], round + 1);
        let c = comparisons(&labels);
        assert_eq!(c.len(), round as usize + 1);
        let last = c.last().unwrap();
        let want = if round % 2 == 0 {
            (round, round + 10)
        } else {
            (round + 10, round)
        };
        assert_eq!(
            (last.a, last.b, last.relation),
            (want.0, want.1, Relation::More)
        );
    }
}

#[test]
fn an_acknowledged_undo_survives_sigkill() {
    let (dir, labels) = setup();
    let s = Server::start(ARGS, dir.path());
    post_label(&s, 1, 2, "A");
    post_label(&s, 3, 4, "S");
    let r = client::request(s.addr, "POST", "/api/undo", Some(&json!({}))).unwrap();
    assert_eq!(r.status, 200, "{}", r.text());
    assert_eq!(r.json().unwrap()["line"], 2);
    s.kill();
    let c = comparisons(&labels);
    assert_eq!(c.len(), 1);
    assert_eq!((c[0].a, c[0].b), (1, 2));
    // Undo reaches back into earlier sessions' labels of the same meshes, and stops when empty.
    let s = Server::start(ARGS, dir.path());
    let r = client::request(s.addr, "POST", "/api/undo", Some(&json!({}))).unwrap();
    assert_eq!(r.status, 200);
    let r = client::request(s.addr, "POST", "/api/undo", Some(&json!({}))).unwrap();
    assert_eq!(r.status, 409, "{}", r.text());
    s.kill();
    assert_eq!(comparisons(&labels), vec![]);
}

#[test]
fn a_half_written_last_line_is_reported_and_skipped_never_merged() {
    let (dir, labels) = setup();
    let s = Server::start(ARGS, dir.path());
    post_label(&s, 1, 2, "A");
    post_label(&s, 5, 6, "A");
    s.kill();
    // An earlier crash cut the second line halfway.
    let full = std::fs::read(&labels).unwrap();
    let first_end = full.iter().position(|&b| b == b'\n').unwrap() + 1;
    let cut = first_end + (full.len() - first_end) / 2;
    std::fs::write(&labels, &full[..cut]).unwrap();
    let fragment = String::from_utf8(full[first_end..cut].to_vec()).unwrap();

    let s = Server::start(
        &["shape.obj", "--modality", "press", "--out", "labels.jsonl"],
        dir.path(),
    );
    let session = client::request(s.addr, "GET", "/api/session", None)
        .unwrap()
        .json()
        .unwrap();
    assert_eq!(session["total"], 1, "the cut-off line is not a label");
    let notes = session["notes"].to_string();
    assert!(notes.contains("line 2 was cut off"), "{notes}");
    let ack = post_label(&s, 7, 8, "B");
    assert_eq!(ack["line"], 2);
    std::thread::sleep(std::time::Duration::from_millis(100));
    let stderr = s.stderr();
    s.kill();
    assert!(stderr.contains("line 2 was cut off"), "{stderr}");
    let c = comparisons(&labels);
    assert_eq!(
        c.iter().map(|c| (c.a, c.b)).collect::<Vec<_>>(),
        vec![(1, 2), (8, 7)],
        "the new label starts on a line of its own"
    );
    let kept = std::fs::read_to_string(dir.path().join("labels.jsonl.cut-off")).unwrap();
    assert!(kept.contains(&fragment), "{kept}");
}

fn run(args: &[&str], cwd: &std::path::Path) -> (i32, String) {
    let out = Command::new(TACTILE)
        .arg("label")
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn bad_files_and_arguments_are_exit_code_2() {
    let (dir, labels) = setup();
    let d = dir.path();
    let (code, err) = run(
        &["missing.obj", "--modality", "grasp", "--out", "l.jsonl"],
        d,
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("missing.obj"), "{err}");
    let (code, err) = run(&["shape.obj", "--modality", " ", "--out", "l.jsonl"], d);
    assert_eq!(code, 2, "{err}");
    // Regression: a blank question was shown as none, a blank worker written on every label.
    for (flag, value) in [("--question", " "), ("--worker", "")] {
        let (code, err) = run(
            &[
                "shape.obj",
                "--modality",
                "grasp",
                flag,
                value,
                "--out",
                "l.jsonl",
            ],
            d,
        );
        assert_eq!(code, 2, "{flag}: {err}");
        assert!(err.contains(&format!("{flag} is empty")), "{err}");
    }
    let (code, err) = run(
        &[
            "shape.obj",
            "--modality",
            "grasp",
            "--out",
            "nofolder/l.jsonl",
        ],
        d,
    );
    assert_eq!(code, 2, "{err}");
    // A broken line in the middle of the labels file names the file and the line.
    std::fs::write(&labels, "{\"mesh\": 1}\n\n").unwrap();
    let (code, err) = run(
        &["shape.obj", "--modality", "grasp", "--out", "labels.jsonl"],
        d,
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("labels.jsonl") && err.contains("line 1"),
        "{err}"
    );
    // Another modality's file.
    std::fs::remove_file(&labels).unwrap();
    let s = Server::start(ARGS, d);
    post_label(&s, 1, 2, "A");
    s.kill();
    let (code, err) = run(
        &["shape.obj", "--modality", "grasp", "--out", "labels.jsonl"],
        d,
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("press"), "{err}");
    // The mesh changed since it was labelled.
    ellipsoid(1).write_obj(&d.join("shape.obj"));
    let (code, err) = run(ARGS, d);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("changed"), "{err}");
}
