//! SVG pages for a papercraft [`Drawing`]: one document per page, sized in millimetres. The
//! writer only serializes; every position comes from the drawing. It writes the text straight
//! into one buffer, in the form the `svg` crate's writer gives (attributes sorted by name, each
//! element on a line of its own, `&`, `<` and `>` escaped): building the crate's tree of
//! elements and attribute maps took most of the writer's time and allocations. The tests read
//! the pages back with the crate's parser.
//!
//! Styles (builder conventions, as Pepakura and Blender's add-on): cut lines solid black; mountain
//! folds dash-dot; valley folds dashed; folds flatter than [`SvgOptions::hide_folds_below_deg`]
//! (default 0.5 degrees) are not drawn at all; tabs are filled with a light tint of the stock's
//! colour; numbers and island ids in a sans-serif face; a legend names the stock and the page.
//! Lines are grouped by role in `<g>` elements with ids (`tabs`, `folds`, `cuts`, `labels`,
//! `legend`), so a cutting plotter's software can pick the cut layer alone.

use rayon::prelude::*;
use std::io::Write;
use unfold::drawing::{Drawing, Page, Polyline, Role};

/// Settings for [`write_page`].
#[derive(Clone, Debug, PartialEq)]
pub struct SvgOptions {
    /// Folds with an angle below this (degrees) are hidden. Default 0.5.
    pub hide_folds_below_deg: f64,
    /// Line widths, mm. Defaults 0.25 (cut) and 0.2 (folds).
    pub cut_width_mm: f64,
    pub fold_width_mm: f64,
}

impl Default for SvgOptions {
    fn default() -> Self {
        SvgOptions {
            hide_folds_below_deg: 0.5,
            cut_width_mm: 0.25,
            fold_width_mm: 0.2,
        }
    }
}

fn num(x: f64) -> String {
    let mut s = String::new();
    push_num(&mut s, x);
    s
}

