//! Getting and setting values: value references, the setting rules (causality,
//! variability, initial), checked arguments and NULL pointers.

use super::*;

#[test]
fn unknown_value_references_are_errors_naming_them() {
    let fmu = Fmu::in_state(State::StepComplete);
    let (status, _) = fmu.get_real(42);
    fmu.expect_error(
        status,
        &["fmi2GetReal", "unknown value reference 42", "Real"],
    );

    // Value references are per type: Integer 3 does not exist, Real 3 is 'x'.
    let fmu = Fmu::in_state(State::StepComplete);
    let mut value = 0;
    let status = unsafe { ffi::get_integer::<M>(fmu.c, &X, 1, &mut value) };
    fmu.expect_error(
        status,
        &["fmi2GetInteger", "value reference 3", "Real variable 'x'"],
    );

    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_error(
        fmu.set_real(77, 1.0),
        &["fmi2SetReal", "unknown value reference 77"],
    );

    // No String variables: nvr = 0 is fine, any value reference is unknown.
    let fmu = Fmu::in_state(State::StepComplete);
    let mut string: fmi2String = ptr::null();
    fmu.expect_ok(unsafe { ffi::get_string::<M>(fmu.c, ptr::null(), 0, ptr::null_mut()) });
    let status = unsafe { ffi::get_string::<M>(fmu.c, &FORCE, 1, &mut string) };
    fmu.expect_error(status, &["fmi2GetString", "no String variable"]);
    let fmu = Fmu::in_state(State::Instantiated);
    let text = c"text".as_ptr();
    let status = unsafe { ffi::set_string::<M>(fmu.c, &FORCE, 1, &text) };
    fmu.expect_error(
        status,
        &[
            "fmi2SetString",
            "unknown value reference 0",
            "no String variable",
        ],
    );
}

#[test]
fn a_multi_value_get_and_set_works_on_all_elements() {
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_ok(fmu.set_reals(&[FORCE, DAMPING], &[3.0, 0.25]));
    let vrs = [DAMPING, FORCE, X, GRAVITY];
    let mut values = [0.0; 4];
    fmu.expect_ok(unsafe { ffi::get_real::<M>(fmu.c, vrs.as_ptr(), 4, values.as_mut_ptr()) });
    assert_eq!(values, [0.25, 3.0, 1.0, 9.81]);
    // Nothing is applied when one element is refused.
    let status = fmu.set_reals(&[FORCE, MASS], &[5.0, 2.0]);
    fmu.expect_error(status, &["'m' (vr 1)", "fixed parameter"]);
    assert_eq!(
        unsafe { Instance::<M>::from_component(fmu.c) }
            .unwrap()
            .model
            .force,
        3.0
    );
}

#[test]
fn non_finite_reals_are_errors_naming_variable_and_value() {
    for (value, shown) in crate::test_support::NON_FINITE {
        let fmu = Fmu::in_state(State::StepComplete);
        let status = fmu.set_real(FORCE, value);
        fmu.expect_error(
            status,
            &[
                "fmi2SetReal",
                "'force' (vr 0)",
                &format!("= {shown}"),
                "finite",
            ],
        );
        assert_eq!(fmu.state(), State::Error);
        assert_eq!(fmu.real(FORCE), 0.0, "the model never saw the value");
    }
}

#[test]
fn setting_rules_follow_causality_variability_and_initial() {
    use State::*;
    // (variable, settable in Instantiated, InitializationMode, StepComplete, message if not)
    let rules: [(u32, [bool; 3], &str); 7] = [
        (FORCE, [true, true, true], ""),
        (MASS, [true, true, false], "fixed parameter"),
        (DAMPING, [true, true, true], ""),
        (X, [true, true, false], "only inputs and tunable parameters"),
        (V, [false, false, false], "calculated by the FMU"),
        (
            GUESS,
            [true, false, false],
            "only inputs and tunable parameters",
        ),
        (GRAVITY, [false, false, false], "constant"),
    ];
    for (vr, settable, why) in rules {
        for (state, allowed) in [Instantiated, InitializationMode, StepComplete]
            .into_iter()
            .zip(settable)
        {
            let fmu = Fmu::in_state(state);
            let status = fmu.set_real(vr, 0.75);
            let name = VARIABLES
                .iter()
                .find(|v| v.value_reference == vr && v.base_type == R)
                .unwrap()
                .name;
            if allowed {
                fmu.expect_ok(status);
                assert_eq!(fmu.state(), state);
            } else if state == StepComplete && vr == MASS {
                fmu.expect_error(
                    status,
                    &[
                        "fmi2SetReal",
                        "'m' (vr 1)",
                        "fixed parameter",
                        "before fmi2ExitInitializationMode",
                    ],
                );
            } else if state == InitializationMode && vr == GUESS {
                fmu.expect_error(
                    status,
                    &["'guess' (vr 6)", "before fmi2EnterInitializationMode"],
                );
            } else {
                fmu.expect_error(
                    status,
                    &["fmi2SetReal", &format!("'{name}' (vr {vr})"), why],
                );
            }
        }
    }
    // Integer and Boolean: the tunable parameter and the input can be set after initialization,
    // the calculated output never.
    let fmu = Fmu::in_state(StepComplete);
    fmu.expect_ok(fmu.set_integer(FAILURE_MODE, 0));
    fmu.expect_ok(fmu.set_boolean(DAMPING_ON, false));
    assert!(!fmu.boolean(DAMPING_ON));
    fmu.expect_error(
        fmu.set_integer(STEPS, 3),
        &["fmi2SetInteger", "'steps' (vr 0)", "calculated"],
    );
}

