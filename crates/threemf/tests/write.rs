//! The 3MF writer: golden files for both flavours, a round trip through the zip, byte-for-byte
//! determinism, and the real readers (lib3mf in strict mode, PrusaSlicer) when installed.

use glam::Vec3;
use mesh::Mesh;
use std::io::{Cursor, Read};
use std::path::{Path, PathBuf};
use std::process::Command;
use threemf::*;

/// An axis-aligned box as a closed, outward mesh.
fn cuboid(min: Vec3, max: Vec3) -> Mesh {
    let p = |i: usize| {
        Vec3::new(
            if i & 1 == 0 { min.x } else { max.x },
            if i & 2 == 0 { min.y } else { max.y },
            if i & 4 == 0 { min.z } else { max.z },
        )
    };
    let positions = (0..8).map(p).collect();
    let faces = vec![
        [0, 2, 1],
        [1, 2, 3],
        [4, 5, 6],
        [5, 7, 6],
        [0, 1, 4],
        [1, 5, 4],
        [2, 6, 3],
        [3, 6, 7],
        [0, 4, 2],
        [2, 4, 6],
        [1, 3, 5],
        [3, 7, 5],
    ];
    Mesh::new(positions, faces, None).unwrap()
}

/// A 20 mm cube cut into `k` slabs along x.
fn slabs(k: usize) -> Vec<Mesh> {
    (0..k)
        .map(|i| {
            let w = 20.0 / k as f32;
            cuboid(
                Vec3::new(i as f32 * w, 0.0, 0.0),
                Vec3::new((i + 1) as f32 * w, 20.0, 20.0),
            )
        })
        .collect()
}

const COLOURS: [[u8; 3]; 4] = [
    [30, 136, 229],
    [67, 160, 71],
    [251, 140, 0],
    [236, 239, 241],
];

fn model<'a>(meshes: &'a [Mesh], flavour: Flavour) -> Model<'a> {
    let parts: Vec<Part> = meshes
        .iter()
        .enumerate()
        .map(|(i, m)| Part {
            name: format!("part {} & \"co\"", i + 1),
            mesh: m,
            material: i,
            extruder: i as u32 + 1,
        })
        .collect();
    let refs: Vec<&Mesh> = meshes.iter().collect();
    Model {
        name: "slabs <test>".into(),
        materials: (0..meshes.len())
            .map(|i| Material {
                name: format!("M{i}"),
                color: COLOURS[i],
            })
            .collect(),
        parts,
        translation: on_bed(&refs, flavour),
    }
}

fn package(meshes: &[Mesh], flavour: Flavour) -> Vec<u8> {
    write_3mf(Cursor::new(Vec::new()), &model(meshes, flavour), flavour)
        .unwrap()
        .into_inner()
}

fn entries(bytes: &[u8]) -> Vec<(String, String)> {
    let mut z = zip::ZipArchive::new(Cursor::new(bytes)).unwrap();
    (0..z.len())
        .map(|i| {
            let mut f = z.by_index(i).unwrap();
            assert_eq!(f.compression(), zip::CompressionMethod::Deflated);
            let mut s = String::new();
            f.read_to_string(&mut s).unwrap();
            (f.name().unwrap().to_string(), s)
        })
        .collect()
}

fn golden(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name)
}

#[test]
fn both_flavours_match_their_golden_files() {
    let meshes = slabs(2);
    for flavour in [Flavour::Prusa, Flavour::Bambu] {
        for (name, text) in entries(&package(&meshes, flavour)) {
            let file = golden(&format!("{}/{}", flavour.name(), name));
            if std::env::var_os("TACTILE_BLESS").is_some() {
                std::fs::create_dir_all(file.parent().unwrap()).unwrap();
                std::fs::write(&file, &text).unwrap();
            }
            let expected = std::fs::read_to_string(&file)
                .unwrap_or_else(|_| panic!("missing golden file {}", file.display()));
            assert_eq!(
                text,
                expected,
                "{} differs (TACTILE_BLESS=1 rewrites)",
                file.display()
            );
        }
    }
}

