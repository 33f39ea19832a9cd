//! `drop`: the standard touchdown test from the levitated state, one drop or a resumable
//! parallel sweep of one parameter (docs/touchdown.md section 5).

use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use rayon::prelude::*;
use plotters::style::RGBColor;

use rotor_aux_bearing::model::RaceModel;
use rotor_studies::analysis::drop::{
    self, DropFigures, DropPoint, DropRun, DropSpec, FIGURE_COLUMNS,
};
use rotor_studies::analysis::ensemble::{self, store::Store as EnsembleStore, Ensemble};
use rotor_studies::analysis::history::Sample;
use rotor_studies::analysis::plot::{self, mark, thin, Panel, Series};
use rotor_studies::analysis::store::{self, ResumableTable};
use rotor_studies::analysis::sweep::linspace;
use rotor_studies::analysis::Case;

use super::two_plane::{self, ModelChoice};
use super::{param_label, points_to_run, print_case, run_points, thread_pool};
use super::{DriveModeArg, Figure, Out, Result, Study, Written};
use crate::model_args::{describe, Defaults, DriveArgs, ModelArgs};

/// The standard touchdown test: levitated at speed on the AMB's steady orbit, the AMB
/// (and in torque mode the drive) fails at --t-fail, the rotor falls, touches down, the
/// race spins up. Prints and writes the first impact (time, velocity, force), the largest
/// force and penetration, when the race rolls, the backward-whirl onset, the friction heat
/// and the speeds after a given time; with --sweep, the same per point of a parameter,
/// in parallel and resumable. Defaults: gravity 9.81 m/s², η = 1.5.
#[derive(Args, Debug)]
pub struct Drop {
    /// The model: planar (RotorAuxBearing) or two-bearings (RotorTwoBearings: both AMBs fail,
    /// the figures per bearing, the settings from --scenario by its FMU names;
    /// docs/two-planes.md section 9)
    #[arg(long = "model", value_enum, default_value_t = ModelChoice::Planar)]
    pub which: ModelChoice,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub drive: DriveArgs,
    /// The AMB fails (amb.active = false) at this time (s); levitated before
    #[arg(long = "t-fail", default_value_t = 0.01, value_name = "S")]
    pub t_fail: f64,
    /// The drive: speed (Ω prescribed and held) or torque (Ω a state, the drive off at
    /// --drive-fail)
    #[arg(long = "drive-mode", value_enum, default_value_t = DriveModeArg::Speed)]
    pub drive_mode: DriveModeArg,
    /// The drive fails (zero torque) at this time (s), torque mode only [--t-fail]
    #[arg(long = "drive-fail", value_name = "S")]
    pub drive_fail: Option<f64>,
    /// Run time after the AMB's failure (s)
    #[arg(long, default_value_t = 1.0, value_name = "S")]
    pub duration: f64,
    /// Samples per forcing period (1); events between samples are located exactly
    #[arg(long, default_value_t = 64, value_name = "N")]
    pub per_period: usize,
    /// Read the speeds Ω and ω_r this long after the AMB's failure (s) [--duration]
    #[arg(long = "speed-after", value_name = "S")]
    pub speed_after: Option<f64>,
    /// Backward whirl sets in once whirl.backward (in contact, ψ'/Ω < -0.01) has held at
    /// every sample for this many forcing periods (1)
    #[arg(long = "whirl-periods", default_value_t = 1.0, value_name = "PERIODS")]
    pub whirl_periods: f64,
    /// Sweep a parameter (eta, drive.Omega, clearance, contact.mu, race.J, … any FMU
    /// parameter name) over N evenly spaced values from FROM to TO, both included
    #[arg(long, num_args = 2, value_names = ["NAME", "FROM:TO:N"])]
    pub sweep: Option<Vec<String>>,
    /// Sweep: worker threads (default: every core)
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Sweep: start over instead of resuming the points already in the output file
    #[arg(long)]
    pub fresh: bool,
    /// Run the ensemble of FILE (docs/ensembles.md) on the worker threads instead: one row
    /// per case in <--out>/cases.csv, resumed where a run stopped; the ensemble file says
    /// everything (the model and drop flags above do not apply)
    #[arg(long, value_name = "FILE", conflicts_with = "sweep")]
    pub ensemble: Option<PathBuf>,
    /// With --ensemble of a RotorTwoBearings file: also record every case at each
    /// communication point and write each bearing's whirl direction and the phase between the
    /// two stations' orbits (cylindrical or conical) into <--out>/whirl.csv, with their counts
    /// (docs/two-planes.md, "Drop statistics"); not resumed
    #[arg(long, requires = "ensemble")]
    pub whirl: bool,
}

