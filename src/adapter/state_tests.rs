//! The RotorAuxBearing FMU's state and input interpolation, driven through the generic glue
//! functions (`fmi2::ffi::*::<RotorFmu>`) the way an importer calls the C symbols.

use std::ptr;

use super::test_fmu::{instantiate, Log};
use super::RotorFmu;
use crate::interface::{self, vr};
use crate::model::{Inputs, Parameters, Ramp};
use crate::simulation::Simulation;
use crate::solver::SolverSettings;
use fmi2::ffi;
use fmi2::sys::*;
use fmi_core::serial;
use fmi_core::CoSimModel;
use model_description::BaseType;

type M = RotorFmu;
const OK: fmi2Status = fmi2Status_fmi2OK;
const ERROR: fmi2Status = fmi2Status_fmi2Error;

struct Fmu {
    c: fmi2Component,
    log: Box<Log>,
}

impl Fmu {
    /// An instance; `setup` makes it start at 0 without a stop time and initializes it.
    fn new(initialize: bool) -> Fmu {
        let log = Box::<Log>::default();
        let c = instantiate(ffi::instantiate::<M>, fmi2Type_fmi2CoSimulation, &log);
        let fmu = Fmu { c, log };
        if initialize {
            fmu.initialize();
        }
        fmu
    }

    /// Start at 0 without a stop time and initialize.
    fn initialize(&self) {
        let c = self.c;
        self.ok(unsafe { ffi::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0) });
        self.ok(unsafe { ffi::enter_initialization_mode::<M>(c) });
        self.ok(unsafe { ffi::exit_initialization_mode::<M>(c) });
    }

    /// The messages so far as (status, message), taken out of the log.
    fn take(&self) -> Vec<(fmi2Status, String)> {
        std::mem::take(&mut *self.log.0.lock().unwrap())
            .into_iter()
            .map(|(status, _, message)| (status, message))
            .collect()
    }

    fn ok(&self, status: fmi2Status) {
        let log = self.take();
        assert_eq!(status, OK, "{log:#?}");
        assert!(log.iter().all(|(s, _)| *s == OK), "{log:#?}");
    }

    /// Exactly one error message, containing every needle.
    fn error(&self, status: fmi2Status, needles: &[&str]) {
        let log = self.take();
        assert_eq!(status, ERROR, "{log:#?}");
        assert_eq!(log.len(), 1, "{log:#?}");
        for needle in needles {
            assert!(
                log[0].1.contains(needle),
                "{needle:?} not in {:?}",
                log[0].1
            );
        }
    }

    fn step(&self, t: f64, h: f64) {
        self.ok(unsafe { ffi::do_step::<M>(self.c, t, h, 0) });
    }
    fn set_real(&self, vr: u32, value: f64) {
        self.ok(unsafe { ffi::set_real::<M>(self.c, &vr, 1, &value) });
    }
    fn set_derivative(&self, vr: u32, order: i32, value: f64) -> fmi2Status {
        unsafe { ffi::set_real_input_derivatives::<M>(self.c, &vr, 1, &order, &value) }
    }
    fn real(&self, vr: u32) -> f64 {
        let mut v = f64::NAN;
        self.ok(unsafe { ffi::get_real::<M>(self.c, &vr, 1, &mut v) });
        v
    }
    fn boolean(&self, vr: u32) -> bool {
        let mut v = 0;
        self.ok(unsafe { ffi::get_boolean::<M>(self.c, &vr, 1, &mut v) });
        v != 0
    }
    fn output_derivative(&self, vr: u32, order: i32) -> (fmi2Status, f64) {
        let mut v = f64::NAN;
        let status =
            unsafe { ffi::get_real_output_derivatives::<M>(self.c, &vr, 1, &order, &mut v) };
        (status, v)
    }

    /// Every variable of the table, as bits (Reals) or values: for bit-identity checks.
    fn everything(&self) -> Vec<(&'static str, u64)> {
        interface::VARIABLES
            .iter()
            .map(|v| {
                let r = v.value_reference;
                let value = unsafe {
                    match v.base_type {
                        BaseType::Real => {
                            let mut x = 0.0;
                            assert_eq!(ffi::get_real::<M>(self.c, &r, 1, &mut x), OK);
                            x.to_bits()
                        }
                        BaseType::Integer | BaseType::Enumeration(_) => {
                            let mut x = 0;
                            assert_eq!(ffi::get_integer::<M>(self.c, &r, 1, &mut x), OK);
                            x as u64
                        }
                        BaseType::Boolean => {
                            let mut x = 0;
                            assert_eq!(ffi::get_boolean::<M>(self.c, &r, 1, &mut x), OK);
                            x as u64
                        }
                    }
                };
                (v.name, value)
            })
            .collect()
    }

    fn get_state(&self, slot: &mut fmi2FMUstate) {
        self.ok(unsafe { ffi::get_fmu_state::<M>(self.c, slot) });
    }
    fn set_state(&self, s: fmi2FMUstate) {
        self.ok(unsafe { ffi::set_fmu_state::<M>(self.c, s) });
    }
    fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut size = 0;
        self.ok(unsafe { ffi::serialized_fmu_state_size::<M>(self.c, s, &mut size) });
        let mut bytes = vec![0u8; size];
        self.ok(unsafe {
            ffi::serialize_fmu_state::<M>(self.c, s, bytes.as_mut_ptr().cast(), size)
        });
        bytes
    }
    fn deserialize(&self, bytes: &[u8], slot: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { ffi::deserialize_fmu_state::<M>(self.c, bytes.as_ptr().cast(), bytes.len(), slot) }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { ffi::free_instance::<M>(self.c) };
    }
}

