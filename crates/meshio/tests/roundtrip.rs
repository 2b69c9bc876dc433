//! Round trips of attributes and encodings, and golden files for every writer.

mod common;

use glam::Vec3;
use mesh::{Attributes, Mesh, PartLabels};
use meshio::Format;
use meshio::ply::{Encoding, write_ply};
use rand::{RngExt, SeedableRng};

fn random_mesh(seed: u64) -> (Mesh, Attributes) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let n = 50;
    let positions: Vec<Vec3> = (0..n)
        .map(|_| {
            Vec3::new(
                rng.random::<f32>() * 1e3 - 500.0,
                rng.random::<f32>() * 1e-3,
                rng.random::<f32>() * 7.0,
            )
        })
        .collect();
    let faces: Vec<[u32; 3]> = (0..80)
        .map(|_| {
            loop {
                let f = [
                    rng.random_range(0..n as u32),
                    rng.random_range(0..n as u32),
                    rng.random_range(0..n as u32),
                ];
                if f[0] != f[1] && f[1] != f[2] && f[0] != f[2] {
                    break f;
                }
            }
        })
        .collect();
    let mut a = Attributes::default();
    a.scalars.insert(
        "saliency".into(),
        (0..n).map(|_| rng.random::<f32>()).collect(),
    );
    a.scalars.insert(
        "confidence".into(),
        (0..n).map(|_| -rng.random::<f32>() * 1e-20).collect(),
    );
    a.colors = Some(
        (0..n)
            .map(|_| [rng.random(), rng.random(), rng.random()])
            .collect(),
    );
    let m = Mesh {
        positions,
        faces,
        parts: None,
    };
    // Keep only vertices some face uses, in first-use order, so the canonical numbering is identity.
    let mut m2 = m.clone();
    let keep = m2.remove_unreferenced();
    (m2, a.remap(&keep))
}

#[test]
fn ply_keeps_scalars_and_colours_bit_for_bit_in_both_encodings() {
    for seed in 0..5 {
        let (m, a) = random_mesh(seed);
        for enc in [Encoding::BinaryLittleEndian, Encoding::Ascii] {
            let mut bytes = Vec::new();
            write_ply(&mut bytes, &m, &a, enc).unwrap();
            let back = meshio::read_bytes(&bytes, None).unwrap();
            assert_eq!(back.mesh.positions, m.positions, "{enc:?}");
            assert_eq!(back.mesh.faces, m.faces);
            assert_eq!(back.attributes, a, "{enc:?}");
        }
    }
}

/// Builds the same PLY big-endian by hand: the reader must give what the LE writer wrote.
#[test]
fn big_endian_ply_reads_like_little_endian() {
    let (m, a) = random_mesh(9);
    let mut le = Vec::new();
    write_ply(&mut le, &m, &a, Encoding::BinaryLittleEndian).unwrap();
    let header_end = le.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    let header = String::from_utf8(le[..header_end].to_vec())
        .unwrap()
        .replace("binary_little_endian", "binary_big_endian");
    let mut be = header.into_bytes();
    let n = m.positions.len();
    let scalars: Vec<&Vec<f32>> = a.scalars.values().collect();
    for i in 0..n {
        for c in m.positions[i].to_array() {
            be.extend_from_slice(&c.to_be_bytes());
        }
        for s in &scalars {
            be.extend_from_slice(&s[i].to_be_bytes());
        }
        be.extend_from_slice(&a.colors.as_ref().unwrap()[i]);
    }
    for f in &m.faces {
        be.push(3);
        for &v in f {
            be.extend_from_slice(&(v as i32).to_be_bytes());
        }
    }
    let back = meshio::read_bytes(&be, None).unwrap();
    assert_eq!(back.mesh.positions, m.positions);
    assert_eq!(back.mesh.faces, m.faces);
    assert_eq!(back.attributes, a);
}

#[test]
fn obj_keeps_groups_and_exact_coordinates() {
    let (mut m, _) = random_mesh(3);
    let n = m.positions.len();
    m.parts = Some(PartLabels {
        names: vec!["handle".into(), "body".into()],
        vertex_part: (0..n as u32).map(|v| v % 2).collect(),
    });
    let mut bytes = Vec::new();
    meshio::obj::write_obj(&mut bytes, &m).unwrap();
    let back = meshio::read_canonical(&bytes, Some("obj")).unwrap();
    assert_eq!(back.mesh.positions, m.positions);
    assert_eq!(back.mesh.faces, m.faces);
    let parts = back.mesh.parts.unwrap();
    assert_eq!(parts.names.len(), 2);
}

#[test]
fn stl_soup_welds_back_to_the_indexed_mesh() {
    let (m, _) = random_mesh(5);
    let mut bytes = Vec::new();
    meshio::stl::write_stl(&mut bytes, &m).unwrap();
    assert_eq!(bytes.len(), 84 + 50 * m.faces.len());
    let soup = meshio::read_bytes(&bytes, None).unwrap().mesh;
    assert_eq!(soup.positions.len(), 3 * m.faces.len());
    let back = meshio::read_canonical(&bytes, None).unwrap().mesh;
    // The canonical numbering follows first use by faces; the random mesh was built that way
    // only up to first use order, so compare geometry per face.
    for (f, g) in m.faces.iter().zip(&back.faces) {
        for k in 0..3 {
            assert_eq!(m.positions[f[k] as usize], back.positions[g[k] as usize]);
        }
    }
}

/// Writers produce exactly the committed golden bytes (a format change must be deliberate: rerun
/// with UPDATE_GOLDEN=1 and review the diff).
#[test]
fn writers_match_golden_files() {
    let dir = common::repo().join("tests");
    let m = common::load(&dir.join("corpus/cube.obj")).mesh;
    let mut a = Attributes::default();
    a.scalars
        .insert("saliency".into(), (0..8).map(|i| i as f32 / 7.0).collect());
    a.colors = Some((0..8).map(|i| [i * 30, 255 - i * 30, 7]).collect());
    let cases: Vec<(&str, Vec<u8>)> = vec![
        ("cube.stl", {
            let mut b = Vec::new();
            meshio::write(&mut b, Format::Stl, &m, &a).unwrap();
            b
        }),
        ("cube.ply", {
            let mut b = Vec::new();
            meshio::write(&mut b, Format::Ply, &m, &a).unwrap();
            b
        }),
        ("cube_ascii.ply", {
            let mut b = Vec::new();
            write_ply(&mut b, &m, &a, Encoding::Ascii).unwrap();
            b
        }),
        ("cube.obj", {
            let mut b = Vec::new();
            meshio::write(&mut b, Format::Obj, &m, &a).unwrap();
            b
        }),
        ("cube.off", {
            let mut b = Vec::new();
            meshio::write(&mut b, Format::Off, &m, &a).unwrap();
            b
        }),
    ];
    for (name, bytes) in cases {
        let path = dir.join("golden").join(name);
        if std::env::var_os("UPDATE_GOLDEN").is_some() {
            std::fs::write(&path, &bytes).unwrap();
        }
        let golden = std::fs::read(&path)
            .unwrap_or_else(|_| panic!("missing golden {name}: run with UPDATE_GOLDEN=1"));
        assert_eq!(bytes, golden, "{name} differs from its golden file");
    }
}
