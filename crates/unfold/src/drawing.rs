//! The neutral drawing: what goes on each page, as polylines and texts with roles. Writers (SVG,
//! PDF, a cutter's format) only serialize it.
//!
//! Coordinates are page millimetres with the origin at the top-left corner and y pointing down
//! (as SVG and PDF viewers show a page); the printed side of every face is its outside.

/// What a line or text is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Cut along it (island outlines, tab outlines).
    Cut,
    /// Fold away from the printed side (a convex edge of the model).
    Mountain,
    /// Fold towards the printed side (a concave edge).
    Valley,
    /// A glue tab's area (filled).
    Tab,
    /// An edge number: both sides of a cut edge carry the same one.
    Number,
    /// An island's short id.
    IslandId,
    /// Page legend: stock, page number, scale bar.
    Legend,
}

/// A polyline or polygon.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Polyline {
    pub role: Role,
    pub points: Vec<[f64; 2]>,
    pub closed: bool,
    /// For folds: the fold angle in degrees (0 flat; positive mountain, negative valley).
    pub fold_deg: Option<f64>,
}

/// A line of text.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Text {
    pub role: Role,
    pub text: String,
    /// The middle of the text's baseline.
    pub at: [f64; 2],
    /// Rotation in degrees, clockwise on the page (the SVG convention).
    pub angle_deg: f64,
    /// Font size (em), mm.
    pub size_mm: f64,
    /// For edge numbers: the half-edge (face side) this label sits on.
    pub side: Option<u32>,
}

/// One sheet.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Page {
    pub width_mm: f64,
    pub height_mm: f64,
    /// Index into the stock list, and the stock's name.
    pub stock: usize,
    pub stock_name: String,
    /// The stock's colour (`#rrggbb`), for tab tints and the legend swatch.
    pub stock_color: String,
    /// 1-based page number within its stock, and that stock's page count.
    pub number: usize,
    pub of: usize,
    pub lines: Vec<Polyline>,
    pub texts: Vec<Text>,
}

/// All pages, stock by stock from flimsiest to sturdiest.
#[derive(Clone, Debug, PartialEq, Default, serde::Serialize)]
pub struct Drawing {
    pub title: String,
    pub pages: Vec<Page>,
}
