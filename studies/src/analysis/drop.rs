//! The drop study (issue 12), the standard touchdown test of an auxiliary bearing: the rotor
//! is levitated at speed, the AMB (and, in torque mode, the drive) fails at a given time, the
//! rotor falls, touches down, the race spins up and the rotor decelerates. What a bearing
//! designer reads off it ([`DropFigures`]): the first impact (time, velocity, force), the
//! largest force and penetration, when the race rolls, when backward whirl sets in and at what
//! speed, the friction heat and the speeds after a given time. [`sweep`] runs it over a
//! parameter in parallel (docs/touchdown.md section 5).
//!
//! - **The levitated start** ([`levitated`]): the AMB's steady state, exact for the linear
//!   model without contact: the static sag z_s = (F_x + i (F_y − m g)) / k1 plus the steady
//!   unbalance orbit z = H m e Ω² e^{iθ}, H = 1/(k1 − m Ω² + i d1 Ω) (docs/model.md row 2),
//!   so the levitated phase has no transient; refused if that orbit reaches the clearance.
//! - **The failure**: at `t_fail` `amb.active` goes false. The drive fails at `drive_fail`
//!   (default: with the AMB), which only torque mode can model ([`DriveMode`]): until then
//!   the drive holds Ω (the run is in speed mode), from then on Ω is a state with zero drive
//!   torque, decelerated by the friction.
//! - **Backward-whirl onset** ([`backward_whirl_onset`]): the first sample of the first run of
//!   consecutive samples with `whirl.backward` (in contact and ψ'/Ω < −0.01,
//!   `rotor_aux_bearing::model::BACKWARD_WHIRL_RATIO`) that lasts at least `whirl_periods`
//!   forcing periods.
//! - **The race rolls**: the touchdown's start of rolling (the first `Stick` event under the
//!   stick–slip law, else the first sample in contact with |v_s| ≤ v_ε), rotating race only.

use std::collections::{HashSet, VecDeque};
use std::sync::Mutex;

use rotor_aux_bearing::model::levitated::{self, LevitatedOrbit, NoLevitatedStart};
use rotor_aux_bearing::model::system::state;
use rotor_aux_bearing::model::{Outputs, RaceModel, Ramp};
use rotor_aux_bearing::simulation::Simulation;

use super::history::Sample;
use super::setup::Case;
use super::sweep::run_queue;
use super::touchdown::{self, Ending, TouchdownRun};

/// How the rotor's spin is driven.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DriveMode {
    /// Ω is prescribed (`drive.Omega`): the drive holds it, also after the failure.
    Speed,
    /// Ω is held by the drive until its failure, a state (`rotor.Omega`) with zero drive
    /// torque from then on: the friction decelerates the rotor.
    Torque,
}

impl DriveMode {
    pub fn label(&self) -> &'static str {
        match self {
            DriveMode::Speed => "speed",
            DriveMode::Torque => "torque",
        }
    }
}

/// What the drive's failure does to the simulation of the (levitated) case.
type DriveFailure = fn(&Case, &mut Simulation) -> Result<(), String>;

/// The drive as the model runs it: the one place the drive mode meets the model.
///
/// Speed mode: Ω is the input `drive.Omega` before and after the failure (nothing changes).
/// Torque mode: the levitated phase keeps speed mode (the drive's speed loop holds Ω, so the
/// levitated orbit is the steady one of [`levitated_orbit`]), and the failure switches the
/// simulation to torque mode with zero torque, the spin state starting at the current Ω,
/// keeping the energies and event counts so far ([`Simulation::switch_to_torque_mode`]). The
/// samples read Ω from the state from then on ([`super::history::sample_now`]).
fn drive(mode: DriveMode) -> DriveFailure {
    match mode {
        DriveMode::Speed => |_, _| Ok(()),
        DriveMode::Torque => |_, sim| {
            sim.switch_to_torque_mode(Ramp::constant(0.0));
            Ok(())
        },
    }
}

