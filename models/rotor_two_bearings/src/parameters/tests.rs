use super::*;

#[test]
fn defaults_are_valid() {
    assert_eq!(Parameters::default().validate(), Ok(()));
}

/// docs/two-planes.md section 3: k_θ = Σ k_j z_j² = 24,670 N m/rad with the assumed stations
/// (exact to the printed digits: 2 · 1.2335e6 · 0.1²).
#[test]
fn tilt_stiffness_of_the_defaults() {
    let k_theta = Parameters::default().tilt_stiffness();
    assert!((k_theta - 24_670.0).abs() <= 1e-9 * 24_670.0, "{k_theta}");
}

/// Every impossible value is refused with its INTERFACE.md name in the error and its message.
#[test]
fn impossible_values_are_rejected_by_name() {
    type Spoil = fn(&mut Parameters);
    use Problem::*;
    // One row a case: (spoil, name, problem).
    #[rustfmt::skip]
    let cases: [(Spoil, &str, Problem); 19] = [
        (|p| p.mass = 0.0, "rotor.m", NotPositive),
        (|p| p.mass = -3.0, "rotor.m", NotPositive),
        (|p| p.mass = f64::NAN, "rotor.m", NotFinite),
        (|p| p.eccentricity = -1e-6, "rotor.e", Negative),
        (|p| p.polar_inertia = 0.0, "rotor.Ip", NotPositive),
        (|p| p.transverse_inertia = -0.017, "rotor.It", NotPositive),
        (|p| p.transverse_inertia = f64::INFINITY, "rotor.It", NotFinite),
        (|p| p.couple_angle = -1e-4, "rotor.chi", Negative),
        (|p| p.couple_phase = f64::NAN, "rotor.phiChi", NotFinite),
        (|p| p.gravity = f64::NEG_INFINITY, "gravity", NotFinite),
        (|p| p.amb[A].z = f64::NAN, "ambA.z", NotFinite),
        (|p| p.amb[A].stiffness = -1.0, "ambA.k", Negative),
        (|p| p.amb[B].damping = -1.0, "ambB.d", Negative),
        (|p| p.amb[B].stiffness = f64::INFINITY, "ambB.k", NotFinite),
        (|p| p.amb[B].z = p.amb[A].z, "ambB.z", SameStationAs("ambA.z")),
        (|p| p.bearing[A].params.clearance = 0.0, "bearingA.clearance", NotPositive),
        (|p| p.bearing[B].params.clearance = -3e-4, "bearingB.clearance", NotPositive),
        (|p| p.bearing[B].z = f64::NAN, "bearingB.z", NotFinite),
        (|p| p.bearing[A].z = p.bearing[B].z, "bearingB.z", SameStationAs("bearingA.z")),
    ];
    for (spoil, name, problem) in cases {
        let mut p = Parameters::default();
        spoil(&mut p);
        let err = p.validate().expect_err(name);
        assert_eq!((err.name, err.problem), (name, problem), "{err}");
        assert!(err.to_string().contains(name), "{err}");
    }
}

/// Both mounts, both races and both friction laws are modelled (docs/two-planes.md section
/// 6): a compliant mount, a rotating race and the stick–slip law pass the validation, on
/// either bearing.
#[test]
fn compliant_mounts_rotating_races_and_stick_slip_are_accepted() {
    use rotor_aux_bearing::model::{Mount, RaceModel};
    for k in [A, B] {
        let mut p = Parameters::default();
        p.bearing[k].params.mount = Mount::Compliant;
        p.bearing[k].params.race_model = RaceModel::Rotating;
        p.bearing[k].params.friction_model = FrictionModel::StickSlip;
        assert_eq!(p.validate(), Ok(()));
    }
}

