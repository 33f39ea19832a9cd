//! The FMI 2.0 state machine as data: one bit per state, one mask of allowed states per
//! function (FMI 2.0.4 §4.2.4 for Co-Simulation, §3.2.3 for Model Exchange), checked by
//! the frame of every function (`fmi_core::frame::run`, shared with the FMI 3.0 glue).

fmi_core::fmi_states! {
    /// The state of an instance, of either interface type (EventMode and ContinuousTimeMode are
    /// Model Exchange only, the Step* states Co-Simulation only).
    pub enum State {
        Instantiated = 1 << 0,
        InitializationMode = 1 << 1,
        /// Model Exchange only.
        EventMode = 1 << 2,
        /// Model Exchange only.
        ContinuousTimeMode = 1 << 3,
        StepComplete = 1 << 4,
        /// Asynchronous `fmi2DoStep` running: never entered (`canRunAsynchronuously="false"`).
        StepInProgress = 1 << 5,
        /// `fmi2DoStep` returned `fmi2Discard`.
        StepFailed = 1 << 6,
        /// `fmi2CancelStep` succeeded: never entered (no asynchronous step to cancel).
        StepCanceled = 1 << 7,
        Terminated = 1 << 8,
        /// A function returned `fmi2Error`.
        Error = 1 << 9,
        /// A function returned `fmi2Fatal` (a panic inside the FMU).
        Fatal = 1 << 10,
    }
}

/// The interface type an instance was instantiated as (`fmuType` of `fmi2Instantiate`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
}

impl Interface {
    /// What the state table's entries name (the interface itself: FMI 2.0 has no flags).
    pub const fn kind(self) -> Interface {
        self
    }

    pub const fn name(self) -> &'static str {
        match self {
            Interface::CoSimulation => "fmi2CoSimulation",
            Interface::ModelExchange => "fmi2ModelExchange",
        }
    }
}

/// One exported function (`fmi_core::frame::FnSpec`): its C name, the states in which it may
/// be called and, for the functions of one interface type only, that type.
pub type FnSpec = fmi_core::frame::FnSpec<Interface>;

const INST: u16 = State::Instantiated.bit();
const INIT: u16 = State::InitializationMode.bit();
const EVENT: u16 = State::EventMode.bit();
const CONT: u16 = State::ContinuousTimeMode.bit();
const COMPLETE: u16 = State::StepComplete.bit();
const IN_PROGRESS: u16 = State::StepInProgress.bit();
const FAILED: u16 = State::StepFailed.bit();
const CANCELED: u16 = State::StepCanceled.bit();
const TERMINATED: u16 = State::Terminated.bit();
const ERROR: u16 = State::Error.bit();
const FATAL: u16 = State::Fatal.bit();

/// Every state an instance can be in.
const ANY: u16 = INST
    | INIT
    | EVENT
    | CONT
    | COMPLETE
    | IN_PROGRESS
    | FAILED
    | CANCELED
    | TERMINATED
    | ERROR
    | FATAL;
/// Where values can be read (the standard allows reading after an error "for debugging").
const GETTABLE: u16 = INIT | EVENT | CONT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR;
/// Where values can be written; which variables is decided per variable by the setting rules.
const SETTABLE: u16 = INST | INIT | EVENT | CONT | COMPLETE;
/// Where the FMU-state functions are legal (`fmi2SetFMUstate` may also repair an Error).
const FMU_STATE: u16 =
    INST | INIT | EVENT | CONT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR;
/// Where the Co-Simulation status inquiries are legal. The standard lists StepComplete,
/// StepInProgress, StepFailed and Terminated; Error is added so an importer can ask for the
/// last successful time while diagnosing an error.
const STATUS: u16 = COMPLETE | IN_PROGRESS | FAILED | TERMINATED | ERROR;

const COMMON: Option<Interface> = None;
const CS: Option<Interface> = Some(Interface::CoSimulation);
const ME: Option<Interface> = Some(Interface::ModelExchange);