/// How a drop runs (times in s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DropSpec {
    /// The AMB fails (`amb.active` = false) at this time.
    pub t_fail: f64,
    /// The drive fails at this time; None: with the AMB. Torque mode only (before it, the
    /// drive holds Ω).
    pub drive_fail: Option<f64>,
    pub drive_mode: DriveMode,
    /// Run time after the AMB's failure.
    pub duration: f64,
    /// Samples per forcing period (events between samples are located exactly).
    pub per_period: usize,
    /// The time after the AMB's failure at which the speeds are read.
    pub speed_after: f64,
    /// Backward whirl counts once it has lasted this many forcing periods (2π/Ω at the drop).
    pub whirl_periods: f64,
}

impl Default for DropSpec {
    fn default() -> Self {
        DropSpec {
            t_fail: 0.01,
            drive_fail: None,
            drive_mode: DriveMode::Speed,
            duration: 1.0,
            per_period: 64,
            speed_after: 1.0,
            whirl_periods: 1.0,
        }
    }
}

impl DropSpec {
    /// Refuse what cannot run, saying why.
    pub fn check(&self) -> Result<(), String> {
        let finite_non_negative = |v: f64| v.is_finite() && v >= 0.0;
        if !finite_non_negative(self.t_fail) {
            return Err(format!("--t-fail {}: must be ≥ 0", self.t_fail));
        }
        if !(self.duration > 0.0 && self.duration.is_finite()) {
            return Err(format!("--duration {}: must be positive", self.duration));
        }
        if !(finite_non_negative(self.speed_after) && self.speed_after <= self.duration) {
            return Err(format!(
                "--speed-after {}: must lie in [0, --duration = {}]",
                self.speed_after, self.duration
            ));
        }
        if !(self.whirl_periods > 0.0 && self.whirl_periods.is_finite()) {
            return Err(format!(
                "--whirl-periods {}: must be positive",
                self.whirl_periods
            ));
        }
        if self.per_period == 0 {
            return Err("--per-period must be at least 1".into());
        }
        match self.drive_fail {
            Some(_) if self.drive_mode == DriveMode::Speed => Err(
                "--drive-fail: in speed mode Ω is prescribed and the drive holds it, so it \
cannot fail (that needs --drive-mode torque)"
                    .into(),
            ),
            Some(t) if !finite_non_negative(t) => Err(format!("--drive-fail {t}: must be ≥ 0")),
            _ => Ok(()),
        }
    }

    /// The drive's failure time.
    pub fn drive_fail_time(&self) -> f64 {
        self.drive_fail.unwrap_or(self.t_fail)
    }
}

/// The AMB's steady state without contact at the case's constant drive speed and its initial
/// unbalance phase (the model's [`levitated::orbit`]).
pub fn levitated_orbit(case: &Case) -> LevitatedOrbit {
    let omega = case.inputs.drive_speed.value;
    levitated::orbit(
        &case.params,
        &case.inputs,
        omega,
        case.initial[state::THETA],
    )
}

/// `case` starting on its [`levitated_orbit`] at t = 0: the rotor on the sagged, steady
/// unbalance orbit, a compliant bearing at rest at its static sag, the race's spin the case's.
/// Err if the case sets the rotor's or the bearing's initial state itself, if the AMB is off,
/// if the drive speed is not constant, or if the levitated orbit reaches the clearance.
pub fn levitated(case: &Case) -> Result<Case, String> {
    use state::*;
    let p = &case.params;
    if !case.inputs.amb_active {
        return Err(
            "the drop starts levitated: amb.active must be true until --t-fail \
(for a drop with the AMB off from the start, use --t-fail 0)"
                .into(),
        );
    }
    if [X, Y, VX, VY, XB, YB, VXB, VYB]
        .iter()
        .any(|&i| case.initial[i] != 0.0)
    {
        return Err(
            "the drop starts on the levitated orbit: the initial rotor and bearing \
states (rotor.x, rotor.vx, bearing.x, …) are not used and must not be set"
                .into(),
        );
    }
    if case.inputs.drive_speed.slope != 0.0 {
        return Err("the drop starts at a constant drive speed".into());
    }
    if case.params.drive_mode != rotor_aux_bearing::model::DriveMode::Speed {
        return Err(
            "the drop's case is in speed mode: the drive holds Ω until it fails, and DropSpec::drive_mode (--drive-mode) says what its failure does"
                .into(),
        );
    }
    let omega = case.inputs.drive_speed.value;
    let initial = levitated::start(p, &case.inputs, omega, &case.initial).map_err(|e| match e {
        NoLevitatedStart::Reaches { orbit, .. } => format!(
            "at Ω = {omega:.2} rad/s (η = {:.4}) the levitated orbit (unbalance response {:.4} c \
about the sag, reaching {:.4} c from the bearing centre) touches the race: the AMB does not \
hold the rotor clear, so there is no levitated start; choose another speed",
            case.eta(),
            orbit.radius / p.clearance,
            orbit.reach / p.clearance
        ),
        // amb.active is checked above, with the drop's own advice.
        NoLevitatedStart::AmbOff => e.to_string(),
    })?;
    Ok(Case { initial, ..*case })
}

