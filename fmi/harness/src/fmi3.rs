//! The FMI 3.0 part: [`Api`] resolves every function of `fmi3Functions.h` by its C name,
//! [`Recorder`] keeps the log, [`Fmu3`] wraps one instance with Rust arguments and frees it on
//! drop. It knows no model.

#![allow(non_upper_case_globals, clippy::missing_safety_doc)]
// The FMU-state pointers passed on are opaque to the harness: the FMU checks each against the
// states its instance created before it uses it (fmi_core::registry::Registry), so a wrong one is
// an fmi3Error, which the tests rely on.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use std::ffi::{c_char, c_void, CStr, CString};
use std::path::Path;
use std::ptr;
use std::sync::Mutex;

pub use ::fmi3::sys::*;

use crate::Loaded;
pub use crate::{assert_exports_exactly, FmuLibrary};

impl FmuLibrary {
    /// The library's FMI 3.0 functions, loaded once per process; panics if the library is
    /// missing or lacks one.
    pub fn api3(&self) -> &'static Api {
        static LOADED: Loaded<Api> = Mutex::new(Vec::new());
        self.load_once(&LOADED, Api::load)
    }
}

pub const OK: fmi3Status = fmi3Status_fmi3OK;
pub const WARNING: fmi3Status = fmi3Status_fmi3Warning;
pub const DISCARD: fmi3Status = fmi3Status_fmi3Discard;
pub const ERROR: fmi3Status = fmi3Status_fmi3Error;
pub const FATAL: fmi3Status = fmi3Status_fmi3Fatal;

macro_rules! api {
    ($($group:ident $c_name:ident: $ty:ident = $imp:ident $(| $imp_me:ident)? / $arity:tt
        $([$spec:ident])?;)*) => {
        /// Every FMI 3.0 function of a loaded library, as the header's pointer types.
        #[allow(non_snake_case)]
        pub struct Api {
            _library: libloading::Library,
            $(pub $c_name: $ty,)*
        }

        /// The C names of every FMI 3.0 function (the 75 of `fmi3Functions.h`).
        pub const NAMES: &[&str] = &[$(stringify!($c_name)),*];

        impl Api {
            /// Loads `path` and resolves every function; `Err` names a missing one.
            #[allow(non_snake_case)]
            pub fn load(path: &Path) -> Result<Api, String> {
                // SAFETY: loading an FMU's library runs no initialisers of concern.
                let library = unsafe { libloading::Library::new(path) }
                    .map_err(|e| format!("cannot load {}: {e}", path.display()))?;
                $(
                    // SAFETY: the symbol is the header's function of that name; a pointer
                    // and an `Option` of a function pointer have the same layout.
                    let $c_name: $ty = unsafe {
                        let symbol = library
                            .get::<*const c_void>(concat!(stringify!($c_name), "\0").as_bytes())
                            .map_err(|e| format!("{}: {e}", stringify!($c_name)))?;
                        std::mem::transmute::<*const c_void, $ty>(*symbol)
                    };
                    if $c_name.is_none() {
                        return Err(format!("{} is NULL", stringify!($c_name)));
                    }
                )*
                Ok(Api { _library: library, $($c_name,)* })
            }
        }
    };
}

::fmi3::fmi3_functions!((api));

/// The getter and setter of one C value type, one row each: the methods, the two C functions,
/// the Rust type and the value the getter's buffer starts with (so that an entry the FMU did
/// not write shows).
macro_rules! typed_access {
    ($($get:ident, $set:ident: $c_get:ident, $c_set:ident, $t:ty = $unset:expr;)*) => {$(
        pub fn $get(&self, vrs: &[u32]) -> (fmi3Status, Vec<$t>) {
            let mut out = vec![$unset; vrs.len()];
            let status = unsafe {
                (self.api.$c_get.unwrap())(
                    self.c,
                    vrs.as_ptr(),
                    vrs.len(),
                    out.as_mut_ptr(),
                    out.len(),
                )
            };
            (status, out)
        }

        pub fn $set(&self, vrs: &[u32], values: &[$t]) -> fmi3Status {
            unsafe {
                (self.api.$c_set.unwrap())(
                    self.c,
                    vrs.as_ptr(),
                    vrs.len(),
                    values.as_ptr(),
                    values.len(),
                )
            }
        }
    )*};
}

