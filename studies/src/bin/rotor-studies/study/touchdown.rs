//! `touchdown`: one run from the initial state, or its variants of race motion and friction
//! law side by side, with the race's spin-up, the heat before and after rolling and the
//! orbit's ending (docs/touchdown.md).

use std::path::Path;
use std::time::Instant;

use clap::{Args, ValueEnum};
use plotters::style::RGBColor;

use rotor_aux_bearing::model::system::state;
use rotor_aux_bearing::model::{FrictionModel, RaceModel};
use rotor_studies::analysis::history::Sample;
use rotor_studies::analysis::plot::{self, mark, thin, Panel, Series};
use rotor_studies::analysis::setup::{friction_model_name, race_motion_name, Case};
use rotor_studies::analysis::store;
use rotor_studies::analysis::touchdown::{self, RollingBy, TouchdownRun};

use super::{print_case, DrivenSetup, Figure, Out, Result, Study, Written};

/// A touchdown from the initial state (a drop: --amb-active false --gravity 9.81): the
/// race's spin-up and the start of rolling, the friction heat until then and after, how
/// the orbit ends; optionally the race motions and friction laws side by side.
#[derive(Args, Debug)]
pub struct Touchdown {
    #[command(flatten)]
    pub setup: DrivenSetup,
    /// Duration of the run (s)
    #[arg(long, default_value_t = 1.0, value_name = "S")]
    pub duration: f64,
    /// Samples per forcing period (1); events between samples are located exactly
    #[arg(long, default_value_t = 64, value_name = "N")]
    pub per_period: usize,
    /// The window at the end in which the orbit's ending is judged (s) [a quarter of the run]
    #[arg(long, value_name = "S")]
    pub tail: Option<f64>,
    /// Run these variants of the case side by side (same everything else)
    #[arg(long, value_enum, default_value_t = CompareArg::None)]
    pub compare: CompareArg,
    /// Axis of the slip panel ±this (m/s), to see slip at the scale of contact.vSlip
    #[arg(long, value_name = "M/S")]
    pub slip_zoom: Option<f64>,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum CompareArg {
    /// Only the case as set
    None,
    /// race.motion fixed and rotating, with the friction law as set
    Race,
    /// contact.frictionModel regularised and stickSlip, with the race as set
    Friction,
    /// All four combinations of race motion and friction law
    All,
}

/// The runs (label, run) and the window their endings were judged in.
pub struct Results {
    runs: Vec<(String, TouchdownRun)>,
    window: f64,
    started: Instant,
}

/// The variants of `case` that `compare` asks for: (race, friction) pairs.
fn variants(case: &Case, compare: CompareArg) -> Vec<(RaceModel, FrictionModel)> {
    let (race, friction) = (case.params.race_model, case.params.friction_model);
    let races = [RaceModel::Fixed, RaceModel::Rotating];
    let laws = [FrictionModel::Regularised, FrictionModel::StickSlip];
    match compare {
        CompareArg::None => vec![(race, friction)],
        CompareArg::Race => races.iter().map(|&r| (r, friction)).collect(),
        CompareArg::Friction => laws.iter().map(|&f| (race, f)).collect(),
        CompareArg::All => races
            .iter()
            .flat_map(|&r| laws.iter().map(move |&f| (r, f)))
            .collect(),
    }
}

fn label(race: RaceModel, friction: FrictionModel) -> String {
    format!(
        "{} race, {}",
        race_motion_name(race),
        friction_model_name(friction)
    )
}

impl Study for Touchdown {
    type Results = Results;

    const NAME: &'static str = "touchdown";