#[test]
fn a_value_the_model_refuses_is_an_error_with_its_reason() {
    let fmu = Fmu::in_state(State::StepComplete);
    let status = fmu.set_real(DAMPING, -1.0);
    fmu.expect_error(
        status,
        &["fmi2SetReal", "'d' (vr 2) = -1.0", "must be >= 0"],
    );
}

#[test]
fn exit_initialization_reports_an_invalid_parameter() {
    let fmu = Fmu::in_state(State::Instantiated);
    fmu.expect_ok(fmu.set_real(MASS, -2.0));
    fmu.expect_ok(fmu.enter());
    fmu.expect_error(
        fmu.exit(),
        &[
            "fmi2ExitInitializationMode",
            "parameter 'm' = -2.0 must be > 0",
        ],
    );
    assert_eq!(fmu.state(), State::Error);
}

/// The experiment checks `fmi2SetupExperiment` and `fmi3EnterInitializationMode` share, with
/// their exact texts (FMI 2.0.4 §2.1.6: a tolerance > 0, stopTime not before startTime).
#[test]
fn the_shared_experiment_check_names_the_bad_setting_and_its_value() {
    use fmi_core::setting::check_experiment;
    assert_eq!(check_experiment(Some(1e-6), 0.0, Some(1.0)), Ok(()));
    assert_eq!(check_experiment(None, 1.0, Some(1.0)), Ok(()));
    assert_eq!(
        check_experiment(Some(0.0), 0.0, None),
        Err("tolerance = 0.0: must be finite and > 0".to_owned())
    );
    assert_eq!(
        check_experiment(Some(f64::INFINITY), 0.0, None),
        Err("tolerance = inf: must be finite and > 0".to_owned())
    );
    assert_eq!(
        check_experiment(None, f64::NAN, None),
        Err("startTime = NaN: must be finite".to_owned())
    );
    assert_eq!(
        check_experiment(None, 2.0, Some(1.0)),
        Err("stopTime = 1.0: must be finite and not before startTime = 2.0".to_owned())
    );
    assert_eq!(
        check_experiment(None, 0.0, Some(f64::NAN)),
        Err("stopTime = NaN: must be finite and not before startTime = 0.0".to_owned())
    );
}

#[test]
fn setup_experiment_checks_its_arguments() {
    let fmu = Fmu::new("toy", true);
    fmu.expect_error(
        fmu.setup(Some(-1e-6), 0.0, None),
        &["fmi2SetupExperiment", "tolerance = -1e-6"],
    );
    let fmu = Fmu::new("toy", true);
    fmu.expect_error(
        fmu.setup(None, 2.0, Some(1.0)),
        &["stopTime = 1.0", "startTime = 2.0"],
    );
    let fmu = Fmu::new("toy", true);
    fmu.expect_error(fmu.setup(None, f64::NAN, None), &["startTime = NaN"]);
    // A start time other than 0 is where the first step must begin.
    let fmu = Fmu::new("toy", true);
    fmu.expect_ok(fmu.setup(None, 10.0, Some(11.0)));
    fmu.init();
    fmu.expect_error(
        fmu.step(0.0, 0.5),
        &["currentCommunicationPoint = 0.0", "t = 10.0"],
    );
    let fmu = Fmu::new("toy", true);
    fmu.expect_ok(fmu.setup(None, 10.0, Some(11.0)));
    fmu.init();
    fmu.expect_ok(fmu.step(10.0, 0.5));
    assert_eq!(fmu.last_successful_time(), (OK, 10.5));
}

