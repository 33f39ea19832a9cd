//! The real RotorTwoBearings FMU through its C ABI: the cdylib that cargo builds next to this
//! test is loaded with `dlopen` (fmi_harness) and called through its `fmi2*` symbols
//! (docs/two-planes.md, "The FMU"). The last test is MODEL.md's row 22 through the C ABI:
//! the symmetric two-plane FMU against the planar RotorAuxBearing FMU's library.
//!
//! Run with `cargo test --release -p rotor_two_bearings_fmu`.

use std::collections::BTreeSet;

use fmi_harness::fmi2::*;
use rotor_two_bearings::interface::vr;

/// The RotorTwoBearings FMU: the cdylib of this package.
const ROTOR: FmuLibrary = FmuLibrary::new("rotor_two_bearings_fmu", rotor_two_bearings::GUID);

/// The planar FMU (fmu/rotor_aux_bearing), loaded from the same target directory.
const PLANAR: FmuLibrary = FmuLibrary::new("rotor_aux_bearing_fmu", rotor_aux_bearing::GUID);

/// Every FMI 2.0 function (common 25, Co-Simulation 9, Model Exchange 10) and every FMI 3.0
/// one, nothing else.
#[test]
fn the_dynamic_symbol_table_exports_only_fmi_functions() {
    let expected: BTreeSet<&str> = [Group::Common, Group::CoSimulation, Group::ModelExchange]
        .into_iter()
        .flat_map(symbols)
        .collect();
    assert_eq!(expected.len(), 44);
    fmi_harness::assert_exports_fmi2_and_all_of_fmi3(&ROTOR.path().unwrap(), expected, 44);
    let api = ROTOR.api();
    assert!(api.set_time.is_some() && api.get_nominals_of_continuous_states.is_some());
}

#[test]
fn instantiate_set_get_and_the_start_values() {
    let fmu = ROTOR.instantiate("rotor", false);
    assert_eq!(fmu.set_real(&[vr::ROTOR_X, vr::GRAVITY], &[1e-5, 9.81]), OK);
    assert_eq!(fmu.setup(None, 0.0, None), OK);
    assert_eq!(fmu.enter_init(), OK);
    assert_eq!(fmu.real(vr::ROTOR_M), 3.36);
    assert_eq!(fmu.real(vr::BEARING_B_Z), 0.12);
    assert_eq!(fmu.real(vr::DRIVE_OMEGA), 857.0);
    assert_eq!(fmu.real(vr::GRAVITY), 9.81);
    assert!(fmu.boolean(vr::AMB_A_ACTIVE));
    assert_eq!(fmu.real(vr::ROTOR_X), 1e-5);
    // The station offset follows the start state (bearingA.x = x + z beta_y - xs).
    assert_eq!(fmu.real(vr::BEARING_A_X), 1e-5);
    assert_eq!(fmu.exit_init(), OK);
    assert_eq!(fmu.real(vr::ROTOR_X), 1e-5);
    assert_eq!(fmu.integer(vr::BEARING_A_COUNT), 0);
    fmu.free();
}

/// A step with the AMBs on moves the rotor; fmi2Reset returns every variable to its start.
#[test]
fn step_and_reset() {
    let fmu = ROTOR.instantiate("rotor", false);
    fmu.initialize();
    for k in 0..10 {
        assert_eq!(
            fmu.do_step(k as f64 * 1e-4, 1e-4),
            OK,
            "{:#?}",
            fmu.log.take()
        );
    }
    let (status, time) = fmu.real_status(fmi2StatusKind_fmi2LastSuccessfulTime);
    assert_eq!((status, time), (OK, 1e-3));
    assert_ne!(fmu.real(vr::ROTOR_X), 0.0, "the unbalance moves the rotor");
    assert!(fmu.real(vr::ROTOR_THETA) > 0.8);
    assert_eq!(fmu.terminate(), OK);
    assert_eq!(fmu.reset(), OK);
    fmu.initialize();
    assert_eq!(fmu.real(vr::ROTOR_X), 0.0);
    assert_eq!(fmu.real(vr::ROTOR_THETA), 0.0);
    assert_eq!(fmu.do_step(0.0, 1e-4), OK);
}