/// The peak of a quantity: its value and time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peak {
    pub time: f64,
    pub value: f64,
}

/// Sub-samples of a refinement: the largest one and its neighbours give the peak by a
/// parabola (error of order (interval/contact duration)⁴, below 1e-7 for the default drop).
const REFINE_STEPS: usize = 32;

/// The largest penetration δ and normal force N of a run, located between the samples: a
/// local maximum of the sampled value is refined (when it may be the largest so far, or lies
/// in the first contact) by sub-sampling the two sample intervals around it from a copy of
/// the simulation and fitting a parabola through the largest sub-sample and its neighbours.
struct PeakFinder {
    /// (t, [δ, N]) at the sample before the last one, with the simulation there, and at the
    /// last one.
    prev: Option<(f64, [f64; 2], Simulation)>,
    cur: (f64, [f64; 2]),
    best: [Option<Peak>; 2],
    /// Where the run is relative to the first contact, and that contact's largest N.
    stage: FirstContact,
    first_contact: Option<Peak>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum FirstContact {
    Before,
    During,
    Over,
}

fn peak_quantities(sim: &Simulation) -> [f64; 2] {
    let o = sim.outputs();
    [o.penetration, o.normal_force]
}

fn better(a: Option<Peak>, b: Peak) -> Option<Peak> {
    match a {
        Some(a) if a.value >= b.value => Some(a),
        _ => Some(b),
    }
}

impl PeakFinder {
    fn new(sim: &Simulation) -> Self {
        PeakFinder {
            prev: None,
            cur: (sim.time(), peak_quantities(sim)),
            best: [None; 2],
            stage: FirstContact::Before,
            first_contact: None,
        }
    }

    /// Forget the history (the simulation changed at the current point: a failure).
    fn restart(&mut self, sim: &Simulation) {
        self.prev = None;
        self.cur = (sim.time(), peak_quantities(sim));
    }

    fn note(&mut self, k: usize, peak: Peak) {
        self.best[k] = better(self.best[k], peak);
        if k == 1 && self.stage == FirstContact::During {
            self.first_contact = better(self.first_contact, peak);
        }
    }