/// One drop, or the points of a sweep read back from its file.
pub enum Results {
    Single {
        run: Box<DropRun>,
        elapsed: f64,
    },
    Sweep {
        points: Vec<DropPoint>,
        param: String,
        path: PathBuf,
    },
    /// A two-plane drop (--model two-bearings).
    TwoPlane(Box<two_plane::Recorded>),
    /// An ensemble's store and the outputs' values of the cases that ran.
    Ensemble {
        path: PathBuf,
        outputs: Vec<(&'static str, Vec<f64>)>,
    },
}

/// The drop's defaults where neither the scenario nor a flag says: gravity on, and a speed
/// at which the AMB holds the rotor clear (at η = 1 the linear unbalance orbit would be
/// 2.8 c).
pub const DEFAULTS: Defaults = Defaults {
    gravity: 9.81,
    eta: 1.5,
};

fn spec(a: &Drop) -> DropSpec {
    DropSpec {
        t_fail: a.t_fail,
        drive_fail: a.drive_fail,
        drive_mode: match a.drive_mode {
            DriveModeArg::Speed => drop::DriveMode::Speed,
            DriveModeArg::Torque => drop::DriveMode::Torque,
        },
        duration: a.duration,
        per_period: a.per_period,
        speed_after: a.speed_after.unwrap_or(a.duration),
        whirl_periods: a.whirl_periods,
    }
}

/// `FROM:TO:N` of `--sweep` (the flag and what it is: `sweep values`), also of `recover --map`.
pub(super) fn parse_values(flag: &str, text: &str) -> Result<Vec<f64>> {
    let bad = || format!("--{flag} {text:?}: expected FROM:TO:N, e.g. 0.05:0.3:11");
    let parts: Vec<&str> = text.split(':').collect();
    let [from, to, n] = parts[..] else {
        return Err(bad());
    };
    let (from, to): (f64, f64) = (
        from.trim().parse().map_err(|_| bad())?,
        to.trim().parse().map_err(|_| bad())?,
    );
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if n == 0 || !from.is_finite() || !to.is_finite() || (n == 1 && from != to) {
        return Err(format!(
            "{}: N ≥ 1 finite values (N = 1 needs FROM = TO)",
            bad()
        ));
    }
    Ok(linspace(from, to, n))
}

impl Study for Drop {
    type Results = Results;

    const NAME: &'static str = "drop";

    fn name(&self) -> &'static str {
        match (&self.sweep, &self.ensemble) {
            (_, Some(_)) => "drop-ensemble",
            (None, None) => Self::NAME,
            (Some(_), None) => "drop-sweep",
        }
    }

    fn run(&self, out: &mut Out) -> Result<Results> {
        if let Some(file) = &self.ensemble {
            thread_pool(self.threads)?;
            return run_ensemble(file, &out.prefix()?, self.whirl);
        }
        if self.which == ModelChoice::TwoBearings {
            return self.two_plane(out);
        }
        let case = self.model.case_with(Some(&self.drive), DEFAULTS)?;
        let spec = spec(self);
        spec.check()?;
        match &self.sweep {
            None => {
                out.prefix()?;
                print_case(&case);
                println!("{}", describe_drop(&case, &spec)?);
                let started = Instant::now();
                let run = drop::run(&case, &spec)?;
                let elapsed = started.elapsed().as_secs_f64();
                print_figures(&run);
                Ok(Results::Single {
                    run: Box::new(run),
                    elapsed,
                })
            }
            Some(v) => sweep(self, &case, &spec, &v[0], &parse_values("sweep values", &v[1])?, out),
        }
    }

