//! AmbController through the `CoSimModel` trait the glue drives (the glue itself is tested in
//! fmi/fmi2; the packaged FMU through fmpy in tests/python/test_closed_loop.py).

use super::*;
use interface::{defaults, vr};
use model_description::{BaseType, Causality};

/// The FMI 2.0 modelDescription.xml of the table.
static MODEL_DESCRIPTION_XML: std::sync::LazyLock<String> =
    std::sync::LazyLock::new(|| interface::INTERFACE.fmi2_xml("2000-01-01T00:00:00Z"));

fn no_log(_: LogCategory, _: &str) {}

fn initialized() -> AmbController {
    let mut c = AmbController::new();
    c.setup_experiment(0.0, None);
    c.exit_initialization().unwrap();
    c
}

/// The table's start values are the model's defaults (`new` takes them from the table).
#[test]
fn table_start_values_are_the_model_defaults() {
    let c = AmbController::new();
    for v in interface::VARIABLES {
        let Some(start) = v.start else { continue };
        match v.base_type {
            BaseType::Real => assert_eq!(c.get_real(v.value_reference), start, "{}", v.name),
            BaseType::Enumeration(_) => {
                assert_eq!(c.get_integer(v.value_reference) as f64, start, "{}", v.name)
            }
            other => panic!("{}: a {other:?} row", v.name),
        }
    }
    assert!(c.get_boolean(vr::POWERED));
}

/// The settable Real rows.
fn settable_reals() -> impl Iterator<Item = &'static Variable> {
    interface::VARIABLES.iter().filter(|v| {
        matches!(v.causality, Causality::Parameter | Causality::Input)
            && v.base_type == BaseType::Real
    })
}

#[test]
fn every_parameter_round_trips() {
    for v in settable_reals() {
        let mut c = AmbController::new();
        let value = v.start.unwrap() * 0.5 + 1e-6;
        c.set_real(v.value_reference, value).unwrap();
        assert_eq!(c.get_real(v.value_reference), value, "{}", v.name);
    }
}

/// Each row's accessor fits its row (a row cannot lack one: `variable_table!` does not compile a
/// row without `=> accessor`), and no two rows share a field: every settable Real set to a
/// value of its own reads back that value.
#[test]
fn every_row_has_an_accessor_of_its_kind_and_its_own_field() {
    assert_eq!(interface::ACCESSORS.len(), interface::VARIABLES.len());
    assert_eq!(access::misfits::<AmbController>(), Vec::<String>::new());
    let mut c = AmbController::new();
    let settable: Vec<(u32, f64)> = settable_reals()
        .enumerate()
        .map(|(i, v)| (v.value_reference, 1000.0 + i as f64))
        .collect();
    for &(vr, value) in &settable {
        c.set_real(vr, value).unwrap();
    }
    for &(vr, value) in &settable {
        assert_eq!(c.get_real(vr), value, "value reference {vr}");
    }
}

/// A point mass m x'' = F − m g under the default gains, stepped like a co-simulation master
/// (measure, command, hold the force over h; the mass integrated exactly for the held force):
/// from rest on the bearing at y = −c it centres to 1e-3 c within 0.3 s, and the integral
/// carries the weight m g.
#[test]
fn default_gains_levitate_a_point_mass_against_gravity() {
    let (m, g, c, h) = (3.36, 9.81, 3e-4, 1e-4);
    let mut ctrl = initialized();
    ctrl.set_real(vr::T_FAIL, 10.0).unwrap();
    let (mut y, mut v) = (-c, 0.0);
    let mut peak: f64 = 0.0;
    let mut t = 0.0;
    for _ in 0..3000 {
        ctrl.set_real(vr::SENSOR_Y, y).unwrap();
        let force = ctrl.get_real(vr::AMB_FY);
        let a = force / m - g;
        y += v * h + 0.5 * a * h * h;
        v += a * h;
        ctrl.do_step(t, h, &mut no_log);
        t += h;
        if t > 0.01 {
            peak = peak.max(y.abs());
        }
    }
    assert!(y.abs() < 1e-3 * c, "y = {y:e}");
    assert!(peak < c, "overshoot {peak:e} touches the bearing");
    ctrl.set_real(vr::SENSOR_Y, y).unwrap();
    let weight = m * g;
    assert!((ctrl.get_real(vr::AMB_FY) - weight).abs() < 1e-2 * weight);
}

