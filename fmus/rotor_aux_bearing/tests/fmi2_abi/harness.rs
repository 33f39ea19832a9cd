//! Calling the real `librotor_aux_bearing_fmu.so` the way an importer does: `dlopen`, every
//! `fmi2*` symbol by its C name, a recording logger, and a thin wrapper around one instance.
//!
//! Shared by `tests/fmi2_abi.rs` and `benches/dostep.rs` (which includes this file by path).
#![allow(dead_code)]

use std::ffi::{c_char, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::ptr;
use std::sync::{Mutex, OnceLock};

pub use fmi2::sys::*;
use libloading::Library;

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;
pub const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

/// File name of the cdylib on this platform.
pub const LIBRARY_FILE: &str = "librotor_aux_bearing_fmu.so";

macro_rules! api {
    ($($field:ident: $ty:ident = $name:literal;)*) => {
        /// Every exported function of the FMU, resolved by its C name.
        pub struct Api {
            $(pub $field: $ty,)*
            pub path: PathBuf,
            _library: Library,
        }

        /// The C names of every function an FMI 2.0 Co-Simulation and Model Exchange FMU exports.
        pub const SYMBOLS: &[&str] = &[$($name),*];

        impl Api {
            /// Loads the library at `path` and resolves every symbol of [`SYMBOLS`].
            pub fn load(path: &Path) -> Result<Api, String> {
                // SAFETY: loading our own cdylib; its initialisers are Rust's (none).
                let library = unsafe { Library::new(path) }
                    .map_err(|e| format!("cannot load {}: {e}", path.display()))?;
                $(
                    // SAFETY: the symbol is the function of the standard's header with this
                    // exact type (checked at compile time by the export macro).
                    let $field: $ty = unsafe {
                        *library
                            .get::<$ty>(concat!($name, "\0").as_bytes())
                            .map_err(|e| format!("{}: symbol {} not found: {e}",
                                path.display(), $name))?
                    };
                    if $field.is_none() {
                        return Err(format!("{}: symbol {} is NULL", path.display(), $name));
                    }
                )*
                Ok(Api { $($field,)* path: path.to_owned(), _library: library })
            }
        }
    };
}

api! {
    get_types_platform: fmi2GetTypesPlatformTYPE = "fmi2GetTypesPlatform";
    get_version: fmi2GetVersionTYPE = "fmi2GetVersion";
    set_debug_logging: fmi2SetDebugLoggingTYPE = "fmi2SetDebugLogging";
    instantiate: fmi2InstantiateTYPE = "fmi2Instantiate";
    free_instance: fmi2FreeInstanceTYPE = "fmi2FreeInstance";
    setup_experiment: fmi2SetupExperimentTYPE = "fmi2SetupExperiment";
    enter_initialization_mode: fmi2EnterInitializationModeTYPE = "fmi2EnterInitializationMode";
    exit_initialization_mode: fmi2ExitInitializationModeTYPE = "fmi2ExitInitializationMode";
    terminate: fmi2TerminateTYPE = "fmi2Terminate";
    reset: fmi2ResetTYPE = "fmi2Reset";
    get_real: fmi2GetRealTYPE = "fmi2GetReal";
    get_integer: fmi2GetIntegerTYPE = "fmi2GetInteger";
    get_boolean: fmi2GetBooleanTYPE = "fmi2GetBoolean";
    get_string: fmi2GetStringTYPE = "fmi2GetString";
    set_real: fmi2SetRealTYPE = "fmi2SetReal";
    set_integer: fmi2SetIntegerTYPE = "fmi2SetInteger";
    set_boolean: fmi2SetBooleanTYPE = "fmi2SetBoolean";
    set_string: fmi2SetStringTYPE = "fmi2SetString";
    get_fmu_state: fmi2GetFMUstateTYPE = "fmi2GetFMUstate";
    set_fmu_state: fmi2SetFMUstateTYPE = "fmi2SetFMUstate";
    free_fmu_state: fmi2FreeFMUstateTYPE = "fmi2FreeFMUstate";
    serialized_fmu_state_size: fmi2SerializedFMUstateSizeTYPE = "fmi2SerializedFMUstateSize";
    serialize_fmu_state: fmi2SerializeFMUstateTYPE = "fmi2SerializeFMUstate";
    deserialize_fmu_state: fmi2DeSerializeFMUstateTYPE = "fmi2DeSerializeFMUstate";
    get_directional_derivative: fmi2GetDirectionalDerivativeTYPE = "fmi2GetDirectionalDerivative";
    set_real_input_derivatives: fmi2SetRealInputDerivativesTYPE = "fmi2SetRealInputDerivatives";
    get_real_output_derivatives: fmi2GetRealOutputDerivativesTYPE = "fmi2GetRealOutputDerivatives";
    do_step: fmi2DoStepTYPE = "fmi2DoStep";
    cancel_step: fmi2CancelStepTYPE = "fmi2CancelStep";
    get_status: fmi2GetStatusTYPE = "fmi2GetStatus";
    get_real_status: fmi2GetRealStatusTYPE = "fmi2GetRealStatus";
    get_integer_status: fmi2GetIntegerStatusTYPE = "fmi2GetIntegerStatus";
    get_boolean_status: fmi2GetBooleanStatusTYPE = "fmi2GetBooleanStatus";
    get_string_status: fmi2GetStringStatusTYPE = "fmi2GetStringStatus";
    set_time: fmi2SetTimeTYPE = "fmi2SetTime";
    set_continuous_states: fmi2SetContinuousStatesTYPE = "fmi2SetContinuousStates";
    enter_event_mode: fmi2EnterEventModeTYPE = "fmi2EnterEventMode";
    new_discrete_states: fmi2NewDiscreteStatesTYPE = "fmi2NewDiscreteStates";
    enter_continuous_time_mode: fmi2EnterContinuousTimeModeTYPE = "fmi2EnterContinuousTimeMode";
    completed_integrator_step: fmi2CompletedIntegratorStepTYPE = "fmi2CompletedIntegratorStep";
    get_derivatives: fmi2GetDerivativesTYPE = "fmi2GetDerivatives";
    get_event_indicators: fmi2GetEventIndicatorsTYPE = "fmi2GetEventIndicators";
    get_continuous_states: fmi2GetContinuousStatesTYPE = "fmi2GetContinuousStates";
    get_nominals_of_continuous_states: fmi2GetNominalsOfContinuousStatesTYPE =
        "fmi2GetNominalsOfContinuousStates";
}

/// Where cargo put the cdylib of the profile this executable was built with:
/// `target/<profile>/deps/<exe>` → `target/<profile>/deps/librotor_aux_bearing_fmu.so`, which
/// `cargo test`/`cargo bench` rebuild together with this executable (the copy in
/// `target/<profile>/` is only refreshed by `cargo build` and may be stale), else
/// `target/<profile>/librotor_aux_bearing_fmu.so`. `ROTOR_AUX_BEARING_SO` overrides both.
pub fn library_path() -> Result<PathBuf, String> {
    if let Some(path) = std::env::var_os("ROTOR_AUX_BEARING_SO") {
        return Ok(PathBuf::from(path));
    }
    let exe = std::env::current_exe().map_err(|e| format!("current_exe: {e}"))?;
    let deps = exe
        .parent()
        .ok_or_else(|| format!("{} has no parent directory", exe.display()))?;
    let mut candidates = vec![deps.join(LIBRARY_FILE)];
    if let Some(profile_dir) = deps.parent() {
        candidates.push(profile_dir.join(LIBRARY_FILE));
    }
    candidates
        .iter()
        .find(|p| p.is_file())
        .cloned()
        .ok_or_else(|| {
            format!(
                "the FMU's shared library was not found (looked for {}). It is the cdylib of this \
             crate: build it with `cargo build --release` (or the profile of this test) first, \
             or point ROTOR_AUX_BEARING_SO at it",
                candidates
                    .iter()
                    .map(|p| p.display().to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })
}

/// The library, loaded once per process (it stays loaded: instances may outlive any scope).
pub fn api() -> &'static Api {
    static API: OnceLock<Api> = OnceLock::new();
    API.get_or_init(|| {
        let path = library_path().unwrap_or_else(|e| panic!("{e}"));
        Api::load(&path).unwrap_or_else(|e| panic!("{e}"))
    })
}

// ----- a recording logger ------------------------------------------------------------------

#[derive(Clone, Debug)]
pub struct Record {
    pub instance: String,
    pub status: fmi2Status,
    pub category: String,
    /// The message as printf would print it (the FMU passes no variadic arguments).
    pub message: String,
}

#[derive(Default)]
pub struct Recorder {
    records: Mutex<Vec<Record>>,
    /// Formats with a conversion specification other than `%%` (would crash a printf importer).
    unsafe_formats: Mutex<Vec<String>>,
}

/// `format` printed by printf without arguments; `None` if it has a conversion specification.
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

/// The logger. Rust cannot define a C-variadic function; the FMU never passes variadic
/// arguments, and on x86-64 System V (and AArch64) a call through the variadic pointer type
/// with only the fixed arguments reaches this non-variadic function correctly.
extern "C" fn record(
    env: fmi2ComponentEnvironment,
    instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    // SAFETY: `env` is the `Recorder` of `callbacks`, alive as long as the instance.
    let recorder = unsafe { &*(env as *const Recorder) };
    let text = |p: *const c_char| {
        if p.is_null() {
            "<NULL>".to_owned()
        } else {
            // SAFETY: the FMU passes NUL-terminated strings.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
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

impl Recorder {
    pub fn callbacks(&self) -> fmi2CallbackFunctions {
        type Plain =
            extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String);
        let plain: Plain = record;
        fmi2CallbackFunctions {
            // SAFETY: see `record`.
            logger: Some(unsafe {
                std::mem::transmute::<
                    Plain,
                    unsafe extern "C" fn(
                        fmi2ComponentEnvironment,
                        fmi2String,
                        fmi2Status,
                        fmi2String,
                        fmi2String,
                        ...
                    ),
                >(plain)
            }),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: self as *const Recorder as *mut c_void,
        }
    }

    /// Every record so far, removed from the recorder.
    pub fn take(&self) -> Vec<Record> {
        let formats = std::mem::take(&mut *self.unsafe_formats.lock().unwrap());
        assert!(
            formats.is_empty(),
            "log messages unsafe as printf formats: {formats:?}"
        );
        std::mem::take(&mut *self.records.lock().unwrap())
    }

    /// The records since the last `take` are exactly one, with `status`, the standard category
    /// of that status, and a message containing every one of `parts`.
    pub fn expect_one(&self, status: fmi2Status, parts: &[&str]) -> Record {
        let records = self.take();
        assert_eq!(
            records.len(),
            1,
            "expected exactly one log message containing {parts:?}, got {records:#?}"
        );
        let r = records.into_iter().next().unwrap();
        assert_eq!(r.status, status, "status of {r:?}");
        let category = match status {
            DISCARD => "logStatusDiscard",
            ERROR => "logStatusError",
            FATAL => "logStatusFatal",
            _ => r.category.as_str(),
        };
        assert_eq!(r.category, category, "category of {r:?}");
        for part in parts {
            assert!(
                r.message.contains(part),
                "message {:?} lacks {part:?}",
                r.message
            );
        }
        r
    }

    /// Nothing was logged since the last `take`.
    pub fn expect_silent(&self) {
        let records = self.take();
        assert!(records.is_empty(), "unexpected log messages: {records:#?}");
    }
}

// ----- one instance -------------------------------------------------------------------------

pub fn guid() -> CString {
    CString::new(rotor_aux_bearing::GUID).unwrap()
}

/// One instance of the FMU with its own recording logger; freed on drop.
pub struct Fmu {
    pub c: fmi2Component,
    pub api: &'static Api,
    pub name: String,
    /// Boxed: the FMU keeps its address as `componentEnvironment`.
    pub log: Box<Recorder>,
}

// SAFETY: an instance has no thread affinity (FMI.md: no global mutable state); `Fmu` is used
// by one thread at a time.
unsafe impl Send for Fmu {}

impl Fmu {
    /// A Co-Simulation instance with the right GUID, no resources and `loggingOn` as given.
    pub fn new(name: &str, logging_on: bool) -> Fmu {
        let api = api();
        let log = Box::<Recorder>::default();
        let functions = log.callbacks();
        let c_name = CString::new(name).unwrap();
        let guid = guid();
        // SAFETY: valid strings and callbacks, all alive during the call.
        let c = unsafe {
            (api.instantiate.unwrap())(
                c_name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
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
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap())
            .collect();
        let pointers: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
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
            (self.api.setup_experiment.unwrap())(
                self.c,
                tolerance.is_some() as fmi2Boolean,
                tolerance.unwrap_or(0.0),
                start,
                stop.is_some() as fmi2Boolean,
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn enter_init(&self) -> fmi2Status {
        unsafe { (self.api.enter_initialization_mode.unwrap())(self.c) }
    }

    pub fn exit_init(&self) -> fmi2Status {
        unsafe { (self.api.exit_initialization_mode.unwrap())(self.c) }
    }

    /// SetupExperiment(start 0, no stop), Enter and Exit: all OK and silent.
    pub fn initialize(&self) {
        assert_eq!(self.setup(None, 0.0, None), OK);
        assert_eq!(self.enter_init(), OK);
        assert_eq!(self.exit_init(), OK, "{:#?}", self.log.take());
        self.log.expect_silent();
    }

    pub fn terminate(&self) -> fmi2Status {
        unsafe { (self.api.terminate.unwrap())(self.c) }
    }

    pub fn reset(&self) -> fmi2Status {
        unsafe { (self.api.reset.unwrap())(self.c) }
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
        let (status, v) = self.get_real(&[vr]);
        assert_eq!(status, OK, "fmi2GetReal(vr {vr}): {:#?}", self.log.take());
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
        let (status, v) = self.get_integer(&[vr]);
        assert_eq!(
            status,
            OK,
            "fmi2GetInteger(vr {vr}): {:#?}",
            self.log.take()
        );
        v[0]
    }

    pub fn get_boolean(&self, vrs: &[u32]) -> (fmi2Status, Vec<fmi2Boolean>) {
        let mut out = vec![-7; vrs.len()];
        let status = unsafe {
            (self.api.get_boolean.unwrap())(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        (status, out)
    }

    pub fn boolean(&self, vr: u32) -> bool {
        let (status, v) = self.get_boolean(&[vr]);
        assert_eq!(
            status,
            OK,
            "fmi2GetBoolean(vr {vr}): {:#?}",
            self.log.take()
        );
        v[0] != 0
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

    pub fn cancel_step(&self) -> fmi2Status {
        unsafe { (self.api.cancel_step.unwrap())(self.c) }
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

// ----- additions for tests/fmi2_stress.rs and tests/fmi2_fuzz.rs ------------------------------

/// The standard's log-category names.
pub const LOG_CATEGORIES: &[&str] = &[
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logAll",
];

/// Value references of every Real, Integer (incl. enumerations) and Boolean variable with
/// causality output, in table order.
pub fn output_vrs() -> (Vec<u32>, Vec<u32>, Vec<u32>) {
    use model_description::{BaseType, Causality};
    let mut out = (Vec::new(), Vec::new(), Vec::new());
    for v in rotor_aux_bearing::interface::VARIABLES {
        if v.causality != Causality::Output {
            continue;
        }
        match v.base_type {
            BaseType::Real => out.0.push(v.value_reference),
            BaseType::Integer | BaseType::Enumeration(_) => out.1.push(v.value_reference),
            BaseType::Boolean => out.2.push(v.value_reference),
        }
    }
    out
}

/// Every output of `f`, bit for bit (Reals as `to_bits`), in one vector; panics unless all
/// three getters return OK.
pub fn output_bits(f: &Fmu) -> Vec<u64> {
    let (reals, ints, bools) = output_vrs();
    let (s, r) = f.get_real(&reals);
    assert_eq!(s, OK, "{}: fmi2GetReal: {:#?}", f.name, f.log.take());
    let (s, i) = f.get_integer(&ints);
    assert_eq!(s, OK, "{}: fmi2GetInteger: {:#?}", f.name, f.log.take());
    let (s, b) = f.get_boolean(&bools);
    assert_eq!(s, OK, "{}: fmi2GetBoolean: {:#?}", f.name, f.log.take());
    r.iter()
        .map(|x| x.to_bits())
        .chain(i.iter().map(|&x| x as u32 as u64))
        .chain(b.iter().map(|&x| x as u32 as u64))
        .collect()
}

impl Fmu {
    /// `fmi2GetFMUstate` into `*state` (NULL: a new state); the status.
    pub fn get_state_into(&self, state: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api.get_fmu_state.unwrap())(self.c, state) }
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

    pub fn set_state(&self, state: fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api.set_fmu_state.unwrap())(self.c, state) }
    }

    pub fn free_state(&self, state: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { (self.api.free_fmu_state.unwrap())(self.c, state) }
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
