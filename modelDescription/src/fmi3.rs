//! What an FMI 3.0 description adds to the variable table, and the FMI 3.0 glue must serve.
//!
//! The same table describes both the FMI 2.0 and the FMI 3.0 archive (docs/fmi-conformance.md,
//! "FMI 3.0"). FMI 3.0 needs two kinds of variable the FMI 2.0 table has no row for:
//! - the independent variable `time`, which FMI 3.0 requires to be declared with a value
//!   reference (FMI 3.0 §2.4.7.4); no table row uses value reference 0, so `time` takes it;
//! - one `Float64` variable per event indicator, which `<ModelStructure>` lists as
//!   `<EventIndicator valueReference=…>` (FMI 3.0 §2.4.8); FMI 2.0 had only a count.
//!
//! The XML writer declares them and the glue answers `fmi3GetFloat64` for them, both from the
//! constants here, so the two cannot drift apart.
//!
//! Which `fmi3Get*`/`fmi3Set*` function serves a table row is [`access_type`]: FMI 3.0 §2.2.6.2
//! ("Getting and Setting Variable Values") requires `fmi3GetInt64`/`fmi3SetInt64` for variables
//! of type `Enumeration` (their values are `xs:long` in the schema), not the `Int32` functions
//! that serve the table's Integers.

/// Value reference of the independent variable `time` in an FMI 3.0 description.
pub const TIME_VALUE_REFERENCE: u32 = 0;

/// Value reference of the first event indicator's variable; indicator `i` has
/// `EVENT_INDICATOR_BASE + i`. Far above any table row's value reference.
pub const EVENT_INDICATOR_BASE: u32 = 1_000_000;

/// Value reference of event indicator `i` (0-based, the order of `fmi3GetEventIndicators`).
pub const fn event_indicator_value_reference(i: u32) -> u32 {
    EVENT_INDICATOR_BASE + i
}

/// The event indicator a value reference names, if it names one of `count`.
pub const fn event_indicator_index(vr: u32, count: u32) -> Option<u32> {
    if vr >= EVENT_INDICATOR_BASE && vr - EVENT_INDICATOR_BASE < count {
        Some(vr - EVENT_INDICATOR_BASE)
    } else {
        None
    }
}

use crate::BaseType;

/// The FMI 3.0 variable element, and the `fmi3Get*`/`fmi3Set*` pair, of a table row's type.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AccessType {
    /// `<Float64>`, `fmi3GetFloat64`/`fmi3SetFloat64` (the table's Reals).
    Float64,
    /// `<Int32>`, `fmi3GetInt32`/`fmi3SetInt32` (the table's Integers, 32-bit as in FMI 2.0).
    Int32,
    /// `<Enumeration>`, served by `fmi3GetInt64`/`fmi3SetInt64` (FMI 3.0 §2.2.6.2).
    Enumeration,
    /// `<Boolean>`, `fmi3GetBoolean`/`fmi3SetBoolean` (`bool` in C, not FMI 2.0's `int`).
    Boolean,
}

impl AccessType {
    /// The element name in `<ModelVariables>` (and, with `Type` appended, in
    /// `<TypeDefinitions>`).
    pub const fn element(self) -> &'static str {
        match self {
            AccessType::Float64 => "Float64",
            AccessType::Int32 => "Int32",
            AccessType::Enumeration => "Enumeration",
            AccessType::Boolean => "Boolean",
        }
    }

    /// The name part of the C functions that get and set it: `fmi3Get{this}`.
    pub const fn function_suffix(self) -> &'static str {
        match self {
            AccessType::Float64 => "Float64",
            AccessType::Int32 => "Int32",
            AccessType::Enumeration => "Int64",
            AccessType::Boolean => "Boolean",
        }
    }
}

/// How FMI 3.0 types and accesses a row of base type `base_type`.
pub const fn access_type(base_type: BaseType) -> AccessType {
    match base_type {
        BaseType::Real => AccessType::Float64,
        BaseType::Integer => AccessType::Int32,
        BaseType::Enumeration(_) => AccessType::Enumeration,
        BaseType::Boolean => AccessType::Boolean,
    }
}

/// The variable an FMI 3.0 description declares for one event indicator (FMI 3.0 §2.4.8: each
/// `<EventIndicator>` names a continuous floating-point variable): a local, continuous,
/// calculated `Float64` without start value. An FMU names its indicators in its
/// [`ModelInfo::event_indicators`](crate::ModelInfo::event_indicators).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EventIndicator {
    /// A structured name no table row uses.
    pub name: &'static str,
    pub description: &'static str,
}

/// The `<CoSimulation>` capabilities FMI 3.0 adds to FMI 2.0's, the same for every FMU of
/// the project: the FMI 3.0 glue implements event mode and early return for all of them
/// (docs/fmi3.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CoSimulationFmi3 {
    /// `hasEventMode`: with `eventModeUsed`, `fmi3DoStep` stops at events and reports
    /// `eventHandlingNeeded`; the importer calls `fmi3EnterEventMode`.
    pub has_event_mode: bool,
    /// `mightReturnEarlyFromDoStep`: with `earlyReturnAllowed`, `fmi3DoStep` returns at the
    /// first event inside the step with `earlyReturn` and `lastSuccessfulTime` there.
    pub might_return_early_from_do_step: bool,
    /// `providesIntermediateUpdate`: no `fmi3IntermediateUpdateCallback` calls.
    pub provides_intermediate_update: bool,
    /// `canReturnEarlyAfterIntermediateUpdate` (needs intermediate updates).
    pub can_return_early_after_intermediate_update: bool,
    /// `providesEvaluateDiscreteStates`: `fmi3EvaluateDiscreteStates` is not offered.
    pub provides_evaluate_discrete_states: bool,
}

/// What every FMI 3.0 description of the project declares.
pub const CO_SIMULATION: CoSimulationFmi3 = CoSimulationFmi3 {
    has_event_mode: true,
    might_return_early_from_do_step: true,
    provides_intermediate_update: false,
    can_return_early_after_intermediate_update: false,
    provides_evaluate_discrete_states: false,
};

/// The `fmi3*` functions of `fmi3Functions.h` (FMI 3.0), in its order, by interface type.
/// An FMU exports every function of the interface types it declares, supported or not (FMI
/// 3.0 §2.5, "FMU Distribution"); the common ones include all three instantiation functions.
pub const COMMON_FUNCTIONS: &[&str] = &[
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
];

/// The Model Exchange functions of `fmi3Functions.h`.
pub const MODEL_EXCHANGE_FUNCTIONS: &[&str] = &[
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
];

/// The Co-Simulation functions of `fmi3Functions.h`.
pub const CO_SIMULATION_FUNCTIONS: &[&str] = &[
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
];

/// The Scheduled Execution function of `fmi3Functions.h` (no FMU of the project declares
/// Scheduled Execution; the glue exports it all the same, as importers may load every symbol).
pub const SCHEDULED_EXECUTION_FUNCTIONS: &[&str] = &["fmi3ActivateModelPartition"];
