//! `recover`: the recovery after a shock (the specification's row 35, docs/actuator.md,
//! "Recovery after a shock (row 35)"): one run, a bisection of the force, or a map over the
//! force and η for both AMB models side by side.

use std::path::Path;

use clap::Args;
use plotters::style::RGBColor;

use rotor_aux_bearing::model::actuator::AmbModel;
use rotor_studies::analysis::plot::{self, MapPanel, Panel, Series};
use rotor_studies::analysis::recover::{
    self, Outcome, RecoverPoint, RecoverSpec, Recovery, TraceSample,
};
use rotor_studies::analysis::setup::{named, Case};
use rotor_studies::analysis::store;

use super::drop::parse_values;
use super::{print_case, run_points, thread_pool, Figure, Out, Panels, Result, Study, Written};
use crate::model_args::{Defaults, DriveArgs, ModelArgs};

/// The default map: F from 100 to 1500 N (8 values) × η from 0.5 to 1.5 (11 values).
const DEFAULT_MAP: &str = "100:1500:8,0.5:1.5:11";

/// Recovery after a shock: levitated at speed on the AMB's steady orbit, an external force
/// pulse F for τ with the AMB on (along --direction). Prints whether the rotor touches down,
/// the peak normal force, whether and when it is caught again (no contact for 50 forcing
/// periods and within 0.1 c of its steady orbit) or how it stays in contact (rub, backward
/// whirl, bouncing), and how long the actuator sat at its current or slew limits. Every run is
/// repeated from a start perturbed by --perturbation (relative) and a change of outcome is
/// flagged. --bisect brackets the force where the outcome changes; --map runs a grid over F
/// and η for both AMB models. Default: η = 1.5 (at η ≈ 1 the AMB's unbalance orbit exceeds the
/// clearance: no levitated start).
#[derive(Args, Debug)]
pub struct Recover {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub drive: DriveArgs,
    /// The AMB model (amb.actuator): springDamper (the paper's k1, d1) or currents (the
    /// actuator of docs/actuator.md, its current loop closed by a sampled controller)
    #[arg(long = "amb", default_value = "currents", value_name = "MODEL")]
    pub amb: String,
    /// The pulse's force F (N)
    #[arg(long, default_value_t = 1500.0, value_name = "N")]
    pub force: f64,
    /// The pulse's duration τ (s)
    #[arg(long, default_value_t = 1e-3, value_name = "S")]
    pub duration: f64,
    /// The pulse's direction, degrees from +x (−90: along −y)
    #[arg(long, default_value_t = -90.0, value_name = "DEG", allow_hyphen_values = true)]
    pub direction: f64,
    /// Forcing periods under the AMB before the pulse
    #[arg(long, default_value_t = 10.0, value_name = "PERIODS")]
    pub settle: f64,
    /// Forcing periods watched after the pulse at most
    #[arg(long, default_value_t = 120.0, value_name = "PERIODS")]
    pub watch: f64,
    /// The controller's sample period (s), currents only
    #[arg(long = "sample-period", default_value_t = 1e-5, value_name = "S")]
    pub sample_period: f64,
    /// The relative perturbation of the start of each run's twin
    #[arg(long, default_value_t = 1e-9, value_name = "1")]
    pub perturbation: f64,
    /// Bisect the force between F1 and F2 (N) for the change of outcome
    #[arg(long, value_name = "F1:F2", conflicts_with = "map")]
    pub bisect: Option<String>,
    /// Bisection: halvings of the bracket
    #[arg(long, default_value_t = 10, value_name = "N")]
    pub halvings: usize,
    /// The map over F (N) and η, both AMB models [100:1500:8,0.5:1.5:11]
    #[arg(long, value_name = "F1:F2:NF,ETA1:ETA2:NETA", num_args = 0..=1, default_missing_value = DEFAULT_MAP)]
    pub map: Option<String>,
    /// Map: worker threads (default: every core)
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
}

