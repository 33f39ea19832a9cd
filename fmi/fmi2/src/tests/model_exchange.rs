//! Model Exchange: its state table, the vector functions, events and an importer's
//! integration loop.

use super::*;

impl Fmu {
    /// A fresh Model Exchange instance driven into `state` with an empty log.
    pub(super) fn in_me_state(state: State) -> Fmu {
        let fmu = Fmu::new_as("toy-me", true, Interface::ModelExchange);
        if !fmu.reach_shared_state(state) {
            match state {
                State::EventMode => fmu.init(),
                State::ContinuousTimeMode => {
                    fmu.init();
                    fmu.expect_ok(unsafe { ffi::enter_continuous_time_mode::<M>(fmu.c) });
                }
                other => panic!("{other} is not reachable in Model Exchange"),
            }
        }
        fmu.settled_in(state)
    }

    pub(super) fn new_discrete_states(&self) -> (fmi2Status, fmi2EventInfo) {
        let mut info = fmi2EventInfo {
            newDiscreteStatesNeeded: -1,
            terminateSimulation: -1,
            nominalsOfContinuousStatesChanged: -1,
            valuesOfContinuousStatesChanged: -1,
            nextEventTimeDefined: -1,
            nextEventTime: f64::NAN,
        };
        let status = unsafe { ffi::new_discrete_states::<M>(self.c, &mut info) };
        (status, info)
    }

    /// The event iteration of an importer: fmi2NewDiscreteStates until no more is needed.
    pub(super) fn event_iteration(&self) -> usize {
        for iterations in 1..10 {
            let (status, info) = self.new_discrete_states();
            assert_eq!(status, OK); // the caller takes the messages
            assert_eq!(info.terminateSimulation, 0);
            assert_eq!(info.valuesOfContinuousStatesChanged, 0);
            assert_eq!(info.nextEventTimeDefined, 0);
            if info.newDiscreteStatesNeeded == 0 {
                return iterations;
            }
        }
        panic!("the event iteration does not converge");
    }

    pub(super) fn set_states(&self, x: &[f64]) -> fmi2Status {
        unsafe { ffi::set_continuous_states::<M>(self.c, x.as_ptr(), x.len()) }
    }
    pub(super) fn derivatives(&self) -> [f64; 2] {
        let mut dx = [f64::NAN; 2];
        self.expect_ok(unsafe { ffi::get_derivatives::<M>(self.c, dx.as_mut_ptr(), 2) });
        dx
    }
    pub(super) fn indicator(&self) -> f64 {
        let mut z = f64::NAN;
        self.expect_ok(unsafe { ffi::get_event_indicators::<M>(self.c, &mut z, 1) });
        z
    }
    pub(super) fn states(&self) -> [f64; 2] {
        let mut x = [f64::NAN; 2];
        self.expect_ok(unsafe { ffi::get_continuous_states::<M>(self.c, x.as_mut_ptr(), 2) });
        x
    }
    pub(super) fn set_time(&self, t: f64) -> fmi2Status {
        unsafe { ffi::set_time::<M>(self.c, t) }
    }
}

const ME_REACHABLE: [State; 6] = [
    State::Instantiated,
    State::InitializationMode,
    State::EventMode,
    State::ContinuousTimeMode,
    State::Terminated,
    State::Error,
];

#[test]
fn the_state_table_follows_the_standard_for_model_exchange() {
    use State::*;
    let expected: [(&state_machine::FnSpec, &[State]); 11] = [
        (
            &state_machine::EXIT_INITIALIZATION_MODE,
            &[InitializationMode],
        ),
        (&state_machine::SET_TIME, &[EventMode, ContinuousTimeMode]),
        (&state_machine::SET_CONTINUOUS_STATES, &[ContinuousTimeMode]),
        (
            &state_machine::ENTER_EVENT_MODE,
            &[EventMode, ContinuousTimeMode],
        ),
        (&state_machine::NEW_DISCRETE_STATES, &[EventMode]),
        (&state_machine::ENTER_CONTINUOUS_TIME_MODE, &[EventMode]),
        (
            &state_machine::COMPLETED_INTEGRATOR_STEP,
            &[ContinuousTimeMode],
        ),
        (
            &state_machine::GET_DERIVATIVES,
            &[EventMode, ContinuousTimeMode, Terminated, Error],
        ),
        (
            &state_machine::GET_EVENT_INDICATORS,
            &[
                InitializationMode,
                EventMode,
                ContinuousTimeMode,
                Terminated,
                Error,
            ],
        ),
        (
            &state_machine::GET_NOMINALS_OF_CONTINUOUS_STATES,
            &[
                Instantiated,
                EventMode,
                ContinuousTimeMode,
                Terminated,
                Error,
            ],
        ),
        (&state_machine::TERMINATE, &[EventMode, ContinuousTimeMode]),
    ];
    assert_legal_states(&ME_REACHABLE, &expected);
}

