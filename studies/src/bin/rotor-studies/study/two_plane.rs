//! `--model two-bearings` of `simulate` and `drop`: the two-plane rotor of docs/two-planes.md
//! (the RotorTwoBearings FMU's model, in-process) recorded through the ensemble engine's case
//! procedure ([`rotor_studies::analysis::two_plane`]); the settings by FMU name come from
//! `--scenario` (RotorTwoBearings' names), the speed from --drive-Omega or --eta.

use std::path::Path;

use clap::ValueEnum;

use rotor_studies::analysis::plot::{self, Panel, Series};
use rotor_studies::analysis::store;
use rotor_studies::analysis::two_plane::{self, DropFigures, Record, Setup};
use rotor_two_bearings::Parameters;

use super::{Result, Written};
use crate::model_args::{DriveArgs, ModelArgs};

/// Which model a study runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum ModelChoice {
    /// RotorAuxBearing: the planar model (docs/model.md)
    #[default]
    Planar,
    /// RotorTwoBearings: the rotor in two bearing planes (docs/two-planes.md)
    TwoBearings,
}

/// A recorded two-plane run and, for a drop, the failure time.
pub struct Recorded {
    pub record: Record,
    pub fail: Option<f64>,
    pub omega: f64,
    pub elapsed: f64,
}

/// The base settings of a two-plane run: the scenario file's (RotorTwoBearings' names), then
/// drive.Omega (--drive-Omega, or --eta times the cylindrical ω_n = √(k_A + k_B)/m of the
/// defaults, docs/two-planes.md section 4), gravity where the file does not say, rotor.theta.
fn base(model: &ModelArgs, drive: &DriveArgs, gravity: f64) -> Result<toml::Table> {
    if !model.parameters.is_empty() {
        return Err(format!(
            "--model two-bearings takes its parameters from --scenario (RotorTwoBearings' names), \
             not the planar flags ({})",
            model
                .parameters
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let mut base = match &model.scenario {
        Some(path) => std::fs::read_to_string(path)
            .map_err(|e| format!("{}: {e}", path.display()))?
            .parse::<toml::Table>()
            .map(|t| flatten(t, ""))
            .map_err(|e| format!("{}: {e}", path.display()))?,
        None => toml::Table::new(),
    };
    let p = Parameters::default();
    let omega_n = (p.translational_stiffness() / p.mass).sqrt();
    let omega = match (drive.drive_omega, drive.eta) {
        (Some(w), _) => Some(w),
        (None, Some(eta)) => Some(eta * omega_n),
        (None, None) => None,
    };
    if let Some(w) = omega {
        base.insert("drive.Omega".into(), w.into());
    }
    base.entry("gravity").or_insert(gravity.into());
    if let Some(theta) = model.run.rotor_theta {
        base.insert("rotor.theta".into(), theta.into());
    }
    Ok(base)
}

/// The scenario's keys as FMU names: `rotor.chi = 2e-5` (a dotted key, a nested table in TOML)
/// and `"rotor.chi" = 2e-5` both set rotor.chi.
fn flatten(table: toml::Table, prefix: &str) -> toml::Table {
    let mut flat = toml::Table::new();
    for (key, value) in table {
        let name = format!("{prefix}{key}");
        match value {
            toml::Value::Table(inner) => flat.extend(flatten(inner, &format!("{name}."))),
            other => {
                flat.insert(name, other);
            }
        }
    }
    flat
}

fn omega_of(base: &toml::Table) -> f64 {
    base.get("drive.Omega")
        .and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64)))
        .unwrap_or(857.0)
}

/// Records `duration` s at `per_period` samples per forcing period 2π/Ω; with `fail`, both
/// AMBs fail then and the run starts levitated (rotor.startLevitated) and lasts `duration`
/// after the failure.
pub fn run(
    model: &ModelArgs,
    drive: &DriveArgs,
    gravity: f64,
    fail: Option<f64>,
    duration: f64,
    per_period: usize,
) -> Result<Recorded> {
    let mut base = base(model, drive, gravity)?;
    if fail.is_some() {
        base.insert("rotor.startLevitated".into(), true.into());
    }
    let omega = omega_of(&base);
    let period = std::f64::consts::TAU / omega.abs().max(1.0);
    let step = period / per_period.max(1) as f64;
    let stop = fail.unwrap_or(0.0) + duration;
    let steps = (stop / step).ceil().max(1.0);
    let setup = Setup {
        base,
        stop: steps * step,
        step,
        fail: fail.unwrap_or(2.0 * steps * step),
        tolerance: None,
    };
    let started = std::time::Instant::now();
    let record = two_plane::record(&setup)?;
    Ok(Recorded {
        record,
        fail,
        omega,
        elapsed: started.elapsed().as_secs_f64(),
    })
}

