//! `tactile print` end to end: the files it writes, the real readers (PrusaSlicer --info and
//! --export-gcode with a k-tool printer, lib3mf in strict mode, admesh) when installed, and bad
//! input refused with exit code 2 and nothing written. Saliency is a function of position
//! written to a CSV by the test (height along the longest axis).

use glam::Vec3;
use mesh::Mesh;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn tactile(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tactile"))
        .args(args)
        .output()
        .expect("runs tactile")
}

fn profile(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../profiles/materials")
        .join(name)
        .display()
        .to_string()
}

/// Writes `mesh` as OBJ and a saliency CSV for it (in the canonical numbering tactile reads).
fn fixture(dir: &Path, name: &str, mesh: &Mesh) -> (String, String) {
    let obj = dir.join(format!("{name}.obj"));
    let mut bytes = Vec::new();
    meshio::obj::write_obj(&mut bytes, mesh).unwrap();
    std::fs::write(&obj, &bytes).unwrap();
    let canonical = meshio::read_canonical(&bytes, Some("obj")).unwrap().mesh;
    let saliency = testmeshes::height_along_longest_axis(&canonical);
    let csv = dir.join(format!("{name}-saliency.csv"));
    let mut f = std::fs::File::create(&csv).unwrap();
    writeln!(f, "x,y,z,saliency").unwrap();
    for (p, s) in canonical.positions.iter().zip(&saliency) {
        writeln!(f, "{},{},{},{s}", p.x, p.y, p.z).unwrap();
    }
    (obj.display().to_string(), csv.display().to_string())
}

