//! The in-process harness: a recording logger, and `Fmu`, one instance driven through
//! `ffi`'s functions with the C types and raw pointers an importer uses.

use super::*;

// ----- the recording logger (crate::test_support, shared with fmi_harness) -----------------

pub(super) use crate::test_support::{Record, Recorder};

pub(super) fn callbacks(recorder: &Recorder) -> fmi2CallbackFunctions {
    recorder.callbacks()
}

/// What an importer hands `fmi2Instantiate`: a recorder (boxed, so that the callbacks'
/// environment stays where it is), its callbacks and the toy's GUID.
pub(super) struct Importer {
    pub(super) recorder: Box<Recorder>,
    pub(super) functions: fmi2CallbackFunctions,
    pub(super) guid: CString,
}

impl Importer {
    /// `instantiate` (one export's `fmi2Instantiate`) with these callbacks and GUID, no
    /// resource location, not visible, logging on.
    pub(super) unsafe fn instantiate(
        &self,
        instantiate: fmi2InstantiateTYPE,
        name: &CStr,
        fmu_type: fmi2Type,
    ) -> fmi2Component {
        let (instantiate, guid) = (instantiate.unwrap(), self.guid.as_ptr());
        unsafe {
            instantiate(
                name.as_ptr(),
                fmu_type,
                guid,
                ptr::null(),
                &self.functions,
                0,
                1,
            )
        }
    }
}

pub(super) fn importer() -> Importer {
    let recorder = Box::<Recorder>::default();
    let functions = callbacks(&recorder);
    let guid = CString::new(GUID).unwrap();
    Importer {
        recorder,
        functions,
        guid,
    }
}

// ----- a test harness that calls the glue like an importer ---------------------------------

pub(super) const OK: fmi2Status = fmi2Status_fmi2OK;
pub(super) const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
pub(super) const ERROR: fmi2Status = fmi2Status_fmi2Error;
pub(super) const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

pub(super) type M = Oscillator;

pub(super) struct Fmu {
    pub(super) c: fmi2Component,
    pub(super) recorder: Box<Recorder>,
    pub(super) interface: Interface,
}

impl Fmu {
    pub(super) fn new(name: &str, logging_on: bool) -> Fmu {
        Fmu::new_as(name, logging_on, Interface::CoSimulation)
    }

    /// An instance of the given interface type, through `instantiate_me` (the
    /// `export_fmi2!(M, model_exchange)` form) for Model Exchange.
    pub(super) fn new_as(name: &str, logging_on: bool, interface: Interface) -> Fmu {
        let recorder = Box::<Recorder>::default();
        let name = CString::new(name).unwrap();
        let guid = CString::new(GUID).unwrap();
        let functions = callbacks(&recorder);
        let c = unsafe {
            match interface {
                Interface::CoSimulation => ffi::instantiate::<M>(
                    name.as_ptr(),
                    fmi2Type_fmi2CoSimulation,
                    guid.as_ptr(),
                    ptr::null(),
                    &functions,
                    0,
                    logging_on as fmi2Boolean,
                ),
                Interface::ModelExchange => ffi::instantiate_me::<M>(
                    name.as_ptr(),
                    fmi2Type_fmi2ModelExchange,
                    guid.as_ptr(),
                    ptr::null(),
                    &functions,
                    0,
                    logging_on as fmi2Boolean,
                ),
            }
        };
        assert!(!c.is_null());
        Fmu {
            c,
            recorder,
            interface,
        }
    }

    pub(super) fn state(&self) -> State {
        unsafe { Instance::<M>::from_component(self.c) }
            .unwrap()
            .state
    }

    pub(super) fn take(&self) -> Vec<Record> {
        std::mem::take(&mut *self.recorder.records.lock().unwrap())
    }

    /// Asserts the status and that exactly one message came with it, of the matching status
    /// and category, containing every needle.
    pub(super) fn expect_one(&self, got: fmi2Status, expected: fmi2Status, needles: &[&str]) {
        let records = self.take();
        assert_eq!(got, expected, "status; messages: {records:#?}");
        assert_eq!(records.len(), 1, "exactly one message: {records:#?}");
        let record = &records[0];
        record.assert_is(expected, needles);
        assert!(self.recorder.unsafe_formats.lock().unwrap().is_empty());
    }

    pub(super) fn expect_error(&self, got: fmi2Status, needles: &[&str]) {
        self.expect_one(got, ERROR, needles);
    }