fmi_core::fmi_fn_specs! {
    SET_DEBUG_LOGGING = "fmi2SetDebugLogging": ANY & !FATAL, COMMON;
    FREE_INSTANCE = "fmi2FreeInstance": ANY, COMMON;
    SETUP_EXPERIMENT = "fmi2SetupExperiment": INST, COMMON;
    ENTER_INITIALIZATION_MODE = "fmi2EnterInitializationMode": INST, COMMON;
    EXIT_INITIALIZATION_MODE = "fmi2ExitInitializationMode": INIT, COMMON;
    TERMINATE = "fmi2Terminate": EVENT | CONT | COMPLETE | FAILED | CANCELED, COMMON;
    RESET = "fmi2Reset": ANY & !FATAL & !IN_PROGRESS, COMMON;
    GET_REAL = "fmi2GetReal": GETTABLE, COMMON;
    GET_INTEGER = "fmi2GetInteger": GETTABLE, COMMON;
    GET_BOOLEAN = "fmi2GetBoolean": GETTABLE, COMMON;
    GET_STRING = "fmi2GetString": GETTABLE, COMMON;
    SET_REAL = "fmi2SetReal": SETTABLE, COMMON;
    SET_INTEGER = "fmi2SetInteger": SETTABLE, COMMON;
    SET_BOOLEAN = "fmi2SetBoolean": SETTABLE, COMMON;
    SET_STRING = "fmi2SetString": SETTABLE, COMMON;
    GET_FMU_STATE = "fmi2GetFMUstate": FMU_STATE, COMMON;
    SET_FMU_STATE = "fmi2SetFMUstate": FMU_STATE, COMMON;
    FREE_FMU_STATE = "fmi2FreeFMUstate": FMU_STATE, COMMON;
    SERIALIZED_FMU_STATE_SIZE = "fmi2SerializedFMUstateSize": FMU_STATE, COMMON;
    SERIALIZE_FMU_STATE = "fmi2SerializeFMUstate": FMU_STATE, COMMON;
    DESERIALIZE_FMU_STATE = "fmi2DeSerializeFMUstate": FMU_STATE, COMMON;
    GET_DIRECTIONAL_DERIVATIVE = "fmi2GetDirectionalDerivative":
        INIT | EVENT | CONT | COMPLETE | FAILED | CANCELED | TERMINATED | ERROR, COMMON;
    SET_REAL_INPUT_DERIVATIVES = "fmi2SetRealInputDerivatives": INST | INIT | COMPLETE, CS;
    GET_REAL_OUTPUT_DERIVATIVES = "fmi2GetRealOutputDerivatives":
        COMPLETE | FAILED | CANCELED | TERMINATED | ERROR, CS;
    DO_STEP = "fmi2DoStep": COMPLETE, CS;
    CANCEL_STEP = "fmi2CancelStep": IN_PROGRESS, CS;
    GET_STATUS = "fmi2GetStatus": STATUS, CS;
    GET_REAL_STATUS = "fmi2GetRealStatus": STATUS, CS;
    GET_INTEGER_STATUS = "fmi2GetIntegerStatus": STATUS, CS;
    GET_BOOLEAN_STATUS = "fmi2GetBooleanStatus": STATUS, CS;
    GET_STRING_STATUS = "fmi2GetStringStatus": STATUS, CS;
    // Model Exchange (FMI 2.0.4 section 3.2.3).
    SET_TIME = "fmi2SetTime": EVENT | CONT, ME;
    SET_CONTINUOUS_STATES = "fmi2SetContinuousStates": CONT, ME;
    ENTER_EVENT_MODE = "fmi2EnterEventMode": EVENT | CONT, ME;
    NEW_DISCRETE_STATES = "fmi2NewDiscreteStates": EVENT, ME;
    ENTER_CONTINUOUS_TIME_MODE = "fmi2EnterContinuousTimeMode": EVENT, ME;
    COMPLETED_INTEGRATOR_STEP = "fmi2CompletedIntegratorStep": CONT, ME;
    GET_DERIVATIVES = "fmi2GetDerivatives": EVENT | CONT | TERMINATED | ERROR, ME;
    GET_EVENT_INDICATORS = "fmi2GetEventIndicators":
        INIT | EVENT | CONT | TERMINATED | ERROR, ME;
    GET_CONTINUOUS_STATES = "fmi2GetContinuousStates":
        INIT | EVENT | CONT | TERMINATED | ERROR, ME;
    GET_NOMINALS_OF_CONTINUOUS_STATES = "fmi2GetNominalsOfContinuousStates":
        INST | EVENT | CONT | TERMINATED | ERROR, ME;
}
