//! Papercraft nets (paper section 7.1): a mesh and its per-vertex saliency become printable pages
//! of islands, one paper stock per saliency cluster, sturdier paper where hands go.
//!
//! The stages, one module each, in pipeline order ([`pipeline::papercraft`] runs them all):
//! - [`gluing`]: the dual graph: which face sides glue to which, fold angles;
//! - [`weights`]: the spanning-forest edge weights (dihedral angle and length);
//! - [`islands`]: islands per saliency cluster, grown as a spanning forest with every join
//!   checked for overlaps and page size, laid out by [`flatten`] (rigid, congruent triangles);
//! - [`overlap`]: the exact separating-axis overlap test between faces and tabs;
//! - [`tabs`]: one trapezoid glue tab per cut edge (or both, or none), shrunk to avoid
//!   overlaps; [`split`] cuts islands whose tabs cannot fit, or that are larger than a page;
//! - [`merge`]: islands and branches glued back onto neighbours wherever the exact checks of
//!   faces, tabs and page still pass;
//! - [`layout`]: islands rotated and packed onto pages per stock;
//! - [`labels`] and [`outline`]: edge numbers, island ids and cut loops;
//! - [`drawing`]: the neutral result (polylines and texts with roles) that writers serialize.
//! - [`stocks`]: paper stocks and which cluster gets which.

pub mod drawing;
pub mod flatten;
pub mod geom;
pub mod gluing;
pub mod islands;
pub mod labels;
pub mod layout;
pub mod merge;
pub mod outline;
pub mod overlap;
pub mod pipeline;
pub mod split;
pub mod stocks;
pub mod tabs;
pub mod weights;

pub use drawing::{Drawing, Page, Polyline, Role, Text};
pub use layout::PageSpec;
pub use pipeline::{
    Papercraft, PapercraftError, PapercraftOptions, PapercraftReport, Piece, PieceKind, Scale,
    SearchOptions, papercraft,
};
pub use stocks::{Stock, StockError, StockSet, default_stocks, parse_stocks, read_stocks};
pub use tabs::{TabMode, TabOptions};
