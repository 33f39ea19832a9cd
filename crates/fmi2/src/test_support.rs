//! Test support shared by the glue's and the models' unit tests: importer callbacks whose
//! logger records into a value of the test's own.

use std::ffi::c_void;

use crate::sys::*;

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