/// One call of the logger.
#[derive(Clone, Debug)]
pub struct Record {
    pub status: fmi3Status,
    pub category: String,
    pub message: String,
}

/// A logger environment that keeps every message. Its address is the instance environment:
/// keep it boxed for as long as the instance lives.
#[derive(Default)]
pub struct Recorder {
    pub records: Mutex<Vec<Record>>,
}

impl Recorder {
    /// Everything logged so far, emptying the record.
    pub fn take(&self) -> Vec<Record> {
        std::mem::take(&mut *self.records.lock().unwrap_or_else(|e| e.into_inner()))
    }

    /// The `logMessage` callback that records into the environment's `Recorder`.
    pub fn callback() -> fmi3LogMessageCallback {
        Some(record)
    }

    pub fn environment(&self) -> fmi3InstanceEnvironment {
        self as *const Recorder as *mut c_void
    }
}

unsafe extern "C" fn record(
    environment: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    let text = |p: *const c_char| {
        if p.is_null() {
            "<NULL>".to_owned()
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    if let Some(recorder) = unsafe { (environment as *const Recorder).as_ref() } {
        recorder
            .records
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(Record {
                status,
                category: text(category),
                message: text(message),
            });
    }
}

/// What `fmi3DoStep` returned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    pub status: fmi3Status,
    pub event_handling_needed: bool,
    pub terminate_simulation: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

/// What `fmi3UpdateDiscreteStates` returned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Discrete {
    pub status: fmi3Status,
    pub discrete_states_need_update: bool,
    pub terminate_simulation: bool,
    pub nominals_changed: bool,
    pub values_changed: bool,
    pub next_event_time: Option<f64>,
}

/// One instance with its own recorder; freed on drop.
pub struct Fmu3 {
    pub c: fmi3Instance,
    pub api: &'static Api,
    pub log: Box<Recorder>,
}

// SAFETY: an instance has no thread affinity; `Fmu3` is used by one thread at a time.
unsafe impl Send for Fmu3 {}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        unsafe { (self.api.fmi3FreeInstance.unwrap())(self.c) };
    }
}

impl Fmu3 {
    /// A Co-Simulation instance (NULL allowed: then `c` is NULL and the log says why).
    pub fn co_simulation(
        api: &'static Api,
        token: &str,
        logging_on: bool,
        event_mode_used: bool,
        early_return_allowed: bool,
    ) -> Fmu3 {
        let log = Box::<Recorder>::default();
        let token = CString::new(token).unwrap();
        let c = unsafe {
            (api.fmi3InstantiateCoSimulation.unwrap())(
                c"instance".as_ptr(),
                token.as_ptr(),
                ptr::null(),
                0,
                logging_on.into(),
                event_mode_used.into(),
                early_return_allowed.into(),
                ptr::null(),
                0,
                log.environment(),
                Recorder::callback(),
                None,
            )
        };
        Fmu3 { c, api, log }
    }

    /// A Model Exchange instance (NULL allowed, as above).
    pub fn model_exchange(api: &'static Api, token: &str, logging_on: bool) -> Fmu3 {
        let log = Box::<Recorder>::default();
        let token = CString::new(token).unwrap();
        let c = unsafe {
            (api.fmi3InstantiateModelExchange.unwrap())(
                c"instance".as_ptr(),
                token.as_ptr(),
                ptr::null(),
                0,
                logging_on.into(),
                log.environment(),
                Recorder::callback(),
            )
        };
        Fmu3 { c, api, log }
    }

    /// Asserts what a Co-Simulation-only FMU's FMI 3.0 library does: `fmi3GetVersion` is
    /// "3.0", and `fmi3InstantiateModelExchange` returns NULL with one message naming it
    /// (docs/fmi-conformance.md, "Instantiation").
    pub fn assert_co_simulation_only(api: &'static Api, token: &str) {
        let version = unsafe { std::ffi::CStr::from_ptr((api.fmi3GetVersion.unwrap())()) };
        assert_eq!(version.to_str(), Ok("3.0"));
        let me = Fmu3::model_exchange(api, token, false);
        assert!(me.c.is_null());
        let records = me.log.take();
        assert_eq!(records.len(), 1, "{records:#?}");
        assert!(
            records[0]
                .message
                .starts_with("fmi3InstantiateModelExchange"),
            "{records:#?}"
        );
    }