#[test]
fn outputs_follow_the_inputs_at_once_without_a_derivative_kick() {
    let mut c = initialized();
    c.set_real(vr::SENSOR_X, 1e-5).unwrap();
    assert_eq!(c.get_real(vr::AMB_FX), -defaults::KP * 1e-5);
    assert_eq!(c.get_real(vr::AMB_FY), 0.0);
    // After the first step a change of the measurement shows the filtered derivative.
    c.do_step(0.0, 1e-4, &mut no_log);
    c.set_real(vr::SENSOR_X, 2e-5).unwrap();
    let integral = -1e-5 * 1e-4;
    let filter = -1e-5;
    let expected = defaults::KP * -2e-5
        + defaults::KI * integral
        + defaults::KD * (-2e-5 - filter) / defaults::TF;
    assert!((c.get_real(vr::AMB_FX) - expected).abs() < 1e-9 * expected.abs());
}

#[test]
fn saturation_is_reported() {
    let mut c = initialized();
    c.set_real(vr::SENSOR_Y, -3e-4).unwrap();
    assert_eq!(c.get_real(vr::AMB_FY), defaults::FMAX);
    assert!(c.get_boolean(vr::SATURATED));
}

#[test]
fn power_loss_at_tfail_zeroes_the_forces_and_freezes_the_states() {
    let mut c = initialized();
    c.set_real(vr::T_FAIL, 3e-4).unwrap();
    c.set_real(vr::SENSOR_X, 1e-5).unwrap();
    let mut messages = Vec::new();
    let mut t = 0.0;
    for _ in 0..3 {
        assert!(c.get_boolean(vr::POWERED));
        assert_ne!(c.get_real(vr::AMB_FX), 0.0);
        c.do_step(t, 1e-4, &mut |_, m| messages.push(m.to_string()));
        t += 1e-4;
    }
    // t = 3e-4 accumulated in floating point is within round-off of tFail.
    assert!(!c.get_boolean(vr::POWERED));
    assert_eq!(c.get_real(vr::AMB_FX), 0.0);
    assert_eq!(c.get_real(vr::AMB_FY), 0.0);
    assert_eq!(messages.len(), 1, "{messages:?}");
    assert!(messages[0].contains("power loss"));
    let frozen = c.axes;
    c.do_step(t, 1e-4, &mut no_log);
    assert_eq!(c.axes, frozen);
}

#[test]
fn drive_speed_ramp() {
    let r = SpeedRamp {
        omega_start: 10.0,
        omega_end: 110.0,
        t_start: 1.0,
        t_end: 2.0,
    };
    assert_eq!(r.at(0.0), 10.0);
    assert_eq!(r.at(1.5), 60.0);
    assert_eq!(r.at(3.0), 110.0);
    let step = SpeedRamp { t_end: 1.0, ..r };
    assert_eq!(step.at(0.999), 10.0);
    assert_eq!(step.at(1.0), 110.0);
}

#[test]
fn bad_parameters_are_refused_by_name() {
    let mut c = AmbController::new();
    c.set_real(vr::RAMP_T_END, 0.0).unwrap();
    let err = c.exit_initialization().unwrap_err();
    assert!(err.contains("ramp.tEnd = 0"), "{err}");
    let mut c = initialized();
    assert!(c.set_real(vr::KD, -1.0).unwrap_err().contains("kd = -1"));
    assert_eq!(c.get_real(vr::KD), defaults::KD, "refused value not kept");
}

/// A serialized state restores a controller that continues bit for bit like the original,
/// the speed loop's integrator included.
#[test]
fn serialized_state_continues_bit_identically() {
    let mut a = initialized();
    a.set_real(vr::SENSOR_X, 2e-5).unwrap();
    a.set_real(vr::SENSOR_Y, -1e-4).unwrap();
    a.set_real(vr::SENSOR_OMEGA, 3.0).unwrap();
    a.do_step(0.0, 1e-4, &mut no_log);
    assert_eq!(
        a.speed.integral,
        -3.0 * 1e-4,
        "the drive state is not trivial"
    );
    let mut bytes = Vec::new();
    a.serialize(&mut bytes);
    let mut b = AmbController::deserialize(&bytes).unwrap();
    assert_eq!(a, b);
    for k in 1..50 {
        let t = k as f64 * 1e-4;
        for c in [&mut a, &mut b] {
            c.set_real(vr::SENSOR_X, 1e-5 * (k as f64).sin()).unwrap();
            c.set_real(vr::SENSOR_OMEGA, 10.0 * (k as f64).cos())
                .unwrap();
            c.do_step(t, 1e-4, &mut no_log);
        }
        for output in [vr::AMB_FX, vr::DRIVE_TORQUE] {
            assert_eq!(a.get_real(output).to_bits(), b.get_real(output).to_bits());
        }
    }
    assert_eq!(a, b);

    let mut longer = bytes.clone();
    longer.push(0);
    assert!(AmbController::deserialize(&longer).is_err());
    assert!(AmbController::deserialize(&bytes[..bytes.len() - 1]).is_err());
}

