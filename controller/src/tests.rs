//! AmbController through the `CoSimModel` trait the glue drives (the glue itself is tested in
//! crates/fmi2; the packaged FMU through fmpy in tests/python/test_closed_loop.py).

use super::*;
use interface::vr;
use model_description::{BaseType, Causality};

fn no_log(_: LogCategory, _: &str) {}

fn initialized() -> AmbController {
    let mut c = AmbController::new();
    c.setup_experiment(0.0, None);
    c.exit_initialization().unwrap();
    c
}

/// The table's start values are the model's defaults (two places state them).
#[test]
fn table_start_values_are_the_model_defaults() {
    let c = AmbController::new();
    for v in interface::VARIABLES {
        let Some(start) = v.start else { continue };
        assert_eq!(v.base_type, BaseType::Real, "{}", v.name);
        assert_eq!(c.get_real(v.value_reference), start, "{}", v.name);
    }
    assert!(c.get_boolean(vr::POWERED));
}

#[test]
fn every_parameter_round_trips() {
    for v in interface::VARIABLES
        .iter()
        .filter(|v| matches!(v.causality, Causality::Parameter | Causality::Input))
    {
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
    for (v, access) in interface::VARIABLES.iter().zip(interface::ACCESSORS) {
        let fits = match access {
            Access::Measured(_) => (v.causality, v.base_type) == (Causality::Input, BaseType::Real),
            Access::Parameter(_) => {
                (v.causality, v.base_type) == (Causality::Parameter, BaseType::Real)
            }
            Access::Output(_) => (v.causality, v.base_type) == (Causality::Output, BaseType::Real),
            Access::Flag(_) => (v.causality, v.base_type) == (Causality::Output, BaseType::Boolean),
        };
        assert!(fits, "{}: its accessor is of the wrong kind", v.name);
    }
    let mut c = AmbController::new();
    let settable: Vec<(u32, f64)> = interface::VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| matches!(v.causality, Causality::Parameter | Causality::Input))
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

/// A serialized state restores a controller that continues bit for bit like the original.
#[test]
fn serialized_state_continues_bit_identically() {
    let mut a = initialized();
    a.set_real(vr::SENSOR_X, 2e-5).unwrap();
    a.set_real(vr::SENSOR_Y, -1e-4).unwrap();
    a.do_step(0.0, 1e-4, &mut no_log);
    let mut bytes = Vec::new();
    a.serialize(&mut bytes);
    let mut b = AmbController::deserialize(&bytes).unwrap();
    assert_eq!(a, b);
    for k in 1..50 {
        let t = k as f64 * 1e-4;
        for c in [&mut a, &mut b] {
            c.set_real(vr::SENSOR_X, 1e-5 * (k as f64).sin()).unwrap();
            c.do_step(t, 1e-4, &mut no_log);
        }
        assert_eq!(
            a.get_real(vr::AMB_FX).to_bits(),
            b.get_real(vr::AMB_FX).to_bits()
        );
    }
    assert_eq!(a, b);

    let mut longer = bytes.clone();
    longer.push(0);
    assert!(AmbController::deserialize(&longer).is_err());
    assert!(AmbController::deserialize(&bytes[..bytes.len() - 1]).is_err());
}
