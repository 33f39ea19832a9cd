use super::*;
use crate::interface::vr;
use crate::parameters::A;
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
        (vr::AMB_ACTUATOR, 3, "amb.actuator = 3"),
        (vr::AMB_FORCE_LAW, 0, "amb.forceLaw = 0"),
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
    // The energy reference (version 4): the residual is restored with it.
    assert_eq!(restored.mechanical_energy(), model.mechanical_energy());
    assert_eq!(restored.energy_residual(), model.energy_residual());
}

/// The outputs' declared dependencies (ModelStructure) hold: before initialization, in contact
/// in both bearings with compliant mounts and rotating races, every input and state is
/// perturbed in turn (a Real by 1e-7 relative plus 1e-10, a Boolean toggled), and every
/// output that changes must list it. Five set-ups (the last two with current-driven AMBs,
/// docs/two-planes.md section 11): the regularised law in speed and in torque
/// mode (moving, both bearings slipping), and the stick-slip law at rest with Omega = 0 (both
/// contacts sticking: the sticking force depends on every force). A changed output is any
/// change of its value's bits. The test is live: bearingA.x changes with bearingA.mount.x,
/// bearingA.slip with bearingA.race.omega, bearingB.friction with ambA.Fx (sticking).
#[test]
fn outputs_depend_on_what_they_declare() {
    use model_description::{BaseType, Causality, Dependencies};
    use rotor_aux_bearing::model::actuator::AmbModel;
    use rotor_aux_bearing::model::{DriveMode, FrictionModel, Mount, RaceModel};
    let c = 3e-4;
    let moving = [
        (vr::ROTOR_Y, -(c + 2e-6)),
        (vr::ROTOR_X, 1e-5),
        (vr::ROTOR_BETA_X, 2e-5),
        (vr::ROTOR_BETA_Y, -1e-5),
        (vr::ROTOR_VX, 0.05),
        (vr::ROTOR_VY, -0.02),
        (vr::ROTOR_W_X, 0.3),
        (vr::ROTOR_W_Y, -0.2),
        (vr::ROTOR_THETA, 0.7),
        (vr::BEARING_A_MOUNT_X, 1e-7),
        (vr::BEARING_A_MOUNT_Y, 2e-7),
        (vr::BEARING_A_MOUNT_VX, 1e-3),
        (vr::BEARING_A_MOUNT_VY, -2e-3),
        (vr::BEARING_A_RACE_OMEGA, 30.0),
        (vr::BEARING_B_MOUNT_X, -1e-7),
        (vr::BEARING_B_MOUNT_Y, 3e-7),
        (vr::BEARING_B_MOUNT_VX, -1e-3),
        (vr::BEARING_B_MOUNT_VY, 1e-3),
        (vr::BEARING_B_RACE_OMEGA, 20.0),
        (vr::ROTOR_OMEGA, 700.0),
        (vr::AMB_A_FX, 1.0),
        (vr::AMB_B_FY, -2.0),
        (vr::DRIVE_TORQUE, 0.1),
    ];
    // At rest, spin 0, leaning into both races: v_s = 0 exactly, so both contacts stick.
    let resting = [
        (vr::ROTOR_Y, -(c + 2e-6)),
        (vr::ROTOR_X, 1e-5),
        (vr::DRIVE_OMEGA, 0.0),
        (vr::ROTOR_OMEGA, 0.0),
        (vr::AMB_A_FX, 1.0),
        (vr::AMB_B_FY, -2.0),
    ];
    // The current-driven AMBs (docs/two-planes.md section 11): currents and commands, AMB A's
    // x command exactly at its limit (a perturbation clamps it: ambA.saturated changes).
    let actuated = [
        (vr::AMB_A_CURRENT_X, 2.4),
        (vr::AMB_A_CURRENT_Y, -0.2),
        (vr::AMB_B_CURRENT_X, 0.1),
        (vr::AMB_B_CURRENT_Y, 0.3),
        (vr::AMB_A_IX, 2.5),
        (vr::AMB_A_IY, -0.5),
        (vr::AMB_B_IX, 0.2),
        (vr::AMB_B_IY, 0.6),
    ];
    let moving_actuated: Vec<_> = moving.iter().chain(&actuated).copied().collect();
    // At rest, small currents (the contacts still stick).
    let small = actuated.map(|(r, v)| {
        (
            r,
            if r == vr::AMB_A_CURRENT_X {
                0.01
            } else {
                0.1 * v
            },
        )
    });
    let resting_actuated: Vec<_> = resting.iter().chain(&small).copied().collect();
    let (springs, currents) = (AmbModel::SpringDamper, AmbModel::Currents);
    let setups = [
        (
            FrictionModel::Regularised,
            DriveMode::Speed,
            springs,
            &moving[..],
        ),
        (
            FrictionModel::Regularised,
            DriveMode::Torque,
            springs,
            &moving[..],
        ),
        (
            FrictionModel::StickSlip,
            DriveMode::Speed,
            springs,
            &resting[..],
        ),
        (
            FrictionModel::Regularised,
            DriveMode::Torque,
            currents,
            &moving_actuated[..],
        ),
        (
            FrictionModel::StickSlip,
            DriveMode::Speed,
            currents,
            &resting_actuated[..],
        ),
    ];
    let outputs: Vec<_> = interface::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect();
    let knowns: Vec<_> = interface::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Input || (200..224).contains(&v.value_reference))
        .collect();
    let read = |m: &RotorTwoBearings| -> Vec<u64> {
        outputs
            .iter()
            .map(|v| match v.base_type {
                BaseType::Real => m.get_real(v.value_reference).to_bits(),
                BaseType::Boolean => u64::from(m.get_boolean(v.value_reference)),
                _ => m.get_integer(v.value_reference) as u64,
            })
            .collect()
    };
    let mut seen = Vec::new();
    let mut missing = Vec::new();
    for (friction, drive, amb_model, starts) in setups {
        let mut model = RotorTwoBearings::new();
        model
            .set_integer(vr::AMB_ACTUATOR, amb_model.code())
            .unwrap();
        for r in [vr::BEARING_A_MOUNT, vr::BEARING_B_MOUNT] {
            model.set_integer(r, Mount::Compliant.code()).unwrap();
        }
        model
            .set_integer(vr::RACE_MOTION, RaceModel::Rotating.code())
            .unwrap();
        model
            .set_integer(vr::CONTACT_FRICTION_MODEL, friction.code())
            .unwrap();
        model.set_integer(vr::DRIVE_MODE, drive.code()).unwrap();
        model.set_real(vr::GRAVITY, 9.81).unwrap();
        model.set_real(vr::BEARING_A_MU, 0.3).unwrap();
        model.set_real(vr::BEARING_B_MU, 0.3).unwrap();
        for &(r, v) in starts {
            model.set_real(r, v).unwrap();
        }
        for k in 0..2 {
            assert!(
                model.bearing(k).active,
                "{friction:?}: bearing {k} in contact"
            );
        }
        if friction == FrictionModel::StickSlip {
            let system = model.with_system(&model.state(), |s| *s).unwrap();
            assert!(
                system.bearings.iter().all(|b| b.mode.sticking),
                "both stick"
            );
        }
        let base = read(&model);
        for known in &knowns {
            let r = known.value_reference;
            let mut m = model.clone();
            match known.base_type {
                BaseType::Real => {
                    let v = m.get_real(r);
                    m.set_real(r, v + 1e-7 * v.abs() + 1e-10).unwrap();
                }
                _ => {
                    let v = m.get_boolean(r);
                    m.set_boolean(r, !v).unwrap();
                }
            }
            for (i, (a, b)) in base.iter().zip(read(&m)).enumerate() {
                if *a == b {
                    continue;
                }
                let out = outputs[i];
                seen.push((out.name, known.name));
                let listed = match out.dependencies {
                    Dependencies::All => true,
                    Dependencies::Only(deps) => deps.contains(&r),
                };
                if !listed {
                    missing.push(format!(
                        "{friction:?}/{drive:?}/{amb_model:?}: {} on {}",
                        out.name, known.name
                    ));
                }
            }
        }
    }
    assert_eq!(missing, Vec::<String>::new(), "undeclared dependencies");
    for pair in [
        ("bearingA.x", "bearingA.mount.x"),
        ("bearingA.slip", "bearingA.race.omega"),
        ("bearingB.friction", "ambA.Fx"),
        ("bearingA.whirlRatio", "rotor.Omega"),
        ("energy.mechanical", "rotor.theta"),
        ("bearingB.friction", "ambA.currentX"),
        ("ambA.saturated", "ambA.ix"),
    ] {
        assert!(seen.contains(&pair), "{pair:?} was not seen to change");
    }
}