// ----- the drive's speed loop (crate::speed) -------------------------------------------------

/// The designed natural frequency ω_s and the rotor's polar inertia I_p of the plant.
const OMEGA_S: f64 = defaults::DRIVE_BANDWIDTH;
const IP: f64 = defaults::DRIVE_IP;

/// An initialized controller with the speed command `ramp` and no power loss within the runs.
fn drive_controller(ramp: SpeedRamp) -> AmbController {
    let mut c = initialized();
    for (vr, value) in [
        (vr::T_FAIL, 10.0),
        (vr::OMEGA_START, ramp.omega_start),
        (vr::OMEGA_END, ramp.omega_end),
        (vr::RAMP_T_START, ramp.t_start),
        (vr::RAMP_T_END, ramp.t_end),
    ] {
        c.set_real(vr, value).unwrap();
    }
    c
}

/// A step of the speed command at t = 0 from `from` to `to`.
fn speed_step(from: f64, to: f64) -> SpeedRamp {
    SpeedRamp {
        omega_start: from,
        omega_end: to,
        t_start: 0.0,
        t_end: 0.0,
    }
}

/// One communication point of [`spin`]: the time, the plant's speed and the command the
/// controller gives for it.
#[derive(Clone, Copy, Debug)]
struct SpinPoint {
    t: f64,
    omega: f64,
    torque: f64,
    saturated: bool,
    integral: f64,
}

/// The rotor's spin I_p Ω' = T − T_load (`load` a function of time) under the controller's
/// `drive.torque`, stepped like a co-simulation master: measure, command, hold the torque over
/// h (the load is sampled at the step's start too), the spin integrated exactly for the held
/// torque. From Ω(0) = `omega0` to `stop`.
fn spin(
    c: &mut AmbController,
    omega0: f64,
    load: impl Fn(f64) -> f64,
    h: f64,
    stop: f64,
) -> Vec<SpinPoint> {
    let mut omega = omega0;
    let mut points = Vec::new();
    let steps = (stop / h).round() as usize;
    for k in 0..=steps {
        let t = k as f64 * h;
        c.set_real(vr::SENSOR_OMEGA, omega).unwrap();
        let torque = c.get_real(vr::DRIVE_TORQUE);
        points.push(SpinPoint {
            t,
            omega,
            torque,
            saturated: c.get_boolean(vr::DRIVE_SATURATED),
            integral: c.speed.integral,
        });
        if k < steps {
            omega += (torque - load(t)) * h / IP;
            c.do_step(t, h, &mut no_log);
        }
    }
    points
}

/// The largest |Ω − expected(t)| of a run.
fn max_deviation(points: &[SpinPoint], expected: impl Fn(f64) -> f64) -> f64 {
    points
        .iter()
        .map(|p| (p.omega - expected(p.t)).abs())
        .fold(0.0, f64::max)
}

/// The defaults are the design of interface::defaults: kp = 2 ζ ω_s I_p, ki = ω_s² I_p with
/// ζ = 1 (two places state them).
#[test]
fn default_speed_gains_are_the_critically_damped_design() {
    assert!((defaults::DRIVE_KP - 2.0 * OMEGA_S * IP).abs() < 1e-15);
    assert!((defaults::DRIVE_KI - OMEGA_S * OMEGA_S * IP).abs() < 1e-15);
}