/// Unusual but possible values pass: any I_p > 0, also a disc (I_p > I_t, no conical
/// critical speed); k = d = 0; stations in any order; an AMB at a bearing's station.
#[test]
fn possible_values_are_accepted() {
    type Change = fn(&mut Parameters);
    let cases: [Change; 6] = [
        |p| p.polar_inertia = 1e-9,
        |p| p.polar_inertia = 0.05,
        |p| p.amb[A].stiffness = 0.0,
        |p| p.amb[B].damping = 0.0,
        |p| p.bearing[A].z = 0.3,
        |p| p.amb[A].z = p.bearing[A].z,
    ];
    for change in cases {
        let mut p = Parameters::default();
        change(&mut p);
        assert_eq!(p.validate(), Ok(()), "{p:?}");
    }
}

/// A failed AMB drops out of the stiffness sums.
#[test]
fn inactive_amb_drops_out_of_the_sums() {
    let mut p = Parameters::default();
    p.amb[B].active = false;
    assert_eq!(p.translational_stiffness(), p.amb[A].stiffness);
    assert_eq!(p.tilt_stiffness(), p.amb[A].stiffness * 0.01);
}

/// The per-bearing parameters (the planar model's `BearingParameters`, docs/two-planes.md
/// section 3) are refused by their INTERFACE.md names, `bearingA.*` and `bearingB.*` (the laws
/// and `contact.vSlip` shared), with the planar table's bounds; the choices this phase does not
/// model are refused as such.
#[test]
fn impossible_bearing_values_are_rejected_by_name() {
    use Problem::*;
    type Spoil = fn(&mut BearingParameters);
    // One row a case: (bearing, spoil, name, problem).
    #[rustfmt::skip]
    let cases: [(usize, Spoil, &str, Problem); 21] = [
        (A, |b| b.hertz_stiffness = 0.0, "bearingA.kH", NotPositive),
        (B, |b| b.linear_stiffness = -1.0, "bearingB.kc", NotPositive),
        (A, |b| b.hunt_crossley_alpha = -5.0, "bearingA.alpha", Negative),
        (B, |b| b.friction_coefficient = -0.1, "bearingB.mu", Negative),
        (A, |b| b.contact_radius = -1e-3, "bearingA.R", Negative),
        (B, |b| b.misalignment[0] = f64::NAN, "bearingB.xs", NotFinite),
        (A, |b| b.misalignment[1] = f64::INFINITY, "bearingA.ys", NotFinite),
        (B, |b| b.slip_regularisation = 0.0, "contact.vSlip", NotPositive),
        (A, |b| b.bearing_mass = 0.0, "bearingA.m", NotPositive),
        (B, |b| b.mount_stiffness = -1.0, "bearingB.k", NotPositive),
        (A, |b| b.mount_damping = -1.0, "bearingA.d", Negative),
        (B, |b| b.race_inertia = 0.0, "bearingB.race.J", NotPositive),
        (A, |b| b.race_drag_coulomb = -1e-3, "bearingA.race.dragCoulomb", Negative),
        (B, |b| b.bearing_mass = f64::NAN, "bearingB.m", NotFinite),
        (A, |b| b.mount_stiffness = 0.0, "bearingA.k", NotPositive),
        (B, |b| b.mount_damping = f64::INFINITY, "bearingB.d", NotFinite),
        (A, |b| b.race_inertia = -2e-6, "bearingA.race.J", NotPositive),
        (A, |b| b.race_drag_viscous = -1e-7, "bearingA.race.dragViscous", Negative),
        (B, |b| b.race_drag_viscous = f64::NAN, "bearingB.race.dragViscous", NotFinite),
        (B, |b| b.race_drag_coulomb = -5e-4, "bearingB.race.dragCoulomb", Negative),
        (B, |b| b.mount_damping = -1.0, "bearingB.d", Negative),
    ];
    for (bearing, spoil, name, problem) in cases {
        let mut p = Parameters::default();
        spoil(&mut p.bearing[bearing].params);
        let err = p.validate().expect_err(name);
        assert_eq!((err.name, err.problem), (name, problem), "{err}");
        assert!(err.to_string().contains(name), "{err}");
    }
}

/// Each bearing starts as the planar model's bearing (its variable table's defaults), with
/// the regularised friction of this phase.
#[test]
fn bearings_default_to_the_planar_bearing() {
    let mut planar = rotor_aux_bearing::model::Parameters::default().bearing;
    assert_eq!(planar.friction_model, FrictionModel::StickSlip);
    planar.friction_model = FrictionModel::Regularised;
    for b in Parameters::default().bearing {
        assert_eq!(b.params, planar);
    }
}