/// Before initialization the outputs come from a system built once per parameters, inputs
/// and start state: a parameter or start value set after an output was read is seen by the
/// next read (no stale system), and reading twice gives the same value.
#[test]
fn outputs_before_initialization_see_every_parameter_set() {
    let c = 3e-4;
    let mut model = RotorTwoBearings::new();
    model.set_real(vr::ROTOR_Y, -(c + 1e-6)).unwrap();
    let n0 = model.bearing(A).normal;
    assert!(n0 > 0.0);
    assert_eq!(model.bearing(A).normal, n0, "the cached system");
    // N = kH delta^1.5 (1 + 1.5 alpha delta') at delta' = 0: proportional to kH.
    model.set_real(vr::BEARING_A_KH, 1.2e9).unwrap();
    assert_eq!(model.get_real(vr::BEARING_A_N), 0.5 * n0);
    model.set_real(vr::BEARING_A_KH, 2.4e9).unwrap();
    assert_eq!(model.get_real(vr::BEARING_A_N), n0);
    // A start value: delta = 2 um, N by 2^1.5.
    model.set_real(vr::ROTOR_Y, -(c + 2e-6)).unwrap();
    let n2 = model.get_real(vr::BEARING_A_N);
    assert!((n2 / n0 - 2f64.powf(1.5)).abs() < 1e-6, "{}", n2 / n0);
    // A mode choice: the linear law, N = kc delta.
    model
        .set_integer(
            vr::CONTACT_LAW,
            rotor_aux_bearing::model::ContactLaw::PiecewiseLinear.code(),
        )
        .unwrap();
    let delta = model.get_real(vr::BEARING_A_PENETRATION);
    let linear = |m: &RotorTwoBearings| m.get_real(vr::BEARING_A_N) / (1e7 * delta) - 1.0;
    assert!(linear(&model).abs() < 1e-14, "{}", linear(&model));
    // An input: the whirl ratio is psi'/drive.Omega.
    model.set_real(vr::ROTOR_VX, 0.1).unwrap();
    let w = model.get_real(vr::BEARING_A_WHIRL_RATIO);
    model.set_real(vr::DRIVE_OMEGA, 428.5).unwrap();
    assert_eq!(model.get_real(vr::BEARING_A_WHIRL_RATIO), 2.0 * w);
    // A refused value: the geometry only, then the physics again once it is valid.
    model.set_real(vr::BEARING_A_KH, -1.0).unwrap();
    assert_eq!(model.get_real(vr::BEARING_A_N), 0.0);
    model.set_real(vr::BEARING_A_KH, 2.4e9).unwrap();
    assert!(linear(&model).abs() < 1e-14, "{}", linear(&model));
}