/// A speed step ΔΩ from 800 to 857 rad/s (unsaturated: kp ΔΩ = 2.3 N m < 5 N m) on the plant
/// I_p Ω' = T: the closed loop (2 ω_s s + ω_s²)/(s + ω_s)² answers
/// Ω(t) = 800 + ΔΩ (1 − e^(−ω_s t) (1 − ω_s t)), peaking at ΔΩ (1 + e^−2) at t = 2/ω_s.
/// The sampled loop differs by the zero-order hold's half-step delay times the largest slope
/// 2 ω_s ΔΩ, so by at most ω_s h ΔΩ (0.11 rad/s at h = 1e-4 s), and converges to the formula
/// at first order in h (halving h halves the deviation, to 10 %). No steady-state error: at
/// 1 s the formula's 2e-6 rad/s.
#[test]
fn speed_step_response_is_the_designed_critically_damped_loop() {
    let (from, to) = (800.0, 857.0);
    let delta = to - from;
    let w = OMEGA_S;
    let formula = |t: f64| from + delta * (1.0 - (-w * t).exp() * (1.0 - w * t));
    let mut deviations = Vec::new();
    for h in [1e-4, 5e-5] {
        let mut c = drive_controller(speed_step(from, to));
        let run = spin(&mut c, from, |_| 0.0, h, 1.0);
        assert!(run.iter().all(|p| !p.saturated));
        let deviation = max_deviation(&run, formula);
        assert!(deviation <= w * h * delta, "h = {h}: {deviation}");
        deviations.push(deviation);
        let peak = run
            .iter()
            .max_by(|a, b| a.omega.total_cmp(&b.omega))
            .unwrap();
        let expected_peak = from + delta * (1.0 + (-2.0f64).exp());
        assert!(
            (peak.omega - expected_peak).abs() <= w * h * delta,
            "{peak:?}"
        );
        assert!((peak.t - 2.0 / w).abs() <= 0.05 / w, "{peak:?}");
        let last = run.last().unwrap();
        assert!((last.omega - to).abs() < 1e-5, "{last:?}");
    }
    let order = deviations[0] / deviations[1];
    assert!((order - 2.0).abs() < 0.2, "{deviations:?}");
}

/// A constant load torque T_L = 0.15 N m (the touchdown friction μ N R) from t = 0 on a rotor
/// running at the command 857 rad/s: the error E(s) = T_L / (I_p (s + ω_s)²) gives
/// e(t) = (T_L / I_p) t e^(−ω_s t), the peak T_L / (e I_p ω_s) = 2.76 rad/s at 1/ω_s = 50 ms,
/// and no steady-state error: the integrator takes the load (T → T_L). The sampled loop sees
/// the load half a step late: deviation ≤ (h/2) max |e'| = (T_L / I_p) h / 2.
#[test]
fn constant_load_torque_leaves_no_steady_state_speed_error() {
    let (omega, load, h) = (857.0, 0.15, 1e-4);
    let w = OMEGA_S;
    let mut c = drive_controller(speed_step(omega, omega));
    let run = spin(&mut c, omega, |_| load, h, 1.0);
    let formula = |t: f64| omega - load / IP * t * (-w * t).exp();
    let tolerance = load / IP * h / 2.0;
    assert!(max_deviation(&run, formula) <= tolerance);
    let lowest = run
        .iter()
        .min_by(|a, b| a.omega.total_cmp(&b.omega))
        .unwrap();
    let expected_drop = load / (std::f64::consts::E * IP * w);
    assert!(
        (omega - lowest.omega - expected_drop).abs() <= tolerance,
        "{lowest:?}"
    );
    // At 1 s = 20/ω_s the formula's error is 150 · e^−20 = 3e-7 rad/s.
    let last = run.last().unwrap();
    assert!((last.omega - omega).abs() < 1e-6, "{last:?}");
    assert!((last.torque - load).abs() < 1e-6, "{last:?}");
}