/// The actuator defaults per AMB (docs/two-planes.md section 11; MODEL.md section 10's table):
/// the planar ones with half k_a, so k_i = 4 k_a i0/g0² = 100 N/A and k_s = 4 k_a i0²/g0³ =
/// 4.1667e5 N/m per AMB (1e-12 rel against the formula's digits 1e2, 4.16667e5 to 1e-5).
#[test]
fn actuator_defaults_are_half_the_planar() {
    let a = Parameters::default().amb[A].actuator;
    assert_eq!(a, Parameters::default().amb[B].actuator);
    assert_eq!(a.force_constant, 0.5 * actuator::PLANAR.force_constant);
    assert!(
        (a.current_gain() / 100.0 - 1.0).abs() < 1e-12,
        "{}",
        a.current_gain()
    );
    assert!((a.negative_stiffness() / 4.1667e5 - 1.0).abs() < 1e-5);
    assert_eq!(Parameters::default().amb_model, AmbModel::SpringDamper);
}

/// With `amb.actuator = currents` an impossible actuator parameter is refused through
/// `Actuator::validate` by its variable's name (each name ends with the planar
/// `Field::suffix`); the air gap must exceed the largest clearance plus its misalignment.
/// With the spring–damper the actuator's parameters are not used and not checked.
#[test]
fn impossible_actuator_values_are_rejected_by_name() {
    for (j, names) in ACTUATOR_NAMES.iter().enumerate() {
        for (field, name) in [
            Field::ForceConstant,
            Field::BiasCurrent,
            Field::AirGap,
            Field::MaxCurrent,
            Field::Bandwidth,
            Field::SlewRate,
        ]
        .into_iter()
        .zip(names)
        {
            assert!(name.ends_with(field.suffix()) && name.starts_with(["ambA.", "ambB."][j]));
        }
    }
    type Spoil = fn(&mut Parameters);
    #[rustfmt::skip]
    let cases: [(Spoil, &str, f64); 6] = [
        (|p| p.amb[A].actuator.force_constant = 0.0, "ambA.ka", 0.0),
        (|p| p.amb[B].actuator.bias_current = 5.0, "ambB.i0", 5.0),
        (|p| p.amb[A].actuator.slew_rate = f64::NAN, "ambA.slewRate", f64::NAN),
        (|p| p.amb[B].actuator.air_gap = 3.0e-4, "ambB.g0", 3.0e-4),
        // Bearing B's clearance 3e-4 plus its misalignment 5e-5 x 1.2e-4 (1.3e-4): 4.3e-4.
        (|p| {
            p.bearing[B].params.misalignment = [5e-5, 1.2e-4];
            p.amb[A].actuator.air_gap = 4.29e-4;
        }, "ambA.g0", 4.29e-4),
        (|p| p.amb[A].actuator.bandwidth = -1.0, "ambA.bandwidth", -1.0),
    ];
    for (spoil, name, value) in cases {
        let mut p = Parameters::default();
        spoil(&mut p);
        assert_eq!(
            p.validate(),
            Ok(()),
            "{name}: unchecked with the spring-damper"
        );
        p.amb_model = AmbModel::Currents;
        let err = p.validate().expect_err(name);
        assert_eq!(err.name, name, "{err}");
        assert!(err.value.to_bits() == value.to_bits(), "{err}");
        assert!(matches!(err.problem, Problem::Actuator(_)), "{err}");
        assert!(
            err.to_string().starts_with(&format!("parameter {name} = ")),
            "{err}"
        );
    }
    let mut p = Parameters::default();
    p.bearing[B].params.misalignment = [5e-5, 1.2e-4];
    assert!((p.gap_floor() - 4.3e-4).abs() < 1e-18, "{}", p.gap_floor());
    p.amb_model = AmbModel::Currents;
    p.amb[A].actuator.air_gap = 4.31e-4;
    assert_eq!(p.validate(), Ok(()));
}
