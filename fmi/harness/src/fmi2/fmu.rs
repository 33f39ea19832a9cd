//! [`Fmu`]: one instance of a loaded FMU with its own recording logger, and thin wrappers of
//! the FMI functions with Rust arguments; freed on drop.

use std::ffi::{CStr, CString};
use std::ptr;

use ::fmi2::sys::*;

use super::{Api, Record, Recorder, OK};

/// One instance of the FMU with its own recording logger; freed on drop.
pub struct Fmu {
    pub c: fmi2Component,
    pub api: &'static Api,
    pub name: String,
    /// Boxed: the FMU keeps its address as `componentEnvironment`.
    pub log: Box<Recorder>,
}

// SAFETY: an instance has no thread affinity (docs/fmi-conformance.md: no global mutable state); `Fmu` is used
// by one thread at a time.
unsafe impl Send for Fmu {}

impl Fmu {
    /// An instance of `fmu_type` from `api` with `guid`, no resources and `loggingOn` as
    /// given, logging into its own recorder; panics unless fmi2Instantiate succeeds silently.
    pub fn instantiate(
        api: &'static Api,
        guid: &CStr,
        name: &str,
        fmu_type: fmi2Type,
        logging_on: bool,
    ) -> Fmu {
        let log = Box::<Recorder>::default();
        let functions = log.callbacks();
        let c_name = CString::new(name).unwrap();
        // SAFETY: valid strings and callbacks, all alive during the call.
        let c = unsafe {
            (api.instantiate.unwrap())(
                c_name.as_ptr(),
                fmu_type,
                guid.as_ptr(),
                ptr::null(),
                &functions,
                0,
                logging_on as fmi2Boolean,
            )
        };
        assert!(
            !c.is_null(),
            "fmi2Instantiate returned NULL: {:#?}",
            log.take()
        );
        log.expect_silent();
        Fmu {
            c,
            api,
            name: name.to_owned(),
            log,
        }
    }

    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> fmi2Status {
        let (_owned, pointers) = fmi2::test_support::c_strings(categories);
        unsafe {
            (self.api.set_debug_logging.unwrap())(
                self.c,
                on as fmi2Boolean,
                pointers.len(),
                pointers.as_ptr(),
            )
        }
    }

    pub fn setup(&self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> fmi2Status {
        unsafe {
            let (td, tol, t0, sd, t1) =
                fmi2::test_support::experiment_arguments(tolerance, start, stop);
            (self.api.setup_experiment.unwrap())(self.c, td, tol, t0, sd, t1)
        }
    }

    fmu_calls! {
        enter_init() -> fmi2Status = enter_initialization_mode;
        exit_init() -> fmi2Status = exit_initialization_mode;
    }

    /// SetupExperiment(start 0, no stop), Enter and Exit: all OK, and nothing logged but the
    /// model's logEvents message of fmi2ExitInitializationMode (e.g. the tolerance in use).
    pub fn initialize(&self) {
        assert_eq!(self.setup(None, 0.0, None), OK);
        assert_eq!(self.enter_init(), OK);
        assert_eq!(self.exit_init(), OK, "{:#?}", self.log.take());
        let records = self.log.take();
        assert!(
            records.iter().all(|r| r.status == OK
                && r.category == "logEvents"
                && r.message.starts_with("fmi2ExitInitializationMode: ")),
            "unexpected log messages: {records:#?}"
        );
    }

    /// SetupExperiment(start 0, stop `stop`), Enter and Exit: all OK (the log stays as it is).
    #[track_caller]
    pub fn initialize_until(&self, stop: f64) {
        assert_eq!(self.setup(None, 0.0, Some(stop)), OK);
        assert_eq!(self.enter_init(), OK);
        assert_eq!(self.exit_init(), OK);
    }

    fmu_calls! {
        terminate() -> fmi2Status = terminate;
        reset() -> fmi2Status = reset;
    }

    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        self.do_step_with(t, h, true)
    }

