//! The current-driven AMBs of the RotorTwoBearings FMU through its C ABI (docs/two-planes.md
//! section 11; MODEL.md section 10, rows 32–34 with the per-AMB k_a = 3.6e-6 N m²/A²): the
//! slew switch located, the current limit and its force, the negative stiffness's cosh, and
//! an FMU state round trip mid-slew.
//!
//! Run with `cargo test --release -p rotor_two_bearings_fmu --test fmi2_actuator`.

mod subject;

use fmi_harness::fmi2::{Fmu, OK};
use fmi_harness::fmi3::Fmu3;
use rotor_aux_bearing::model::actuator::{AmbModel, ForceLaw};
use rotor_two_bearings::interface::vr;
use rotor_two_bearings::parameters::ACTUATOR;
use subject::ROTOR;

/// S and ω_a of the defaults (MODEL.md section 10's table).
const S: f64 = ACTUATOR.slew_rate;
const OMEGA_A: f64 = ACTUATOR.bandwidth;

/// Currents mode, no unbalance, no spin, no gravity, tight tolerance; `heavy`: a rotor so
/// massive (m = I_t = 1e15) that the actuator's force leaves its axis at the centre (the
/// force of row 34 moves it by f t² / 2m < 1e-17 m in 5 ms, changing f by k_s s < 1e-11 N).
fn currents(heavy: bool) -> Vec<(u32, f64)> {
    let mut reals = vec![
        (vr::ROTOR_E, 0.0),
        (vr::DRIVE_OMEGA, 0.0),
        (vr::SOLVER_RTOL, 1e-12),
    ];
    if heavy {
        reals.extend([(vr::ROTOR_M, 1e15), (vr::ROTOR_IT, 1e15)]);
    }
    reals
}

/// An FMI 2.0 Co-Simulation instance with `reals` set and the actuators on, initialized.
fn instance(reals: &[(u32, f64)], law: ForceLaw) -> Fmu {
    let fmu = ROTOR.instantiate("actuator", false);
    assert_eq!(
        fmu.set_integer(
            &[vr::AMB_ACTUATOR, vr::AMB_FORCE_LAW],
            &[AmbModel::Currents.code(), law.code()]
        ),
        OK
    );
    for &(r, v) in reals {
        assert_eq!(fmu.set_real(&[r], &[v]), OK, "vr {r}");
    }
    fmu.initialize();
    fmu
}

