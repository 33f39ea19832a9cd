//! The recovery study (issue 24, the specification's row 35; docs/actuator.md, "Recovery after a
//! shock (row 35)"): the rotor levitated at speed on the AMB's orbit, an external force pulse F
//! for τ with the AMB on, and whether the AMB catches the rotor again. Two AMB models side by
//! side: the paper's spring–damper, and the current-driven actuator with its current loop closed
//! by a sampled controller ([`CurrentLoop`]).
//!
//! - **The start**: the spring–damper's steady orbit ([`super::drop::levitated`]); for the
//!   currents the steady orbit of the linearised loop with the amplifier's lag
//!   ([`lagged_orbit`]), the currents on it, then `settle` forcing periods under the loop before
//!   the pulse (what is left is the nonlinear law's small difference).
//! - **Caught again**: after the pulse, no contact for `caught_periods` forcing periods and the
//!   rotor within `caught_radius` c of its steady orbit at every check sample of that window
//!   ([`RecoverSpec::caught_radius`]; the steady orbit is the reference, not the bearing centre:
//!   the unbalance orbit alone is 0.1 c or more for η > 0.70).
//! - **Held** (not caught): touched down and not caught by the end of the watch: in backward
//!   whirl (`whirl.backward` at the end), in a rub (in contact throughout the last window),
//!   clear of the race for the last window but off the orbit, or bouncing.

use std::collections::VecDeque;
use std::sync::Mutex;

use amb_controller::current::CurrentConversion;
use rotor_aux_bearing::model::actuator::AmbModel;
use rotor_aux_bearing::model::system::state;
use rotor_aux_bearing::model::{Inputs, Parameters, Ramp, State};

use super::drop::{levitated, levitated_orbit};
use super::setup::Case;
use super::sweep::run_queue;

/// How a recovery runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RecoverSpec {
    /// The pulse's force (N) along `angle` (rad from +x; −π/2: along −y).
    pub force: f64,
    pub angle: f64,
    /// The pulse's duration τ (s).
    pub duration: f64,
    /// Forcing periods under the AMB before the pulse.
    pub settle: f64,
    /// Forcing periods watched after the pulse at most.
    pub watch: f64,
    /// Caught: no contact for this many forcing periods …
    pub caught_periods: f64,
    /// … and within this distance of the steady orbit (units of c).
    pub caught_radius: f64,
    /// The controller's sample period (s), currents only.
    pub sample_period: f64,
    /// Check samples per forcing period (contact, distance from the orbit).
    pub per_period: usize,
    /// Relative perturbation of the start's rotor position and velocity (0: none).
    pub perturbation: f64,
}

impl Default for RecoverSpec {
    fn default() -> Self {
        RecoverSpec {
            force: 500.0,
            angle: -std::f64::consts::FRAC_PI_2,
            duration: 1e-3,
            settle: 10.0,
            watch: 120.0,
            caught_periods: 50.0,
            caught_radius: 0.1,
            sample_period: 1e-5,
            per_period: 64,
            perturbation: 0.0,
        }
    }
}

impl RecoverSpec {
    /// Refuse what cannot run, saying why.
    pub fn check(&self) -> Result<(), String> {
        let positive = |v: f64| v > 0.0 && v.is_finite();
        if !(self.force.is_finite() && self.force >= 0.0) {
            return Err(format!("--force {}: must be finite and ≥ 0", self.force));
        }
        if !self.angle.is_finite() {
            return Err(format!("--angle {}: must be finite", self.angle));
        }
        if !positive(self.duration) {
            return Err(format!("--duration {}: must be positive", self.duration));
        }
        if !(self.settle.is_finite() && self.settle >= 0.0) {
            return Err(format!("--settle {}: must be ≥ 0", self.settle));
        }
        if !(positive(self.caught_periods) && positive(self.caught_radius)) {
            return Err("the catch's periods and radius must be positive".into());
        }
        if !(positive(self.watch) && self.watch >= self.caught_periods) {
            return Err(format!(
                "--watch {}: must be at least the catch's {} periods",
                self.watch, self.caught_periods
            ));
        }
        if !positive(self.sample_period) || self.per_period == 0 {
            return Err("the sample period and the checks per period must be positive".into());
        }
        if !(self.perturbation.is_finite() && self.perturbation.abs() < 1e-3) {
            return Err(format!("perturbation {}: must be small", self.perturbation));
        }
        Ok(())
    }
}