/// With the spring–damper (the default) the actuator adds nothing to a run
/// (docs/two-planes.md section 11): the control currents are not evolving states (so they do
/// not steer the step size), their derivatives are 0, the eight clamp functions are +1 with
/// rate 0 (they never fire) and the modes stay free, so runs are those of before the
/// actuator. In currents mode the currents evolve and their functions are live.
#[test]
fn the_spring_damper_leaves_the_actuator_idle() {
    use crate::contacts::event;
    use crate::state::CURRENTS;
    use rotor_aux_bearing::model::actuator::AmbModel;
    use rotor_aux_bearing::solver::HybridSystem;
    for model_kind in [AmbModel::SpringDamper, AmbModel::Currents] {
        let mut model = RotorTwoBearings::new();
        model
            .set_integer(vr::AMB_ACTUATOR, model_kind.code())
            .unwrap();
        model.set_real(vr::ROTOR_X, 1e-5).unwrap();
        model.set_real(vr::AMB_A_IX, 3.0).unwrap();
        model.set_real(vr::AMB_B_IY, -0.5).unwrap();
        model.setup_experiment(0.0, None);
        model.exit_initialization().unwrap();
        for i in 0..20 {
            assert_eq!(
                model.do_step(i as f64 * 1e-5, 1e-5, &mut silent()),
                StepResult::Ok
            );
        }
        let run = model.run.as_ref().unwrap();
        let p = model.point();
        let evolving = run.system.evolving_states();
        let (mut dydt, mut dqdt) = ([0.0; N], [0.0; quadrature::COUNT]);
        run.system.derivatives(p.t, &p.y, &mut dydt, &mut dqdt);
        let (mut s, mut ds) = ([0.0; event::COUNT], [0.0; event::COUNT]);
        run.system
            .event_functions(p.t, &p.y, &dydt, &mut s, &mut ds);
        let springs = model_kind == AmbModel::SpringDamper;
        for i in CURRENTS.into_iter().flatten() {
            assert_eq!(evolving.contains(i), !springs, "{model_kind:?}: state {i}");
            assert_eq!(
                dydt[i] == 0.0,
                springs || i == CURRENTS[0][1] || i == CURRENTS[1][0]
            );
            assert_eq!(
                p.y[i] == 0.0,
                springs || i == CURRENTS[0][1] || i == CURRENTS[1][0]
            );
        }
        if springs {
            assert!(s[event::ACTUATOR..].iter().all(|&v| v == 1.0));
            assert!(ds[event::ACTUATOR..].iter().all(|&v| v == 0.0));
            assert!(!model.saturated(0) && !model.saturated(1));
        } else {
            // ambA.ix = 3 A is beyond i_lim = 2.5 A: clamped; ambB.iy = -0.5 A slews first.
            assert!(model.saturated(0));
            assert!(s[event::ACTUATOR..].iter().all(|&v| v > 0.0), "{s:?}");
        }
    }
}

