//! The table of every FMI 2.0 function, read by the export macro (`export_fmi2!`) and by the
//! test harness (`fmi_harness`), so that the list of functions is written once.

/// The table of every FMI 2.0 function, one row each: its group in the standard (`Common`,
/// `CoSimulation`, `ModelExchange`), its C name, the header's function-pointer type, the
/// [`crate::ffi`] function that implements it (for fmi2Instantiate and
/// fmi2ExitInitializationMode, `| ` the one of an FMU with Model Exchange too) and its arity.
/// `fmi2_functions!((path::to::macro) tokens…)` calls `path::to::macro! { tokens… rows… }`:
/// [`export_fmi2!`] makes the C functions of it, and the test harness (`fmi_harness`) the
/// symbols it loads, so the list of functions is written once.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi2_functions {
    (($($callback:tt)*) $($pass:tt)*) => {
        $($callback)*! { $($pass)*
            Common fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE = get_types_platform / 0;
            Common fmi2GetVersion: fmi2GetVersionTYPE = get_version / 0;
            Common fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE = set_debug_logging / 4;
            Common fmi2Instantiate: fmi2InstantiateTYPE = instantiate | instantiate_me / 7;
            Common fmi2FreeInstance: fmi2FreeInstanceTYPE = free_instance / 1;
            Common fmi2SetupExperiment: fmi2SetupExperimentTYPE = setup_experiment / 6;
            Common fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE
                = enter_initialization_mode / 1;
            Common fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE
                = exit_initialization_mode | exit_initialization_mode_me / 1;
            Common fmi2Terminate: fmi2TerminateTYPE = terminate / 1;
            Common fmi2Reset: fmi2ResetTYPE = reset / 1;
            Common fmi2GetReal: fmi2GetRealTYPE = get_real / 4;
            Common fmi2GetInteger: fmi2GetIntegerTYPE = get_integer / 4;
            Common fmi2GetBoolean: fmi2GetBooleanTYPE = get_boolean / 4;
            Common fmi2GetString: fmi2GetStringTYPE = get_string / 4;
            Common fmi2SetReal: fmi2SetRealTYPE = set_real / 4;
            Common fmi2SetInteger: fmi2SetIntegerTYPE = set_integer / 4;
            Common fmi2SetBoolean: fmi2SetBooleanTYPE = set_boolean / 4;
            Common fmi2SetString: fmi2SetStringTYPE = set_string / 4;
            Common fmi2GetFMUstate: fmi2GetFMUstateTYPE = get_fmu_state / 2;
            Common fmi2SetFMUstate: fmi2SetFMUstateTYPE = set_fmu_state / 2;
            Common fmi2FreeFMUstate: fmi2FreeFMUstateTYPE = free_fmu_state / 2;
            Common fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE
                = serialized_fmu_state_size / 3;
            Common fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE = serialize_fmu_state / 4;
            Common fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE
                = deserialize_fmu_state / 4;
            Common fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE
                = get_directional_derivative / 7;
            CoSimulation fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE
                = set_real_input_derivatives / 5;
            CoSimulation fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE
                = get_real_output_derivatives / 5;
            CoSimulation fmi2DoStep: fmi2DoStepTYPE = do_step / 4;
            CoSimulation fmi2CancelStep: fmi2CancelStepTYPE = cancel_step / 1;
            CoSimulation fmi2GetStatus: fmi2GetStatusTYPE = get_status / 3;
            CoSimulation fmi2GetRealStatus: fmi2GetRealStatusTYPE = get_real_status / 3;
            CoSimulation fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE = get_integer_status / 3;
            CoSimulation fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE = get_boolean_status / 3;
            CoSimulation fmi2GetStringStatus: fmi2GetStringStatusTYPE = get_string_status / 3;
            ModelExchange fmi2EnterEventMode: fmi2EnterEventModeTYPE = enter_event_mode / 1;
            ModelExchange fmi2NewDiscreteStates: fmi2NewDiscreteStatesTYPE
                = new_discrete_states / 2;
            ModelExchange fmi2EnterContinuousTimeMode: fmi2EnterContinuousTimeModeTYPE
                = enter_continuous_time_mode / 1;
            ModelExchange fmi2CompletedIntegratorStep: fmi2CompletedIntegratorStepTYPE
                = completed_integrator_step / 4;
            ModelExchange fmi2SetTime: fmi2SetTimeTYPE = set_time / 2;
            ModelExchange fmi2SetContinuousStates: fmi2SetContinuousStatesTYPE
                = set_continuous_states / 3;
            ModelExchange fmi2GetDerivatives: fmi2GetDerivativesTYPE = get_derivatives / 3;
            ModelExchange fmi2GetEventIndicators: fmi2GetEventIndicatorsTYPE
                = get_event_indicators / 3;
            ModelExchange fmi2GetContinuousStates: fmi2GetContinuousStatesTYPE
                = get_continuous_states / 3;
            ModelExchange fmi2GetNominalsOfContinuousStates: fmi2GetNominalsOfContinuousStatesTYPE
                = get_nominals_of_continuous_states / 3;
        }
    };
}
