//! Rendering a 100,000-vertex mesh at 1024 x 1024 (goal: under 0.5 s on this 2-core machine).

use glam::Vec3;
use mesh::Mesh;
use render::*;
use std::f32::consts::{PI, TAU};

fn main() {
    divan::main();
}

/// A bumpy UV sphere with 100,002 vertices (250 rings of 400 plus the poles), 200,000 faces.
fn sphere() -> Mesh {
    let (lat, lon) = (251usize, 400usize);
    let mut p = vec![Vec3::Y * 50.0];
    for i in 1..lat {
        let t = i as f32 / lat as f32 * PI;
        for j in 0..lon {
            let u = j as f32 / lon as f32 * TAU;
            let r = 50.0 + 2.0 * (5.0 * u).sin() * (7.0 * t).sin();
            p.push(Vec3::new(t.sin() * u.cos(), t.cos(), -t.sin() * u.sin()) * r);
        }
    }
    p.push(Vec3::NEG_Y * 50.0);
    let ring = |i: usize, j: usize| (1 + (i - 1) * lon + j % lon) as u32;
    let last = (p.len() - 1) as u32;
    let mut f = Vec::new();
    for j in 0..lon {
        f.push([0, ring(1, j), ring(1, j + 1)]);
        f.push([last, ring(lat - 1, j + 1), ring(lat - 1, j)]);
    }
    for i in 1..lat - 1 {
        for j in 0..lon {
            f.push([ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)]);
            f.push([ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)]);
        }
    }
    Mesh::new(p, f, None).unwrap()
}

fn saliency(m: &Mesh) -> Vec<f32> {
    m.positions
        .iter()
        .map(|p| (p.y / 50.0 + 1.0) * 0.5)
        .collect()
}

/// Everything from per-vertex values to the image: style, shading normals, framing, drawing.
#[divan::bench(args = [Style::Heat, Style::Grip], sample_count = 30)]
fn mesh_100k_at_1024_end_to_end(b: divan::Bencher, style: Style) {
    let m = sphere();
    assert!(m.positions.len() >= 100_000);
    let s = saliency(&m);
    let options = StyleOptions::default();
    b.bench(|| {
        let st = style_surface(&m, &s, None, style, &options).unwrap();
        let g = Geometry::new(&m, 40.0);
        let figure = FigureOptions {
            views: vec![ViewSpec::Named(View::ThreeQuarter)],
            size: 1024,
            legend: false,
            view_labels: false,
            ..FigureOptions::default()
        };
        render_figure(&g, &st.surface, None, &figure)
    });
}

/// One 1024 x 1024 view of a prepared mesh and surface, by antialiasing factor.
#[divan::bench(args = [1, 2, 3], sample_count = 30)]
fn mesh_100k_view_1024(b: divan::Bencher, supersample: u32) {
    let m = sphere();
    let s = saliency(&m);
    let st = style_surface(&m, &s, None, Style::Heat, &StyleOptions::default()).unwrap();
    let g = Geometry::new(&m, 40.0);
    let cam = views::frame_camera(
        &m.positions,
        &ViewSpec::Named(View::ThreeQuarter),
        &Frame::default(),
        1024,
        1024,
        0.06,
        None,
    );
    let options = ViewOptions {
        supersample: Some(supersample),
        ..ViewOptions::default()
    };
    b.bench(|| render_view(&g, &st.surface, &cam, &options));
}