/// fmi2GetFMUstate / fmi2SetFMUstate continue bit for bit; the serialized state restores
/// the outputs at its point exactly and continues to the integrator's tolerance.
#[test]
fn fmu_state_round_trips() {
    let fmu = ROTOR.instantiate("rotor", false);
    assert_eq!(fmu.set_real(&[vr::GRAVITY], &[9.81]), OK);
    fmu.initialize();
    assert_eq!(
        fmu.set_boolean(&[vr::AMB_A_ACTIVE, vr::AMB_B_ACTIVE], &[false, false]),
        OK
    );
    for k in 0..50 {
        assert_eq!(fmu.do_step(k as f64 * 1e-4, 1e-4), OK);
    }
    let outputs = [
        vr::ROTOR_X,
        vr::ROTOR_Y,
        vr::BEARING_A_N,
        vr::BEARING_B_PENETRATION,
    ];
    let read = |fmu: &Fmu| outputs.map(|v| fmu.real(v));
    let mut state = fmu.new_state();
    let bytes = fmu.serialize(state);
    let mut restored = fmu.deserialize(&bytes);
    let run = |fmu: &Fmu| -> Vec<[f64; 4]> {
        (50..300)
            .map(|k| {
                assert_eq!(fmu.do_step(k as f64 * 1e-4, 1e-4), OK);
                read(fmu)
            })
            .collect()
    };
    let at_state = read(&fmu);
    let original = run(&fmu);
    assert!(fmu.integer(vr::BEARING_A_COUNT) >= 1, "the drop touched");
    assert_eq!(fmu.set_state(state), OK);
    assert_eq!(read(&fmu), at_state);
    assert_eq!(run(&fmu), original, "a copy continues bit for bit");
    assert_eq!(fmu.set_state(restored), OK);
    assert_eq!(read(&fmu), at_state, "the serialized state at its point");
    let again = run(&fmu);
    let c = 3e-4;
    let worst = again
        .iter()
        .zip(&original)
        .map(|(a, b)| (a[0] - b[0]).abs().max((a[1] - b[1]).abs()) / c)
        .fold(0.0, f64::max);
    assert!(worst < 1e-3, "restored run differs by {worst:e} c");
    assert_eq!(fmu.free_state(&mut state), OK);
    assert_eq!(fmu.free_state(&mut restored), OK);
}

/// A non-finite input is refused by the glue with fmi2Error and one message naming the
/// variable; the model never sees it.
#[test]
fn non_finite_inputs_are_errors_naming_the_variable() {
    let initialized = || {
        let fmu = ROTOR.instantiate("rotor", false);
        fmu.initialize();
        fmu
    };
    assert_non_finite_refused(initialized, vr::DRIVE_OMEGA, "'drive.Omega' (vr 1)", 857.0);
    assert_non_finite_refused(initialized, vr::AMB_B_FY, "'ambB.Fy' (vr 7)", 0.0);
}

/// A bad parameter is refused by fmi2ExitInitializationMode with fmi2Error and the physics'
/// validate() message naming the variable.
#[test]
fn a_bad_parameter_is_an_error_naming_it() {
    let fmu = ROTOR.instantiate("rotor", false);
    assert_eq!(fmu.set_real(&[vr::BEARING_A_KH], &[-2.0]), OK);
    assert_eq!(fmu.setup(None, 0.0, None), OK);
    assert_eq!(fmu.enter_init(), OK);
    assert_eq!(fmu.exit_init(), ERROR);
    fmu.expect_one(
        ERROR,
        &[
            "fmi2ExitInitializationMode",
            "parameter bearingA.kH = -2: must be > 0",
        ],
    );
    let fmu = ROTOR.instantiate("rotor", false);
    assert_eq!(fmu.set_real(&[vr::AMB_B_Z], &[-0.10]), OK);
    assert_eq!(fmu.setup(None, 0.0, None), OK);
    assert_eq!(fmu.enter_init(), OK);
    assert_eq!(fmu.exit_init(), ERROR);
    fmu.expect_one(ERROR, &["ambB.z = -0.1", "the same station as ambA.z"]);
}

/// The planar RotorAuxBearing FMU's drop through its C ABI (regularised friction, rtol 1e-13).
fn planar_fmu_drop() -> Vec<(f64, f64, Vec<i32>)> {
    use rotor_aux_bearing::interface::{friction_model, vr as planar};
    let reference = PLANAR.instantiate("planar", false);
    let reals = [planar::GRAVITY, planar::SOLVER_RTOL];
    assert_eq!(reference.set_real(&reals, &[9.81, 1e-13]), OK);
    let friction = [planar::CONTACT_FRICTION_MODEL];
    assert_eq!(
        reference.set_integer(&friction, &[friction_model::REGULARISED]),
        OK
    );
    reference.initialize();
    drop_series(
        &reference,
        planar::ROTOR_X,
        planar::ROTOR_Y,
        &[planar::AMB_ACTIVE],
        &[planar::CONTACT_COUNT],
    )
}