    fn save(&self, r: &Results, out: &Path) -> Result<Vec<Written>> {
        match r {
            Results::Single { run, .. } => {
                let csv = store::with_suffix(out, ".csv");
                store::write_history(&csv, &run.record.samples, &run.record.case, None)?;
                let events = store::with_suffix(out, "-events.csv");
                store::write_events(&events, &[&run.record])?;
                let table = store::with_suffix(out, "-figures.csv");
                store::write_csv(&table, &FIGURE_COLUMNS.join(","), |w| {
                    writeln!(w, "{}", run.figures.fields().join(","))
                })?;
                Ok(vec![
                    (csv, Some(format!("{} samples", run.record.samples.len()))),
                    (events, Some("every located event".into())),
                    (table, Some("the figures".into())),
                ])
            }
            Results::Sweep { path, .. } => {
                Ok(vec![(path.clone(), Some("one row per point".into()))])
            }
            Results::Ensemble { path, .. } => {
                Ok(vec![(path.clone(), Some("one row per case".into()))])
            }
            Results::TwoPlane(r) => two_plane::save(r, out),
        }
    }

    fn plot(&self, r: &Results, (w, h): (u32, u32)) -> Figure {
        let panels = match r {
            Results::Single { run, .. } => panels(run),
            Results::Sweep { points, param, .. } => sweep_panels(points, param),
            Results::Ensemble { outputs, .. } => ecdf_panels(outputs),
            Results::TwoPlane(r) => two_plane::panels(r),
        };
        Figure::charts(panels, (w, h * 3 / 2))
    }

    fn report(&self, r: &Results) {
        match r {
            Results::Single { elapsed, .. } => println!("done in {elapsed:.3} s"),
            Results::TwoPlane(r) => println!("done in {:.3} s", r.elapsed),
            _ => {}
        }
    }
}

impl Drop {
    /// The two-plane drop: levitated (rotor.startLevitated), both AMBs fail at --t-fail,
    /// --duration after it; speed mode only (the two-plane model has no torque mode yet).
    fn two_plane(&self, out: &mut Out) -> Result<Results> {
        if self.sweep.is_some() || self.drive_mode != DriveModeArg::Speed {
            return Err(
                "--model two-bearings: one drop in speed mode (no --sweep, no --drive-mode torque)"
                    .into(),
            );
        }
        out.prefix()?;
        let r = two_plane::run(
            &self.model,
            &self.drive,
            DEFAULTS.gravity,
            Some(self.t_fail),
            self.duration,
            self.per_period,
        )?;
        println!(
            "drop (two planes): levitated at Ω = {:.2} rad/s on the AMBs' steady orbit; both AMBs fail at t_fail = {} s; {} s after the failure, {} samples per forcing period",
            r.omega, self.t_fail, self.duration, self.per_period
        );
        two_plane::print_drop(&r, self.t_fail);
        Ok(Results::TwoPlane(Box::new(r)))
    }
}

/// The set-up of a drop, for printing and for the sweep's fingerprint.
fn setup_line(spec: &DropSpec) -> String {
    format!(
        "t_fail={} drive_mode={} drive_fail={} duration={} per_period={} speed_after={} whirl_periods={}",
        spec.t_fail,
        spec.drive_mode.label(),
        spec.drive_fail_time(),
        spec.duration,
        spec.per_period,
        spec.speed_after,
        spec.whirl_periods
    )
}

fn describe_drop(case: &Case, spec: &DropSpec) -> Result<String> {
    drop::levitated(case)?;
    let o = drop::levitated_orbit(case);
    let c = case.params.clearance;
    Ok(format!(
        "drop: levitated at Ω = {:.2} rad/s (η = {:.4}) on the AMB's steady orbit: static sag to (x, y) = ({:.4}, {:.4}) µm, unbalance orbit radius {:.4} µm ({:.4} c), reaching {:.4} c from the bearing centre; the AMB fails at t_fail = {} s; drive: {} ({}); {} s after the failure, {} samples per forcing period",
        case.inputs.drive_speed.value,
        case.eta(),
        1e6 * o.centre[0],
        1e6 * o.centre[1],
        1e6 * o.radius,
        o.radius / c,
        o.reach / c,
        spec.t_fail,
        spec.drive_mode.label(),
        match spec.drive_mode {
            drop::DriveMode::Speed => "Ω prescribed, held after the failure".to_string(),
            drop::DriveMode::Torque =>
                format!("zero torque from t = {} s", spec.drive_fail_time()),
        },
        spec.duration,
        spec.per_period
    ))
}

