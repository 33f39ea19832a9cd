//! The table of every FMI 3.0 function, read by the export macro (`export_fmi3!`) and by the
//! test harness (`fmi_harness`), so that the list of functions is written once.

/// The table of every FMI 3.0 function (the 75 of `fmi3Functions.h`), one row each: its
/// group (`Common`, `ModelExchange`, `CoSimulation`), C name, header function type, the
/// [`crate::ffi`] function (`| ` the one of an FMU with Model Exchange too), its arity, and
/// for the Model Exchange functions the state-machine entry their Co-Simulation-only stub
/// refuses with. `fmi3_functions!((path::to::macro) tokens…)` calls
/// `path::to::macro! { tokens… rows… }`: [`export_fmi3!`] makes the C functions of it, and
/// the test harness the symbols it loads.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_functions {
    (($($callback:tt)*) $($pass:tt)*) => {
        $($callback)*! { $($pass)*
            Common fmi3GetVersion: fmi3GetVersionTYPE = get_version / 0;
            Common fmi3SetDebugLogging: fmi3SetDebugLoggingTYPE = set_debug_logging / 4;
            Common fmi3InstantiateModelExchange: fmi3InstantiateModelExchangeTYPE
                = instantiate_model_exchange | instantiate_model_exchange_me / 7;
            Common fmi3InstantiateCoSimulation: fmi3InstantiateCoSimulationTYPE
                = instantiate_co_simulation | instantiate_co_simulation_me / 12;
            Common fmi3InstantiateScheduledExecution: fmi3InstantiateScheduledExecutionTYPE
                = instantiate_scheduled_execution / 10;
            Common fmi3FreeInstance: fmi3FreeInstanceTYPE = free_instance / 1;
            Common fmi3EnterInitializationMode: fmi3EnterInitializationModeTYPE
                = enter_initialization_mode / 6;
            Common fmi3ExitInitializationMode: fmi3ExitInitializationModeTYPE
                = exit_initialization_mode | exit_initialization_mode_me / 1;
            Common fmi3EnterEventMode: fmi3EnterEventModeTYPE
                = enter_event_mode | enter_event_mode_me / 1;
            Common fmi3Terminate: fmi3TerminateTYPE = terminate / 1;
            Common fmi3Reset: fmi3ResetTYPE = reset / 1;
            Common fmi3GetFloat32: fmi3GetFloat32TYPE = get_float32 / 5;
            Common fmi3GetFloat64: fmi3GetFloat64TYPE = get_float64 | get_float64_me / 5;
            Common fmi3GetInt8: fmi3GetInt8TYPE = get_int8 / 5;
            Common fmi3GetUInt8: fmi3GetUInt8TYPE = get_uint8 / 5;
            Common fmi3GetInt16: fmi3GetInt16TYPE = get_int16 / 5;
            Common fmi3GetUInt16: fmi3GetUInt16TYPE = get_uint16 / 5;
            Common fmi3GetInt32: fmi3GetInt32TYPE = get_int32 / 5;
            Common fmi3GetUInt32: fmi3GetUInt32TYPE = get_uint32 / 5;
            Common fmi3GetInt64: fmi3GetInt64TYPE = get_int64 / 5;
            Common fmi3GetUInt64: fmi3GetUInt64TYPE = get_uint64 / 5;
            Common fmi3GetBoolean: fmi3GetBooleanTYPE = get_boolean / 5;
            Common fmi3GetString: fmi3GetStringTYPE = get_string / 5;
            Common fmi3GetBinary: fmi3GetBinaryTYPE = get_binary / 6;
            Common fmi3GetClock: fmi3GetClockTYPE = get_clock / 4;
            Common fmi3SetFloat32: fmi3SetFloat32TYPE = set_float32 / 5;
            Common fmi3SetFloat64: fmi3SetFloat64TYPE = set_float64 / 5;
            Common fmi3SetInt8: fmi3SetInt8TYPE = set_int8 / 5;
            Common fmi3SetUInt8: fmi3SetUInt8TYPE = set_uint8 / 5;
            Common fmi3SetInt16: fmi3SetInt16TYPE = set_int16 / 5;
            Common fmi3SetUInt16: fmi3SetUInt16TYPE = set_uint16 / 5;
            Common fmi3SetInt32: fmi3SetInt32TYPE = set_int32 / 5;
            Common fmi3SetUInt32: fmi3SetUInt32TYPE = set_uint32 / 5;
            Common fmi3SetInt64: fmi3SetInt64TYPE = set_int64 / 5;
            Common fmi3SetUInt64: fmi3SetUInt64TYPE = set_uint64 / 5;
            Common fmi3SetBoolean: fmi3SetBooleanTYPE = set_boolean / 5;
            Common fmi3SetString: fmi3SetStringTYPE = set_string / 5;
            Common fmi3SetBinary: fmi3SetBinaryTYPE = set_binary / 6;
            Common fmi3SetClock: fmi3SetClockTYPE = set_clock / 4;
            Common fmi3GetNumberOfVariableDependencies: fmi3GetNumberOfVariableDependenciesTYPE
                = get_number_of_variable_dependencies / 3;
            Common fmi3GetVariableDependencies: fmi3GetVariableDependenciesTYPE
                = get_variable_dependencies / 7;
            Common fmi3GetFMUState: fmi3GetFMUStateTYPE = get_fmu_state / 2;
            Common fmi3SetFMUState: fmi3SetFMUStateTYPE = set_fmu_state / 2;
            Common fmi3FreeFMUState: fmi3FreeFMUStateTYPE = free_fmu_state / 2;
            Common fmi3SerializedFMUStateSize: fmi3SerializedFMUStateSizeTYPE
                = serialized_fmu_state_size / 3;
            Common fmi3SerializeFMUState: fmi3SerializeFMUStateTYPE = serialize_fmu_state / 4;
            Common fmi3DeserializeFMUState: fmi3DeserializeFMUStateTYPE
                = deserialize_fmu_state / 4;
            Common fmi3GetDirectionalDerivative: fmi3GetDirectionalDerivativeTYPE
                = get_directional_derivative / 9;
            Common fmi3GetAdjointDerivative: fmi3GetAdjointDerivativeTYPE
                = get_adjoint_derivative / 9;
            Common fmi3EnterConfigurationMode: fmi3EnterConfigurationModeTYPE
                = enter_configuration_mode / 1;
            Common fmi3ExitConfigurationMode: fmi3ExitConfigurationModeTYPE
                = exit_configuration_mode / 1;
            Common fmi3GetIntervalDecimal: fmi3GetIntervalDecimalTYPE = get_interval_decimal / 5;
            Common fmi3GetIntervalFraction: fmi3GetIntervalFractionTYPE
                = get_interval_fraction / 6;
            Common fmi3GetShiftDecimal: fmi3GetShiftDecimalTYPE = get_shift_decimal / 4;
            Common fmi3GetShiftFraction: fmi3GetShiftFractionTYPE = get_shift_fraction / 5;
            Common fmi3SetIntervalDecimal: fmi3SetIntervalDecimalTYPE = set_interval_decimal / 4;
            Common fmi3SetIntervalFraction: fmi3SetIntervalFractionTYPE
                = set_interval_fraction / 5;
            Common fmi3SetShiftDecimal: fmi3SetShiftDecimalTYPE = set_shift_decimal / 4;
            Common fmi3SetShiftFraction: fmi3SetShiftFractionTYPE = set_shift_fraction / 5;
            Common fmi3EvaluateDiscreteStates: fmi3EvaluateDiscreteStatesTYPE
                = evaluate_discrete_states / 1;
            Common fmi3UpdateDiscreteStates: fmi3UpdateDiscreteStatesTYPE
                = update_discrete_states | update_discrete_states_me / 7;
            ModelExchange fmi3EnterContinuousTimeMode: fmi3EnterContinuousTimeModeTYPE
                = enter_continuous_time_mode / 1 [ENTER_CONTINUOUS_TIME_MODE];
            ModelExchange fmi3CompletedIntegratorStep: fmi3CompletedIntegratorStepTYPE
                = completed_integrator_step / 4 [COMPLETED_INTEGRATOR_STEP];
            ModelExchange fmi3SetTime: fmi3SetTimeTYPE = set_time / 2 [SET_TIME];
            ModelExchange fmi3SetContinuousStates: fmi3SetContinuousStatesTYPE
                = set_continuous_states / 3 [SET_CONTINUOUS_STATES];
            ModelExchange fmi3GetContinuousStateDerivatives:
                fmi3GetContinuousStateDerivativesTYPE
                = get_continuous_state_derivatives / 3 [GET_CONTINUOUS_STATE_DERIVATIVES];
            ModelExchange fmi3GetEventIndicators: fmi3GetEventIndicatorsTYPE
                = get_event_indicators / 3 [GET_EVENT_INDICATORS];
            ModelExchange fmi3GetContinuousStates: fmi3GetContinuousStatesTYPE
                = get_continuous_states / 3 [GET_CONTINUOUS_STATES];
            ModelExchange fmi3GetNominalsOfContinuousStates:
                fmi3GetNominalsOfContinuousStatesTYPE
                = get_nominals_of_continuous_states / 3 [GET_NOMINALS_OF_CONTINUOUS_STATES];
            ModelExchange fmi3GetNumberOfEventIndicators: fmi3GetNumberOfEventIndicatorsTYPE
                = get_number_of_event_indicators / 2 [GET_NUMBER_OF_EVENT_INDICATORS];
            ModelExchange fmi3GetNumberOfContinuousStates: fmi3GetNumberOfContinuousStatesTYPE
                = get_number_of_continuous_states / 2 [GET_NUMBER_OF_CONTINUOUS_STATES];
            CoSimulation fmi3EnterStepMode: fmi3EnterStepModeTYPE = enter_step_mode / 1;
            CoSimulation fmi3GetOutputDerivatives: fmi3GetOutputDerivativesTYPE
                = get_output_derivatives / 6;
            CoSimulation fmi3DoStep: fmi3DoStepTYPE = do_step / 8;
            CoSimulation fmi3ActivateModelPartition: fmi3ActivateModelPartitionTYPE
                = activate_model_partition / 3;
        }
    };
}