    pub fn enter_initialization_mode(
        &self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> fmi3Status {
        unsafe {
            (self.api.fmi3EnterInitializationMode.unwrap())(
                self.c,
                tolerance.is_some().into(),
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some().into(),
                stop.unwrap_or(0.0),
            )
        }
    }

    fmu_calls! {
        exit_initialization_mode() -> fmi3Status = fmi3ExitInitializationMode;
        enter_event_mode() -> fmi3Status = fmi3EnterEventMode;
        enter_step_mode() -> fmi3Status = fmi3EnterStepMode;
        enter_continuous_time_mode() -> fmi3Status = fmi3EnterContinuousTimeMode;
        terminate() -> fmi3Status = fmi3Terminate;
        reset() -> fmi3Status = fmi3Reset;
    }

    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> fmi3Status {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap())
            .collect();
        let pointers: Vec<fmi3String> = owned.iter().map(|c| c.as_ptr()).collect();
        unsafe {
            (self.api.fmi3SetDebugLogging.unwrap())(
                self.c,
                on.into(),
                pointers.len(),
                pointers.as_ptr(),
            )
        }
    }

    pub fn do_step(&self, t: f64, h: f64) -> Step {
        let (mut e, mut term, mut early, mut last) = (0u8, 0u8, 0u8, f64::NAN);
        let status = unsafe {
            (self.api.fmi3DoStep.unwrap())(
                self.c, t, h, 1, &mut e, &mut term, &mut early, &mut last,
            )
        };
        Step {
            status,
            event_handling_needed: e != 0,
            terminate_simulation: term != 0,
            early_return: early != 0,
            last_successful_time: last,
        }
    }

    pub fn update_discrete_states(&self) -> Discrete {
        let (mut a, mut b, mut c, mut d, mut e, mut t) = (9u8, 9u8, 9u8, 9u8, 9u8, f64::NAN);
        let status = unsafe {
            (self.api.fmi3UpdateDiscreteStates.unwrap())(
                self.c, &mut a, &mut b, &mut c, &mut d, &mut e, &mut t,
            )
        };
        Discrete {
            status,
            discrete_states_need_update: a != 0,
            terminate_simulation: b != 0,
            nominals_changed: c != 0,
            values_changed: d != 0,
            next_event_time: (e != 0).then_some(t),
        }
    }

    /// After a Co-Simulation step that needs event handling: Event Mode,
    /// fmi3UpdateDiscreteStates and back to Step Mode, each OK (asserted); what
    /// fmi3UpdateDiscreteStates returned.
    pub fn handle_event(&self) -> Discrete {
        assert_eq!(self.enter_event_mode(), OK, "{:#?}", self.log.take());
        let discrete = self.update_discrete_states();
        assert_eq!(discrete.status, OK, "{:#?}", self.log.take());
        assert_eq!(self.enter_step_mode(), OK, "{:#?}", self.log.take());
        discrete
    }

    /// Co-Simulation with early return from `t` to `t_end`, every step asked to reach `t_end`
    /// and every event handled ([`Fmu3::handle_event`]): the times at which a step returned
    /// for an event. Every step must be OK (asserted).
    pub fn early_return_events(&self, mut t: f64, t_end: f64) -> Vec<f64> {
        let mut events = Vec::new();
        while t < t_end {
            let step = self.do_step(t, t_end - t);
            assert_eq!(step.status, OK, "{:#?}", self.log.take());
            if step.event_handling_needed {
                events.push(step.last_successful_time);
                self.handle_event();
            }
            t = step.last_successful_time;
        }
        events
    }

    typed_access! {
        get_float64, set_float64: fmi3GetFloat64, fmi3SetFloat64, f64 = f64::NAN;
        get_int32, set_int32: fmi3GetInt32, fmi3SetInt32, i32 = i32::MIN;
        get_int64, set_int64: fmi3GetInt64, fmi3SetInt64, i64 = i64::MIN;
    }

