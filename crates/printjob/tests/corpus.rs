//! Issue 5 "what must hold", on a corpus of closed meshes (generated shapes plus the closed ones
//! in `../shared/meshes/`, found through `TACTILE_SHARED_MESHES`): every part passes `admesh`
//! with no errors; the parts' volumes sum to the voxelized solid's volume within 1% and to the
//! input mesh's volume within 5%; no two parts overlap (sampled points, under 0.5% of the
//! volume). Saliency is a simple function of position (height along the longest axis).

use glam::Vec3;
use mesh::Mesh;
use printjob::*;
use progress::Silent;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;
use voxelize::{Grid, VoxelOptions, voxelize_on};

fn materials(n: usize) -> MaterialSet {
    let file = if n == 2 {
        "tpu-pla.toml"
    } else {
        "tpu-petg-pla.toml"
    };
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../profiles/materials")
        .join(file);
    read_materials(std::fs::File::open(path).unwrap()).unwrap()
}

fn shared_dir() -> Option<PathBuf> {
    let dir = testmeshes::shared::shared_meshes_dir();
    if dir.is_none() {
        eprintln!("note: no shared meshes (set TACTILE_SHARED_MESHES); skipping them");
    }
    dir
}

/// Loads a shared mesh in mm (ContactDB and YCB files are in metres).
fn shared(dir: &Path, name: &str) -> Mesh {
    let bytes = std::fs::read(dir.join(name)).unwrap();
    let ext = name.rsplit('.').next();
    let mut m = meshio::read_canonical(&bytes, ext).unwrap().mesh;
    if name.starts_with("cdb_") || name.starts_with("ycb_") {
        m.scale(1000.0);
    } else {
        // Unitless models: make the longest side 120 mm.
        let s = mesh::bounding_box(&m.positions).size().max_element();
        m.scale(120.0 / s);
    }
    m
}

/// Runs admesh on a binary STL; `Err` lists the problems, `None` when admesh is missing.
fn admesh(path: &Path) -> Option<Result<(), String>> {
    let mut child = match Command::new("admesh")
        .arg(path)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
    {
        Ok(c) => c,
        Err(_) => return None,
    };
    // admesh 0.98 can spin forever on some inputs: give it a deadline.
    let start = std::time::Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            return Some(Err("admesh did not finish in 60 s".into()));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = child.wait_with_output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    let mut problems = Vec::new();
    for line in text.lines() {
        let key = line.split(':').next().unwrap_or("").trim();
        let first_number = || {
            line.split(':')
                .nth(1)
                .and_then(|r| r.split_whitespace().next())
                .and_then(|n| n.parse::<f64>().ok())
        };
        let counted = [
            "Facets with 1 disconnected edge",
            "Facets with 2 disconnected edges",
            "Facets with 3 disconnected edges",
            "Total disconnected facets",
            "Degenerate facets",
            "Edges fixed",
            "Facets removed",
            "Facets added",
            "Facets reversed",
            "Backwards edges",
        ];
        if counted.contains(&key) && first_number() != Some(0.0) {
            problems.push(line.trim().to_string());
        }
    }
    if !text.contains("Number of facets") {
        problems.push(format!("no admesh report: {text}"));
    }
    Some(if problems.is_empty() {
        Ok(())
    } else {
        Err(problems.join("; "))
    })
}

/// Fraction of the covered sample points that lie in two or more parts, on a grid finer than
/// and shifted from the voxel grid.
fn overlap_fraction(job: &PrintJob) -> f64 {
    let mut all = job.parts[0].mesh.clone();
    for p in &job.parts[1..] {
        all.append(&p.mesh);
    }
    let h = job.grid.voxel_mm * 0.77;
    let grid = Grid::around(&mesh::bounding_box(&all.positions), h, 3, u64::MAX).unwrap();
    let mut count = vec![0u8; grid.len()];
    for p in &job.parts {
        let s = voxelize_on(&p.mesh, grid, &VoxelOptions::default(), &Silent).unwrap();
        for (c, &i) in count.iter_mut().zip(&s.inside) {
            *c += u8::from(i);
        }
    }
    let covered = count.iter().filter(|&&c| c > 0).count();
    count.iter().filter(|&&c| c > 1).count() as f64 / covered as f64
}

struct Case {
    name: String,
    mesh: Mesh,
    voxel_mm: f32,
    /// The input's own volume is meaningful (one shell per solid, no overlaps).
    check_input_volume: bool,
}