/// Steps of `h` from `t` to `t_end` (a whole number of steps).
fn run(fmu: &Fmu, t: f64, t_end: f64, h: f64) -> f64 {
    let n = ((t_end - t) / h).round() as usize;
    for i in 0..n {
        fmu.step(t + i as f64 * h, h);
    }
    t + n as f64 * h
}

/// After touchdown (the default run touches down before 0.1 s) with contact events inside
/// the steps.
const T0: f64 = 0.12;

#[test]
fn a_master_rejecting_a_step_restores_and_re_steps_bit_identically() {
    let h = 0.004;
    let fmu = Fmu::new(true);
    run(&fmu, 0.0, T0, 0.002);
    assert!(fmu.real(vr::CONTACT_NMAX) > 0.0, "touched down before t0");
    let mut saved: fmi2FMUstate = ptr::null_mut();
    fmu.get_state(&mut saved);
    let count_before = fmu.everything();
    fmu.step(T0, h);
    assert_ne!(fmu.everything(), count_before);
    fmu.set_state(saved);
    assert_eq!(fmu.everything(), count_before, "restored exactly");
    fmu.step(T0, h / 2.0);
    fmu.step(T0 + h / 2.0, h / 2.0);

    let fresh = Fmu::new(true);
    run(&fresh, 0.0, T0, 0.002);
    fresh.step(T0, h / 2.0);
    fresh.step(T0 + h / 2.0, h / 2.0);
    assert_eq!(fmu.everything(), fresh.everything());
    // and they keep agreeing
    run(&fmu, T0 + h, T0 + 10.0 * h, h);
    run(&fresh, T0 + h, T0 + 10.0 * h, h);
    assert_eq!(fmu.everything(), fresh.everything());
    fmu.ok(unsafe { ffi::free_fmu_state::<M>(fmu.c, &mut saved) });
}

#[test]
fn a_serialized_state_restores_in_a_new_instance_and_steps_bit_identically() {
    let fmu = Fmu::new(true);
    fmu.set_real(vr::AMB_FX, 3.0);
    fmu.ok(fmu.set_derivative(vr::DRIVE_OMEGA, 1, 150.0));
    run(&fmu, 0.0, T0, 0.003);
    let other = restore_in_a_new_instance_and_step(&fmu);
    assert!(other.real(vr::CONTACT_NMAX) > 0.0);
}