/// The samples as CSV: t, both stations' offsets and forces, the state.
pub fn save(r: &Recorded, out: &Path) -> Result<Vec<Written>> {
    let csv = store::with_suffix(out, ".csv");
    let names = rotor_two_bearings::state::STATE_NAMES.join(",");
    store::write_csv(
        &csv,
        &format!("t,bearingA.x,bearingA.y,bearingA.N,bearingB.x,bearingB.y,bearingB.N,{names}"),
        |w| {
            for s in &r.record.samples {
                let state: Vec<String> = s.state.iter().map(|x| x.to_string()).collect();
                writeln!(
                    w,
                    "{},{},{},{},{},{},{},{}",
                    s.t,
                    s.offset[0][0],
                    s.offset[0][1],
                    s.normal[0],
                    s.offset[1][0],
                    s.offset[1][1],
                    s.normal[1],
                    state.join(",")
                )?;
            }
            Ok(())
        },
    )?;
    Ok(vec![(
        csv,
        Some(format!("{} samples", r.record.samples.len())),
    )])
}

/// The orbit at each bearing (µm, with its clearance circle) and both normal forces against
/// time.
pub fn panels(r: &Recorded) -> Vec<Panel> {
    let clearance = |k: &str| {
        r.record
            .ensemble
            .model
            .variable(&format!("bearing{k}.clearance"), "")
            .ok()
            .and_then(|v| v.start)
            .unwrap_or(3e-4)
    };
    let mut panels: Vec<Panel> = [0, 1]
        .into_iter()
        .map(|k| {
            let name = ["A", "B"][k];
            let c = 1e6 * clearance(name);
            let points = r
                .record
                .samples
                .iter()
                .map(|s| (1e6 * s.offset[k][0], 1e6 * s.offset[k][1]))
                .collect();
            Panel::new(format!("orbit at bearing {name}"), "x (µm)", "y (µm)")
                .with(Series::line(points, [plot::BLUE_, plot::ORANGE_][k]))
                .with_circle(c, plot::GREY_)
                .x_range(-1.1 * c, 1.1 * c)
                .y_range(-1.1 * c, 1.1 * c)
        })
        .collect();
    let t0 = r.fail.unwrap_or(0.0);
    let mut forces = Panel::new("normal force", "t after the failure (s)", "N (N)");
    for k in 0..2 {
        let points = r
            .record
            .samples
            .iter()
            .map(|s| (s.t - t0, s.normal[k]))
            .collect();
        forces = forces.with(Series::line(points, [plot::BLUE_, plot::ORANGE_][k]));
    }
    panels.push(forces);
    panels
}

/// The drop's figures per bearing in words.
pub fn print_drop(r: &Recorded, fail: f64) -> DropFigures {
    let f = r.record.drop_figures(fail);
    for (k, b) in f.bearing.iter().enumerate() {
        let name = ["A", "B"][k];
        let rolling = match (f.race_rotating, b.rolling) {
            (false, _) => "race: fixed (it never rolls)".to_string(),
            (true, Some((t, heat))) => format!(
                "the race rolls {t:.6} s after the failure (friction heat until then {heat:.6} J)"
            ),
            (true, None) => "the race never rolls".to_string(),
        };
        match b.impact {
            Some((t, v)) => println!(
                "  bearing {name}: first impact {:.6} ms after the failure, δ' = {v:.6} m/s; peak force {:.2} N; {} onsets; friction heat {:.6} J; {}; whirl {} (∫ x v_y − y v_x dt = {:.4e} m²)",
                1e3 * t,
                b.peak_force,
                b.onsets,
                b.heat,
                rolling,
                b.whirl.label(),
                b.angular_momentum
            ),
            None => println!("  bearing {name}: no impact; whirl {}", b.whirl.label()),
        }
    }
    println!(
        "  first to touch: {}; the stations' orbits {:.1}° apart: {} whirl",
        f.first().label(),
        f.phase.to_degrees(),
        f.shape.label()
    );
    f
}

/// A time history's summary: per bearing the contact onsets, the largest force and radius.
pub fn print_history(r: &Recorded) {
    let last = r.record.samples.last();
    println!(
        "simulated {:.4} s (two planes, Ω = {:.2} rad/s) in {:.2} s",
        last.map_or(0.0, |s| s.t),
        r.omega,
        r.elapsed
    );
    for (k, name) in ["A", "B"].into_iter().enumerate() {
        let radius = r
            .record
            .samples
            .iter()
            .map(|s| s.offset[k][0].hypot(s.offset[k][1]))
            .fold(0.0, f64::max);
        println!(
            "  bearing {name}: {} contact onsets, largest N {:.2} N, largest radius {:.4} µm",
            r.record
                .output(&format!("bearing{name}.count"))
                .unwrap_or(f64::NAN),
            r.record
                .output(&format!("bearing{name}.Nmax"))
                .unwrap_or(f64::NAN),
            1e6 * radius
        );
    }
    let f = r.record.drop_figures(0.0);
    println!(
        "  orbits: A {}, B {} whirl; the stations' orbits {:.1}° apart: {}",
        f.bearing[0].whirl.label(),
        f.bearing[1].whirl.label(),
        f.phase.to_degrees(),
        f.shape.label()
    );
}
