//! Malformed inputs: each gives a clear error naming the file and what is wrong, exit code 2 from
//! the CLI, and never a panic. One named test per kind of damage.

use std::path::{Path, PathBuf};
use std::process::Command;

fn tactile() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tactile"))
}

/// Writes `bytes` to a file named `name` in a fresh temp dir and runs `tactile info` on it.
fn info_on(name: &str, bytes: &[u8]) -> (tempfile::TempDir, PathBuf, std::process::Output) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    std::fs::write(&path, bytes).unwrap();
    let out = tactile()
        .args(["info", "--units", "mm"])
        .arg(&path)
        .output()
        .unwrap();
    (dir, path, out)
}

/// Asserts exit code 2, no panic, and an error message naming the file and containing `needles`.
fn assert_bad_input(out: &std::process::Output, path: &Path, needles: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(2),
        "exit code for {}: {err}",
        path.display()
    );
    assert!(!err.contains("panicked"), "panic: {err}");
    let name = path.file_name().unwrap().to_string_lossy();
    assert!(
        err.contains(&*name),
        "the message must name the file: {err}"
    );
    for n in needles {
        assert!(err.contains(n), "expected `{n}` in: {err}");
    }
}

fn bad(name: &str, bytes: &[u8], needles: &[&str]) {
    let (_dir, path, out) = info_on(name, bytes);
    assert_bad_input(&out, &path, needles);
}

fn binary_stl(triangles: u32, records: usize) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend_from_slice(&triangles.to_le_bytes());
    for i in 0..records {
        let mut rec = [0u8; 50];
        for v in 0..3 {
            for c in 0..3 {
                let x = (i * 3 + v + c) as f32;
                rec[12 + 12 * v + 4 * c..16 + 12 * v + 4 * c].copy_from_slice(&x.to_le_bytes());
            }
        }
        b.extend_from_slice(&rec);
    }
    b
}

const CUBE_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n";

#[test]
fn truncated_binary_stl() {
    let mut b = binary_stl(10, 10);
    b.truncate(84 + 50 * 6 + 17);
    bad(
        "truncated.stl",
        &b,
        &["truncated", "10 triangles", "triangle 7"],
    );
}

#[test]
fn binary_stl_count_disagrees_with_size() {
    let b = binary_stl(3, 5);
    bad("count.stl", &b, &["3 triangles", "disagrees"]);
}

#[test]
fn binary_stl_header_claims_four_billion_faces_without_allocating_them() {
    // Under a 512 MB address-space limit a 200 GB allocation would abort (exit 134), not exit 2.
    let b = binary_stl(u32::MAX, 2);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("huge.stl");
    std::fs::write(&path, &b).unwrap();
    let out = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v 524288; exec '{}' info --units mm '{}'",
            env!("CARGO_BIN_EXE_tactile"),
            path.display()
        ))
        .output()
        .unwrap();
    assert_bad_input(&out, &path, &["4294967295 triangles"]);
}

#[test]
fn binary_stl_with_nan_coordinate() {
    let mut b = binary_stl(1, 1);
    b[84 + 12 + 4..84 + 12 + 8].copy_from_slice(&f32::NAN.to_le_bytes());
    bad("nan.stl", &b, &["not a finite number", "byte 100"]);
}

#[test]
fn ascii_stl_missing_endloop() {
    let s = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendfacet\nendsolid t\n";
    bad("noendloop.stl", s.as_bytes(), &["line 7", "endloop"]);
}

#[test]
fn ascii_stl_with_a_word_for_a_number() {
    let s = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 zero 0\n";
    bad(
        "word.stl",
        s.as_bytes(),
        &["line 4", "`zero` is not a number"],
    );
}

#[test]
fn obj_face_index_zero() {
    bad(
        "zero.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
        &["line 4", "index 0"],
    );
}

#[test]
fn obj_face_index_out_of_range() {
    bad(
        "range.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",
        &["line 4", "index 4 is out of range", "3 vertices"],
    );
}

#[test]
fn obj_negative_index_beyond_range() {
    bad(
        "negative.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n",
        &["line 4", "-4"],
    );
}

#[test]
fn obj_nan_coordinate() {
    bad(
        "nan.obj",
        b"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n",
        &["line 2", "not a finite number"],
    );
}

#[test]
fn obj_infinite_coordinate() {
    bad(
        "inf.obj",
        b"v 0 0 0\nv 1 1e39 0\nv 0 1 0\nf 1 2 3\n",
        &["line 2", "1e39", "too large"],
    );
}