/// The same drop of the planar `Simulation` in-process (the planar FMU's defaults: its
/// parameters' defaults with the regularised friction, Omega = 857 rad/s), stepped on the same
/// grid with the AMB switched off before the step at t = 0.01 s.
fn planar_simulation_drop() -> Vec<(f64, f64, Vec<i32>)> {
    use rotor_aux_bearing::model::system::state;
    use rotor_aux_bearing::model::{FrictionModel, Inputs, Parameters, Ramp};
    use rotor_aux_bearing::simulation::Simulation;
    use rotor_aux_bearing::solver::SolverSettings;
    let mut p = Parameters {
        gravity: 9.81,
        ..Parameters::default()
    };
    p.bearing.friction_model = FrictionModel::Regularised;
    let inputs = Inputs {
        drive_speed: Ramp::constant(857.0),
        ..Inputs::default()
    };
    let settings = SolverSettings {
        rtol: 1e-13,
        ..SolverSettings::default()
    };
    let mut sim = Simulation::new(p, inputs, settings, 0.0, [0.0; state::COUNT]).expect("valid");
    let h = 1e-4;
    (0..400)
        .map(|k| {
            if k == 100 {
                sim.set_inputs(Inputs {
                    amb_active: false,
                    ..*sim.inputs()
                });
            }
            sim.advance_to((k + 1) as f64 * h).expect("integrates");
            let y = sim.state();
            let count = sim.system().contact_count as i32;
            (y[state::X], y[state::Y], vec![count])
        })
        .collect()
}

/// What a drop records at each communication point: rotor.x, rotor.y and the contact counts.
fn drop_series(
    fmu: &Fmu,
    x: u32,
    y: u32,
    switches: &[u32],
    counts: &[u32],
) -> Vec<(f64, f64, Vec<i32>)> {
    let h = 1e-4;
    (0..400)
        .map(|k| {
            let t = k as f64 * h;
            if k == 100 {
                // t = 0.01 s: the AMBs are switched off through their inputs.
                assert_eq!(fmu.set_boolean(switches, &vec![false; switches.len()]), OK);
            }
            assert_eq!(fmu.do_step(t, h), OK, "{:#?}", fmu.log.take());
            let counts = counts.iter().map(|&c| fmu.integer(c)).collect();
            (fmu.real(x), fmu.real(y), counts)
        })
        .collect()
}

