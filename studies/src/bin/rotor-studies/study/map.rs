//! `map`: a two-parameter map of the motion over a grid of two settings (η and a parameter,
//! or two start settings: a basin of attraction), resumable, and its coloured chart; on
//! request (`--spectrum`) every point's whole Lyapunov spectrum, periodic ones too.

use std::collections::{BTreeMap, HashSet};
use std::path::{Path, PathBuf};

use clap::Args;
use plotters::style::RGBColor;

use rotor_studies::analysis::classify::Motion;
use rotor_studies::analysis::map::{self, Axis, MapRow, MapSpec, MapTable};
use rotor_studies::analysis::plot;
use rotor_studies::analysis::setup::{self, contact_law_name, Case};
use rotor_studies::analysis::store;

use super::{points_to_run, print_case, run_points, spectrum_lines, start_and_section};
use super::{thread_pool, ClassifyArgs, Figure, Out, Panels, Periods, Result, Resume, SectionArgs};
use super::{SectionSetup, Study, Written};
use crate::model_args::{describe, Quantity};

/// A two-parameter map of the motion: every point of a grid over two settings (η and a
/// parameter, or two start settings for a basin of attraction) run from the same start
/// and classified; a CSV row per point (resumable) and a coloured chart (motion, contact
/// regime, λ, 0–1 test K, contact fraction, whirl ratio).
#[derive(Args, Debug)]
pub struct Map {
    #[command(flatten)]
    pub setup: SectionSetup,
    /// The horizontal axis: a setting (eta, drive.Omega, an FMU parameter name, start.ratio,
    /// start.radius, start.angle, rotor.theta, section.phase) and N evenly spaced values
    /// from FROM to TO, both included (its unit; lengths may carry the suffix c, e.g.
    /// bearing.xs 0:1.2c:13)
    #[arg(long, num_args = 2, value_names = ["NAME", "FROM:TO:N"], required = true, allow_hyphen_values = true)]
    pub x: Vec<String>,
    /// The vertical axis, as --x
    #[arg(long, num_args = 2, value_names = ["NAME", "FROM:TO:N"], required = true, allow_hyphen_values = true)]
    pub y: Vec<String>,
    #[command(flatten)]
    pub periods: Periods<200, true>,
    #[command(flatten)]
    pub section: SectionArgs,
    /// Also compute every point's whole Lyapunov spectrum over the sampled periods
    /// (variational, every motion: for a periodic orbit its Floquet exponents) and print it
    /// as the point finishes; λ is then the spectrum's largest exponent for periodic points
    /// too (not NaN)
    #[arg(long)]
    pub spectrum: bool,
    #[command(flatten)]
    pub resume: Resume<false>,
    #[command(flatten)]
    pub classify: ClassifyArgs,
}

/// A map's rows read back from its file.
pub struct Results {
    spec: MapSpec,
    rows: Vec<MapRow>,
    path: PathBuf,
}

/// `NAME FROM:TO:N[:log]` of `--x` or `--y`: N evenly spaced values, both ends included
/// (`:log`: evenly in log₁₀); the ends may carry the suffix c (times the clearance `c`) or cwn
/// (times c ω_n).
fn parse_axis(flag: &str, spec: &[String], c: f64, cwn: f64) -> Result<Axis> {
    let [name, range] = spec else {
        return Err(format!("--{flag}: expected NAME FROM:TO:N"));
    };
    let bad = || {
        format!("--{flag} {name} {range:?}: expected FROM:TO:N or FROM:TO:N:log, e.g. 0.5:0.6:11")
    };
    let parts: Vec<&str> = range.split(':').collect();
    let (from, to, n, log) = match parts[..] {
        [from, to, n] => (from, to, n, false),
        [from, to, n, "log"] => (from, to, n, true),
        _ => return Err(bad()),
    };
    let value = |s: &str| -> Result<f64> {
        let q: Quantity = s.parse().map_err(|e| format!("{}: {e}", bad()))?;
        q.resolve(c, cwn)
    };
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    Axis::spaced(name, value(from)?, value(to)?, n, log).map_err(|e| format!("--{flag} {e}"))
}

impl Study for Map {
    type Results = Results;

    const NAME: &'static str = "map";

