//! Writes the `make demo` input for `tactile print`: the generated screwdriver as an OBJ and a
//! stand-in grasp saliency for it (a smooth bump around the middle of the handle, a function of
//! position only) as CSV, in the canonical vertex numbering of that OBJ.
//!
//! `cargo run --release -p testmeshes --example print_demo -- DIR`

use glam::Vec3;
use std::io::Write;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| ".".into()));
    std::fs::create_dir_all(&dir)?;
    let obj = dir.join("screwdriver.obj");
    let mut bytes = Vec::new();
    meshio::obj::write_obj(&mut bytes, &testmeshes::screwdriver())?;
    std::fs::write(&obj, &bytes)?;
    // Saliency is computed on the mesh as tactile will read it back (canonical numbering).
    let mesh = meshio::read_canonical(&bytes, Some("obj"))?.mesh;
    let saliency = testmeshes::bump_along(&mesh, Vec3::Z, 55.0, 30.0);
    let mut csv =
        std::io::BufWriter::new(std::fs::File::create(dir.join("screwdriver-saliency.csv"))?);
    writeln!(csv, "x,y,z,saliency")?;
    for (p, s) in mesh.positions.iter().zip(&saliency) {
        writeln!(csv, "{},{},{},{}", p.x, p.y, p.z, s)?;
    }
    csv.flush()?;
    eprintln!(
        "wrote {} ({} vertices) and its saliency",
        obj.display(),
        mesh.positions.len()
    );
    Ok(())
}