    /// One Float64 value; panics unless OK.
    pub fn float64(&self, vr: u32) -> f64 {
        let (status, v) = self.get_float64(&[vr]);
        assert_eq!(
            status,
            OK,
            "fmi3GetFloat64(vr {vr}): {:#?}",
            self.log.take()
        );
        v[0]
    }

    pub fn get_boolean(&self, vrs: &[u32]) -> (fmi3Status, Vec<bool>) {
        let mut out = vec![7u8; vrs.len()];
        let status = unsafe {
            (self.api.fmi3GetBoolean.unwrap())(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        };
        (status, out.iter().map(|&b| b != 0).collect())
    }

    pub fn set_boolean(&self, vrs: &[u32], values: &[bool]) -> fmi3Status {
        let values: Vec<u8> = values.iter().map(|&b| b.into()).collect();
        unsafe {
            (self.api.fmi3SetBoolean.unwrap())(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    fmu_calls! {
        get_fmu_state(state: &mut fmi3FMUState) -> fmi3Status = fmi3GetFMUState;
        set_fmu_state(state: fmi3FMUState) -> fmi3Status = fmi3SetFMUState;
        free_fmu_state(state: &mut fmi3FMUState) -> fmi3Status = fmi3FreeFMUState;
    }

    /// The bytes of `state` (size, then serialize); panics unless both are OK.
    pub fn serialize(&self, state: fmi3FMUState) -> Vec<u8> {
        let mut size = 0usize;
        let status =
            unsafe { (self.api.fmi3SerializedFMUStateSize.unwrap())(self.c, state, &mut size) };
        assert_eq!(status, OK, "{:#?}", self.log.take());
        let mut bytes = vec![0u8; size];
        let status = unsafe {
            (self.api.fmi3SerializeFMUState.unwrap())(self.c, state, bytes.as_mut_ptr(), size)
        };
        assert_eq!(status, OK, "{:#?}", self.log.take());
        bytes
    }

    pub fn deserialize(&self, bytes: &[u8], state: &mut fmi3FMUState) -> fmi3Status {
        unsafe {
            (self.api.fmi3DeserializeFMUState.unwrap())(self.c, bytes.as_ptr(), bytes.len(), state)
        }
    }

    fmu_calls! {
        set_time(t: f64) -> fmi3Status = fmi3SetTime;
    }

    pub fn set_continuous_states(&self, x: &[f64]) -> fmi3Status {
        unsafe { (self.api.fmi3SetContinuousStates.unwrap())(self.c, x.as_ptr(), x.len()) }
    }

    pub fn get_continuous_states(&self, x: &mut [f64]) -> fmi3Status {
        unsafe { (self.api.fmi3GetContinuousStates.unwrap())(self.c, x.as_mut_ptr(), x.len()) }
    }

    pub fn get_derivatives(&self, dx: &mut [f64]) -> fmi3Status {
        unsafe {
            (self.api.fmi3GetContinuousStateDerivatives.unwrap())(self.c, dx.as_mut_ptr(), dx.len())
        }
    }

    pub fn get_event_indicators(&self, z: &mut [f64]) -> fmi3Status {
        unsafe { (self.api.fmi3GetEventIndicators.unwrap())(self.c, z.as_mut_ptr(), z.len()) }
    }

    /// `fmi3CompletedIntegratorStep`: (status, enterEventMode, terminateSimulation).
    pub fn completed_integrator_step(&self) -> (fmi3Status, bool, bool) {
        let (mut enter, mut terminate) = (0u8, 0u8);
        let status = unsafe {
            (self.api.fmi3CompletedIntegratorStep.unwrap())(self.c, 1, &mut enter, &mut terminate)
        };
        (status, enter != 0, terminate != 0)
    }

    pub fn number_of_continuous_states(&self) -> (fmi3Status, usize) {
        let mut n = usize::MAX;
        let status = unsafe { (self.api.fmi3GetNumberOfContinuousStates.unwrap())(self.c, &mut n) };
        (status, n)
    }

    pub fn number_of_event_indicators(&self) -> (fmi3Status, usize) {
        let mut n = usize::MAX;
        let status = unsafe { (self.api.fmi3GetNumberOfEventIndicators.unwrap())(self.c, &mut n) };
        (status, n)
    }
}

/// What [`fixed_step_importer`] found: the event times and the state vector at the end.
#[derive(Clone, Debug, PartialEq)]
pub struct ImporterRun {
    pub events: Vec<f64>,
    pub x: Vec<f64>,
}

/// A fixed-step RK4 importer with event location by bisection (the classic Model Exchange
/// loop, FMI 3.0 §3.1) from the instance's time `t0` (in Continuous-Time Mode) to `t_end` in
/// steps of `h` (the last one ends on `t_end`): where one of the event indicators `watched` changes its sign over a step, the
/// crossing is bisected to 1e-10 s, the instance is moved there and goes through Event Mode
/// (fmi3UpdateDiscreteStates) and back; every accepted step is reported
/// (fmi3CompletedIntegratorStep). Every call must return OK (asserted).
pub fn fixed_step_importer(
    me: &Fmu3,
    t0: f64,
    t_end: f64,
    h: f64,
    watched: std::ops::Range<usize>,
) -> ImporterRun {
    const OK: fmi3Status = fmi3Status_fmi3OK;
    let (_, nx) = me.number_of_continuous_states();
    let (_, nz) = me.number_of_event_indicators();
    let mut x = vec![0.0; nx];
    assert_eq!(me.get_continuous_states(&mut x), OK);
    let rhs = |t: f64, x: &[f64]| {
        assert_eq!(me.set_time(t), OK);
        assert_eq!(me.set_continuous_states(x), OK);
        let mut dx = vec![0.0; nx];
        assert_eq!(me.get_derivatives(&mut dx), OK);
        dx
    };
    let rk4 = |t: f64, x: &[f64], h: f64| {
        let axpy = |x: &[f64], k: &[f64], a: f64| -> Vec<f64> {
            x.iter().zip(k).map(|(x, k)| x + a * k).collect()
        };
        let k1 = rhs(t, x);
        let k2 = rhs(t + h / 2.0, &axpy(x, &k1, h / 2.0));
        let k3 = rhs(t + h / 2.0, &axpy(x, &k2, h / 2.0));
        let k4 = rhs(t + h, &axpy(x, &k3, h));
        (0..nx)
            .map(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
            .collect::<Vec<f64>>()
    };
    let indicators = |t: f64, x: &[f64]| {
        assert_eq!(me.set_time(t), OK);
        assert_eq!(me.set_continuous_states(x), OK);
        let mut z = vec![0.0; nz];
        assert_eq!(me.get_event_indicators(&mut z), OK);
        z
    };
    let crossed = |a: &[f64], b: &[f64]| watched.clone().any(|i| (a[i] > 0.0) != (b[i] > 0.0));
    let mut t = t0;
    let mut z = indicators(t, &x);
    let mut events = Vec::new();
    while t < t_end - 1e-12 {
        // The last step ends on t_end.
        let h = h.min(t_end - t);
        let x1 = rk4(t, &x, h);
        let z1 = indicators(t + h, &x1);
        if crossed(&z, &z1) {
            let (mut a, mut b) = (0.0, h);
            while b - a > 1e-10 {
                let m = 0.5 * (a + b);
                let zm = indicators(t + m, &rk4(t, &x, m));
                if crossed(&z, &zm) {
                    b = m;
                } else {
                    a = m;
                }
            }
            x = rk4(t, &x, b);
            t += b;
            events.push(t);
            assert_eq!(me.set_time(t), OK);
            assert_eq!(me.set_continuous_states(&x), OK);
            assert_eq!(me.enter_event_mode(), OK);
            assert_eq!(me.update_discrete_states().status, OK);
            assert_eq!(me.enter_continuous_time_mode(), OK);
            z = indicators(t, &x);
        } else {
            t += h;
            x = x1;
            z = z1;
            assert_eq!(me.completed_integrator_step().0, OK);
        }
    }
    assert_eq!(t, t_end, "the importer ends on t_end");
    ImporterRun { events, x }
}
