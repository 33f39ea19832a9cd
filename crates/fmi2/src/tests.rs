//! Specification tests of the FMI 2.0 glue, through the C types and raw pointers an importer
//! uses, with a toy model (a damped spring–mass oscillator) and a recording logger.

use std::ffi::{c_char, CStr, CString};
use std::ptr;
use std::sync::Mutex;

use crate::sys::*;
use model_description::{BaseType, Causality, Dependencies, Initial, Variability, Variable};

use super::ffi;
use super::instance::Instance;
use super::serial::{Reader, Writer};
use super::state_machine::{self, Interface, State};
use super::traits::{CoSimModel, EventInfo, LogCategory, ModelExchange, StepEvent, StepResult};

// ----- the toy model -----------------------------------------------------------------------

const fn var(
    name: &'static str,
    value_reference: u32,
    base_type: BaseType,
    causality: Causality,
    variability: Variability,
    initial: Initial,
    start: Option<f64>,
) -> Variable {
    Variable {
        name,
        value_reference,
        base_type,
        causality,
        variability,
        initial,
        start,
        unit: None,
        min: None,
        max: None,
        nominal: None,
        description: "",
        dependencies: Dependencies::All,
    }
}

use BaseType::{Boolean as B, Integer as I, Real as R};
use Causality::{Input, Local, Output, Parameter};
use Initial::{Approx, Calculated, Exact, Unset};
use Variability::{Constant, Continuous, Discrete, Fixed, Tunable};

// Real value references
const FORCE: u32 = 0;
const MASS: u32 = 1;
const DAMPING: u32 = 2;
const X: u32 = 3;
const V: u32 = 4;
const FAILURE_TIME: u32 = 5;
const GUESS: u32 = 6;
const GRAVITY: u32 = 7;
// Integer value references (a separate space: 0 is also a Real)
const STEPS: u32 = 0;
const FAILURE_MODE: u32 = 1;
// Boolean value references
const DAMPING_ON: u32 = 0;

static VARIABLES: [Variable; 11] = [
    var("force", FORCE, R, Input, Continuous, Unset, Some(0.0)),
    var("m", MASS, R, Parameter, Fixed, Exact, Some(1.0)),
    var("d", DAMPING, R, Parameter, Tunable, Exact, Some(0.5)),
    var("x", X, R, Output, Continuous, Exact, Some(1.0)),
    var("v", V, R, Output, Continuous, Calculated, None),
    var(
        "failure.time",
        FAILURE_TIME,
        R,
        Parameter,
        Tunable,
        Exact,
        Some(1e9),
    ),
    var("guess", GUESS, R, Local, Continuous, Approx, Some(0.0)),
    var("g", GRAVITY, R, Local, Constant, Exact, Some(9.81)),
    var("steps", STEPS, I, Output, Discrete, Calculated, None),
    var(
        "failure.mode",
        FAILURE_MODE,
        I,
        Parameter,
        Tunable,
        Exact,
        Some(0.0),
    ),
    var(
        "damping.on",
        DAMPING_ON,
        B,
        Input,
        Discrete,
        Unset,
        Some(1.0),
    ),
];

const GUID: &str = "{toy-oscillator-0001}";

/// `m x'' + d x' + x = force`, integrated by symplectic Euler with substeps ≤ 1 ms.
/// `failure.mode` makes a step that crosses `failure.time` fail:
/// 1 Discard, 2 Terminate, 3 Error, 4 panic, 5 Discard with a `%`-laden reason.
/// The input `force` may be a ramp: `force + force_slope (t - force_t_ref)`
/// (`fmi2SetRealInputDerivatives`); `x` and `v` have first derivatives.
#[derive(Clone, Debug)]
struct Oscillator {
    force: f64,
    force_slope: f64,
    force_t_ref: f64,
    m: f64,
    d: f64,
    x: f64,
    v: f64,
    failure_time: f64,
    guess: f64,
    steps: i32,
    failure_mode: i32,
    damping_on: bool,
    t: f64,
    tolerance: Option<f64>,
    /// Model Exchange: the relation x > 0, frozen in Continuous-Time Mode.
    positive: bool,
    /// Model Exchange: a crossing was handled and one more event iteration is requested.
    pending: bool,
}

impl CoSimModel for Oscillator {
    const MODEL_IDENTIFIER: &'static str = "Oscillator";
    const GUID: &'static str = GUID;

    fn variables() -> &'static [Variable] {
        &VARIABLES
    }

    fn new() -> Self {
        Oscillator {
            force: 0.0,
            force_slope: 0.0,
            force_t_ref: 0.0,
            m: 1.0,
            d: 0.5,
            x: 1.0,
            v: 0.0,
            failure_time: 1e9,
            guess: 0.0,
            steps: 0,
            failure_mode: 0,
            damping_on: true,
            t: 0.0,
            tolerance: None,
            positive: true,
            pending: false,
        }
    }

    fn get_real(&self, vr: u32) -> f64 {
        match vr {
            FORCE => self.force_at(self.t),
            MASS => self.m,
            DAMPING => self.d,
            X => self.x,
            V => self.v,
            FAILURE_TIME => self.failure_time,
            GUESS => self.guess,
            GRAVITY => 9.81,
            _ => unreachable!("glue checked vr {vr}"),
        }
    }

    fn get_integer(&self, vr: u32) -> i32 {
        match vr {
            STEPS => self.steps,
            FAILURE_MODE => self.failure_mode,
            _ => unreachable!(),
        }
    }

    fn get_boolean(&self, vr: u32) -> bool {
        assert_eq!(vr, DAMPING_ON);
        self.damping_on
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        match vr {
            FORCE => {
                self.force = value;
                self.force_slope = 0.0;
                self.force_t_ref = self.t;
            }
            MASS => self.m = value,
            DAMPING if value < 0.0 => return Err("a damping coefficient must be >= 0".into()),
            DAMPING => self.d = value,
            X => self.x = value,
            FAILURE_TIME => self.failure_time = value,
            GUESS => self.guess = value,
            _ => unreachable!("glue refuses vr {vr}"),
        }
        Ok(())
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), String> {
        assert_eq!(vr, FAILURE_MODE);
        self.failure_mode = value;
        Ok(())
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), String> {
        assert_eq!(vr, DAMPING_ON);
        self.damping_on = value;
        Ok(())
    }

    fn setup_experiment(&mut self, _start_time: f64, tolerance: Option<f64>) {
        self.tolerance = tolerance;
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        if self.m > 0.0 {
            Ok(())
        } else {
            Err(format!("parameter 'm' = {:?} must be > 0", self.m))
        }
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn FnMut(LogCategory, &str)) -> StepResult {
        self.t = t;
        let failing = self.failure_mode != 0 && t + h > self.failure_time;
        let end = if failing { self.failure_time } else { t + h };
        let n = ((end - t) / 1e-3).ceil().max(1.0) as usize;
        let dt = (end - t) / n as f64;
        for _ in 0..n {
            let damping = if self.damping_on { self.d } else { 0.0 };
            let a = (self.force_at(self.t) - damping * self.v - self.x) / self.m;
            self.v += a * dt;
            let x_before = self.x;
            self.x += self.v * dt;
            self.t += dt;
            if x_before.signum() != self.x.signum() {
                log(
                    LogCategory::Events,
                    &format!("x crossed zero near t = {:.3}", self.t),
                );
            }
        }
        self.t = end;
        if !failing {
            self.steps += 1;
            return StepResult::Ok;
        }
        match self.failure_mode {
            1 => StepResult::Discard("the toy integrator gave up".into()),
            2 => StepResult::Terminate("the toy reached its end".into()),
            3 => StepResult::Error("the toy is broken".into()),
            4 => panic!("toy model panicked at t = {end}"),
            _ => StepResult::Discard("100% %s %n %d%% failed".into()),
        }
    }

    fn time(&self) -> f64 {
        self.t
    }

    const STATE_VERSION: u32 = 4;

    fn serialize(&self, out: &mut Vec<u8>) {
        let mut w = Writer::new(out);
        w.f64s(&[
            self.force,
            self.force_slope,
            self.force_t_ref,
            self.m,
            self.d,
            self.x,
            self.v,
            self.failure_time,
            self.guess,
        ]);
        w.u32(self.steps as u32);
        w.u32(self.failure_mode as u32);
        w.bool(self.damping_on);
        w.f64(self.t);
        w.option_f64(self.tolerance);
        w.bool(self.positive);
        w.bool(self.pending);
    }

    fn deserialize(bytes: &[u8]) -> Result<Self, String> {
        let mut r = Reader::new(bytes);
        let [force, force_slope, force_t_ref, m, d, x, v, failure_time, guess] =
            r.f64s("oscillator reals")?;
        let model = Oscillator {
            force,
            force_slope,
            force_t_ref,
            m,
            d,
            x,
            v,
            failure_time,
            guess,
            steps: r.u32("steps")? as i32,
            failure_mode: r.u32("failure.mode")? as i32,
            damping_on: r.bool("damping.on")?,
            t: r.f64("t")?,
            tolerance: r.option_f64("tolerance")?,
            positive: r.bool("positive")?,
            pending: r.bool("pending")?,
        };
        r.finish("the oscillator")?;
        Ok(model)
    }

    const MAX_OUTPUT_DERIVATIVE_ORDER: i32 = 1;

    fn set_real_input_derivative(&mut self, vr: u32, order: i32, value: f64) -> Result<(), String> {
        assert_eq!(vr, FORCE);
        if order != 1 {
            return Err("the toy interpolates its input linearly (order 1 only)".into());
        }
        self.force = self.force_at(self.t);
        self.force_slope = value;
        self.force_t_ref = self.t;
        Ok(())
    }

    fn get_real_output_derivative(&self, vr: u32, order: i32) -> Result<f64, String> {
        assert_eq!(order, 1);
        match vr {
            X => Ok(self.v),
            V => Err("the toy does not tell its acceleration".into()),
            _ => unreachable!("glue checked vr {vr}"),
        }
    }
}

