//! `tactile shapes FAMILY --seed N -o OUT` and `tactile shapes --list`: one procedural object
//! (the training data's families), upright, in millimetres, with its parts as OBJ groups.

use crate::errors::bad_input;
use crate::fsutil::write_atomic;
use crate::input::output_format;
use crate::ui::Ui;
use anyhow::Result;
use mesh::Attributes;
use rand::SeedableRng;
use shapes::Family;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The family (see --list), for example mug, controller or dog.
    pub family: Option<String>,
    /// Which member of the family: the same seed always gives the same bytes.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Where to write it; the extension picks the format: .obj (part labels as groups), .ply
    /// (with `saliency` = the latent saliency of the family's first modality, one `latent_<m>`
    /// per modality and `part`), .stl or .off.
    #[arg(short, long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Rotate the object at random (seeded by --seed), as the training data does.
    #[arg(long)]
    pub rotate: bool,
    /// List the families, their modalities and how their members vary.
    #[arg(long)]
    pub list: bool,
}

pub fn run(args: Args, ui: &Ui) -> Result<()> {
    if args.list {
        println!("{:<12} {:<12} description", "family", "modalities");
        for f in Family::ALL {
            let m: Vec<&str> = f.modalities().iter().map(|m| m.name()).collect();
            println!("{:<12} {:<12} {}", f.name(), m.join(","), f.description());
        }
        return Ok(());
    }
    let names = || {
        Family::ALL
            .iter()
            .map(|f| f.name())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let Some(name) = args.family.as_deref() else {
        return Err(bad_input(format!("give a family ({}) or --list", names())));
    };
    let family = Family::from_name(name)
        .ok_or_else(|| bad_input(format!("unknown shape family `{name}`: one of {}", names())))?;
    let output = args
        .output
        .ok_or_else(|| bad_input("give the output file with -o FILE (.obj, .ply, .stl or .off)"))?;
    let format = output_format(&output)?;
    crate::fsutil::check_output_file(&output)?;
    let shape = shapes::generate(family, args.seed)?;
    let mesh = if args.rotate {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(args.seed);
        shape.rotated(shapes::random_rotation(&mut rng))
    } else {
        shape.mesh.clone()
    };
    let mut attributes = Attributes::default();
    if format == meshio::Format::Ply {
        for (m, values) in &shape.latent {
            attributes
                .scalars
                .insert(format!("latent_{}", m.name()), values.clone());
        }
        attributes
            .scalars
            .insert("saliency".into(), shape.latent[0].1.clone());
        attributes.scalars.insert(
            "part".into(),
            shape.vertex_part().iter().map(|&p| p as f32).collect(),
        );
    }
    write_atomic(&output, |w| meshio::write(w, format, &mesh, &attributes))?;
    let parts: Vec<&str> = shape.parts.iter().map(|p| p.name.as_str()).collect();
    ui.note(format!(
        "wrote {} ({} seed {}): {} vertices, {} faces, parts {}",
        output.display(),
        family.name(),
        args.seed,
        mesh.positions.len(),
        mesh.faces.len(),
        parts.join(", ")
    ));
    Ok(())
}
