use mesh::Units;
use simplify::{SimplifyOptions, Target, simplify_mesh};
use unfold::{PapercraftOptions, Scale, default_stocks, papercraft};
fn main() {
    let dir = "/work/shared/meshes";
    let min_h: f64 = std::env::var("MINH")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.5);
    for name in ["spot_cow.obj", "homer.obj", "stanford_bunny.obj"] {
        let bytes = std::fs::read(format!("{dir}/{name}")).unwrap();
        let mut m = meshio::read_canonical(&bytes, Some("obj")).unwrap().mesh;
        let u = Units::guess(&mesh::bounding_box(&m.positions));
        m.scale(u.to_mm());
        for n in [1000usize, 5000] {
            let s = simplify_mesh(
                &m,
                None,
                &SimplifyOptions {
                    target: Target::Faces(n),
                    ..Default::default()
                },
            )
            .unwrap();
            let mut sm = s.mesh;
            let b = mesh::bounding_box(&sm.positions);
            let k = 100.0 / b.size().max_element();
            sm.scale(k);
            let mut o = PapercraftOptions {
                clusters: 1,
                scale: Scale::Factor(1.0),
                ..Default::default()
            };
            o.tabs.min_height_mm = min_h;
            let mut best = f64::INFINITY;
            let mut r = None;
            for _ in 0..3 {
                let t = std::time::Instant::now();
                let pc = papercraft(&sm, None, &default_stocks(), &o, &progress::Silent).unwrap();
                best = best.min(t.elapsed().as_secs_f64());
                r = Some(pc.report);
            }
            let r = r.unwrap();
            println!(
                "{name} {n}: islands {} pages {} smallest tab {:?} untabbed {} splits {} t {:.4}",
                r.islands, r.pages, r.smallest_tab_mm, r.edges_without_tab, r.splits_for_tabs, best
            );
        }
    }
}