/// One run and its perturbed twin, a bisection, or a map.
pub enum Results {
    Single {
        case: Box<Case>,
        run: Recovery,
        trace: Vec<TraceSample>,
    },
    Bisect {
        runs: Vec<(f64, Outcome, Outcome)>,
        bracket: (f64, f64),
    },
    Map {
        points: Vec<RecoverPoint>,
        forces: Vec<f64>,
        etas: Vec<f64>,
    },
}

/// `F1:F2` of `--bisect`.
fn bracket(text: &str) -> Result<(f64, f64)> {
    let bad = || format!("--bisect {text:?}: expected F1:F2 with F1 < F2, e.g. 600:1000");
    let (a, b) = text.split_once(':').ok_or_else(bad)?;
    let (a, b): (f64, f64) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if !(a.is_finite() && b.is_finite() && a < b) {
        return Err(bad());
    }
    Ok((a, b))
}

impl Recover {
    fn spec(&self) -> RecoverSpec {
        RecoverSpec {
            force: self.force,
            angle: self.direction.to_radians(),
            duration: self.duration,
            settle: self.settle,
            watch: self.watch,
            sample_period: self.sample_period,
            ..RecoverSpec::default()
        }
    }

    fn case(&self) -> Result<Case> {
        let defaults = Defaults {
            eta: 1.5,
            ..Defaults::default()
        };
        let mut case = self.model.case_with(Some(&self.drive), defaults)?;
        case.params.amb_model = named("amb.actuator", &self.amb).map_err(|e| format!("--amb: {e}"))?;
        case.params.validate().map_err(|e| e.to_string())?;
        Ok(case)
    }
}

fn model_name(m: AmbModel) -> &'static str {
    match m {
        AmbModel::SpringDamper => "springDamper",
        AmbModel::Currents => "currents",
    }
}

fn describe_run(r: &Recovery) -> String {
    let caught = match r.caught_after {
        Some(t) => format!("back on the orbit from {:.4} s after the pulse", t),
        None => format!("not caught within {:.4} s after the pulse", r.watched),
    };
    format!(
        "{}: {} contact onsets, peak N = {:.1} N, {caught}; at the current/slew limits {:.5} s; \
largest distance from the orbit {:.4} c, at the end {:.2e} c",
        r.outcome.label(),
        r.contacts,
        r.peak_normal_force,
        r.saturated_time,
        r.max_deviation,
        r.final_deviation
    )
}

impl Study for Recover {
    type Results = Results;

    const NAME: &'static str = "recover";