    fn run(&self, out: &mut Out) -> Result<Results> {
        let a = self;
        thread_pool(a.resume.threads)?;
        let case = a.setup.case(a.section.section_phase, false)?;
        let (c, cwn) = (
            case.params.clearance,
            case.params.clearance * case.params.natural_frequency(),
        );
        let spec = MapSpec {
            case,
            x: parse_axis("x", &a.x, c, cwn)?,
            y: parse_axis("y", &a.y, c, cwn)?,
            transient: a.periods.transient,
            sampled: a.periods.sampled,
            classify: a.classify.settings(a.spectrum),
        };
        spec.check()?;
        let out = out.prefix()?;
        print_case(&case);
        let values = |axis: &Axis| {
            axis.values
                .iter()
                .map(|v| v.to_string())
                .collect::<Vec<_>>()
                .join(" ")
        };
        let config = format!(
            "rotor-studies map x={}{} [{}] y={}{} [{}] transient={} sampled={} {}{}{} | {}",
            spec.x.name,
            if spec.x.log { " log" } else { "" },
            values(&spec.x),
            spec.y.name,
            if spec.y.log { " log" } else { "" },
            values(&spec.y),
            a.periods.transient,
            a.periods.sampled,
            a.classify.fingerprint(),
            if a.spectrum { " spectrum=true" } else { "" },
            start_and_section(&case),
            describe(&case)
        );
        let (nx, ny) = (spec.x.values.len(), spec.y.values.len());
        let (mut table, rows) = MapTable::open(&out, &config, a.resume.fresh)?;
        let finished: HashSet<(usize, usize)> = rows
            .iter()
            .filter(|r| r.ix < nx && r.iy < ny)
            .map(|r| (r.ix, r.iy))
            .collect();
        let todo = nx * ny - finished.len();
        println!(
            "map of {} ({} values, {} … {}) × {} ({} values, {} … {}), {} transient + {} sampled \
periods per point; {}",
            spec.x.name,
            nx,
            spec.x.values[0],
            spec.x.values[nx - 1],
            spec.y.name,
            ny,
            spec.y.values[0],
            spec.y.values[ny - 1],
            a.periods.transient,
            a.periods.sampled,
            points_to_run(todo, finished.len())
        );
        let done = run_points(
            todo,
            "point",
            |on_point| map::run_map(&spec, &finished, on_point),
            |p| table.append(p),
            |p| {
                p.result.error.as_ref().map(|e| {
                    format!(
                        "point {} = {}, {} = {}: {e}",
                        spec.x.name, p.x, spec.y.name, p.y
                    )
                })
            },
        )?;
        for p in &done {
            let r = &p.result;
            if let (None, Some(s)) = (&r.error, &r.spectrum) {
                let motion = r.classification.motion;
                println!(
                    "point {} = {}, {} = {}: {}",
                    spec.x.name,
                    p.x,
                    spec.y.name,
                    p.y,
                    motion.label()
                );
                for line in spectrum_lines(s, motion) {
                    println!("  {line}");
                }
            }
        }
        let path = store::with_suffix(&out, ".csv");
        let mut rows = map::read_map(&path, &config)?;
        rows.sort_by_key(|r| (r.iy, r.ix));
        rows.dedup_by_key(|r| (r.ix, r.iy));
        report(&rows);
        Ok(Results { spec, rows, path })
    }

    fn save(&self, r: &Results, _out: &Path) -> Result<Vec<Written>> {
        Ok(vec![(r.path.clone(), Some("one row per point".into()))])
    }

    fn plot(&self, r: &Results, (w, h): (u32, u32)) -> Figure {
        Figure {
            panels: Panels::Map(panels(&r.rows, &r.spec.x, &r.spec.y, &r.spec.case)),
            size: (w, h * 3 / 2),
        }
    }
}

