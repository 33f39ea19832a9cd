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