/// Serializes `fmu`'s state and restores it in a new instance that was never initialized;
/// both show the same values, and again after stepping both from `T0` to `T0 + 0.05`, and
/// serializing the restored state gives the same bytes. Returns the new instance.
fn restore_in_a_new_instance_and_step(fmu: &Fmu) -> Fmu {
    restore_in_a_new_instance_and_step_over(fmu, T0, T0 + 0.05, 0.005)
}

/// [`restore_in_a_new_instance_and_step`], stepping both in steps of `h` from `t` to `t_end`.
fn restore_in_a_new_instance_and_step_over(fmu: &Fmu, t: f64, t_end: f64, h: f64) -> Fmu {
    let mut s: fmi2FMUstate = ptr::null_mut();
    fmu.get_state(&mut s);
    let bytes = fmu.serialize(s);
    let other = Fmu::new(false);
    let mut restored: fmi2FMUstate = ptr::null_mut();
    other.ok(other.deserialize(&bytes, &mut restored));
    other.set_state(restored);
    assert_eq!(other.everything(), fmu.everything());
    run(fmu, t, t_end, h);
    run(&other, t, t_end, h);
    assert_eq!(other.everything(), fmu.everything());
    assert_eq!(other.serialize(restored), bytes);
    other
}

#[test]
fn foreign_truncated_corrupted_and_other_guid_bytes_are_refused() {
    let fmu = Fmu::new(true);
    fmu.step(0.0, 0.01);
    let mut s: fmi2FMUstate = ptr::null_mut();
    fmu.get_state(&mut s);
    let good = fmu.serialize(s);
    let header = 8 + 4 + 4 + 4 + crate::GUID.len() + 8 + 8;
    let payload = &good[header..];
    let mut corrupted = good.clone();
    corrupted[header + 100] ^= 0x01;
    let other_version = format!("model state version {}", M::STATE_VERSION + 1);
    let cases: [(Vec<u8>, &[&str]); 5] = [
        (vec![0x42; 300], &["not a serialized FMU state", "magic"]),
        (
            good[..good.len() / 2].to_vec(),
            &["does not match the header"],
        ),
        (corrupted, &["checksum mismatch"]),
        (
            serial::seal("{00000000-other-fmu}", M::STATE_VERSION, payload),
            &["{00000000-other-fmu}", crate::GUID],
        ),
        (
            serial::seal(crate::GUID, M::STATE_VERSION + 1, payload),
            &[other_version.as_str()],
        ),
    ];
    for (bytes, needles) in cases {
        let fmu = Fmu::new(true);
        let mut out: fmi2FMUstate = ptr::null_mut();
        let mut all = vec!["fmi2DeSerializeFMUstate", "refused"];
        all.extend_from_slice(needles);
        fmu.error(fmu.deserialize(&bytes, &mut out), &all);
        assert!(out.is_null());
    }
}

#[test]
fn the_model_bytes_are_validated_field_by_field() {
    let mut fmu = RotorFmu::new();
    fmu.exit_initialization().unwrap();
    let mut bytes = Vec::new();
    fmu.serialize(&mut bytes);
    let back = RotorFmu::deserialize(&bytes).unwrap();
    let mut again = Vec::new();
    back.serialize(&mut again);
    assert_eq!(again, bytes);
    // contact.law's code (little-endian u32) among the parameters, which lead the bytes
    let at = super::snapshot::parameter_offset(vr::CONTACT_LAW);
    let mut bad = bytes.clone();
    assert_eq!(bad[at..at + 4], [2, 0, 0, 0]);
    bad[at] = 9;
    let err = RotorFmu::deserialize(&bad).unwrap_err();
    assert!(err.contains("contact.law = 9"), "{err}");
    let err = RotorFmu::deserialize(&bytes[..bytes.len() - 3]).unwrap_err();
    assert!(err.contains("truncated"), "{err}");
    let err = RotorFmu::deserialize(&[bytes.as_slice(), &[0]].concat()).unwrap_err();
    assert!(err.contains("unexpected bytes"), "{err}");
}

const OMEGA0: f64 = 600.0;
const DOMEGA: f64 = 2500.0;

fn closed_form_phase(t: f64) -> f64 {
    OMEGA0 * t + 0.5 * DOMEGA * t * t
}

