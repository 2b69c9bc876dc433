//! Making HITs: planning (visibility from 14 views, pairs, known pairs) for three meshes of about
//! 2,000 vertices, and drawing one pair image (two 400 px views, 2x2 supersampled, markers).

use glam::Vec3;
use hits::{MakeOptions, MeshInput};

fn main() {
    divan::main();
}

/// A bumpy UV sphere (`u` x `v` vertices) with semi-axes `s` mm.
fn blob(s: Vec3, u: u32, v: u32) -> mesh::Mesh {
    let mut p = vec![Vec3::new(0.0, s.y, 0.0)];
    for j in 1..v {
        let t = j as f32 / v as f32 * std::f32::consts::PI;
        for i in 0..u {
            let a = i as f32 / u as f32 * std::f32::consts::TAU;
            let bump = 1.0 + 0.08 * (5.0 * a).sin() * (3.0 * t).sin();
            p.push(s * bump * Vec3::new(t.sin() * a.cos(), t.cos(), t.sin() * a.sin()));
        }
    }
    p.push(Vec3::new(0.0, -s.y, 0.0));
    let last = (p.len() - 1) as u32;
    let ring = |j: u32, i: u32| 1 + j * u + i % u;
    let mut f = Vec::new();
    for i in 0..u {
        f.push([0, ring(0, i + 1), ring(0, i)]);
        for j in 0..v - 2 {
            f.push([ring(j, i), ring(j, i + 1), ring(j + 1, i + 1)]);
            f.push([ring(j, i), ring(j + 1, i + 1), ring(j + 1, i)]);
        }
        f.push([last, ring(v - 2, i), ring(v - 2, i + 1)]);
    }
    mesh::Mesh::new(p, f, None).unwrap()
}

fn inputs() -> Vec<MeshInput> {
    (0..3)
        .map(|k| {
            let mesh = blob(Vec3::new(40.0 + 10.0 * k as f32, 60.0, 30.0), 64, 32);
            let b = mesh::bounding_box(&mesh.positions);
            let saliency = mesh
                .positions
                .iter()
                .map(|p| (p.y - b.min.y) / (b.max.y - b.min.y))
                .collect();
            MeshInput {
                path: format!("m{k}.obj"),
                sha256: rankings::sha256_hex(&[k as u8]),
                mesh,
                size_text: Some("Real size: 12.0 x 8.0 x 6.0 cm".into()),
                saliency: Some(saliency),
                up: Vec3::Y,
            }
        })
        .collect()
}

#[divan::bench(sample_count = 10)]
fn plan_three_meshes(b: divan::Bencher) {
    let inputs = inputs();
    let o = MakeOptions::default();
    b.bench(|| {
        hits::plan(&inputs, &[], &o, &progress::Silent)
            .unwrap()
            .images
            .len()
    });
}

#[divan::bench(sample_count = 20)]
fn draw_one_image(b: divan::Bencher) {
    let inputs = inputs();
    let m = hits::plan(&inputs, &[], &MakeOptions::default(), &progress::Silent).unwrap();
    let prepared: Vec<hits::picture::Prepared> = inputs
        .iter()
        .map(|i| hits::picture::Prepared::new(&i.mesh, i.up))
        .collect();
    let o = hits::picture::PictureOptions::default();
    let i = m.hits[0].items[0];
    b.bench(|| hits::draw_image(&m, &prepared, i, &o).0.len());
}