impl Oscillator {
    fn force_at(&self, t: f64) -> f64 {
        self.force + self.force_slope * (t - self.force_t_ref)
    }

    fn acceleration(&self, t: f64, x: f64, v: f64) -> f64 {
        let damping = if self.damping_on { self.d } else { 0.0 };
        (self.force_at(t) - damping * v - x) / self.m
    }
}

/// Model Exchange of the oscillator: states (x, v), one event indicator z = x. Each zero
/// crossing counts in `steps` and is logged; it asks for one more event iteration
/// (`newDiscreteStatesNeeded`), so the importer's iteration loop is exercised too.
impl ModelExchange for Oscillator {
    const NUMBER_OF_CONTINUOUS_STATES: usize = 2;
    const NUMBER_OF_EVENT_INDICATORS: usize = 1;

    fn enter_model_exchange(&mut self, t: f64) -> Result<(), String> {
        self.t = t;
        self.positive = self.x > 0.0;
        Ok(())
    }

    fn set_time(&mut self, t: f64) {
        self.t = t;
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        self.x = x[0];
        self.v = x[1];
    }

    fn get_continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(&[self.x, self.v]);
    }

    fn get_nominals_of_continuous_states(&self, nominals: &mut [f64]) {
        nominals.copy_from_slice(&[1.0, 1.0]);
    }

    fn get_derivatives(&self, dx: &mut [f64]) {
        dx.copy_from_slice(&[self.v, self.acceleration(self.t, self.x, self.v)]);
    }

    fn get_event_indicators(&self, z: &mut [f64]) {
        z[0] = self.x;
    }

    fn new_discrete_states(
        &mut self,
        log: &mut dyn FnMut(LogCategory, &str),
    ) -> Result<EventInfo, String> {
        if self.failure_mode == 3 {
            return Err("the toy is broken".into());
        }
        if std::mem::take(&mut self.pending) {
            return Ok(EventInfo::default());
        }
        let positive = if self.x != 0.0 {
            self.x > 0.0
        } else {
            self.v > 0.0
        };
        if positive != self.positive {
            self.positive = positive;
            self.steps += 1;
            self.pending = true;
            log(
                LogCategory::Events,
                &format!("x crossed zero at t = {:.9}", self.t),
            );
        }
        Ok(EventInfo {
            new_discrete_states_needed: self.pending,
            terminate_simulation: self.failure_mode == 2 && self.t >= self.failure_time,
            ..EventInfo::default()
        })
    }

    fn completed_integrator_step(&mut self, _log: &mut dyn FnMut(LogCategory, &str)) -> StepEvent {
        StepEvent {
            enter_event_mode: false,
            terminate_simulation: false,
        }
    }
}

// ----- a recording logger ------------------------------------------------------------------

#[derive(Clone, Debug)]
struct Record {
    instance: String,
    status: fmi2Status,
    category: String,
    /// The message as printf would print it.
    message: String,
}

#[derive(Default)]
struct Recorder {
    records: Mutex<Vec<Record>>,
    /// Formats with a conversion specification other than `%%` (unsafe for printf).
    unsafe_formats: Mutex<Vec<String>>,
}

/// Prints `format` as printf would with no arguments; `None` if it has a conversion.
fn printf_without_arguments(format: &str) -> Option<String> {
    let mut out = String::new();
    let mut chars = format.chars();
    while let Some(ch) = chars.next() {
        if ch == '%' && chars.next() != Some('%') {
            return None;
        }
        out.push(ch);
    }
    Some(out)
}

/// The test logger. Rust cannot define a C-variadic function; the glue never passes variadic
/// arguments, and on the x86-64 System V and AArch64 ABIs a call through a variadic pointer
/// without variadic arguments reaches a non-variadic callee with the same fixed arguments.
extern "C" fn record(
    env: fmi2ComponentEnvironment,
    instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    let recorder = unsafe { &*(env as *const Recorder) };
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    let format = text(message);
    let message = printf_without_arguments(&format).unwrap_or_else(|| {
        recorder.unsafe_formats.lock().unwrap().push(format.clone());
        format.clone()
    });
    recorder.records.lock().unwrap().push(Record {
        instance: text(instance_name),
        status,
        category: text(category),
        message,
    });
}

fn callbacks(recorder: &Recorder) -> fmi2CallbackFunctions {
    super::test_support::callbacks(record, recorder)
}

// ----- a test harness that calls the glue like an importer ---------------------------------

const OK: fmi2Status = fmi2Status_fmi2OK;
const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
const ERROR: fmi2Status = fmi2Status_fmi2Error;
const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

type M = Oscillator;

struct Fmu {
    c: fmi2Component,
    recorder: Box<Recorder>,
    interface: Interface,
}

impl Fmu {
    fn new(name: &str, logging_on: bool) -> Fmu {
        Fmu::new_as(name, logging_on, Interface::CoSimulation)
    }