    fn run(&self, out: &mut Out) -> Result<Results> {
        let a = self;
        let base = a.setup.case()?;
        if !(a.duration > 0.0 && a.duration.is_finite()) {
            return Err(format!("--duration {}: must be positive", a.duration));
        }
        let window = a.tail.unwrap_or(0.25 * a.duration);
        if !(window > 0.0 && window <= a.duration) {
            return Err(format!("--tail {window}: must lie in (0, --duration]"));
        }
        out.prefix()?;
        let started = Instant::now();
        let list = variants(&base, a.compare);
        let mut runs: Vec<(String, TouchdownRun)> = Vec::new();
        for &(race, friction) in &list {
            let mut case = base;
            case.params.race_model = race;
            case.params.friction_model = friction;
            if race == RaceModel::Fixed {
                case.initial[state::OMEGA_R] = 0.0;
            }
            print_case(&case);
            let run = touchdown::run(&case, a.duration, a.per_period)?;
            runs.push((label(race, friction), run));
        }
        let v_eps = base.params.slip_regularisation;
        for (name, run) in &runs {
            let r = touchdown::report(run);
            let t = touchdown::tail(run, window);
            println!("{name}:");
            match r.first_contact {
                Some((t0, v)) => println!(
                    "  first contact at t = {t0:.5} s (δ' = {v:.4} m/s); {} contact onsets; largest N {:.1} N",
                    r.onsets, r.peak_normal_force
                ),
                None if run.samples.first().is_some_and(|s| s.in_contact) => println!(
                    "  in contact from the start; {} contact onsets; largest N {:.1} N",
                    r.onsets, r.peak_normal_force
                ),
                None => println!("  no contact"),
            }
            match r.rolling {
                Some(roll) => println!(
                    "  rolling from t = {:.5} s ({}): ω_r = {:.3} rad/s, R_r ω_r = {:.5} m/s against R Ω + v_t = {:.5} m/s (R Ω / R_r = {:.3} rad/s)",
                    roll.time,
                    match roll.by {
                        RollingBy::StickEvent => "the first stick event",
                        RollingBy::SlipWithinRamp =>
                            "first sample in contact with |v_s| ≤ contact.vSlip",
                    },
                    roll.race_omega,
                    roll.race_omega * run.case.params.race_radius(),
                    roll.rotor_surface_speed,
                    r.rolling_race_omega
                ),
                None => println!("  never rolls (v_s never reached 0 / the ramp of contact.vSlip)"),
            }
            match (r.rolling, r.heat_after) {
                (Some(roll), Some((after, power))) => println!(
                    "  friction heat {:.6} J until rolling, {:.6e} J after ({:.4e} W on average); race drag {:.6} J until rolling, {:.6} J in all",
                    roll.heat, after, power, roll.race_drag, r.race_drag
                ),
                _ => println!(
                    "  friction heat {:.6} J in all; race drag {:.6} J",
                    r.heat, r.race_drag
                ),
            }
            if let (Some(slip), Some((lo, hi)), Some(share)) =
                (r.slip_after, r.race_omega_after, r.rolling_share)
            {
                println!(
                    "  after rolling: {:.1} % of the samples in contact roll ({}), largest |v_s| in contact {:.4e} m/s ({:.4} v_ε), ω_r between {:.3} and {:.3} rad/s",
                    100.0 * share,
                    if run.case.params.friction_model == FrictionModel::StickSlip {
                        "stick"
                    } else {
                        "|v_s| ≤ v_ε"
                    },
                    slip,
                    slip / v_eps,
                    lo,
                    hi
                );
            }
            if run.case.params.friction_model == FrictionModel::StickSlip {
                println!("  stick events {}, slip events {}", r.sticks, r.slips);
            }
            println!(
                "  race.omega at the end {:.3} rad/s; last {:.3} s: {} ({:.1} % of samples in contact, {} onsets, radius {:.4} c mean, {:.4} c largest, {:+.2} turns about the bearing centre = {:+.4} Ω on average, mean whirl ratio in contact {:.4})",
                r.race_omega_end,
                t.to - t.from,
                t.ending.label(),
                100.0 * t.contact_fraction,
                t.onsets,
                t.mean_radius,
                t.max_radius,
                t.turns,
                t.turn_rate,
                t.contact_whirl
            );
            if run.events_lost > 0 {
                println!(
                    "  warning: {} events fell out of the model's event log between samples (use more --per-period)",
                    run.events_lost
                );
            }
        }
        if runs.len() > 1 {
            println!(
                "{:<28} {:>12} {:>14} {:>14} {:>12}  ending",
                "variant", "rolling (s)", "heat until (J)", "heat after (J)", "ω_r end"
            );
            for (name, run) in &runs {
                let r = touchdown::report(run);
                let t = touchdown::tail(run, window);
                let (roll, until, after) = match (r.rolling, r.heat_after) {
                    (Some(x), Some((q, _))) => (
                        format!("{:.5}", x.time),
                        format!("{:.6}", x.heat),
                        format!("{q:.3e}"),
                    ),
                    _ => ("never".into(), format!("{:.6}", r.heat), "-".into()),
                };
                println!(
                    "{name:<28} {roll:>12} {until:>14} {after:>14} {:>12.3}  {} ({:+.2} turns)",
                    r.race_omega_end,
                    t.ending.label(),
                    t.turns
                );
            }
        }
        Ok(Results {
            runs,
            window,
            started,
        })
    }

