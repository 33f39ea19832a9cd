//! Pictures as SVG (plotters' SVG backend): text is written as SVG text elements, so no font
//! is needed to build or run, on any machine.

use std::collections::HashSet;
use std::path::Path;

use plotters::prelude::*;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Style {
    Line,
    /// Dots of the given radius (px); points falling on the same pixel are drawn once.
    Dots(u32),
}

#[derive(Clone, Debug)]
pub struct Series {
    pub label: Option<String>,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
    pub color: RGBColor,
}

impl Series {
    pub fn line(points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Series {
            label: None,
            points,
            style: Style::Line,
            color,
        }
    }
    pub fn dots(points: Vec<(f64, f64)>, color: RGBColor) -> Self {
        Series {
            label: None,
            points,
            style: Style::Dots(1),
            color,
        }
    }
    pub fn labelled(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }
}

/// One chart.
#[derive(Clone, Debug, Default)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
}

impl Panel {
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Panel::default()
        }
    }
    pub fn with(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }
    pub fn x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x_range = Some((lo, hi));
        self
    }
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }
    /// The range of one coordinate (`pick`: x or y of a point) over every series.
    fn data_range(&self, pick: fn(&(f64, f64)) -> f64) -> (f64, f64) {
        range_of(self.series.iter().flat_map(|s| s.points.iter().map(pick)))
    }
    /// A circle of `radius` about the origin (the clearance circle of an orbit).
    pub fn with_circle(self, radius: f64, color: RGBColor) -> Self {
        let pts = (0..=360)
            .map(|i| {
                let a = (i as f64).to_radians();
                (radius * a.cos(), radius * a.sin())
            })
            .collect();
        self.with(Series::line(pts, color))
    }
}

pub const BLUE_: RGBColor = RGBColor(31, 119, 180);
pub const ORANGE_: RGBColor = RGBColor(255, 127, 14);
pub const GREEN_: RGBColor = RGBColor(44, 160, 44);
pub const RED_: RGBColor = RGBColor(214, 39, 40);
pub const GREY_: RGBColor = RGBColor(120, 120, 120);
pub const PURPLE_: RGBColor = RGBColor(148, 103, 189);

fn range_of(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    // Spreads below 1 % of the magnitude (a converged section, a zero force) are shown as
    // one point, not blown up to fill the chart.
    let half_min = 0.005 * lo.abs().max(hi.abs()).max(1e-300);
    let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    let half = if half < half_min {
        half_min * 2.0
    } else {
        half * 1.04
    };
    let half = if half == 0.0 { 1.0 } else { half };
    (mid - half, mid + half)
}

/// The drawing area of one panel.
pub type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

/// An error of drawing into a file, as its message.
pub type DrawError<'e> = &'e dyn Fn(&dyn std::fmt::Display) -> String;

/// A panel that draws itself on its area of a picture (the error messages name the file).
pub trait Drawn {
    fn draw(&self, area: &Area, err: DrawError) -> Result<(), String>;
}

/// Draw the panels (charts [`Panel`] or maps [`MapPanel`]) in a grid of `cols` columns into
/// an SVG file of `size` px.
pub fn write_svg<P: Drawn>(
    path: &Path,
    panels: &[P],
    cols: usize,
    size: (u32, u32),
) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("plot {}: {e}", path.display());
    let root = SVGBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let rows = panels.len().div_ceil(cols.max(1));
    let areas = root.split_evenly((rows, cols.max(1)));
    for (panel, area) in panels.iter().zip(areas.iter()) {
        panel.draw(area, &err)?;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// The axes of a chart on `area`: its title with its font size and margin (px), the axis
/// labels, the ranges, six labels an axis, and a light mesh or none.
fn axes<'a, 'b>(
    area: &'a Area<'b>,
    (title, (font, margin)): (&str, (u32, u32)),
    (x_label, y_label): (&str, &str),
    (x, y): (std::ops::Range<f64>, std::ops::Range<f64>),
    mesh: bool,
    err: DrawError,
) -> Result<
    ChartContext<
        'a,
        SVGBackend<'b>,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    String,
> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", font))
        .margin(margin)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(x, y)
        .map_err(|e| err(&e))?;
    let mut m = chart.configure_mesh();
    m.x_desc(x_label).y_desc(y_label).x_labels(6).y_labels(6);
    if mesh {
        m.light_line_style(WHITE);
    } else {
        m.disable_mesh();
    }
    m.draw().map_err(|e| err(&e))?;
    Ok(chart)
}