fn or_none(v: Option<f64>, f: impl Fn(f64) -> String) -> String {
    v.map_or("–".into(), f)
}

/// The figures of one drop in words.
fn print_figures(run: &DropRun) {
    let f = &run.figures;
    let case = &run.record.case;
    match (f.impact_time, f.impact_velocity, f.impact_force) {
        (Some(t), Some(v), Some(n)) => println!(
            "  first impact {:.6} ms after the failure: velocity δ' = {v:.6} m/s, largest N of that contact {n:.2} N",
            1e3 * t
        ),
        _ => println!("  no impact"),
    }
    println!(
        "  largest N {:.2} N ({:.6} s after the failure), largest penetration δ = {:.4} µm ({:.6} s after); {} contact onsets",
        f.peak_force,
        run.peak_force.time - run.spec.t_fail,
        1e6 * f.max_penetration,
        run.peak_penetration.time - run.spec.t_fail,
        f.onsets
    );
    match (case.params.race_model, f.rolling_time) {
        (RaceModel::Fixed, _) => println!("  race: fixed (it never rolls)"),
        (RaceModel::Rotating, Some(t)) => println!(
            "  the race rolls {t:.6} s after the failure ({}); friction heat until then {:.6} J",
            match run.record.rolling.map(|r| r.by) {
                Some(rotor_studies::analysis::touchdown::RollingBy::StickEvent) =>
                    "the first stick event",
                _ => "first sample in contact with |v_s| ≤ contact.vSlip",
            },
            f.heat_until_rolling.unwrap_or(f64::NAN)
        ),
        (RaceModel::Rotating, None) => println!("  the race never rolls"),
    }
    match (f.whirl_time, f.whirl_speed) {
        (Some(t), Some(w)) => println!(
            "  backward whirl from {t:.6} s after the failure, at Ω = {w:.2} rad/s (whirl.backward at every sample for {} forcing period(s) from there)",
            run.spec.whirl_periods
        ),
        _ => println!(
            "  no backward whirl (whirl.backward never held for {} forcing period(s))",
            run.spec.whirl_periods
        ),
    }
    println!(
        "  friction heat {:.6} J, race drag {:.6} J; {} s after the failure: Ω = {:.3} rad/s, ω_r = {:.3} rad/s; the orbit {} over the last quarter",
        f.heat,
        f.race_drag,
        f.after_time,
        f.speed_after,
        f.race_speed_after,
        f.ending.label()
    );
    if f.events_lost > 0 {
        println!(
            "  warning: {} events fell out of the model's event log between samples (use more --per-period)",
            f.events_lost
        );
    }
}

/// A swept value, with six significant digits at least.
fn value(v: f64) -> String {
    if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e6) {
        format!("{v:.4e}")
    } else {
        format!("{v:.6}")
    }
}

/// The sweep's table, one line per point.
fn print_table(points: &[DropPoint], param: &str) {
    println!(
        "{:>12} {:>10} {:>10} {:>10} {:>9} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10}  ending",
        param,
        "v_imp m/s",
        "N_imp N",
        "N_peak N",
        "δmax µm",
        "t_roll s",
        "t_whirl s",
        "Ω_whirl",
        "heat J",
        "Ω after",
        "ω_r after"
    );
    for p in points {
        match &p.figures {
            Ok(f) => println!(
                "{:>12} {:>10} {:>10} {:>10.2} {:>9.4} {:>10} {:>10} {:>10} {:>10.5} {:>10.3} {:>10.3}  {}",
                value(p.value),
                or_none(f.impact_velocity, |v| format!("{v:.6}")),
                or_none(f.impact_force, |v| format!("{v:.2}")),
                f.peak_force,
                1e6 * f.max_penetration,
                or_none(f.rolling_time, |v| format!("{v:.5}")),
                or_none(f.whirl_time, |v| format!("{v:.5}")),
                or_none(f.whirl_speed, |v| format!("{v:.2}")),
                f.heat,
                f.speed_after,
                f.race_speed_after,
                f.ending.key()
            ),
            Err(e) => println!("{:>12} failed: {e}", value(p.value)),
        }
    }
}