#[test]
fn obj_non_utf8() {
    let mut b = b"v 0 0 0\nv 1 0 0\n# caf".to_vec();
    b.extend_from_slice(&[0xE9, 0xFF, b'\n']);
    b.extend_from_slice(b"v 0 1 0\nf 1 2 3\n");
    bad("latin1.obj", &b, &["line 3", "UTF-8"]);
}

#[test]
fn obj_with_only_vertices() {
    bad("points.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\n", &["no faces"]);
}

#[test]
fn obj_face_with_two_corners() {
    bad(
        "line.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n",
        &["line 4", "at least 3 corners"],
    );
}

#[test]
fn empty_file() {
    bad("empty.obj", b"", &["empty"]);
}

#[test]
fn random_bytes() {
    // Deterministic noise (a fixed linear congruential sequence), not a mesh of any format.
    let mut x: u32 = 12345;
    let b: Vec<u8> = (0..1000)
        .map(|_| {
            x = x.wrapping_mul(1664525).wrapping_add(1013904223);
            (x >> 24) as u8
        })
        .collect();
    bad("noise.bin", &b, &["not a mesh file"]);
}

#[test]
fn ply_with_a_wrong_vertex_count() {
    let s = "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    bad("count.ply", s.as_bytes(), &["PLY"]);
}

#[test]
fn binary_ply_claims_more_vertices_than_the_file_holds() {
    let mut b = b"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n".to_vec();
    b.extend_from_slice(&[0u8; 36]);
    bad("huge.ply", &b, &["4000000000", "room for 3"]);
}

#[test]
fn ply_unknown_format() {
    let s = "ply\nformat binary_middle_endian 1.0\nelement vertex 0\nend_header\n";
    bad(
        "format.ply",
        s.as_bytes(),
        &["line 2", "binary_middle_endian"],
    );
}

#[test]
fn ply_property_list_of_absurd_length() {
    let mut b = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n".to_vec();
    for v in [[0f32, 0., 0.], [1., 0., 0.], [0., 1., 0.]] {
        for c in v {
            b.extend_from_slice(&c.to_le_bytes());
        }
    }
    b.extend_from_slice(&3_000_000_000u32.to_le_bytes());
    b.extend_from_slice(&[0u8; 12]);
    bad("list.ply", &b, &["3000000000 items"]);
}

#[test]
fn ply_face_index_out_of_range() {
    let s = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
    bad("index.ply", s.as_bytes(), &["line 13", "vertex 7"]);
}

#[test]
fn ply_nan_coordinate() {
    let s = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n";
    bad("nan.ply", s.as_bytes(), &["not a finite number"]);
}

#[test]
fn off_with_missing_faces() {
    bad(
        "short.off",
        b"OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
        &["promises 2 faces", "after 1"],
    );
}

#[test]
fn off_index_out_of_range() {
    bad(
        "index.off",
        b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
        &["line 6", "out of range"],
    );
}

#[test]
fn a_file_that_is_a_directory() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("folder.obj");
    std::fs::create_dir(&path).unwrap();
    let out = tactile().args(["info"]).arg(&path).output().unwrap();
    assert_bad_input(&out, &path, &["folder"]);
}

#[test]
fn a_path_that_does_not_exist() {
    let path = PathBuf::from("/nonexistent/nowhere.stl");
    let out = tactile().args(["info"]).arg(&path).output().unwrap();
    assert_bad_input(&out, &path, &["no such file"]);
}

#[test]
fn repair_to_an_unknown_extension_is_bad_usage() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.obj");
    std::fs::write(&input, CUBE_OBJ).unwrap();
    let out_path = dir.path().join("out.xyz");
    let out = tactile()
        .arg("repair")
        .arg(&input)
        .arg(&out_path)
        .output()
        .unwrap();
    assert_bad_input(&out, &out_path, &[".xyz"]);
    assert!(!out_path.exists());
}

#[test]
fn an_unknown_unit_is_bad_usage() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.obj");
    std::fs::write(&input, CUBE_OBJ).unwrap();
    let out = tactile()
        .args(["info", "--units", "furlong"])
        .arg(&input)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("furlong"));
}

/// A closed tetrahedron `side` units across.
fn tetrahedron(side: &str) -> String {
    format!(
        "v 0 0 0\nv {side} 0 0\nv 0 {side} 0\nv 0 0 {side}\nf 1 3 2\nf 1 4 3\nf 1 2 4\nf 2 3 4\n"
    )
}