/// Row 33, slew: i_ref steps 0 → 2 A. The current rises at S until ω_a (2 − i) = S, at
/// t* = (2 − S/ω_a)/S, then approaches 2 A as 2 − (S/ω_a) e^{−ω_a (t − t*)}. The switch is
/// located: ambA.saturated holds at t* − 1e-12 s and not at t* + 1e-12 s (FMI 2.0), and FMI 3.0
/// early return stops at it within 1e-12 s.
#[test]
fn row_33_slew_switch_is_located() {
    let t_star = (2.0 - S / OMEGA_A) / S;
    let mut reals = currents(true);
    reals.push((vr::AMB_A_IX, 2.0));
    let fmu = instance(&reals, ForceLaw::Nonlinear);
    assert!(fmu.boolean(vr::AMB_A_SATURATED), "slewing from the start");
    let before = t_star - 1e-12;
    assert_eq!(fmu.do_step(0.0, before), OK);
    let i = fmu.real(vr::AMB_A_CURRENT_X);
    assert!(
        (i / (S * before) - 1.0).abs() < 1e-12,
        "i = {i}, S t = {}",
        S * before
    );
    assert!(
        fmu.boolean(vr::AMB_A_SATURATED),
        "still slewing at t* - 1e-12 s"
    );
    assert_eq!(fmu.do_step(before, 2e-12), OK);
    assert!(!fmu.boolean(vr::AMB_A_SATURATED), "free at t* + 1e-12 s");
    let later = 1e-4;
    assert_eq!(fmu.do_step(t_star + 1e-12, later - 1e-12), OK);
    let expected = 2.0 - S / OMEGA_A * (-OMEGA_A * later).exp();
    let i = fmu.real(vr::AMB_A_CURRENT_X);
    assert!(
        (i / expected - 1.0).abs() < 1e-9,
        "i = {i}, expected {expected}"
    );
    // The other axes' currents stay at their command 0.
    assert_eq!(fmu.real(vr::AMB_A_CURRENT_Y), 0.0);
    assert_eq!(fmu.real(vr::AMB_B_CURRENT_X), 0.0);
    assert!(!fmu.boolean(vr::AMB_B_SATURATED));
    fmu.free();

    // FMI 3.0 early return: the step stops at the located switch.
    let f = Fmu3::co_simulation(ROTOR.api3(), rotor_two_bearings::GUID, false, true, true);
    assert!(!f.c.is_null());
    assert_eq!(
        f.set_int64(&[vr::AMB_ACTUATOR], &[i64::from(AmbModel::Currents.code())]),
        OK
    );
    for (r, v) in reals {
        assert_eq!(f.set_float64(&[r], &[v]), OK);
    }
    assert_eq!(f.enter_initialization_mode(None, 0.0, None), OK);
    assert_eq!(f.exit_initialization_mode(), OK, "{:#?}", f.log.take());
    assert_eq!(f.update_discrete_states().status, OK);
    assert_eq!(f.enter_step_mode(), OK);
    let events = f.early_return_events(0.0, 1e-4);
    assert_eq!(events.len(), 1, "{events:?}");
    let error = (events[0] - t_star).abs();
    eprintln!(
        "row 33: t* = {t_star:.15e} s, located at {:.15e} s, |dt| = {error:e} s",
        events[0]
    );
    assert!(error < 1e-12, "|t - t*| = {error:e} s");
}

/// Row 34, current limit: i_ref = 10 A with the axis at the centre: the command is clamped to
/// i_lim = min(i0, iMax − i0) = 2.5 A, i → i_lim, and the force is
/// k_a [(i0 + i_lim)² − (i0 − i_lim)²] / g0² = 250 N per AMB (1e-9 rel), read as m der(rotor.vx).
#[test]
fn row_34_current_limit_and_its_force() {
    let mut reals = currents(true);
    reals.push((vr::AMB_A_IX, 10.0));
    let fmu = instance(&reals, ForceLaw::Nonlinear);
    for k in 0..50 {
        assert_eq!(fmu.do_step(k as f64 * 1e-4, 1e-4), OK);
    }
    let a = ACTUATOR;
    let limit = a.current_limit();
    assert_eq!(limit, 2.5);
    let i = fmu.real(vr::AMB_A_CURRENT_X);
    assert!((i / limit - 1.0).abs() < 1e-9, "i = {i}");
    assert!(fmu.boolean(vr::AMB_A_SATURATED), "at the current limit");
    let (i0, g0) = (a.bias_current, a.air_gap);
    let expected = a.force_constant * ((i0 + limit).powi(2) - (i0 - limit).powi(2)) / (g0 * g0);
    assert!((expected / 250.0 - 1.0).abs() < 1e-12, "{expected}");
    let force = 1e15 * fmu.real(vr::DER_ROTOR_VX);
    assert!((force / expected - 1.0).abs() < 1e-9, "f = {force} N");
    fmu.free();
}