/// What the pulse led to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// No contact at all, and back on the orbit (within the catch's radius for its periods).
    NoTouchdown,
    /// Touched down, then caught again.
    Caught,
    /// Touched down and not caught by the end of the watch.
    Held(Held),
    /// No contact, but not back within the catch's radius of the orbit by the end of the
    /// watch (counted with no touchdown in the map).
    Unsettled,
}

/// How a rotor not caught again moves at the end of the watch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Held {
    /// In contact and whirling backward (`whirl.backward`).
    BackwardWhirl,
    /// In contact throughout the last window, not in backward whirl.
    Rub,
    /// In and out of contact.
    Bouncing,
    /// Clear of the race for the last window but farther than the catch's radius from the
    /// steady orbit: on another orbit (the current-driven AMB's saturated large orbit).
    OffOrbit,
}

impl Outcome {
    pub fn label(&self) -> &'static str {
        match self {
            Outcome::NoTouchdown => "no touchdown",
            Outcome::Caught => "caught",
            Outcome::Held(Held::BackwardWhirl) => "held: backward whirl",
            Outcome::Held(Held::Rub) => "held: rub",
            Outcome::Held(Held::Bouncing) => "held: bouncing",
            Outcome::Held(Held::OffOrbit) => "not caught: clear of the race off the orbit",
            Outcome::Unsettled => "no touchdown; not back on the orbit",
        }
    }

    /// The map's three classes: 0 no touchdown, 1 caught, 2 held in contact.
    pub fn class(&self) -> usize {
        match self {
            Outcome::NoTouchdown | Outcome::Unsettled => 0,
            Outcome::Caught => 1,
            Outcome::Held(_) => 2,
        }
    }
}

/// The result of one recovery run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Recovery {
    pub outcome: Outcome,
    /// Contact onsets after the pulse's start.
    pub contacts: u64,
    /// The largest normal force (N), 0 without contact.
    pub peak_normal_force: f64,
    /// Caught (or back on the orbit without touching): the start of the clean window, s after
    /// the pulse's end.
    pub caught_after: Option<f64>,
    /// Time with `amb.saturated` (an actuator axis at its current or slew limit) after the
    /// pulse's start (s), summed between the located clamp events.
    pub saturated_time: f64,
    /// The largest distance from the steady orbit after the pulse's start (units of c), at the
    /// check samples.
    pub max_deviation: f64,
    /// The distance from the steady orbit at the end (units of c).
    pub final_deviation: f64,
    /// The time simulated after the pulse's end (s).
    pub watched: f64,
    /// The pulse's start (s).
    pub pulse_start: f64,
}

/// The steady orbit of the current loop of [`CurrentLoop`] with the linearised law and the
/// amplifier's lag G = ω_a/(jΩ + ω_a): m x'' = k_i i + k_s x + m e Ω² e^{jΩt} with
/// k_i I = G (−(k1 + k_s) − jΩ d_c) X, so X = m e Ω² / (G((k1 + k_s) + jΩ d_c) − k_s − mΩ²);
/// returns X and the current I (complex, as (re, im)) at the phase 0.
pub fn lagged_orbit(p: &Parameters, omega: f64) -> ([f64; 2], [f64; 2]) {
    let a = &p.actuator;
    let (wa, ks, ki) = (a.bandwidth, a.negative_stiffness(), a.current_gain());
    let (k, d) = CurrentLoop::gains(p);
    // G = wa / (wa + jΩ)
    let den = wa * wa + omega * omega;
    let g = [wa * wa / den, -wa * omega / den];
    let mul = |x: [f64; 2], y: [f64; 2]| [x[0] * y[0] - x[1] * y[1], x[0] * y[1] + x[1] * y[0]];
    let gl = mul(g, [k, omega * d]);
    let q = [gl[0] - ks - p.mass * omega * omega, gl[1]];
    let f0 = p.mass * p.eccentricity * omega * omega;
    let q2 = q[0] * q[0] + q[1] * q[1];
    let x = [f0 * q[0] / q2, -f0 * q[1] / q2];
    let gx = mul(gl, x);
    (x, [-gx[0] / ki, -gx[1] / ki])
}