/// MODEL.md row 22 through the C ABI: with the symmetric reduction (the two-plane defaults:
/// z_A = -z_B, z_1 = -z_2, each AMB k/2, d/2 of the planar defaults, chi = 0; each bearing
/// set to kH/2 and kc/2), the regularised friction, the fixed race and gravity, the AMBs switched off through
/// their inputs at t = 0.01 s, the two-plane FMU's rotor.x, rotor.y over a 40 ms drop equal
/// the planar RotorAuxBearing FMU's to 1e-9 c at every communication point (1e-4 s), and
/// each bearing's contact count equals the planar contact.count at every point. Both at
/// solver.rtol = 1e-13 (the two integrations agree to their truncation error, not bit for
/// bit: models/rotor_two_bearings/tests/contacts.rs). Measured differences print with
/// `--nocapture`. The references: the planar `Simulation` in-process always, and the planar
/// FMU's library whenever it is in this target directory (as after `cargo build --workspace
/// --release`; the test prints whether it was).
#[test]
fn row_22_symmetric_drop_equals_the_planar_fmu() {
    // The planar Simulation in-process always; the planar FMU's library when it is there.
    let mut references = vec![("the planar Simulation", planar_simulation_drop())];
    match PLANAR.path() {
        Ok(path) if path.is_file() => {
            println!("planar library: {}", path.display());
            references.push(("the planar FMU", planar_fmu_drop()));
        }
        Ok(path) => println!("the planar library is missing: {}", path.display()),
        Err(why) => println!("the planar library is missing: {why}"),
    }
    let rotor = ROTOR.instantiate("rotor", false);
    assert_eq!(
        rotor.set_real(&[vr::GRAVITY, vr::SOLVER_RTOL], &[9.81, 1e-13]),
        OK
    );
    // Each bearing carries half the planar contact: kH/2 and kc/2 (2.4e9 and 1e7 planar).
    let halves = [
        vr::BEARING_A_KH,
        vr::BEARING_B_KH,
        vr::BEARING_A_KC,
        vr::BEARING_B_KC,
    ];
    assert_eq!(rotor.set_real(&halves, &[1.2e9, 1.2e9, 5e6, 5e6]), OK);
    rotor.initialize();
    let got = drop_series(
        &rotor,
        vr::ROTOR_X,
        vr::ROTOR_Y,
        &[vr::AMB_A_ACTIVE, vr::AMB_B_ACTIVE],
        &[vr::BEARING_A_COUNT, vr::BEARING_B_COUNT],
    );
    let c = 3e-4;
    for (name, expected) in &references {
        let mut worst = 0.0_f64;
        let mut count_mismatch = Vec::new();
        for (k, (a, b)) in got.iter().zip(expected).enumerate() {
            worst = worst.max((a.0 - b.0).abs().max((a.1 - b.1).abs()) / c);
            if a.2 != vec![b.2[0]; 2] {
                count_mismatch.push((k, a.clone(), b.clone()));
            }
        }
        let onsets = expected.last().unwrap().2[0];
        println!(
            "row 22 through the C ABI against {name}: {onsets} onsets in each, largest |dx|, \
             |dy| = {worst:.2e} c"
        );
        assert!(
            count_mismatch.is_empty(),
            "{name}: {:?}",
            &count_mismatch[..count_mismatch.len().min(5)]
        );
        assert!(onsets >= 2, "{name}: the drop must bounce: {onsets} onsets");
        assert!(worst <= 1e-9, "{name}: |dx|, |dy| = {worst:e} c");
    }
}

// ----- input interpolation and output derivatives -------------------------------------------

/// The tilted drop of tests/fmi3_abi.rs (gravity, both AMBs off, beta_y = 1e-3 rad) at
/// solver.rtol `rtol`, initialized.
fn tilted_drop(rtol: f64) -> Fmu {
    let fmu = ROTOR.instantiate("rotor", false);
    let reals = [vr::GRAVITY, vr::ROTOR_BETA_Y, vr::SOLVER_RTOL];
    assert_eq!(fmu.set_real(&reals, &[9.81, 1e-3, rtol]), OK);
    let switches = [vr::AMB_A_ACTIVE, vr::AMB_B_ACTIVE];
    assert_eq!(fmu.set_boolean(&switches, &[false, false]), OK);
    fmu.initialize();
    fmu
}

/// The Real outputs of the table with their names.
fn real_outputs() -> Vec<(u32, &'static str)> {
    use model_description::{BaseType, Causality};
    rotor_two_bearings::interface::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output && v.base_type == BaseType::Real)
        .map(|v| (v.value_reference, v.name))
        .collect()
}

