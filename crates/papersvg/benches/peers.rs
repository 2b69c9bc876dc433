//! tactile's side of the Blender peer comparison (`make bench-peers`, `bench/papercraft_peers.py`,
//! peer notes in `../shared/docs/papercraft-peer.md`).
//!
//! For each OBJ given (a simplified mesh in millimetres, as the script prepares it), the net is
//! made as `tactile papercraft MESH --units mm --clusters 1` makes it (real size, A4, 10 mm
//! margins, 5 mm tabs, one stock) and every page is written as SVG into memory: the work of
//! Blender's export operator, which the script times with Blender's start-up and import left out.
//! Reading the mesh is left out here likewise. One JSON line per mesh: the best of `--reps` runs
//! (default 5) in seconds, and the faces, islands and pages of the net.
//!
//! Run: `cargo bench -p papersvg --bench peers -- [--reps N] MESH.obj ...`

use std::time::Instant;
use unfold::{PapercraftOptions, Scale, default_stocks, papercraft};

fn main() {
    let mut reps = 5usize;
    let mut paths = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--reps" => {
                reps = args
                    .next()
                    .and_then(|n| n.parse().ok())
                    .filter(|&n| n > 0)
                    .expect("--reps takes a positive count");
            }
            // Cargo passes `--bench` to harness-less benches.
            s if s.starts_with("--") => {}
            _ => paths.push(a),
        }
    }
    if paths.is_empty() {
        eprintln!("usage: cargo bench -p papersvg --bench peers -- [--reps N] MESH.obj ...");
        return;
    }
    let stocks = default_stocks();
    for path in paths {
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let ext = path.rsplit('.').next();
        let mesh = meshio::read_canonical(&bytes, ext)
            .unwrap_or_else(|e| panic!("{path}: {e}"))
            .mesh;
        let title = path.rsplit('/').next().unwrap_or(&path).to_string();
        let options = PapercraftOptions {
            clusters: 1,
            scale: Scale::Factor(1.0),
            title: title.clone(),
            ..PapercraftOptions::default()
        };
        let svg = papersvg::SvgOptions::default();
        let mut best = f64::INFINITY;
        let mut best_svg = f64::INFINITY;
        let mut last = None;
        for _ in 0..reps {
            let t = Instant::now();
            let net = papercraft(&mesh, None, &stocks, &options, &progress::Silent)
                .unwrap_or_else(|e| panic!("{path}: {e}"));
            let drawn = t.elapsed().as_secs_f64();
            let pages = papersvg::write_pages(&net.drawing.pages, &title, &svg);
            let all = t.elapsed().as_secs_f64();
            // FNV-1a over every page: the same digest means the same net, drawn the same.
            let digest = pages
                .iter()
                .flat_map(|p| p.iter().copied())
                .fold(0xcbf29ce484222325u64, |h, b| {
                    (h ^ b as u64).wrapping_mul(0x100000001b3)
                });
            let written: usize = pages.iter().map(|page| page.len()).sum();
            if all < best {
                best = all;
                best_svg = all - drawn;
            }
            last = Some((net.report, net.stage_ms, written, digest));
        }
        let (r, stage_ms, written, digest) = last.expect("at least one run");
        // Where the time goes (of the last run): each stage's end, ms since the start.
        let stages: Vec<String> = stage_ms
            .iter()
            .map(|(name, ms)| format!("\"{name}\": {ms:.2}"))
            .collect();
        println!(
            "{{\"mesh\": {:?}, \"faces\": {}, \"seconds\": {}, \"svg_seconds\": {}, \"stages_ms\": {{{}}}, \"islands\": {}, \"pages\": {}, \"svg_bytes\": {}, \"svg_fnv\": \"{:016x}\", \"reps\": {}}}",
            path,
            mesh.faces.len(),
            best,
            best_svg,
            stages.join(", "),
            r.islands,
            r.pages,
            written,
            digest,
            reps
        );
    }
}