#[test]
fn every_function_outside_its_states_or_interface_is_an_illegal_call_sequence_in_me() {
    call_every_function_in(
        &ME_REACHABLE,
        Fmu::in_me_state,
        |fmu, spec, state, status| {
            let needles: Vec<&str> = if !spec.allows(state) {
                vec!["illegal call sequence", spec.name, state.name()]
            } else if !spec.belongs_to_kind(Interface::ModelExchange) {
                vec![
                    "illegal call sequence",
                    "instantiated as fmi2ModelExchange",
                    spec.name,
                ]
            } else {
                return; // legal calls are specified by the other tests
            };
            fmu.expect_error(status, &needles);
            assert_eq!(fmu.state(), State::Error, "{} in {state}", spec.name);
        },
    );
}

#[test]
fn a_co_simulation_instance_refuses_the_model_exchange_functions() {
    for &state in &[State::Terminated, State::Error] {
        for &spec in state_machine::ALL_SPECS {
            if spec.only != Some(Interface::ModelExchange) || !spec.allows(state) {
                continue;
            }
            let fmu = Fmu::in_state(state);
            let status = invoke(fmu.c, spec.name);
            fmu.expect_error(
                status,
                &[
                    spec.name,
                    "instantiated as fmi2CoSimulation",
                    "other interface",
                ],
            );
        }
    }
}

#[test]
fn model_exchange_runs_through_event_and_continuous_time_mode() {
    let fmu = Fmu::new_as("toy-me", true, Interface::ModelExchange);
    fmu.expect_ok(fmu.setup(None, 0.0, Some(10.0)));
    let mut nominals = [f64::NAN; 2];
    fmu.expect_ok(unsafe {
        ffi::get_nominals_of_continuous_states::<M>(fmu.c, nominals.as_mut_ptr(), 2)
    });
    assert_eq!(nominals, [1.0, 1.0]);
    fmu.expect_ok(fmu.enter());
    fmu.expect_ok(fmu.set_real(FORCE, 0.25));
    assert_eq!(fmu.indicator(), 1.0); // x = 1 (start)
    assert_eq!(fmu.states(), [1.0, 0.0]);
    fmu.expect_ok(fmu.exit());
    assert_eq!(fmu.state(), State::EventMode);
    assert_eq!(fmu.event_iteration(), 1);
    // a step of a co-simulation is illegal here
    fmu.expect_error(fmu.step(0.0, 0.1), &["fmi2DoStep", "EventMode"]);
}

#[test]
fn derivatives_are_the_right_hand_side_at_the_time_and_states_set() {
    let fmu = Fmu::in_me_state(State::ContinuousTimeMode);
    fmu.expect_ok(fmu.set_real(FORCE, 2.0)); // a continuous input: settable here
    fmu.expect_ok(fmu.set_time(0.5));
    fmu.expect_ok(fmu.set_states(&[0.3, -0.7]));
    assert_eq!(fmu.states(), [0.3, -0.7]);
    // m = 1, d = 0.5: a = (2 - 0.5 (-0.7) - 0.3) / 1
    assert_eq!(fmu.derivatives(), [-0.7, 2.0 + 0.35 - 0.3]);
    assert_eq!(fmu.indicator(), 0.3);
    assert_eq!(fmu.real(X), 0.3);
    // discrete inputs and tunable parameters wait for Event Mode
    fmu.expect_error(
        fmu.set_boolean(DAMPING_ON, false),
        &["damping.on", "ContinuousTimeMode", "EventMode"],
    );
    let fmu = Fmu::in_me_state(State::ContinuousTimeMode);
    fmu.expect_error(
        fmu.set_real(DAMPING, 1.0),
        &["'d'", "ContinuousTimeMode", "EventMode"],
    );
    let fmu = Fmu::in_me_state(State::EventMode);
    fmu.expect_ok(fmu.set_real(DAMPING, 1.0));
    fmu.expect_ok(fmu.set_boolean(DAMPING_ON, false));
}