fn sweep(
    a: &Drop,
    case: &Case,
    spec: &DropSpec,
    param: &str,
    values: &[f64],
    out: &mut Out,
) -> Result<Results> {
    thread_pool(a.threads)?;
    let out = out.prefix()?;
    let mut probe = *case;
    for &v in values {
        probe.set(param, v)?;
    }
    print_case(case);
    let config = format!(
        "rotor-studies drop sweep={param} values={} {} | {}",
        values
            .iter()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join(" "),
        setup_line(spec),
        describe(case)
    );
    let path = store::with_suffix(&out, "-points.csv");
    let header = drop::sweep_header(param);
    let (mut table, rows) = ResumableTable::open(&path, &config, &header, a.fresh, |l| {
        DropPoint::parse(l).is_some_and(|p| p.index < values.len())
    })?;
    let finished: HashSet<usize> = rows
        .iter()
        .filter_map(|l| DropPoint::parse(l))
        .map(|p| p.index)
        .collect();
    let todo = values.len() - finished.len();
    println!(
        "drop sweep of {param} over {} values ({} … {}), {}; {}",
        values.len(),
        values[0],
        values[values.len() - 1],
        setup_line(spec),
        points_to_run(todo, finished.len())
    );
    run_points(
        todo,
        "drop",
        |on_point| drop::sweep(case, spec, param, values, &finished, on_point),
        |p| table.append(&p.row()),
        |p| {
            p.figures
                .as_ref()
                .err()
                .map(|e| format!("point {param} = {}: {e}", p.value))
        },
    )?;
    let mut points: Vec<DropPoint> = store::read_rows(&path, &config, &header)?
        .iter()
        .filter_map(|l| DropPoint::parse(l))
        .collect();
    points.sort_by_key(|p| p.index);
    points.dedup_by_key(|p| p.index);
    print_table(&points, param);
    Ok(Results::Sweep {
        points,
        param: param.to_string(),
        path,
    })
}

/// Runs the ensemble of `file` into the store `dir` on the rayon pool, appending each case's
/// row as it finishes (docs/ensembles.md).
fn run_ensemble(file: &Path, dir: &Path, whirl: bool) -> Result<Results> {
    let text = std::fs::read_to_string(file).map_err(|e| format!("{}: {e}", file.display()))?;
    let e = Ensemble::parse(&text).map_err(|err| format!("{}: {err}", file.display()))?;
    let mut store = EnsembleStore::open(dir, &e)?;
    let todo: Vec<u64> = (0..e.cases()).filter(|i| !store.done.contains(i)).collect();
    println!(
        "ensemble {}: {} cases, {}",
        file.display(),
        e.cases(),
        points_to_run(todo.len(), store.done.len())
    );
    let path = store.path.clone();
    run_points(
        todo.len(),
        "case",
        |on_case| {
            Ok(todo
                .par_iter()
                .map(|&i| {
                    let outcome = ensemble::case::run(&e, i);
                    let row = (i, ensemble::store::row(&e, i, &outcome), outcome.err());
                    on_case(&row);
                    row
                })
                .collect())
        },
        |(i, row, _)| store.append(*i, row),
        |(i, _, err)| err.as_ref().map(|err| format!("case {i}: {err}")),
    )?;
    if whirl {
        whirl_table(&e, dir)?;
    }
    Ok(Results::Ensemble {
        outputs: read_outputs(&path, &e)?,
        path,
    })
}

