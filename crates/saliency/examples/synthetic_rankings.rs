//! Writes a generated training set for the handle-on-a-box task: meshes as OBJ and a rankings
//! file naming them, in the format `tactile train` reads. Used by the PyTorch peer comparison
//! (`make bench-peers`) and for trying the CLI without real data.
//!
//! `cargo run --release -p saliency --example synthetic_rankings -- DIR [MESHES] [PER_MESH]`
//! (defaults 20 meshes, 500 comparisons each; meshes in random poses).

use rankings::{Comparison, sha256_hex, write_line};
use saliency::synthetic::{comparisons, handle_box};
use std::io::Write;
use std::path::PathBuf;

fn main() -> std::io::Result<()> {
    let mut args = std::env::args().skip(1);
    let dir = PathBuf::from(
        args.next()
            .expect("usage: synthetic_rankings DIR [MESHES] [PER_MESH]"),
    );
    let meshes: u64 = args
        .next()
        .map(|a| a.parse().expect("MESHES: a number"))
        .unwrap_or(20);
    let per_mesh: usize = args
        .next()
        .map(|a| a.parse().expect("PER_MESH: a number"))
        .unwrap_or(500);
    std::fs::create_dir_all(dir.join("meshes"))?;
    let mut out = std::io::BufWriter::new(std::fs::File::create(dir.join("rankings.jsonl"))?);
    for m in 0..meshes {
        let task = handle_box(m, true);
        let name = format!("meshes/handle_box_{m:03}.obj");
        let mut bytes = Vec::new();
        meshio::obj::write_obj(&mut bytes, &task.mesh)?;
        std::fs::write(dir.join(&name), &bytes)?;
        let sha = sha256_hex(&bytes);
        for (a, b, relation) in comparisons(&task, per_mesh, 0.2, 1000 + m) {
            let c = Comparison {
                mesh: name.clone(),
                sha256: sha.clone(),
                modality: "grasp".into(),
                a,
                b,
                relation,
                worker: None,
                source: Some("simulated".into()),
            };
            write_line(&mut out, &c)?;
        }
    }
    out.flush()?;
    eprintln!(
        "wrote {} meshes and {} comparisons to {}",
        meshes,
        meshes as usize * per_mesh,
        dir.display()
    );
    Ok(())
}
