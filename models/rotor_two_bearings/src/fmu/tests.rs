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

/// The mount, race, friction and drive choices: a code outside the enumeration is refused at
/// initialization naming its variable, as is a bad mount or race parameter set through the
/// table (Parameters::validate's message).
#[test]
fn bad_choices_and_bearing_parameters_are_refused_naming_them() {
    let codes = [
        (vr::BEARING_A_MOUNT, 3, "bearingA.mount = 3"),
        (vr::BEARING_B_MOUNT, 0, "bearingB.mount = 0"),
        (vr::RACE_MOTION, -1, "race.motion = -1"),
        (vr::CONTACT_FRICTION_MODEL, 9, "contact.frictionModel = 9"),
        (vr::DRIVE_MODE, 5, "drive.mode = 5"),
    ];
    for (vr, code, name) in codes {
        let mut model = RotorTwoBearings::new();
        model.set_integer(vr, code).unwrap();
        model.setup_experiment(0.0, None);
        let why = model.exit_initialization().unwrap_err();
        assert!(why.contains(name), "{why}");
    }
    let reals = [
        (
            vr::BEARING_A_M,
            0.0,
            "parameter bearingA.m = 0: must be > 0",
        ),
        (
            vr::BEARING_B_K,
            -1.0,
            "parameter bearingB.k = -1: must be > 0",
        ),
        (
            vr::BEARING_A_D,
            -2.0,
            "parameter bearingA.d = -2: must be >= 0",
        ),
        (
            vr::BEARING_B_RACE_J,
            0.0,
            "parameter bearingB.race.J = 0: must be > 0",
        ),
        (
            vr::BEARING_A_RACE_DRAG_VISCOUS,
            -1.0,
            "parameter bearingA.race.dragViscous = -1: must be >= 0",
        ),
        (
            vr::BEARING_B_RACE_DRAG_COULOMB,
            f64::NAN,
            "parameter bearingB.race.dragCoulomb = NaN: must be finite",
        ),
    ];
    for (vr, value, message) in reals {
        let mut model = RotorTwoBearings::new();
        model.set_real(vr, value).unwrap();
        model.setup_experiment(0.0, None);
        assert_eq!(model.exit_initialization().unwrap_err(), message);
    }
}

/// The choices set through the table reach the physics, per bearing where they are per
/// bearing, and `drive.torque` reaches the inputs.
#[test]
fn the_choices_reach_the_physics() {
    use rotor_aux_bearing::model::{DriveMode, FrictionModel, Mount, RaceModel};
    let mut model = RotorTwoBearings::new();
    model
        .set_integer(vr::BEARING_B_MOUNT, Mount::Compliant.code())
        .unwrap();
    model
        .set_integer(vr::RACE_MOTION, RaceModel::Rotating.code())
        .unwrap();
    model
        .set_integer(vr::CONTACT_FRICTION_MODEL, FrictionModel::StickSlip.code())
        .unwrap();
    model
        .set_integer(vr::DRIVE_MODE, DriveMode::Torque.code())
        .unwrap();
    model.set_real(vr::BEARING_B_M, 0.05).unwrap();
    model.set_real(vr::DRIVE_TORQUE, 0.25).unwrap();
    let p = model.physics().unwrap();
    assert_eq!(p.drive_mode, DriveMode::Torque);
    assert_eq!(p.bearing[0].params.mount, Mount::Fixed);
    assert_eq!(p.bearing[1].params.mount, Mount::Compliant);
    assert_eq!(p.bearing[1].params.bearing_mass, 0.05);
    for b in &p.bearing {
        assert_eq!(b.params.race_model, RaceModel::Rotating);
        assert_eq!(b.params.friction_model, FrictionModel::StickSlip);
    }
    assert_eq!(model.inputs().drive_torque, 0.25);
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
