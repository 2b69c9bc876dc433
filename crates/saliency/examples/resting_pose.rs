//! Prints the up `saliency::pose` chooses for each mesh under auto-up and auto-up-flat, with the
//! footprint scores: `cargo run --release -p saliency --example resting_pose -- MESH...`
fn main() {
    for path in std::env::args().skip(1) {
        let bytes = std::fs::read(&path).unwrap();
        let ext = std::path::Path::new(&path)
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_owned);
        let m = meshio::read_canonical(&bytes, ext.as_deref()).unwrap().mesh;
        let name = std::path::Path::new(&path)
            .file_stem()
            .unwrap()
            .to_string_lossy()
            .into_owned();
        let mut line = format!("{name:32}");
        for (label, mode) in [
            ("auto-up", saliency::pose::PoseMode::AutoUp),
            ("auto-up-flat", saliency::pose::PoseMode::AutoUpFlat),
        ] {
            let (up, scores) = saliency::pose::choose_up(&m, mode);
            let s: Vec<String> = scores
                .iter()
                .map(|(u, s)| format!("{} {:.3}", u.name(), s))
                .collect();
            line += &format!(" {label} {} ({})", up.name(), s.join(", "));
        }
        println!("{line}");
    }
}
