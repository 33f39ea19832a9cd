//! The state machine: which function is legal in which state (Co-Simulation), reset,
//! fmi2CancelStep.

use super::*;

#[test]
fn every_function_outside_its_states_is_an_illegal_call_sequence() {
    call_every_function_in(&REACHABLE, Fmu::in_state, |fmu, spec, state, status| {
        if spec.allows(state) {
            return; // legal calls are specified by the other tests
        }
        let needles = ["illegal call sequence", spec.name, state.name()];
        fmu.expect_error(status, &needles);
        let after = if state == State::Fatal {
            State::Fatal
        } else {
            State::Error
        };
        assert_eq!(fmu.state(), after, "{} in {state}", spec.name);
    });
}

#[test]
fn the_state_table_follows_the_standard_for_co_simulation() {
    use State::*;
    assert_legal_states(
        &REACHABLE,
        &[
            (&state_machine::DO_STEP, &[StepComplete]),
            (&state_machine::CANCEL_STEP, &[]),
            (&state_machine::SETUP_EXPERIMENT, &[Instantiated]),
            (
                &state_machine::EXIT_INITIALIZATION_MODE,
                &[InitializationMode],
            ),
            (&state_machine::TERMINATE, &[StepComplete, StepFailed]),
            (&state_machine::FREE_INSTANCE, &REACHABLE),
            (&state_machine::RESET, &REACHABLE[..6]),
            (
                &state_machine::SET_REAL,
                &[Instantiated, InitializationMode, StepComplete],
            ),
            (
                &state_machine::GET_REAL,
                &[
                    InitializationMode,
                    StepComplete,
                    StepFailed,
                    Terminated,
                    Error,
                ],
            ),
        ],
    );
}

#[test]
fn reset_from_every_state_but_fatal_restores_the_start_values() {
    for state in REACHABLE {
        let fmu = Fmu::in_state(state);
        if state == State::Fatal {
            fmu.expect_error(
                fmu.reset(),
                &["fmi2Reset", "illegal call sequence", "Fatal"],
            );
            continue;
        }
        if matches!(
            state,
            State::Instantiated | State::InitializationMode | State::StepComplete
        ) {
            fmu.expect_ok(fmu.set_real(FORCE, 4.0));
        }
        fmu.expect_ok(fmu.reset());
        assert_eq!(fmu.state(), State::Instantiated, "reset from {state}");
        // A whole run from the start values, with the start time of a new experiment.
        fmu.expect_ok(fmu.setup(None, 0.0, Some(0.2)));
        fmu.init();
        assert_eq!(fmu.real(FORCE), 0.0);
        assert_eq!(fmu.real(X), 1.0);
        assert_eq!(fmu.integer(FAILURE_MODE), 0);
        fmu.expect_ok(fmu.step(0.0, 0.1));
        fmu.expect_ok(fmu.step(0.1, 0.1));
        assert_eq!(fmu.integer(STEPS), 2);
    }
}

#[test]
fn cancel_step_is_never_legal_without_asynchronous_steps() {
    let fmu = Fmu::in_state(State::StepComplete);
    let status = unsafe { ffi::cancel_step::<M>(fmu.c) };
    fmu.expect_error(
        status,
        &[
            "fmi2CancelStep",
            "illegal call sequence",
            "StepComplete",
            "allowed in: StepInProgress",
        ],
    );
}