#[test]
fn a_run_up_with_input_derivatives_over_large_steps_has_the_exact_phase() {
    // fmpy's way: at every communication point set the value, then its derivative.
    let fmu = Fmu::new(true);
    let h = 0.02;
    for i in 0..10 {
        let t = i as f64 * h;
        fmu.set_real(vr::DRIVE_OMEGA, OMEGA0 + DOMEGA * t);
        fmu.ok(fmu.set_derivative(vr::DRIVE_OMEGA, 1, DOMEGA));
        fmu.step(t, h);
        let t1 = t + h;
        let theta = fmu.real(vr::ROTOR_THETA);
        assert!(
            (theta - closed_form_phase(t1)).abs() < 1e-9,
            "t = {t1}: theta = {theta}, closed form {}",
            closed_form_phase(t1)
        );
    }
    assert!(fmu.real(vr::CONTACT_NMAX) > 0.0, "the run-up touches down");

    // Set once: the input stays the ramp over every following step, and the FMU computes
    // exactly what the simulation computes with the ramp as its input.
    let once = Fmu::new(true);
    once.set_real(vr::DRIVE_OMEGA, OMEGA0);
    once.ok(once.set_derivative(vr::DRIVE_OMEGA, 1, DOMEGA));
    assert_eq!(once.real(vr::DRIVE_OMEGA), OMEGA0);
    let settings = SolverSettings {
        rtol: interface::defaults::SOLVER_RTOL,
        max_step: interface::defaults::SOLVER_MAX_STEP,
        ..SolverSettings::default()
    };
    let inputs = Inputs {
        drive_speed: Ramp {
            value: OMEGA0,
            slope: DOMEGA,
            t_ref: 0.0,
        },
        ..Inputs::default()
    };
    let mut sim = Simulation::new(
        Parameters::default(),
        inputs,
        settings,
        0.0,
        [0.0; crate::model::system::state::COUNT],
    )
    .unwrap();
    for i in 0..10 {
        let t = i as f64 * h;
        once.step(t, h);
        sim.advance_to(t + h).unwrap();
        assert_eq!(once.real(vr::DRIVE_OMEGA), OMEGA0 + DOMEGA * (t + h));
        for (k, &y) in sim.state().iter().enumerate() {
            // rotor.Omega reads the spin: in speed mode drive.Omega, not the idle state
            let y = if k == crate::model::system::state::OMEGA {
                sim.system().spin(sim.time(), sim.state())
            } else {
                y
            };
            assert_eq!(once.real(vr::ROTOR_X + k as u32).to_bits(), y.to_bits());
        }
        let theta = once.real(vr::ROTOR_THETA);
        assert!((theta - closed_form_phase(t + h)).abs() < 1e-9);
    }
    // and the communication step size does not change the result beyond the tolerance
    let fine = Fmu::new(true);
    fine.set_real(vr::DRIVE_OMEGA, OMEGA0);
    fine.ok(fine.set_derivative(vr::DRIVE_OMEGA, 1, DOMEGA));
    run(&fine, 0.0, 0.2, 0.001);
    let clearance = interface::defaults::CLEARANCE;
    for k in [vr::ROTOR_X, vr::ROTOR_Y] {
        let (a, b) = (fine.real(k), fmu.real(k));
        assert!((a - b).abs() < 1e-6 * clearance, "vr {k}: {a} vs {b}");
    }
}