/// Row 32's two-plane analogue: i_ref = 0, the linearised law, both AMBs on, no unbalance,
/// gravity 0, a parallel offset x0: the cylindrical mode sees 2 k_s (k_s = 4 k_a i0²/g0³ per
/// AMB) and grows as x0 cosh(λ t), λ = √(2 k_s / m) (1e-4 rel in x, and in λ from acosh).
#[test]
fn row_32_negative_stiffness_grows_as_cosh() {
    let x0 = 1e-8;
    let mut reals = currents(false);
    reals.push((vr::ROTOR_X, x0));
    let fmu = instance(&reals, ForceLaw::Linearised);
    let lambda = (2.0 * ACTUATOR.negative_stiffness() / 3.36).sqrt();
    let mut worst: f64 = 0.0;
    for k in 0..100 {
        assert_eq!(fmu.do_step(k as f64 * 1e-4, 1e-4), OK);
        let t = (k + 1) as f64 * 1e-4;
        let x = fmu.real(vr::ROTOR_X);
        worst = worst.max((x / (x0 * (lambda * t).cosh()) - 1.0).abs());
        assert_eq!(fmu.real(vr::ROTOR_BETA_Y), 0.0, "no tilt");
    }
    let measured = (fmu.real(vr::ROTOR_X) / x0).acosh() / 1e-2;
    eprintln!(
        "row 32 (two planes): lambda = {lambda} 1/s, measured {measured}, worst x {worst:e} rel"
    );
    assert!((measured / lambda - 1.0).abs() < 1e-4);
    assert!(worst < 1e-4, "{worst:e}");
    assert_eq!(fmu.real(vr::AMB_A_CURRENT_X), 0.0, "i stays at i_ref = 0");
    fmu.free();
}

/// A serialized state mid-slew restores the run: fmi2GetFMUstate copies continue bit for bit,
/// the serialized one restores its point exactly (modes, ramps) and continues to the
/// integrator's tolerance (a fresh start, docs/two-planes.md section 8).
#[test]
fn fmu_state_round_trip_mid_slew() {
    let mut reals = currents(false);
    reals.push((vr::AMB_A_IX, 2.0));
    let fmu = instance(&reals, ForceLaw::Nonlinear);
    assert_eq!(fmu.set_real_input_derivatives(vr::AMB_B_IY, 1, -1e4), OK);
    assert_eq!(fmu.do_step(0.0, 1e-5), OK);
    assert!(fmu.boolean(vr::AMB_A_SATURATED), "mid-slew");
    let outputs = [
        vr::AMB_A_CURRENT_X,
        vr::AMB_B_CURRENT_Y,
        vr::ROTOR_X,
        vr::ROTOR_Y,
    ];
    let read = |f: &Fmu| outputs.map(|v| f.real(v));
    let run = |f: &Fmu| -> Vec<([f64; 4], bool, bool)> {
        (0..40)
            .map(|k| {
                assert_eq!(f.do_step(1e-5 + k as f64 * 1e-5, 1e-5), OK);
                (
                    read(f),
                    f.boolean(vr::AMB_A_SATURATED),
                    f.boolean(vr::AMB_B_SATURATED),
                )
            })
            .collect()
    };
    let mut state = fmu.new_state();
    let bytes = fmu.serialize(state);
    let mut restored = fmu.deserialize(&bytes);
    let at_state = read(&fmu);
    let original = run(&fmu);
    assert!(
        original.iter().any(|r| r.2),
        "AMB B's ramp reaches its slew limit"
    );
    assert_eq!(fmu.set_state(state), OK);
    assert_eq!(read(&fmu), at_state);
    assert!(fmu.boolean(vr::AMB_A_SATURATED));
    assert_eq!(run(&fmu), original, "a copy continues bit for bit");
    assert_eq!(fmu.set_state(restored), OK);
    assert_eq!(read(&fmu), at_state, "the serialized state at its point");
    let again = run(&fmu);
    for (a, b) in again.iter().zip(&original) {
        assert_eq!((a.1, a.2), (b.1, b.2), "the same modes");
        for (x, y) in a.0.iter().zip(&b.0[..2]) {
            assert!((x - y).abs() < 1e-9, "currents {x} vs {y}");
        }
    }
    assert_eq!(fmu.free_state(&mut state), OK);
    assert_eq!(fmu.free_state(&mut restored), OK);
}
