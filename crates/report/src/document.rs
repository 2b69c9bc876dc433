//! The report as neutral data: a title, sections, and blocks inside them. Any command can build
//! one (saliency and material suggestions here; `tactile print` parts and `tactile papercraft`
//! pages add their own sections) and [`crate::write_html`] turns it into one self-contained file.

/// An image carried inside the report.
#[derive(Clone, Debug, PartialEq)]
pub struct Embedded {
    pub mime: Mime,
    pub bytes: Vec<u8>,
    /// Alternative text for readers that cannot see it.
    pub alt: String,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mime {
    Png,
    Svg,
}

impl Mime {
    pub fn as_str(self) -> &'static str {
        match self {
            Mime::Png => "image/png",
            Mime::Svg => "image/svg+xml",
        }
    }
}

impl Embedded {
    pub fn png(bytes: Vec<u8>, alt: impl Into<String>) -> Embedded {
        Embedded {
            mime: Mime::Png,
            bytes,
            alt: alt.into(),
        }
    }

    pub fn svg(text: impl Into<String>, alt: impl Into<String>) -> Embedded {
        Embedded {
            mime: Mime::Svg,
            bytes: text.into().into_bytes(),
            alt: alt.into(),
        }
    }
}

/// An image with a caption.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    pub image: Embedded,
    pub caption: String,
}

/// A table cell.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    Text(String),
    /// A number shown with `decimals` decimals and an optional unit; right-aligned.
    Number {
        value: f64,
        decimals: usize,
        unit: &'static str,
    },
    /// A colour chip (sRGB) before a label.
    Swatch {
        color: [u8; 3],
        label: String,
    },
    /// Not known; the text says why (shown greyed, for example "-" or "needs a closed mesh").
    Missing(String),
}

impl Cell {
    pub fn text(s: impl Into<String>) -> Cell {
        Cell::Text(s.into())
    }

    pub fn number(value: f64, decimals: usize, unit: &'static str) -> Cell {
        Cell::Number {
            value,
            decimals,
            unit,
        }
    }
}

/// A table with a header row.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Table {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<Cell>>,
    /// Shown under the table (notes on columns, sources).
    pub caption: Option<String>,
}

/// One bar of a chart: a value over the interval [lo, hi) of the x axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Bar {
    pub lo: f64,
    pub hi: f64,
    pub value: f64,
    /// sRGB fill.
    pub color: [u8; 3],
}

/// A bar chart over a numeric x axis, drawn as inline SVG (a histogram, per-page areas).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct BarChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub bars: Vec<Bar>,
}

/// A card for one made thing: a printed part, a papercraft page, a material cluster.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Part {
    pub title: String,
    pub thumbnail: Option<Embedded>,
    /// Label and value pairs shown under the title.
    pub fields: Vec<(String, String)>,
    /// A file beside the report this card describes (a relative path, linked, never loaded).
    pub file: Option<String>,
}

/// The content of a section, in order.
#[derive(Clone, Debug, PartialEq)]
pub enum Block {
    Paragraph(String),
    /// A highlighted remark (a missing input, an assumption).
    Note(String),
    Figures(Vec<Figure>),
    Table(Table),
    KeyValues(Vec<(String, String)>),
    Chart(BarChart),
    /// Cards with thumbnails: parts, pages.
    Parts(Vec<Part>),
}

#[derive(Clone, Debug, PartialEq, Default)]
pub struct Section {
    pub title: String,
    pub blocks: Vec<Block>,
}

impl Section {
    pub fn new(title: impl Into<String>) -> Section {
        Section {
            title: title.into(),
            blocks: Vec::new(),
        }
    }

    pub fn with(mut self, block: Block) -> Section {
        self.blocks.push(block);
        self
    }
}

/// A whole report.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Report {
    pub title: String,
    pub subtitle: Option<String>,
    pub sections: Vec<Section>,
    /// Shown at the bottom (tool version, date).
    pub footer: Option<String>,
}

impl Report {
    pub fn new(title: impl Into<String>) -> Report {
        Report {
            title: title.into(),
            ..Report::default()
        }
    }

    /// Appends a section.
    pub fn push(&mut self, section: Section) -> &mut Report {
        self.sections.push(section);
        self
    }
}