    fn run(&self, out: &mut Out) -> Result<Results> {
        thread_pool(self.threads)?;
        let case = self.case()?;
        let spec = self.spec();
        spec.check()?;
        out.prefix()?;
        print_case(&case);
        println!(
            "recover: amb.actuator = {}, pulse F = {} N along {}° for τ = {} s after {} forcing periods; \
caught: no contact for {} periods within {} c of the steady orbit, watched {} periods",
            model_name(case.params.amb_model),
            spec.force,
            self.direction,
            spec.duration,
            spec.settle,
            spec.caught_periods,
            spec.caught_radius,
            spec.watch
        );
        if let Some(map) = &self.map {
            let (f, e) = map
                .split_once(',')
                .ok_or_else(|| format!("--map {map:?}: expected F1:F2:NF,ETA1:ETA2:NETA"))?;
            let forces = parse_values("map forces", f)?;
            let etas = parse_values("map η", e)?;
            let (nf, ne) = (forces.len(), etas.len());
            let todo = 2 * nf * ne;
            println!(
                "map: F {} … {} N ({nf}) × η {} … {} ({ne}), both AMB models, each point \
run twice (start perturbed by {}): {todo} points on {} threads",
                forces[0],
                forces[nf - 1],
                etas[0],
                etas[ne - 1],
                self.perturbation,
                rayon::current_num_threads()
            );
            let points = run_points(
                todo,
                "point",
                |on| Ok(recover::run_map(&case, &spec, &forces, &etas, self.perturbation, on)),
                |_| Ok(()),
                |_| None,
            )?;
            return Ok(Results::Map {
                points,
                forces,
                etas,
            });
        }
        if let Some(b) = &self.bisect {
            let (runs, bracket) = recover::bisect(
                &case,
                &spec,
                bracket(b)?,
                self.halvings,
                self.perturbation,
            )?;
            for (f, a, b) in &runs {
                let flip = if a.class() != b.class() {
                    format!(" (perturbed start: {})", b.label())
                } else {
                    String::new()
                };
                println!("F = {f:.3} N: {}{flip}", a.label());
            }
            println!(
                "boundary between F = {:.3} N and F = {:.3} N ({}, η = {:.4})",
                bracket.0,
                bracket.1,
                model_name(case.params.amb_model),
                case.eta()
            );
            return Ok(Results::Bisect { runs, bracket });
        }
        let mut trace = Vec::new();
        let run = recover::run_traced(&case, &spec, Some(&mut trace))?;
        let perturbed = recover::run(
            &case,
            &RecoverSpec {
                perturbation: self.perturbation,
                ..spec
            },
        )?;
        println!("{}", describe_run(&run));
        if perturbed.outcome != run.outcome {
            println!(
                "the start perturbed by {} changes it: {}",
                self.perturbation,
                describe_run(&perturbed)
            );
        } else {
            println!(
                "the start perturbed by {} gives the same outcome",
                self.perturbation
            );
        }
        Ok(Results::Single {
            case: Box::new(case),
            run,
            trace,
        })
    }

    fn save(&self, r: &Results, out: &Path) -> Result<Vec<Written>> {
        let csv = store::with_suffix(out, ".csv");
        match r {
            Results::Single { trace, .. } => {
                store::write_csv(&csv, "t,r_over_c,orbit_distance_over_c,N,ix,iy", |w| {
                    for s in trace {
                        writeln!(w, "{},{},{},{},{},{}", s[0], s[1], s[2], s[3], s[4], s[5])?;
                    }
                    Ok(())
                })?;
                Ok(vec![(csv, Some("the check samples".into()))])
            }
            Results::Bisect { runs, .. } => {
                store::write_csv(&csv, "F,outcome,outcome_perturbed", |w| {
                    for (f, a, b) in runs {
                        writeln!(w, "{f},{},{}", a.label(), b.label())?;
                    }
                    Ok(())
                })?;
                Ok(vec![(csv, Some("one row per force run".into()))])
            }
            Results::Map { points, .. } => {
                store::write_csv(
                    &csv,
                    "amb,eta,F,outcome,outcome_perturbed,flips,contacts,peak_N,caught_after,saturated_time,error",
                    |w| {
                        for p in points {
                            let (label, contacts, peak, caught, sat, err) = match &p.run {
                                Ok(r) => (
                                    r.outcome.label().to_string(),
                                    r.contacts.to_string(),
                                    r.peak_normal_force,
                                    r.caught_after.unwrap_or(f64::NAN),
                                    r.saturated_time,
                                    String::new(),
                                ),
                                Err(e) => (
                                    "failed".into(),
                                    String::new(),
                                    f64::NAN,
                                    f64::NAN,
                                    f64::NAN,
                                    e.replace(',', ";"),
                                ),
                            };
                            let twin = p
                                .perturbed
                                .as_ref()
                                .map_or("failed", |r| r.outcome.label());
                            writeln!(
                                w,
                                "{},{},{},{label},{twin},{},{contacts},{peak},{caught},{sat},{err}",
                                model_name(p.model),
                                p.eta,
                                p.force,
                                p.flips()
                            )?;
                        }
                        Ok(())
                    },
                )?;
                Ok(vec![(csv, Some("one row per point and AMB model".into()))])
            }
        }
    }

