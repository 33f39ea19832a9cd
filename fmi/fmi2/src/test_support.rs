//! Test support shared by the glue's and the models' unit tests and by `fmi_harness` (the
//! tests that load an FMU's shared library): importer callbacks, and a recording logger.

// The bindgen constants of the header keep their C names (`fmi2Status_fmi2Error`).
#![allow(non_upper_case_globals)]

use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::Mutex;

use crate::sys::*;

/// The non-finite reals a test sets, with how a message shows each (`{:?}`), for the tests
/// that every setter refuses them naming the value.
pub const NON_FINITE: [(f64, &str); 3] = [
    (f64::NAN, "NaN"),
    (f64::INFINITY, "inf"),
    (f64::NEG_INFINITY, "-inf"),
];

/// A logger without the variadic tail. The glue never passes variadic arguments (its messages
/// carry no format directives), and on the x86-64 and AArch64 calling conventions a
/// non-variadic callee reads the fixed arguments where a variadic caller puts them.
pub type PlainLogger =
    extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String);

/// Callbacks with `logger` and `environment` as the componentEnvironment; no memory functions.
pub fn callbacks<E>(logger: PlainLogger, environment: &E) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        // SAFETY: see `PlainLogger`.
        logger: Some(unsafe {
            std::mem::transmute::<
                PlainLogger,
                unsafe extern "C" fn(
                    fmi2ComponentEnvironment,
                    fmi2String,
                    fmi2Status,
                    fmi2String,
                    fmi2String,
                    ...
                ),
            >(logger)
        }),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: environment as *const E as *mut c_void,
    }
}

// ----- a recording logger ------------------------------------------------------------------

/// One call of the logger.
#[derive(Clone, Debug)]
pub struct Record {
    pub instance: String,
    pub status: fmi2Status,
    pub category: String,
    /// The message as printf would print it (the FMU passes no variadic arguments).
    pub message: String,
}

/// A logger's environment that keeps every message. Box it (or otherwise keep its address
/// stable) for as long as an instance may log: its address is the componentEnvironment.
#[derive(Default)]
pub struct Recorder {
    pub records: Mutex<Vec<Record>>,
    /// Formats with a conversion specification other than `%%` (would crash a printf
    /// importer).
    pub unsafe_formats: Mutex<Vec<String>>,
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

/// The recording logger (a [`PlainLogger`]: see there why it need not be variadic).
extern "C" fn record(
    env: fmi2ComponentEnvironment,
    instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    // SAFETY: `env` is the `Recorder` of `Recorder::callbacks`, alive as long as the instance.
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

impl Record {
    /// Asserts `status`, the standard category of that status (for fmi2Discard, fmi2Error and
    /// fmi2Fatal) and a message containing every one of `parts`.
    pub fn assert_is(&self, status: fmi2Status, parts: &[&str]) {
        assert_eq!(self.status, status, "status of {self:?}");
        let category = match status {
            fmi2Status_fmi2Discard => "logStatusDiscard",
            fmi2Status_fmi2Error => "logStatusError",
            fmi2Status_fmi2Fatal => "logStatusFatal",
            _ => self.category.as_str(),
        };
        assert_eq!(self.category, category, "category of {self:?}");
        for part in parts {
            assert!(
                self.message.contains(part),
                "message {:?} lacks {part:?}",
                self.message
            );
        }
    }
}

impl Recorder {
    /// Callbacks whose logger records into `self`.
    pub fn callbacks(&self) -> fmi2CallbackFunctions {
        callbacks(record, self)
    }

    /// Every record so far, removed from the recorder; panics if a message was unsafe as a
    /// printf format.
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
        r.assert_is(status, parts);
        r
    }

    /// Nothing was logged since the last `take`.
    pub fn expect_silent(&self) {
        let records = self.take();
        assert!(records.is_empty(), "unexpected log messages: {records:#?}");
    }
}

// ----- arguments from Rust values ------------------------------------------------------------

/// The arguments of fmi2SetupExperiment after the component, from Rust options: (
/// toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime).
pub fn experiment_arguments(
    tolerance: Option<f64>,
    start: f64,
    stop: Option<f64>,
) -> (fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) {
    (
        tolerance.is_some().into(),
        tolerance.unwrap_or(0.0),
        start,
        stop.is_some().into(),
        stop.unwrap_or(0.0),
    )
}

/// `names` as C strings and the pointers to them (valid while the first vector lives), for
/// the categories of fmi2SetDebugLogging.
pub fn c_strings(names: &[&str]) -> (Vec<CString>, Vec<fmi2String>) {
    let owned: Vec<CString> = names.iter().map(|c| CString::new(*c).unwrap()).collect();
    let pointers = owned.iter().map(|c| c.as_ptr()).collect();
    (owned, pointers)
}
