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
    let cases: [(Spoil, &str, Problem); 19] = [
        (|p| p.mass = 0.0, "rotor.m", Problem::NotPositive),
        (|p| p.mass = -3.0, "rotor.m", Problem::NotPositive),
        (|p| p.mass = f64::NAN, "rotor.m", Problem::NotFinite),
        (|p| p.eccentricity = -1e-6, "rotor.e", Problem::Negative),
        (|p| p.polar_inertia = 0.0, "rotor.Ip", Problem::NotPositive),
        (
            |p| p.transverse_inertia = -0.017,
            "rotor.It",
            Problem::NotPositive,
        ),
        (
            |p| p.transverse_inertia = f64::INFINITY,
            "rotor.It",
            Problem::NotFinite,
        ),
        (|p| p.couple_angle = -1e-4, "rotor.chi", Problem::Negative),
        (
            |p| p.couple_phase = f64::NAN,
            "rotor.phiChi",
            Problem::NotFinite,
        ),
        (
            |p| p.gravity = f64::NEG_INFINITY,
            "gravity",
            Problem::NotFinite,
        ),
        (|p| p.amb[A].z = f64::NAN, "ambA.z", Problem::NotFinite),
        (|p| p.amb[A].stiffness = -1.0, "ambA.k", Problem::Negative),
        (|p| p.amb[B].damping = -1.0, "ambB.d", Problem::Negative),
        (
            |p| p.amb[B].stiffness = f64::INFINITY,
            "ambB.k",
            Problem::NotFinite,
        ),
        (
            |p| p.amb[B].z = p.amb[A].z,
            "ambB.z",
            Problem::SameStationAs("ambA.z"),
        ),
        (
            |p| p.bearing[A].params.clearance = 0.0,
            "bearingA.clearance",
            Problem::NotPositive,
        ),
        (
            |p| p.bearing[B].params.clearance = -3e-4,
            "bearingB.clearance",
            Problem::NotPositive,
        ),
        (
            |p| p.bearing[B].z = f64::NAN,
            "bearingB.z",
            Problem::NotFinite,
        ),
        (
            |p| p.bearing[A].z = p.bearing[B].z,
            "bearingB.z",
            Problem::SameStationAs("bearingA.z"),
        ),
    ];
    for (spoil, name, problem) in cases {
        let mut p = Parameters::default();
        spoil(&mut p);
        let err = p.validate().expect_err(name);
        assert_eq!((err.name, err.problem), (name, problem), "{err}");
        assert!(err.to_string().contains(name), "{err}");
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
    type Spoil = fn(&mut Parameters);
    let cases: [(Spoil, &str, Problem); 16] = [
        (
            |p| p.bearing[A].params.hertz_stiffness = 0.0,
            "bearingA.kH",
            Problem::NotPositive,
        ),
        (
            |p| p.bearing[B].params.linear_stiffness = -1.0,
            "bearingB.kc",
            Problem::NotPositive,
        ),
        (
            |p| p.bearing[A].params.hunt_crossley_alpha = -5.0,
            "bearingA.alpha",
            Problem::Negative,
        ),
        (
            |p| p.bearing[B].params.friction_coefficient = -0.1,
            "bearingB.mu",
            Problem::Negative,
        ),
        (
            |p| p.bearing[A].params.contact_radius = -1e-3,
            "bearingA.R",
            Problem::Negative,
        ),
        (
            |p| p.bearing[B].params.misalignment[0] = f64::NAN,
            "bearingB.xs",
            Problem::NotFinite,
        ),
        (
            |p| p.bearing[A].params.misalignment[1] = f64::INFINITY,
            "bearingA.ys",
            Problem::NotFinite,
        ),
        (
            |p| p.bearing[B].params.slip_regularisation = 0.0,
            "contact.vSlip",
            Problem::NotPositive,
        ),
        (
            |p| p.bearing[A].params.bearing_mass = 0.0,
            "bearingA.m",
            Problem::NotPositive,
        ),
        (
            |p| p.bearing[B].params.mount_stiffness = -1.0,
            "bearingB.k",
            Problem::NotPositive,
        ),
        (
            |p| p.bearing[A].params.mount_damping = -1.0,
            "bearingA.d",
            Problem::Negative,
        ),
        (
            |p| p.bearing[B].params.race_inertia = 0.0,
            "bearingB.race.J",
            Problem::NotPositive,
        ),
        (
            |p| p.bearing[A].params.race_drag_coulomb = -1e-3,
            "bearingA.race.dragCoulomb",
            Problem::Negative,
        ),
        (
            |p| p.bearing[B].params.mount = Mount::Compliant,
            "bearingB.mount",
            Problem::NotYetModelled,
        ),
        (
            |p| p.bearing[A].params.race_model = RaceModel::Rotating,
            "race.motion",
            Problem::NotYetModelled,
        ),
        (
            |p| p.bearing[B].params.friction_model = FrictionModel::StickSlip,
            "contact.frictionModel",
            Problem::NotYetModelled,
        ),
    ];
    for (spoil, name, problem) in cases {
        let mut p = Parameters::default();
        spoil(&mut p);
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