/// A 50 mm tall capsule: small enough to slice in a second or two.
fn capsule() -> Mesh {
    testmeshes::capsule(Vec3::ZERO, 10.0, 30.0, 12, 48)
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|r| {
            r.map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

fn have(tool: &str) -> bool {
    let ok = Command::new(tool).arg("--help").output().is_ok();
    if !ok {
        eprintln!("note: `{tool}` is not installed; skipping its check");
    }
    ok
}

/// A PrusaSlicer printer profile with `k` tools, a wipe tower and a marker comment per tool
/// change (settings from ../shared/docs/3mf-for-slicers.md).
fn printer_ini(k: usize) -> String {
    let rep = |v: &str| vec![v; k].join(",");
    format!(
        "nozzle_diameter = {}\nfilament_diameter = {}\ntemperature = {}\nfirst_layer_temperature = {}\n\
         extruder_offset = {}\nretract_length = {}\nwipe_tower = 1\nwipe_tower_x = 20\nwipe_tower_y = 150\n\
         use_relative_e_distances = 1\nlayer_gcode = G92 E0\ntoolchange_gcode = ;TACTILE_TOOLCHANGE T[next_extruder]\n\
         bed_shape = 0x0,250x0,250x210,0x210\nlayer_height = 0.3\nfirst_layer_height = 0.3\nskirts = 0\n",
        rep("0.4"),
        rep("1.75"),
        rep("215"),
        rep("215"),
        rep("0x0"),
        rep("0.8")
    )
}

/// Millimetres of filament each tool extrudes on the object itself (not the wipe tower, skirt
/// or custom G-code), from relative-E G-code.
fn extrusion_per_tool(gcode: &str) -> BTreeMap<u32, f64> {
    let mut tool = 0u32;
    let mut kind = String::new();
    let mut out = BTreeMap::new();
    for line in gcode.lines() {
        let line = line.trim();
        if let Some(t) = line.strip_prefix(";TYPE:") {
            kind = t.to_string();
        } else if let Some(t) = line.strip_prefix('T')
            && let Ok(n) = t.parse::<u32>()
        {
            tool = n;
        } else if line.starts_with("G1 ")
            && !matches!(kind.as_str(), "Wipe tower" | "Skirt/Brim" | "Custom" | "")
        {
            let code = line.split(';').next().unwrap();
            if let Some(e) = code
                .split_whitespace()
                .find_map(|w| w.strip_prefix('E'))
                .and_then(|e| e.parse::<f64>().ok())
                && e > 0.0
            {
                *out.entry(tool).or_insert(0.0) += e;
            }
        }
    }
    out
}

fn lib3mf_manifold(path: &Path) -> Option<Vec<bool>> {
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
    print("MESH", int(o.IsManifoldAndOriented()))
"#;
    let out = Command::new("python3")
        .arg("-c")
        .arg(script)
        .arg(path)
        .output()
        .ok()?;
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    if text.contains("MISSING") {
        eprintln!("note: python3 has no lib3mf; skipping the lib3mf check");
        return None;
    }
    assert!(
        out.status.success(),
        "lib3mf: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        !text.contains("WARNING"),
        "lib3mf strict-mode warnings: {text}"
    );
    Some(
        text.lines()
            .filter_map(|l| l.strip_prefix("MESH "))
            .map(|l| l == "1")
            .collect(),
    )
}

fn run_print(dir: &Path, obj: &str, csv: &str, set: &str, k: usize, slicer: &str) -> PathBuf {
    let out = dir.join(format!("out-{k}-{slicer}"));
    let o = tactile(&[
        "print",
        obj,
        "--units",
        "mm",
        "--saliency",
        csv,
        "--materials",
        &profile(set),
        "--clusters",
        &k.to_string(),
        "--voxel",
        "0.6",
        "--slicer",
        slicer,
        "-o",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

#[test]
fn print_writes_a_3mf_stls_and_a_report_that_real_tools_accept() {
    let dir = tempfile::tempdir().unwrap();
    let (obj, csv) = fixture(dir.path(), "capsule", &capsule());
    let slicer = have("prusa-slicer");
    let python = have("python3");
    let admesh = have("admesh");
    for (k, set) in [(2, "tpu-pla.toml"), (4, "tpu-petg-pla.toml")] {
        for flavour in ["prusa", "bambu"] {
            let out = run_print(dir.path(), &obj, &csv, set, k, flavour);
            let files = files_in(&out);
            assert!(files.contains(&"capsule.3mf".to_string()), "{files:?}");
            assert!(files.contains(&"report.json".to_string()));
            assert!(files.contains(&"report.html".to_string()));
            let stls: Vec<&String> = files.iter().filter(|f| f.ends_with(".stl")).collect();
            assert_eq!(stls.len(), k, "{files:?}");
            assert_eq!(
                files.len(),
                k + 3,
                "nothing else (no staging folder) is left: {files:?}"
            );

            let report: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap())
                    .unwrap();
            let parts = report["parts"].as_array().unwrap();
            assert_eq!(parts.len(), k);
            let mut last_saliency = f64::INFINITY;
            for (i, p) in parts.iter().enumerate() {
                assert_eq!(p["extruder"].as_u64(), Some(i as u64 + 1));
                // Extruder 1 has the softest material and the most salient cluster.
                let s = p["mean_saliency"].as_f64().unwrap();
                assert!(s < last_saliency, "saliency decreases with hardness");
                last_saliency = s;
                let (v, m) = (
                    p["volume_mm3"].as_f64().unwrap(),
                    p["mass_g"].as_f64().unwrap(),
                );
                assert!(v > 0.0 && m > 0.0 && (m / (v / 1000.0) - 1.2).abs() < 0.1);
                assert!(p["surface_area_mm2"].as_f64().unwrap() > 0.0);
                assert!(files.contains(&p["stl"].as_str().unwrap().to_string()));
            }
            let material_names: Vec<&str> = parts
                .iter()
                .map(|p| p["material"].as_str().unwrap())
                .collect();
            assert_eq!(
                material_names[0],
                if k == 2 { "TPU 95A" } else { "TPU 85A" }
            );
            assert_eq!(material_names[k - 1], "PLA");

            let three_mf = out.join("capsule.3mf");
            if python && let Some(meshes) = lib3mf_manifold(&three_mf) {
                assert_eq!(meshes.len(), if flavour == "prusa" { 1 } else { k });
                assert!(meshes.iter().all(|&m| m), "{flavour}: {meshes:?}");
            }
            if admesh {
                for stl in &stls {
                    let o = Command::new("admesh").arg(out.join(stl)).output().unwrap();
                    let text = String::from_utf8_lossy(&o.stdout);
                    assert!(
                        text.contains("Total disconnected facets        :     0"),
                        "{text}"
                    );
                    assert!(text.contains("Backwards edges       :     0"), "{text}");
                }
            }
            if slicer && flavour == "prusa" {
                let info = Command::new("prusa-slicer")
                    .arg("--info")
                    .arg(&three_mf)
                    .output()
                    .unwrap();
                let text = String::from_utf8_lossy(&info.stdout);
                assert_eq!(
                    text.matches("number_of_parts").count(),
                    1,
                    "one object: {text}"
                );
                assert!(text.contains(&format!("number_of_parts =  {k}")), "{text}");
                assert!(text.contains("manifold = yes"), "{text}");

                let ini = dir.path().join(format!("printer-{k}.ini"));
                std::fs::write(&ini, printer_ini(k)).unwrap();
                let gcode = dir.path().join(format!("capsule-{k}.gcode"));
                let o = Command::new("prusa-slicer")
                    .args(["--export-gcode", "--load"])
                    .arg(&ini)
                    .arg("-o")
                    .arg(&gcode)
                    .arg(&three_mf)
                    .output()
                    .unwrap();
                assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
                let g = std::fs::read_to_string(&gcode).unwrap();
                let per_tool = extrusion_per_tool(&g);
                for t in 0..k as u32 {
                    let mm = per_tool.get(&t).copied().unwrap_or(0.0);
                    assert!(
                        mm > 10.0,
                        "T{t} extrudes only {mm} mm on the object: {per_tool:?}"
                    );
                }
                assert!(g.contains(";TACTILE_TOOLCHANGE"), "tool changes happen");
            }
        }
    }
}

#[test]
fn the_same_input_gives_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let (obj, csv) = fixture(dir.path(), "capsule", &capsule());
    let a = run_print(dir.path(), &obj, &csv, "tpu-pla.toml", 2, "prusa");
    let b_dir = dir.path().join("again");
    std::fs::create_dir(&b_dir).unwrap();
    let b = run_print(&b_dir, &obj, &csv, "tpu-pla.toml", 2, "prusa");
    for f in files_in(&a) {
        if f == "report.json" {
            continue; // names the input path, which differs
        }
        assert_eq!(
            std::fs::read(a.join(&f)).unwrap(),
            std::fs::read(b.join(&f)).unwrap(),
            "{f}"
        );
    }
}

/// Runs a print that must fail: exit code 2, a message containing every `expected` string, and
/// no output folder content.
fn refused(args: &[&str], out: &Path, expected: &[&str]) {
    let mut all = vec!["print"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["-o", out.to_str().unwrap()]);
    let o = tactile(&all);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    for e in expected {
        assert!(err.contains(e), "{args:?}: `{err}` should mention `{e}`");
    }
    assert!(
        files_in(out).is_empty(),
        "{args:?} left {:?}",
        files_in(out)
    );
}

#[test]
fn bad_input_is_refused_with_exit_code_2_and_nothing_written() {
    let dir = tempfile::tempdir().unwrap();
    let (obj, csv) = fixture(dir.path(), "capsule", &capsule());
    let two = profile("tpu-pla.toml");
    let out = dir.path().join("out");
    let base = |extra: &[&'static str]| -> Vec<String> {
        let mut v: Vec<String> = vec![
            obj.clone(),
            "--units".into(),
            "mm".into(),
            "--saliency".into(),
            csv.clone(),
            "--materials".into(),
            two.clone(),
        ];
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    let cases: Vec<(Vec<String>, Vec<&str>)> = vec![
        (base(&["--clusters", "0"]), vec!["0 clusters"]),
        (
            base(&["--clusters", "3"]),
            vec!["3 clusters", "only 2 materials", "--clusters 2"],
        ),
        (base(&["--voxel", "0"]), vec!["voxel size 0 mm", "positive"]),
        (
            base(&["--voxel", "0.01", "--max-voxels", "1000000"]),
            vec!["cap", "use a voxel size of"],
        ),
    ];
    for (args, expected) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        refused(&args, &out, &expected);
    }
    // A bad material profile names the file and the problem.
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "name = \"x\"\n[[materials]]\nname = \"a\"\nshore = \"9Z\"\ncolour = \"#000000\"\ndensity_g_cm3 = 1\n").unwrap();
    let bad = bad.display().to_string();
    refused(
        &[
            &obj,
            "--units",
            "mm",
            "--saliency",
            &csv,
            "--materials",
            &bad,
        ],
        &out,
        &["bad.toml", "Shore hardness"],
    );
    // Saliency for another mesh.
    let other = dir.path().join("other.csv");
    std::fs::write(&other, "saliency\n1\n2\n").unwrap();
    let other = other.display().to_string();
    refused(
        &[
            &obj,
            "--units",
            "mm",
            "--saliency",
            &other,
            "--materials",
            &two,
        ],
        &out,
        &["2 saliency values"],
    );
    // An open mesh: a capsule with its top cap removed.
    let mut open = capsule();
    let top = open.positions.iter().map(|p| p.z).fold(f32::MIN, f32::max);
    open.faces
        .retain(|f| f.iter().all(|&v| open.positions[v as usize].z < top - 6.0));
    let (open_obj, open_csv) = fixture(dir.path(), "open", &open);
    refused(
        &[
            &open_obj,
            "--units",
            "mm",
            "--saliency",
            &open_csv,
            "--materials",
            &two,
        ],
        &out,
        &["boundary edges", "tactile repair"],
    );
}