/// fmi2GetRealOutputDerivatives (order 1) of every Real output, in contact with bearing A,
/// against the central difference (y(t + d) - y(t - d)) / 2d of the trajectory the FMU itself
/// integrates (d = 1e-7 s, solver.rtol 1e-12, no event in [t - d, t + d]): they agree to
/// 1e-6 of the larger of the rate and the output's scale over 1 ms (|y| / 1e-3 s), the sum of
/// the difference's truncation (omega d)^2 / 6 = 2e-7 at the contact's omega ~ 1e4 rad/s
/// and the trajectory's error over 2d. Nmax (a running maximum, recorded at steps and events)
/// is not a function of the point: its derivative is 0 by definition (docs/two-planes.md
/// section 8) and not compared.
#[test]
fn output_derivatives_are_the_central_differences_of_the_motion() {
    let fmu = tilted_drop(1e-12);
    let h = 1e-4;
    let mut t = 0.0;
    while fmu.real(vr::BEARING_A_N) < 10.0 {
        assert_eq!(fmu.do_step(t, h), OK);
        t += h;
        assert!(t < 0.03, "bearing A carries in the first 30 ms");
    }
    let outputs = real_outputs();
    let vrs: Vec<u32> = outputs.iter().map(|o| o.0).collect();
    let modes = |f: &Fmu| {
        let counts = [vr::BEARING_A_COUNT, vr::BEARING_B_COUNT];
        let flags = [vr::BEARING_A_ACTIVE, vr::BEARING_B_ACTIVE];
        (f.get_integer(&counts).1, f.get_boolean(&flags).1)
    };
    let d = 1e-7;
    let before = fmu.get_real(&vrs).1;
    let mode = modes(&fmu);
    assert_eq!(fmu.do_step(t, d), OK);
    let rates: Vec<f64> = vrs
        .iter()
        .map(|&v| {
            let (status, rate) = fmu.get_real_output_derivatives(v, 1);
            assert_eq!(status, OK, "{v}");
            rate
        })
        .collect();
    assert_eq!(fmu.do_step(t + d, d), OK);
    let after = fmu.get_real(&vrs).1;
    assert_eq!(modes(&fmu), mode, "no event inside [t - d, t + d]");
    let mut worst = (0.0, "");
    for (i, &(_, name)) in outputs.iter().enumerate() {
        if name.ends_with(".Nmax") {
            assert_eq!(rates[i], 0.0, "{name}");
            continue;
        }
        let central = (after[i] - before[i]) / (2.0 * d);
        let scale = central.abs().max(before[i].abs() / 1e-3);
        let error = (rates[i] - central).abs() / scale.max(f64::MIN_POSITIVE);
        if error > worst.0 {
            worst = (error, name);
        }
        assert!(
            error <= 1e-6,
            "{name}: {} vs central difference {central} ({error:e})",
            rates[i]
        );
    }
    eprintln!(
        "output derivatives: worst relative error {:e} ({})",
        worst.0, worst.1
    );
    // Order 2 is refused, naming the variable.
    assert_eq!(fmu.get_real_output_derivatives(vr::ROTOR_X, 2).0, ERROR);
}

/// A first derivative of drive.Omega (canInterpolateInputs) makes it the ramp
/// Omega(t) = Omega0 + Omega' (t - t_c) over the following steps: drive.Omega reads it to
/// 1e-12 relative and rotor.theta, theta' = Omega, follows Omega0 t + Omega' t^2 / 2 to
/// 1e-10 rad (DOP853 integrates a quadratic exactly: rounding only); fmi2SetReal makes it
/// constant again. The AMB force inputs are held (the physics has no force ramp): their
/// derivative is refused with fmi2Error and one message naming the variable, as is order 2.
#[test]
fn a_drive_omega_derivative_ramps_the_speed() {
    let fmu = ROTOR.instantiate("rotor", false);
    fmu.initialize();
    let (omega0, slope, h) = (857.0, 2.0e4, 1e-4);
    assert_eq!(
        fmu.set_real_input_derivatives(vr::DRIVE_OMEGA, 1, slope),
        OK
    );
    for k in 1..=20 {
        assert_eq!(fmu.do_step((k - 1) as f64 * h, h), OK);
        let t = k as f64 * h;
        let omega = fmu.real(vr::DRIVE_OMEGA);
        assert!(
            (omega - (omega0 + slope * t)).abs() <= 1e-12 * omega,
            "{omega} at {t}"
        );
        let theta = fmu.real(vr::ROTOR_THETA);
        let expected = omega0 * t + 0.5 * slope * t * t;
        assert!(
            (theta - expected).abs() <= 1e-10,
            "theta {theta} vs {expected}"
        );
    }
    let t1 = 20.0 * h;
    let theta1 = fmu.real(vr::ROTOR_THETA);
    assert_eq!(fmu.set_real(&[vr::DRIVE_OMEGA], &[900.0]), OK);
    assert_eq!(fmu.do_step(t1, h), OK);
    assert_eq!(fmu.real(vr::DRIVE_OMEGA), 900.0);
    assert!((fmu.real(vr::ROTOR_THETA) - theta1 - 900.0 * h).abs() <= 1e-10);
    assert_eq!(
        fmu.set_real_input_derivatives(vr::DRIVE_OMEGA, 2, 1.0),
        ERROR
    );
    fmu.expect_one(
        ERROR,
        &[
            "fmi2SetRealInputDerivatives",
            "drive.Omega",
            "first derivatives",
        ],
    );
    let fresh = ROTOR.instantiate("rotor", false);
    fresh.initialize();
    assert_eq!(
        fresh.set_real_input_derivatives(vr::AMB_A_FX, 1, 5.0),
        ERROR
    );
    fresh.expect_one(ERROR, &["fmi2SetRealInputDerivatives", "ambA.Fx", "held"]);
}
