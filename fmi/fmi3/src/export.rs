//! [`export_fmi3!`]: the C symbols of an FMI 3.0 FMU, every function of `fmi3Functions.h`.

/// Exports every FMI 3.0 function for a model type implementing
/// `fmi_core::CoSimModel`; with `model_exchange`, the Model Exchange functions work for a
/// model implementing `fmi_core::ModelExchange` (without it they exist, as importers resolve
/// every symbol, and refuse: `fmi3InstantiateModelExchange` returns NULL).
///
/// ```ignore
/// fmi3::export_fmi3!(my_crate::Controller);                 // Co-Simulation
/// fmi3::export_fmi3!(my_crate::Plant, model_exchange);      // Co-Simulation and Model Exchange
/// ```
///
/// Invoke it once per shared library, beside `fmi2::export_fmi2!` (the symbols are
/// `#[no_mangle]`, the names of the two standards do not overlap). As in the FMI 2.0 glue, no
/// argument list is written here: the table of [`fmi3_functions!`](crate::fmi3_functions)
/// gives each function's C name, header type `fmi3XxxTYPE`, `ffi` function and arity; the
/// parameter and return types are read off the header type through
/// `fmi_core::export::CSignature`, and each generated function is assigned to the
/// header's type at compile time, so a signature that differs from the header's does not
/// compile. A trailing `unmangled` generates the same functions without `#[no_mangle]`.
#[macro_export]
macro_rules! export_fmi3 {
    ($($form:tt)*) => {
        $crate::__core::export_glue!([$crate] __fmi3_exports __Fmi3ExportedModel
            [$crate::fmi3_functions] $($form)*);
    };
}
