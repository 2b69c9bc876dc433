//! Prints the up `saliency::pose` chooses for each mesh, with the footprint scores:
//! `cargo run --release -p saliency --example resting_pose -- MESH...`
fn main() {
    for path in std::env::args().skip(1) {
        let bytes = std::fs::read(&path).unwrap();
        let ext = std::path::Path::new(&path)
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_owned);
        let m = meshio::read_canonical(&bytes, ext.as_deref()).unwrap().mesh;
        let (up, scores) = saliency::pose::choose_up(&m, saliency::pose::PoseMode::AutoUp);
        let name = std::path::Path::new(&path)
            .file_stem()
            .unwrap()
            .to_string_lossy()
            .into_owned();
        let s: Vec<String> = scores
            .iter()
            .map(|(u, s)| format!("{} {:.3}", u.name(), s))
            .collect();
        println!("{name:32} up {}   ({})", up.name(), s.join(", "));
    }
}