    /// A new sample `now`; `before` is the simulation at the previous sample.
    fn observe(&mut self, before: Simulation, now: &Simulation) -> Result<(), String> {
        let new = (now.time(), peak_quantities(now));
        let in_contact = now.outputs().contact_active;
        if self.stage == FirstContact::Before && (in_contact || now.system().contact_count > 0) {
            self.stage = FirstContact::During;
        }
        for k in 0..2 {
            self.note(
                k,
                Peak {
                    time: new.0,
                    value: new.1[k],
                },
            );
        }
        if let Some((t0, v0, snap)) = &self.prev {
            let v1 = self.cur.1;
            let first = self.stage == FirstContact::During;
            let wanted: Vec<usize> = (0..2)
                .filter(|&k| {
                    let local_max = v1[k] > 0.0 && v1[k] >= v0[k] && v1[k] > new.1[k];
                    let may_lead = self.best[k].is_none_or(|b| v1[k] >= 0.8 * b.value);
                    local_max && (may_lead || (k == 1 && first))
                })
                .collect();
            if !wanted.is_empty() {
                for (k, peak) in refine(snap, *t0, new.0, &wanted)? {
                    self.note(k, peak);
                }
            }
        }
        if self.stage == FirstContact::During && !in_contact {
            self.stage = FirstContact::Over;
        }
        self.prev = Some((self.cur.0, self.cur.1, before));
        self.cur = new;
        Ok(())
    }
}

/// The peaks of the quantities `which` (0: δ, 1: N) on [t0, t1], from `snap` at t0.
fn refine(
    snap: &Simulation,
    t0: f64,
    t1: f64,
    which: &[usize],
) -> Result<Vec<(usize, Peak)>, String> {
    let mut sim = *snap;
    let h = (t1 - t0) / REFINE_STEPS as f64;
    let mut values = Vec::with_capacity(REFINE_STEPS + 1);
    values.push(peak_quantities(&sim));
    for j in 1..=REFINE_STEPS {
        sim.advance_to(if j == REFINE_STEPS {
            t1
        } else {
            t0 + j as f64 * h
        })
        .map_err(|e| e.to_string())?;
        values.push(peak_quantities(&sim));
    }
    Ok(which
        .iter()
        .map(|&k| {
            let v: Vec<f64> = values.iter().map(|q| q[k]).collect();
            let j = (0..v.len())
                .max_by(|&a, &b| v[a].total_cmp(&v[b]))
                .unwrap_or(0);
            let peak = if j == 0 || j == v.len() - 1 || v[j - 1] <= 0.0 || v[j + 1] <= 0.0 {
                Peak {
                    time: t0 + j as f64 * h,
                    value: v[j],
                }
            } else {
                // the vertex of the parabola through (−h, a), (0, b), (h, c)
                let (a, b, c) = (v[j - 1], v[j], v[j + 1]);
                let curvature = a - 2.0 * b + c;
                let s = if curvature < 0.0 {
                    (0.5 * (a - c) / curvature).clamp(-1.0, 1.0)
                } else {
                    0.0
                };
                Peak {
                    time: t0 + (j as f64 + s) * h,
                    value: b - 0.25 * (a - c) * s,
                }
            };
            (k, peak)
        })
        .collect())
}

/// The sample index where backward whirl sets in: the first sample of the first run of
/// consecutive samples from `from` (s) on with `whirl.backward` ([`Outputs::whirls_backward`]:
/// in contact and ψ'/Ω < `BACKWARD_WHIRL_RATIO` = −0.01) whose last sample lies at least
/// `window` (s) after its first. None if there is no such run.
pub fn backward_whirl_onset(samples: &[Sample], from: f64, window: f64) -> Option<usize> {
    let mut start: Option<usize> = None;
    for (i, s) in samples.iter().enumerate() {
        if s.t < from {
            continue;
        }
        if Outputs::whirls_backward(s.in_contact, s.whirl_ratio) {
            let first = *start.get_or_insert(i);
            if s.t - samples[first].t >= window {
                return Some(first);
            }
        } else {
            start = None;
        }
    }
    None
}

/// What a bearing designer reads off a drop. Times are counted from the AMB's failure (s);
/// None where the thing did not happen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DropFigures {
    /// The first contact onset after the failure: time, impact velocity δ' (m/s), and the
    /// largest N of that contact (N).
    pub impact_time: Option<f64>,
    pub impact_velocity: Option<f64>,
    pub impact_force: Option<f64>,
    /// The largest N (N) and δ (m) of the run.
    pub peak_force: f64,
    pub max_penetration: f64,
    /// Contact onsets after the failure.
    pub onsets: u64,
    /// When the race starts rolling (rotating race only), and the friction heat until then (J).
    pub rolling_time: Option<f64>,
    pub heat_until_rolling: Option<f64>,
    /// Backward-whirl onset: time, and Ω there (rad/s).
    pub whirl_time: Option<f64>,
    pub whirl_speed: Option<f64>,
    /// energy.friction and energy.raceDrag at the end (J).
    pub heat: f64,
    pub race_drag: f64,
    /// The time the speeds are read, and Ω and ω_r then (rad/s).
    pub after_time: f64,
    pub speed_after: f64,
    pub race_speed_after: f64,
    /// How the orbit ends, over the last quarter of the run after the failure.
    pub ending: Ending,
    /// Events the model's log dropped between two samples (0 in a sound run).
    pub events_lost: u64,
}

