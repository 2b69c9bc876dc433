//! SVG pages for a papercraft [`Drawing`]: one document per page, sized in millimetres, written
//! with the `svg` crate. The writer only serializes; every position comes from the drawing.
//!
//! Styles (builder conventions, as Pepakura and Blender's add-on): cut lines solid black; mountain
//! folds dash-dot; valley folds dashed; folds flatter than [`SvgOptions::hide_folds_below_deg`]
//! (default 0.5 degrees) are not drawn at all; tabs are filled with a light tint of the stock's
//! colour; numbers and island ids in a sans-serif face; a legend names the stock and the page.
//! Lines are grouped by role in `<g>` elements with ids (`tabs`, `folds`, `cuts`, `labels`,
//! `legend`), so a cutting plotter's software can pick the cut layer alone.

use std::io::Write;
use svg::Document;
use svg::node::element::{Group, Path, Rectangle, Style, Text as SvgText};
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

fn path_data(lines: &[&Polyline]) -> String {
    let mut d = String::new();
    for l in lines {
        for (i, p) in l.points.iter().enumerate() {
            if !d.is_empty() {
                d.push(' ');
            }
            d.push(if i == 0 { 'M' } else { 'L' });
            push_num(&mut d, p[0]);
            d.push(',');
            push_num(&mut d, p[1]);
        }
        if l.closed {
            d.push_str(" Z");
        }
    }
    d
}

/// The tab fill: the stock's colour `#rrggbb` mixed half and half with a light grey, so tabs
/// show on every stock, white ones included.
fn tint(color: &str) -> String {
    let c = |i: usize| u8::from_str_radix(&color[i..i + 2], 16).unwrap_or(0xe8) as f64;
    let m = |v: f64| (0.5 * v + 0.5 * 216.0).round() as u8;
    format!("#{:02x}{:02x}{:02x}", m(c(1)), m(c(3)), m(c(5)))
}

/// The SVG document of one page.
pub fn page_document(page: &Page, title: &str, options: &SvgOptions) -> Document {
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
    let mut doc = Document::new()
        .set("width", format!("{}mm", num(w)))
        .set("height", format!("{}mm", num(h)))
        .set("viewBox", format!("0 0 {} {}", num(w), num(h)))
        .add(svg::node::element::Title::new(format!(
            "{}{} page {} of {}",
            if title.is_empty() {
                String::new()
            } else {
                format!("{title}: ")
            },
            page.stock_name,
            page.number,
            page.of
        )))
        .add(Style::new(css));
    let by =
        |role: Role| -> Vec<&Polyline> { page.lines.iter().filter(|l| l.role == role).collect() };
    let tabs = by(Role::Tab);
    if !tabs.is_empty() {
        doc = doc.add(
            Group::new()
                .set("id", "tabs")
                .add(Path::new().set("class", "tab").set("d", path_data(&tabs))),
        );
    }
    let visible = |l: &&Polyline| {
        l.fold_deg
            .is_none_or(|d| d.abs() >= options.hide_folds_below_deg)
    };
    let mut folds = Group::new().set("id", "folds");
    for (role, class) in [(Role::Mountain, "mountain"), (Role::Valley, "valley")] {
        let lines: Vec<&Polyline> = by(role).into_iter().filter(visible).collect();
        if !lines.is_empty() {
            folds = folds.add(Path::new().set("class", class).set("d", path_data(&lines)));
        }
    }
    doc = doc.add(folds);
    let cuts = by(Role::Cut);
    doc = doc.add(
        Group::new()
            .set("id", "cuts")
            .add(Path::new().set("class", "cut").set("d", path_data(&cuts))),
    );
    let mut labels = Group::new().set("id", "labels");
    let mut legend = Group::new().set("id", "legend");
    for t in &page.texts {
        let mut e = SvgText::new(t.text.clone())
            .set("x", num(t.at[0]))
            .set("y", num(t.at[1]))
            .set("font-size", num(t.size_mm));
        if t.angle_deg.abs() > 1e-9 {
            e = e.set(
                "transform",
                format!(
                    "rotate({} {} {})",
                    num(t.angle_deg),
                    num(t.at[0]),
                    num(t.at[1])
                ),
            );
        }
        match t.role {
            Role::IslandId => labels = labels.add(e.set("class", "island-id")),
            Role::Legend => legend = legend.add(e.set("class", "legend")),
            _ => labels = labels.add(e),
        }
    }
    for l in by(Role::Legend) {
        legend = legend.add(
            Path::new()
                .set("class", "legend-line")
                .set("d", path_data(&[l])),
        );
    }
    // The stock swatch left of the legend text.
    if page.stock_color.len() == 7 {
        let first = page.texts.iter().find(|t| t.role == Role::Legend);
        let (x, y) = first.map_or((10.0, h - 10.0), |t| (t.at[0] - 10.0, t.at[1]));
        legend = legend.add(
            Rectangle::new()
                .set("x", num(x))
                .set("y", num(y - 3.5))
                .set("width", 8)
                .set("height", 6)
                .set("fill", page.stock_color.clone())
                .set("stroke", "#000")
                .set("stroke-width", 0.2),
        );
    }
    doc.add(labels).add(legend)
}

/// Writes one page as SVG.
pub fn write_page(
    w: impl Write,
    page: &Page,
    title: &str,
    options: &SvgOptions,
) -> std::io::Result<()> {
    let mut w = w;
    svg::write(&mut w, &page_document(page, title, options))?;
    w.write_all(b"\n")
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
