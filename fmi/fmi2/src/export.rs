//! [`export_fmi2!`] (and its older name [`export_fmi2_cosimulation!`]): the C symbols of an
//! FMI 2.0 FMU, Co-Simulation only or Co-Simulation and Model Exchange in one library.

/// Exports every FMI 2.0 common and Co-Simulation function for a model type implementing
/// [`CoSimModel`](crate::CoSimModel); with `model_exchange`, also every Model Exchange
/// function for a model implementing [`ModelExchange`](crate::ModelExchange).
///
/// ```ignore
/// // Co-Simulation only (fmi2Instantiate refuses fmuType = fmi2ModelExchange):
/// fmi2::export_fmi2!(my_crate::Controller);
/// // Both interface types (each instance is one or the other, as its fmuType says):
/// fmi2::export_fmi2!(my_crate::Plant, model_exchange);
/// ```
///
/// Invoke it once per shared library (the symbols are `#[no_mangle]`). Each generated
/// `fmi2Xxx` calls [`crate::ffi`]'s generic function of the same name (with
/// `model_exchange`, `fmi2Instantiate` and `fmi2ExitInitializationMode` call the `_me`
/// variants, which know about Model Exchange instances).
///
/// No argument list is written here: the table of [`fmi2_functions!`](crate::fmi2_functions)
/// gives each function's C name, its header type `fmi2XxxTYPE`, its `ffi` function and its
/// arity only, and the generated function's parameter and return types are read off the
/// header type through `fmi_core::export::CSignature`. So
/// the C signature of each function is the standard header's, and the Rust signature of the
/// implementation is written once, in `ffi`; a mismatch between the two does not compile
/// (the call would not type-check), and each generated function is also assigned to the
/// header's `fmi2XxxTYPE` at compile time.
///
/// A trailing `unmangled` (`export_fmi2!(M, unmangled)`, `export_fmi2!(M, model_exchange,
/// unmangled)`) generates the same functions without `#[no_mangle]`, as ordinary Rust items of
/// the enclosing module: for tests, or to hold the functions of a second model in a process
/// that already exports another FMU's symbols.
#[macro_export]
macro_rules! export_fmi2 {
    ($($form:tt)*) => {
        $crate::__core::export_glue!([$crate] __fmi2_exports __Fmi2ExportedModel
            [$crate::fmi2_functions] $($form)*);
    };
}

/// The Co-Simulation-only form of [`export_fmi2!`] under its older name:
/// `export_fmi2_cosimulation!(M)` is `export_fmi2!(M)`, `export_fmi2_cosimulation!(M,
/// unmangled)` is `export_fmi2!(M, unmangled)`.
#[macro_export]
macro_rules! export_fmi2_cosimulation {
    ($model:ty, unmangled) => {
        $crate::export_fmi2!($model, unmangled);
    };
    ($model:ty) => {
        $crate::export_fmi2!($model);
    };
}
