//! The real AmbController FMU through its C ABI: the cdylib that cargo builds next to this
//! test is loaded with `dlopen` (fmi_harness), every `fmi2*` function is resolved by its C
//! name, and the Co-Simulation-only contract is checked (docs/fmi-conformance.md).
//!
//! Run with `cargo test --release -p amb_controller_fmu` (the library must exist: `cargo test`
//! builds it together with this test).

use std::collections::BTreeSet;
use std::ffi::CStr;
use std::ptr;

use amb_controller::interface::vr;
use fmi_harness::fmi2::*;

/// The AmbController FMU: the cdylib of this package.
const CONTROLLER: FmuLibrary = FmuLibrary::new("amb_controller_fmu", amb_controller::GUID);

/// The functions of an FMI 2.0 Co-Simulation FMU: the 25 common functions (fmi2GetTypesPlatform,
/// fmi2GetVersion, fmi2SetDebugLogging, fmi2Instantiate, fmi2FreeInstance,
/// fmi2SetupExperiment, fmi2Enter/ExitInitializationMode, fmi2Terminate, fmi2Reset, the eight
/// fmi2Get/Set{Real,Integer,Boolean,String}, the six FMU-state functions and
/// fmi2GetDirectionalDerivative) and the 9 Co-Simulation functions
/// (fmi2SetRealInputDerivatives, fmi2GetRealOutputDerivatives, fmi2DoStep, fmi2CancelStep and
/// the five fmi2Get*Status): 34, and none of the 10 Model Exchange functions.
fn expected_symbols() -> BTreeSet<&'static str> {
    let groups = [Group::Common, Group::CoSimulation];
    groups.into_iter().flat_map(symbols).collect()
}

/// With the rotor's `the_dynamic_symbol_table_exports_only_fmi_functions`
/// (fmu/rotor_aux_bearing/tests/fmi2_abi.rs), this is what proves that `cargo build
/// --workspace --release` builds both FMU libraries with exactly their standard exports: the
/// FMI 2.0 Co-Simulation functions and every function of the FMI 3.0 header (all of them,
/// Model Exchange included: FMI 3.0 importers resolve every symbol; tests/fmi3_abi.rs).
#[test]
fn the_dynamic_symbol_table_exports_only_fmi_functions() {
    assert_eq!(expected_symbols().len(), 34);
    assert_eq!(symbols(Group::ModelExchange).len(), 10);
    fmi_harness::assert_exports_fmi2_and_all_of_fmi3(
        &CONTROLLER.path().unwrap(),
        expected_symbols(),
        34,
    );
}

#[test]
fn every_co_simulation_function_resolves_and_no_model_exchange_one() {
    CONTROLLER.assert_co_simulation_only();
}

/// fmi2Instantiate with `fmu_type` and `guid`, logging into `recorder`; the component.
fn try_instantiate(recorder: &Recorder, fmu_type: fmi2Type, guid: &CStr) -> fmi2Component {
    let functions = recorder.callbacks();
    unsafe {
        (CONTROLLER.api().instantiate.unwrap())(
            c"controller".as_ptr(),
            fmu_type,
            guid.as_ptr(),
            ptr::null(),
            &functions,
            0,
            0,
        )
    }
}

#[test]
fn instantiate_with_the_controllers_guid_works_and_another_guid_is_refused() {
    let fmu = CONTROLLER.instantiate("controller", false);
    fmu.free();

    let recorder = Recorder::default();
    let wrong = c"{00000000-0000-0000-0000-000000000000}";
    let c = try_instantiate(&recorder, fmi2Type_fmi2CoSimulation, wrong);
    assert!(c.is_null());
    recorder.expect_one(ERROR, &["fmi2Instantiate", "fmuGUID", amb_controller::GUID]);
}

#[test]
fn a_model_exchange_instantiate_is_refused_with_one_message() {
    let recorder = Recorder::default();
    let c = try_instantiate(&recorder, fmi2Type_fmi2ModelExchange, &CONTROLLER.guid());
    assert!(c.is_null());
    let r = recorder.expect_one(
        ERROR,
        &["fmi2Instantiate", "fmi2ModelExchange", "Co-Simulation only"],
    );
    assert_eq!(r.instance, "controller");
}