/// The columns of [`DropFigures`] in the CSV files, in order (times from the AMB's failure).
pub const FIGURE_COLUMNS: [&str; 17] = [
    "t_impact_s",
    "v_impact_m_s",
    "N_impact_N",
    "N_peak_N",
    "delta_max_m",
    "onsets",
    "t_rolling_s",
    "heat_until_rolling_J",
    "t_whirl_s",
    "Omega_whirl_rad_s",
    "heat_J",
    "race_drag_J",
    "t_after_s",
    "Omega_after_rad_s",
    "omega_r_after_rad_s",
    "ending",
    "events_lost",
];

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| v.to_string())
}

fn parse_opt(s: &str) -> Option<Option<f64>> {
    if s.is_empty() {
        Some(None)
    } else {
        s.parse().ok().map(Some)
    }
}

impl DropFigures {
    /// The CSV fields, in the order of [`FIGURE_COLUMNS`] (exact: they parse back to the same
    /// numbers).
    pub fn fields(&self) -> Vec<String> {
        vec![
            opt(self.impact_time),
            opt(self.impact_velocity),
            opt(self.impact_force),
            self.peak_force.to_string(),
            self.max_penetration.to_string(),
            self.onsets.to_string(),
            opt(self.rolling_time),
            opt(self.heat_until_rolling),
            opt(self.whirl_time),
            opt(self.whirl_speed),
            self.heat.to_string(),
            self.race_drag.to_string(),
            self.after_time.to_string(),
            self.speed_after.to_string(),
            self.race_speed_after.to_string(),
            self.ending.key().to_string(),
            self.events_lost.to_string(),
        ]
    }

    /// The figures from the fields of [`DropFigures::fields`].
    pub fn parse(f: &[&str]) -> Option<DropFigures> {
        if f.len() != FIGURE_COLUMNS.len() {
            return None;
        }
        let num = |i: usize| f[i].parse::<f64>().ok();
        Some(DropFigures {
            impact_time: parse_opt(f[0])?,
            impact_velocity: parse_opt(f[1])?,
            impact_force: parse_opt(f[2])?,
            peak_force: num(3)?,
            max_penetration: num(4)?,
            onsets: f[5].parse().ok()?,
            rolling_time: parse_opt(f[6])?,
            heat_until_rolling: parse_opt(f[7])?,
            whirl_time: parse_opt(f[8])?,
            whirl_speed: parse_opt(f[9])?,
            heat: num(10)?,
            race_drag: num(11)?,
            after_time: num(12)?,
            speed_after: num(13)?,
            race_speed_after: num(14)?,
            ending: Ending::from_key(f[15])?,
            events_lost: f[16].parse().ok()?,
        })
    }
}

/// One drop.
#[derive(Clone, Debug)]
pub struct DropRun {
    pub spec: DropSpec,
    /// The levitated case the run started from, its samples from t = 0 (on the grid of
    /// `per_period` samples per forcing period, plus the failure times and the time the
    /// speeds are read), its events and its start of rolling.
    pub record: TouchdownRun,
    pub figures: DropFigures,
    /// The largest δ and N, where they were.
    pub peak_penetration: Peak,
    pub peak_force: Peak,
}

/// The sample times after 0: the grid k dt up to `end`, and `end` and the `extra` times
/// exactly (a grid point closer than a millionth of dt to one of them gives way), in order.
fn sample_times(dt: f64, end: f64, extra: &[f64]) -> Vec<f64> {
    let steps = (end / dt - 1e-9).ceil().max(1.0) as usize;
    let mut t: Vec<f64> = (1..steps)
        .map(|k| k as f64 * dt)
        .filter(|g| extra.iter().all(|x| (g - x).abs() >= 1e-6 * dt))
        .collect();
    t.push(end);
    t.extend(extra.iter().copied().filter(|&x| x > 0.0 && x < end));
    t.sort_by(f64::total_cmp);
    t.dedup();
    t
}

