//! Raw pointers from the importer turned into checked slices, values and strings; shared by
//! the FMI 2.0 and the FMI 3.0 glue (an `Err` is an Error [`Failure`]). A NULL pointer with a
//! non-zero length is refused naming the argument.
//!
//! # Safety
//! The importer must pass pointers that are NULL or valid for the lengths it passes, as both
//! standards require.

#![allow(clippy::missing_safety_doc)]

use std::ffi::{c_char, CStr};

use crate::Failure;

/// `n` elements at `ptr` as a slice; NULL is allowed only for `n == 0`.
pub unsafe fn input<'a, T>(
    ptr: *const T,
    n: usize,
    name: &str,
    count: &str,
) -> Result<&'a [T], Failure> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(Failure::error(format!(
            "argument {name} is NULL but {count} = {n}"
        )));
    }
    if !ptr.is_aligned()
        || n.checked_mul(size_of::<T>())
            .is_none_or(|b| b > isize::MAX as usize)
    {
        return Err(Failure::error(format!(
            "argument {name} is not a valid array of {count} = {n} elements"
        )));
    }
    // SAFETY: non-NULL, aligned, and the importer guarantees `n` readable elements.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// `n` writable elements at `ptr`; NULL is allowed only for `n == 0`.
pub unsafe fn output<'a, T>(
    ptr: *mut T,
    n: usize,
    name: &str,
    count: &str,
) -> Result<&'a mut [T], Failure> {
    if n == 0 {
        return Ok(&mut []);
    }
    unsafe { input(ptr as *const T, n, name, count)? };
    // SAFETY: checked by `input`; the importer guarantees `n` writable elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// The single value an out-pointer points to.
pub unsafe fn out_value<'a, T>(ptr: *mut T, name: &str) -> Result<&'a mut T, Failure> {
    if ptr.is_null() {
        return Err(Failure::error(format!("argument {name} is NULL")));
    }
    if !ptr.is_aligned() {
        return Err(Failure::error(format!("argument {name} is not aligned")));
    }
    // SAFETY: non-NULL and aligned; the importer guarantees it points to a `T`.
    Ok(unsafe { &mut *ptr })
}

/// A C string argument (lossy UTF-8), `None` for NULL.
pub unsafe fn c_str(ptr: *const c_char) -> Option<String> {
    // SAFETY: non-NULL strings are NUL-terminated, as the standard requires.
    (!ptr.is_null()).then(|| {
        unsafe { CStr::from_ptr(ptr) }
            .to_string_lossy()
            .into_owned()
    })
}

/// `n` C strings at `ptr` (lossy UTF-8), as `fmi2SetDebugLogging` and `fmi3SetDebugLogging`
/// pass their categories: the array is checked as by [`input`], and a NULL element is
/// refused naming it (`categories[1] is NULL`).
pub unsafe fn c_strings(
    ptr: *const *const c_char,
    n: usize,
    name: &str,
    count: &str,
) -> Result<Vec<String>, Failure> {
    let pointers = unsafe { input(ptr, n, name, count)? };
    pointers
        .iter()
        .enumerate()
        .map(|(i, &p)| {
            unsafe { c_str(p) }.ok_or_else(|| Failure::error(format!("{name}[{i}] is NULL")))
        })
        .collect()
}