#[test]
fn one_do_step_works_and_commands_a_restoring_force() {
    let fmu = CONTROLLER.instantiate("controller", false);
    fmu.initialize();
    // The shaft off-centre in +x: the bearing pulls it back (a force towards -x).
    assert_eq!(fmu.set_real(&[vr::SENSOR_X], &[1.0e-5]), OK);
    assert_eq!(fmu.do_step(0.0, 1.0e-4), OK, "{:#?}", fmu.log.take());
    fmu.log.expect_silent();
    let (status, time) = fmu.real_status(fmi2StatusKind_fmi2LastSuccessfulTime);
    assert_eq!(status, OK);
    assert_eq!(time, 1.0e-4);
    let fx = fmu.real(vr::AMB_FX);
    assert!(fx.is_finite() && fx < 0.0, "AMB force x = {fx}");
    assert_eq!(fmu.terminate(), OK);
}

/// An initialized instance with `sensor.Omega` = 7 rad/s set.
fn with_spin_speed() -> Fmu {
    let fmu = CONTROLLER.instantiate("controller", false);
    fmu.initialize();
    assert_eq!(fmu.set_real(&[vr::SENSOR_OMEGA], &[7.0]), OK);
    fmu
}

/// A non-finite measurement of any sensor input is refused with fmi2Error and exactly one
/// message naming the function, the variable with its value reference and the value, and the
/// controller never sees it (the glue checks it: docs/fmi-conformance.md).
#[test]
fn non_finite_sensor_inputs_are_errors_naming_function_variable_and_value() {
    assert_non_finite_refused(
        with_spin_speed,
        vr::SENSOR_OMEGA,
        "'sensor.Omega' (vr 3)",
        7.0,
    );
    assert_non_finite_refused(with_spin_speed, vr::SENSOR_X, "'sensor.x' (vr 1)", 0.0);
}

/// A refused drive parameter names itself and its value once.
#[test]
fn a_negative_drive_gain_is_an_error_naming_it() {
    let fmu = with_spin_speed();
    assert_eq!(fmu.set_real(&[vr::DRIVE_KP], &[-1.0]), ERROR);
    fmu.expect_one(
        ERROR,
        &[
            "fmi2SetReal",
            "'drive.kp' (vr 124)",
            "drive.kp = -1 must be >= 0",
        ],
    );
}

/// Through the C ABI: after one step of 1e-4 s with the command still 0 (the ramp starts at
/// 0.1 s) and sensor.Omega = 100 rad/s, drive.torque = kp (0 − 100) + ki (−100 · 1e-4)
/// = −4 − 0.004 N m (round-off: 1e-15); an FMU state taken then, serialized and deserialized,
/// continues bit for bit like the original; from tFail on the torque is exactly 0.
#[test]
fn drive_torque_and_its_state_round_trip_through_the_c_abi() {
    let fmu = CONTROLLER.instantiate("controller", false);
    fmu.initialize();
    assert_eq!(fmu.set_real(&[vr::SENSOR_OMEGA], &[100.0]), OK);
    assert_eq!(fmu.do_step(0.0, 1e-4), OK);
    let torque = fmu.real(vr::DRIVE_TORQUE);
    assert!((torque - (-4.004)).abs() < 1e-15, "{torque}");

    let mut state = fmu.new_state();
    let bytes = fmu.serialize(state);
    let mut restored = fmu.deserialize(&bytes);
    let run = |fmu: &Fmu| -> Vec<u64> {
        (1..20)
            .flat_map(|k| {
                let t = k as f64 * 1e-4;
                assert_eq!(fmu.set_real(&[vr::SENSOR_OMEGA], &[100.0 - k as f64]), OK);
                assert_eq!(fmu.do_step(t, 1e-4), OK);
                [
                    fmu.real(vr::DRIVE_TORQUE).to_bits(),
                    fmu.real(vr::AMB_FX).to_bits(),
                ]
            })
            .collect()
    };
    let original = run(&fmu);
    assert_eq!(fmu.set_state(restored), OK);
    assert_eq!(run(&fmu), original);
    fmu.log.expect_silent();

    // Power loss at the next communication point.
    assert_eq!(fmu.set_real(&[vr::T_FAIL], &[2.1e-3]), OK);
    assert_ne!(fmu.real(vr::DRIVE_TORQUE), 0.0);
    assert_eq!(fmu.do_step(2.0e-3, 1e-4), OK);
    assert_eq!(fmu.real(vr::DRIVE_TORQUE).to_bits(), 0.0f64.to_bits());
    assert!(!fmu.boolean(vr::POWERED) && !fmu.boolean(vr::DRIVE_SATURATED));
    assert_eq!(fmu.free_state(&mut state), OK);
    assert_eq!(fmu.free_state(&mut restored), OK);
}
