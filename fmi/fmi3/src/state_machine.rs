//! The FMI 3.0 state machine as data: one bit per state, one mask of allowed states per
//! function (FMI 3.0 §3.2 for Model Exchange, §4.2 for Co-Simulation, the common functions
//! of §2.3), checked by the instance frame at the top of every function, as the FMI 2.0
//! glue's `state_machine` does.
//!
//! The states of the standard this FMU uses: Instantiated, InitializationMode, EventMode
//! (Model Exchange, and Co-Simulation with `eventModeUsed`), StepMode (Co-Simulation),
//! ContinuousTimeMode (Model Exchange), StepDiscarded (an `fmi3DoStep` returned
//! `fmi3Discard`), Terminated. ConfigurationMode and ReconfigurationMode are never entered
//! (no structural parameters), IntermediateUpdateMode neither (the intermediate-update
//! callback is never called), ClockActivationMode neither (no Scheduled Execution). As in the
//! FMI 2.0 glue, a call returning `fmi3Error` puts the instance into Error (getters,
//! FMU-state functions, `fmi3Reset` and `fmi3FreeInstance` remain) and a panic into Fatal
//! (only `fmi3FreeInstance`).

fmi_core::fmi_states! {
    /// The state of an instance.
    pub enum State {
        Instantiated = 1 << 0,
        InitializationMode = 1 << 1,
        /// Model Exchange, and Co-Simulation with `eventModeUsed`.
        EventMode = 1 << 2,
        /// Model Exchange only.
        ContinuousTimeMode = 1 << 3,
        /// Co-Simulation only.
        StepMode = 1 << 4,
        /// Co-Simulation: `fmi3DoStep` returned `fmi3Discard` (the model stays at its last
        /// successful time; only getters, FMU-state functions, `fmi3Terminate`, `fmi3Reset`).
        StepDiscarded = 1 << 5,
        Terminated = 1 << 6,
        /// A function returned `fmi3Error`.
        Error = 1 << 7,
        /// A function returned `fmi3Fatal` (a panic inside the FMU).
        Fatal = 1 << 8,
    }
}

/// The interface type an instance was instantiated as, fixed for its life.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    /// `fmi3InstantiateCoSimulation`, with its two flags.
    CoSimulation {
        event_mode_used: bool,
        early_return_allowed: bool,
    },
    /// `fmi3InstantiateModelExchange`.
    ModelExchange,
}

/// The interface type a function belongs to (`None`: both).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    CoSimulation,
    ModelExchange,
}

impl Interface {
    pub const fn kind(self) -> Kind {
        match self {
            Interface::CoSimulation { .. } => Kind::CoSimulation,
            Interface::ModelExchange => Kind::ModelExchange,
        }
    }

    pub const fn name(self) -> &'static str {
        match self {
            Interface::CoSimulation { .. } => "Co-Simulation (fmi3InstantiateCoSimulation)",
            Interface::ModelExchange => "Model Exchange (fmi3InstantiateModelExchange)",
        }
    }

    /// Co-Simulation with event mode and early return: `fmi3DoStep` stops at events.
    pub const fn returns_early(self) -> bool {
        matches!(
            self,
            Interface::CoSimulation {
                event_mode_used: true,
                early_return_allowed: true
            }
        )
    }

    pub const fn event_mode_used(self) -> bool {
        match self {
            Interface::CoSimulation {
                event_mode_used, ..
            } => event_mode_used,
            Interface::ModelExchange => true,
        }
    }
}

/// One exported function ([`fmi_core::frame::FnSpec`]): its C name, the states in which it may
/// be called and, for the functions of one interface type only, that type.
pub type FnSpec = fmi_core::frame::FnSpec<Kind>;

const INST: u16 = State::Instantiated.bit();
const INIT: u16 = State::InitializationMode.bit();
const EVENT: u16 = State::EventMode.bit();
const CONT: u16 = State::ContinuousTimeMode.bit();
const STEP: u16 = State::StepMode.bit();
const DISCARDED: u16 = State::StepDiscarded.bit();
const TERMINATED: u16 = State::Terminated.bit();
const ERROR: u16 = State::Error.bit();
const FATAL: u16 = State::Fatal.bit();

