//! A small SVG line plot of a time series: one panel per column, drawn as polylines.

use std::fmt::Write;

/// Columns of a CSV file whose first column is the time.
#[derive(Debug, PartialEq)]
pub struct Series {
    pub time: Vec<f64>,
    /// (column name, values), one value per time.
    pub columns: Vec<(String, Vec<f64>)>,
}

impl Series {
    /// Reads `time,name1,name2,...` with a header line; blank lines and lines starting with
    /// '#' are skipped. Every row must have every column.
    pub fn from_csv(text: &str) -> Result<Series, String> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
        let (_, header) = lines.next().ok_or("the CSV file is empty")?;
        let names: Vec<String> = header
            .split(',')
            .map(|s| s.trim().trim_matches('"').to_string())
            .collect();
        if names.len() < 2 {
            return Err("the CSV needs a time column and at least one more".to_string());
        }
        let mut time = Vec::new();
        let mut columns: Vec<(String, Vec<f64>)> =
            names[1..].iter().map(|n| (n.clone(), Vec::new())).collect();
        for (number, line) in lines {
            let values: Result<Vec<f64>, _> =
                line.split(',').map(|s| s.trim().parse::<f64>()).collect();
            let values = values.map_err(|e| format!("line {}: {e}", number + 1))?;
            if values.len() != names.len() {
                return Err(format!(
                    "line {}: {} values, expected {}",
                    number + 1,
                    values.len(),
                    names.len()
                ));
            }
            time.push(values[0]);
            for (column, value) in columns.iter_mut().zip(&values[1..]) {
                column.1.push(*value);
            }
        }
        if time.len() < 2 {
            return Err("the CSV needs at least two rows of data".to_string());
        }
        Ok(Series { time, columns })
    }
}

const WIDTH: f64 = 760.0;
const PANEL_HEIGHT: f64 = 150.0;
const LEFT: f64 = 90.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 24.0;
const BOTTOM: f64 = 30.0;
const COLORS: [&str; 6] = [
    "#1f5fa8", "#c0392b", "#2e8b57", "#8e44ad", "#d35400", "#34495e",
];

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A number for an axis label, 4 significant digits.
fn label(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else if (1e-3..1e5).contains(&x.abs()) {
        let digits = (3 - x.abs().log10().floor() as i32).max(0) as usize;
        format!("{x:.digits$}")
    } else {
        format!("{x:.3e}")
    }
}

/// The samples falling on one horizontal pixel: (pixel, (t, min), (t, max)).
type Bucket = (i64, (f64, f64), (f64, f64));

/// Points of one panel, reduced to the minimum and maximum per horizontal pixel so that
/// fast oscillations keep their envelope.
fn polyline_points(
    time: &[f64],
    values: &[f64],
    x: impl Fn(f64) -> f64,
    y: impl Fn(f64) -> f64,
) -> String {
    let mut points = String::new();
    let mut bucket: Option<Bucket> = None;
    let flush = |b: Bucket, points: &mut String| {
        let (_, lo, hi) = b;
        let (first, second) = if lo.0 <= hi.0 { (lo, hi) } else { (hi, lo) };
        for (t, v) in [first, second] {
            let _ = write!(points, "{:.1},{:.1} ", x(t), y(v));
        }
    };
    for (&t, &v) in time.iter().zip(values) {
        if !v.is_finite() {
            continue;
        }
        let pixel = x(t).floor() as i64;
        bucket = match bucket {
            Some((p, lo, hi)) if p == pixel => Some((
                p,
                if v < lo.1 { (t, v) } else { lo },
                if v > hi.1 { (t, v) } else { hi },
            )),
            Some(previous) => {
                flush(previous, &mut points);
                Some((pixel, (t, v), (t, v)))
            }
            None => Some((pixel, (t, v), (t, v))),
        };
    }
    if let Some(last) = bucket {
        flush(last, &mut points);
    }
    points.trim_end().to_string()
}

/// The whole plot as an `<svg>` element (no XML declaration, for embedding in HTML).
pub fn svg(series: &Series) -> String {
    let panels = series.columns.len();
    let height = panels as f64 * (PANEL_HEIGHT + TOP + BOTTOM);
    let (t0, t1) = (
        series.time[0],
        *series.time.last().unwrap_or(&series.time[0]),
    );
    let span = if t1 > t0 { t1 - t0 } else { 1.0 };
    let x = |t: f64| LEFT + (t - t0) / span * (WIDTH - LEFT - RIGHT);

    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{height}" viewBox="0 0 {WIDTH} {height}" font-family="sans-serif" font-size="12">"#
    );
    for (i, (name, values)) in series.columns.iter().enumerate() {
        let top = i as f64 * (PANEL_HEIGHT + TOP + BOTTOM) + TOP;
        let finite = values.iter().copied().filter(|v| v.is_finite());
        let (mut lo, mut hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        if !lo.is_finite() {
            (lo, hi) = (0.0, 1.0);
        }
        if hi - lo <= f64::EPSILON * hi.abs().max(1e-300) {
            (lo, hi) = (
                lo - 0.5 * lo.abs().max(1e-12),
                hi + 0.5 * hi.abs().max(1e-12),
            );
        }
        let y = |v: f64| top + PANEL_HEIGHT - (v - lo) / (hi - lo) * PANEL_HEIGHT;
        let color = COLORS[i % COLORS.len()];
        let _ = writeln!(
            s,
            r#"  <text x="{LEFT}" y="{:.1}" font-weight="bold">{}</text>"#,
            top - 8.0,
            escape(name)
        );
        let _ = writeln!(
            s,
            r##"  <rect x="{LEFT}" y="{top:.1}" width="{:.1}" height="{PANEL_HEIGHT}" fill="none" stroke="#999"/>"##,
            WIDTH - LEFT - RIGHT
        );
        for (value, anchor_y) in [(hi, top + 4.0), (lo, top + PANEL_HEIGHT)] {
            let _ = writeln!(
                s,
                r#"  <text x="{:.1}" y="{anchor_y:.1}" text-anchor="end">{}</text>"#,
                LEFT - 6.0,
                label(value)
            );
        }
        if lo < 0.0 && hi > 0.0 {
            let _ = writeln!(
                s,
                r##"  <line x1="{LEFT}" x2="{:.1}" y1="{:.1}" y2="{:.1}" stroke="#ccc"/>"##,
                WIDTH - RIGHT,
                y(0.0),
                y(0.0)
            );
        }
        let _ = writeln!(
            s,
            r#"  <polyline fill="none" stroke="{color}" stroke-width="1" points="{}"/>"#,
            polyline_points(&series.time, values, x, y)
        );
        let axis_y = top + PANEL_HEIGHT + 16.0;
        let _ = writeln!(
            s,
            r#"  <text x="{LEFT}" y="{axis_y:.1}">{} s</text><text x="{:.1}" y="{axis_y:.1}" text-anchor="end">{} s</text>"#,
            label(t0),
            WIDTH - RIGHT,
            label(t1)
        );
    }
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests;