#[test]
fn tiny_held_steps_reproduce_the_interpolated_run_up() {
    // Zero-order hold at the middle of each step integrates θ' = Ω exactly; what a held input
    // cannot carry is the Ω' term of the unbalance force (m e Ω', 1/(Ω²/Ω') of m e Ω²), so the
    // orbits agree to that order.
    let h: f64 = 2e-5;
    let t_end: f64 = 0.06;
    let held = Fmu::new(true);
    let n = (t_end / h).round() as usize;
    for i in 0..n {
        let t = i as f64 * h;
        held.set_real(vr::DRIVE_OMEGA, OMEGA0 + DOMEGA * (t + 0.5 * h));
        held.step(t, h);
    }
    let ramp = Fmu::new(true);
    ramp.set_real(vr::DRIVE_OMEGA, OMEGA0);
    ramp.ok(ramp.set_derivative(vr::DRIVE_OMEGA, 1, DOMEGA));
    run(&ramp, 0.0, t_end, 0.02);
    let (a, b) = (held.real(vr::ROTOR_THETA), ramp.real(vr::ROTOR_THETA));
    assert!((a - closed_form_phase(t_end)).abs() < 1e-9, "{a}");
    assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    let amplitude = ramp.real(vr::ROTOR_X).hypot(ramp.real(vr::ROTOR_Y));
    let relative_omega_term = DOMEGA / (OMEGA0 * OMEGA0);
    for k in [vr::ROTOR_X, vr::ROTOR_Y] {
        let (a, b) = (held.real(k), ramp.real(k));
        assert!(
            (a - b).abs() < 3.0 * relative_omega_term * amplitude,
            "vr {k}: held {a} vs ramp {b}"
        );
    }
}

#[test]
fn set_real_resets_the_input_derivative() {
    let fmu = Fmu::new(true);
    fmu.ok(fmu.set_derivative(vr::DRIVE_OMEGA, 1, DOMEGA));
    fmu.ok(fmu.set_derivative(vr::AMB_FX, 1, 100.0));
    fmu.step(0.0, 0.01);
    let omega = fmu.real(vr::DRIVE_OMEGA);
    assert_eq!(omega, interface::defaults::DRIVE_OMEGA + DOMEGA * 0.01);
    assert_eq!(fmu.real(vr::AMB_FX), 1.0);
    fmu.set_real(vr::DRIVE_OMEGA, omega);
    let theta = fmu.real(vr::ROTOR_THETA);
    fmu.step(0.01, 0.01);
    assert_eq!(fmu.real(vr::DRIVE_OMEGA), omega, "constant again");
    assert!((fmu.real(vr::ROTOR_THETA) - (theta + omega * 0.01)).abs() < 1e-9);
    assert_eq!(fmu.real(vr::AMB_FX), 2.0, "the other ramp goes on");
}

#[test]
fn input_derivatives_are_refused_by_name() {
    let cases: [(u32, i32, f64, &[&str]); 5] = [
        (
            vr::DRIVE_OMEGA,
            2,
            1.0,
            &["order 2", "drive.Omega", "only first"],
        ),
        (vr::DRIVE_OMEGA, 0, 1.0, &["order 0", "drive.Omega", ">= 1"]),
        (vr::AMB_K, 1, 1.0, &["amb.k", "only Real inputs"]),
        (vr::AMB_FX, 1, f64::INFINITY, &["amb.Fx", "inf", "finite"]),
        (
            vr::AMB_ACTIVE,
            1,
            1.0,
            &["vr 3 is the Boolean variable 'amb.active'"],
        ),
    ];
    for (r, order, value, needles) in cases {
        let fmu = Fmu::new(true);
        let mut all = vec!["fmi2SetRealInputDerivatives"];
        all.extend_from_slice(needles);
        fmu.error(fmu.set_derivative(r, order, value), &all);
    }
}