/// Each case of the RotorTwoBearings ensemble `e` recorded at every communication point
/// (two_plane::record_case: the store's procedure) and its whirl per bearing and the phase
/// between the stations' orbits after the failure, into `dir`/whirl.csv; prints the counts.
fn whirl_table(e: &Ensemble, dir: &Path) -> Result<()> {
    use rotor_studies::analysis::two_plane::{record_case, Shape, Whirl};
    if e.model.name != "RotorTwoBearings" {
        return Err(format!("--whirl: model {} is not RotorTwoBearings", e.model.name));
    }
    let figures: Vec<_> = (0..e.cases())
        .into_par_iter()
        .map(|i| record_case(e.clone(), i).map(|r| r.drop_figures(e.run.fail)))
        .collect::<Result<_>>()?;
    let path = dir.join("whirl.csv");
    store::write_csv(
        &path,
        "case,first,bearingA.whirl,bearingA.momentum,bearingB.whirl,bearingB.momentum,phase,shape,\
         bearingA.rollingTime,bearingA.rollingHeat,bearingB.rollingTime,bearingB.rollingHeat",
        |w| {
            for (i, f) in figures.iter().enumerate() {
                // The start of rolling per bearing (time after the failure, heat until then):
                // empty where the race does not roll.
                let rolling = |k: usize| {
                    f.bearing[k]
                        .rolling
                        .map_or(",".to_string(), |(t, q)| format!("{t},{q}"))
                };
                writeln!(
                    w,
                    "{i},{},{},{},{},{},{},{},{},{}",
                    f.first().label(),
                    f.bearing[0].whirl.label(),
                    f.bearing[0].angular_momentum,
                    f.bearing[1].whirl.label(),
                    f.bearing[1].angular_momentum,
                    f.phase.to_degrees(),
                    f.shape.label(),
                    rolling(0),
                    rolling(1)
                )?;
            }
            Ok(())
        },
    )?;
    let n = figures.len();
    for (k, name) in ["A", "B"].into_iter().enumerate() {
        let backward = figures
            .iter()
            .filter(|f| f.bearing[k].whirl == Whirl::Backward)
            .count();
        println!("  bearing {name}: backward whirl in {backward} of {n} cases");
        if figures.first().is_some_and(|f| f.race_rotating) {
            let mut times: Vec<f64> = figures
                .iter()
                .filter_map(|f| f.bearing[k].rolling.map(|(t, _)| t))
                .collect();
            times.sort_by(f64::total_cmp);
            let q = |p: f64| times.get(((times.len().max(1) - 1) as f64 * p).round() as usize);
            match (q(0.25), q(0.5), q(0.75)) {
                (Some(a), Some(m), Some(b)) => println!(
                    "  bearing {name}: the race rolls in {} of {n} cases, from {m:.4} s after the \
                     failure in the median (quartiles {a:.4}–{b:.4} s of those that roll)",
                    times.len()
                ),
                _ => println!("  bearing {name}: the race rolls in none of the {n} cases"),
            }
        }
    }
    let conical = figures.iter().filter(|f| f.shape == Shape::Conical).count();
    let mut phase: Vec<f64> = figures.iter().map(|f| f.phase.to_degrees().abs()).collect();
    phase.sort_by(f64::total_cmp);
    let q = |p: f64| phase.get(((n.max(1) - 1) as f64 * p).round() as usize).copied();
    println!(
        "  conical whirl (the stations' orbits more than 90° apart) in {conical} of {n} cases; \
         |phase| quartiles {:.1}°, {:.1}°, {:.1}°",
        q(0.25).unwrap_or(f64::NAN),
        q(0.5).unwrap_or(f64::NAN),
        q(0.75).unwrap_or(f64::NAN)
    );
    println!("wrote {} (one row per case)", path.display());
    Ok(())
}

