//! What the in-process tests of the adapter (`state_tests`, `me_tests`) share: a logger that
//! keeps every message, and an instance of this FMU created through the generic glue.

use std::ffi::{c_char, CStr, CString};
use std::ptr;
use std::sync::Mutex;

use fmi2::sys::*;

/// Messages of an instance as (status, category, message).
#[derive(Default)]
pub(super) struct Log(pub(super) Mutex<Vec<(fmi2Status, String, String)>>);

/// Called through the variadic `fmi2CallbackLogger` type with no variadic arguments (the glue
/// passes none), which reaches this non-variadic function on x86-64 and AArch64.
extern "C" fn logger(
    env: fmi2ComponentEnvironment,
    _instance: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    let log = unsafe { &*(env as *const Log) };
    let text = |p: fmi2String| {
        unsafe { CStr::from_ptr(p as *const c_char) }
            .to_string_lossy()
            .replace("%%", "%")
    };
    log.0
        .lock()
        .unwrap()
        .push((status, text(category), text(message)));
}

/// An `fmi2Instantiate` entry of the glue (`fmi2::ffi::instantiate`, `instantiate_me`).
pub(super) type Instantiate = unsafe fn(
    fmi2String,
    fmi2Type,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2Boolean,
) -> fmi2Component;

/// An instance named "rotor" of this FMU, created by `instantiate` as `fmu_type` with the
/// logger writing into `log` (which must outlive it), no resource location, not visible and
/// logging on; it must be created.
pub(super) fn instantiate(
    instantiate: Instantiate,
    fmu_type: fmi2Type,
    log: &Log,
) -> fmi2Component {
    let functions = fmi2::test_support::callbacks(logger, log);
    let name = CString::new("rotor").unwrap();
    let guid = CString::new(crate::GUID).unwrap();
    let c = unsafe {
        instantiate(
            name.as_ptr(),
            fmu_type,
            guid.as_ptr(),
            ptr::null(),
            &functions,
            0,
            1,
        )
    };
    assert!(!c.is_null());
    c
}