#[test]
fn output_derivatives_of_the_rotor() {
    // A tight tolerance, so that the finite differences of the outputs (which are read from
    // the step's continuous extension) see the trajectory's rates and not the interpolant's
    // error in them (about rtol / h: 4.6e-5 relative for DOP853's millisecond steps at the
    // default rtol 1e-8).
    let fmu = Fmu::new(false);
    fmu.set_real(vr::SOLVER_RTOL, 1e-11);
    fmu.initialize();
    fmu.ok(fmu.set_derivative(vr::DRIVE_OMEGA, 1, DOMEGA));
    run(&fmu, 0.0, 0.02, 0.01);
    let d = |r: u32| {
        let (status, v) = fmu.output_derivative(r, 1);
        fmu.ok(status);
        v
    };
    assert_eq!(d(vr::ROTOR_X), fmu.real(vr::ROTOR_VX));
    assert_eq!(d(vr::ROTOR_Y), fmu.real(vr::ROTOR_VY));
    assert_eq!(d(vr::ROTOR_THETA), fmu.real(vr::DRIVE_OMEGA));
    assert_eq!(d(vr::BEARING_X), 0.0, "fixed mount");
    let wn = Parameters::default().natural_frequency();
    assert_eq!(d(vr::ND_TAU), wn);
    assert_eq!(d(vr::ND_ETA), DOMEGA / wn);
    assert_eq!(
        d(vr::ND_X),
        fmu.real(vr::ROTOR_VX) / interface::defaults::CLEARANCE
    );
    // accelerations and rates against a Richardson-extrapolated forward difference, using
    // the FMU state to step twice from the same point
    let vrs = [
        vr::ROTOR_VX,
        vr::ROTOR_VY,
        vr::AMB_FORCE_X,
        vr::ENERGY_FRICTION,
        vr::ND_Y,
    ];
    let before: Vec<f64> = vrs.iter().map(|&r| fmu.real(r)).collect();
    let rates: Vec<f64> = vrs.iter().map(|&r| d(r)).collect();
    let mut here: fmi2FMUstate = ptr::null_mut();
    fmu.get_state(&mut here);
    let difference = |dt: f64| -> Vec<f64> {
        fmu.set_state(here);
        fmu.step(0.02, dt);
        vrs.iter()
            .zip(&before)
            .map(|(&r, b)| (fmu.real(r) - b) / dt)
            .collect()
    };
    let dt = 1e-7;
    let (coarse, fine) = (difference(dt), difference(dt / 2.0));
    for (i, &r) in vrs.iter().enumerate() {
        let fd = 2.0 * fine[i] - coarse[i];
        assert!(
            (fd - rates[i]).abs() <= 1e-5 * rates[i].abs().max(1.0),
            "vr {r}: derivative {} vs finite difference {fd}",
            rates[i]
        );
    }
    // every Real output answers (maxOutputDerivativeOrder=1 promises them all), in contact
    // and apart, and the instance goes on stepping: the values against finite differences
    // are src/adapter/output_rate_tests.rs
    let fmu = Fmu::new(false);
    fmu.set_real(vr::ROTOR_X, 1.02 * interface::defaults::CLEARANCE); // touching at the start
    fmu.initialize();
    let mut touched = (false, false);
    for t in 0..40 {
        fmu.step(t as f64 * 0.0005, 0.0005);
        let penetration = fmu.real(vr::CONTACT_PENETRATION);
        touched = (
            touched.0 || penetration > 0.0,
            touched.1 || penetration == 0.0,
        );
        for v in interface::VARIABLES.iter().filter(|v| {
            v.causality == model_description::Causality::Output
                && v.base_type == model_description::BaseType::Real
        }) {
            let (status, value) = fmu.output_derivative(v.value_reference, 1);
            fmu.ok(status);
            assert!(value.is_finite(), "{}: {value}", v.name);
        }
    }
    assert_eq!(touched, (true, true), "points in contact and apart");
    let fmu = Fmu::new(true);
    let (status, _) = fmu.output_derivative(vr::ROTOR_X, 2);
    fmu.error(
        status,
        &["order 2", "rotor.x", "maxOutputDerivativeOrder=\"1\""],
    );
    let fmu = Fmu::new(true);
    let (status, _) = fmu.output_derivative(vr::DRIVE_OMEGA, 1);
    fmu.error(status, &["drive.Omega", "only outputs"]);
}

#[test]
fn the_capability_flags_tell_the_truth() {
    let info = interface::model_info();
    let cs = info.co_simulation.unwrap();
    assert!(cs.can_get_and_set_fmu_state);
    assert!(cs.can_serialize_fmu_state);
    assert!(cs.can_interpolate_inputs);
    assert_eq!(
        cs.max_output_derivative_order as i32,
        RotorFmu::MAX_OUTPUT_DERIVATIVE_ORDER
    );
    for flag in [
        "canGetAndSetFMUstate=\"true\"",
        "canSerializeFMUstate=\"true\"",
        "canInterpolateInputs=\"true\"",
        "maxOutputDerivativeOrder=\"1\"",
    ] {
        let xml = crate::interface::INTERFACE.fmi2_xml("2000-01-01T00:00:00Z");
        assert!(xml.contains(flag), "{flag}");
    }
}

