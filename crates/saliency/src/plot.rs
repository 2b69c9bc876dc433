//! The loss curve (paper figure 8: the overall loss L against iterations of batch gradient
//! descent), as CSV and as a self-contained SVG plot.

use std::io::{self, Write};

/// Writes `pass,loss,pair_error` rows (pass from 1).
pub fn write_loss_csv(mut w: impl Write, loss: &[f64], error: &[f64]) -> io::Result<()> {
    writeln!(w, "pass,loss,pair_error")?;
    for (i, l) in loss.iter().enumerate() {
        let e = error.get(i).copied().unwrap_or(f64::NAN);
        writeln!(w, "{},{},{}", i + 1, l, e)?;
    }
    Ok(())
}

/// Writes an SVG line plot of the loss per pass (log scale when the loss spans more than a
/// factor of 20), with axes, ticks and a title.
pub fn write_loss_svg(mut w: impl Write, title: &str, loss: &[f64]) -> io::Result<()> {
    let (width, height) = (640.0, 400.0);
    let (left, right, top, bottom) = (70.0, 20.0, 40.0, 50.0);
    let pw = width - left - right;
    let ph = height - top - bottom;
    let finite: Vec<f64> = loss
        .iter()
        .copied()
        .filter(|l| l.is_finite() && *l > 0.0)
        .collect();
    let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let log = finite.len() > 1 && hi / lo > 20.0;
    let f = |v: f64| if log { v.log10() } else { v };
    let (mut ylo, mut yhi) = if finite.is_empty() {
        (0.0, 1.0)
    } else {
        (f(lo), f(hi))
    };
    if !log {
        ylo = ylo.min(0.0);
    }
    if yhi - ylo < 1e-12 {
        yhi = ylo + 1.0;
    }
    let n = loss.len().max(2);
    let x = |i: usize| left + pw * i as f64 / (n - 1) as f64;
    let y = |v: f64| top + ph * (1.0 - (f(v) - ylo) / (yhi - ylo));
    writeln!(
        w,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">"#
    )?;
    writeln!(w, r#"<rect width="100%" height="100%" fill="white"/>"#)?;
    writeln!(
        w,
        r#"<text x="{}" y="22" text-anchor="middle" font-size="15">{}</text>"#,
        width / 2.0,
        escape(title)
    )?;
    writeln!(
        w,
        r#"<path d="M{left},{top} V{} H{}" fill="none" stroke="black"/>"#,
        top + ph,
        left + pw
    )?;
    // Y ticks: decades on a log scale, round steps (1, 2 or 5 times a power of ten) otherwise.
    for (t, v) in y_ticks(ylo, yhi, log) {
        let py = top + ph * (1.0 - (t - ylo) / (yhi - ylo));
        writeln!(
            w,
            r##"<path d="M{},{py:.2} H{}" stroke="#ddd"/><text x="{}" y="{:.2}" text-anchor="end">{}</text>"##,
            left,
            left + pw,
            left - 6.0,
            py + 4.0,
            short(v)
        )?;
    }
    // X ticks: pass 1 and round multiples of a 1-2-5 step.
    let raw = ((n - 1) as f64 / 5.0).max(1.0);
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| (m * mag) as usize)
        .find(|s| *s as f64 >= raw)
        .unwrap_or(1)
        .max(1);
    let mut passes = vec![1];
    passes.extend(
        (1..=n / step)
            .map(|k| k * step)
            .filter(|&p| p > 1 && p <= n),
    );
    for p in passes {
        writeln!(
            w,
            r#"<text x="{:.2}" y="{}" text-anchor="middle">{p}</text>"#,
            x(p - 1),
            top + ph + 18.0
        )?;
    }
    writeln!(
        w,
        r#"<text x="{}" y="{}" text-anchor="middle">pass</text>"#,
        left + pw / 2.0,
        height - 10.0
    )?;
    writeln!(
        w,
        r#"<text x="16" y="{}" text-anchor="middle" transform="rotate(-90 16 {})">loss{}</text>"#,
        top + ph / 2.0,
        top + ph / 2.0,
        if log { " (log scale)" } else { "" }
    )?;
    let mut d = String::new();
    for (i, &l) in loss.iter().enumerate() {
        if l.is_finite() && (!log || l > 0.0) {
            d.push_str(&format!(
                "{}{:.2},{:.2} ",
                if d.is_empty() { "M" } else { "L" },
                x(i),
                y(l)
            ));
        }
    }
    writeln!(
        w,
        r##"<path d="{}" fill="none" stroke="#1f5fbf" stroke-width="2"/>"##,
        d.trim_end()
    )?;
    writeln!(w, "</svg>")
}

/// Tick positions (in plotted units) and their values.
fn y_ticks(lo: f64, hi: f64, log: bool) -> Vec<(f64, f64)> {
    if log {
        let (a, b) = (lo.ceil() as i32, hi.floor() as i32);
        let mut t: Vec<(f64, f64)> = (a..=b).map(|e| (e as f64, 10f64.powi(e))).collect();
        if t.len() < 2 {
            t = vec![(lo, 10f64.powf(lo)), (hi, 10f64.powf(hi))];
        }
        return t;
    }
    let raw = (hi - lo) / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last)
        .map(|k| (k as f64 * step, k as f64 * step))
        .collect()
}

fn short(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e5 || v.abs() < 0.01 {
        format!("{v:.0e}")
    } else {
        let s = format!("{v:.2}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_and_svg_carry_every_pass() {
        let loss = [100.0, 40.0, 20.0, 11.0, 10.5];
        let mut csv = Vec::new();
        write_loss_csv(&mut csv, &loss, &[0.5, 0.3, 0.2, 0.1, 0.1]).unwrap();
        let csv = String::from_utf8(csv).unwrap();
        assert_eq!(csv.lines().count(), 6);
        assert!(csv.contains("\n5,10.5,0.1\n"));
        let mut svg = Vec::new();
        write_loss_svg(&mut svg, "grasp <test>", &loss).unwrap();
        let svg = String::from_utf8(svg).unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains("grasp &lt;test&gt;"));
        // One line segment per pass after the first.
        let path = svg.lines().find(|l| l.contains("#1f5fbf")).unwrap();
        assert_eq!(path.matches('L').count(), 4);
    }
}