    /// fmi2DoStep with the importer's noSetFMUStatePriorToCurrentPoint flag (fmpy passes
    /// true, fmusim false).
    pub fn do_step_with(&self, t: f64, h: f64, no_set_prior: bool) -> fmi2Status {
        unsafe { (self.api.do_step.unwrap())(self.c, t, h, no_set_prior as fmi2Boolean) }
    }

    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { (self.api.set_real.unwrap())(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn set_integer(&self, vrs: &[u32], values: &[i32]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { (self.api.set_integer.unwrap())(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn set_boolean(&self, vrs: &[u32], values: &[bool]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        let values: Vec<fmi2Boolean> = values.iter().map(|&b| b as fmi2Boolean).collect();
        unsafe { (self.api.set_boolean.unwrap())(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn set_string(&self, vrs: &[u32], values: &[&CStr]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        let values: Vec<fmi2String> = values.iter().map(|s| s.as_ptr()).collect();
        unsafe { (self.api.set_string.unwrap())(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    /// Fills `out` (same length as `vrs`); the fast path for the benchmark.
    pub fn get_real_into(&self, vrs: &[u32], out: &mut [f64]) -> fmi2Status {
        assert_eq!(vrs.len(), out.len());
        unsafe { (self.api.get_real.unwrap())(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }
    }

    pub fn get_real(&self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut out = vec![f64::from_bits(0x7ff8_dead_beef_0001); vrs.len()];
        let status = self.get_real_into(vrs, &mut out);
        (status, out)
    }

    pub fn real(&self, vr: u32) -> f64 {
        self.one("fmi2GetReal", vr, |vrs| self.get_real(vrs))
    }

    /// The value of `vr` by the getter `get` (the C function `name`), which must return OK.
    fn one<T: Copy>(&self, name: &str, vr: u32, get: impl Fn(&[u32]) -> (fmi2Status, Vec<T>)) -> T {
        let (status, v) = get(&[vr]);
        assert_eq!(status, OK, "{name}(vr {vr}): {:#?}", self.log.take());
        v[0]
    }

    pub fn get_integer(&self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut out = vec![i32::MIN; vrs.len()];
        let status = unsafe {
            (self.api.get_integer.unwrap())(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        (status, out)
    }

    pub fn integer(&self, vr: u32) -> i32 {
        self.one("fmi2GetInteger", vr, |vrs| self.get_integer(vrs))
    }

    pub fn get_boolean(&self, vrs: &[u32]) -> (fmi2Status, Vec<fmi2Boolean>) {
        let mut out = vec![-7; vrs.len()];
        let status = unsafe {
            (self.api.get_boolean.unwrap())(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        (status, out)
    }

    pub fn boolean(&self, vr: u32) -> bool {
        self.one("fmi2GetBoolean", vr, |vrs| self.get_boolean(vrs)) != 0
    }

    pub fn get_string(&self, vrs: &[u32]) -> (fmi2Status, Vec<fmi2String>) {
        let mut out = vec![ptr::null(); vrs.len()];
        let status = unsafe {
            (self.api.get_string.unwrap())(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        (status, out)
    }

    pub fn status(&self, kind: fmi2StatusKind) -> (fmi2Status, fmi2Status) {
        let mut value = 99;
        let status = unsafe { (self.api.get_status.unwrap())(self.c, kind, &mut value) };
        (status, value)
    }

    pub fn real_status(&self, kind: fmi2StatusKind) -> (fmi2Status, f64) {
        let mut value = f64::NAN;
        let status = unsafe { (self.api.get_real_status.unwrap())(self.c, kind, &mut value) };
        (status, value)
    }

    pub fn integer_status(&self, kind: fmi2StatusKind) -> (fmi2Status, i32) {
        let mut value = -1;
        let status = unsafe { (self.api.get_integer_status.unwrap())(self.c, kind, &mut value) };
        (status, value)
    }

    pub fn boolean_status(&self, kind: fmi2StatusKind) -> (fmi2Status, fmi2Boolean) {
        let mut value = -1;
        let status = unsafe { (self.api.get_boolean_status.unwrap())(self.c, kind, &mut value) };
        (status, value)
    }

    pub fn string_status(&self, kind: fmi2StatusKind) -> (fmi2Status, fmi2String) {
        let mut value = ptr::null();
        let status = unsafe { (self.api.get_string_status.unwrap())(self.c, kind, &mut value) };
        (status, value)
    }

    fmu_calls! {
        cancel_step() -> fmi2Status = cancel_step;
    }

    pub fn get_fmu_state(&self) -> fmi2Status {
        let mut state: fmi2FMUstate = ptr::null_mut();
        unsafe { (self.api.get_fmu_state.unwrap())(self.c, &mut state) }
    }

    pub fn set_real_input_derivatives(&self, vr: u32, order: i32, value: f64) -> fmi2Status {
        unsafe { (self.api.set_real_input_derivatives.unwrap())(self.c, &vr, 1, &order, &value) }
    }

    pub fn get_real_output_derivatives(&self, vr: u32, order: i32) -> (fmi2Status, f64) {
        let mut value = f64::NAN;
        let status = unsafe {
            (self.api.get_real_output_derivatives.unwrap())(self.c, &vr, 1, &order, &mut value)
        };
        (status, value)
    }

    pub fn get_directional_derivative(&self, unknown: u32, known: u32) -> (fmi2Status, f64) {
        let (seed, mut value) = (1.0, f64::NAN);
        let status = unsafe {
            (self.api.get_directional_derivative.unwrap())(
                self.c, &unknown, 1, &known, 1, &seed, &mut value,
            )
        };
        (status, value)
    }

    /// Exactly one message since the last check, from this instance, with `status` and
    /// containing every one of `parts`.
    pub fn expect_one(&self, status: fmi2Status, parts: &[&str]) -> Record {
        let r = self.log.expect_one(status, parts);
        assert_eq!(r.instance, self.name, "instance name of {r:?}");
        r
    }

    /// `fmi2FreeInstance` now (also what `Drop` does).
    pub fn free(mut self) {
        self.free_now();
    }

    fn free_now(&mut self) {
        if !self.c.is_null() {
            unsafe { (self.api.free_instance.unwrap())(self.c) };
            self.c = ptr::null_mut();
        }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        self.free_now();
    }
}

// An `fmi2FMUstate` is an opaque handle that the FMU checks before using (a foreign one is
// refused with fmi2Error), so these wrappers pass it on without being `unsafe`.
#[allow(clippy::not_unsafe_ptr_arg_deref)]
impl Fmu {
    fmu_calls! {
        /// `fmi2GetFMUstate` into `*state` (NULL: a new state); the status.
        get_state_into(state: &mut fmi2FMUstate) -> fmi2Status = get_fmu_state;
    }

    /// A new FMU state; panics unless OK.
    pub fn new_state(&self) -> fmi2FMUstate {
        let mut state: fmi2FMUstate = ptr::null_mut();
        let s = self.get_state_into(&mut state);
        assert_eq!(
            s,
            OK,
            "{}: fmi2GetFMUstate: {:#?}",
            self.name,
            self.log.take()
        );
        assert!(!state.is_null());
        state
    }

    fmu_calls! {
        set_state(state: fmi2FMUstate) -> fmi2Status = set_fmu_state;
        free_state(state: &mut fmi2FMUstate) -> fmi2Status = free_fmu_state;
    }

    /// The bytes of `fmi2SerializeFMUstate`; panics unless size and serialize are OK.
    pub fn serialize(&self, state: fmi2FMUstate) -> Vec<u8> {
        let mut size = 0usize;
        let s = unsafe { (self.api.serialized_fmu_state_size.unwrap())(self.c, state, &mut size) };
        assert_eq!(
            s,
            OK,
            "{}: fmi2SerializedFMUstateSize: {:#?}",
            self.name,
            self.log.take()
        );
        let mut bytes = vec![0 as fmi2Byte; size];
        let s = unsafe {
            (self.api.serialize_fmu_state.unwrap())(self.c, state, bytes.as_mut_ptr(), size)
        };
        assert_eq!(
            s,
            OK,
            "{}: fmi2SerializeFMUstate: {:#?}",
            self.name,
            self.log.take()
        );
        bytes.iter().map(|&b| b as u8).collect()
    }

    /// `fmi2DeSerializeFMUstate` of `bytes` into a new state; panics unless OK.
    pub fn deserialize(&self, bytes: &[u8]) -> fmi2FMUstate {
        let mut state: fmi2FMUstate = ptr::null_mut();
        let s = unsafe {
            (self.api.deserialize_fmu_state.unwrap())(
                self.c,
                bytes.as_ptr().cast(),
                bytes.len(),
                &mut state,
            )
        };
        assert_eq!(
            s,
            OK,
            "{}: fmi2DeSerializeFMUstate: {:#?}",
            self.name,
            self.log.take()
        );
        state
    }
}