/// Torque mode through the FMU: a state taken mid-run (after touchdown, with a drive-torque
/// ramp from fmi2SetRealInputDerivatives) restores in a new instance, and both step on bit for
/// bit; rotor.Omega is the state and der(rotor.Omega) its rate; drive.mode is checked when
/// read back from bytes.
#[test]
fn a_torque_mode_state_restores_and_steps_bit_identically() {
    let start = || {
        let fmu = Fmu::new(false);
        let torque = interface::drive_mode::TORQUE;
        fmu.ok(unsafe { ffi::set_integer::<M>(fmu.c, &vr::DRIVE_MODE, 1, &torque) });
        fmu.ok(unsafe { ffi::setup_experiment::<M>(fmu.c, 0, 0.0, 0.0, 0, 0.0) });
        fmu.ok(unsafe { ffi::enter_initialization_mode::<M>(fmu.c) });
        fmu.ok(unsafe { ffi::exit_initialization_mode::<M>(fmu.c) });
        fmu
    };
    let fmu = start();
    assert_eq!(fmu.real(vr::ROTOR_OMEGA), interface::defaults::ROTOR_OMEGA);
    fmu.set_real(vr::DRIVE_TORQUE, 0.2);
    fmu.ok(fmu.set_derivative(vr::DRIVE_TORQUE, 1, -1.0));
    run(&fmu, 0.0, T0, 0.003);
    assert!(fmu.real(vr::CONTACT_NMAX) > 0.0, "touched down");
    let (status, rate) = fmu.output_derivative(vr::ROTOR_OMEGA, 1);
    fmu.ok(status);
    assert_eq!(rate, fmu.real(vr::DER_ROTOR_OMEGA));
    assert!(rate != 0.0);
    assert!(fmu.real(vr::ENERGY_DRIVE) != 0.0);
    restore_in_a_new_instance_and_step(&fmu);

    // drive.mode's code among the parameters (in table order, little-endian u32)
    let at = super::snapshot::parameter_offset(vr::DRIVE_MODE);
    let mut model = RotorFmu::new();
    model.set_integer(vr::DRIVE_MODE, 2).unwrap();
    let mut raw = Vec::new();
    model.serialize(&mut raw);
    assert_eq!(raw[at..at + 4], [2, 0, 0, 0]);
    raw[at] = 9;
    let err = RotorFmu::deserialize(&raw).unwrap_err();
    assert!(err.contains("drive.mode = 9"), "{err}");
}

/// drive.torque like every Real input: a non-finite value is refused by fmi2SetReal with one
/// message naming the variable and the value, and a finite one that overflows the model
/// (Ω' = T / I_p = inf) is refused after initialization and the previous value kept.
#[test]
fn a_bad_drive_torque_is_refused_by_name() {
    for (value, text) in [(f64::NAN, "NaN"), (f64::INFINITY, "inf")] {
        let fmu = Fmu::new(true);
        let status = unsafe { ffi::set_real::<M>(fmu.c, &vr::DRIVE_TORQUE, 1, &value) };
        fmu.error(
            status,
            &["fmi2SetReal", "'drive.torque' (vr 5)", text, "finite"],
        );
        assert_eq!(fmu.real(vr::DRIVE_TORQUE), 0.0, "unchanged");
    }
    let fmu = Fmu::new(false);
    let torque = interface::drive_mode::TORQUE;
    fmu.ok(unsafe { ffi::set_integer::<M>(fmu.c, &vr::DRIVE_MODE, 1, &torque) });
    fmu.initialize();
    fmu.set_real(vr::DRIVE_TORQUE, 0.5);
    let huge = 1e306;
    let status = unsafe { ffi::set_real::<M>(fmu.c, &vr::DRIVE_TORQUE, 1, &huge) };
    fmu.error(status, &["fmi2SetReal", "drive.torque", "overflow"]);
    assert_eq!(
        fmu.real(vr::DRIVE_TORQUE),
        0.5,
        "the previous value is kept"
    );
}