impl Drawn for Panel {
    fn draw(&self, area: &Area, err: DrawError) -> Result<(), String> {
        let panel = self;
        let (x0, x1) = panel.x_range.unwrap_or_else(|| panel.data_range(|p| p.0));
        let (y0, y1) = panel.y_range.unwrap_or_else(|| panel.data_range(|p| p.1));
        let titles = (panel.title.as_str(), (15, 8));
        let labels = (panel.x_label.as_str(), panel.y_label.as_str());
        let mut chart = axes(area, titles, labels, (x0..x1, y0..y1), true, err)?;
        let mut any_label = false;
        for s in &panel.series {
            let color = s.color;
            let drawn = match s.style {
                Style::Line => chart
                    .draw_series(LineSeries::new(
                        s.points
                            .iter()
                            .copied()
                            .filter(|p| p.0.is_finite() && p.1.is_finite()),
                        color.stroke_width(1),
                    ))
                    .map_err(|e| err(&e))?,
                Style::Dots(r) => {
                    // One dot per pixel of the plotting area keeps the file small.
                    let (pw, ph) = chart.plotting_area().dim_in_pixel();
                    let (dx, dy) = ((x1 - x0) / pw.max(1) as f64, (y1 - y0) / ph.max(1) as f64);
                    let mut seen = HashSet::new();
                    let pts: Vec<(f64, f64)> = s
                        .points
                        .iter()
                        .copied()
                        .filter(|p| p.0.is_finite() && p.1.is_finite())
                        .filter(|p| {
                            seen.insert(((p.0 / dx).round() as i64, (p.1 / dy).round() as i64))
                        })
                        .collect();
                    chart
                        .draw_series(
                            pts.into_iter()
                                .map(move |p| Circle::new(p, r, color.filled())),
                        )
                        .map_err(|e| err(&e))?
                }
            };
            if let Some(label) = &s.label {
                any_label = true;
                drawn.label(label.as_str()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(3))
                });
            }
        }
        if any_label {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 12))
                .position(SeriesLabelPosition::UpperLeft)
                .draw()
                .map_err(|e| err(&e))?;
        }
        Ok(())
    }
}

/// One chart of a two-parameter map: a coloured cell per grid point, with a legend of
/// coloured boxes to the right of it.
#[derive(Clone, Debug, Default)]
pub struct MapPanel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// The grid values of each axis, ascending (the cells' centres; their edges lie halfway
    /// to the neighbours).
    pub xs: Vec<f64>,
    pub ys: Vec<f64>,
    /// The colour of cell (ix, iy) at `ix + xs.len() * iy`; None: not run (left white).
    pub cells: Vec<Option<RGBColor>>,
    /// The legend, top to bottom.
    pub legend: Vec<(String, RGBColor)>,
    /// Points marked with a cross and a label (chart coordinates).
    pub marks: Vec<(f64, f64, String)>,
}

/// The edges of the cells centred on `values` (ascending): halfway between neighbours, and
/// half a spacing beyond the ends (a single value gets ±0.5, or ±5 % of it).
fn cell_edges(values: &[f64]) -> Vec<f64> {
    match values.len() {
        0 => Vec::new(),
        1 => {
            let half = if values[0] == 0.0 {
                0.5
            } else {
                0.05 * values[0].abs()
            };
            vec![values[0] - half, values[0] + half]
        }
        n => {
            let mut e = Vec::with_capacity(n + 1);
            e.push(values[0] - 0.5 * (values[1] - values[0]));
            for w in values.windows(2) {
                e.push(0.5 * (w[0] + w[1]));
            }
            e.push(values[n - 1] + 0.5 * (values[n - 1] - values[n - 2]));
            e
        }
    }
}

