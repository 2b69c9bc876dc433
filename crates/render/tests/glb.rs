//! The glTF export reads back with the `gltf` crate with the expected vertex colours and
//! materials, and Blender imports it (skipped with a note when Blender is missing).

mod common;

use render::*;
use std::process::Command;

fn export(k: usize, style: Style) -> (mesh::Mesh, Vec<f32>, Styled, Clusters, Vec<u8>) {
    let mug = common::mug();
    let values = common::mug_saliency(&mug);
    let options = StyleOptions {
        clusters: k,
        ..StyleOptions::default()
    };
    let st = style_surface(&mug, &values, None, style, &options).unwrap();
    let clusters = saliency_clusters(&mug, &values, k, options.islands.as_ref()).unwrap();
    let scene = glb_scene(&mug, &st, &values, &clusters, &GlbOptions::default());
    let mut bytes = Vec::new();
    glb::write_glb(&mut bytes, &scene).unwrap();
    (mug, values, st, clusters, bytes)
}

#[test]
fn glb_reads_back_with_colours_materials_and_geometry() {
    let k = 3;
    let (mug, values, st, clusters, bytes) = export(k, Style::Heat);
    let g = gltf::Gltf::from_slice(&bytes).expect("a valid glb");
    let blob = g.blob.as_deref().expect("a BIN chunk");
    let doc = &g.document;

    // One material per cluster, roughness falling as saliency rises.
    let mats: Vec<_> = doc.materials().collect();
    assert_eq!(mats.len(), k);
    let rough: Vec<f32> = mats
        .iter()
        .map(|m| m.pbr_metallic_roughness().roughness_factor())
        .collect();
    for w in rough.windows(2) {
        assert!(w[1] < w[0], "roughness must fall with saliency: {rough:?}");
    }
    for m in &mats {
        assert_eq!(m.pbr_metallic_roughness().metallic_factor(), 0.0);
        assert_eq!(m.pbr_metallic_roughness().base_color_factor(), [1.0; 4]);
    }

    let expected_colors: Vec<[u8; 3]> = st.surface.vertex_srgb(&mug.positions);
    let mesh = doc.meshes().next().unwrap();
    let mut faces_seen = 0;
    for prim in mesh.primitives() {
        let reader = prim.reader(|_| Some(blob));
        let pos: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
        assert_eq!(pos.len(), mug.positions.len());
        for (p, q) in pos.iter().zip(&mug.positions) {
            // Millimetres in, metres out.
            assert!((glam::Vec3::from(*p) * 1000.0 - *q).length() < 1e-3);
        }
        let colors: Vec<[f32; 4]> = reader.read_colors(0).unwrap().into_rgba_f32().collect();
        for (c, e) in colors.iter().zip(&expected_colors) {
            for ch in 0..3 {
                let want = render::color::srgb_to_linear(e[ch]);
                assert!((c[ch] - want).abs() < 1e-4, "{c:?} vs {e:?}");
            }
            assert_eq!(c[3], 1.0);
        }
        let normals: Vec<[f32; 3]> = reader.read_normals().unwrap().collect();
        assert!(
            normals
                .iter()
                .all(|n| (glam::Vec3::from(*n).length() - 1.0).abs() < 1e-4)
        );
        let material = prim.material().index().unwrap();
        let idx: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
        for t in idx.chunks(3) {
            let f = mug
                .faces
                .iter()
                .position(|f| f[..] == t[..])
                .expect("every triangle is a mesh face");
            assert_eq!(clusters.face_labels[f] as usize, material);
        }
        faces_seen += idx.len() / 3;
        // The saliency travels as a custom attribute.
        assert!(
            prim.attributes()
                .any(|(s, _)| matches!(s, gltf::Semantic::Extras(ref n) if n == "SALIENCY"))
        );
    }
    assert_eq!(faces_seen, mug.faces.len());
    let _ = values;
}

