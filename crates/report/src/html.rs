//! One self-contained HTML file: styles inline, images as base64 data URIs, no scripts, no
//! fonts or anything else fetched. A Content-Security-Policy forbids every network load, so a
//! report stays the same offline, in a mail attachment or years later.

use crate::chart::bar_chart_svg;
use crate::document::{Block, Cell, Embedded, Part, Report, Table};
use base64::Engine;
use std::io::{self, Write};

/// Escapes text for HTML element content and attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// A `data:` URI for an embedded image.
pub fn data_uri(e: &Embedded) -> String {
    format!(
        "data:{};base64,{}",
        e.mime.as_str(),
        base64::engine::general_purpose::STANDARD.encode(&e.bytes)
    )
}

const STYLE: &str = r#"
:root { color-scheme: light; --ink: #1d1d22; --muted: #62626b; --line: #dcdce2; --card: #f6f6f8; --accent: #2a788e; }
* { box-sizing: border-box; }
body { margin: 0; font: 15px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif; color: var(--ink); background: #fff; }
main { max-width: 1180px; margin: 0 auto; padding: 28px 28px 48px; }
header h1 { margin: 0 0 4px; font-size: 26px; }
header p { margin: 0; color: var(--muted); }
nav { margin: 14px 0 6px; font-size: 13px; }
nav a { color: var(--accent); margin-right: 14px; text-decoration: none; }
section { margin-top: 30px; border-top: 1px solid var(--line); padding-top: 14px; }
h2 { font-size: 19px; margin: 0 0 12px; }
p { max-width: 80ch; }
.note { background: #fff7e0; border-left: 4px solid #e0a800; padding: 8px 12px; max-width: 80ch; }
.figs { display: flex; flex-wrap: wrap; gap: 16px; }
figure { margin: 0; flex: 1 1 420px; max-width: 100%; }
figure.wide { flex-basis: 100%; }
figure img { width: 100%; height: auto; border: 1px solid var(--line); border-radius: 4px; background: #fff; }
figcaption { color: var(--muted); font-size: 13px; margin-top: 4px; }
table { border-collapse: collapse; font-size: 14px; margin: 4px 0; }
th, td { border-bottom: 1px solid var(--line); padding: 6px 10px; text-align: left; vertical-align: top; }
th { background: var(--card); font-weight: 600; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.missing { color: var(--muted); }
.chip { display: inline-block; width: 14px; height: 14px; border: 1px solid #0004; border-radius: 3px; vertical-align: -2px; margin-right: 6px; }
.caption { color: var(--muted); font-size: 13px; max-width: 90ch; }
dl.kv { display: grid; grid-template-columns: max-content 1fr; gap: 4px 18px; margin: 0; }
dl.kv dt { color: var(--muted); }
dl.kv dd { margin: 0; font-variant-numeric: tabular-nums; word-break: break-word; }
.chart { width: 100%; max-width: 720px; height: auto; }
.chart .ct { font-size: 14px; font-weight: 600; fill: var(--ink); }
.chart .tk { font-size: 11px; fill: var(--muted); }
.chart .al { font-size: 12px; fill: var(--ink); }
.chart .grid { stroke: #ececf0; }
.chart .ax { stroke: #888; }
.parts { display: grid; grid-template-columns: repeat(auto-fill, minmax(210px, 1fr)); gap: 14px; }
.part { background: var(--card); border: 1px solid var(--line); border-radius: 6px; padding: 10px; }
.part img { width: 100%; height: 160px; object-fit: contain; background: #fff; border-radius: 4px; }
.part h3 { font-size: 15px; margin: 6px 0; }
.part dl { font-size: 13px; }
footer { margin-top: 36px; color: var(--muted); font-size: 12px; }
@media print { main { max-width: none; padding: 0; } section { break-inside: avoid-page; } nav { display: none; } }
"#;

fn anchor(i: usize) -> String {
    format!("s{}", i + 1)
}

/// Writes `report` as one HTML file.
pub fn write_html(mut w: impl Write, report: &Report) -> io::Result<()> {
    let mut h = String::new();
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    h.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    h.push_str("<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; style-src 'unsafe-inline'\">\n");
    h.push_str("<link rel=\"icon\" href=\"data:,\">\n");
    h.push_str(&format!("<title>{}</title>\n", escape(&report.title)));
    h.push_str(&format!(
        "<style>{STYLE}</style>\n</head>\n<body>\n<main>\n<header>\n"
    ));
    h.push_str(&format!("<h1>{}</h1>\n", escape(&report.title)));
    if let Some(sub) = &report.subtitle {
        h.push_str(&format!("<p>{}</p>\n", escape(sub)));
    }
    h.push_str("</header>\n");
    if report.sections.len() > 1 {
        h.push_str("<nav>");
        for (i, s) in report.sections.iter().enumerate() {
            h.push_str(&format!(
                "<a href=\"#{}\">{}</a>",
                anchor(i),
                escape(&s.title)
            ));
        }
        h.push_str("</nav>\n");
    }
    for (i, s) in report.sections.iter().enumerate() {
        h.push_str(&format!(
            "<section id=\"{}\">\n<h2>{}</h2>\n",
            anchor(i),
            escape(&s.title)
        ));
        for b in &s.blocks {
            block(&mut h, b);
        }
        h.push_str("</section>\n");
    }
    if let Some(f) = &report.footer {
        h.push_str(&format!("<footer>{}</footer>\n", escape(f)));
    }
    h.push_str("</main>\n</body>\n</html>\n");
    w.write_all(h.as_bytes())
}

/// Width and height of a PNG from its header.
fn png_size(e: &Embedded) -> Option<(u32, u32)> {
    let b = &e.bytes;
    if e.mime != crate::document::Mime::Png || b.len() < 24 || &b[12..16] != b"IHDR" {
        return None;
    }
    let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    Some((be(16), be(20)))
}

fn img(e: &Embedded) -> String {
    format!("<img src=\"{}\" alt=\"{}\">", data_uri(e), escape(&e.alt))
}

fn block(h: &mut String, b: &Block) {
    match b {
        Block::Paragraph(t) => h.push_str(&format!("<p>{}</p>\n", escape(t))),
        Block::Note(t) => h.push_str(&format!("<p class=\"note\">{}</p>\n", escape(t))),
        Block::Figures(figs) => {
            h.push_str("<div class=\"figs\">\n");
            for f in figs {
                let wide = png_size(&f.image).is_some_and(|(w, h)| w as f64 > 1.6 * h as f64);
                h.push_str(&format!(
                    "<figure{}>{}<figcaption>{}</figcaption></figure>\n",
                    if wide { " class=\"wide\"" } else { "" },
                    img(&f.image),
                    escape(&f.caption)
                ));
            }
            h.push_str("</div>\n");
        }
        Block::Table(t) => table(h, t),
        Block::KeyValues(kv) => {
            h.push_str("<dl class=\"kv\">\n");
            for (k, v) in kv {
                h.push_str(&format!("<dt>{}</dt><dd>{}</dd>\n", escape(k), escape(v)));
            }
            h.push_str("</dl>\n");
        }
        Block::Chart(c) => {
            h.push_str(&bar_chart_svg(c));
            h.push('\n');
        }
        Block::Parts(parts) => {
            h.push_str("<div class=\"parts\">\n");
            for p in parts {
                part(h, p);
            }
            h.push_str("</div>\n");
        }
    }
}

fn table(h: &mut String, t: &Table) {
    h.push_str("<table>\n<thead><tr>");
    for c in &t.columns {
        h.push_str(&format!("<th>{}</th>", escape(c)));
    }
    h.push_str("</tr></thead>\n<tbody>\n");
    for row in &t.rows {
        h.push_str("<tr>");
        for c in row {
            match c {
                Cell::Text(s) => h.push_str(&format!("<td>{}</td>", escape(s))),
                Cell::Number {
                    value,
                    decimals,
                    unit,
                } => {
                    let u = if unit.is_empty() {
                        String::new()
                    } else {
                        format!(" {}", escape(unit))
                    };
                    h.push_str(&format!("<td class=\"num\">{value:.decimals$}{u}</td>"));
                }
                Cell::Swatch { color, label } => h.push_str(&format!(
                    "<td><span class=\"chip\" style=\"background:#{:02x}{:02x}{:02x}\"></span>{}</td>",
                    color[0],
                    color[1],
                    color[2],
                    escape(label)
                )),
                Cell::Missing(why) => {
                    h.push_str(&format!("<td class=\"missing\">{}</td>", escape(why)))
                }
            }
        }
        h.push_str("</tr>\n");
    }
    h.push_str("</tbody>\n</table>\n");
    if let Some(c) = &t.caption {
        h.push_str(&format!("<p class=\"caption\">{}</p>\n", escape(c)));
    }
}

fn part(h: &mut String, p: &Part) {
    h.push_str("<div class=\"part\">");
    if let Some(t) = &p.thumbnail {
        h.push_str(&img(t));
    }
    h.push_str(&format!("<h3>{}</h3>", escape(&p.title)));
    if !p.fields.is_empty() {
        h.push_str("<dl class=\"kv\">");
        for (k, v) in &p.fields {
            h.push_str(&format!("<dt>{}</dt><dd>{}</dd>", escape(k), escape(v)));
        }
        h.push_str("</dl>");
    }
    if let Some(f) = &p.file {
        h.push_str(&format!(
            "<p class=\"caption\"><a href=\"{}\">{}</a></p>",
            escape(f),
            escape(f)
        ));
    }
    h.push_str("</div>\n");
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::*;

    #[test]
    fn text_is_escaped_and_images_are_inline() {
        let mut r = Report::new("<script>alert(1)</script>");
        r.push(Section::new("a & b").with(Block::Figures(vec![Figure {
            image: Embedded::png(vec![1, 2, 3], "x\"y"),
            caption: "c".into(),
        }])));
        let mut out = Vec::new();
        write_html(&mut out, &r).unwrap();
        let s = String::from_utf8(out).unwrap();
        assert!(!s.contains("<script>"));
        assert!(s.contains("&lt;script&gt;"));
        assert!(s.contains("a &amp; b"));
        assert!(s.contains("src=\"data:image/png;base64,AQID\""));
        assert!(s.contains("alt=\"x&quot;y\""));
        // Nothing that could load from a network.
        assert!(!s.contains("http://") && !s.contains("https://"));
    }
}