#[test]
fn vector_lengths_and_values_are_checked() {
    let fmu = Fmu::in_me_state(State::ContinuousTimeMode);
    fmu.expect_error(
        fmu.set_states(&[1.0, 2.0, 3.0]),
        &["fmi2SetContinuousStates", "nx = 3", "2 continuous states"],
    );
    let fmu = Fmu::in_me_state(State::ContinuousTimeMode);
    let mut z = [0.0; 2];
    fmu.expect_error(
        unsafe { ffi::get_event_indicators::<M>(fmu.c, z.as_mut_ptr(), 2) },
        &["fmi2GetEventIndicators", "ni = 2", "1 event indicators"],
    );
    // A non-finite state is a Discard (FMI 2.0.4 section 2.1.3: the call cannot be carried out
    // with these values, the instance stays usable), so the importer's solver can retry with
    // a smaller step; the states stay as they were and the instance goes on.
    let fmu = Fmu::in_me_state(State::ContinuousTimeMode);
    let mut before = [0.0; 2];
    fmu.expect_ok(unsafe { ffi::get_continuous_states::<M>(fmu.c, before.as_mut_ptr(), 2) });
    fmu.expect_one(
        fmu.set_states(&[1.0, f64::NAN]),
        DISCARD,
        &["fmi2SetContinuousStates", "x[1] = NaN", "not finite"],
    );
    let mut after = [0.0; 2];
    fmu.expect_ok(unsafe { ffi::get_continuous_states::<M>(fmu.c, after.as_mut_ptr(), 2) });
    assert_eq!(after, before);
    fmu.expect_ok(fmu.set_states(&[1.0, 0.0]));
    let fmu = Fmu::in_me_state(State::ContinuousTimeMode);
    fmu.expect_error(
        fmu.set_time(f64::INFINITY),
        &["fmi2SetTime", "inf", "finite"],
    );
    let fmu = Fmu::in_me_state(State::ContinuousTimeMode);
    fmu.expect_error(
        unsafe { ffi::get_derivatives::<M>(fmu.c, ptr::null_mut(), 2) },
        &["fmi2GetDerivatives", "argument derivatives is NULL"],
    );
    let fmu = Fmu::in_me_state(State::EventMode);
    fmu.expect_error(
        unsafe { ffi::new_discrete_states::<M>(fmu.c, ptr::null_mut()) },
        &["fmi2NewDiscreteStates", "fmi2eventInfo is NULL"],
    );
    // a non-finite derivative is a Discard (the importer may retry with a smaller step)
    let fmu = Fmu::in_me_state(State::ContinuousTimeMode);
    fmu.expect_ok(fmu.set_states(&[1e308, 0.0]));
    fmu.expect_ok(fmu.set_real(FORCE, -1e308));
    let mut dx = [0.0; 2];
    let status = unsafe { ffi::get_derivatives::<M>(fmu.c, dx.as_mut_ptr(), 2) };
    fmu.expect_one(
        status,
        DISCARD,
        &["fmi2GetDerivatives", "derivatives[1]", "-inf"],
    );
}

#[test]
fn a_model_error_in_new_discrete_states_is_an_error() {
    let fmu = Fmu::new_as("toy-me", true, Interface::ModelExchange);
    fmu.expect_ok(fmu.set_integer(FAILURE_MODE, 3));
    fmu.init();
    let (status, _) = fmu.new_discrete_states();
    fmu.expect_error(status, &["fmi2NewDiscreteStates", "the toy is broken"]);
    assert_eq!(fmu.state(), State::Error);
    fmu.expect_ok(fmu.reset());
    assert_eq!(fmu.state(), State::Instantiated);
    assert_eq!(fmu.interface, Interface::ModelExchange);
    fmu.init();
    assert_eq!(
        fmu.state(),
        State::EventMode,
        "reset keeps the interface type"
    );
}

/// x(t) of the toy from x = 1, v = 0 with m = 1, d = 0.5, no force: the zeros are where
/// tan(w t) = -4 w, w = sqrt(1 - 1/16).
fn oscillator_zero(k: usize) -> f64 {
    let w = (1.0f64 - 1.0 / 16.0).sqrt();
    ((-4.0 * w).atan() + std::f64::consts::PI * (k as f64 + 1.0)) / w
}