/// The default ramp 0 → 1285 rad/s over 0.1 s … 0.5 s (α = 3212.5 rad/s²) needs I_p α = 3.2 N m,
/// within drive.torqueMax. With the feed-forward I_p Ω_cmd' the rotor follows it to within half
/// a step of ramp, α h / 2 = 0.16 rad/s: over a step the measurement is held while the command
/// ramps, so the integrator sees the step's mean error and settles where that is zero, with
/// the sampled speed α h / 2 ahead (reached to 1 % at the ramp's end). Without the feed-forward
/// (drive.Ip = 0) the PI loop lags by e(t) = α t e^(−ω_s t), at most α / (e ω_s) = 59 rad/s (to
/// the hold's relative ω_s h and the sampled ramp start: 1 %).
#[test]
fn the_feed_forward_tracks_the_default_ramp_to_half_a_step() {
    let ramp = SpeedRamp {
        omega_start: defaults::OMEGA_START,
        omega_end: defaults::OMEGA_END,
        t_start: defaults::RAMP_T_START,
        t_end: defaults::RAMP_T_END,
    };
    let alpha = (ramp.omega_end - ramp.omega_start) / (ramp.t_end - ramp.t_start);
    let h = 1e-4;
    let lag = |run: &[SpinPoint]| {
        run.iter()
            .map(|p| (ramp.at(p.t) - p.omega).abs())
            .fold(0.0, f64::max)
    };

    let mut c = drive_controller(ramp);
    let run = spin(&mut c, 0.0, |_| 0.0, h, 0.7);
    assert!(run.iter().all(|p| !p.saturated));
    let peak_torque = run.iter().map(|p| p.torque).fold(0.0, f64::max);
    assert!(
        (peak_torque - IP * alpha).abs() < 1e-2 * IP * alpha,
        "{peak_torque}"
    );
    let half_step = alpha * h / 2.0;
    assert!(lag(&run) <= 1.01 * half_step, "{}", lag(&run));
    let at_end = run.iter().find(|p| p.t >= ramp.t_end).unwrap();
    assert!((at_end.omega - ramp.omega_end - half_step).abs() < 1e-2 * half_step);

    let mut c = drive_controller(ramp);
    c.set_real(vr::DRIVE_IP, 0.0).unwrap();
    let run = spin(&mut c, 0.0, |_| 0.0, h, 0.7);
    let expected = alpha / (std::f64::consts::E * OMEGA_S);
    assert!(
        (lag(&run) - expected).abs() < 1e-2 * expected,
        "{}",
        lag(&run)
    );
}

/// A step 0 → 857 rad/s saturates: T = Tmax exactly (Ω' = Tmax / I_p = 5000 rad/s²) while
/// kp e > Tmax, i.e. down to e0 = Tmax / kp = 125 rad/s, reached at (857 − 125) / 5000 =
/// 0.1464 s, with the integrator held at exactly 0 (conditional integration). From there the
/// loop is linear from e(0) = e0, I = 0: e(τ) = e0 (1 − ω_s τ) e^(−ω_s τ), so the overshoot is
/// e0 e^−2 = 16.9 rad/s at τ = 2/ω_s. (Without anti-windup the integrator would hold about
/// ∫e = 75 rad, ki ∫e = 30 N m: an overshoot of hundreds of rad/s.) Tolerances: the
/// desaturation falls within a step (α h = 0.5 rad/s of e0, 0.4 %) and the hold's ω_s h: 1 %.
#[test]
fn saturated_step_accelerates_at_the_limit_and_anti_windup_bounds_the_overshoot() {
    let target = 857.0;
    let limit = defaults::DRIVE_TORQUE_MAX;
    let e0 = limit / defaults::DRIVE_KP;
    let h = 1e-4;
    let mut c = drive_controller(speed_step(0.0, target));
    let run = spin(&mut c, 0.0, |_| 0.0, h, 1.0);
    let saturated: Vec<&SpinPoint> = run.iter().take_while(|p| p.saturated).collect();
    assert!(saturated
        .iter()
        .all(|p| p.torque == limit && p.integral == 0.0));
    // The acceleration is exactly the limit's: Ω = (Tmax / I_p) t to round-off.
    for p in &saturated {
        assert!((p.omega - limit / IP * p.t).abs() < 1e-9 * target, "{p:?}");
    }
    let out = saturated.last().unwrap().t + h;
    let expected_out = (target - e0) / (limit / IP);
    assert!(
        (out - expected_out).abs() <= h,
        "left saturation at {out} s"
    );
    assert!(run.iter().skip(saturated.len()).all(|p| !p.saturated));
    let overshoot = run.iter().map(|p| p.omega - target).fold(0.0, f64::max);
    let expected = e0 * (-2.0f64).exp();
    assert!(
        (overshoot - expected).abs() < 1e-2 * expected,
        "{overshoot}"
    );
    let last = run.last().unwrap();
    assert!((last.omega - target).abs() < 1e-3, "{last:?}");
}