/// In currents mode the actuators' work goes into energy.ambInput and the balance closes
/// (docs/two-planes.md section 11; row 27's balance with the actuator): torque mode, gravity,
/// ramped commands that saturate (current and slew limits), 20 ms; the residual is below
/// 1e-9 of the largest term, and energy.ambDamping stays 0 (no damper in currents mode).
#[test]
fn the_energy_balance_closes_with_the_actuators() {
    use rotor_aux_bearing::model::actuator::AmbModel;
    use rotor_aux_bearing::model::DriveMode;
    let mut model = RotorTwoBearings::new();
    model
        .set_integer(vr::AMB_ACTUATOR, AmbModel::Currents.code())
        .unwrap();
    model
        .set_integer(vr::DRIVE_MODE, DriveMode::Torque.code())
        .unwrap();
    model.set_real(vr::GRAVITY, 9.81).unwrap();
    model.set_real(vr::DRIVE_TORQUE, 0.01).unwrap();
    model.set_real(vr::SOLVER_RTOL, 1e-12).unwrap();
    model.set_real(vr::AMB_A_IY, 0.3).unwrap();
    model.set_real(vr::AMB_B_IY, 0.3).unwrap();
    model.setup_experiment(0.0, None);
    model.exit_initialization().unwrap();
    model
        .set_real_input_derivative(vr::AMB_A_IX, 1, 400.0)
        .unwrap();
    model
        .set_real_input_derivative(vr::AMB_B_IX, 1, -300.0)
        .unwrap();
    let mut saturated = false;
    for i in 0..200 {
        assert_eq!(
            model.do_step(i as f64 * 1e-4, 1e-4, &mut silent()),
            StepResult::Ok
        );
        saturated |= model.saturated(0);
    }
    assert!(saturated, "AMB A's ramp reached its limit");
    let input = model.get_real(vr::ENERGY_AMB_INPUT);
    let (residual, largest) = {
        let p = model.point();
        let run = model.run.as_ref().unwrap();
        let y = RotorTwoBearings::with_spin(&run.system, p.t, &p.y);
        run.system
            .energy_balance(p.t, &y, &p.q, run.energy_reference)
    };
    eprintln!("currents energy balance: residual {residual:e} J, largest {largest:e} J, ambInput {input:e} J");
    assert_eq!(residual, model.get_real(vr::ENERGY_BALANCE_RESIDUAL));
    assert!(input.abs() > 1e-6, "the actuators did work: {input}");
    assert!(
        residual.abs() < 1e-9 * largest,
        "{residual:e} of {largest:e}"
    );
    assert_eq!(model.get_real(vr::ENERGY_AMB_DAMPING), 0.0);
}

