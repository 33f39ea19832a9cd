//! fmi2DoStep and the status inquiries: discarded, failed and terminating steps, the
//! communication-point rules.

use super::*;

#[test]
fn a_discarded_step_reports_the_last_successful_time() {
    let fmu = Fmu::failing(1, 0.25);
    fmu.expect_ok(fmu.step(0.0, 0.1));
    fmu.expect_ok(fmu.step(0.1, 0.1));
    let status = fmu.step(0.2, 0.1);
    fmu.expect_one(
        status,
        DISCARD,
        &[
            "fmi2DoStep",
            "0.2",
            "0.30000000000000004",
            "0.25",
            "gave up",
        ],
    );
    assert_eq!(fmu.state(), State::StepFailed);
    assert_eq!(fmu.last_successful_time(), (OK, 0.25));
    assert_eq!(fmu.terminated(), (OK, false));
    let mut status = OK;
    fmu.expect_ok(unsafe {
        ffi::get_status::<M>(fmu.c, fmi2StatusKind_fmi2DoStepStatus, &mut status)
    });
    assert_eq!(status, DISCARD);
    assert_eq!(fmu.integer(STEPS), 2);
    fmu.real(X); // outputs stay readable
    fmu.expect_error(
        fmu.step(0.25, 0.05),
        &["fmi2DoStep", "illegal call sequence", "StepFailed"],
    );

    let fmu = Fmu::in_state(State::StepFailed);
    fmu.expect_ok(fmu.terminate());
}

#[test]
fn a_model_requesting_termination_sets_fmi2_terminated() {
    let fmu = Fmu::failing(2, 0.15);
    fmu.expect_ok(fmu.step(0.0, 0.1));
    fmu.expect_one(
        fmu.step(0.1, 0.1),
        DISCARD,
        &["requested termination", "reached its end"],
    );
    assert_eq!(fmu.terminated(), (OK, true));
    assert_eq!(fmu.last_successful_time(), (OK, 0.15));
    fmu.expect_ok(fmu.terminate());
}

#[test]
fn a_model_error_in_a_step_is_an_error() {
    let fmu = Fmu::failing(3, 0.05);
    fmu.expect_error(
        fmu.step(0.0, 0.1),
        &["fmi2DoStep", "failed", "the toy is broken"],
    );
    assert_eq!(fmu.state(), State::Error);
    let mut status = OK;
    fmu.expect_ok(unsafe {
        ffi::get_status::<M>(fmu.c, fmi2StatusKind_fmi2DoStepStatus, &mut status)
    });
    assert_eq!(status, ERROR);
}

#[test]
fn a_step_must_start_at_the_end_of_the_previous_one() {
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_ok(fmu.step(0.0, 0.1));
    fmu.expect_error(
        fmu.step(0.2, 0.1),
        &["fmi2DoStep", "currentCommunicationPoint = 0.2", "t = 0.1"],
    );
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_ok(fmu.step(0.0, 0.1));
    fmu.expect_error(fmu.step(0.0, 0.1), &["currentCommunicationPoint = 0.0"]);
    // Round-off of the importer's time is tolerated, and the importer's time is adopted.
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_ok(fmu.step(0.0, 0.1));
    fmu.expect_ok(fmu.step(0.1 + 1e-13, 0.1));
    assert_eq!(fmu.last_successful_time(), (OK, 0.1 + 1e-13 + 0.1));
}

#[test]
fn a_step_never_goes_past_the_stop_time() {
    let fmu = Fmu::new("toy", true);
    fmu.expect_ok(fmu.setup(None, 0.0, Some(0.5)));
    fmu.init();
    fmu.expect_error(
        fmu.step(0.0, 0.6),
        &["fmi2DoStep", "ends at 0.6", "stopTime = 0.5"],
    );
    let fmu = Fmu::new("toy", true);
    fmu.expect_ok(fmu.setup(None, 0.0, Some(0.5)));
    fmu.init();
    fmu.expect_ok(fmu.step(0.0, 0.5 + 1e-12)); // round-off: clamped to the stop time
    assert_eq!(fmu.last_successful_time(), (OK, 0.5));
    fmu.expect_error(fmu.step(0.5, 0.1), &["stopTime = 0.5"]);
}

#[test]
fn the_step_size_must_be_positive() {
    for (h, shown) in [
        (0.0, "= 0.0"),
        (-0.1, "= -0.1"),
        (f64::NAN, "= NaN"),
        (f64::INFINITY, "= inf"),
    ] {
        let fmu = Fmu::in_state(State::StepComplete);
        fmu.expect_error(
            fmu.step(0.0, h),
            &["fmi2DoStep", "communicationStepSize", shown, "> 0"],
        );
    }
}

#[test]
fn status_inquiries_answer_or_discard() {
    let fmu = Fmu::in_state(State::StepComplete);
    let mut integer = 0;
    let status = unsafe {
        ffi::get_integer_status::<M>(fmu.c, fmi2StatusKind_fmi2DoStepStatus, &mut integer)
    };
    fmu.expect_one(
        status,
        DISCARD,
        &["fmi2GetIntegerStatus", "fmi2DoStepStatus", "fmi2GetStatus"],
    );
    let mut real = 0.0;
    let status =
        unsafe { ffi::get_real_status::<M>(fmu.c, fmi2StatusKind_fmi2Terminated, &mut real) };
    fmu.expect_one(
        status,
        DISCARD,
        &[
            "fmi2GetRealStatus",
            "fmi2Terminated",
            "fmi2GetBooleanStatus",
        ],
    );
    let mut text: fmi2String = ptr::null();
    fmu.expect_ok(unsafe {
        ffi::get_string_status::<M>(fmu.c, fmi2StatusKind_fmi2PendingStatus, &mut text)
    });
    assert!(unsafe { CStr::from_ptr(text) }
        .to_str()
        .unwrap()
        .contains("no asynchronous step"));
    assert_eq!(
        fmu.state(),
        State::StepComplete,
        "a discarded inquiry changes no state"
    );
    let status = unsafe { ffi::get_boolean_status::<M>(fmu.c, 99, &mut integer) };
    fmu.expect_error(
        status,
        &["fmi2GetBooleanStatus", "s = 99 is not an fmi2StatusKind"],
    );
}
