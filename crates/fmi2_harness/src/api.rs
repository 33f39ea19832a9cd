//! [`Api`]: every `fmi2*` function of a loaded shared library, resolved by its C name.

use std::path::{Path, PathBuf};

use fmi2::sys::*;
use libloading::Library;

macro_rules! api {
    ($(
        $(#[$group_doc:meta])* $group:ident, required = $required:literal {
            $($field:ident: $ty:ident = $name:literal;)*
        }
    )*) => {
        /// Every FMI 2.0 function of an FMU's shared library. The common and Co-Simulation
        /// functions must all be there; the Model Exchange ones are `None` when the library
        /// does not export them (a Co-Simulation-only FMU).
        pub struct Api {
            $($(pub $field: $ty,)*)*
            pub path: PathBuf,
            _library: Library,
        }

        $(
            $(#[$group_doc])*
            pub const $group: &[&str] = &[$($name),*];
        )*

        impl Api {
            /// Loads the library at `path` and resolves every symbol of the lists.
            pub fn load(path: &Path) -> Result<Api, String> {
                // SAFETY: loading a cdylib of this workspace; its initialisers are Rust's
                // (none).
                let library = unsafe { Library::new(path) }
                    .map_err(|e| format!("cannot load {}: {e}", path.display()))?;
                $($(
                    // SAFETY: the symbol is the function of the standard's header with this
                    // exact type (checked at compile time by `export_fmi2!`).
                    let $field: $ty = unsafe { library.get::<$ty>(concat!($name, "\0").as_bytes()) }
                        .ok()
                        .and_then(|symbol| *symbol);
                    if $required && $field.is_none() {
                        return Err(format!("{}: symbol {} not found", path.display(), $name));
                    }
                )*)*
                Ok(Api { $($($field,)*)* path: path.to_owned(), _library: library })
            }
        }
    };
}

api! {
    /// The C names of the FMI 2.0 functions every FMU exports, Co-Simulation or Model Exchange
    /// (FMI 2.0.4 section 2.1: "common functions"): 25.
    COMMON_SYMBOLS, required = true {
        get_types_platform: fmi2GetTypesPlatformTYPE = "fmi2GetTypesPlatform";
        get_version: fmi2GetVersionTYPE = "fmi2GetVersion";
        set_debug_logging: fmi2SetDebugLoggingTYPE = "fmi2SetDebugLogging";
        instantiate: fmi2InstantiateTYPE = "fmi2Instantiate";
        free_instance: fmi2FreeInstanceTYPE = "fmi2FreeInstance";
        setup_experiment: fmi2SetupExperimentTYPE = "fmi2SetupExperiment";
        enter_initialization_mode: fmi2EnterInitializationModeTYPE =
            "fmi2EnterInitializationMode";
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
        get_directional_derivative: fmi2GetDirectionalDerivativeTYPE =
            "fmi2GetDirectionalDerivative";
    }
    /// The C names of the Co-Simulation functions (FMI 2.0.4 section 4.2): 9.
    CO_SIMULATION_SYMBOLS, required = true {
        set_real_input_derivatives: fmi2SetRealInputDerivativesTYPE =
            "fmi2SetRealInputDerivatives";
        get_real_output_derivatives: fmi2GetRealOutputDerivativesTYPE =
            "fmi2GetRealOutputDerivatives";
        do_step: fmi2DoStepTYPE = "fmi2DoStep";
        cancel_step: fmi2CancelStepTYPE = "fmi2CancelStep";
        get_status: fmi2GetStatusTYPE = "fmi2GetStatus";
        get_real_status: fmi2GetRealStatusTYPE = "fmi2GetRealStatus";
        get_integer_status: fmi2GetIntegerStatusTYPE = "fmi2GetIntegerStatus";
        get_boolean_status: fmi2GetBooleanStatusTYPE = "fmi2GetBooleanStatus";
        get_string_status: fmi2GetStringStatusTYPE = "fmi2GetStringStatus";
    }
    /// The C names of the Model Exchange functions (FMI 2.0.4 section 3.2): 10.
    MODEL_EXCHANGE_SYMBOLS, required = false {
        set_time: fmi2SetTimeTYPE = "fmi2SetTime";
        set_continuous_states: fmi2SetContinuousStatesTYPE = "fmi2SetContinuousStates";
        enter_event_mode: fmi2EnterEventModeTYPE = "fmi2EnterEventMode";
        new_discrete_states: fmi2NewDiscreteStatesTYPE = "fmi2NewDiscreteStates";
        enter_continuous_time_mode: fmi2EnterContinuousTimeModeTYPE =
            "fmi2EnterContinuousTimeMode";
        completed_integrator_step: fmi2CompletedIntegratorStepTYPE =
            "fmi2CompletedIntegratorStep";
        get_derivatives: fmi2GetDerivativesTYPE = "fmi2GetDerivatives";
        get_event_indicators: fmi2GetEventIndicatorsTYPE = "fmi2GetEventIndicators";
        get_continuous_states: fmi2GetContinuousStatesTYPE = "fmi2GetContinuousStates";
        get_nominals_of_continuous_states: fmi2GetNominalsOfContinuousStatesTYPE =
            "fmi2GetNominalsOfContinuousStates";
    }
}
