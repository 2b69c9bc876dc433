use glam::Quat;
use saliency::depth::render_views;
use saliency::infer::unique_centres;
use saliency::patches::{PatchOptions, Sampler};
use saliency::synthetic::bumpy_sphere;
use saliency::views::{Frame, ViewOptions, viewpoints};
use saliency::visibility::vertex_views;
use std::time::Instant;
fn best(mut f: impl FnMut()) -> f64 {
    (0..10)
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
    let views = render_views(&m, &frame, &vp);
    let all: Vec<u32> = (0..m.positions.len() as u32).collect();
    let vv = vertex_views(&m, &views, &all, &o);
    let (c, _) = unique_centres(&views, &vv);
    let sampler = Sampler::new(&PatchOptions::default(), frame.depth_unit_mm);
    let mut buf = vec![0.0f32; 1024 * 225];
    let g = saliency::infer::grids(&sampler, &views);
    let tg = best(|| {
        saliency::infer::grids(&sampler, &views);
    });
    let n = 50_000;
    let t = best(|| {
        for (i, ce) in c[..n].iter().enumerate() {
            let k = i % 1024;
            sampler.extract(
                &g[ce.view as usize],
                ce.x as u32,
                ce.y as u32,
                ce.z_ref,
                &mut buf[k * 225..(k + 1) * 225],
            );
        }
    });
    println!(
        "extract: {:.1} ns per patch ({} patches -> {:.0} ms single thread for all {})",
        t * 1e6 / n as f64,
        n,
        t / n as f64 * c.len() as f64,
        c.len()
    );
    let r = best(|| {
        render_views(&m, &frame, &vp);
    });
    let v = best(|| {
        vertex_views(&m, &views, &all, &o);
    });
    let u = best(|| {
        unique_centres(&views, &vv);
    });
    println!("grids {tg:.1} ms");
    println!("render {r:.1} ms, visibility {v:.1} ms, centres {u:.1} ms");
}