/// The values of each Real output over the cases in the store that ran.
fn read_outputs(path: &Path, e: &Ensemble) -> Result<Vec<(&'static str, Vec<f64>)>> {
    let text = std::fs::read_to_string(path).map_err(|err| format!("{}: {err}", path.display()))?;
    let first = 1 + e.varied().len();
    let mut outputs: Vec<(&'static str, Vec<f64>)> =
        e.outputs.iter().map(|v| (v.name, Vec::new())).collect();
    for line in text.lines().skip(1).filter(|l| !l.ends_with('"')) {
        let fields: Vec<&str> = line.split(',').collect();
        for (k, (_, values)) in outputs.iter_mut().enumerate() {
            if let Some(x) = fields.get(first + k).and_then(|f| f.parse().ok()) {
                values.push(x);
            }
        }
    }
    Ok(outputs)
}

/// The empirical CDF of each Real output of an ensemble (up to six).
fn ecdf_panels(outputs: &[(&'static str, Vec<f64>)]) -> Vec<Panel> {
    outputs
        .iter()
        .filter(|(_, v)| v.len() > 1)
        .take(6)
        .map(|(name, values)| {
            let mut sorted = values.clone();
            sorted.sort_by(f64::total_cmp);
            let n = sorted.len() as f64;
            let points = sorted
                .iter()
                .enumerate()
                .map(|(k, &x)| (x, (k + 1) as f64 / n))
                .collect();
            Panel::new(format!("{name}: empirical CDF over {n} cases"), *name, "fraction ≤")
                .with(Series::line(points, plot::BLUE_))
        })
        .collect()
}

/// A drop (docs/touchdown.md section 5) against the time since the AMB's failure: the orbit
/// (grey while levitated), the radius, the contact force, the speeds Ω of the rotor and ω_r of
/// the race (grey: R Ω / R_r, the race's speed when rolling), the friction heat and the race's
/// drag loss, and the whirl ratio in contact with the backward-whirl threshold; vertical lines
/// mark the first impact (red), the start of rolling (green) and the backward-whirl onset
/// (purple).
fn panels(run: &DropRun) -> Vec<Panel> {
    const MAX_POINTS: usize = 1200;
    let rec = &run.record;
    let p = &rec.case.params;
    let t_fail = run.spec.t_fail;
    let f = &run.figures;
    let k1c = p.amb_stiffness * p.clearance;
    let series = |g: &dyn Fn(&Sample) -> Option<(f64, f64)>| {
        thin(rec.samples.iter().filter_map(g).collect(), MAX_POINTS)
    };
    let path = |after: bool| -> Vec<(f64, f64)> {
        let pts: Vec<(f64, f64)> = rec
            .samples
            .iter()
            .filter(|s| (s.t >= t_fail) == after)
            .map(|s| (s.x, s.y))
            .collect();
        let stride = pts.len().div_ceil(4 * MAX_POINTS).max(1);
        pts.into_iter().step_by(stride).collect()
    };
    let lim = rec.samples.iter().map(|s| s.radius).fold(1.0, f64::max) * 1.05;
    let orbit = Panel::new(
        format!(
            "orbit, η = {:.4} (grey: levitated until the AMB fails)",
            rec.case.eta()
        ),
        "X = x/c",
        "Y = y/c",
    )
    .with_circle(1.0, plot::GREY_)
    .with(Series::line(path(false), plot::GREY_))
    .with(Series::line(path(true), plot::BLUE_))
    .x_range(-lim, lim)
    .y_range(-lim, lim);
    let tl = "t − t_fail (s)";
    let radius = Panel::new("radius (1: the race)", tl, "r / c").with(Series::line(
        series(&|s| Some((s.t - t_fail, s.radius))),
        plot::BLUE_,
    ));
    let force = Panel::new(
        format!("contact force (largest {:.1} N)", f.peak_force),
        tl,
        "N (N)",
    )
    .with(Series::line(
        series(&|s| Some((s.t - t_fail, s.normal_force * k1c))),
        plot::RED_,
    ));
    let end = rec.samples.last().map_or(0.0, |s| s.t - t_fail);
    let start = -t_fail;
    // the race rolling: R Ω / R_r, following Ω (it falls with the spin in torque mode)
    let rolling_ratio = p.contact_radius / p.race_radius();
    // a quantity of the samples against the time from the failure
    let line = |f: &dyn Fn(&Sample) -> f64, color: RGBColor| {
        Series::line(series(&|s| Some((s.t - t_fail, f(s)))), color)
    };
    let speeds = Panel::new("speeds (grey: R Ω / R_r, the race rolling)", tl, "rad/s")
        .with(line(&|s| rolling_ratio * s.omega, plot::GREY_))
        .with(line(&|s| s.omega, plot::BLUE_).labelled("Ω rotor"))
        .with(line(&|s| s.race_omega, plot::ORANGE_).labelled("ω_r race"));
    let heat = Panel::new("dissipated energies", tl, "J")
        .with(line(&|s| s.friction_energy, plot::RED_).labelled("energy.friction"))
        .with(line(&|s| s.race_drag_energy, plot::PURPLE_).labelled("energy.raceDrag"));
    let contact: Vec<(f64, f64)> = rec
        .samples
        .iter()
        .filter(|s| s.in_contact)
        .map(|s| (s.t - t_fail, s.whirl_ratio))
        .collect();
    let stride = contact.len().div_ceil(MAX_POINTS).max(1);
    let whirl = Panel::new(
        format!(
            "whirl ratio in contact (grey: backward below {})",
            rotor_aux_bearing::model::BACKWARD_WHIRL_RATIO
        ),
        tl,
        "ψ'/Ω",
    )
    .with(Series::line(
        vec![
            (start, rotor_aux_bearing::model::BACKWARD_WHIRL_RATIO),
            (end, rotor_aux_bearing::model::BACKWARD_WHIRL_RATIO),
        ],
        plot::GREY_,
    ))
    .with(Series::dots(
        contact.into_iter().step_by(stride).collect(),
        plot::GREEN_,
    ));
    let mut panels = vec![orbit, radius, force, speeds, heat, whirl];
    for panel in panels.iter_mut().skip(1) {
        panel.x_range = Some((start, end));
        let marks = [
            (f.impact_time, plot::RED_),
            (f.rolling_time, plot::GREEN_),
            (f.whirl_time, plot::PURPLE_),
        ];
        for (t, color) in marks {
            if let Some(t) = t {
                *panel = mark(std::mem::take(panel), t, color);
            }
        }
    }
    panels
}

/// A drop sweep over `param`: per point the first impact's velocity, the forces (first impact
/// and largest) and the largest penetration on logarithmic axes (they span decades once the
/// rotor whirls backward), the times of rolling and backward-whirl onset after the failure,
/// the friction heat (in all and until rolling) and the speeds at the reading time. Points
/// without figures are left out.
fn sweep_panels(points: &[DropPoint], param: &str) -> Vec<Panel> {
    let ok: Vec<(f64, &DropFigures)> = points
        .iter()
        .filter_map(|p| p.figures.as_ref().ok().map(|f| (p.value, f)))
        .collect();
    let xl = param_label(param);
    let line = |g: &dyn Fn(&DropFigures) -> Option<f64>, color: RGBColor| {
        let pts: Vec<(f64, f64)> = ok
            .iter()
            .filter_map(|(v, f)| g(f).map(|y| (*v, y)))
            .collect();
        let mut s = Series::dots(pts, color);
        s.style = plot::Style::Dots(3);
        s
    };
    let log = |v: f64| (v > 0.0).then(|| v.log10());
    let mut panels = vec![
        Panel::new("first impact velocity δ'", xl.clone(), "m/s")
            .with(line(&|f| f.impact_velocity, plot::BLUE_)),
        Panel::new("contact force", xl.clone(), "log₁₀(N / 1 N)")
            .with(line(&|f| log(f.peak_force), plot::RED_).labelled("largest"))
            .with(line(&|f| f.impact_force.and_then(log), plot::BLUE_).labelled("first impact")),
        Panel::new("largest penetration δ", xl.clone(), "log₁₀(δ / 1 µm)")
            .with(line(&|f| log(1e6 * f.max_penetration), plot::BLUE_)),
        Panel::new("after the failure (none: not drawn)", xl.clone(), "s")
            .with(line(&|f| f.rolling_time, plot::GREEN_).labelled("race rolls"))
            .with(line(&|f| f.whirl_time, plot::PURPLE_).labelled("backward whirl")),
        Panel::new("friction heat", xl.clone(), "J")
            .with(line(&|f| Some(f.heat), plot::RED_).labelled("in all"))
            .with(line(&|f| f.heat_until_rolling, plot::GREEN_).labelled("until rolling")),
        Panel::new("speeds at the reading time", xl, "rad/s")
            .with(line(&|f| Some(f.speed_after), plot::BLUE_).labelled("Ω rotor"))
            .with(line(&|f| Some(f.race_speed_after), plot::ORANGE_).labelled("ω_r race")),
    ];
    let (lo, hi) = points
        .iter()
        .map(|p| p.value)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if lo < hi {
        let pad = 0.04 * (hi - lo);
        for panel in &mut panels {
            panel.x_range = Some((lo - pad, hi + pad));
        }
    }
    panels
}