    fn plot(&self, r: &Results, (w, h): (u32, u32)) -> Figure {
        match r {
            Results::Single {
                case, run, trace, ..
            } => {
                let t0 = run.pulse_start;
                let series = |k: usize| trace.iter().map(|s| ((s[0] - t0) * 1e3, s[k])).collect();
                let x = "t after the pulse's start (ms)";
                let title = format!(
                    "{}, η = {:.3}: {}",
                    model_name(case.params.amb_model),
                    case.eta(),
                    run.outcome.label()
                );
                let panels = vec![
                    Panel::new(title, x, "r/c")
                        .with(Series::line(series(1), plot::BLUE_).labelled("r/c")),
                    Panel::new("distance from the steady orbit", x, "d/c")
                        .with(Series::line(series(2), plot::ORANGE_)),
                    Panel::new("normal force", x, "N (N)")
                        .with(Series::line(series(3), plot::RED_)),
                    Panel::new("control currents", x, "i (A)")
                        .with(Series::line(series(4), plot::BLUE_).labelled("i_x"))
                        .with(Series::line(series(5), plot::GREEN_).labelled("i_y")),
                ];
                Figure::charts(panels, (w, h))
            }
            Results::Bisect { runs, bracket } => {
                let pts = |k: bool| {
                    runs.iter()
                        .map(|(f, a, b)| (*f, if k { b } else { a }.class() as f64))
                        .collect()
                };
                let panel = Panel::new(
                    format!(
                        "bisection: boundary in [{:.2}, {:.2}] N",
                        bracket.0, bracket.1
                    ),
                    "F (N)",
                    "outcome (0 no touchdown, 1 caught, 2 not caught)",
                )
                .with(Series::dots(pts(false), plot::BLUE_).labelled("start"))
                .with(Series::dots(pts(true), plot::RED_).labelled("perturbed"));
                Figure::charts(vec![panel], (w, h / 2))
            }
            Results::Map {
                points,
                forces,
                etas,
            } => Figure {
                panels: Panels::Map(map_panels(points, forces, etas)),
                size: (w, h / 2),
            },
        }
    }
}

const CLASSES: [(&str, RGBColor); 4] = [
    ("no touchdown", RGBColor(205, 205, 205)),
    ("caught", plot::GREEN_),
    ("not caught (held in contact, or off the orbit)", plot::RED_),
    ("failed", RGBColor(0, 0, 0)),
];

/// The map's two panels, spring–damper and currents: a cell per (F, η) coloured by the
/// outcome's class, white where there is no levitated start, a cross where the perturbed
/// start's class differs.
fn map_panels(points: &[RecoverPoint], forces: &[f64], etas: &[f64]) -> Vec<MapPanel> {
    [AmbModel::SpringDamper, AmbModel::Currents]
        .into_iter()
        .map(|model| {
            let mut panel = MapPanel {
                title: format!("recovery, amb.actuator = {}", model_name(model)),
                x_label: "F (N)".into(),
                y_label: "η = Ω/ω_n".into(),
                xs: forces.to_vec(),
                ys: etas.to_vec(),
                cells: vec![None; forces.len() * etas.len()],
                legend: CLASSES.iter().map(|(l, c)| (l.to_string(), *c)).collect(),
                marks: Vec::new(),
            };
            panel
                .legend
                .push(("no levitated start".into(), RGBColor(255, 255, 255)));
            for p in points.iter().filter(|p| p.model == model) {
                let k = p.ix + forces.len() * p.iy;
                panel.cells[k] = match &p.run {
                    Ok(r) => Some(CLASSES[r.outcome.class()].1),
                    Err(e) if e.contains("levitated") => None,
                    Err(_) => Some(CLASSES[3].1),
                };
                if p.flips() {
                    panel.marks.push((p.force, p.eta, "flips".into()));
                }
            }
            panel
        })
        .collect()
}