#[test]
fn the_package_lists_every_vertex_and_triangle_and_is_deterministic() {
    let meshes = slabs(4);
    for flavour in [Flavour::Prusa, Flavour::Bambu] {
        let a = package(&meshes, flavour);
        assert_eq!(a, package(&meshes, flavour), "same model, same bytes");
        let e = entries(&a);
        let names: Vec<&str> = e.iter().map(|x| x.0.as_str()).collect();
        assert_eq!(
            &names[..3],
            ["[Content_Types].xml", "_rels/.rels", "3D/3dmodel.model"]
        );
        let model = &e[2].1;
        assert_eq!(model.matches("<vertex ").count(), 4 * 8);
        assert_eq!(model.matches("<triangle ").count(), 4 * 12);
        assert_eq!(model.matches("<base ").count(), 4);
        let objects = model.matches("<object ").count();
        assert_eq!(objects, if flavour == Flavour::Prusa { 1 } else { 5 });
        let config = &e[3].1;
        assert_eq!(config.matches("key=\"extruder\" value=\"4\"").count(), 1);
    }
}

fn tool(name: &str) -> bool {
    let ok = Command::new(name)
        .arg("--help")
        .output()
        .is_ok_and(|o| o.status.success() || !o.stdout.is_empty());
    if !ok {
        eprintln!("note: `{name}` is not installed; skipping its check");
    }
    ok
}

/// Runs lib3mf (PyPI) in strict mode on a file and returns, per mesh object, whether it is
/// manifold and oriented; `None` when python3 or lib3mf is missing.
pub fn lib3mf_meshes(path: &Path) -> Option<Vec<bool>> {
    let script = r#"
import sys
try:
    import lib3mf
except ImportError:
    print("MISSING"); sys.exit(0)
w = lib3mf.get_wrapper()
m = w.CreateModel()
r = m.QueryReader("3mf")
r.SetStrictModeActive(True)
r.ReadFromFile(sys.argv[1])
for i in range(r.GetWarningCount()):
    print("WARNING", r.GetWarning(i))
it = m.GetMeshObjects()
while it.MoveNext():
    o = it.GetCurrentMeshObject()
    print("MESH", o.GetTriangleCount(), int(o.IsManifoldAndOriented()))
"#;
    let out = Command::new("python3")
        .arg("-c")
        .arg(script)
        .arg(path)
        .output()
        .ok()?;
    let text = String::from_utf8_lossy(&out.stdout);
    if text.contains("MISSING") {
        eprintln!("note: python3 has no lib3mf; skipping the lib3mf check");
        return None;
    }
    assert!(
        out.status.success(),
        "lib3mf failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!text.contains("WARNING"), "lib3mf warnings: {text}");
    Some(
        text.lines()
            .filter_map(|l| l.strip_prefix("MESH "))
            .map(|l| l.ends_with(" 1"))
            .collect(),
    )
}

#[test]
fn lib3mf_reads_both_flavours_strictly_with_manifold_meshes() {
    if !tool("python3") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let meshes = slabs(3);
    for flavour in [Flavour::Prusa, Flavour::Bambu] {
        let path = dir.path().join(format!("{}.3mf", flavour.name()));
        std::fs::write(&path, package(&meshes, flavour)).unwrap();
        let Some(manifold) = lib3mf_meshes(&path) else {
            return;
        };
        let expected = if flavour == Flavour::Prusa { 1 } else { 3 };
        assert_eq!(manifold.len(), expected, "{flavour:?}");
        assert!(manifold.iter().all(|&m| m), "{flavour:?}: {manifold:?}");
    }
}

/// `--info` prints one block per object; its `number_of_parts` counts closed shells, which here
/// is one per slab.
#[test]
fn prusaslicer_sees_one_object_with_k_parts() {
    if !tool("prusa-slicer") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("slabs.3mf");
    std::fs::write(&path, package(&slabs(3), Flavour::Prusa)).unwrap();
    let out = Command::new("prusa-slicer")
        .arg("--info")
        .arg(&path)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert_eq!(
        text.matches("number_of_parts").count(),
        1,
        "one object: {text}"
    );
    assert!(
        text.contains("number_of_parts =  3") || text.contains("number_of_parts = 3"),
        "{text}"
    );
}