/// With either solver.method the FMU state holds that method's integrator (its interpolant
/// past the communication point included: 7th order for DOP853, 4th for DOPRI5): it restores
/// in a new instance and steps bit for bit; the method reads back and an unknown code is
/// refused by name.
#[test]
fn a_state_of_either_method_restores_and_steps_bit_identically() {
    for method in [
        interface::solver_method::DOPRI5,
        interface::solver_method::DOP853,
    ] {
        let fmu = Fmu::new(false);
        fmu.ok(unsafe { ffi::set_integer::<M>(fmu.c, &vr::SOLVER_METHOD, 1, &method) });
        fmu.initialize();

        run(&fmu, 0.0, T0, 0.003);
        assert!(fmu.real(vr::CONTACT_NMAX) > 0.0, "touched down");
        restore_in_a_new_instance_and_step(&fmu);
    }
    let mut model = RotorFmu::new();
    assert_eq!(model.get_integer(vr::SOLVER_METHOD), 2, "dop853 by default");
    model.set_integer(vr::SOLVER_METHOD, 1).unwrap();
    assert_eq!(model.get_integer(vr::SOLVER_METHOD), 1);
    let err = model.set_integer(vr::SOLVER_METHOD, 3).unwrap_err();
    assert!(err.contains("solver.method"), "{err}");
}

/// The current-driven actuator through the FMU (docs/actuator.md): a state taken while the x
/// current slews at S and the y command ramps through the coil limit (input derivative)
/// restores in a new instance, and both step on bit for bit; the clamp modes are part of it
/// (amb.saturated reads the same), and a parameter the actuator cannot have (g0 inside the
/// clearance, i0 at iMax) is refused at initialization by name.
#[test]
fn a_current_mode_state_restores_and_steps_bit_identically() {
    let fmu = Fmu::new(false);
    let currents = interface::amb_actuator::CURRENTS;
    fmu.ok(unsafe { ffi::set_integer::<M>(fmu.c, &vr::AMB_ACTUATOR, 1, &currents) });
    fmu.initialize();
    fmu.set_real(vr::AMB_IX, 2.0);
    fmu.set_real(vr::AMB_IY, 2.0);
    fmu.ok(fmu.set_derivative(vr::AMB_IY, 1, 5e3));
    // 2 A at S = 1.5e4 A/s takes 27 µs to the slew switch: a state at 10 µs is mid-slew.
    fmu.step(0.0, 1e-5);
    assert!(fmu.boolean(vr::AMB_SATURATED), "slewing");
    assert_eq!(
        fmu.real(vr::DER_AMB_CURRENT_X),
        1.5e4,
        "i' = S while slewing"
    );
    // through the y command's limit (2.5 A at t = 0.1 ms) and the x slew switch
    restore_in_a_new_instance_and_step_over(&fmu, 1e-5, 3e-4, 1e-5);
    assert!(fmu.boolean(vr::AMB_SATURATED), "the y command at its limit");

    for (vr, value, name) in [(vr::AMB_G0, 2.5e-4, "amb.g0"), (vr::AMB_I0, 5.0, "amb.i0")] {
        let refused = Fmu::new(false);
        refused.ok(unsafe { ffi::set_integer::<M>(refused.c, &vr::AMB_ACTUATOR, 1, &currents) });
        refused.set_real(vr, value);
        refused.ok(unsafe { ffi::setup_experiment::<M>(refused.c, 0, 0.0, 0.0, 0, 0.0) });
        refused.ok(unsafe { ffi::enter_initialization_mode::<M>(refused.c) });
        let status = unsafe { ffi::exit_initialization_mode::<M>(refused.c) };
        let log = refused.take();
        assert_eq!(status, ERROR, "{name} = {value}: {log:?}");
        assert!(
            log.iter()
                .any(|(_, m)| m.contains(&format!("{name} = {value}"))),
            "{name}: {log:?}"
        );
    }
}