/// The sampled current controller of the study: at each sample t_k (period h) it reads the
/// rotor's position s and velocity s' (an ideal sensor), commands the force
/// F = −k1 s − d_c s' and turns it into the current command with AmbController's conversion
/// (`models/amb_controller/src/current.rs::CurrentConversion`, its estimates the actuator's
/// own k_i, k_s): i_ref = (F − k_s s)/k_i = (−(k1 + k_s) s − d_c s')/k_i, held as a
/// first-order-hold ramp through the last two samples (`Simulation::set_inputs`).
///
/// d_c = d1 + (k1 + k_s)/ω_a, not d1: the amplifier's lag (phase Ω/ω_a ≈ 0.09 rad at ω_n)
/// turns part of the stiffness (k1 + k_s) into negative damping of about (k1 + k_s)/ω_a =
/// 350 N s/m, more than d1 = 100; with d1 alone the levitated loop is unstable (a pole at
/// +37 1/s with the defaults). The lead (k1 + k_s)/ω_a cancels the lag to first order, so the
/// loop's static stiffness is k1 and its damping about d1.
#[derive(Clone, Copy, Debug)]
pub struct CurrentLoop {
    conversion: CurrentConversion,
    stiffness: f64,
    damping: f64,
    /// The last command of each axis and its time.
    last: Option<(f64, [f64; 2])>,
}

impl CurrentLoop {
    /// The loop gains (k1 + k_s, d_c) on i_ref k_i = −(k1 + k_s) s − d_c s'.
    pub fn gains(p: &Parameters) -> (f64, f64) {
        let a = &p.actuator;
        let k = p.amb_stiffness + a.negative_stiffness();
        (k, p.amb_damping + k / a.bandwidth)
    }

    pub fn new(p: &Parameters) -> Self {
        CurrentLoop {
            conversion: CurrentConversion {
                gain: p.actuator.current_gain(),
                negative_stiffness: p.actuator.negative_stiffness(),
            },
            stiffness: p.amb_stiffness,
            damping: Self::gains(p).1,
            last: None,
        }
    }

    /// The current commands i_ref at the state `y`.
    pub fn commands(&self, y: &State) -> [f64; 2] {
        [(state::X, state::VX), (state::Y, state::VY)].map(|(s, v)| {
            let force = -self.stiffness * y[s] - self.damping * y[v];
            self.conversion.current(force, y[s])
        })
    }

    /// Sample at (t, y): the commands as ramps through the previous sample's.
    pub fn sample(&mut self, t: f64, y: &State) -> [Ramp; 2] {
        let now = self.commands(y);
        let ramps = std::array::from_fn(|axis| {
            let slope = match self.last {
                Some((t0, before)) if t > t0 => (now[axis] - before[axis]) / (t - t0),
                _ => 0.0,
            };
            Ramp {
                value: now[axis],
                slope,
                t_ref: t,
            }
        });
        self.last = Some((t, now));
        ramps
    }
}