/// From the first communication point t ≥ tFail on the drive torque is exactly 0 whatever
/// sensor.Omega says (the AMB forces with it), drive.saturated is false, and the speed loop's
/// integrator is frozen; the rotor then decelerates by the load alone, Ω' = −T_L / I_p.
#[test]
fn power_loss_at_tfail_zeroes_the_drive_torque_and_freezes_its_integrator() {
    let (omega, load, h, fail) = (857.0, 0.15, 1e-4, 0.05);
    let mut c = drive_controller(speed_step(omega, omega));
    c.set_real(vr::T_FAIL, fail).unwrap();
    let run = spin(&mut c, omega, |_| load, h, 0.1);
    let powered = |t: f64| t < fail - 1e-9 * fail;
    let (before, after): (Vec<&SpinPoint>, Vec<&SpinPoint>) =
        run.iter().partition(|p| powered(p.t));
    assert_eq!(before.len(), 500);
    assert!(before.iter().skip(1).all(|p| p.torque > 0.0));
    assert!(after
        .iter()
        .all(|p| p.torque.to_bits() == 0.0f64.to_bits() && !p.saturated));
    let frozen = after[0].integral;
    assert!(frozen > 0.0 && after.iter().all(|p| p.integral == frozen));
    let slope =
        (after.last().unwrap().omega - after[0].omega) / (after.last().unwrap().t - after[0].t);
    assert!((slope + load / IP).abs() < 1e-9 * load / IP, "{slope}");
    for measured in [0.0, -1e4, 1e4] {
        c.set_real(vr::SENSOR_OMEGA, measured).unwrap();
        assert_eq!(c.get_real(vr::DRIVE_TORQUE).to_bits(), 0.0f64.to_bits());
        assert!(!c.get_boolean(vr::POWERED) && !c.get_boolean(vr::DRIVE_SATURATED));
    }
    assert_eq!(c.get_real(vr::AMB_FX), 0.0);
}

/// The speed loop's integrator does not depend on how a step is subdivided: one step of h
/// equals two of h/2 with the measurement held, the ramp's corner inside the step included
/// (the error integral is exact for the piecewise linear command), to round-off.
#[test]
fn speed_integrator_is_exact_for_any_subdivision() {
    let ramp = SpeedRamp {
        omega_start: 100.0,
        omega_end: 300.0,
        t_start: 0.01,
        t_end: 0.02,
    };
    let h = 0.015; // the step [0, h] contains tStart, [h, 2h] contains tEnd
    let mut one = drive_controller(ramp);
    one.set_real(vr::SENSOR_OMEGA, 120.0).unwrap();
    // Unsaturated throughout (the ramp's feed-forward alone is 1e-3 · 2e4 = 20 N m).
    one.set_real(vr::DRIVE_TORQUE_MAX, 100.0).unwrap();
    let mut two = one.clone();
    let mut t = 0.0;
    for _ in 0..2 {
        one.do_step(t, h, &mut no_log);
        two.do_step(t, h / 2.0, &mut no_log);
        two.do_step(t + h / 2.0, h / 2.0, &mut no_log);
        t += h;
    }
    // ∫ (command − 120) dt over [0, 0.03]: 0.01 · (100 − 120) + 0.01 · (200 − 120) + 0.01 ·
    // (300 − 120) = −0.2 + 0.8 + 1.8 = 2.4 rad.
    assert!((one.speed.integral - 2.4).abs() < 1e-14, "{:?}", one.speed);
    assert!((two.speed.integral - one.speed.integral).abs() < 1e-14);
}

#[test]
fn error_integral_of_the_ramp_is_exact() {
    let r = SpeedRamp {
        omega_start: 10.0,
        omega_end: 110.0,
        t_start: 1.0,
        t_end: 2.0,
    };
    // 0.5 · 10 + 1 · 60 + 0.5 · 110 = 120, minus measured 5 · 2 s.
    assert_eq!(r.error_integral(0.5, 2.5, 5.0), 110.0);
    assert_eq!(r.error_integral(1.25, 1.75, 0.0), 0.5 * 60.0);
    assert_eq!(r.error_integral(3.0, 3.0, 0.0), 0.0);
    let step = SpeedRamp { t_end: 1.0, ..r };
    assert_eq!(step.error_integral(0.5, 1.5, 0.0), 0.5 * 10.0 + 0.5 * 110.0);
    assert_eq!(r.slope(1.0), 100.0);
    assert_eq!(r.slope(2.0), 0.0);
    assert_eq!(step.slope(1.0), 0.0);
    // Corners missed by round-off (as tFail: 1e-9 max(|t|, 1) s) count as passed.
    assert_eq!(r.slope(1.0 - 1e-12), 100.0);
    assert_eq!(r.slope(2.0 - 1e-12), 0.0);
    assert_eq!(r.slope(2.0 - 1e-6), 100.0);
}

/// The ScalarVariable element of `name` in the generated modelDescription.xml.
fn scalar_variable(name: &str) -> &'static str {
    let xml: &'static str = &MODEL_DESCRIPTION_XML;
    let start = xml
        .find(&format!("<ScalarVariable name=\"{name}\""))
        .unwrap_or_else(|| panic!("{name} is not in modelDescription.xml"));
    let end = start + xml[start..].find("</ScalarVariable>").unwrap();
    &xml[start..end]
}

