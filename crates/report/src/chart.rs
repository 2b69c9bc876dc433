//! Bar charts as inline SVG: axes, ticks with values, bars in their own colours. Text is
//! escaped; sizes are in CSS pixels and the SVG scales to its container.

use crate::document::BarChart;
use crate::html::escape;
use std::fmt::Write;

const W: f64 = 640.0;
const H: f64 = 300.0;
const LEFT: f64 = 64.0;
const RIGHT: f64 = 16.0;
const TOP: f64 = 34.0;
const BOTTOM: f64 = 52.0;

/// A "nice" step near `span / target` (1, 2 or 5 times a power of ten).
pub fn nice_step(span: f64, target: usize) -> f64 {
    if span.is_nan() || span <= 0.0 || !span.is_finite() {
        return 1.0;
    }
    let raw = span / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    let m = if f <= 1.0 {
        1.0
    } else if f <= 2.0 {
        2.0
    } else if f <= 5.0 {
        5.0
    } else {
        10.0
    };
    m * mag
}

fn fmt_tick(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
    };
    format!("{v:.decimals$}")
}

/// The chart as an `<svg>` element.
pub fn bar_chart_svg(chart: &BarChart) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg viewBox="0 0 {W} {H}" role="img" aria-label="{}" class="chart">"#,
        escape(&chart.title)
    );
    let _ = write!(
        s,
        r#"<text x="{}" y="20" text-anchor="middle" class="ct">{}</text>"#,
        W / 2.0,
        escape(&chart.title)
    );
    let (x0, x1) = chart
        .bars
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), bar| {
            (a.min(bar.lo), b.max(bar.hi))
        });
    let ymax = chart.bars.iter().map(|b| b.value).fold(0.0, f64::max);
    let (x0, x1) = if x0 < x1 { (x0, x1) } else { (0.0, 1.0) };
    let ystep = nice_step(ymax.max(1e-12), 5);
    let ytop = (ymax / ystep).ceil().max(1.0) * ystep;
    let pw = W - LEFT - RIGHT;
    let ph = H - TOP - BOTTOM;
    let sx = |x: f64| LEFT + (x - x0) / (x1 - x0) * pw;
    let sy = |y: f64| TOP + ph - y / ytop * ph;
    // Grid and y ticks.
    let mut y = 0.0;
    while y <= ytop + ystep * 0.5 {
        let _ = write!(
            s,
            r#"<line x1="{LEFT}" x2="{}" y1="{yy:.1}" y2="{yy:.1}" class="grid"/><text x="{}" y="{:.1}" text-anchor="end" class="tk">{}</text>"#,
            W - RIGHT,
            LEFT - 6.0,
            sy(y) + 4.0,
            fmt_tick(y, ystep),
            yy = sy(y)
        );
        y += ystep;
    }
    for b in &chart.bars {
        let (a, c) = (sx(b.lo), sx(b.hi));
        let top = sy(b.value.max(0.0));
        let _ = write!(
            s,
            r##"<rect x="{:.2}" y="{top:.2}" width="{:.2}" height="{:.2}" fill="#{:02x}{:02x}{:02x}"><title>{} to {}: {}</title></rect>"##,
            a,
            (c - a - 0.6).max(0.5),
            (TOP + ph - top).max(0.0),
            b.color[0],
            b.color[1],
            b.color[2],
            fmt_tick(b.lo, (x1 - x0) / 100.0),
            fmt_tick(b.hi, (x1 - x0) / 100.0),
            b.value
        );
    }
    // X axis and ticks.
    let xstep = nice_step(x1 - x0, 5);
    let mut x = (x0 / xstep).ceil() * xstep;
    while x <= x1 + xstep * 1e-6 {
        let _ = write!(
            s,
            r#"<line x1="{xx:.1}" x2="{xx:.1}" y1="{}" y2="{}" class="ax"/><text x="{xx:.1}" y="{}" text-anchor="middle" class="tk">{}</text>"#,
            TOP + ph,
            TOP + ph + 5.0,
            TOP + ph + 18.0,
            fmt_tick(x, xstep),
            xx = sx(x)
        );
        x += xstep;
    }
    let _ = write!(
        s,
        r#"<line x1="{LEFT}" x2="{}" y1="{b}" y2="{b}" class="ax"/><line x1="{LEFT}" x2="{LEFT}" y1="{TOP}" y2="{b}" class="ax"/>"#,
        W - RIGHT,
        b = TOP + ph
    );
    let _ = write!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle" class="al">{}</text><text x="14" y="{}" text-anchor="middle" class="al" transform="rotate(-90 14 {})">{}</text></svg>"#,
        LEFT + pw / 2.0,
        H - 10.0,
        escape(&chart.x_label),
        TOP + ph / 2.0,
        TOP + ph / 2.0,
        escape(&chart.y_label)
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::document::Bar;

    #[test]
    fn nice_steps() {
        assert_eq!(nice_step(1.0, 5), 0.2);
        assert_eq!(nice_step(730.0, 5), 200.0);
        assert_eq!(nice_step(0.0, 5), 1.0);
    }

    #[test]
    fn chart_has_one_rect_per_bar_and_escapes_text() {
        let chart = BarChart {
            title: "a < b".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            bars: (0..10)
                .map(|i| Bar {
                    lo: i as f64 / 10.0,
                    hi: (i + 1) as f64 / 10.0,
                    value: i as f64,
                    color: [1, 2, 3],
                })
                .collect(),
        };
        let svg = bar_chart_svg(&chart);
        assert_eq!(svg.matches("<rect").count(), 10);
        assert!(svg.contains("a &lt; b"));
        assert!(!svg.contains("NaN"));
    }
}