    fn save(&self, r: &Results, out: &Path) -> Result<Vec<Written>> {
        let mut files = Vec::new();
        for (name, run) in &r.runs {
            let csv = if r.runs.len() == 1 {
                store::with_suffix(out, ".csv")
            } else {
                store::with_suffix(out, &format!("-{}.csv", store::variant_name(&run.case)))
            };
            store::write_history(&csv, &run.samples, &run.case, None)?;
            files.push((csv, Some(format!("{name}: {} samples", run.samples.len()))));
        }
        let events = store::with_suffix(out, "-events.csv");
        let all: Vec<&TouchdownRun> = r.runs.iter().map(|(_, r)| r).collect();
        store::write_events(&events, &all)?;
        files.push((events, Some("every located event".to_string())));
        Ok(files)
    }

    fn plot(&self, r: &Results, size: (u32, u32)) -> Figure {
        let refs: Vec<(String, &TouchdownRun)> =
            r.runs.iter().map(|(n, run)| (n.clone(), run)).collect();
        let (w, h) = size;
        Figure::charts(panels(&refs, r.window, self.slip_zoom), (w, h * 2))
    }

    fn report(&self, r: &Results) {
        println!("done in {:.2} s", r.started.elapsed().as_secs_f64());
    }
}

/// The touchdown runs `runs` (label, run) side by side, one colour each: the orbit over the
/// last `tail` seconds, the radius, the race's surface speed R_r ω_r against R Ω, the slip
/// v_s in contact (its axis ±`slip_zoom` m/s when given), the friction heat, the friction heat
/// after the start of rolling, the race's drag loss and the whirl ratio in contact against
/// t (s); a vertical line in a run's colour marks its start of rolling.
fn panels(runs: &[(String, &TouchdownRun)], tail: f64, slip_zoom: Option<f64>) -> Vec<Panel> {
    const COLORS: [RGBColor; 5] = [
        plot::BLUE_,
        plot::RED_,
        plot::GREEN_,
        plot::ORANGE_,
        plot::PURPLE_,
    ];
    const MAX_POINTS: usize = 600;
    let color = |k: usize| COLORS[k % COLORS.len()];
    const MAX_DOTS: usize = 400;
    let series = |run: &TouchdownRun, f: &dyn Fn(&Sample) -> Option<(f64, f64)>| {
        thin(run.samples.iter().filter_map(f).collect(), MAX_POINTS)
    };
    // dots: every n-th point, so that their density stays that of the samples
    let dots = |run: &TouchdownRun, f: &dyn Fn(&Sample) -> Option<(f64, f64)>| {
        let all: Vec<(f64, f64)> = run.samples.iter().filter_map(f).collect();
        let stride = all.len().div_ceil(MAX_DOTS).max(1);
        all.into_iter().step_by(stride).collect::<Vec<_>>()
    };
    let end = runs
        .iter()
        .filter_map(|r| r.1.samples.last().map(|s| s.t))
        .fold(0.0, f64::max);
    let from = (end - tail).max(0.0);
    let lim = runs
        .iter()
        .flat_map(|(_, r)| r.samples.iter().map(|s| s.radius))
        .fold(1.0, f64::max)
        * 1.05;
    let mut orbit = Panel::new(
        format!("orbit of the rotor centre, t = {from:.3} … {end:.3} s"),
        "X = x/c",
        "Y = y/c",
    )
    .with_circle(1.0, plot::GREY_)
    .x_range(-lim, lim)
    .y_range(-lim, lim);
    let mut radius = Panel::new("radius", "t (s)", "r / c");
    let mut speed = Panel::new(
        "race surface speed R_r ω_r (grey: R Ω; vertical: rolling starts)",
        "t (s)",
        "m/s",
    );
    if let Some((_, r)) = runs.first() {
        let p = &r.case.params;
        let surface = p.contact_radius * r.case.inputs.drive_speed.value;
        speed = speed.with(Series::line(
            vec![(0.0, surface), (end, surface)],
            plot::GREY_,
        ));
    }
    let mut slip = Panel::new("slip v_s in contact", "t (s)", "v_s (m/s)");
    if let Some(z) = slip_zoom {
        slip = slip.y_range(-z, z);
        slip.title = format!("slip v_s in contact (axis ±{z} m/s)");
    }
    let mut heat = Panel::new("friction heat energy.friction", "t (s)", "J");
    // The heat after rolling is small: shown in mJ or µJ (the axis labels have few digits).
    let largest_after = runs
        .iter()
        .filter_map(|(_, r)| {
            let roll = r.rolling?;
            r.samples.last().map(|s| s.friction_energy - roll.heat)
        })
        .fold(0.0, f64::max);
    let (scale, unit) = match largest_after {
        q if q >= 1.0 => (1.0, "J"),
        q if q >= 1e-3 => (1e3, "mJ"),
        _ => (1e6, "µJ"),
    };
    let mut after = Panel::new("friction heat after rolling starts", "t (s)", unit);
    let mut drag = Panel::new("race drag loss energy.raceDrag", "t (s)", "J");
    let mut whirl = Panel::new("whirl ratio ψ'/Ω in contact", "t (s)", "ψ'/Ω");
    for (k, (label, run)) in runs.iter().enumerate() {
        let c = color(k);
        let path: Vec<(f64, f64)> = run
            .samples
            .iter()
            .filter(|s| s.t >= from)
            .map(|s| (s.x, s.y))
            .collect();
        let stride = path.len().div_ceil(2 * MAX_POINTS).max(1);
        orbit = orbit.with(Series::line(path.into_iter().step_by(stride).collect(), c));
        radius = radius.with(Series::line(series(run, &|s| Some((s.t, s.radius))), c));
        speed = speed.with(
            Series::line(series(run, &|s| Some((s.t, s.race_surface_speed))), c)
                .labelled(label.clone()),
        );
        let shown = |v: f64| slip_zoom.is_none_or(|z| v.abs() <= z);
        slip = slip.with(Series::dots(
            dots(run, &|s| {
                (s.in_contact && shown(s.slip)).then_some((s.t, s.slip))
            }),
            c,
        ));
        heat = heat.with(
            Series::line(series(run, &|s| Some((s.t, s.friction_energy))), c)
                .labelled(label.clone()),
        );
        if let Some(r) = run.rolling {
            after = after.with(
                Series::line(
                    series(run, &|s| {
                        (s.t >= r.time).then_some((s.t, scale * (s.friction_energy - r.heat)))
                    }),
                    c,
                )
                .labelled(label.clone()),
            );
        }
        drag = drag.with(Series::line(
            series(run, &|s| Some((s.t, s.race_drag_energy))),
            c,
        ));
        whirl = whirl.with(Series::dots(
            dots(run, &|s| s.in_contact.then_some((s.t, s.whirl_ratio))),
            c,
        ));
    }
    let mut panels = vec![orbit, radius, speed, slip, heat, after, drag, whirl];
    for p in panels.iter_mut().skip(1) {
        p.x_range = Some((0.0, end));
    }
    for (k, (_, run)) in runs.iter().enumerate() {
        if let Some(r) = run.rolling {
            for p in panels.iter_mut().skip(1) {
                *p = mark(std::mem::take(p), r.time, color(k));
            }
        }
    }
    panels
}