/// Appends `x` to three decimals, trailing zeros and a bare `-0` dropped: the text of
/// `format!("{x:.3}")` trimmed, without the formatting machinery (number text is most of the
/// writer's time). Values whose thousandths sit within 1e-6 of a tie, or that are huge or not
/// finite, go through `format!` so the rounding is always the exact one.
fn push_num(d: &mut String, x: f64) {
    let y = x * 1000.0;
    let frac = (y - y.trunc()).abs();
    if !y.is_finite() || y.abs() >= 1e15 || (frac - 0.5).abs() < 1e-6 {
        let s = format!("{x:.3}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        d.push_str(if s == "-0" { "0" } else { s });
        return;
    }
    let k = y.round() as i64;
    if k == 0 {
        d.push('0');
        return;
    }
    if k < 0 {
        d.push('-');
    }
    let k = k.unsigned_abs();
    let (mut int, fr) = (k / 1000, k % 1000);
    // Digits by hand, as the formatter would write them.
    let mut buf = [0u8; 20];
    let mut at = buf.len();
    loop {
        at -= 1;
        buf[at] = b'0' + (int % 10) as u8;
        int /= 10;
        if int == 0 {
            break;
        }
    }
    for &c in &buf[at..] {
        d.push(c as char);
    }
    if fr != 0 {
        d.push('.');
        let digits = [fr / 100, fr / 10 % 10, fr % 10];
        let last = if fr % 100 == 0 {
            1
        } else if fr % 10 == 0 {
            2
        } else {
            3
        };
        for &x in &digits[..last] {
            d.push((b'0' + x as u8) as char);
        }
    }
}

/// Appends the path data of `lines` (numbers only: nothing to escape).
fn push_path_data(d: &mut String, lines: &[&Polyline]) {
    let start = d.len();
    for l in lines {
        for (i, p) in l.points.iter().enumerate() {
            if d.len() > start {
                d.push(' ');
            }
            d.push(if i == 0 { 'M' } else { 'L' });
            push_num(d, p[0]);
            d.push(',');
            push_num(d, p[1]);
        }
        if l.closed {
            d.push_str(" Z");
        }
    }
}

/// The tab fill: the stock's colour `#rrggbb` mixed half and half with a light grey, so tabs
/// show on every stock, white ones included.
fn tint(color: &str) -> String {
    let c = |i: usize| u8::from_str_radix(&color[i..i + 2], 16).unwrap_or(0xe8) as f64;
    let m = |v: f64| (0.5 * v + 0.5 * 216.0).round() as u8;
    format!("#{:02x}{:02x}{:02x}", m(c(1)), m(c(3)), m(c(5)))
}

/// Characters XML text and attribute values escape (as the `svg` crate's writer does: quotes
/// never occur in what is written here).
fn push_escaped(d: &mut String, text: &str) {
    for c in text.chars() {
        match c {
            '&' => d.push_str("&amp;"),
            '<' => d.push_str("&lt;"),
            '>' => d.push_str("&gt;"),
            _ => d.push(c),
        }
    }
}

/// An element's start tag with its attributes (name, value), which must come sorted by name:
/// the form the `svg` crate writes, so pages stay byte for byte what they were when it wrote
/// them.
fn push_open(d: &mut String, tag: &str, attrs: &[(&str, &str)]) {
    debug_assert!(
        attrs.windows(2).all(|w| w[0].0 < w[1].0),
        "attributes sorted"
    );
    d.push('<');
    d.push_str(tag);
    for (name, value) in attrs {
        d.push(' ');
        d.push_str(name);
        d.push_str("=\"");
        push_escaped(d, value);
        d.push('"');
    }
}

/// A `<path>` with a class and path data, on a line of its own.
fn push_path(d: &mut String, class: &str, lines: &[&Polyline]) {
    d.push_str("\n<path class=\"");
    push_escaped(d, class);
    d.push_str("\" d=\"");
    push_path_data(d, lines);
    d.push_str("\"/>");
}

/// A group `<g id=..>` whose children `body` writes (each on a line of its own), or an empty
/// `<g id=../>` when it writes nothing.
fn push_group(d: &mut String, id: &str, body: impl FnOnce(&mut String)) {
    d.push('\n');
    push_open(d, "g", &[("id", id)]);
    d.push('>');
    let open = d.len();
    body(d);
    if d.len() == open {
        d.pop();
        d.push_str("/>");
    } else {
        d.push_str("\n</g>");
    }
}

/// A `<text>` element: attributes sorted by name (class, font-size, transform, x, y), the
/// text on a line of its own. Numbers go straight into the page (nothing in them to escape).
fn push_text(d: &mut String, t: &unfold::drawing::Text, class: Option<&str>) {
    let attr = |d: &mut String, name: &str, x: f64| {
        d.push(' ');
        d.push_str(name);
        d.push_str("=\"");
        push_num(d, x);
        d.push('"');
    };
    d.push_str("\n<text");
    if let Some(c) = class {
        d.push_str(" class=\"");
        push_escaped(d, c);
        d.push('"');
    }
    attr(d, "font-size", t.size_mm);
    if t.angle_deg.abs() > 1e-9 {
        d.push_str(" transform=\"rotate(");
        for (k, x) in [t.angle_deg, t.at[0], t.at[1]].into_iter().enumerate() {
            if k > 0 {
                d.push(' ');
            }
            push_num(d, x);
        }
        d.push_str(")\"");
    }
    attr(d, "x", t.at[0]);
    attr(d, "y", t.at[1]);
    d.push_str(">\n");
    push_escaped(d, &t.text);
    d.push_str("\n</text>");
}

/// The SVG text of one page (see the module docs), without the final newline.
pub fn page_svg(page: &Page, title: &str, options: &SvgOptions) -> String {
    let css = format!(
        ".cut{{fill:none;stroke:#000;stroke-width:{cw};stroke-linejoin:round}}\
         .mountain{{fill:none;stroke:#b03a2e;stroke-width:{fw};stroke-dasharray:3,0.8,0.6,0.8}}\
         .valley{{fill:none;stroke:#2e5cb0;stroke-width:{fw};stroke-dasharray:1.6,1}}\
         .tab{{fill:{tab};stroke:none}}\
         .legend-line{{fill:none;stroke:#000;stroke-width:0.3}}\
         text{{font-family:'DejaVu Sans',Arial,Helvetica,sans-serif;text-anchor:middle;fill:#222}}\
         .island-id{{font-weight:bold;fill:#777}}\
         .legend{{text-anchor:start}}",
        cw = num(options.cut_width_mm),
        fw = num(options.fold_width_mm),
        tab = if page.stock_color.len() == 7 {
            tint(&page.stock_color)
        } else {
            "#eeeeee".into()
        },
    );
    let (w, h) = (page.width_mm, page.height_mm);
    // About 40 bytes per line point and text: one allocation for the page.
    let points: usize = page.lines.iter().map(|l| l.points.len()).sum();
    let mut d = String::with_capacity(1024 + 24 * points + 120 * page.texts.len());
    push_open(
        &mut d,
        "svg",
        &[
            ("height", &format!("{}mm", num(h))),
            ("viewBox", &format!("0 0 {} {}", num(w), num(h))),
            ("width", &format!("{}mm", num(w))),
            ("xmlns", "http://www.w3.org/2000/svg"),
        ],
    );
    d.push_str(">\n<title>");
    if !title.is_empty() {
        push_escaped(&mut d, title);
        d.push_str(": ");
    }
    push_escaped(
        &mut d,
        &format!("{} page {} of {}", page.stock_name, page.number, page.of),
    );
    d.push_str("</title>\n<style>\n");
    push_escaped(&mut d, &css);
    d.push_str("\n</style>");
    let by =
        |role: Role| -> Vec<&Polyline> { page.lines.iter().filter(|l| l.role == role).collect() };
    let tabs = by(Role::Tab);
    if !tabs.is_empty() {
        push_group(&mut d, "tabs", |d| push_path(d, "tab", &tabs));
    }
    let visible = |l: &&Polyline| {
        l.fold_deg
            .is_none_or(|deg| deg.abs() >= options.hide_folds_below_deg)
    };
    push_group(&mut d, "folds", |d| {
        for (role, class) in [(Role::Mountain, "mountain"), (Role::Valley, "valley")] {
            let lines: Vec<&Polyline> = by(role).into_iter().filter(visible).collect();
            if !lines.is_empty() {
                push_path(d, class, &lines);
            }
        }
    });
    push_group(&mut d, "cuts", |d| push_path(d, "cut", &by(Role::Cut)));
    push_group(&mut d, "labels", |d| {
        for t in page.texts.iter().filter(|t| t.role != Role::Legend) {
            push_text(d, t, (t.role == Role::IslandId).then_some("island-id"));
        }
    });
    push_group(&mut d, "legend", |d| {
        for t in page.texts.iter().filter(|t| t.role == Role::Legend) {
            push_text(d, t, Some("legend"));
        }
        for l in by(Role::Legend) {
            push_path(d, "legend-line", &[l]);
        }
        // The stock swatch left of the legend text.
        if page.stock_color.len() == 7 {
            let first = page.texts.iter().find(|t| t.role == Role::Legend);
            let (x, y) = first.map_or((10.0, h - 10.0), |t| (t.at[0] - 10.0, t.at[1]));
            d.push('\n');
            push_open(
                d,
                "rect",
                &[
                    ("fill", &page.stock_color),
                    ("height", "6"),
                    ("stroke", "#000"),
                    ("stroke-width", "0.2"),
                    ("width", "8"),
                    ("x", &num(x)),
                    ("y", &num(y - 3.5)),
                ],
            );
            d.push_str("/>");
        }
    });
    d.push_str("\n</svg>");
    d
}

/// Writes one page as SVG.
pub fn write_page(
    mut w: impl Write,
    page: &Page,
    title: &str,
    options: &SvgOptions,
) -> std::io::Result<()> {
    w.write_all(page_svg(page, title, options).as_bytes())?;
    w.write_all(b"\n")
}

/// Every page as SVG bytes (what [`write_page`] writes), in page order; the pages are written in
/// parallel.
pub fn write_pages(pages: &[Page], title: &str, options: &SvgOptions) -> Vec<Vec<u8>> {
    pages
        .par_iter()
        .map(|page| {
            let mut text = page_svg(page, title, options);
            text.push('\n');
            text.into_bytes()
        })
        .collect()
}

/// The file name of each page: `NN-<stock>-<k>.svg`, pages numbered in drawing order, the stock
/// name made file-safe and `k` the page number within the stock.
pub fn page_file_names(drawing: &Drawing) -> Vec<String> {
    drawing
        .pages
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let slug: String = p
                .stock_name
                .chars()
                .map(|c| {
                    if c.is_ascii_alphanumeric() {
                        c.to_ascii_lowercase()
                    } else {
                        '-'
                    }
                })
                .collect();
            let slug = slug
                .split('-')
                .filter(|s| !s.is_empty())
                .collect::<Vec<_>>()
                .join("-");
            format!("{:02}-{}-{}.svg", i + 1, slug, p.number)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn numbers_read_as_format_writes_them() {
        let mut x = -1234.5678f64;
        while x < 1234.5678 {
            let want = format!("{x:.3}");
            let want = want.trim_end_matches('0').trim_end_matches('.');
            let want = if want == "-0" { "0" } else { want };
            assert_eq!(super::num(x), want, "{x}");
            x += 0.007_313;
        }
        for x in [
            0.0,
            -0.0,
            0.0005,
            -0.0005,
            0.0015,
            2.5,
            1e-9,
            -1e-9,
            1e20,
            f64::NAN,
        ] {
            let want = format!("{x:.3}");
            let want = want.trim_end_matches('0').trim_end_matches('.');
            let want = if want == "-0" { "0" } else { want };
            assert_eq!(super::num(x), want, "{x}");
        }
    }

    use super::*;
    use unfold::drawing::{Page, Polyline, Text};

    fn page() -> Page {
        let line = |role, points: Vec<[f64; 2]>, closed, fold_deg| Polyline {
            role,
            points,
            closed,
            fold_deg,
        };
        Page {
            width_mm: 100.0,
            height_mm: 80.0,
            stock: 1,
            stock_name: "120 gsm paper".into(),
            stock_color: "#f2f2f2".into(),
            number: 1,
            of: 2,
            lines: vec![
                line(
                    Role::Cut,
                    vec![[10.0, 10.0], [50.0, 10.0], [30.0, 40.0]],
                    true,
                    None,
                ),
                line(
                    Role::Tab,
                    vec![[10.0, 10.0], [50.0, 10.0], [45.0, 5.0], [15.0, 5.0]],
                    true,
                    None,
                ),
                line(
                    Role::Mountain,
                    vec![[10.0, 10.0], [30.0, 40.0]],
                    false,
                    Some(30.0),
                ),
                line(
                    Role::Valley,
                    vec![[50.0, 10.0], [30.0, 40.0]],
                    false,
                    Some(-12.5),
                ),
                line(
                    Role::Mountain,
                    vec![[20.0, 20.0], [40.0, 20.0]],
                    false,
                    Some(0.2),
                ),
            ],
            texts: vec![
                Text {
                    role: Role::Number,
                    text: "12".into(),
                    at: [30.0, 8.0],
                    angle_deg: 180.0,
                    size_mm: 2.5,
                    side: Some(3),
                },
                Text {
                    role: Role::IslandId,
                    text: "A".into(),
                    at: [30.0, 25.0],
                    angle_deg: 0.0,
                    size_mm: 6.0,
                    side: None,
                },
                Text {
                    role: Role::Legend,
                    text: "model <1> & co · 120 gsm paper".into(),
                    at: [20.0, 75.0],
                    angle_deg: 0.0,
                    size_mm: 3.0,
                    side: None,
                },
            ],
        }
    }

    #[test]
    fn page_matches_the_golden_file() {
        let mut out = Vec::new();
        write_page(&mut out, &page(), "test", &SvgOptions::default()).unwrap();
        let got = String::from_utf8(out).unwrap();
        let golden = include_str!("../tests/golden/page.svg");
        if got != golden {
            let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/page.svg.new");
            std::fs::write(path, &got).unwrap();
            panic!("SVG differs from tests/golden/page.svg; the new output is in {path}");
        }
        // Sizes in mm, flat fold hidden, text escaped.
        assert!(got.contains("width=\"100mm\"") && got.contains("viewBox=\"0 0 100 80\""));
        assert!(!got.contains("M20,20"));
        assert!(got.contains("&lt;1&gt; &amp; co"));
    }

    #[test]
    fn pages_read_back_with_the_svg_parser() {
        use svg::parser::Event;
        let text = page_svg(&page(), "test <1>", &SvgOptions::default());
        let (mut open, mut texts, mut paths) = (Vec::new(), 0, 0);
        for event in svg::read(&text).unwrap() {
            match event {
                Event::Tag(name, kind, attrs) => {
                    use svg::node::element::tag::Type;
                    match kind {
                        Type::Start => open.push(name.to_string()),
                        Type::End => assert_eq!(open.pop().as_deref(), Some(name)),
                        Type::Empty => {}
                    }
                    texts += usize::from(name == "text" && kind != Type::End);
                    paths += usize::from(name == "path");
                    if name == "path" {
                        assert!(attrs.contains_key("class") && attrs.contains_key("d"));
                    }
                }
                Event::Error(e) => panic!("{e}"),
                _ => {}
            }
        }
        assert!(open.is_empty(), "unclosed {open:?}");
        // Two labels and a legend; tab, mountain, valley and cut paths (the flat fold hidden).
        assert_eq!((texts, paths), (3, 4));
    }

    #[test]
    fn pages_written_in_parallel_are_the_pages_written_one_by_one() {
        let pages = vec![
            page(),
            Page {
                number: 2,
                ..page()
            },
            page(),
        ];
        let all = write_pages(&pages, "test", &SvgOptions::default());
        for (p, bytes) in pages.iter().zip(&all) {
            let mut one = Vec::new();
            write_page(&mut one, p, "test", &SvgOptions::default()).unwrap();
            assert_eq!(&one, bytes);
        }
        assert_eq!(all.len(), 3);
    }

    #[test]
    fn file_names_name_the_stock_and_page() {
        let d = Drawing {
            title: String::new(),
            pages: vec![
                page(),
                Page {
                    number: 2,
                    ..page()
                },
            ],
        };
        assert_eq!(
            page_file_names(&d),
            vec!["01-120-gsm-paper-1.svg", "02-120-gsm-paper-2.svg"]
        );
    }
}
