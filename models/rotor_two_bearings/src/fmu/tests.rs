use super::*;
use crate::interface::vr;
use crate::state::{X, Y};

fn silent() -> impl FnMut(LogCategory, &str) {
    |_, _| {}
}

/// A bad parameter value is refused at initialization with the physics' one message naming
/// the variable.
#[test]
fn a_bad_parameter_is_refused_by_validate_naming_it() {
    let mut model = RotorTwoBearings::new();
    model.set_real(vr::BEARING_B_CLEARANCE, -1.0).unwrap();
    model.setup_experiment(0.0, None);
    let why = model.exit_initialization().unwrap_err();
    assert_eq!(why, "parameter bearingB.clearance = -1: must be > 0");
    let mut model = RotorTwoBearings::new();
    model.set_integer(vr::CONTACT_LAW, 7).unwrap();
    let why = model.exit_initialization().unwrap_err();
    assert!(why.contains("contact.law = 7"), "{why}");
}

/// The rotor dropped with the AMBs off falls and touches both bearings (the default rotor is
/// symmetric, so both at once), each onset counted.
#[test]
fn a_drop_touches_both_bearings() {
    let mut model = RotorTwoBearings::new();
    model.set_real(vr::GRAVITY, 9.81).unwrap();
    model.set_boolean(vr::AMB_A_ACTIVE, false).unwrap();
    model.set_boolean(vr::AMB_B_ACTIVE, false).unwrap();
    model.setup_experiment(0.0, None);
    model.exit_initialization().unwrap();
    let h = 1e-4;
    for i in 0..300 {
        assert_eq!(
            model.do_step(i as f64 * h, h, &mut silent()),
            StepResult::Ok
        );
    }
    let y = model.state();
    assert!(y[Y] < -1e-4, "fell: {}", y[Y]);
    assert!(y[X].is_finite());
    for k in 0..2 {
        let b = model.bearing(k);
        assert!(b.count >= 1 && b.peak > 0.0, "{b:?}");
        assert_eq!(
            model.get_integer(vr::BEARING_A_COUNT + 10 * k as u32),
            b.count
        );
    }
}

/// The serialized state restores every output at its point.
#[test]
fn a_serialized_state_restores_the_outputs() {
    let mut model = RotorTwoBearings::new();
    model.set_real(vr::GRAVITY, 9.81).unwrap();
    model.setup_experiment(0.0, None);
    model.exit_initialization().unwrap();
    model.set_boolean(vr::AMB_A_ACTIVE, false).unwrap();
    for i in 0..100 {
        assert_eq!(
            model.do_step(i as f64 * 1e-4, 1e-4, &mut silent()),
            StepResult::Ok
        );
    }
    let mut bytes = Vec::new();
    model.serialize(&mut bytes);
    let restored = RotorTwoBearings::deserialize(&bytes).unwrap();
    assert_eq!(restored.state(), model.state());
    assert_eq!(restored.time(), model.time());
    for k in 0..2 {
        assert_eq!(restored.bearing(k), model.bearing(k));
    }
    assert!(!restored.params.amb[0].active);
}
