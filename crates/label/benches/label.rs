//! The cost of saving a label: one append and fsync on the labels file, and the whole round trip
//! of a POST /api/label over loopback (parse, validate, append, fsync, answer). The file lives
//! under the target folder (a real disk, not tmpfs), so fsync is the real cost.

use label::client;
use serde_json::json;

fn main() {
    divan::main();
}

fn dir() -> tempfile::TempDir {
    let base = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    std::fs::create_dir_all(&base).unwrap();
    tempfile::tempdir_in(base).unwrap()
}

fn comparison(i: u32) -> rankings::Comparison {
    rankings::Comparison {
        mesh: "mesh.obj".into(),
        sha256: rankings::sha256_hex(b"mesh"),
        modality: "grasp".into(),
        a: i % 1000,
        b: 1000 + i % 1000,
        relation: rankings::Relation::More,
        worker: Some("bench".into()),
        source: Some("tool".into()),
    }
}

#[divan::bench(sample_count = 50)]
fn append_and_fsync(b: divan::Bencher) {
    let d = dir();
    let (mut store, _) = label::store::Store::open(&d.path().join("l.jsonl"), "grasp").unwrap();
    let mut i = 0;
    b.bench_local(|| {
        i += 1;
        store.append(&comparison(i)).unwrap().line
    });
}

#[divan::bench(sample_count = 50)]
fn post_label_round_trip(b: divan::Bencher) {
    let d = dir();
    let n = 2000;
    let positions: Vec<glam::Vec3> = (0..n)
        .map(|i| glam::Vec3::new(i as f32, (i % 7) as f32, (i % 13) as f32))
        .collect();
    let faces: Vec<[u32; 3]> = (0..n - 2).map(|i| [i, i + 1, i + 2]).collect();
    let session = label::Session {
        modality: "grasp".into(),
        meshes: vec![label::SessionMesh {
            name: "mesh.obj".into(),
            rankings_path: "mesh.obj".into(),
            sha256: rankings::sha256_hex(b"mesh"),
            mesh: mesh::Mesh::new(positions, faces, None).unwrap(),
            size_known: false,
            up: glam::Vec3::Y,
            front: glam::Vec3::Z,
        }],
        options: label::Options::default(),
    };
    let started = label::start(session, &d.path().join("l.jsonl")).unwrap();
    let addr = started.server.addr();
    let mut i = 0u32;
    b.bench_local(|| {
        i += 1;
        let body = json!({"mesh": 0, "a": i % 1000, "b": 1000 + i % 1000, "answer": "A"});
        client::request(addr, "POST", "/api/label", Some(&body))
            .unwrap()
            .status
    });
}