    pub(super) fn expect_ok(&self, got: fmi2Status) {
        let records = self.take();
        assert_eq!(got, OK, "messages: {records:#?}");
        assert!(records.iter().all(|r| r.status == OK), "{records:#?}");
    }

    pub(super) fn setup(
        &self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> fmi2Status {
        unsafe {
            let (td, tol, t0, sd, t1) =
                crate::test_support::experiment_arguments(tolerance, start, stop);
            ffi::setup_experiment::<M>(self.c, td, tol, t0, sd, t1)
        }
    }
    pub(super) fn enter(&self) -> fmi2Status {
        unsafe { ffi::enter_initialization_mode::<M>(self.c) }
    }
    pub(super) fn exit(&self) -> fmi2Status {
        match self.interface {
            Interface::CoSimulation => unsafe { ffi::exit_initialization_mode::<M>(self.c) },
            Interface::ModelExchange => unsafe { ffi::exit_initialization_mode_me::<M>(self.c) },
        }
    }
    /// A new FMU state of the instance (`fmi2GetFMUstate`, which must be OK).
    pub(super) fn saved_state(&self) -> fmi2FMUstate {
        let mut state: fmi2FMUstate = ptr::null_mut();
        self.expect_ok(self.get_state(&mut state));
        state
    }
    pub(super) fn init(&self) {
        self.expect_ok(self.enter());
        self.expect_ok(self.exit());
    }
    /// Sets the toy's failure (`FAILURE_MODE`, `FAILURE_TIME`), then initializes: Step
    /// Complete with the failure ahead.
    pub(super) fn init_failing(&self, mode: fmi2Integer, time: f64) {
        self.expect_ok(self.set_integer(FAILURE_MODE, mode));
        self.expect_ok(self.set_real(FAILURE_TIME, time));
        self.init();
    }
    /// A fresh instance initialized with the toy's failure (see [`Fmu::init_failing`]).
    pub(super) fn failing(mode: fmi2Integer, time: f64) -> Fmu {
        let fmu = Fmu::in_state(State::Instantiated);
        fmu.init_failing(mode, time);
        fmu
    }
    pub(super) fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { ffi::do_step::<M>(self.c, t, h, 1) }
    }
    pub(super) fn terminate(&self) -> fmi2Status {
        unsafe { ffi::terminate::<M>(self.c) }
    }
    pub(super) fn reset(&self) -> fmi2Status {
        unsafe { ffi::reset::<M>(self.c) }
    }
    pub(super) fn set_reals(&self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { ffi::set_real::<M>(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }
    pub(super) fn set_real(&self, vr: u32, value: f64) -> fmi2Status {
        self.set_reals(&[vr], &[value])
    }
    pub(super) fn set_integer(&self, vr: u32, value: i32) -> fmi2Status {
        unsafe { ffi::set_integer::<M>(self.c, &vr, 1, &value) }
    }
    pub(super) fn set_boolean(&self, vr: u32, value: bool) -> fmi2Status {
        let value = value as fmi2Boolean;
        unsafe { ffi::set_boolean::<M>(self.c, &vr, 1, &value) }
    }
    pub(super) fn get_real(&self, vr: u32) -> (fmi2Status, f64) {
        let mut value = f64::NAN;
        let status = unsafe { ffi::get_real::<M>(self.c, &vr, 1, &mut value) };
        (status, value)
    }
    pub(super) fn real(&self, vr: u32) -> f64 {
        let (status, value) = self.get_real(vr);
        self.expect_ok(status);
        value
    }
    pub(super) fn integer(&self, vr: u32) -> i32 {
        let mut value = -1;
        self.expect_ok(unsafe { ffi::get_integer::<M>(self.c, &vr, 1, &mut value) });
        value
    }
    pub(super) fn boolean(&self, vr: u32) -> bool {
        let mut value = -1;
        self.expect_ok(unsafe { ffi::get_boolean::<M>(self.c, &vr, 1, &mut value) });
        value != 0
    }
    pub(super) fn set_debug_logging(&self, on: bool, categories: &[&str]) -> fmi2Status {
        let (_owned, pointers) = crate::test_support::c_strings(categories);
        unsafe {
            ffi::set_debug_logging::<M>(
                self.c,
                on as fmi2Boolean,
                pointers.len(),
                pointers.as_ptr(),
            )
        }
    }
    pub(super) fn last_successful_time(&self) -> (fmi2Status, f64) {
        let mut t = f64::NAN;
        let status = unsafe {
            ffi::get_real_status::<M>(self.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t)
        };
        (status, t)
    }
    pub(super) fn terminated(&self) -> (fmi2Status, bool) {
        let mut value = -1;
        let status = unsafe {
            ffi::get_boolean_status::<M>(self.c, fmi2StatusKind_fmi2Terminated, &mut value)
        };
        (status, value != 0)
    }

    /// A fresh instance driven into `state` with an empty log.
    pub(super) fn in_state(state: State) -> Fmu {
        let fmu = Fmu::new("toy", true);
        if !fmu.reach_shared_state(state) {
            match state {
                State::StepComplete => fmu.init(),
                State::StepFailed | State::Fatal => {
                    let mode = if state == State::Fatal { 4 } else { 1 };
                    fmu.init_failing(mode, 0.05);
                    let status = fmu.step(0.0, 0.1);
                    assert_eq!(status, if mode == 4 { FATAL } else { DISCARD });
                }
                other => panic!("{other} is not reachable in Co-Simulation"),
            }
        }
        fmu.settled_in(state)
    }

    /// Takes `self` to `state` where Co-Simulation and Model Exchange get there alike
    /// (Instantiated, InitializationMode, Terminated, Error); `false` for another state.
    pub(super) fn reach_shared_state(&self, state: State) -> bool {
        match state {
            State::Instantiated => {}
            State::InitializationMode => self.expect_ok(self.enter()),
            State::Terminated => {
                self.init();
                self.expect_ok(self.terminate());
            }
            State::Error => {
                let (status, _) = self.get_real(99);
                assert_eq!(status, ERROR);
            }
            _ => return false,
        }
        true
    }

    /// `self`, checked to be in `state`, with its log emptied.
    pub(super) fn settled_in(self, state: State) -> Fmu {
        self.take();
        assert_eq!(self.state(), state);
        self
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { ffi::free_instance::<M>(self.c) };
    }
}

pub(super) const REACHABLE: [State; 7] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::StepFailed,
    State::Terminated,
    State::Error,
    State::Fatal,
];

/// Asserts the states, of `reachable`, in which each function of `expected` is legal.
pub(super) fn assert_legal_states(
    reachable: &[State],
    expected: &[(&state_machine::FnSpec, &[State])],
) {
    for (spec, states) in expected {
        let legal: Vec<State> = reachable
            .iter()
            .copied()
            .filter(|s| spec.allows(*s))
            .collect();
        assert_eq!(legal, *states, "{}", spec.name);
    }
}

/// Calls every function in a fresh instance in each of the `reachable` states (made by
/// `in_state`), and hands the instance, the function, the state and the status to `check`.
pub(super) fn call_every_function_in(
    reachable: &[State],
    in_state: fn(State) -> Fmu,
    mut check: impl FnMut(&Fmu, &state_machine::FnSpec, State, fmi2Status),
) {
    for spec in state_machine::ALL_SPECS {
        for &state in reachable {
            let fmu = in_state(state);
            let status = invoke(fmu.c, spec.name);
            check(&fmu, spec, state, status);
        }
    }
}

/// Calls the function named `name` with valid arguments (every pointer valid, `nvr = 1` with
/// the input `force`/`steps`/`damping.on`, a String vr that does not exist).
pub(super) fn invoke(c: fmi2Component, name: &str) -> fmi2Status {
    let vr: u32 = 0;
    let mut real = 0.0;
    let mut integer = 0;
    let mut boolean = 0;
    let mut string: fmi2String = ptr::null();
    let mut status = OK;
    let mut fmu_state: fmi2FMUstate = ptr::null_mut();
    let mut size = 0usize;
    let mut bytes = [0 as fmi2Byte; 8];
    let order: fmi2Integer = 1;
    let mut x = [0.5, 0.0];
    let mut event_info = fmi2EventInfo {
        newDiscreteStatesNeeded: 0,
        terminateSimulation: 0,
        nominalsOfContinuousStatesChanged: 0,
        valuesOfContinuousStatesChanged: 0,
        nextEventTimeDefined: 0,
        nextEventTime: 0.0,
    };
    unsafe {
        match name {
            "fmi2SetDebugLogging" => ffi::set_debug_logging::<M>(c, 1, 0, ptr::null()),
            "fmi2FreeInstance" => OK, // tested separately: it must not be called twice
            "fmi2SetupExperiment" => ffi::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0),
            "fmi2EnterInitializationMode" => ffi::enter_initialization_mode::<M>(c),
            "fmi2ExitInitializationMode" => ffi::exit_initialization_mode::<M>(c),
            "fmi2Terminate" => ffi::terminate::<M>(c),
            "fmi2Reset" => ffi::reset::<M>(c),
            "fmi2GetReal" => ffi::get_real::<M>(c, &vr, 1, &mut real),
            "fmi2GetInteger" => ffi::get_integer::<M>(c, &vr, 1, &mut integer),
            "fmi2GetBoolean" => ffi::get_boolean::<M>(c, &vr, 1, &mut boolean),
            "fmi2GetString" => ffi::get_string::<M>(c, &vr, 0, &mut string),
            "fmi2SetReal" => ffi::set_real::<M>(c, &vr, 1, &real),
            "fmi2SetInteger" => ffi::set_integer::<M>(c, &vr, 0, &integer),
            "fmi2SetBoolean" => ffi::set_boolean::<M>(c, &vr, 1, &boolean),
            "fmi2SetString" => ffi::set_string::<M>(c, &vr, 0, &string),
            "fmi2GetFMUstate" => ffi::get_fmu_state::<M>(c, &mut fmu_state),
            "fmi2SetFMUstate" => {
                ffi::set_fmu_state::<M>(c, &mut size as *mut usize as fmi2FMUstate)
            }
            "fmi2FreeFMUstate" => ffi::free_fmu_state::<M>(c, &mut fmu_state),
            "fmi2SerializedFMUstateSize" => {
                ffi::serialized_fmu_state_size::<M>(c, fmu_state, &mut size)
            }
            "fmi2SerializeFMUstate" => {
                ffi::serialize_fmu_state::<M>(c, fmu_state, bytes.as_mut_ptr(), 8)
            }
            "fmi2DeSerializeFMUstate" => {
                ffi::deserialize_fmu_state::<M>(c, bytes.as_ptr(), 8, &mut fmu_state)
            }
            "fmi2GetDirectionalDerivative" => {
                ffi::get_directional_derivative::<M>(c, &vr, 1, &vr, 1, &real, &mut real)
            }
            "fmi2SetRealInputDerivatives" => {
                ffi::set_real_input_derivatives::<M>(c, &vr, 1, &order, &real)
            }
            "fmi2GetRealOutputDerivatives" => {
                ffi::get_real_output_derivatives::<M>(c, &vr, 1, &order, &mut real)
            }
            "fmi2DoStep" => ffi::do_step::<M>(c, 0.0, 0.1, 0),
            "fmi2CancelStep" => ffi::cancel_step::<M>(c),
            "fmi2GetStatus" => {
                ffi::get_status::<M>(c, fmi2StatusKind_fmi2DoStepStatus, &mut status)
            }
            "fmi2GetRealStatus" => {
                ffi::get_real_status::<M>(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut real)
            }
            "fmi2GetIntegerStatus" => {
                ffi::get_integer_status::<M>(c, fmi2StatusKind_fmi2DoStepStatus, &mut integer)
            }
            "fmi2GetBooleanStatus" => {
                ffi::get_boolean_status::<M>(c, fmi2StatusKind_fmi2Terminated, &mut boolean)
            }
            "fmi2GetStringStatus" => {
                ffi::get_string_status::<M>(c, fmi2StatusKind_fmi2PendingStatus, &mut string)
            }
            "fmi2SetTime" => ffi::set_time::<M>(c, 0.0),
            "fmi2SetContinuousStates" => ffi::set_continuous_states::<M>(c, x.as_ptr(), 2),
            "fmi2EnterEventMode" => ffi::enter_event_mode::<M>(c),
            "fmi2NewDiscreteStates" => ffi::new_discrete_states::<M>(c, &mut event_info),
            "fmi2EnterContinuousTimeMode" => ffi::enter_continuous_time_mode::<M>(c),
            "fmi2CompletedIntegratorStep" => {
                ffi::completed_integrator_step::<M>(c, 1, &mut boolean, &mut integer)
            }
            "fmi2GetDerivatives" => ffi::get_derivatives::<M>(c, x.as_mut_ptr(), 2),
            "fmi2GetEventIndicators" => ffi::get_event_indicators::<M>(c, &mut real, 1),
            "fmi2GetContinuousStates" => ffi::get_continuous_states::<M>(c, x.as_mut_ptr(), 2),
            "fmi2GetNominalsOfContinuousStates" => {
                ffi::get_nominals_of_continuous_states::<M>(c, x.as_mut_ptr(), 2)
            }
            other => panic!("no invocation for {other}"),
        }
    }
}