#[test]
fn null_pointers_are_errors_naming_the_argument() {
    // NULL component: nothing to log to, just fmi2Error (and FreeInstance does nothing).
    for &spec in state_machine::ALL_SPECS {
        if spec.name != "fmi2FreeInstance" {
            assert_eq!(invoke(ptr::null_mut(), spec.name), ERROR, "{}", spec.name);
        }
    }
    unsafe { ffi::free_instance::<M>(ptr::null_mut()) };

    let fmu = Fmu::in_state(State::StepComplete);
    let mut value = 0.0;
    let status = unsafe { ffi::get_real::<M>(fmu.c, ptr::null(), 1, &mut value) };
    fmu.expect_error(status, &["fmi2GetReal", "argument vr is NULL", "nvr = 1"]);

    let fmu = Fmu::in_state(State::StepComplete);
    let status = unsafe { ffi::get_real::<M>(fmu.c, &X, 1, ptr::null_mut()) };
    fmu.expect_error(status, &["fmi2GetReal", "argument value is NULL"]);

    let fmu = Fmu::in_state(State::StepComplete);
    let status = unsafe { ffi::set_boolean::<M>(fmu.c, &DAMPING_ON, 1, ptr::null()) };
    fmu.expect_error(status, &["fmi2SetBoolean", "argument value is NULL"]);

    // nvr = 0 with NULL arrays is fine.
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_ok(unsafe { ffi::get_real::<M>(fmu.c, ptr::null(), 0, ptr::null_mut()) });
    fmu.expect_ok(unsafe { ffi::set_real::<M>(fmu.c, ptr::null(), 0, ptr::null()) });
    fmu.expect_ok(unsafe { ffi::get_integer::<M>(fmu.c, ptr::null(), 0, ptr::null_mut()) });
    fmu.expect_ok(unsafe { ffi::set_boolean::<M>(fmu.c, ptr::null(), 0, ptr::null()) });

    let fmu = Fmu::in_state(State::StepComplete);
    let status = unsafe { ffi::set_debug_logging::<M>(fmu.c, 1, 2, ptr::null()) };
    fmu.expect_error(
        status,
        &[
            "fmi2SetDebugLogging",
            "argument categories is NULL",
            "nCategories = 2",
        ],
    );
    let fmu = Fmu::in_state(State::StepComplete);
    let categories = [c"logEvents".as_ptr(), ptr::null()];
    let status = unsafe { ffi::set_debug_logging::<M>(fmu.c, 1, 2, categories.as_ptr()) };
    fmu.expect_error(status, &["categories[1] is NULL"]);

    type StatusGetter = fn(fmi2Component) -> fmi2Status;
    let status_getters: [(&str, StatusGetter); 5] = [
        ("fmi2GetStatus", |c| unsafe {
            ffi::get_status::<M>(c, 0, ptr::null_mut())
        }),
        ("fmi2GetRealStatus", |c| unsafe {
            ffi::get_real_status::<M>(c, 2, ptr::null_mut())
        }),
        ("fmi2GetIntegerStatus", |c| unsafe {
            ffi::get_integer_status::<M>(c, 0, ptr::null_mut())
        }),
        ("fmi2GetBooleanStatus", |c| unsafe {
            ffi::get_boolean_status::<M>(c, 3, ptr::null_mut())
        }),
        ("fmi2GetStringStatus", |c| unsafe {
            ffi::get_string_status::<M>(c, 1, ptr::null_mut())
        }),
    ];
    for (name, call) in status_getters {
        let fmu = Fmu::in_state(State::StepComplete);
        fmu.expect_error(call(fmu.c), &[name, "argument value is NULL"]);
    }

    let fmu = Fmu::in_state(State::StepComplete);
    let status = unsafe { ffi::get_fmu_state::<M>(fmu.c, ptr::null_mut()) };
    fmu.expect_error(status, &["fmi2GetFMUstate", "argument FMUstate is NULL"]);
    let fmu = Fmu::in_state(State::StepComplete);
    let status = unsafe { ffi::set_fmu_state::<M>(fmu.c, ptr::null_mut()) };
    fmu.expect_error(status, &["fmi2SetFMUstate", "argument FMUstate is NULL"]);
    let fmu = Fmu::in_state(State::StepComplete);
    let status = unsafe { ffi::free_fmu_state::<M>(fmu.c, ptr::null_mut()) };
    fmu.expect_error(status, &["fmi2FreeFMUstate", "argument FMUstate is NULL"]);
    let fmu = Fmu::in_state(State::StepComplete);
    let status =
        unsafe { ffi::serialized_fmu_state_size::<M>(fmu.c, ptr::null_mut(), ptr::null_mut()) };
    fmu.expect_error(
        status,
        &["fmi2SerializedFMUstateSize", "argument size is NULL"],
    );
    let fmu = Fmu::in_state(State::StepComplete);
    let status =
        unsafe { ffi::serialize_fmu_state::<M>(fmu.c, ptr::null_mut(), ptr::null_mut(), 4) };
    fmu.expect_error(
        status,
        &[
            "fmi2SerializeFMUstate",
            "argument serializedState is NULL",
            "size = 4",
        ],
    );
}

#[test]
fn a_parameter_without_an_initial_attribute_is_settable_before_initialization() {
    // FMI 2.0 §2.2.7: an omitted `initial` of a parameter means "exact", so it may be set in
    // Instantiated and in InitializationMode, and (fixed) not after.
    let parameter = Variable {
        name: "clearance",
        value_reference: 105,
        base_type: R,
        causality: Parameter,
        variability: Fixed,
        initial: Unset,
        start: Some(3e-4),
        unit: Some("m"),
        min: None,
        max: None,
        nominal: None,
        description: "radial clearance",
        dependencies: Dependencies::All,
    };
    use crate::instance::check_settable;
    assert_eq!(check_settable(&parameter, State::Instantiated), Ok(()));
    assert_eq!(
        check_settable(&parameter, State::InitializationMode),
        Ok(())
    );
    let err = check_settable(&parameter, State::StepComplete).unwrap_err();
    assert!(
        err.contains("clearance") && err.contains("fixed parameter"),
        "{err}"
    );
}
