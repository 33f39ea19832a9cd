use super::*;
use crate::parameters::{A, B};
use crate::{Inputs, Parameters};
use fmi_core::CoSimModel;

#[test]
fn the_table_is_valid_fmi() {
    // The FMI 2.0 and 3.0 rules (docs/fmi-conformance.md), every broken one listed.
    INTERFACE.check().unwrap();
}

#[test]
fn every_accessor_fits_its_row() {
    assert_eq!(
        fmi_core::access::misfits::<RotorTwoBearings>(),
        Vec::<String>::new()
    );
}

/// One source of truth: the table's start values are the physics defaults
/// ([`Parameters::default`], [`Inputs::default`]), field by field through the accessors.
#[test]
fn table_start_values_are_the_physics_defaults() {
    let model = RotorTwoBearings::new();
    let p = Parameters::default();
    assert_eq!(model.params, p, "every Real parameter and AMB switch");
    for (k, b) in p.bearing.iter().enumerate() {
        assert_eq!(model.contact_law, b.params.contact_law.code());
        assert_eq!(model.slip_regularisation, b.params.slip_regularisation);
        assert_eq!(model.friction_model, b.params.friction_model.code());
        assert_eq!(model.race_motion, b.params.race_model.code());
        assert_eq!(model.mount[k], b.params.mount.code());
    }
    assert_eq!(model.drive_mode, p.drive_mode.code());
    // The physics the FMU hands over with its start values is the default one.
    assert_eq!(model.physics(), Ok(p));
    let inputs = Inputs::default();
    assert_eq!(model.omega, inputs.drive.at(0.0));
    assert_eq!(model.drive_torque, inputs.drive_torque);
    assert_eq!(inputs.drive.slope, 0.0);
    for k in [A, B] {
        assert_eq!(
            model.amb_force[k],
            [inputs.amb_force[k].x, inputs.amb_force[k].y]
        );
    }
    let settings = rotor_aux_bearing::solver::SolverSettings::default();
    assert_eq!(model.settings.rtol, settings.rtol);
    assert_eq!(model.settings.max_step, settings.max_step);
    assert_eq!(model.method, settings.method.code());
}

/// The names the physics' validation reports are the table's.
#[test]
fn every_name_validate_reports_is_a_row() {
    let names = [
        "rotor.m",
        "rotor.e",
        "rotor.Ip",
        "rotor.It",
        "rotor.chi",
        "rotor.phiChi",
        "gravity",
        "ambA.z",
        "ambA.k",
        "ambA.d",
        "ambB.z",
        "ambB.k",
        "ambB.d",
        "bearingA.z",
        "bearingA.clearance",
        "bearingA.R",
        "bearingA.xs",
        "bearingA.ys",
        "bearingA.kH",
        "bearingA.kc",
        "bearingA.alpha",
        "bearingA.mu",
        "bearingB.z",
        "bearingB.clearance",
        "bearingB.R",
        "bearingB.xs",
        "bearingB.ys",
        "bearingB.kH",
        "bearingB.kc",
        "bearingB.alpha",
        "bearingB.mu",
        "contact.vSlip",
        "bearingA.m",
        "bearingA.k",
        "bearingA.d",
        "bearingA.race.J",
        "bearingA.race.dragViscous",
        "bearingA.race.dragCoulomb",
        "bearingB.m",
        "bearingB.k",
        "bearingB.d",
        "bearingB.race.J",
        "bearingB.race.dragViscous",
        "bearingB.race.dragCoulomb",
    ];
    for name in names {
        assert!(VARIABLES.iter().any(|v| v.name == name), "{name}");
    }
    for name in crate::state::STATE_NAMES {
        assert!(VARIABLES.iter().any(|v| v.name == name), "{name}");
    }
}
