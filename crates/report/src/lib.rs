//! Reports a maker can open anywhere: one self-contained HTML file (styles inline, images as
//! base64 data URIs, no scripts, no network) built from a generic document model.
//!
//! - [`document`]: the model: a [`Report`] of [`Section`]s holding [`Block`]s (paragraphs,
//!   notes, figures, tables, key-value metadata, bar charts, and part or page cards with
//!   thumbnails). Any command builds one: `tactile report` here, and `tactile print` (parts) and
//!   `tactile papercraft` (pages, with SVG thumbnails) beside their outputs.
//! - [`html`]: the writer ([`write_html`]).
//! - [`chart`]: bar charts as inline SVG.
//! - [`materials`]: material and paper-stock profiles (TOML) and the cluster assignment.
//! - [`suggestion`]: the material-suggestion report from saliency, clusters and a profile.
//!
//! A command that makes things writes its own report beside its outputs like this:
//!
//! ```
//! use report::*;
//! let mut r = Report::new("Print: mug");
//! r.push(Section::new("Parts").with(Block::Parts(vec![Part {
//!     title: "Part 1: TPU 85A".into(),
//!     thumbnail: Some(Embedded::svg("<svg xmlns='http://www.w3.org/2000/svg' width='10' height='10'/>", "part 1")),
//!     fields: vec![("volume".into(), "12.3 cm³".into()), ("mass".into(), "14.8 g".into())],
//!     file: Some("mug_part1.stl".into()),
//! }])));
//! r.push(Section::new("Settings").with(Block::KeyValues(vec![("voxel".into(), "0.5 mm".into())])));
//! let mut html = Vec::new();
//! write_html(&mut html, &r).unwrap();
//! assert!(String::from_utf8(html).unwrap().contains("mug_part1.stl"));
//! ```

pub mod chart;
pub mod document;
pub mod html;
pub mod materials;
pub mod suggestion;

pub use document::{
    Bar, BarChart, Block, Cell, Embedded, Figure, Mime, Part, Report, Section, Table,
};
pub use html::write_html;
pub use materials::{Material, MaterialKind, MaterialSet, parse_materials};
pub use suggestion::{
    MeshInfo, ModelInfo, SaliencyInput, SuggestionOptions, confidence_section, histogram_section,
    material_report, model_section, png_figure, saliency_section, value_label,
};

/// Why a report could not be built. Each variant says how to fix the input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReportError {
    #[error("material profile: {0}")]
    Materials(String),
    #[error(
        "{clusters} clusters but the material profile `{set}` lists only {materials}: use --clusters {materials} or fewer, or a profile with more materials"
    )]
    TooManyClusters {
        clusters: usize,
        materials: usize,
        set: String,
    },
    #[error(transparent)]
    Render(#[from] render::RenderError),
}
