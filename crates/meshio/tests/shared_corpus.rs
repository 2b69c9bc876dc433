//! The corpus tier: every real mesh in ../shared/meshes loads, and its counts and watertight
//! verdict after welding match the table in that folder's README. Skipped (with a note) when the
//! folder is absent.
//!
//! The table counts vertices after welding identical positions and leaving out vertices no face
//! uses (stanford_bunny.obj stores 1,113 such vertices), which is the canonical numbering, so the
//! counts must match exactly. Its face counts are the stored counts (degenerate faces included).
//! `ycb_power_drill.obj` is listed as "near (all shells closed)": it has 3 non-manifold edges, so
//! by the table's own definition (every edge with exactly two faces) it is not watertight.

mod common;

use mesh::check::{CheckOptions, check_mesh};
use mesh::repair::{RepairOptions, repair_mesh};

struct Row {
    file: String,
    vertices: usize,
    faces: usize,
    watertight: bool,
}

fn table(readme: &str) -> Vec<Row> {
    readme
        .lines()
        .filter(|l| l.starts_with('|'))
        .filter_map(|l| {
            let c: Vec<&str> = l.split('|').map(str::trim).collect();
            let file = c.get(1)?.to_string();
            if !file.contains('.') || file.starts_with('-') {
                return None;
            }
            let num = |s: &str| s.replace(',', "").parse::<usize>().ok();
            Some(Row {
                file,
                vertices: num(c[4])?,
                faces: num(c[5])?,
                watertight: c[6].starts_with("yes"),
            })
        })
        .collect()
}

#[test]
fn shared_meshes_match_their_table_and_repair_cleanly() {
    let Some(dir) = common::shared_meshes() else {
        eprintln!("note: ../shared/meshes not found; corpus tier skipped");
        return;
    };
    let rows = table(&std::fs::read_to_string(dir.join("README.md")).unwrap());
    assert!(rows.len() >= 17, "the table lists {} meshes", rows.len());
    for row in &rows {
        let mut c = common::load(&dir.join(&row.file));
        // As the CLI does: guess the unit from the size and work in millimetres.
        let unit = mesh::Units::guess(&mesh::bounding_box(&c.mesh.positions));
        c.mesh.scale(unit.to_mm());
        let r = check_mesh(&c.mesh, &CheckOptions::default());
        assert_eq!(r.vertices, row.vertices, "{} vertices", row.file);
        assert_eq!(r.faces, row.faces, "{} faces", row.file);
        assert_eq!(r.watertight, row.watertight, "{} watertight: {r}", row.file);
        if row.watertight {
            let (fixed, _) = repair_mesh(&c.mesh, &RepairOptions::default());
            let a = check_mesh(&fixed, &CheckOptions::default());
            assert_eq!(a.boundary_edges, 0, "{} after repair", row.file);
            assert_eq!(a.non_manifold_edges, 0, "{} after repair", row.file);
            assert!(
                a.volume_mm3 > 0.0,
                "{} volume after repair {}",
                row.file,
                a.volume_mm3
            );
            assert!(a.watertight, "{} after repair", row.file);
        }
    }
}
