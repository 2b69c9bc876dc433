//! The unfold pipeline (islands, tabs, layout, labels, drawing) on generated bumpy icospheres of
//! 1,280 and 5,120 faces (Blender's add-on takes 64-71 s on a 5,120-face icosphere here, see
//! ../shared/docs/papercraft-peer.md). Run with `cargo bench -p unfold`.

use glam::Vec3;
use mesh::Mesh;
use unfold::{PapercraftOptions, Scale, default_stocks, papercraft};

fn main() {
    divan::main();
}

/// A unit icosahedron subdivided `levels` times, pushed out by a smooth bump, 100 mm across.
fn bumpy_icosphere(levels: u32) -> Mesh {
    let mut m = testmeshes::icosphere(Vec3::ZERO, 1.0, levels);
    for v in &mut m.positions {
        let bump = 1.0 + 0.08 * (3.0 * v.x).sin() * (2.0 * v.y).cos() + 0.05 * (4.0 * v.z).sin();
        *v *= 50.0 * bump;
    }
    m
}

fn options() -> PapercraftOptions {
    PapercraftOptions {
        scale: Scale::LongestSideMm(150.0),
        ..PapercraftOptions::default()
    }
}

#[divan::bench(args = [3, 4])]
fn unfold_icosphere(bencher: divan::Bencher, levels: u32) {
    let m = bumpy_icosphere(levels);
    let stocks = default_stocks();
    let o = options();
    bencher.bench(|| papercraft(&m, None, &stocks, &o, &progress::Silent).unwrap());
}

#[divan::bench(args = [3, 4])]
fn unfold_icosphere_four_stocks(bencher: divan::Bencher, levels: u32) {
    let m = bumpy_icosphere(levels);
    let sal: Vec<f32> = m.positions.iter().map(|p| p.z).collect();
    let stocks = default_stocks();
    let o = options();
    bencher.bench(|| papercraft(&m, Some(&sal), &stocks, &o, &progress::Silent).unwrap());
}