/// The new variables as modelDescription.xml declares them: causality, variability, initial,
/// unit and start, and drive.torque's direct dependency on sensor.Omega (ModelStructure).
#[test]
fn drive_variables_in_the_model_description() {
    let expected: [(&str, &[&str]); 7] = [
        (
            "sensor.Omega",
            &[
                "valueReference=\"3\"",
                "causality=\"input\" variability=\"continuous\">",
                "unit=\"rad/s\" start=\"0\"",
            ],
        ),
        (
            "drive.torque",
            &[
                "valueReference=\"15\"",
                "causality=\"output\" variability=\"continuous\" initial=\"calculated\"",
                "<Real declaredType=\"Torque\" unit=\"N.m\"/>",
            ],
        ),
        (
            "drive.saturated",
            &[
                "valueReference=\"16\"",
                "causality=\"output\" variability=\"discrete\" initial=\"calculated\"",
                "<Boolean/>",
            ],
        ),
        (
            "drive.kp",
            &[
                "causality=\"parameter\" variability=\"tunable\"",
                "unit=\"N.m.s/rad\" start=\"0.04\" min=\"0\"",
            ],
        ),
        (
            "drive.ki",
            &[
                "causality=\"parameter\" variability=\"tunable\"",
                "unit=\"N.m/rad\" start=\"0.4\" min=\"0\"",
            ],
        ),
        (
            "drive.torqueMax",
            &[
                "causality=\"parameter\" variability=\"tunable\"",
                "unit=\"N.m\" start=\"5\" min=\"0\"",
            ],
        ),
        (
            "drive.Ip",
            &[
                "causality=\"parameter\" variability=\"tunable\"",
                "unit=\"kg.m2\" start=\"0.001\" min=\"0\"",
            ],
        ),
    ];
    for (name, parts) in expected {
        let element = scalar_variable(name);
        for part in parts {
            assert!(element.contains(part), "{name}: no {part} in {element}");
        }
    }
    let index = |vr: u32| {
        1 + interface::VARIABLES
            .iter()
            .position(|v| v.value_reference == vr)
            .unwrap()
    };
    let sensor = index(vr::SENSOR_OMEGA);
    for output in [vr::DRIVE_TORQUE, vr::DRIVE_SATURATED] {
        let unknown = format!(
            "<Unknown index=\"{}\" dependencies=\"{sensor}\"/>",
            index(output)
        );
        assert!(MODEL_DESCRIPTION_XML.contains(&unknown), "{unknown}");
    }
    // The speed-mode output is unchanged: a function of time only.
    let unknown = format!(
        "<Unknown index=\"{}\" dependencies=\"\"/>",
        index(vr::DRIVE_OMEGA)
    );
    assert!(MODEL_DESCRIPTION_XML.contains(&unknown));
}

#[test]
fn bad_drive_parameters_are_refused_by_name() {
    let mut c = AmbController::new();
    c.set_real(vr::DRIVE_TORQUE_MAX, -1.0).unwrap();
    let err = c.exit_initialization().unwrap_err();
    assert_eq!(err, "drive.torqueMax = -1 must be >= 0");
    let mut c = initialized();
    let err = c.set_real(vr::DRIVE_KP, -0.5).unwrap_err();
    assert_eq!(err, "drive.kp = -0.5 must be >= 0");
    assert_eq!(
        c.get_real(vr::DRIVE_KP),
        defaults::DRIVE_KP,
        "refused value not kept"
    );
}

/// `controller.command` round-trips each code of its type, and initialization refuses a code
/// that is none of them, naming the variable.
#[test]
fn the_output_kind_round_trips_and_an_unknown_code_is_refused() {
    for kind in [OutputKind::Force, OutputKind::Current] {
        let mut c = AmbController::new();
        c.set_integer(vr::OUTPUT, kind.code()).unwrap();
        assert_eq!(c.output_kind(), kind);
        c.exit_initialization().unwrap();
    }
    let mut c = AmbController::new();
    c.set_integer(vr::OUTPUT, 3).unwrap();
    let why = c.exit_initialization().unwrap_err();
    assert!(why.contains("controller.command = 3"), "{why}");
    for (vr, value, name) in [
        (vr::KI_ESTIMATE, 0.0, "amb.kiEstimate"),
        (vr::KS_ESTIMATE, -1.0, "amb.ksEstimate"),
        (vr::KI_ESTIMATE, f64::INFINITY, "amb.kiEstimate"),
    ] {
        let mut c = AmbController::new();
        c.set_real(vr, value).unwrap();
        let why = c.exit_initialization().unwrap_err();
        assert!(why.contains(name), "{why}");
    }
}