/// The levitated start of `case` for its AMB model (see the module's doc) and the steady
/// orbit's reference: the centre (m) and the complex amplitude (m) at the phase 0.
pub fn start(case: &Case) -> Result<(Case, [f64; 2], [f64; 2]), String> {
    let mut lev = levitated(&Case {
        params: Parameters {
            amb_model: AmbModel::SpringDamper,
            ..case.params
        },
        ..*case
    })?;
    lev.params = case.params;
    let orbit = levitated_orbit(&lev);
    let omega = case.inputs.drive_speed.value;
    let theta = case.initial[state::THETA];
    let (c, s) = (theta.cos(), theta.sin());
    let rot = |a: [f64; 2]| [a[0] * c - a[1] * s, a[0] * s + a[1] * c];
    let amplitude = match case.params.amb_model {
        AmbModel::SpringDamper => {
            let u = [
                orbit.position[0] - orbit.centre[0],
                orbit.position[1] - orbit.centre[1],
            ];
            [u[0] * c + u[1] * s, u[1] * c - u[0] * s]
        }
        AmbModel::Currents => {
            let (x, i) = lagged_orbit(&case.params, omega);
            let (xr, ir) = (rot(x), rot(i));
            let y = &mut lev.initial;
            y[state::X] = orbit.centre[0] + xr[0];
            y[state::Y] = orbit.centre[1] + xr[1];
            y[state::VX] = -omega * xr[1];
            y[state::VY] = omega * xr[0];
            // the sag's current: k_i i = −k1 s_sag − k_s s_sag … is (−(k1 + k_s)/k_i) s_sag
            let (k, _) = CurrentLoop::gains(&case.params);
            let ki = case.params.actuator.current_gain();
            y[state::CURRENT_X] = ir[0] - k * orbit.centre[0] / ki;
            y[state::CURRENT_Y] = ir[1] - k * orbit.centre[1] / ki;
            // the loop's own orbit within the current limit (else it saturates every period)
            let limit = case.params.actuator.current_limit();
            let needed = ir[0].hypot(ir[1]) + k * orbit.centre[0].hypot(orbit.centre[1]) / ki;
            if needed >= limit {
                return Err(format!(
                    "at η = {:.4} the current loop's steady orbit needs {needed:.3} A, at least \
i_lim = {limit} A: no levitated start",
                    case.eta()
                ));
            }
            if (orbit.centre[0].hypot(orbit.centre[1]) + x[0].hypot(x[1])) >= case.params.clearance
            {
                return Err(format!(
                    "at η = {:.4} the current loop's steady orbit reaches the clearance: no \
levitated start",
                    case.eta()
                ));
            }
            x
        }
    };
    Ok((lev, orbit.centre, amplitude))
}

/// Run one recovery of `case` (its AMB model `case.params.amb_model`) under `spec`.
pub fn run(case: &Case, spec: &RecoverSpec) -> Result<Recovery, String> {
    run_traced(case, spec, None)
}

/// One check sample of a traced run: t (s), r/c from the bearing centre, the distance from the
/// steady orbit (units of c), N (N), the control currents i_x, i_y (A; 0 for the
/// spring–damper).
pub type TraceSample = [f64; 6];