/// Drop `case` (levitated first, see [`levitated`]) as `spec` says.
pub fn run(case: &Case, spec: &DropSpec) -> Result<DropRun, String> {
    spec.check()?;
    let fail_drive = drive(spec.drive_mode);
    let case = levitated(case)?;
    let sim = case.start().map_err(|e| e.to_string())?;
    let period = case.forcing_period();
    let dt = period / spec.per_period as f64;
    let t_fail = spec.t_fail;
    let t_drive = spec.drive_fail_time();
    let t_after = t_fail + spec.speed_after;
    let end = t_fail + spec.duration;
    let times = sample_times(dt, end, &[t_fail, t_drive, t_after]);
    let mut rec = TouchdownRun::start(&case, sim, times.len() + 1);
    let mut peaks = PeakFinder::new(&rec.end);
    let (mut amb_failed, mut drive_failed) = (false, false);
    let mut fail_due = |rec: &mut TouchdownRun, peaks: &mut PeakFinder| -> Result<(), String> {
        let t = rec.end.time();
        let mut changed = false;
        if !amb_failed && t >= t_fail {
            let mut inputs = *rec.end.inputs();
            inputs.amb_active = false;
            rec.end.set_inputs(inputs);
            amb_failed = true;
            changed = true;
        }
        if !drive_failed && t >= t_drive {
            fail_drive(&case, &mut rec.end)?;
            drive_failed = true;
            changed = true;
        }
        if changed {
            peaks.restart(&rec.end);
        }
        Ok(())
    };
    fail_due(&mut rec, &mut peaks)?;
    for &t in &times {
        let before = rec.advance_to(t)?;
        peaks.observe(before, &rec.end)?;
        fail_due(&mut rec, &mut peaks)?;
    }
    let fail_index = rec.samples.iter().position(|s| s.t >= t_fail).unwrap_or(0);
    let at = |t: f64| {
        rec.samples
            .iter()
            .find(|s| (s.t - t).abs() < 1e-6 * dt)
            .copied()
            .unwrap_or(*rec.samples.last().unwrap())
    };
    let report = touchdown::report(&rec);
    let first_onset = rec
        .events
        .iter()
        .find(|e| e.kind == rotor_aux_bearing::model::ContactEventKind::Onset && e.time >= t_fail);
    let rotating = case.params.race_model == RaceModel::Rotating;
    let rolling = rec.rolling.filter(|_| rotating);
    let whirl = backward_whirl_onset(&rec.samples, t_fail, spec.whirl_periods * period)
        .map(|i| rec.samples[i]);
    let after = at(t_after);
    let tail = touchdown::tail(&rec, 0.25 * spec.duration);
    let first_loss_peak = first_onset.and_then(|on| {
        rec.events
            .iter()
            .find(|e| {
                e.kind == rotor_aux_bearing::model::ContactEventKind::Loss && e.time > on.time
            })
            .map(|e| e.peak_normal_force)
    });
    let impact_force = first_onset.map(|_| {
        let refined = peaks.first_contact.map_or(0.0, |p| p.value);
        refined.max(first_loss_peak.unwrap_or(report.peak_normal_force))
    });
    let peak_penetration = peaks.best[0].unwrap_or(Peak {
        time: t_fail,
        value: 0.0,
    });
    let refined_force = peaks.best[1].unwrap_or(Peak {
        time: t_fail,
        value: 0.0,
    });
    let peak_force = Peak {
        time: refined_force.time,
        value: refined_force.value.max(report.peak_normal_force),
    };
    let onsets =
        rec.samples.last().map_or(0, |s| s.contact_count) - rec.samples[fail_index].contact_count;
    let figures = DropFigures {
        impact_time: first_onset.map(|e| e.time - t_fail),
        impact_velocity: first_onset.map(|e| e.penetration_rate),
        impact_force,
        peak_force: peak_force.value,
        max_penetration: peak_penetration.value,
        onsets,
        rolling_time: rolling.map(|r| r.time - t_fail),
        heat_until_rolling: rolling.map(|r| r.heat),
        whirl_time: whirl.map(|s| s.t - t_fail),
        whirl_speed: whirl.map(|s| s.omega),
        heat: report.heat,
        race_drag: report.race_drag,
        after_time: spec.speed_after,
        speed_after: after.omega,
        race_speed_after: after.race_omega,
        ending: tail.ending,
        events_lost: rec.events_lost,
    };
    Ok(DropRun {
        spec: *spec,
        record: rec,
        figures,
        peak_penetration,
        peak_force,
    })
}