/// The current output (docs/actuator.md): in current mode amb.ix = (F − k̂_s x) / k̂_i for the
/// force command F that force mode outputs at the same state and inputs (to round-off), the
/// force outputs are 0; in force mode the current outputs are 0; from tFail on all are 0. With
/// the defaults the linearised actuator f = k_i i + k_s s then applies F itself: the static
/// stiffness is kp, and the current limit 2.5 A is reached at |x| = 2.5 k_i / (kp + k_s) =
/// 1.515e-4 m, about half the clearance 3e-4 m (MODEL.md section 10).
#[test]
fn the_current_output_is_the_force_command_turned_into_current() {
    let run = |kind: OutputKind| {
        let mut c = AmbController::new();
        c.set_integer(vr::OUTPUT, kind.code()).unwrap();
        c.set_real(vr::T_FAIL, 0.01).unwrap();
        c.setup_experiment(0.0, None);
        c.exit_initialization().unwrap();
        let mut samples = vec![];
        for k in 0..200 {
            let x = 1e-4 * (k as f64 * 0.1).sin();
            let y = -5e-5 * (k as f64 * 0.07).cos();
            c.set_real(vr::SENSOR_X, x).unwrap();
            c.set_real(vr::SENSOR_Y, y).unwrap();
            samples.push((
                [x, y],
                [c.get_real(vr::AMB_FX), c.get_real(vr::AMB_FY)],
                [c.get_real(vr::AMB_IX), c.get_real(vr::AMB_IY)],
                c.powered(),
            ));
            assert_eq!(
                c.do_step(k as f64 * 1e-4, 1e-4, &mut no_log),
                StepResult::Ok
            );
        }
        samples
    };
    let (forces, currents) = (run(OutputKind::Force), run(OutputKind::Current));
    let (ki, ks) = (defaults::KI_ESTIMATE, defaults::KS_ESTIMATE);
    let mut powered_points = 0;
    for (f, c) in forces.iter().zip(&currents) {
        assert_eq!(f.2, [0.0, 0.0], "force mode outputs no current");
        assert_eq!(c.1, [0.0, 0.0], "current mode outputs no force");
        for axis in 0..2 {
            let expected = if f.3 {
                (f.1[axis] - ks * f.0[axis]) / ki
            } else {
                0.0
            };
            assert!((c.2[axis] - expected).abs() <= 1e-12 * expected.abs().max(1e-3));
            // The linearised actuator with the true k_i = k̂_i, k_s = k̂_s applies F.
            if f.3 {
                let applied = ki * c.2[axis] + ks * f.0[axis];
                assert!((applied - f.1[axis]).abs() <= 1e-9 * f.1[axis].abs().max(1.0));
            }
        }
        powered_points += usize::from(f.3);
    }
    assert!(
        (50..200).contains(&powered_points),
        "tFail falls inside the run"
    );
    let at_limit = 2.5 * ki / (defaults::KP + ks);
    assert!((at_limit - 1.515e-4).abs() < 1e-7 && (at_limit / 3e-4 - 0.5).abs() < 0.02);
}

/// A finite sensor value so large that the current command (F − k̂_s x) / k̂_i overflows is
/// refused naming the input and its value, and the input keeps its value (the instance stays
/// usable); in force mode the same value is accepted (the force command saturates at Fmax).
#[test]
fn a_sensor_value_that_overflows_the_current_command_is_refused() {
    let mut c = AmbController::new();
    c.set_integer(vr::OUTPUT, OutputKind::Current.code())
        .unwrap();
    c.setup_experiment(0.0, None);
    c.exit_initialization().unwrap();
    c.set_real(vr::SENSOR_Y, 1e-4).unwrap();
    let why = c.set_real(vr::SENSOR_Y, 1.7e308).unwrap_err();
    assert!(
        why.contains("sensor.y = 1.7e308") && why.contains("amb.iy"),
        "{why}"
    );
    assert_eq!(c.get_real(vr::SENSOR_Y), 1e-4);
    assert!(c.get_real(vr::AMB_IY).is_finite());
    let mut force = initialized();
    force.set_real(vr::SENSOR_Y, 1.7e308).unwrap();
    assert_eq!(force.get_real(vr::AMB_FY).abs(), defaults::FMAX);
}
