//! The unfold pipeline (islands, tabs, layout, labels, drawing) on generated bumpy icospheres of
//! 1,280 and 5,120 faces (Blender's add-on takes 64-71 s on a 5,120-face icosphere here, see
//! ../shared/docs/papercraft-peer.md). Run with `cargo bench -p unfold`.

use glam::Vec3;
use mesh::Mesh;
use std::collections::HashMap;
use unfold::{PapercraftOptions, Scale, default_stocks, papercraft};

fn main() {
    divan::main();
}

/// A unit icosahedron subdivided `levels` times, pushed out by a smooth bump, 100 mm across.
fn bumpy_icosphere(levels: u32) -> Mesh {
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let mut p: Vec<Vec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| Vec3::new(x, y, z).normalize())
    .collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
        let mut m = |a: u32, b: u32, p: &mut Vec<Vec3>| {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                p.push(((p[a as usize] + p[b as usize]) * 0.5).normalize());
                (p.len() - 1) as u32
            })
        };
        let mut next = Vec::with_capacity(f.len() * 4);
        for &[a, b, c] in &f {
            let (ab, bc, ca) = (m(a, b, &mut p), m(b, c, &mut p), m(c, a, &mut p));
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        f = next;
    }
    for v in &mut p {
        let bump = 1.0 + 0.08 * (3.0 * v.x).sin() * (2.0 * v.y).cos() + 0.05 * (4.0 * v.z).sin();
        *v *= 50.0 * bump;
    }
    Mesh::new(p, f, None).unwrap()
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
