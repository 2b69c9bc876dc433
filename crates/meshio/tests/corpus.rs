//! The small-mesh corpus in tests/corpus, tagged by property (tags.json): each file's check report
//! must match its tags, geometric laws must hold across all of them, and every writer must round
//! trip every mesh.

mod common;

use mesh::check::{CheckOptions, check_mesh};
use mesh::normals::{surface_area, vertex_areas};
use mesh::repair::{RepairOptions, repair_mesh};
use mesh::volume::signed_volume;
use mesh::{Attributes, Mesh};
use meshio::Format;

fn corpus() -> Vec<(String, serde_json::Value, Mesh)> {
    let dir = common::repo().join("tests/corpus");
    let tags: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("tags.json")).unwrap()).unwrap();
    let mut out = Vec::new();
    for (name, t) in tags.as_object().unwrap() {
        if name.starts_with('_') {
            continue;
        }
        out.push((name.clone(), t.clone(), common::load(&dir.join(name)).mesh));
    }
    assert!(out.len() >= 8);
    out
}

#[test]
fn check_reports_match_tags() {
    for (name, t, m) in corpus() {
        let r = check_mesh(&m, &CheckOptions::default());
        let n = |k: &str| t[k].as_u64().unwrap() as usize;
        assert_eq!(r.vertices, n("vertices"), "{name} vertices");
        assert_eq!(r.faces, n("faces"), "{name} faces");
        assert_eq!(r.boundary_edges, n("boundary_edges"), "{name} boundary");
        assert_eq!(
            r.non_manifold_edges,
            n("non_manifold_edges"),
            "{name} non-manifold edges"
        );
        assert_eq!(
            r.non_manifold_vertices,
            n("non_manifold_vertices"),
            "{name} non-manifold vertices"
        );
        assert_eq!(
            r.consistently_oriented,
            t["consistent"].as_bool().unwrap(),
            "{name} winding"
        );
        assert_eq!(
            r.watertight,
            t["watertight"].as_bool().unwrap(),
            "{name} watertight"
        );
        assert_eq!(r.components.len(), n("components"), "{name} components");
        match t["volume_sign"].as_i64().unwrap() {
            1 => assert!(r.volume_mm3 > 0.0, "{name} volume {}", r.volume_mm3),
            -1 => assert!(r.volume_mm3 < 0.0, "{name} volume {}", r.volume_mm3),
            _ => {}
        }
        if let Some(parts) = t.get("parts") {
            let names: Vec<&str> = parts
                .as_array()
                .unwrap()
                .iter()
                .map(|p| p.as_str().unwrap())
                .collect();
            assert_eq!(m.parts.as_ref().unwrap().names, names, "{name} parts");
        }
    }
}

#[test]
fn vertex_areas_sum_to_the_surface_area() {
    for (name, _, m) in corpus() {
        let sum: f64 = vertex_areas(&m).iter().sum();
        assert!(
            (sum - surface_area(&m)).abs() <= 1e-9 * sum.max(1.0),
            "{name}"
        );
    }
}

#[test]
fn euler_characteristic_of_closed_manifold_spheres_is_two_per_component() {
    for (name, t, m) in corpus() {
        let r = check_mesh(&m, &CheckOptions::default());
        if r.watertight && r.non_manifold_vertices == 0 {
            let chi = r.vertices as i64 - r.edges as i64 + r.faces as i64;
            assert_eq!(chi, 2 * t["components"].as_i64().unwrap(), "{name}");
        }
    }
}

#[test]
fn flipping_negates_and_translating_keeps_the_volume() {
    for (name, _, m) in corpus() {
        let v = signed_volume(&m);
        let mut f = m.clone();
        f.flip();
        assert!(
            (signed_volume(&f) + v).abs() <= 1e-9 * v.abs().max(1.0),
            "{name}"
        );
        let mut t = m.clone();
        for p in &mut t.positions {
            *p += glam::Vec3::new(1000.0, -500.0, 250.0);
        }
        assert!(
            (signed_volume(&t) - v).abs() <= 1e-4 * v.abs().max(1.0),
            "{name}"
        );
    }
}

#[test]
fn repair_makes_consistent_winding_and_outward_closed_components() {
    for (name, _, m) in corpus() {
        let before = check_mesh(&m, &CheckOptions::default());
        let (r, _) = repair_mesh(&m, &RepairOptions::default());
        let after = check_mesh(&r, &CheckOptions::default());
        assert!(after.consistently_oriented, "{name}");
        assert_eq!(
            after.boundary_edges, before.boundary_edges,
            "{name}: repair must not open or close holes"
        );
        if after.watertight {
            assert!(after.volume_mm3 > 0.0, "{name}");
            if before.consistently_oriented {
                // Reorienting a consistent closed surface can only change the volume's sign.
                assert!(
                    (after.volume_mm3 - before.volume_mm3.abs()).abs() < 1e-6 * after.volume_mm3,
                    "{name}"
                );
            }
        }
    }
}

/// Every writer's output reads back as the same mesh (positions bit for bit, faces, parts).
#[test]
fn every_writer_round_trips_every_corpus_mesh() {
    for (name, _, m) in corpus() {
        for format in [Format::Stl, Format::Ply, Format::Obj, Format::Off] {
            let mut bytes = Vec::new();
            meshio::write(&mut bytes, format, &m, &Attributes::default()).unwrap();
            let back = meshio::read_canonical(&bytes, None).unwrap().mesh;
            if format == Format::Stl {
                // STL stores corners, not vertices: the welded numbering follows first use, so
                // compare the corners of each face.
                assert_eq!(back.faces.len(), m.faces.len());
                for (f, g) in m.faces.iter().zip(&back.faces) {
                    for k in 0..3 {
                        assert_eq!(
                            m.positions[f[k] as usize], back.positions[g[k] as usize],
                            "{name} via STL"
                        );
                    }
                }
            } else {
                assert_eq!(back.positions, m.positions, "{name} via {format:?}");
                assert_eq!(back.faces, m.faces, "{name} via {format:?}");
            }
            if format == Format::Obj {
                // Part labels are per vertex: compare each vertex's part name.
                let names = |m: &Mesh| -> Option<Vec<String>> {
                    m.parts.as_ref().map(|p| {
                        p.vertex_part
                            .iter()
                            .map(|&i| p.names[i as usize].clone())
                            .collect()
                    })
                };
                assert_eq!(names(&back), names(&m), "{name} parts via OBJ");
            }
            // Binary writers are bit-exact on a second pass.
            if matches!(format, Format::Stl | Format::Ply) {
                let mut again = Vec::new();
                meshio::write(&mut again, format, &back, &Attributes::default()).unwrap();
                assert_eq!(again, bytes, "{name} via {format:?}");
            }
        }
    }
}
