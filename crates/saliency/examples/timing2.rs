use glam::{Quat, Vec3};
use saliency::synthetic::bumpy_sphere;
use saliency::views::{Frame, ViewOptions, viewpoints};
use std::time::Instant;
fn best(mut f: impl FnMut()) -> f64 {
    (0..15)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e3
        })
        .fold(f64::INFINITY, f64::min)
}
fn main() {
    let m = bumpy_sphere(50.0, 316, 316);
    let o = ViewOptions::default();
    let frame = Frame::new(&m, &o).unwrap();
    let vp = viewpoints(&o.directions, Quat::IDENTITY);
    let pool1 = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let cam = frame.camera(&vp[6]);
    let s: Vec<Vec3> = m.positions.iter().map(|&p| cam.project(p)).collect();
    let a = best(|| {
        pool1.install(|| raster::rasterize(&s, &m.faces, 300, 300));
    });
    let b = best(|| {
        raster::rasterize_serial(&s, &m.faces, 300, 300);
    });
    let c = best(|| {
        saliency::depth::render_views(&m, &frame, &vp);
    });
    println!("banded on 1 thread {a:.2} ms, serial {b:.2} ms, 14 views {c:.1} ms");
}