#[test]
fn clusters_style_colours_follow_the_clusters() {
    let (_, _, st, clusters, bytes) = export(4, Style::Clusters);
    let g = gltf::Gltf::from_slice(&bytes).unwrap();
    let blob = g.blob.as_deref().unwrap();
    let prim = g
        .document
        .meshes()
        .next()
        .unwrap()
        .primitives()
        .next()
        .unwrap();
    let colors: Vec<[u8; 4]> = prim
        .reader(|_| Some(blob))
        .read_colors(0)
        .unwrap()
        .into_rgba_u8()
        .collect();
    // Vertices of one cluster share one colour; different clusters differ.
    let mut by_cluster: Vec<Option<[u8; 4]>> = vec![None; 4];
    for (v, &l) in clusters.labels.iter().enumerate() {
        let c = colors[v];
        match by_cluster[l as usize] {
            None => by_cluster[l as usize] = Some(c),
            Some(prev) => assert_eq!(prev, c, "vertex {v}"),
        }
    }
    let distinct: std::collections::BTreeSet<_> = by_cluster.iter().flatten().collect();
    assert_eq!(distinct.len(), 4);
    assert_eq!(st.style, Style::Clusters);
}

#[test]
fn khronos_validator_finds_no_issues() {
    let tools = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tools/js");
    if Command::new("node").arg("--version").output().is_err()
        || !tools.join("node_modules/gltf-validator").exists()
    {
        eprintln!(
            "skipped: node or gltf-validator missing in {} (run make test-deps)",
            tools.display()
        );
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for (k, style) in [(3, Style::Heat), (4, Style::Grip)] {
        let (_, _, _, _, bytes) = export(k, style);
        let file = dir.path().join(format!("{}.glb", style.name()));
        std::fs::write(&file, &bytes).unwrap();
        let out = Command::new("node")
            .arg(tools.join("validate_gltf.mjs"))
            .arg(&file)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(r["errors"], 0, "{r}");
        assert_eq!(r["warnings"], 0, "{r}");
        assert_eq!(r["infos"], 0, "{r}");
    }
}

fn blender() -> Option<std::path::PathBuf> {
    let out = Command::new("blender").arg("--version").output().ok()?;
    out.status.success().then(|| "blender".into())
}

#[test]
fn blender_imports_the_glb() {
    let Some(blender) = blender() else {
        eprintln!("skipped: blender not found (make test-deps installs it as root)");
        return;
    };
    let k = 3;
    let (mug, _, _, _, bytes) = export(k, Style::Wear);
    let dir = tempfile::tempdir().unwrap();
    let glb = dir.path().join("mug.glb");
    std::fs::write(&glb, &bytes).unwrap();
    let result = dir.path().join("result.json");
    let script = dir.path().join("import.py");
    std::fs::write(
        &script,
        r#"
import bpy, sys, json
glb, out = sys.argv[sys.argv.index("--") + 1:]
try:
    import numpy
except ImportError:
    json.dump({"skip": "Blender's glTF importer needs numpy (Debian: python3-numpy; make test-deps installs it)"}, open(out, "w"))
    sys.exit(0)
# Debian's Blender 3.4 importer still uses `numpy.bool`, removed in numpy 1.24 (Debian 12 ships
# 1.24): restore the alias it expects.
if not hasattr(numpy, "bool"):
    numpy.bool = bool
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=glb)
meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
m = meshes[0].data
attrs = [a.name for a in getattr(m, "color_attributes", [])] or [a.name for a in m.vertex_colors]
json.dump({
    "objects": len(meshes),
    "faces": len(m.polygons),
    "materials": sorted(s.name for s in m.materials),
    "roughness": {s.name: s.node_tree.nodes["Principled BSDF"].inputs["Roughness"].default_value for s in m.materials},
    "color_attributes": attrs,
}, open(out, "w"))
"#,
    )
    .unwrap();
    let out = Command::new(blender)
        .args(["-b", "--factory-startup", "--python"])
        .arg(&script)
        .arg("--")
        .arg(&glb)
        .arg(&result)
        .output()
        .unwrap();
    let text = std::fs::read_to_string(&result).unwrap_or_else(|_| {
        panic!(
            "blender wrote no result:\n{}\n{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    });
    let r: serde_json::Value = serde_json::from_str(&text).unwrap();
    if let Some(why) = r["skip"].as_str() {
        eprintln!("skipped: {why}");
        return;
    }
    assert_eq!(r["objects"], 1, "{r}");
    assert_eq!(
        r["faces"].as_u64().unwrap() as usize,
        mug.faces.len(),
        "{r}"
    );
    let mats = r["materials"].as_array().unwrap();
    assert_eq!(mats.len(), k, "{r}");
    assert!(
        !r["color_attributes"].as_array().unwrap().is_empty(),
        "no vertex colours: {r}"
    );
    let rough = |name: &str| r["roughness"][name].as_f64().unwrap();
    assert!(rough("cluster 3") < rough("cluster 1"), "{r}");
}