/// One point of a drop sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct DropPoint {
    /// Index in the grid, the parameter's value and η there.
    pub index: usize,
    pub value: f64,
    pub eta: f64,
    /// The figures, or why the point has none (the case cannot be levitated, the
    /// integration failed).
    pub figures: Result<DropFigures, String>,
}

/// The header of a drop sweep's table for the swept `parameter`.
pub fn sweep_header(parameter: &str) -> String {
    format!("index,{parameter},eta,{},error", FIGURE_COLUMNS.join(","))
}

impl DropPoint {
    /// The CSV row (the columns of [`sweep_header`]); a failed point has empty figures.
    pub fn row(&self) -> String {
        let (figures, error) = match &self.figures {
            Ok(f) => (f.fields(), String::new()),
            Err(e) => (
                vec![String::new(); FIGURE_COLUMNS.len()],
                e.replace([',', '\n'], ";"),
            ),
        };
        format!(
            "{},{},{},{},{error}",
            self.index,
            self.value,
            self.eta,
            figures.join(",")
        )
    }

    /// A row of [`DropPoint::row`] read back; None if it is incomplete.
    pub fn parse(line: &str) -> Option<DropPoint> {
        let f: Vec<&str> = line.split(',').collect();
        let n = FIGURE_COLUMNS.len();
        if f.len() != 3 + n + 1 {
            return None;
        }
        let error = f[3 + n];
        let figures = if error.is_empty() {
            Ok(DropFigures::parse(&f[3..3 + n])?)
        } else {
            Err(error.to_string())
        };
        Some(DropPoint {
            index: f[0].parse().ok()?,
            value: f[1].parse().ok()?,
            eta: f[2].parse().ok()?,
            figures,
        })
    }
}

/// Drop `case` with `parameter` set to each of `values` (any name of
/// [`super::setup::Case::set`]), skipping the indices in `finished`, on the rayon pool (one
/// task per point); `on_point` is called from the workers as each point finishes. Returns the
/// new points by index.
pub fn sweep<F>(
    case: &Case,
    spec: &DropSpec,
    parameter: &str,
    values: &[f64],
    finished: &HashSet<usize>,
    on_point: F,
) -> Result<Vec<DropPoint>, String>
where
    F: Fn(&DropPoint) + Sync,
{
    spec.check()?;
    let mut probe = *case;
    for &v in values {
        probe.set(parameter, v)?;
    }
    let tasks: VecDeque<usize> = (0..values.len())
        .filter(|i| !finished.contains(i))
        .collect();
    let points = Mutex::new(Vec::new());
    run_queue(tasks, |i| {
        let mut c = *case;
        let point = match c.set(parameter, values[i]) {
            Ok(()) => DropPoint {
                index: i,
                value: values[i],
                eta: c.eta(),
                figures: run(&c, spec).map(|r| r.figures),
            },
            Err(e) => DropPoint {
                index: i,
                value: values[i],
                eta: c.eta(),
                figures: Err(e),
            },
        };
        on_point(&point);
        points.lock().unwrap().push(point);
    });
    let mut out = points.into_inner().unwrap();
    out.sort_by_key(|p| p.index);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The failure times are sampled exactly: a grid point a hair away gives way to them,
    /// the end is the last sample, the list ascends without repeats.
    #[test]
    fn the_failure_times_are_samples() {
        let near = 0.3 + 1e-9;
        let t = sample_times(0.1, 1.0, &[near, near, 0.55, 0.0, 1.0]);
        assert!(t.contains(&near) && t.contains(&0.55));
        assert!(!t.iter().any(|&x| x != near && (x - 0.3).abs() < 1e-3));
        assert_eq!(t.last(), Some(&1.0));
        assert!(t.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(t.len(), 11, "{t:?}");
    }
}