/// Print how many points each motion and contact regime has, with the largest λ found.
fn report(rows: &[MapRow]) {
    let mut motions: BTreeMap<String, usize> = BTreeMap::new();
    let mut regimes: BTreeMap<&str, usize> = BTreeMap::new();
    for r in rows {
        let label = r.motion.map_or("failed".into(), |m| m.label());
        *motions.entry(label).or_default() += 1;
        *regimes.entry(r.regime()).or_default() += 1;
    }
    let list = |m: Vec<(String, usize)>| {
        m.iter()
            .map(|(k, n)| format!("{k} {n}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    println!("motion: {}", list(motions.into_iter().collect::<Vec<_>>()));
    println!(
        "contact regime: {}",
        list(
            regimes
                .into_iter()
                .map(|(k, n)| (k.to_string(), n))
                .collect()
        )
    );
    if let Some(r) = rows
        .iter()
        .filter(|r| r.lyapunov.is_finite())
        .max_by(|a, b| a.lyapunov.total_cmp(&b.lyapunov))
    {
        println!(
            "largest λ {:.4} per period at x = {}, y = {} ({}, K = {:.3}, contact fraction {:.3})",
            r.lyapunov,
            r.x,
            r.y,
            r.motion.map_or("failed".into(), |m| m.label()),
            r.k01,
            r.contact_fraction
        );
    }
}

/// The colour and legend name of a motion class in a map.
fn motion_class(m: Option<Motion>) -> (&'static str, RGBColor) {
    match m {
        Some(Motion::NoContactPeriod1) => ("no-contact P1", RGBColor(205, 205, 205)),
        Some(Motion::Periodic(1)) => ("P1", plot::BLUE_),
        Some(Motion::Periodic(2)) => ("P2", plot::GREEN_),
        Some(Motion::Periodic(3)) => ("P3", plot::ORANGE_),
        Some(Motion::Periodic(4)) => ("P4", plot::PURPLE_),
        Some(Motion::Periodic(_)) => ("P5-P12", RGBColor(140, 86, 75)),
        Some(Motion::QuasiPeriodic) => ("quasi-periodic", RGBColor(188, 189, 34)),
        Some(Motion::Chaotic) => ("chaotic", plot::RED_),
        None => ("failed", RGBColor(0, 0, 0)),
    }
}

/// The colour of a contact regime ([`MapRow::regime`]).
fn regime_color(regime: &str) -> RGBColor {
    match regime {
        "no contact" => RGBColor(205, 205, 205),
        "impacts" => plot::ORANGE_,
        "forward rub" => plot::BLUE_,
        "pressed" => plot::GREEN_,
        "backward whirl" => plot::PURPLE_,
        _ => RGBColor(0, 0, 0),
    }
}

const NOT_COMPUTED: RGBColor = RGBColor(175, 175, 175);

/// A map's axis label: η spelt out, the start's settings with their units.
fn axis_label(name: &str) -> String {
    match name {
        "eta" | "nd.eta" => "η = Ω/ω_n".into(),
        "start.ratio" => "start: ψ'/ω_n".into(),
        "start.radius" => "start: r/c".into(),
        "start.angle" => "start: angle (rad)".into(),
        "section.phase" => "section phase θ0 (rad)".into(),
        "rotor.theta" => "θ at the start (rad)".into(),
        _ => match setup::PARAMETERS.iter().find(|p| p.name == name) {
            Some(p) => format!("{name} ({})", p.unit),
            None => name.to_string(),
        },
    }
}

/// The panels of a two-parameter map over the axes `x` × `y` read back
/// from its file: the motion (period-n, quasi-periodic, chaotic), the contact regime
/// (where the starts end), the largest Lyapunov exponent λ per forcing period (blue negative,
/// red positive; grey where periodic and not computed), the 0–1 test K, the contact time
/// fraction and the time-mean whirl ratio ψ'/Ω (blue backward).
fn panels(rows: &[map::MapRow], x: &map::Axis, y: &map::Axis, case: &Case) -> Vec<plot::MapPanel> {
    // offsets are drawn in units of the clearance
    let c = case.params.clearance;
    let in_c = |a: &map::Axis| matches!(a.name.as_str(), "bearing.xs" | "bearing.ys") && !a.log;
    let coordinates = |a: &map::Axis| {
        let v = a.coordinates();
        if in_c(a) {
            v.iter().map(|v| v / c).collect()
        } else {
            v
        }
    };
    let (xs, ys) = (coordinates(x), coordinates(y));
    let nx = xs.len();
    let label = |a: &map::Axis| {
        if a.log {
            format!("log₁₀ {}", axis_label(&a.name))
        } else if in_c(a) {
            format!("{} / c", a.name)
        } else {
            axis_label(&a.name)
        }
    };
    let blank = |title: String| plot::MapPanel {
        title,
        x_label: label(x),
        y_label: label(y),
        xs: xs.clone(),
        ys: ys.clone(),
        cells: vec![None; nx * ys.len()],
        legend: Vec::new(),
        marks: Vec::new(),
    };
    let law = contact_law_name(case.params.contact_law);
    let mut motion = blank(format!("motion ({law})"));
    let mut regime = blank("contact regime over the sampled periods".into());
    let mut lambda = blank("largest Lyapunov exponent λ per period".into());
    let mut k01 = blank("0–1 test K".into());
    let mut fraction = blank("contact time fraction".into());
    let mut whirl = blank("time-mean whirl ratio ψ'/Ω (blue: backward)".into());
    let finite_max = |f: &dyn Fn(&map::MapRow) -> f64, floor: f64| {
        rows.iter()
            .map(f)
            .filter(|v| v.is_finite())
            .fold(floor, |a, v| a.max(v.abs()))
    };
    let l_scale = finite_max(&|r| r.lyapunov, 0.05);
    let w_scale = finite_max(&|r| r.whirl_time_mean, 0.1);
    let mut classes: Vec<(&str, RGBColor)> = Vec::new();
    let mut regimes: Vec<&str> = Vec::new();
    let mut any_nan = [false; 4];
    for r in rows {
        if r.ix >= nx || r.iy >= ys.len() {
            continue;
        }
        let k = r.ix + nx * r.iy;
        let class = motion_class(r.motion);
        if !classes.contains(&class) {
            classes.push(class);
        }
        motion.cells[k] = Some(class.1);
        let g = r.regime();
        if !regimes.contains(&g) {
            regimes.push(g);
        }
        regime.cells[k] = Some(regime_color(g));
        let value = |v: f64, color: &dyn Fn(f64) -> RGBColor, nan: &mut bool| {
            if v.is_finite() {
                Some(color(v))
            } else {
                *nan = true;
                Some(NOT_COMPUTED)
            }
        };
        lambda.cells[k] = value(
            r.lyapunov,
            &|v| plot::diverging(v / l_scale),
            &mut any_nan[0],
        );
        k01.cells[k] = value(r.k01, &plot::sequential, &mut any_nan[1]);
        fraction.cells[k] = value(r.contact_fraction, &plot::sequential, &mut any_nan[2]);
        whirl.cells[k] = value(
            r.whirl_time_mean,
            &|v| plot::diverging(v / w_scale),
            &mut any_nan[3],
        );
    }
    // legends in a fixed order
    let order = [
        "no-contact P1",
        "P1",
        "P2",
        "P3",
        "P4",
        "P5-P12",
        "quasi-periodic",
        "chaotic",
        "failed",
    ];
    classes.sort_by_key(|c| order.iter().position(|o| *o == c.0));
    motion.legend = classes.iter().map(|(l, c)| (l.to_string(), *c)).collect();
    let regime_order = [
        "no contact",
        "impacts",
        "pressed",
        "forward rub",
        "backward whirl",
        "failed",
    ];
    regimes.sort_by_key(|g| regime_order.iter().position(|o| o == g));
    regime.legend = regimes
        .iter()
        .map(|g| (g.to_string(), regime_color(g)))
        .collect();
    let ticks = |scale: f64, color: &dyn Fn(f64) -> RGBColor| -> Vec<(String, RGBColor)> {
        [1.0, 0.5, 0.0, -0.5, -1.0]
            .iter()
            .map(|t| (format!("{:+.3}", t * scale), color(*t)))
            .collect()
    };
    lambda.legend = ticks(l_scale, &plot::diverging);
    whirl.legend = ticks(w_scale, &plot::diverging);
    let unit: Vec<(String, RGBColor)> = [1.0, 0.75, 0.5, 0.25, 0.0]
        .iter()
        .map(|t| (format!("{t:.2}"), plot::sequential(*t)))
        .collect();
    k01.legend = unit.clone();
    fraction.legend = unit;
    let notes = ["not computed", "too few points", "failed", "failed"];
    for ((panel, nan), note) in [&mut lambda, &mut k01, &mut fraction, &mut whirl]
        .into_iter()
        .zip(any_nan)
        .zip(notes)
    {
        if nan {
            panel.legend.push((note.to_string(), NOT_COMPUTED));
        }
    }
    let mut panels = vec![motion, regime, lambda, k01, fraction, whirl];
    // a basin over the whirl start: mark the friction-driven backward whirl's circular orbit
    let names = (x.name.as_str(), y.name.as_str());
    if let Some(w) = setup::backward_whirl_ratio(&case.params) {
        if let Some(a) = setup::whirl_orbit_radius(&case.params, w) {
            let mark = match names {
                _ if x.log || y.log => None,
                ("start.radius", "start.ratio") => Some((a, w)),
                ("start.ratio", "start.radius") => Some((w, a)),
                _ => None,
            };
            if let Some((mx, my)) = mark {
                for p in &mut panels {
                    p.marks
                        .push((mx, my, format!("dry whip {a:.3} c, {w:.3} ω_n")));
                }
            }
        }
    }
    panels
}