/// What broke: a tetrahedron 1e20 mm across was "a mesh with no extent (all vertices at one
/// point)" to `saliency` and "every face was degenerate" to `papercraft` (its squared lengths
/// leave single precision); a 1e-20 m one was "degenerate" too. Each is now refused by its size,
/// with the unit it was read in.
#[test]
fn meshes_outside_the_working_sizes_are_refused_by_size_not_called_degenerate() {
    let dir = tempfile::tempdir().unwrap();
    for (side, needles) in [
        ("1e20", ["1e20 mm across", "millimetres"]),
        ("1e-20", ["1e-17 mm across", "metres"]),
    ] {
        let path = dir.path().join(format!("tet-{side}.obj"));
        std::fs::write(&path, tetrahedron(side)).unwrap();
        for command in [
            vec!["saliency", "--model", "grasp", "-o"],
            vec!["papercraft", "--model", "grasp", "--height-mm", "100", "-o"],
        ] {
            let out_path = dir.path().join(if command[0] == "saliency" {
                format!("out-{side}.csv")
            } else {
                format!("out-{side}")
            });
            let out = tactile()
                .args(&command)
                .arg(&out_path)
                .arg(&path)
                .output()
                .unwrap();
            assert_bad_input(&out, &path, &needles);
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(
                !err.contains("one point") && !err.contains("degenerate"),
                "{err}"
            );
            assert!(
                !out_path.exists(),
                "{} wrote {}",
                command[0],
                out_path.display()
            );
        }
    }
}

#[test]
fn info_reports_on_a_mesh_outside_the_working_sizes_and_warns() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("huge.obj");
    std::fs::write(&path, tetrahedron("1e20")).unwrap();
    let out = tactile().arg("info").arg(&path).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(
        err.contains("warning: ") && err.contains("1e20 mm across"),
        "{err}"
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("faces"));
}

/// Regression: an output that could not be written (a folder named like the output file, a file
/// named like the output folder, a file where a folder of the path should be) was found only
/// when writing, after all the work (papercraft simplified and ran the model first), and exited
/// 1 with the system's words ("File exists (os error 17)"). Now it is refused first, exit 2,
/// naming the path and what is in the way.
#[test]
fn outputs_that_cannot_be_written_are_refused_before_the_work() {
    let dir = tempfile::tempdir().unwrap();
    let d = |name: &str| dir.path().join(name).to_string_lossy().into_owned();
    let mesh = d("mug.obj");
    let made = tactile()
        .args(["-q", "shapes", "mug", "--seed", "1", "-o", &mesh])
        .output()
        .unwrap();
    assert!(made.status.success());
    std::fs::write(d("afile"), b"x").unwrap();
    std::fs::create_dir(d("folder.png")).unwrap();
    // A command on the mug with the grasp model, in millimetres.
    let on_mesh = |command: &str| -> Vec<String> {
        [command, &mesh, "--model", "grasp", "--units", "mm"]
            .map(String::from)
            .to_vec()
    };
    let cases: Vec<(Vec<String>, String, &str)> = vec![
        (
            on_mesh("papercraft"),
            d("afile"),
            "a file of that name exists",
        ),
        (
            on_mesh("views"),
            d("afile/views"),
            "is a file, not a folder",
        ),
        (
            on_mesh("render"),
            d("folder.png"),
            "a folder of that name exists",
        ),
        (
            on_mesh("render"),
            d("afile/x.png"),
            "is a file, not a folder",
        ),
        (
            vec!["shapes".into(), "mug".into()],
            d("afile/m.obj"),
            "is a file, not a folder",
        ),
    ];
    for (args, out, needle) in cases {
        let r = tactile().args(&args).args(["-o", &out]).output().unwrap();
        let err = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?} -o {out}: {err}");
        assert!(
            err.contains(&out) && err.contains(needle),
            "{args:?}: {err}"
        );
        // Refused before the work: nothing was loaded, simplified or computed first.
        assert!(
            !err.contains("simplified") && !err.contains("saliency:") && !err.contains("up is"),
            "{args:?}: work done before the refusal: {err}"
        );
    }
    // A missing folder on the way is made, as for output folders.
    let deep = d("new/deeper/m.obj");
    let r = tactile()
        .args(["-q", "shapes", "mug", "-o", &deep])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(Path::new(&deep).is_file());
}
