//! Loading meshes at the edge: file checks, format detection, exact welding and units.

use crate::errors::bad_input;
use crate::ui::Ui;
use anyhow::Result;
use mesh::{Attributes, Mesh, Units, bounding_box};
use std::path::{Path, PathBuf};

/// `--units`: a unit, or `auto` to guess from the size.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnitsChoice {
    Auto,
    Fixed(Units),
}

impl std::str::FromStr for UnitsChoice {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        if s.eq_ignore_ascii_case("auto") {
            Ok(UnitsChoice::Auto)
        } else {
            s.parse().map(UnitsChoice::Fixed)
        }
    }
}

/// The `--units` flag, shared by every command that reads a mesh.
#[derive(clap::Args, Debug, Clone)]
pub struct UnitsArg {
    /// Units of the input mesh: mm, cm, m, in, or auto (guess from the size: under 5 units
    /// across means metres, else millimetres). Everything inside works in millimetres.
    #[arg(long, default_value = "auto", value_name = "UNIT")]
    pub units: UnitsChoice,
}

/// A mesh loaded from a file, in the canonical numbering ([`meshio::Canonical`]), in millimetres.
#[allow(dead_code)] // fields used by later commands
pub struct Input {
    pub path: PathBuf,
    pub mesh: Mesh,
    pub attributes: Attributes,
    pub format: meshio::Format,
    /// Vertices as stored in the file, before welding.
    pub stored_vertices: usize,
    /// For each vertex, the stored vertex it came from.
    pub stored_index: Vec<u32>,
    pub merged_duplicates: usize,
    pub dropped_unreferenced: usize,
    pub units: Units,
    pub units_guessed: bool,
    /// The file's bytes' SHA-256 (rankings refer to meshes by it).
    pub sha256: String,
}

impl Input {
    /// An already-loaded mesh (in millimetres) as an input, for commands that load meshes in
    /// bulk (rankings) and then run per-mesh stages.
    pub fn from_mesh(path: PathBuf, mesh: Mesh) -> Input {
        let n = mesh.positions.len();
        Input {
            path,
            mesh,
            attributes: Attributes::default(),
            format: meshio::Format::Obj,
            stored_vertices: n,
            stored_index: (0..n as u32).collect(),
            merged_duplicates: 0,
            dropped_unreferenced: 0,
            units: Units::Mm,
            units_guessed: false,
            sha256: String::new(),
        }
    }
}

/// Checks that `path` is a readable file; the error names it and says what is wrong.
pub fn check_readable(path: &Path) -> Result<()> {
    match std::fs::metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            Err(bad_input(format!("{}: no such file", path.display())))
        }
        Err(e) => Err(bad_input(format!("{}: cannot read: {e}", path.display()))),
        Ok(m) if m.is_dir() => Err(bad_input(format!(
            "{}: is a folder, not a mesh file",
            path.display()
        ))),
        Ok(_) => Ok(()),
    }
}

/// Reads, welds and converts a mesh to millimetres, telling the user which unit was assumed, and
/// refuses a mesh outside the sizes the core works at ([`mesh::check_extent`]).
pub fn load_mesh(path: &Path, units: UnitsChoice, ui: &Ui) -> Result<Input> {
    let input = load_mesh_any_size(path, units, ui)?;
    check_size(&input).map_err(bad_input)?;
    Ok(input)
}

/// Why `input` is outside the sizes the core works at, as the message to give, naming the file
/// and the unit it was read in.
pub fn check_size(input: &Input) -> std::result::Result<(), String> {
    mesh::check_extent(&bounding_box(&input.mesh.positions)).map_err(|e| {
        format!(
            "{}: {e} (read as {}{})",
            input.path.display(),
            input.units.name(),
            if input.units_guessed {
                ", guessed from its size; --units says which"
            } else {
                ""
            }
        )
    })
}

/// [`load_mesh`] without the size check, for `tactile info`, which reports on any mesh.
pub fn load_mesh_any_size(path: &Path, units: UnitsChoice, ui: &Ui) -> Result<Input> {
    check_readable(path)?;
    let bytes = std::fs::read(path)
        .map_err(|e| bad_input(format!("{}: cannot read: {e}", path.display())))?;
    let ext = path.extension().and_then(|e| e.to_str());
    let c = meshio::read_canonical(&bytes, ext)
        .map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
    let mut m = c.mesh;
    let bounds = bounding_box(&m.positions);
    let (unit, guessed) = match units {
        UnitsChoice::Fixed(u) => (u, false),
        UnitsChoice::Auto => (Units::guess(&bounds), true),
    };
    let s = bounds.size();
    if guessed {
        ui.note(format!(
            "{}: assuming {} (size {:.4} x {:.4} x {:.4}; pass --units to override); working in millimetres",
            path.display(),
            unit.name(),
            s.x,
            s.y,
            s.z
        ));
    }
    if unit != Units::Mm {
        m.scale(unit.to_mm());
        if !guessed {
            let mm = bounding_box(&m.positions).size();
            ui.note(format!(
                "{}: read in {} (--units), working in millimetres: size {:.4} x {:.4} x {:.4} mm",
                path.display(),
                unit.name(),
                mm.x,
                mm.y,
                mm.z
            ));
        }
    }
    Ok(Input {
        path: path.to_path_buf(),
        mesh: m,
        attributes: c.attributes,
        format: c.format,
        stored_vertices: c.stored_vertices,
        stored_index: c.stored_index,
        merged_duplicates: c.merged_duplicates,
        dropped_unreferenced: c.dropped_unreferenced,
        units: unit,
        units_guessed: guessed,
        sha256: rankings_sha(&bytes),
    })
}

fn rankings_sha(bytes: &[u8]) -> String {
    rankings::sha256_hex(bytes)
}

/// The mesh format an output path's extension names.
pub fn output_format(path: &Path) -> Result<meshio::Format> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    meshio::Format::from_extension(ext).ok_or_else(|| {
        bad_input(format!(
            "{}: cannot tell the output format from the extension `.{ext}`: use .stl, .ply, .obj or .off",
            path.display()
        ))
    })
}
