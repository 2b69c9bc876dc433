//! `tactile label MESH... --modality NAME --out labels.jsonl [--port P]`: the direct-selection
//! labelling tool (paper figure 2c) as a page on this computer. See the `label` crate.

use crate::commands::render::Up;
use crate::errors::bad_input;
use crate::input::{UnitsArg, UnitsChoice, load_mesh};
use crate::pathutil::relative_to_dir;
use crate::ui::Ui;
use anyhow::Result;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The meshes to label, one after another (OBJ, STL, PLY or OFF).
    #[arg(required = true, value_name = "MESH")]
    pub meshes: Vec<PathBuf>,
    /// The modality: grasp, press, touch, or a name of your own.
    #[arg(long, value_name = "NAME")]
    pub modality: String,
    /// The rankings file (JSON Lines) labels are appended to. An existing file is resumed.
    #[arg(long, short, value_name = "FILE")]
    pub out: PathBuf,
    /// Port on 127.0.0.1 (0 picks a free one). The tool listens on no other address.
    #[arg(long, default_value_t = 0)]
    pub port: u16,
    /// Labels per mesh after which the page suggests moving to the next mesh.
    #[arg(long, default_value_t = 50, value_name = "N")]
    pub goal: usize,
    /// Written as `worker` on every label (for example the labeller's initials).
    #[arg(long, value_name = "ID")]
    pub worker: Option<String>,
    /// Replaces the modality's question on the page.
    #[arg(long, value_name = "TEXT")]
    pub question: Option<String>,
    /// Which axis points up in the mesh files (the page's first view looks at the front with
    /// up on top): auto is Z for STL files, Y for the others.
    #[arg(long, value_enum, default_value = "auto")]
    pub up: Up,
    /// Units of the meshes. With a unit given (not auto) the page shows each object's real size.
    #[command(flatten)]
    pub units: UnitsArg,
}

/// The up and front axes `--up` gives a mesh file (as `tactile render` reads them).
pub fn frame(up: Up, format: meshio::Format) -> render::Frame {
    match up {
        Up::Y => render::Frame::Y_UP,
        Up::Z => render::Frame::Z_UP,
        Up::Auto if format == meshio::Format::Stl => render::Frame::Z_UP,
        Up::Auto => render::Frame::Y_UP,
    }
}

pub fn run(args: Args, ui: &Ui) -> Result<()> {
    let modality = args.modality.trim().to_string();
    if modality.is_empty() {
        return Err(bad_input(
            "--modality is empty: name the modality (grasp, press, touch, ...)",
        ));
    }
    // Blank text would be shown (an empty question) or written on every label (worker "").
    if args
        .question
        .as_deref()
        .is_some_and(|q| q.trim().is_empty())
    {
        return Err(bad_input(
            "--question is empty: give the question to show, or leave it out for the modality's own",
        ));
    }
    if args.worker.as_deref().is_some_and(|w| w.trim().is_empty()) {
        return Err(bad_input(
            "--worker is empty: give an id for the labeller (for example initials), or leave it out",
        ));
    }
    if args.goal == 0 {
        return Err(bad_input("--goal must be at least 1"));
    }
    let out_dir = match args.out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !out_dir.is_dir() {
        return Err(bad_input(format!(
            "{}: the folder {} does not exist",
            args.out.display(),
            out_dir.display()
        )));
    }
    if args.out.is_dir() {
        return Err(bad_input(format!(
            "{}: is a folder; --out names the labels file",
            args.out.display()
        )));
    }
    let size_known = args.units.units != UnitsChoice::Auto;
    let mut meshes = Vec::new();
    for path in &args.meshes {
        let input = load_mesh(path, args.units.units, ui)?;
        let f = frame(args.up, input.format);
        let rankings_path = relative_to_dir(&out_dir, path)?;
        if let Some(m) = meshes
            .iter()
            .find(|m: &&label::SessionMesh| m.rankings_path == rankings_path)
        {
            return Err(bad_input(format!(
                "{}: given twice (as {})",
                path.display(),
                m.name
            )));
        }
        meshes.push(label::SessionMesh {
            name: path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| path.display().to_string()),
            rankings_path,
            sha256: input.sha256,
            mesh: input.mesh,
            size_known,
            up: f.up,
            front: f.front,
        });
    }
    if !size_known {
        ui.note("pass --units to show labellers each object's real size (the paper did: \"toy car of length 5 cm\")");
    }
    let session = label::Session {
        modality: modality.clone(),
        meshes,
        options: label::Options {
            goal_per_mesh: args.goal,
            worker: args.worker,
            question: args.question,
            port: args.port,
            ..label::Options::default()
        },
    };
    let names: Vec<String> = session.meshes.iter().map(|m| m.name.clone()).collect();
    let started = label::start(session, &args.out)?;
    if let Some(cut) = &started.report.cut_off {
        ui.warn(format!(
            "{}: line {} was cut off ({} bytes; an earlier session crashed while saving it): skipped and removed, kept in {}",
            args.out.display(),
            cut.line,
            cut.bytes,
            cut.saved_to.display()
        ));
    }
    let existing: usize = started.existing.iter().sum();
    if existing > 0 {
        let per: Vec<String> = names
            .iter()
            .zip(&started.existing)
            .map(|(n, c)| format!("{n}: {c}"))
            .collect();
        ui.note(format!(
            "resuming {}: {existing} labels already there ({})",
            args.out.display(),
            per.join(", ")
        ));
    }
    ui.note(format!(
        "labelling {} mesh{} for `{modality}` into {}; open this address in a browser (stop with Ctrl-C; every label is on disk once the page says saved):",
        names.len(),
        if names.len() == 1 { "" } else { "es" },
        args.out.display()
    ));
    // The address on stdout alone, so scripts can read it.
    println!("{}", started.url);
    use std::io::Write;
    std::io::stdout().flush()?;
    started.server.wait();
    Ok(())
}