/// An importer's integration loop: classical RK4 with a fixed step, a sign change of the
/// event indicator located by bisection on the RK4 step, then Event Mode and the event
/// iteration, as fmpy does it with CVode. Returns the event times and the logEvents messages.
fn integrate_toy(fmu: &Fmu, t_end: f64, h: f64) -> (Vec<f64>, Vec<String>) {
    let rhs = |t: f64, x: [f64; 2]| {
        fmu.expect_ok(fmu.set_time(t));
        fmu.expect_ok(fmu.set_states(&x));
        fmu.derivatives()
    };
    let rk4 = |t: f64, x: [f64; 2], h: f64| {
        let add = |x: [f64; 2], k: [f64; 2], s: f64| [x[0] + s * k[0], x[1] + s * k[1]];
        let k1 = rhs(t, x);
        let k2 = rhs(t + h / 2.0, add(x, k1, h / 2.0));
        let k3 = rhs(t + h / 2.0, add(x, k2, h / 2.0));
        let k4 = rhs(t + h, add(x, k3, h));
        [
            x[0] + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
            x[1] + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
        ]
    };
    let indicator = |t: f64, x: [f64; 2]| {
        fmu.expect_ok(fmu.set_time(t));
        fmu.expect_ok(fmu.set_states(&x));
        fmu.indicator()
    };
    let mut events = Vec::new();
    let mut logged = Vec::new();
    let mut t = 0.0;
    let mut x = fmu.states();
    let mut z = indicator(t, x);
    while t < t_end {
        let mut x_next = rk4(t, x, h);
        let mut t_next = t + h;
        let z_next = indicator(t_next, x_next);
        if (z > 0.0) != (z_next > 0.0) {
            // bisect on the step length for the far side of the root
            let (mut lo, mut hi) = (0.0, h);
            while hi - lo > 1e-13 {
                let mid = 0.5 * (lo + hi);
                if (indicator(t + mid, rk4(t, x, mid)) > 0.0) == (z > 0.0) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            t_next = t + hi;
            x_next = rk4(t, x, hi);
            fmu.expect_ok(fmu.set_time(t_next));
            fmu.expect_ok(fmu.set_states(&x_next));
            events.push(t_next);
            fmu.expect_ok(unsafe { ffi::enter_event_mode::<M>(fmu.c) });
            assert_eq!(fmu.event_iteration(), 2, "a crossing takes two iterations");
            logged.extend(
                fmu.take()
                    .into_iter()
                    .filter(|r| r.category == "logEvents")
                    .map(|r| r.message),
            );
            fmu.expect_ok(unsafe { ffi::enter_continuous_time_mode::<M>(fmu.c) });
        }
        let (mut enter, mut terminate) = (-1, -1);
        fmu.expect_ok(fmu.set_time(t_next));
        fmu.expect_ok(fmu.set_states(&x_next));
        fmu.expect_ok(unsafe {
            ffi::completed_integrator_step::<M>(fmu.c, 1, &mut enter, &mut terminate)
        });
        assert_eq!((enter, terminate), (0, 0));
        t = t_next;
        x = x_next;
        z = indicator(t, x);
    }
    (events, logged)
}

#[test]
fn an_importer_loop_finds_the_zero_crossings_of_the_oscillator() {
    let fmu = Fmu::new_as("toy-me", true, Interface::ModelExchange);
    fmu.expect_ok(fmu.set_debug_logging(true, &["logEvents"]));
    fmu.expect_ok(fmu.setup(None, 0.0, None));
    fmu.init();
    assert_eq!(fmu.event_iteration(), 1);
    fmu.expect_ok(unsafe { ffi::enter_continuous_time_mode::<M>(fmu.c) });
    let (events, logged) = integrate_toy(&fmu, 10.0, 1e-3);
    assert_eq!(events.len(), 3, "{events:?}");
    for (k, &t) in events.iter().enumerate() {
        assert!(
            (t - oscillator_zero(k)).abs() < 1e-10,
            "zero {k}: {t} vs {}",
            oscillator_zero(k)
        );
    }
    assert_eq!(fmu.integer(STEPS), 3);
    assert_eq!(logged.len(), 3, "{logged:?}");
    assert!(logged[0].starts_with("fmi2NewDiscreteStates: x crossed zero at t = "));
    // the FMU state of an ME instance restores its time and mode
    let mut saved = fmu.saved_state();
    let x = fmu.states();
    fmu.expect_ok(fmu.set_states(&[5.0, 5.0]));
    fmu.expect_ok(fmu.set_state(saved));
    assert_eq!(fmu.states(), x);
    assert_eq!(fmu.state(), State::ContinuousTimeMode);
    let bytes = fmu.serialize(saved);
    fmu.expect_ok(fmu.free_state(&mut saved));
    // ... and is refused by a Co-Simulation instance
    let cs = Fmu::in_state(State::StepComplete);
    let mut restored: fmi2FMUstate = ptr::null_mut();
    cs.expect_ok(cs.deserialize(&bytes, &mut restored));
    cs.expect_error(
        cs.set_state(restored),
        &["fmi2SetFMUstate", "ContinuousTimeMode", "fmi2CoSimulation"],
    );
    fmu.expect_ok(fmu.terminate());
}
