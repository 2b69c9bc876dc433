//! Mesh file formats, at the edges of the tool.
//!
//! Every reader takes `impl Read` and every writer `impl Write`; nothing here touches the file
//! system. Readers return the mesh as stored (an STL is a triangle soup, an OBJ is split at
//! groups): callers weld with [`mesh::weld`] before using topology. The format is detected from
//! the content, never from the file name alone ([`detect`]).
//!
//! Readers never trust counts in headers: memory is reserved only for what the remaining bytes can
//! hold, so a header that claims four billion faces fails with a clear error instead of an
//! allocation.

mod error;
pub mod obj;
pub mod off;
pub mod ply;
pub mod stl;

pub use error::ReadError;

use mesh::{Attributes, Mesh};
use std::io::{Read, Write};

/// A mesh file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    Obj,
    Stl,
    Ply,
    Off,
}

impl Format {
    /// The format a file extension names (for writers; readers detect by content).
    pub fn from_extension(ext: &str) -> Option<Format> {
        match ext.to_ascii_lowercase().as_str() {
            "obj" => Some(Format::Obj),
            "stl" => Some(Format::Stl),
            "ply" => Some(Format::Ply),
            "off" => Some(Format::Off),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Format::Obj => "OBJ",
            Format::Stl => "STL",
            Format::Ply => "PLY",
            Format::Off => "OFF",
        }
    }
}

/// A mesh as read from a file, before welding.
#[derive(Clone, Debug, PartialEq)]
pub struct Loaded {
    pub mesh: Mesh,
    /// Extra per-vertex data (PLY properties, colours), as long as `mesh.positions`.
    pub attributes: Attributes,
    pub format: Format,
}

/// A mesh in the canonical numbering every tactile tool shares (rankings, saliency CSV rows,
/// labels): the file's vertices in file order, with exact duplicate positions merged into their
/// first occurrence and vertices that no face uses left out.
#[derive(Clone, Debug, PartialEq)]
pub struct Canonical {
    pub mesh: Mesh,
    pub attributes: Attributes,
    pub format: Format,
    /// Vertices as stored in the file.
    pub stored_vertices: usize,
    /// For each canonical vertex, the stored vertex it was taken from.
    pub stored_index: Vec<u32>,
    /// Stored vertices merged into an earlier one with the same position.
    pub merged_duplicates: usize,
    /// Distinct vertices no face used (dropped).
    pub dropped_unreferenced: usize,
}

/// Brings a loaded mesh into the canonical numbering (see [`Canonical`]).
pub fn canonical(loaded: Loaded) -> Canonical {
    let stored_vertices = loaded.mesh.positions.len();
    let map = mesh::weld::weld_exact_map(&loaded.mesh.positions);
    let mut m = map.apply(&loaded.mesh);
    let welded = m.positions.len();
    let keep = m.remove_unreferenced();
    let stored_index: Vec<u32> = keep.iter().map(|&k| map.new_to_old[k as usize]).collect();
    let attributes = loaded.attributes.remap(&stored_index);
    Canonical {
        mesh: m,
        attributes,
        format: loaded.format,
        stored_vertices,
        merged_duplicates: stored_vertices - welded,
        dropped_unreferenced: welded - stored_index.len(),
        stored_index,
    }
}

/// Reads bytes straight into the canonical numbering.
pub fn read_canonical(bytes: &[u8], extension: Option<&str>) -> Result<Canonical, ReadError> {
    read_bytes(bytes, extension).map(canonical)
}

/// Tells the format of a file from its first bytes and its length. `extension` breaks ties (a
/// binary STL may begin with the word `solid`).
pub fn detect(bytes: &[u8], extension: Option<&str>) -> Result<Format, ReadError> {
    if bytes.is_empty() {
        return Err(ReadError::Empty);
    }
    let hint = extension.and_then(Format::from_extension);
    let head = &bytes[..bytes.len().min(512)];
    let text = String::from_utf8_lossy(head);
    let trimmed = text.trim_start();
    if head.starts_with(b"ply\n") || head.starts_with(b"ply\r\n") {
        return Ok(Format::Ply);
    }
    let first_word = trimmed.split_whitespace().next().unwrap_or("");
    if matches!(first_word, "OFF" | "COFF" | "NOFF" | "CNOFF")
        || (hint == Some(Format::Off) && !trimmed.is_empty())
    {
        return Ok(Format::Off);
    }
    if stl::looks_binary(bytes) {
        return Ok(Format::Stl);
    }
    if first_word == "solid" && (contains(bytes, b"facet") || contains(bytes, b"endsolid")) {
        return Ok(Format::Stl);
    }
    if hint == Some(Format::Stl) {
        return Ok(Format::Stl);
    }
    if hint == Some(Format::Obj) || obj::looks_like_obj(head) {
        return Ok(Format::Obj);
    }
    Err(ReadError::UnknownFormat {
        detail: stl::binary_mismatch(bytes),
    })
}

fn contains(hay: &[u8], needle: &[u8]) -> bool {
    hay.windows(needle.len()).any(|w| w == needle)
}

/// Reads a mesh of any supported format from a reader (the whole stream is read into memory).
pub fn read(mut reader: impl Read, extension: Option<&str>) -> Result<Loaded, ReadError> {
    let mut bytes = Vec::new();
    reader.read_to_end(&mut bytes).map_err(ReadError::Io)?;
    read_bytes(&bytes, extension)
}

/// Reads a mesh from bytes already in memory.
pub fn read_bytes(bytes: &[u8], extension: Option<&str>) -> Result<Loaded, ReadError> {
    let format = detect(bytes, extension)?;
    let (mesh, attributes) = match format {
        Format::Obj => (obj::read_obj(bytes)?, Attributes::default()),
        Format::Stl => (stl::read_stl(bytes)?, Attributes::default()),
        Format::Ply => ply::read_ply(bytes)?,
        Format::Off => (off::read_off(bytes)?, Attributes::default()),
    };
    mesh.validate().map_err(ReadError::Mesh)?;
    Ok(Loaded {
        mesh,
        attributes,
        format,
    })
}

/// Writes a mesh in `format`. STL drops attributes and parts; OBJ keeps parts as groups; PLY
/// keeps attributes (binary little-endian).
pub fn write(
    mut w: impl Write,
    format: Format,
    mesh: &Mesh,
    attributes: &Attributes,
) -> std::io::Result<()> {
    match format {
        Format::Stl => stl::write_stl(&mut w, mesh),
        Format::Ply => ply::write_ply(&mut w, mesh, attributes, ply::Encoding::BinaryLittleEndian),
        Format::Obj => obj::write_obj(&mut w, mesh),
        Format::Off => off::write_off(&mut w, mesh),
    }
}
