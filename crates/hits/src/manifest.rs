//! `manifest.json`: everything `hits ingest` needs to read results back: which pair each image
//! shows, the known answers, and which images each HIT holds, slot by slot. It holds the answers,
//! so it stays private (it is written beside `public/`, never inside it).

use crate::picture::MarkerSpot;
use serde::{Deserialize, Serialize};

/// The format name in every manifest.
pub const FORMAT: &str = "tactile-hits";
/// The manifest version this code reads and writes.
pub const VERSION: u32 = 1;
/// The HIT id of the qualification test.
pub const QUALIFICATION_ID: &str = "qualification";

/// What a worker answers: A, B, or same.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Answer {
    A,
    B,
    #[serde(rename = "same")]
    Same,
}

impl Answer {
    /// Reads an answer as a results file writes it: `A`, `B`, `same` (any case; `S` too).
    pub fn parse(s: &str) -> Option<Answer> {
        match s.trim().to_ascii_lowercase().as_str() {
            "a" => Some(Answer::A),
            "b" => Some(Answer::B),
            "same" | "s" => Some(Answer::Same),
            _ => None,
        }
    }

    pub fn as_str(self) -> &'static str {
        match self {
            Answer::A => "A",
            Answer::B => "B",
            Answer::Same => "same",
        }
    }
}

/// What an image is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Role {
    /// A pair whose answer is what we collect.
    Pair,
    /// A known pair inside a HIT, to check the worker.
    Control,
    /// A known pair of the qualification test.
    Qualification,
    /// A known pair shown with its answer in the instructions.
    Example,
}

/// A mesh the HITs show.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MeshEntry {
    /// Relative to the HIT folder, with `/` separators.
    pub path: String,
    pub sha256: String,
    pub vertices: usize,
    /// The size caption drawn on its images, when its units were known.
    pub size_text: Option<String>,
    /// Its up axis (screen up in its images).
    #[serde(default = "y_up")]
    pub up: [f32; 3],
}

fn y_up() -> [f32; 3] {
    [0.0, 1.0, 0.0]
}

/// One image.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImageEntry {
    /// Opaque id (it does not reveal the role); the file is `public/img/{id}.png`.
    pub id: String,
    pub mesh: usize,
    /// The vertex marked A and the one marked B (canonical numbering).
    pub a: u32,
    pub b: u32,
    /// The two view directions (indices into `views::directions`).
    pub views: [usize; 2],
    pub role: Role,
    /// The correct answer, for every role but `pair`.
    pub answer: Option<Answer>,
    /// Where A and B landed in each view, in image pixels (filled in when drawn).
    #[serde(default)]
    pub markers: Option<[[MarkerSpot; 2]; 2]>,
}

/// One HIT: its images, slot by slot (slot 1 is the form field `q01`).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct HitEntry {
    pub id: String,
    pub items: Vec<usize>,
}

/// The settings the HITs were made with.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Settings {
    pub per_hit: usize,
    pub controls: usize,
    pub min_controls_right: usize,
    pub qualification_items: usize,
    pub min_qualification_right: usize,
    pub seed: u64,
    pub view_px: u32,
}

/// The whole manifest.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    pub format: String,
    pub version: u32,
    pub modality: String,
    /// The URL `public/` is served from (images are `{base_url}img/{id}.png`), if given.
    pub base_url: Option<String>,
    pub settings: Settings,
    pub meshes: Vec<MeshEntry>,
    pub images: Vec<ImageEntry>,
    pub qualification: HitEntry,
    pub examples: Vec<usize>,
    pub hits: Vec<HitEntry>,
}

/// Why a manifest cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ManifestError {
    #[error("not a HIT manifest: {0}")]
    Json(#[from] serde_json::Error),
    #[error("not a tactile HIT manifest (format `{0}`)")]
    Format(String),
    #[error(
        "manifest version {found}, but this tactile reads version {VERSION}: remake the HITs or use a matching tactile"
    )]
    Version { found: u32 },
    #[error("the manifest is inconsistent: {0}")]
    Inconsistent(String),
}

impl Manifest {
    /// The public URL (or relative path) of an image.
    pub fn image_url(&self, image: usize) -> String {
        format!(
            "{}img/{}.png",
            self.base_url.as_deref().unwrap_or(""),
            self.images[image].id
        )
    }

    /// Reads and checks a manifest.
    pub fn from_json(bytes: &[u8]) -> Result<Manifest, ManifestError> {
        let v: serde_json::Value = serde_json::from_slice(bytes)?;
        let format = v["format"].as_str().unwrap_or_default().to_string();
        if format != FORMAT {
            return Err(ManifestError::Format(format));
        }
        let found = v["version"].as_u64().unwrap_or(0) as u32;
        if found != VERSION {
            return Err(ManifestError::Version { found });
        }
        let m: Manifest = serde_json::from_value(v)?;
        m.check()?;
        Ok(m)
    }

    /// Checks indices and answers.
    pub fn check(&self) -> Result<(), ManifestError> {
        let bad = |s: String| Err(ManifestError::Inconsistent(s));
        for (i, im) in self.images.iter().enumerate() {
            let Some(m) = self.meshes.get(im.mesh) else {
                return bad(format!("image {i} names mesh {}", im.mesh));
            };
            if im.a as usize >= m.vertices || im.b as usize >= m.vertices || im.a == im.b {
                return bad(format!("image {i} has vertices {} and {}", im.a, im.b));
            }
            if (im.role == Role::Pair) != im.answer.is_none() {
                return bad(format!("image {i}: only pairs have no known answer"));
            }
        }
        for h in self.hits.iter().chain([&self.qualification]) {
            if let Some(&i) = h.items.iter().find(|&&i| i >= self.images.len()) {
                return bad(format!("HIT {} names image {i}", h.id));
            }
        }
        Ok(())
    }

    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("manifest serializes");
        s.push('\n');
        s
    }
}