impl Drawn for MapPanel {
    fn draw(&self, area: &Area, err: DrawError) -> Result<(), String> {
        let panel = self;
        let (w, _) = area.dim_in_pixel();
        let (chart_area, legend_area) = area.split_horizontally((w as f64 * 0.74) as u32);
        let (xe, ye) = (cell_edges(&panel.xs), cell_edges(&panel.ys));
        let (Some(&x0), Some(&x1), Some(&y0), Some(&y1)) =
            (xe.first(), xe.last(), ye.first(), ye.last())
        else {
            return Ok(());
        };
        let titles = (panel.title.as_str(), (14, 6));
        let labels = (panel.x_label.as_str(), panel.y_label.as_str());
        let mut chart = axes(&chart_area, titles, labels, (x0..x1, y0..y1), false, err)?;
        let nx = panel.xs.len();
        let cells = panel.cells.iter().enumerate().filter_map(|(k, c)| {
            let (ix, iy) = (k % nx.max(1), k / nx.max(1));
            let color = (*c)?;
            (iy + 1 < ye.len()).then(|| {
                Rectangle::new([(xe[ix], ye[iy]), (xe[ix + 1], ye[iy + 1])], color.filled())
            })
        });
        chart.draw_series(cells).map_err(|e| err(&e))?;
        for (x, y, label) in &panel.marks {
            let mark = EmptyElement::at((*x, *y))
                + Cross::new((0, 0), 6, BLACK.stroke_width(2))
                + Text::new(
                    label.clone(),
                    (10, 4),
                    ("sans-serif", 12).into_font().color(&BLACK),
                );
            chart
                .draw_series(std::iter::once(mark))
                .map_err(|e| err(&e))?;
        }
        // the legend: a box and its text per entry
        let line = 17;
        for (k, (label, color)) in panel.legend.iter().enumerate() {
            let y = 36 + line * k as i32;
            legend_area
                .draw(&Rectangle::new([(4, y), (16, y + 12)], color.filled()))
                .map_err(|e| err(&e))?;
            legend_area
                .draw(&Rectangle::new(
                    [(4, y), (16, y + 12)],
                    BLACK.stroke_width(1),
                ))
                .map_err(|e| err(&e))?;
            legend_area
                .draw(&Text::new(
                    label.clone(),
                    (21, y),
                    ("sans-serif", 12).into_font().color(&BLACK),
                ))
                .map_err(|e| err(&e))?;
        }
        Ok(())
    }
}

/// A colour on a sequential ramp (dark blue → teal → yellow, after viridis) at `t` in [0, 1].
pub fn sequential(t: f64) -> RGBColor {
    const RAMP: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    ramp(&RAMP, t)
}

/// A colour on a diverging ramp (blue → white → red) at `t` in [-1, 1] (0: white).
pub fn diverging(t: f64) -> RGBColor {
    const RAMP: [(f64, f64, f64); 5] = [
        (33.0, 102.0, 172.0),
        (146.0, 197.0, 222.0),
        (247.0, 247.0, 247.0),
        (244.0, 165.0, 130.0),
        (178.0, 24.0, 43.0),
    ];
    ramp(&RAMP, 0.5 * (t + 1.0))
}

fn ramp(anchors: &[(f64, f64, f64)], t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = t * (anchors.len() - 1) as f64;
    let k = (s.floor() as usize).min(anchors.len() - 2);
    let f = s - k as f64;
    let (a, b) = (anchors[k], anchors[k + 1]);
    let mix = |u: f64, v: f64| (u + f * (v - u)).round().clamp(0.0, 255.0) as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// At most about `max` points of a time series: per bucket of consecutive points its
/// smallest and largest value, in time order, so that the envelope of a fast oscillation
/// survives the thinning (a picture of 1000 px needs no more).
pub fn thin(points: Vec<(f64, f64)>, max: usize) -> Vec<(f64, f64)> {
    let per = points.len().div_ceil(max.max(2) / 2).max(1);
    if per <= 2 {
        return points;
    }
    let mut out = Vec::with_capacity(2 * points.len() / per + 2);
    for chunk in points.chunks(per) {
        let lo = chunk
            .iter()
            .copied()
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        let hi = chunk
            .iter()
            .copied()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        if lo.0 <= hi.0 {
            out.extend([lo, hi]);
        } else {
            out.extend([hi, lo]);
        }
    }
    out
}

/// A vertical line at `t` across the data of `panel` (drawn in `color`): the start of rolling.
pub fn mark(panel: Panel, t: f64, color: RGBColor) -> Panel {
    let (lo, hi) = panel.y_range.unwrap_or_else(|| {
        panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1))
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            })
    });
    if !(lo.is_finite() && hi.is_finite()) {
        return panel;
    }
    panel.with(Series::line(vec![(t, lo), (t, hi)], color))
}