/// [`run`], pushing every check sample onto `trace` when given.
pub fn run_traced(
    case: &Case,
    spec: &RecoverSpec,
    mut trace: Option<&mut Vec<TraceSample>>,
) -> Result<Recovery, String> {
    spec.check()?;
    let (mut lev, centre, amplitude) = start(case)?;
    if spec.perturbation != 0.0 {
        for i in [state::X, state::Y, state::VX, state::VY] {
            lev.initial[i] *= 1.0 + spec.perturbation;
        }
    }
    let p = lev.params;
    let currents = p.amb_model == AmbModel::Currents;
    let period = lev.forcing_period();
    let mut sim = lev.start().map_err(|e| e.to_string())?;
    let mut control = CurrentLoop::new(&p);
    let base = lev.inputs;
    let t_pulse = spec.settle * period;
    let t_end_pulse = t_pulse + spec.duration;
    let t_final = t_end_pulse + spec.watch * period;
    let check = period / spec.per_period as f64;
    let h = spec.sample_period;
    let push = [spec.force * spec.angle.cos(), spec.force * spec.angle.sin()];
    let deviation = |y: &State| {
        let (c, s) = (y[state::THETA].cos(), y[state::THETA].sin());
        let ox = centre[0] + amplitude[0] * c - amplitude[1] * s;
        let oy = centre[1] + amplitude[0] * s + amplitude[1] * c;
        (y[state::X] - ox).hypot(y[state::Y] - oy) / p.clearance
    };
    let mut saturated_time = 0.0;
    let (mut k_control, mut k_check) = (0u64, 1u64);
    let mut contacts_before = 0;
    let mut clean_since: Option<f64> = None;
    // the last check sample clear of the race or with a new onset: a rub after it
    let mut last_break = 0.0;
    // the last check sample in contact or with a new onset
    let mut last_contact = 0.0;
    let mut last_onsets = 0;
    let mut max_deviation: f64 = 0.0;
    let mut result = None;
    loop {
        let t = sim.time();
        // the inputs from t on: the pulse, and the controller's sample on its grid
        let in_pulse = t >= t_pulse && t < t_end_pulse;
        let mut inputs = Inputs {
            amb_force: if in_pulse {
                push.map(Ramp::constant)
            } else {
                base.amb_force
            },
            ..*sim.inputs()
        };
        let control_due = currents && (k_control as f64) * h <= t;
        if control_due {
            inputs.amb_current = control.sample(t, sim.state());
            while (k_control as f64) * h <= t {
                k_control += 1;
            }
        }
        if inputs != *sim.inputs() {
            sim.set_inputs(inputs);
        }
        let mut next = (k_check as f64) * check;
        if currents {
            next = next.min(k_control as f64 * h);
        }
        for edge in [t_pulse, t_end_pulse] {
            if edge > t {
                next = next.min(edge);
            }
        }
        let next = next.min(t_final);
        // advance, summing the time saturated between the located events
        loop {
            let t0 = sim.time();
            let was = sim.system().amb_saturated();
            let (_, event) = sim
                .advance_to_first_event(next)
                .map_err(|e| format!("at t = {t0}: {e}"))?;
            if was && t0 >= t_pulse {
                saturated_time += sim.time() - t0;
            }
            if event.is_none() {
                break;
            }
        }
        let t = sim.time();
        if t < t_pulse {
            contacts_before = sim.outputs().contact_count;
        }
        if (k_check as f64) * check <= t * (1.0 + 1e-14) {
            k_check += 1;
            let o = sim.outputs();
            if let Some(trace) = trace.as_deref_mut() {
                let y = sim.state();
                let (bx, by) = (p.misalignment[0], p.misalignment[1]);
                trace.push([
                    t,
                    (y[state::X] - bx).hypot(y[state::Y] - by) / p.clearance,
                    deviation(y),
                    o.normal_force,
                    y[state::CURRENT_X],
                    y[state::CURRENT_Y],
                ]);
            }
            if t < t_pulse {
                if o.contact_count > 0 {
                    return Err(format!(
                        "no levitated start: the rotor touched down at t = {:.4} s while settling \
before the pulse",
                        o.impact_time
                    ));
                }
            } else {
                let d = deviation(sim.state());
                max_deviation = max_deviation.max(d);
                let onsets = o.contact_count - contacts_before;
                let clean = !o.contact_active && onsets == last_onsets && d < spec.caught_radius;
                if !o.contact_active || onsets != last_onsets {
                    last_break = t;
                }
                if o.contact_active || onsets != last_onsets {
                    last_contact = t;
                }
                last_onsets = onsets;
                if t >= t_end_pulse && clean {
                    let since = *clean_since.get_or_insert(t);
                    if t - since >= spec.caught_periods * period * (1.0 - 1e-12) {
                        result = Some(since);
                    }
                } else {
                    clean_since = None;
                }
            }
        }
        if result.is_some() || t >= t_final {
            break;
        }
    }
    let o = sim.outputs();
    let contacts = o.contact_count - contacts_before;
    let window = spec.caught_periods * period;
    let outcome = match (contacts, result) {
        (0, Some(_)) => Outcome::NoTouchdown,
        (_, Some(_)) => Outcome::Caught,
        (0, None) => Outcome::Unsettled,
        _ if o.backward_whirl => Outcome::Held(Held::BackwardWhirl),
        _ if sim.time() - last_break >= window * (1.0 - 1e-12) => Outcome::Held(Held::Rub),
        _ if sim.time() - last_contact >= window * (1.0 - 1e-12) => Outcome::Held(Held::OffOrbit),
        _ => Outcome::Held(Held::Bouncing),
    };
    Ok(Recovery {
        outcome,
        contacts,
        peak_normal_force: o.peak_normal_force,
        caught_after: result.map(|s| s - t_end_pulse),
        saturated_time,
        max_deviation,
        final_deviation: deviation(sim.state()),
        watched: sim.time() - t_end_pulse,
        pulse_start: t_pulse,
    })
}