    /// An instance of the given interface type, through `instantiate_me` (the
    /// `export_fmi2!(M, model_exchange)` form) for Model Exchange.
    fn new_as(name: &str, logging_on: bool, interface: Interface) -> Fmu {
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

    fn state(&self) -> State {
        unsafe { Instance::<M>::from_component(self.c) }
            .unwrap()
            .state
    }

    fn take(&self) -> Vec<Record> {
        std::mem::take(&mut *self.recorder.records.lock().unwrap())
    }

    /// Asserts the status and that exactly one message came with it, of the matching status
    /// and category, containing every needle.
    fn expect_one(&self, got: fmi2Status, expected: fmi2Status, needles: &[&str]) {
        let records = self.take();
        assert_eq!(got, expected, "status; messages: {records:#?}");
        assert_eq!(records.len(), 1, "exactly one message: {records:#?}");
        let record = &records[0];
        assert_eq!(record.status, expected, "{record:?}");
        let category = match expected {
            DISCARD => "logStatusDiscard",
            ERROR => "logStatusError",
            FATAL => "logStatusFatal",
            _ => unreachable!(),
        };
        assert_eq!(record.category, category, "{record:?}");
        for needle in needles {
            assert!(
                record.message.contains(needle),
                "{needle:?} not in {:?}",
                record.message
            );
        }
        assert!(self.recorder.unsafe_formats.lock().unwrap().is_empty());
    }

    fn expect_error(&self, got: fmi2Status, needles: &[&str]) {
        self.expect_one(got, ERROR, needles);
    }

    fn expect_ok(&self, got: fmi2Status) {
        let records = self.take();
        assert_eq!(got, OK, "messages: {records:#?}");
        assert!(records.iter().all(|r| r.status == OK), "{records:#?}");
    }

    fn setup(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> fmi2Status {
        unsafe {
            ffi::setup_experiment::<M>(
                self.c,
                tolerance.is_some() as fmi2Boolean,
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some() as fmi2Boolean,
                stop.unwrap_or(0.0),
            )
        }
    }
    fn enter(&self) -> fmi2Status {
        unsafe { ffi::enter_initialization_mode::<M>(self.c) }
    }
    fn exit(&self) -> fmi2Status {
        match self.interface {
            Interface::CoSimulation => unsafe { ffi::exit_initialization_mode::<M>(self.c) },
            Interface::ModelExchange => unsafe { ffi::exit_initialization_mode_me::<M>(self.c) },
        }
    }
    fn init(&self) {
        self.expect_ok(self.enter());
        self.expect_ok(self.exit());
    }
    fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { ffi::do_step::<M>(self.c, t, h, 1) }
    }
    fn terminate(&self) -> fmi2Status {
        unsafe { ffi::terminate::<M>(self.c) }
    }
    fn reset(&self) -> fmi2Status {
        unsafe { ffi::reset::<M>(self.c) }
    }
    fn set_reals(&self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { ffi::set_real::<M>(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }
    fn set_real(&self, vr: u32, value: f64) -> fmi2Status {
        self.set_reals(&[vr], &[value])
    }
    fn set_integer(&self, vr: u32, value: i32) -> fmi2Status {
        unsafe { ffi::set_integer::<M>(self.c, &vr, 1, &value) }
    }
    fn set_boolean(&self, vr: u32, value: bool) -> fmi2Status {
        let value = value as fmi2Boolean;
        unsafe { ffi::set_boolean::<M>(self.c, &vr, 1, &value) }
    }
    fn get_real(&self, vr: u32) -> (fmi2Status, f64) {
        let mut value = f64::NAN;
        let status = unsafe { ffi::get_real::<M>(self.c, &vr, 1, &mut value) };
        (status, value)
    }
    fn real(&self, vr: u32) -> f64 {
        let (status, value) = self.get_real(vr);
        self.expect_ok(status);
        value
    }
    fn integer(&self, vr: u32) -> i32 {
        let mut value = -1;
        self.expect_ok(unsafe { ffi::get_integer::<M>(self.c, &vr, 1, &mut value) });
        value
    }
    fn boolean(&self, vr: u32) -> bool {
        let mut value = -1;
        self.expect_ok(unsafe { ffi::get_boolean::<M>(self.c, &vr, 1, &mut value) });
        value != 0
    }
    fn set_debug_logging(&self, on: bool, categories: &[&str]) -> fmi2Status {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap())
            .collect();
        let pointers: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        unsafe {
            ffi::set_debug_logging::<M>(
                self.c,
                on as fmi2Boolean,
                pointers.len(),
                pointers.as_ptr(),
            )
        }
    }
    fn last_successful_time(&self) -> (fmi2Status, f64) {
        let mut t = f64::NAN;
        let status = unsafe {
            ffi::get_real_status::<M>(self.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t)
        };
        (status, t)
    }
    fn terminated(&self) -> (fmi2Status, bool) {
        let mut value = -1;
        let status = unsafe {
            ffi::get_boolean_status::<M>(self.c, fmi2StatusKind_fmi2Terminated, &mut value)
        };
        (status, value != 0)
    }

    /// A fresh instance driven into `state` with an empty log.
    fn in_state(state: State) -> Fmu {
        let fmu = Fmu::new("toy", true);
        match state {
            State::Instantiated => {}
            State::InitializationMode => fmu.expect_ok(fmu.enter()),
            State::StepComplete => fmu.init(),
            State::StepFailed | State::Fatal => {
                let mode = if state == State::Fatal { 4 } else { 1 };
                fmu.expect_ok(fmu.set_integer(FAILURE_MODE, mode));
                fmu.expect_ok(fmu.set_real(FAILURE_TIME, 0.05));
                fmu.init();
                let status = fmu.step(0.0, 0.1);
                assert_eq!(status, if mode == 4 { FATAL } else { DISCARD });
            }
            State::Terminated => {
                fmu.init();
                fmu.expect_ok(fmu.terminate());
            }
            State::Error => {
                let (status, _) = fmu.get_real(99);
                assert_eq!(status, ERROR);
            }
            other => panic!("{other} is not reachable in Co-Simulation"),
        }
        fmu.take();
        assert_eq!(fmu.state(), state);
        fmu
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { ffi::free_instance::<M>(self.c) };
    }
}

const REACHABLE: [State; 7] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::StepFailed,
    State::Terminated,
    State::Error,
    State::Fatal,
];

/// Calls the function named `name` with valid arguments (every pointer valid, `nvr = 1` with
/// the input `force`/`steps`/`damping.on`, a String vr that does not exist).
fn invoke(c: fmi2Component, name: &str) -> fmi2Status {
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

// ----- the specification --------------------------------------------------------------------

#[test]
fn happy_path_steps_to_the_stop_time_and_reads_outputs() {
    let fmu = Fmu::new("toy", true);
    fmu.expect_ok(fmu.setup(Some(1e-6), 0.0, Some(1.0)));
    fmu.expect_ok(fmu.set_real(X, 0.5));
    fmu.expect_ok(fmu.enter());
    fmu.expect_ok(fmu.set_real(FORCE, 0.2));
    fmu.expect_ok(fmu.exit());
    let mut t = 0.0;
    for _ in 0..10 {
        fmu.expect_ok(fmu.step(t, 0.1));
        t += 0.1; // accumulates round-off: 0.9999999999999999 after ten steps
    }
    assert_eq!(fmu.integer(STEPS), 10);
    // x' = v, v' = 0.2 - 0.5 v - x from x = 0.5, v = 0: x stays within [0.2, 0.5] and moves
    // towards the equilibrium 0.2 (exact solution at t = 1: x ≈ 0.383).
    let x = fmu.real(X);
    assert!((x - 0.383).abs() < 0.01, "x(1) = {x}");
    assert!(fmu.real(V) < 0.0);
    assert!(fmu.boolean(DAMPING_ON));
    assert_eq!(fmu.real(FORCE), 0.2);
    assert_eq!(
        fmu.last_successful_time(),
        (OK, t),
        "the importer's time is adopted"
    );
    // tolerance of fmi2SetupExperiment reached the model
    let model = &unsafe { Instance::<M>::from_component(fmu.c) }
        .unwrap()
        .model;
    assert_eq!(model.tolerance, Some(1e-6));
    fmu.expect_ok(fmu.terminate());
    assert_eq!(fmu.state(), State::Terminated);
    assert_eq!(fmu.real(X), x, "values stay readable after fmi2Terminate");
}

#[test]
fn types_platform_and_version() {
    let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_str().unwrap();
    assert_eq!(text(ffi::get_types_platform()), "default");
    assert_eq!(text(ffi::get_version()), "2.0");
}

#[test]
fn every_function_outside_its_states_is_an_illegal_call_sequence() {
    for &spec in state_machine::ALL_SPECS {
        for &state in &REACHABLE {
            let fmu = Fmu::in_state(state);
            let status = invoke(fmu.c, spec.name);
            if spec.allows(state) {
                continue; // legal calls are specified by the other tests
            }
            let needles = ["illegal call sequence", spec.name, state.name()];
            fmu.expect_error(status, &needles);
            let after = if state == State::Fatal {
                State::Fatal
            } else {
                State::Error
            };
            assert_eq!(fmu.state(), after, "{} in {state}", spec.name);
        }
    }
}

#[test]
fn the_state_table_follows_the_standard_for_co_simulation() {
    use State::*;
    let legal = |spec: &state_machine::FnSpec| -> Vec<State> {
        REACHABLE
            .iter()
            .copied()
            .filter(|s| spec.allows(*s))
            .collect()
    };
    assert_eq!(legal(&state_machine::DO_STEP), [StepComplete]);
    assert_eq!(legal(&state_machine::CANCEL_STEP), []);
    assert_eq!(legal(&state_machine::SETUP_EXPERIMENT), [Instantiated]);
    assert_eq!(
        legal(&state_machine::EXIT_INITIALIZATION_MODE),
        [InitializationMode]
    );
    assert_eq!(legal(&state_machine::TERMINATE), [StepComplete, StepFailed]);
    assert_eq!(legal(&state_machine::FREE_INSTANCE), REACHABLE);
    assert_eq!(legal(&state_machine::RESET), &REACHABLE[..6]);
    assert_eq!(
        legal(&state_machine::SET_REAL),
        [Instantiated, InitializationMode, StepComplete]
    );
    assert_eq!(
        legal(&state_machine::GET_REAL),
        [
            InitializationMode,
            StepComplete,
            StepFailed,
            Terminated,
            Error
        ]
    );
}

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
    for (value, shown) in [
        (f64::NAN, "NaN"),
        (f64::INFINITY, "inf"),
        (f64::NEG_INFINITY, "-inf"),
    ] {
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

fn try_instantiate(
    name: Option<&CStr>,
    fmu_type: fmi2Type,
    guid: Option<&CStr>,
    functions: *const fmi2CallbackFunctions,
) -> fmi2Component {
    let p = |s: Option<&CStr>| s.map_or(ptr::null(), CStr::as_ptr);
    unsafe { ffi::instantiate::<M>(p(name), fmu_type, p(guid), ptr::null(), functions, 0, 0) }
}

#[test]
fn instantiate_refuses_bad_arguments_with_one_message() {
    let guid = CString::new(GUID).unwrap();
    let cs = fmi2Type_fmi2CoSimulation;
    let recorder = Recorder::default();
    let functions = callbacks(&recorder);
    let expect_refusal = |c: fmi2Component, needles: &[&str]| {
        assert!(c.is_null());
        let records = std::mem::take(&mut *recorder.records.lock().unwrap());
        assert_eq!(records.len(), 1, "{records:#?}");
        assert_eq!(records[0].status, ERROR);
        assert_eq!(records[0].category, "logStatusError");
        for needle in ["fmi2Instantiate"].iter().chain(needles) {
            assert!(
                records[0].message.contains(needle),
                "{needle:?} in {:?}",
                records[0].message
            );
        }
    };
    // Errors are logged even with loggingOn = fmi2False (the logger policy).
    let c = try_instantiate(Some(c"toy"), cs, Some(c"{another-guid}"), &functions);
    expect_refusal(c, &["fmuGUID = \"{another-guid}\"", GUID]);
    let c = try_instantiate(Some(c"toy"), cs, None, &functions);
    expect_refusal(c, &["fmuGUID is NULL"]);
    let c = try_instantiate(
        Some(c"toy"),
        fmi2Type_fmi2ModelExchange,
        Some(&guid),
        &functions,
    );
    expect_refusal(
        c,
        &["fmuType = 0", "fmi2ModelExchange", "Co-Simulation only"],
    );
    let c = try_instantiate(Some(c"toy"), 7, Some(&guid), &functions);
    expect_refusal(c, &["fmuType = 7"]);
    let c = try_instantiate(Some(c""), cs, Some(&guid), &functions);
    expect_refusal(c, &["instanceName is empty"]);
    let c = try_instantiate(None, cs, Some(&guid), &functions);
    expect_refusal(c, &["instanceName is NULL"]);
    // Without callbacks or a logger nothing can be said.
    assert!(try_instantiate(Some(c"toy"), cs, Some(&guid), ptr::null()).is_null());
    let no_logger = fmi2CallbackFunctions {
        logger: None,
        ..functions
    };
    assert!(try_instantiate(Some(c"toy"), cs, Some(&guid), &no_logger).is_null());
    assert!(recorder.records.lock().unwrap().is_empty());
}

#[test]
fn instantiate_copies_its_string_and_callback_arguments() {
    let recorder = Recorder::default();
    let c = {
        let name = CString::new("short-lived name").unwrap();
        let guid = CString::new(GUID).unwrap();
        let functions = Box::new(callbacks(&recorder));
        try_instantiate(
            Some(&name),
            fmi2Type_fmi2CoSimulation,
            Some(&guid),
            &*functions,
        )
    }; // name, guid and the callback struct are gone
    assert!(!c.is_null());
    let status = unsafe { ffi::get_real::<M>(c, &X, 1, &mut 0.0) };
    assert_eq!(status, ERROR);
    let records = recorder.records.lock().unwrap().clone();
    assert_eq!(records.len(), 1);
    assert_eq!(records[0].instance, "short-lived name");
    unsafe { ffi::free_instance::<M>(c) };
}

#[test]
fn a_discarded_step_reports_the_last_successful_time() {
    let fmu = Fmu::in_state(State::Instantiated);
    fmu.expect_ok(fmu.set_integer(FAILURE_MODE, 1));
    fmu.expect_ok(fmu.set_real(FAILURE_TIME, 0.25));
    fmu.init();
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
    let fmu = Fmu::in_state(State::Instantiated);
    fmu.expect_ok(fmu.set_integer(FAILURE_MODE, 2));
    fmu.expect_ok(fmu.set_real(FAILURE_TIME, 0.15));
    fmu.init();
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
    let fmu = Fmu::in_state(State::Instantiated);
    fmu.expect_ok(fmu.set_integer(FAILURE_MODE, 3));
    fmu.expect_ok(fmu.set_real(FAILURE_TIME, 0.05));
    fmu.init();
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
fn logging_follows_the_enabled_categories_and_errors_always_pass() {
    // loggingOn = false: events and discards are silent, errors are not.
    let fmu = Fmu::new("quiet", false);
    fmu.expect_ok(fmu.set_integer(FAILURE_MODE, 1));
    fmu.expect_ok(fmu.set_real(FAILURE_TIME, 3.5));
    fmu.init();
    assert_eq!(fmu.step(0.0, 3.0), OK); // x crosses zero: an event
    assert_eq!(fmu.step(3.0, 1.0), DISCARD);
    assert!(fmu.take().is_empty());
    fmu.expect_error(fmu.step(3.5, 1.0), &["illegal call sequence"]);

    // loggingOn = true: everything.
    let fmu = Fmu::new("loud", true);
    fmu.init();
    fmu.expect_ok(fmu.step(0.0, 3.0));
    let fmu_events = Fmu::new("loud", true);
    fmu_events.init();
    assert_eq!(fmu_events.step(0.0, 3.0), OK);
    let events = fmu_events.take();
    assert!(!events.is_empty());
    assert!(events
        .iter()
        .all(|r| r.category == "logEvents" && r.status == OK && r.instance == "loud"));
    assert!(
        events[0]
            .message
            .starts_with("fmi2DoStep: x crossed zero near t = 1."),
        "{events:?}"
    );

    // Only logStatusDiscard: the event is filtered, the discard passes.
    let fmu = Fmu::new("picky", true);
    fmu.expect_ok(fmu.set_debug_logging(true, &["logStatusDiscard"]));
    fmu.expect_ok(fmu.set_integer(FAILURE_MODE, 1));
    fmu.expect_ok(fmu.set_real(FAILURE_TIME, 3.5));
    fmu.init();
    assert_eq!(fmu.step(0.0, 3.0), OK);
    assert!(fmu.take().is_empty());
    fmu.expect_one(fmu.step(3.0, 1.0), DISCARD, &["gave up"]);

    // Switching categories off and on.
    let fmu = Fmu::new("switch", true);
    fmu.expect_ok(fmu.set_debug_logging(false, &["logEvents"]));
    fmu.init();
    assert_eq!(fmu.step(0.0, 3.0), OK);
    assert!(fmu.take().is_empty());
    fmu.expect_ok(fmu.set_debug_logging(true, &["logAll"]));
    assert_eq!(fmu.step(3.0, 3.0), OK);
    assert!(!fmu.take().is_empty());
    fmu.expect_ok(fmu.set_debug_logging(false, &[]));
    assert_eq!(fmu.step(6.0, 3.0), OK);
    assert!(fmu.take().is_empty());
    fmu.expect_ok(fmu.set_debug_logging(true, &[]));
    assert_eq!(fmu.step(9.0, 3.0), OK);
    assert!(!fmu.take().is_empty());
}

#[test]
fn an_unknown_log_category_is_an_error_naming_it_and_changes_nothing() {
    let fmu = Fmu::in_state(State::StepComplete);
    let status = fmu.set_debug_logging(true, &["logEvents", "log%sNonsense%n"]);
    fmu.expect_error(
        status,
        &[
            "fmi2SetDebugLogging",
            "unknown log category \"log%sNonsense%n\"",
            "logStatusDiscard",
        ],
    );
    let logger = &unsafe { Instance::<M>::from_component(fmu.c) }
        .unwrap()
        .logger;
    assert!(
        logger.is_enabled(LogCategory::StatusDiscard),
        "still everything enabled"
    );
}

#[test]
fn percent_signs_in_messages_arrive_literally() {
    let fmu = Fmu::in_state(State::Instantiated);
    fmu.expect_ok(fmu.set_integer(FAILURE_MODE, 5));
    fmu.expect_ok(fmu.set_real(FAILURE_TIME, 0.05));
    fmu.init();
    // `expect_one` also asserts that every format had only `%%` escapes.
    fmu.expect_one(fmu.step(0.0, 0.1), DISCARD, &["100% %s %n %d%% failed"]);
}

#[test]
fn two_interleaved_instances_are_independent() {
    let a = Fmu::new("a", true);
    let b = Fmu::new("b", true);
    a.expect_ok(a.set_real(FORCE, 1.0));
    b.expect_ok(b.set_real(DAMPING, 2.0));
    a.init();
    b.init();
    for i in 0..5 {
        let t = i as f64 * 0.2;
        a.expect_ok(a.step(t, 0.2));
        b.expect_ok(b.step(t, 0.2));
    }
    assert_ne!(a.real(X), b.real(X));
    assert_eq!(a.real(FORCE), 1.0);
    assert_eq!(b.real(FORCE), 0.0);
    assert_eq!(b.real(DAMPING), 2.0);
    // An error in one leaves the other alone, and goes to its own logger under its own name.
    let (status, _) = a.get_real(99);
    assert_eq!(status, ERROR);
    let records = a.take();
    assert_eq!(records.len(), 1);
    assert_eq!(records[0].instance, "a");
    assert!(b.take().is_empty());
    assert_eq!(b.state(), State::StepComplete);
    b.expect_ok(b.step(1.0, 0.2));
}

fn simulate(name: &str, damping: f64, steps: usize) -> (f64, f64) {
    let fmu = Fmu::new(name, false);
    fmu.expect_ok(fmu.set_real(DAMPING, damping));
    fmu.init();
    for i in 0..steps {
        fmu.expect_ok(fmu.step(i as f64 * 0.01, 0.01));
    }
    (fmu.real(X), fmu.real(V))
}

#[test]
fn instances_on_two_threads_compute_what_they_compute_alone() {
    let alone = [simulate("alone-1", 0.1, 500), simulate("alone-2", 0.7, 500)];
    let threads: Vec<_> = [0.1, 0.7]
        .into_iter()
        .enumerate()
        .map(|(i, d)| std::thread::spawn(move || simulate(&format!("thread-{i}"), d, 500)))
        .collect();
    let together: Vec<_> = threads.into_iter().map(|t| t.join().unwrap()).collect();
    assert_eq!(together, alone);
}

#[test]
fn a_panicking_model_makes_the_instance_fatal_and_only_free_works() {
    let fmu = Fmu::in_state(State::Instantiated);
    fmu.expect_ok(fmu.set_integer(FAILURE_MODE, 4));
    fmu.expect_ok(fmu.set_real(FAILURE_TIME, 0.05));
    fmu.init();
    fmu.expect_one(
        fmu.step(0.0, 0.1),
        FATAL,
        &[
            "fmi2DoStep",
            "panic",
            "toy model panicked at t = 0.05",
            "only be freed",
        ],
    );
    assert_eq!(fmu.state(), State::Fatal);
    for name in [
        "fmi2GetReal",
        "fmi2Reset",
        "fmi2Terminate",
        "fmi2SetDebugLogging",
        "fmi2GetRealStatus",
    ] {
        fmu.expect_error(
            invoke(fmu.c, name),
            &[name, "illegal call sequence", "Fatal"],
        );
        assert_eq!(fmu.state(), State::Fatal);
    }
    // Drop frees it.
}

#[test]
fn directional_derivatives_say_they_are_not_supported() {
    let fmu = Fmu::in_state(State::StepComplete);
    let name = "fmi2GetDirectionalDerivative";
    fmu.expect_error(
        invoke(fmu.c, name),
        &[name, "not supported", "providesDirectionalDerivative"],
    );
}

// ----- FMU state ------------------------------------------------------------------------------

impl Fmu {
    fn get_state(&self, slot: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { ffi::get_fmu_state::<M>(self.c, slot) }
    }
    fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        unsafe { ffi::set_fmu_state::<M>(self.c, s) }
    }
    fn free_state(&self, slot: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { ffi::free_fmu_state::<M>(self.c, slot) }
    }
    fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut size = 0usize;
        self.expect_ok(unsafe { ffi::serialized_fmu_state_size::<M>(self.c, s, &mut size) });
        let mut bytes = vec![0 as fmi2Byte; size];
        self.expect_ok(unsafe {
            ffi::serialize_fmu_state::<M>(self.c, s, bytes.as_mut_ptr(), size)
        });
        bytes.into_iter().map(|b| b as u8).collect()
    }
    fn deserialize(&self, bytes: &[u8], slot: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { ffi::deserialize_fmu_state::<M>(self.c, bytes.as_ptr().cast(), bytes.len(), slot) }
    }
    fn registered_states(&self) -> usize {
        unsafe { Instance::<M>::from_component(self.c) }
            .unwrap()
            .fmu_states
            .len()
    }
    fn set_input_derivative(&self, vr: u32, order: i32, value: f64) -> fmi2Status {
        unsafe { ffi::set_real_input_derivatives::<M>(self.c, &vr, 1, &order, &value) }
    }
    fn output_derivative(&self, vr: u32, order: i32) -> (fmi2Status, f64) {
        let mut value = f64::NAN;
        let status =
            unsafe { ffi::get_real_output_derivatives::<M>(self.c, &vr, 1, &order, &mut value) };
        (status, value)
    }
}

#[test]
fn a_restored_state_re_steps_bit_identically_like_a_master_rejecting_a_step() {
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_ok(fmu.step(0.0, 0.25));
    let mut saved: fmi2FMUstate = ptr::null_mut();
    fmu.expect_ok(fmu.get_state(&mut saved));
    assert!(!saved.is_null());
    // the master tries a step of 0.5, rejects it and retries with two of 0.25
    fmu.expect_ok(fmu.step(0.25, 0.5));
    fmu.expect_ok(fmu.set_state(saved));
    assert_eq!(fmu.last_successful_time(), (OK, 0.25));
    fmu.expect_ok(fmu.step(0.25, 0.25));
    fmu.expect_ok(fmu.step(0.5, 0.25));
    let reference = Fmu::in_state(State::StepComplete);
    for t in [0.0, 0.25, 0.5] {
        reference.expect_ok(reference.step(t, 0.25));
    }
    for vr in [X, V] {
        assert_eq!(fmu.real(vr).to_bits(), reference.real(vr).to_bits());
    }
    assert_eq!(fmu.integer(STEPS), 3, "the rejected step is forgotten");
    fmu.expect_ok(fmu.free_state(&mut saved));
    assert!(saved.is_null());
}

#[test]
fn get_fmu_state_reuses_a_non_null_state_and_free_of_null_is_a_no_op() {
    let fmu = Fmu::in_state(State::StepComplete);
    let mut s: fmi2FMUstate = ptr::null_mut();
    fmu.expect_ok(fmu.get_state(&mut s));
    let first = s;
    fmu.expect_ok(fmu.step(0.0, 0.1));
    let x = fmu.real(X);
    fmu.expect_ok(fmu.get_state(&mut s));
    assert_eq!(s, first, "the state was overwritten in place");
    assert_eq!(fmu.registered_states(), 1);
    fmu.expect_ok(fmu.step(0.1, 0.1));
    fmu.expect_ok(fmu.set_state(s));
    assert_eq!(fmu.real(X), x, "the reused state holds the second snapshot");
    fmu.expect_ok(fmu.free_state(&mut s));
    assert!(s.is_null());
    assert_eq!(fmu.registered_states(), 0);
    fmu.expect_ok(fmu.free_state(&mut s));
    // A state the importer forgets is freed with the instance (no leak, no crash).
    let mut forgotten: fmi2FMUstate = ptr::null_mut();
    fmu.expect_ok(fmu.get_state(&mut forgotten));
    assert_eq!(fmu.registered_states(), 1);
}

#[test]
fn foreign_state_pointers_are_refused_without_being_used() {
    let fmu = Fmu::in_state(State::StepComplete);
    let mut junk = [0u64; 16];
    let foreign = junk.as_mut_ptr() as fmi2FMUstate;
    fmu.expect_error(
        fmu.set_state(foreign),
        &["fmi2SetFMUstate", "not an FMU state"],
    );
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_error(fmu.set_state(ptr::null_mut()), &["fmi2SetFMUstate", "NULL"]);
    let fmu = Fmu::in_state(State::StepComplete);
    let mut slot = foreign;
    fmu.expect_error(
        fmu.get_state(&mut slot),
        &["fmi2GetFMUstate", "not an FMU state"],
    );
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_error(
        fmu.free_state(&mut slot),
        &["fmi2FreeFMUstate", "not an FMU state"],
    );
    let fmu = Fmu::in_state(State::StepComplete);
    let mut size = 0usize;
    let status = unsafe { ffi::serialized_fmu_state_size::<M>(fmu.c, foreign, &mut size) };
    fmu.expect_error(status, &["fmi2SerializedFMUstateSize", "not an FMU state"]);
    assert!(
        junk.iter().all(|&w| w == 0),
        "nothing was written through it"
    );
    // A state of another instance is not this instance's.
    let other = Fmu::in_state(State::StepComplete);
    let mut theirs: fmi2FMUstate = ptr::null_mut();
    other.expect_ok(other.get_state(&mut theirs));
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_error(
        fmu.set_state(theirs),
        &["fmi2SetFMUstate", "not an FMU state of this instance"],
    );
    other.expect_ok(other.free_state(&mut theirs));
    // A freed state is no longer ours.
    let fmu = Fmu::in_state(State::StepComplete);
    let mut s: fmi2FMUstate = ptr::null_mut();
    fmu.expect_ok(fmu.get_state(&mut s));
    let stale = s;
    fmu.expect_ok(fmu.free_state(&mut s));
    fmu.expect_error(
        fmu.set_state(stale),
        &["fmi2SetFMUstate", "not an FMU state"],
    );
}

#[test]
fn after_an_error_a_state_saved_before_it_repairs_the_instance() {
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_ok(fmu.step(0.0, 0.1));
    let mut s: fmi2FMUstate = ptr::null_mut();
    fmu.expect_ok(fmu.get_state(&mut s));
    let x = fmu.real(X);
    let status = fmu.step(0.5, 0.1); // not the previous end time
    assert_eq!(status, ERROR);
    fmu.take();
    assert_eq!(fmu.state(), State::Error);
    fmu.expect_ok(fmu.set_state(s));
    assert_eq!(fmu.state(), State::StepComplete);
    assert_eq!(fmu.real(X), x);
    fmu.expect_ok(fmu.step(0.1, 0.1));
    // a state saved in initialization mode takes the instance back there
    let fmu = Fmu::in_state(State::InitializationMode);
    let mut s: fmi2FMUstate = ptr::null_mut();
    fmu.expect_ok(fmu.get_state(&mut s));
    fmu.expect_ok(fmu.exit());
    fmu.expect_ok(fmu.step(0.0, 0.1));
    fmu.expect_ok(fmu.set_state(s));
    assert_eq!(fmu.state(), State::InitializationMode);
    // and every state the table allows works
    for state in REACHABLE {
        let fmu = Fmu::in_state(state);
        let mut s: fmi2FMUstate = ptr::null_mut();
        let status = fmu.get_state(&mut s);
        if state == State::Fatal {
            assert_eq!(status, ERROR);
            continue;
        }
        fmu.expect_ok(status);
        fmu.expect_ok(fmu.set_state(s));
        assert_eq!(fmu.state(), state);
        let bytes = fmu.serialize(s);
        fmu.expect_ok(fmu.deserialize(&bytes, &mut s));
        fmu.expect_ok(fmu.free_state(&mut s));
    }
}

#[test]
fn a_serialized_state_restores_in_a_new_instance_bit_identically() {
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_ok(fmu.set_real(FORCE, 0.3));
    fmu.expect_ok(fmu.set_input_derivative(FORCE, 1, -0.4));
    fmu.expect_ok(fmu.step(0.0, 0.3));
    let mut s: fmi2FMUstate = ptr::null_mut();
    fmu.expect_ok(fmu.get_state(&mut s));
    let bytes = fmu.serialize(s);
    assert_eq!(&bytes[..8], b"FMI2STAT");

    let fresh = Fmu::new("fresh", true);
    let mut restored: fmi2FMUstate = ptr::null_mut();
    fresh.expect_ok(fresh.deserialize(&bytes, &mut restored));
    fresh.expect_ok(fresh.set_state(restored));
    assert_eq!(fresh.state(), State::StepComplete);
    assert_eq!(fresh.last_successful_time(), (OK, 0.3));
    for t in [0.3, 0.6] {
        fmu.expect_ok(fmu.step(t, 0.3));
        fresh.expect_ok(fresh.step(t, 0.3));
    }
    for vr in [X, V, FORCE] {
        assert_eq!(fresh.real(vr).to_bits(), fmu.real(vr).to_bits());
    }
    assert_eq!(fresh.integer(STEPS), fmu.integer(STEPS));
    // deserializing into an existing state reuses it
    let before = restored;
    fresh.expect_ok(fresh.deserialize(&bytes, &mut restored));
    assert_eq!(restored, before);
    assert_eq!(fresh.registered_states(), 1);
}

#[test]
fn foreign_truncated_corrupted_or_other_guid_bytes_are_refused_with_one_message() {
    let fmu = Fmu::in_state(State::StepComplete);
    let mut s: fmi2FMUstate = ptr::null_mut();
    fmu.expect_ok(fmu.get_state(&mut s));
    let good = fmu.serialize(s);
    let name = "fmi2DeSerializeFMUstate";

    let mut other_guid =
        super::serial::seal("{another-fmu}", M::STATE_VERSION, &good[good.len() - 64..]);
    let mut other_version = good.clone();
    other_version[12] ^= 1; // the model's state version, checksum left stale
    let mut corrupted = good.clone();
    let last = corrupted.len() - 1;
    corrupted[last] ^= 0x10;
    let cases: Vec<(Vec<u8>, &[&str])> = vec![
        (
            b"PK\x03\x04 this is a zip file, not a state".to_vec(),
            &["not a serialized FMU state", "magic"],
        ),
        (good[..5].to_vec(), &["too short"]),
        (
            good[..good.len() - 1].to_vec(),
            &["does not match the header", "truncated"],
        ),
        (
            [good.clone(), vec![0]].concat(),
            &["does not match the header"],
        ),
        (corrupted, &["checksum mismatch", "corrupted"]),
        (std::mem::take(&mut other_guid), &["{another-fmu}", GUID]),
        (other_version, &["checksum mismatch"]),
    ];
    for (bytes, needles) in cases {
        let fmu = Fmu::in_state(State::StepComplete);
        let mut out: fmi2FMUstate = ptr::null_mut();
        let mut all = vec![name, "refused"];
        all.extend_from_slice(needles);
        fmu.expect_error(fmu.deserialize(&bytes, &mut out), &all);
        assert!(out.is_null());
    }
    // a correctly sealed envelope of another state version
    let payload_at = good.len() - (good.len() - (8 + 4 + 4 + 4 + GUID.len() + 8 + 8));
    let resealed = super::serial::seal(GUID, M::STATE_VERSION + 1, &good[payload_at..]);
    let fmu = Fmu::in_state(State::StepComplete);
    let mut out: fmi2FMUstate = ptr::null_mut();
    fmu.expect_error(
        fmu.deserialize(&resealed, &mut out),
        &[name, "state version 5"],
    );
    // a well-sealed payload with an invalid boolean inside the model's part
    let mut payload = good[payload_at..].to_vec();
    // damping.on, t, tolerance (an Option<f64>), positive, pending
    let damping_on_at = payload.len() - (1 + 8 + 9 + 2);
    assert_eq!(payload[damping_on_at], 1, "damping.on");
    payload[damping_on_at] = 7;
    let bad_bool = super::serial::seal(GUID, M::STATE_VERSION, &payload);
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_error(
        fmu.deserialize(&bad_bool, &mut out),
        &[name, "damping.on = 7"],
    );
    // a size that is too small for serializing
    let fmu = Fmu::in_state(State::StepComplete);
    let mut s: fmi2FMUstate = ptr::null_mut();
    fmu.expect_ok(fmu.get_state(&mut s));
    let mut small = [0 as fmi2Byte; 4];
    let status = unsafe { ffi::serialize_fmu_state::<M>(fmu.c, s, small.as_mut_ptr(), 4) };
    fmu.expect_error(status, &["fmi2SerializeFMUstate", "size = 4"]);
}

// ----- input and output derivatives -----------------------------------------------------------

#[test]
fn an_input_derivative_makes_the_input_a_ramp_and_set_real_resets_it() {
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_ok(fmu.set_real(FORCE, 1.0));
    fmu.expect_ok(fmu.set_input_derivative(FORCE, 1, 2.0));
    assert_eq!(fmu.real(FORCE), 1.0, "the ramp starts at the current point");
    fmu.expect_ok(fmu.step(0.0, 0.5));
    assert_eq!(fmu.real(FORCE), 2.0, "after the step: value + slope h");
    fmu.expect_ok(fmu.step(0.5, 0.5));
    assert_eq!(
        fmu.real(FORCE),
        3.0,
        "the ramp continues until the input is set again"
    );
    fmu.expect_ok(fmu.set_real(FORCE, 1.5));
    fmu.expect_ok(fmu.step(1.0, 0.5));
    assert_eq!(
        fmu.real(FORCE),
        1.5,
        "fmi2SetReal reset the derivative to 0"
    );
}

#[test]
fn input_derivatives_refuse_bad_orders_non_inputs_and_non_finite_values() {
    let cases: [(u32, i32, f64, &[&str]); 5] = [
        (FORCE, 0, 1.0, &["order 0", "'force'", ">= 1"]),
        (FORCE, 2, 1.0, &["order 2", "'force'", "order 1 only"]),
        (MASS, 1, 1.0, &["'m'", "Parameter", "only Real inputs"]),
        (FORCE, 1, f64::NAN, &["'force'", "NaN", "finite"]),
        (42, 1, 1.0, &["unknown value reference 42"]),
    ];
    for (vr, order, value, needles) in cases {
        let fmu = Fmu::in_state(State::StepComplete);
        let mut all = vec!["fmi2SetRealInputDerivatives"];
        all.extend_from_slice(needles);
        fmu.expect_error(fmu.set_input_derivative(vr, order, value), &all);
    }
    // the Boolean input has value reference 0 too, but no Real input derivative
    let fmu = Fmu::in_state(State::Terminated);
    fmu.expect_error(
        fmu.set_input_derivative(FORCE, 1, 1.0),
        &["fmi2SetRealInputDerivatives", "illegal call sequence"],
    );
}

#[test]
fn output_derivatives_answer_where_the_model_has_them() {
    let fmu = Fmu::in_state(State::StepComplete);
    fmu.expect_ok(fmu.step(0.0, 0.1));
    let (status, dx) = fmu.output_derivative(X, 1);
    fmu.expect_ok(status);
    assert_eq!(dx, fmu.real(V));
    let (status, _) = fmu.output_derivative(V, 1);
    fmu.expect_error(
        status,
        &["fmi2GetRealOutputDerivatives", "'v'", "acceleration"],
    );
    let fmu = Fmu::in_state(State::StepComplete);
    let (status, _) = fmu.output_derivative(X, 2);
    fmu.expect_error(
        status,
        &["order 2", "'x'", "maxOutputDerivativeOrder=\"1\""],
    );
    let fmu = Fmu::in_state(State::StepComplete);
    let (status, _) = fmu.output_derivative(FORCE, 1);
    fmu.expect_error(status, &["'force'", "only outputs"]);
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

#[test]
fn thousands_of_instantiate_free_cycles() {
    let recorder = Recorder::default();
    let functions = callbacks(&recorder);
    let guid = CString::new(GUID).unwrap();
    for i in 0..5000 {
        let name = CString::new(format!("cycle-{i}")).unwrap();
        let c = try_instantiate(
            Some(&name),
            fmi2Type_fmi2CoSimulation,
            Some(&guid),
            &functions,
        );
        assert!(!c.is_null());
        unsafe {
            assert_eq!(ffi::enter_initialization_mode::<M>(c), OK);
            assert_eq!(ffi::exit_initialization_mode::<M>(c), OK);
            assert_eq!(ffi::do_step::<M>(c, 0.0, 0.001, 1), OK);
            ffi::free_instance::<M>(c);
        }
    }
    assert!(recorder.records.lock().unwrap().is_empty());
}

/// The macro's functions, without `#[no_mangle]` so that nothing clashes in the test binary.
mod exported {
    crate::export_fmi2_cosimulation!(super::Oscillator, unmangled);
}

#[test]
fn the_exported_functions_run_a_simulation() {
    use exported::*;
    let recorder = Recorder::default();
    let functions = callbacks(&recorder);
    let guid = CString::new(GUID).unwrap();
    unsafe {
        assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_str(), Ok("2.0"));
        assert_eq!(
            CStr::from_ptr(fmi2GetTypesPlatform()).to_str(),
            Ok("default")
        );
        let c = fmi2Instantiate(
            c"via-macro".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            c"file:///tmp".as_ptr(),
            &functions,
            0,
            1,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 1, 1e-4, 0.0, 1, 1.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2SetReal(c, &FORCE, 1, &0.5), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        for i in 0..4 {
            assert_eq!(fmi2DoStep(c, i as f64 * 0.25, 0.25, 1), OK);
        }
        let mut steps = 0;
        assert_eq!(fmi2GetInteger(c, &STEPS, 1, &mut steps), OK);
        assert_eq!(steps, 4);
        let mut t = 0.0;
        assert_eq!(
            fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t),
            OK
        );
        assert_eq!(t, 1.0);
        assert_eq!(fmi2DoStep(c, 1.0, 0.25, 1), ERROR); // past the stop time
        assert_eq!(fmi2Reset(c), OK);
        assert_eq!(fmi2Terminate(c), ERROR); // Instantiated: illegal
        fmi2FreeInstance(c);
    }
    let records = recorder.records.lock().unwrap();
    assert_eq!(records.iter().filter(|r| r.status == ERROR).count(), 2);
}

/// The `#[no_mangle]` form: the glue exports no FMU of its own, so its test binary can hold
/// one with the C names.
mod exported_with_c_names {
    crate::export_fmi2_cosimulation!(super::Oscillator);

    extern "C" {
        // Resolved by the linker to the symbols above: proves their C names.
        fn fmi2GetVersion() -> *const std::ffi::c_char;
        fn fmi2Instantiate(
            name: super::fmi2String,
            fmu_type: super::fmi2Type,
            guid: super::fmi2String,
            resources: super::fmi2String,
            functions: *const super::fmi2CallbackFunctions,
            visible: super::fmi2Boolean,
            logging_on: super::fmi2Boolean,
        ) -> super::fmi2Component;
        fn fmi2FreeInstance(c: super::fmi2Component);
    }

    #[test]
    fn the_c_symbols_exist_under_their_standard_names() {
        let recorder = super::Recorder::default();
        let functions = super::callbacks(&recorder);
        let guid = std::ffi::CString::new(super::GUID).unwrap();
        unsafe {
            assert_eq!(
                std::ffi::CStr::from_ptr(fmi2GetVersion()).to_str(),
                Ok("2.0")
            );
            let c = fmi2Instantiate(
                c"by-symbol".as_ptr(),
                super::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                &functions,
                0,
                0,
            );
            assert!(!c.is_null());
            fmi2FreeInstance(c);
        }
    }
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
    use super::instance::check_settable;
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

// ----- Model Exchange -------------------------------------------------------------------------

impl Fmu {
    /// A fresh Model Exchange instance driven into `state` with an empty log.
    fn in_me_state(state: State) -> Fmu {
        let fmu = Fmu::new_as("toy-me", true, Interface::ModelExchange);
        match state {
            State::Instantiated => {}
            State::InitializationMode => fmu.expect_ok(fmu.enter()),
            State::EventMode => fmu.init(),
            State::ContinuousTimeMode => {
                fmu.init();
                fmu.expect_ok(unsafe { ffi::enter_continuous_time_mode::<M>(fmu.c) });
            }
            State::Terminated => {
                fmu.init();
                fmu.expect_ok(fmu.terminate());
            }
            State::Error => {
                let (status, _) = fmu.get_real(99);
                assert_eq!(status, ERROR);
            }
            other => panic!("{other} is not reachable in Model Exchange"),
        }
        fmu.take();
        assert_eq!(fmu.state(), state);
        fmu
    }

    fn new_discrete_states(&self) -> (fmi2Status, fmi2EventInfo) {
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
    fn event_iteration(&self) -> usize {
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

    fn set_states(&self, x: &[f64]) -> fmi2Status {
        unsafe { ffi::set_continuous_states::<M>(self.c, x.as_ptr(), x.len()) }
    }
    fn derivatives(&self) -> [f64; 2] {
        let mut dx = [f64::NAN; 2];
        self.expect_ok(unsafe { ffi::get_derivatives::<M>(self.c, dx.as_mut_ptr(), 2) });
        dx
    }
    fn indicator(&self) -> f64 {
        let mut z = f64::NAN;
        self.expect_ok(unsafe { ffi::get_event_indicators::<M>(self.c, &mut z, 1) });
        z
    }
    fn states(&self) -> [f64; 2] {
        let mut x = [f64::NAN; 2];
        self.expect_ok(unsafe { ffi::get_continuous_states::<M>(self.c, x.as_mut_ptr(), 2) });
        x
    }
    fn set_time(&self, t: f64) -> fmi2Status {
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
    let legal = |spec: &state_machine::FnSpec| -> Vec<State> {
        ME_REACHABLE
            .iter()
            .copied()
            .filter(|s| spec.allows(*s))
            .collect()
    };
    assert_eq!(
        legal(&state_machine::EXIT_INITIALIZATION_MODE),
        [InitializationMode]
    );
    assert_eq!(
        legal(&state_machine::SET_TIME),
        [EventMode, ContinuousTimeMode]
    );
    assert_eq!(
        legal(&state_machine::SET_CONTINUOUS_STATES),
        [ContinuousTimeMode]
    );
    assert_eq!(
        legal(&state_machine::ENTER_EVENT_MODE),
        [EventMode, ContinuousTimeMode]
    );
    assert_eq!(legal(&state_machine::NEW_DISCRETE_STATES), [EventMode]);
    assert_eq!(
        legal(&state_machine::ENTER_CONTINUOUS_TIME_MODE),
        [EventMode]
    );
    assert_eq!(
        legal(&state_machine::COMPLETED_INTEGRATOR_STEP),
        [ContinuousTimeMode]
    );
    assert_eq!(
        legal(&state_machine::GET_DERIVATIVES),
        [EventMode, ContinuousTimeMode, Terminated, Error]
    );
    assert_eq!(
        legal(&state_machine::GET_EVENT_INDICATORS),
        [
            InitializationMode,
            EventMode,
            ContinuousTimeMode,
            Terminated,
            Error
        ]
    );
    assert_eq!(
        legal(&state_machine::GET_NOMINALS_OF_CONTINUOUS_STATES),
        [
            Instantiated,
            EventMode,
            ContinuousTimeMode,
            Terminated,
            Error
        ]
    );
    assert_eq!(
        legal(&state_machine::TERMINATE),
        [EventMode, ContinuousTimeMode]
    );
}

#[test]
fn every_function_outside_its_states_or_interface_is_an_illegal_call_sequence_in_me() {
    for &spec in state_machine::ALL_SPECS {
        for &state in &ME_REACHABLE {
            let fmu = Fmu::in_me_state(state);
            let status = invoke(fmu.c, spec.name);
            let needles: Vec<&str> = if !spec.allows(state) {
                vec!["illegal call sequence", spec.name, state.name()]
            } else if !spec.belongs_to(Interface::ModelExchange) {
                vec![
                    "illegal call sequence",
                    "instantiated as fmi2ModelExchange",
                    spec.name,
                ]
            } else {
                continue; // legal calls are specified by the other tests
            };
            fmu.expect_error(status, &needles);
            assert_eq!(fmu.state(), State::Error, "{} in {state}", spec.name);
        }
    }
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
    let fmu = Fmu::in_me_state(State::ContinuousTimeMode);
    fmu.expect_error(
        fmu.set_states(&[f64::NAN, 0.0]),
        &["fmi2SetContinuousStates", "x[0] = NaN", "finite"],
    );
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
    let mut saved: fmi2FMUstate = ptr::null_mut();
    fmu.expect_ok(fmu.get_state(&mut saved));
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

/// A Co-Simulation-only model: it implements `CoSimModel` but not `ModelExchange`, and
/// `export_fmi2!` without `model_exchange` still exports it.
#[derive(Clone)]
struct CoSimOnly(Oscillator);

impl CoSimModel for CoSimOnly {
    const MODEL_IDENTIFIER: &'static str = "CoSimOnly";
    const GUID: &'static str = GUID;
    fn variables() -> &'static [Variable] {
        Oscillator::variables()
    }
    fn new() -> Self {
        CoSimOnly(Oscillator::new())
    }
    fn get_real(&self, vr: u32) -> f64 {
        self.0.get_real(vr)
    }
    fn get_integer(&self, vr: u32) -> i32 {
        self.0.get_integer(vr)
    }
    fn get_boolean(&self, vr: u32) -> bool {
        self.0.get_boolean(vr)
    }
    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        self.0.set_real(vr, value)
    }
    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), String> {
        self.0.set_integer(vr, value)
    }
    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), String> {
        self.0.set_boolean(vr, value)
    }
    fn setup_experiment(&mut self, start_time: f64, tolerance: Option<f64>) {
        self.0.setup_experiment(start_time, tolerance)
    }
    fn exit_initialization(&mut self) -> Result<(), String> {
        self.0.exit_initialization()
    }
    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn FnMut(LogCategory, &str)) -> StepResult {
        self.0.do_step(t, h, log)
    }
    fn time(&self) -> f64 {
        self.0.time()
    }
    fn serialize(&self, out: &mut Vec<u8>) {
        self.0.serialize(out)
    }
    fn deserialize(bytes: &[u8]) -> Result<Self, String> {
        Oscillator::deserialize(bytes).map(CoSimOnly)
    }
}

mod exported_co_simulation_only {
    crate::export_fmi2!(super::CoSimOnly, unmangled);
}

mod exported_with_model_exchange {
    crate::export_fmi2!(super::Oscillator, model_exchange, unmangled);
}

#[test]
fn a_co_simulation_only_export_refuses_model_exchange_and_the_me_export_accepts_it() {
    let recorder = Recorder::default();
    let functions = callbacks(&recorder);
    let guid = CString::new(GUID).unwrap();
    unsafe {
        let c = exported_co_simulation_only::fmi2Instantiate(
            c"cs-only".as_ptr(),
            fmi2Type_fmi2ModelExchange,
            guid.as_ptr(),
            ptr::null(),
            &functions,
            0,
            1,
        );
        assert!(c.is_null());
        let c = exported_co_simulation_only::fmi2Instantiate(
            c"cs-only".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            &functions,
            0,
            1,
        );
        assert!(!c.is_null());
        exported_co_simulation_only::fmi2FreeInstance(c);
    }
    {
        let records = recorder.records.lock().unwrap();
        assert_eq!(records.len(), 1, "{records:?}");
        assert!(records[0].message.contains(
            "fmi2ModelExchange) is not supported: CoSimOnly implements Co-Simulation only"
        ));
    }
    use exported_with_model_exchange::*;
    unsafe {
        let c = fmi2Instantiate(
            c"me".as_ptr(),
            fmi2Type_fmi2ModelExchange,
            guid.as_ptr(),
            ptr::null(),
            &functions,
            0,
            1,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        let mut info = std::mem::zeroed::<fmi2EventInfo>();
        assert_eq!(fmi2NewDiscreteStates(c, &mut info), OK);
        assert_eq!(fmi2EnterContinuousTimeMode(c), OK);
        assert_eq!(fmi2SetTime(c, 0.1), OK);
        let x = [-0.5, 1.0];
        assert_eq!(fmi2SetContinuousStates(c, x.as_ptr(), 2), OK);
        let mut dx = [0.0; 2];
        assert_eq!(fmi2GetDerivatives(c, dx.as_mut_ptr(), 2), OK);
        assert_eq!(dx, [1.0, 0.5 - 0.5]);
        let mut z = 0.0;
        assert_eq!(fmi2GetEventIndicators(c, &mut z, 1), OK);
        assert_eq!(z, -0.5);
        let mut nominal = [0.0; 2];
        assert_eq!(
            fmi2GetNominalsOfContinuousStates(c, nominal.as_mut_ptr(), 2),
            OK
        );
        let mut states = [0.0; 2];
        assert_eq!(fmi2GetContinuousStates(c, states.as_mut_ptr(), 2), OK);
        assert_eq!(states, x);
        let (mut enter, mut terminate) = (1, 1);
        assert_eq!(
            fmi2CompletedIntegratorStep(c, 1, &mut enter, &mut terminate),
            OK
        );
        assert_eq!((enter, terminate), (0, 0));
        assert_eq!(fmi2EnterEventMode(c), OK);
        assert_eq!(fmi2NewDiscreteStates(c, &mut info), OK);
        assert_eq!(
            info.newDiscreteStatesNeeded, 1,
            "x changed sign: a crossing"
        );
        assert_eq!(fmi2Terminate(c), OK);
        fmi2FreeInstance(c);
        // the same library also instantiates Co-Simulation
        let c = fmi2Instantiate(
            c"cs".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            &functions,
            0,
            1,
        );
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 1), OK);
        assert_eq!(fmi2SetTime(c, 0.1), ERROR);
        fmi2FreeInstance(c);
    }
}