fn corpus() -> Vec<Case> {
    let mut cases = vec![
        Case {
            name: "sphere".into(),
            mesh: testmeshes::sphere(Vec3::ZERO, 25.0, 64, 128),
            voxel_mm: 0.5,
            check_input_volume: true,
        },
        Case {
            name: "torus".into(),
            mesh: testmeshes::torus(Vec3::ZERO, 30.0, 10.0, 128, 64),
            voxel_mm: 0.5,
            check_input_volume: true,
        },
        Case {
            name: "capsule".into(),
            mesh: testmeshes::capsule(Vec3::ZERO, 12.0, 60.0, 24, 96),
            voxel_mm: 0.5,
            check_input_volume: true,
        },
        Case {
            name: "sphere + torus + capsule (overlapping shells)".into(),
            mesh: testmeshes::union(&[
                testmeshes::sphere(Vec3::ZERO, 20.0, 64, 128),
                testmeshes::torus(Vec3::new(0.0, 0.0, 10.0), 22.0, 7.0, 128, 48),
                testmeshes::capsule(Vec3::new(0.0, 0.0, 30.0), 6.0, 50.0, 16, 64),
            ]),
            voxel_mm: 0.5,
            check_input_volume: false,
        },
        Case {
            name: "screwdriver (overlapping shells)".into(),
            mesh: testmeshes::screwdriver(),
            voxel_mm: 0.5,
            check_input_volume: false,
        },
    ];
    if let Some(dir) = shared_dir() {
        // The closed meshes of the shared README (the power drill has three non-manifold
        // edges on otherwise closed shells).
        for (name, voxel_mm) in [
            ("cdb_mug.stl", 0.7),
            ("cdb_cell_phone.stl", 0.5),
            ("cdb_alarm_clock.stl", 0.7),
            ("cdb_hammer.stl", 0.7),
            ("cdb_water_bottle.stl", 0.8),
            ("ycb_phillips_screwdriver.obj", 0.5),
            ("ycb_spatula.obj", 0.6),
            ("ycb_power_drill.obj", 0.8),
            ("npm_bunny.obj", 0.7),
            ("spot_cow.obj", 0.7),
            ("homer.obj", 0.5),
        ] {
            if !dir.join(name).exists() {
                eprintln!("note: {name} missing from the shared meshes; skipped");
                continue;
            }
            cases.push(Case {
                name: name.into(),
                mesh: shared(&dir, name),
                voxel_mm,
                check_input_volume: true,
            });
        }
    }
    cases
}

#[test]
fn parts_are_closed_add_up_and_do_not_overlap_across_the_corpus() {
    let dir = tempfile::tempdir().unwrap();
    let mut admesh_missing = false;
    let mut failures = Vec::new();
    for (i, case) in corpus().iter().enumerate() {
        let k = if i % 2 == 0 { 4 } else { 2 };
        let set = materials(k);
        let saliency = testmeshes::height_along_longest_axis(&case.mesh);
        let options = PrintOptions {
            voxel: VoxelOptions {
                voxel_mm: case.voxel_mm,
                ..Default::default()
            },
            ..Default::default()
        };
        let t = std::time::Instant::now();
        let job = match plan_print(&case.mesh, &saliency, &set, &options, &Silent) {
            Ok(j) => j,
            Err(e) => {
                failures.push(format!("{}: {e}", case.name));
                continue;
            }
        };
        let took = t.elapsed();
        let sum: f64 = job.parts.iter().map(|p| p.volume_mm3).sum();
        let voxels = job.solid.volume_mm3;
        let input = mesh::volume::signed_volume(&case.mesh);
        let overlap = overlap_fraction(&job);
        eprintln!(
            "{:<48} k {k} parts {} grid {:?} {:>6.2}s  parts/voxels {:+.3}%  parts/input {:+.3}%  overlap {:.4}%",
            case.name,
            job.parts.len(),
            job.grid.dims,
            took.as_secs_f64(),
            100.0 * (sum / voxels - 1.0),
            100.0 * (sum / input - 1.0),
            100.0 * overlap
        );
        if job.parts.len() != k {
            failures.push(format!(
                "{}: {} parts for {k} clusters",
                case.name,
                job.parts.len()
            ));
        }
        if (sum - voxels).abs() > 0.01 * voxels {
            failures.push(format!(
                "{}: parts {sum:.1} vs voxels {voxels:.1} mm³",
                case.name
            ));
        }
        if case.check_input_volume && (sum - input).abs() > 0.05 * input {
            failures.push(format!(
                "{}: parts {sum:.1} vs input {input:.1} mm³",
                case.name
            ));
        }
        if overlap >= 0.005 {
            failures.push(format!("{}: overlap {overlap}", case.name));
        }
        for p in &job.parts {
            let path = dir.path().join(format!("{i}-{}.stl", p.extruder));
            let mut f = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
            meshio::stl::write_stl(&mut f, &p.mesh).unwrap();
            drop(f);
            match admesh(&path) {
                None => admesh_missing = true,
                Some(Ok(())) => {}
                Some(Err(e)) => {
                    failures.push(format!("{} part {}: admesh: {e}", case.name, p.extruder))
                }
            }
        }
    }
    if admesh_missing {
        eprintln!("note: admesh is not installed; the admesh checks were skipped");
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