/// A map's point: the outcome of a run and of its perturbed twin.
#[derive(Clone, Debug, PartialEq)]
pub struct RecoverPoint {
    pub ix: usize,
    pub iy: usize,
    pub model: AmbModel,
    pub force: f64,
    pub eta: f64,
    /// Err: no levitated start (or a failed run), with why.
    pub run: Result<Recovery, String>,
    pub perturbed: Result<Recovery, String>,
}

impl RecoverPoint {
    /// The outcome class changes under the perturbation of the start.
    pub fn flips(&self) -> bool {
        match (&self.run, &self.perturbed) {
            (Ok(a), Ok(b)) => a.outcome.class() != b.outcome.class(),
            _ => false,
        }
    }
}

/// Run the map over `forces` × `etas` for both AMB models, each point twice (the start as is
/// and perturbed by `perturbation` relative), on the rayon pool; `on_point` is called as each
/// finishes. Returns the points in order (model, η, F).
pub fn run_map<F>(
    case: &Case,
    spec: &RecoverSpec,
    forces: &[f64],
    etas: &[f64],
    perturbation: f64,
    on_point: F,
) -> Vec<RecoverPoint>
where
    F: Fn(&RecoverPoint) + Sync,
{
    let tasks: VecDeque<(AmbModel, usize, usize)> = [AmbModel::SpringDamper, AmbModel::Currents]
        .into_iter()
        .flat_map(|m| {
            (0..etas.len()).flat_map(move |iy| (0..forces.len()).map(move |ix| (m, ix, iy)))
        })
        .collect();
    let results = Mutex::new(Vec::with_capacity(tasks.len()));
    run_queue(tasks, |(model, ix, iy)| {
        let mut c = *case;
        c.params.amb_model = model;
        c.set_eta(etas[iy]);
        let one = |eps: f64| {
            let s = RecoverSpec {
                force: forces[ix],
                perturbation: eps,
                ..*spec
            };
            run(&c, &s)
        };
        let point = RecoverPoint {
            ix,
            iy,
            model,
            force: forces[ix],
            eta: etas[iy],
            run: one(0.0),
            perturbed: one(perturbation),
        };
        on_point(&point);
        results.lock().unwrap().push(point);
    });
    let mut out = results.into_inner().unwrap();
    out.sort_by_key(|p| (p.model == AmbModel::Currents, p.iy, p.ix));
    out
}

/// One force of a bisection: F (N), the outcome and the perturbed start's.
pub type BisectRun = (f64, Outcome, Outcome);

/// A bisection of the force between `lo` and `hi` (N) for the first change of the outcome
/// class ([`Outcome::class`]): `steps` halvings of the bracket, each force run as is and with the
/// start perturbed by `perturbation` relative. Returns every run (F, outcome, perturbed outcome)
/// in the order run, and the final bracket (F below, F above); Err if the ends have the same
/// class or a run fails.
pub fn bisect(
    case: &Case,
    spec: &RecoverSpec,
    (mut lo, mut hi): (f64, f64),
    steps: usize,
    perturbation: f64,
) -> Result<(Vec<BisectRun>, (f64, f64)), String> {
    let mut runs = Vec::new();
    let mut at = |force: f64| -> Result<usize, String> {
        let one = |eps: f64| {
            let s = RecoverSpec {
                force,
                perturbation: eps,
                ..*spec
            };
            run(case, &s).map(|r| r.outcome)
        };
        let (a, b) = (one(0.0)?, one(perturbation)?);
        runs.push((force, a, b));
        Ok(a.class())
    };
    let (c_lo, c_hi) = (at(lo)?, at(hi)?);
    if c_lo == c_hi {
        return Err(format!(
            "bisection: F = {lo} N and F = {hi} N have the same outcome class ({c_lo})"
        ));
    }
    for _ in 0..steps {
        let mid = 0.5 * (lo + hi);
        if at(mid)? == c_lo {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((runs, (lo, hi)))
}