/// With `amb.actuator = currents` an impossible actuator parameter is refused at
/// initialization with the message of `Parameters::validate` naming it (docs/two-planes.md
/// section 11): the air gap under the clearance (3e-4 m), the bias current at iMax.
#[test]
fn bad_actuator_parameters_are_refused_naming_them() {
    use rotor_aux_bearing::model::actuator::AmbModel;
    let cases = [
        (
            vr::AMB_A_G0,
            2e-4,
            "parameter ambA.g0 = 0.0002: must exceed the auxiliary clearance plus the misalignment",
        ),
        (
            vr::AMB_B_I0,
            5.0,
            "parameter ambB.i0 = 5: must be below the coil current limit iMax",
        ),
    ];
    for (vr, value, message) in cases {
        let mut model = RotorTwoBearings::new();
        model.set_real(vr, value).unwrap();
        model.setup_experiment(0.0, None);
        model.clone().exit_initialization().unwrap();
        model
            .set_integer(vr::AMB_ACTUATOR, AmbModel::Currents.code())
            .unwrap();
        assert_eq!(model.exit_initialization().unwrap_err(), message);
    }
}

/// A command set between steps (a jump past its clamp's root, which would never fire)
/// re-derives the actuator's mode at once with `Actuator::mode_from` (docs/two-planes.md
/// section 11): 0 -> 2 A slews (ω_a 2 A > S), 2 -> 10 A clamps at i_lim, back to 0 A slews
/// down; the mode changes before the next step.
#[test]
fn a_command_jump_between_steps_re_derives_the_mode() {
    use rotor_aux_bearing::model::actuator::{AmbModel, Clamp};
    let mut model = RotorTwoBearings::new();
    model
        .set_integer(vr::AMB_ACTUATOR, AmbModel::Currents.code())
        .unwrap();
    model.setup_experiment(0.0, None);
    model.exit_initialization().unwrap();
    let mode = |m: &RotorTwoBearings| m.run.as_ref().unwrap().system.amb_modes()[0][0];
    assert!(!model.saturated(0));
    model.set_real(vr::AMB_A_IX, 2.0).unwrap();
    assert_eq!(mode(&model).slew, Clamp::Upper);
    assert_eq!(model.do_step(0.0, 1e-3, &mut silent()), StepResult::Ok);
    assert!(!model.saturated(0), "settled near 2 A");
    model.set_real(vr::AMB_A_IX, 10.0).unwrap();
    assert_eq!(mode(&model).command, Clamp::Upper);
    assert_eq!(model.do_step(1e-3, 1e-3, &mut silent()), StepResult::Ok);
    model.set_real(vr::AMB_A_IX, 0.0).unwrap();
    assert_eq!(
        (mode(&model).command, mode(&model).slew),
        (Clamp::Free, Clamp::Lower)
    );
}
