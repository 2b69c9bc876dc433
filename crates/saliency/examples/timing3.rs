use saliency::matmul;
use saliency::network::{DEFAULT_SIZES, Network, Workspace, forward};
use std::time::Instant;
fn best(mut f: impl FnMut()) -> f64 {
    (0..20)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e3
        })
        .fold(f64::INFINITY, f64::min)
}
fn main() {
    let net = Network::init(&DEFAULT_SIZES, 0.1, 1);
    for rows in [256usize, 512, 1024, 2048, 4096] {
        let x: Vec<f32> = (0..rows * 225)
            .map(|i| ((i * 7919) % 1000) as f32 / 1000.0 - 0.5)
            .collect();
        let mut ws = Workspace::new();
        let f = best(|| forward(&net, &x, rows, &mut ws));
        let mut bufs: Vec<Vec<f32>> = net.sizes.iter().map(|&s| vec![0.01f32; rows * s]).collect();
        bufs[0].copy_from_slice(&x);
        let g = best(|| {
            for l in 0..net.layers.len() {
                let (i, o) = (net.sizes[l], net.sizes[l + 1]);
                let (a, rest) = bufs.split_at_mut(l + 1);
                matmul::a_bt(
                    rows,
                    o,
                    i,
                    &a[l],
                    &net.layers[l].weights,
                    &mut rest[0],
                    false,
                );
            }
        });
        let mut z = vec![0.3f32; rows * 270];
        let t = best(|| {
            for v in z.iter_mut() {
                *v = saliency::real::fast_tanh(*v);
            }
        });
        let fl = rows as f64 * net.forward_flops() as f64;
        println!(
            "rows {rows}: forward {f:.3} ms ({:.1} GFLOP/s), gemm only {g:.3} ms ({:.1} GFLOP/s), tanh {t:.3} ms",
            fl / f / 1e6,
            fl / g / 1e6
        );
    }
}