/// Every state an instance can be in.
pub const ANY: u16 = INST | INIT | EVENT | CONT | STEP | DISCARDED | TERMINATED | ERROR | FATAL;
/// Where values can be read (also after an error "for debugging", as in FMI 2.0).
const GETTABLE: u16 = INIT | EVENT | CONT | STEP | DISCARDED | TERMINATED | ERROR;
/// Where values can be written; which variables is decided per variable by the setting rules.
const SETTABLE: u16 = INST | INIT | EVENT | CONT | STEP;
/// Where the FMU-state functions are legal (`fmi3SetFMUState` may also repair an Error).
const FMU_STATE: u16 = INST | INIT | EVENT | CONT | STEP | DISCARDED | TERMINATED | ERROR;
/// The functions this FMU does not provide answer in every state but Fatal with an error
/// that says so (rather than "illegal call sequence").
const UNSUPPORTED: u16 = ANY & !FATAL;

const BOTH: Option<Kind> = None;
const CS: Option<Kind> = Some(Kind::CoSimulation);
const ME: Option<Kind> = Some(Kind::ModelExchange);

fmi_core::fmi_fn_specs! {
    SET_DEBUG_LOGGING = "fmi3SetDebugLogging": ANY & !FATAL, BOTH;
    FREE_INSTANCE = "fmi3FreeInstance": ANY, BOTH;
    ENTER_INITIALIZATION_MODE = "fmi3EnterInitializationMode": INST, BOTH;
    EXIT_INITIALIZATION_MODE = "fmi3ExitInitializationMode": INIT, BOTH;
    // Co-Simulation: only with eventModeUsed (checked in the function).
    ENTER_EVENT_MODE = "fmi3EnterEventMode": CONT | STEP, BOTH;
    TERMINATE = "fmi3Terminate": EVENT | CONT | STEP | DISCARDED, BOTH;
    RESET = "fmi3Reset": ANY & !FATAL, BOTH;
    GET_FLOAT64 = "fmi3GetFloat64": GETTABLE, BOTH;
    GET_INT32 = "fmi3GetInt32": GETTABLE, BOTH;
    GET_BOOLEAN = "fmi3GetBoolean": GETTABLE, BOTH;
    // The types without variables: any value reference is unknown.
    GET_FLOAT32 = "fmi3GetFloat32": GETTABLE, BOTH;
    GET_INT8 = "fmi3GetInt8": GETTABLE, BOTH;
    GET_UINT8 = "fmi3GetUInt8": GETTABLE, BOTH;
    GET_INT16 = "fmi3GetInt16": GETTABLE, BOTH;
    GET_UINT16 = "fmi3GetUInt16": GETTABLE, BOTH;
    GET_UINT32 = "fmi3GetUInt32": GETTABLE, BOTH;
    GET_INT64 = "fmi3GetInt64": GETTABLE, BOTH;
    GET_UINT64 = "fmi3GetUInt64": GETTABLE, BOTH;
    GET_STRING = "fmi3GetString": GETTABLE, BOTH;
    GET_BINARY = "fmi3GetBinary": GETTABLE, BOTH;
    SET_FLOAT64 = "fmi3SetFloat64": SETTABLE, BOTH;
    SET_INT32 = "fmi3SetInt32": SETTABLE, BOTH;
    SET_BOOLEAN = "fmi3SetBoolean": SETTABLE, BOTH;
    SET_FLOAT32 = "fmi3SetFloat32": SETTABLE, BOTH;
    SET_INT8 = "fmi3SetInt8": SETTABLE, BOTH;
    SET_UINT8 = "fmi3SetUInt8": SETTABLE, BOTH;
    SET_INT16 = "fmi3SetInt16": SETTABLE, BOTH;
    SET_UINT16 = "fmi3SetUInt16": SETTABLE, BOTH;
    SET_UINT32 = "fmi3SetUInt32": SETTABLE, BOTH;
    SET_INT64 = "fmi3SetInt64": SETTABLE, BOTH;
    SET_UINT64 = "fmi3SetUInt64": SETTABLE, BOTH;
    SET_STRING = "fmi3SetString": SETTABLE, BOTH;
    SET_BINARY = "fmi3SetBinary": SETTABLE, BOTH;
    GET_FMU_STATE = "fmi3GetFMUState": FMU_STATE, BOTH;
    SET_FMU_STATE = "fmi3SetFMUState": FMU_STATE, BOTH;
    FREE_FMU_STATE = "fmi3FreeFMUState": FMU_STATE, BOTH;
    SERIALIZED_FMU_STATE_SIZE = "fmi3SerializedFMUStateSize": FMU_STATE, BOTH;
    SERIALIZE_FMU_STATE = "fmi3SerializeFMUState": FMU_STATE, BOTH;
    DESERIALIZE_FMU_STATE = "fmi3DeserializeFMUState": FMU_STATE, BOTH;
    UPDATE_DISCRETE_STATES = "fmi3UpdateDiscreteStates": EVENT, BOTH;
    // Not provided by this FMU (each says why).
    GET_CLOCK = "fmi3GetClock": UNSUPPORTED, BOTH;
    SET_CLOCK = "fmi3SetClock": UNSUPPORTED, BOTH;
    GET_NUMBER_OF_VARIABLE_DEPENDENCIES = "fmi3GetNumberOfVariableDependencies":
        UNSUPPORTED, BOTH;
    GET_VARIABLE_DEPENDENCIES = "fmi3GetVariableDependencies": UNSUPPORTED, BOTH;
    GET_DIRECTIONAL_DERIVATIVE = "fmi3GetDirectionalDerivative": UNSUPPORTED, BOTH;
    GET_ADJOINT_DERIVATIVE = "fmi3GetAdjointDerivative": UNSUPPORTED, BOTH;
    ENTER_CONFIGURATION_MODE = "fmi3EnterConfigurationMode": UNSUPPORTED, BOTH;
    EXIT_CONFIGURATION_MODE = "fmi3ExitConfigurationMode": UNSUPPORTED, BOTH;
    GET_INTERVAL_DECIMAL = "fmi3GetIntervalDecimal": UNSUPPORTED, BOTH;
    GET_INTERVAL_FRACTION = "fmi3GetIntervalFraction": UNSUPPORTED, BOTH;
    GET_SHIFT_DECIMAL = "fmi3GetShiftDecimal": UNSUPPORTED, BOTH;
    GET_SHIFT_FRACTION = "fmi3GetShiftFraction": UNSUPPORTED, BOTH;
    SET_INTERVAL_DECIMAL = "fmi3SetIntervalDecimal": UNSUPPORTED, BOTH;
    SET_INTERVAL_FRACTION = "fmi3SetIntervalFraction": UNSUPPORTED, BOTH;
    SET_SHIFT_DECIMAL = "fmi3SetShiftDecimal": UNSUPPORTED, BOTH;
    SET_SHIFT_FRACTION = "fmi3SetShiftFraction": UNSUPPORTED, BOTH;
    EVALUATE_DISCRETE_STATES = "fmi3EvaluateDiscreteStates": UNSUPPORTED, BOTH;
    ACTIVATE_MODEL_PARTITION = "fmi3ActivateModelPartition": UNSUPPORTED, BOTH;
    // Model Exchange (FMI 3.0 §3.2).
    ENTER_CONTINUOUS_TIME_MODE = "fmi3EnterContinuousTimeMode": EVENT, ME;
    COMPLETED_INTEGRATOR_STEP = "fmi3CompletedIntegratorStep": CONT, ME;
    SET_TIME = "fmi3SetTime": EVENT | CONT, ME;
    SET_CONTINUOUS_STATES = "fmi3SetContinuousStates": CONT, ME;
    GET_CONTINUOUS_STATE_DERIVATIVES = "fmi3GetContinuousStateDerivatives":
        EVENT | CONT | TERMINATED | ERROR, ME;
    GET_EVENT_INDICATORS = "fmi3GetEventIndicators": INIT | EVENT | CONT | TERMINATED | ERROR, ME;
    GET_CONTINUOUS_STATES = "fmi3GetContinuousStates": INIT | EVENT | CONT | TERMINATED | ERROR, ME;
    GET_NOMINALS_OF_CONTINUOUS_STATES = "fmi3GetNominalsOfContinuousStates":
        INST | EVENT | CONT | TERMINATED | ERROR, ME;
    GET_NUMBER_OF_EVENT_INDICATORS = "fmi3GetNumberOfEventIndicators": ANY & !FATAL, ME;
    GET_NUMBER_OF_CONTINUOUS_STATES = "fmi3GetNumberOfContinuousStates": ANY & !FATAL, ME;
    // Co-Simulation (FMI 3.0 §4.2).
    ENTER_STEP_MODE = "fmi3EnterStepMode": EVENT, CS;
    GET_OUTPUT_DERIVATIVES = "fmi3GetOutputDerivatives": STEP | DISCARDED | TERMINATED | ERROR, CS;
    DO_STEP = "fmi3DoStep": STEP, CS;
}
