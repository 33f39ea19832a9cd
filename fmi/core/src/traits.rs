//! The boundary between a model and the FMI glue: plain Rust, no `unsafe`, no FMI C types.

use model_description::Variable;

use crate::access::{self, Access, Value};

/// Where a model's calls write their log messages: the glue's logging context, one message
/// and its category at a time.
pub type LogSink<'a> = &'a mut dyn FnMut(LogCategory, &str);

/// A log message category, named as in the FMI 2.0 standard's list of log categories
/// (`fmiModelDescription.LogCategories`).
///
/// The glue maps a category to the status passed to the importer's logger
/// ([`LogCategory::Events`] → `fmi2OK`, [`LogCategory::StatusWarning`] → `fmi2Warning`, …).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LogCategory {
    /// Discrete events inside a step (e.g. contact onset and loss).
    Events,
    /// Something is not quite right, but the computation continues.
    StatusWarning,
    /// A step or status request could not be completed (`fmi2Discard`).
    StatusDiscard,
    /// The instance cannot continue (`fmi2Error`).
    StatusError,
    /// The instance is broken irreparably (`fmi2Fatal`).
    StatusFatal,
}

impl LogCategory {
    /// Every category, in the order the modelDescription.xml should list them,
    /// followed by the switch `logAll` (see [`LOG_ALL`]).
    pub const ALL: [LogCategory; 5] = [
        LogCategory::Events,
        LogCategory::StatusWarning,
        LogCategory::StatusDiscard,
        LogCategory::StatusError,
        LogCategory::StatusFatal,
    ];

    /// The standard name, as passed to `fmi2SetDebugLogging` and to the logger.
    pub const fn name(self) -> &'static str {
        match self {
            LogCategory::Events => "logEvents",
            LogCategory::StatusWarning => "logStatusWarning",
            LogCategory::StatusDiscard => "logStatusDiscard",
            LogCategory::StatusError => "logStatusError",
            LogCategory::StatusFatal => "logStatusFatal",
        }
    }

    /// One-line description for the modelDescription.xml `<Category>` element.
    pub const fn description(self) -> &'static str {
        match self {
            LogCategory::Events => "Events inside a communication step",
            LogCategory::StatusWarning => "Messages of calls returning fmi2Warning",
            LogCategory::StatusDiscard => "Messages of calls returning fmi2Discard",
            LogCategory::StatusError => "Messages of calls returning fmi2Error (always logged)",
            LogCategory::StatusFatal => "Messages of calls returning fmi2Fatal (always logged)",
        }
    }

    pub(crate) const fn bit(self) -> u32 {
        1 << (self as u32)
    }
}

/// The `fmi2SetDebugLogging` category that enables every category.
pub const LOG_ALL: &str = "logAll";

/// Outcome of [`CoSimModel::do_step`].
#[derive(Clone, Debug, PartialEq)]
pub enum StepResult {
    /// The model reached `t + h`.
    Ok,
    /// The step could not be completed (e.g. the integrator's step size underflowed).
    /// The model keeps its state at the last successful time, reported by
    /// [`CoSimModel::time`]; the importer sees `fmi2Discard` and
    /// `fmi2GetBooleanStatus(fmi2Terminated) == fmi2False`. The string says why.
    Discard(String),
    /// The model wants the simulation to end (e.g. a stop condition was reached) at
    /// [`CoSimModel::time`]: the importer sees `fmi2Discard` and
    /// `fmi2GetBooleanStatus(fmi2Terminated) == fmi2True`. The string says why.
    Terminate(String),
    /// The model cannot continue; the importer sees `fmi2Error`. The string says why.
    Error(String),
}

/// A model that the FMI 2.0 Co-Simulation glue can drive.
///
/// The glue owns everything the standard prescribes about *when* and *with what* a method is
/// called: the state machine, value-reference lookup, the causality/variability rules for
/// setting a variable, finiteness of Reals, the communication-point bookkeeping, the stop
/// time, logging and panics. A model only answers for its physics.
///
/// Value references passed to the getters and setters always exist in [`Self::variables`]
/// with the matching base type (Integer covers enumerations). The value reference spaces of
/// the base types are separate: Real 3 and Integer 3 may be different variables.
///
/// An FMU state (`fmi2GetFMUstate`) is a snapshot holding a `clone()` of the model, so a model
/// must hold no pointers to itself or shared mutable state; [`Self::serialize`] and
/// [`Self::deserialize`] turn it into bytes and back (the glue adds the versioned, checksummed
/// envelope and its own part: state machine, experiment, clock).
/// Model Exchange is the separate trait [`ModelExchange`], which builds on this one.
pub trait CoSimModel: Clone + Send + 'static {
    /// `modelIdentifier` of modelDescription.xml (also the shared library's file stem).
    const MODEL_IDENTIFIER: &'static str;
    /// `guid` of modelDescription.xml; `fmi2Instantiate` refuses any other.
    const GUID: &'static str;

    /// The variable table: the single source of truth for the interface.
    fn variables() -> &'static [Variable];

    /// A model with every variable at its start value (used by `fmi2Instantiate` and
    /// `fmi2Reset`).
    fn new() -> Self;

    /// The accessor of the variable `vr` (the [`Access`] column of the model's variable
    /// table), for the default getters and setters below and for
    /// [`crate::access::write_settable`]. `None` (the default) for a model that overrides
    /// all six instead.
    fn access(vr: u32) -> Option<Access<Self>> {
        let _ = vr;
        None
    }

    /// Called by the default setters after they changed `vr`: `Err` refuses the value, and
    /// the variable is set back to its value before the call (e.g. a tunable parameter changed
    /// after initialization that makes the parameters inconsistent).
    fn check_set(&self, vr: u32) -> Result<(), String> {
        let _ = vr;
        Ok(())
    }

    /// Value of a Real variable, reflecting the inputs and parameters set so far.
    fn get_real(&self, vr: u32) -> f64 {
        access::real::<Self>(vr).map_or(f64::NAN, |get| get(self))
    }
    /// Value of an Integer or enumeration variable.
    fn get_integer(&self, vr: u32) -> i32 {
        access::integer::<Self>(vr).map_or(0, |get| get(self))
    }
    /// Value of a Boolean variable.
    fn get_boolean(&self, vr: u32) -> bool {
        access::boolean::<Self>(vr).is_some_and(|get| get(self))
    }

    /// Sets a Real variable. The glue has checked that the variable may be set now and that
    /// `value` is finite. `Err` says why the model refuses the value (the glue adds the
    /// function, the variable's name and value reference and the value).
    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), String> {
        access::set(self, vr, Value::Real(value))
    }
    /// Sets an Integer or enumeration variable (see [`Self::set_real`]).
    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), String> {
        access::set(self, vr, Value::Integer(value))
    }
    /// Sets a Boolean variable (see [`Self::set_real`]).
    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), String> {
        access::set(self, vr, Value::Boolean(value))
    }

    /// `fmi2SetupExperiment`: the start time (finite) and the relative tolerance when the
    /// importer defines one (already checked finite and positive), `None` to use the model's
    /// own default.
    fn setup_experiment(&mut self, start_time: f64, tolerance: Option<f64>);

    /// Called by `fmi2ExitInitializationMode`: validate parameters and compute the initial
    /// values of calculated variables. `Err` names the offending parameter and its value.
    fn exit_initialization(&mut self) -> Result<(), String>;

    /// A message the glue logs under [`LogCategory::Events`] right after a successful
    /// [`Self::exit_initialization`] (e.g. the tolerance the model integrates with), or `None`.
    fn initialization_message(&self) -> Option<String> {
        None
    }

    /// Advances the model from `t` to `t + h` (`h > 0`; `t` is the end of the previous
    /// successful step, or the start time on the first step). Messages for
    /// [`LogCategory::Events`] and [`LogCategory::StatusWarning`] go through `log`; the
    /// reason for a Discard or an Error goes into the [`StepResult`] and is logged by the glue.
    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn FnMut(LogCategory, &str)) -> StepResult;

    /// The model's current time: the end of the last successful step (after a Discard, the
    /// time the model reached). Only consulted after a Discard or Terminate.
    fn time(&self) -> f64;

    // ----- FMI 3.0 Co-Simulation event mode (the FMI 2.0 glue never calls these) ----------

    /// `fmi3DoStep` of an instance with `eventModeUsed` and `earlyReturnAllowed`: as
    /// [`Self::do_step`], but stop right after the first event the model locates and handles
    /// inside `(t, t + h]`, and return its time (`None`: no event, the model reached `t + h`).
    /// After `Some(t_e)`, [`Self::time`] is `t_e` and the next step starts there. The default
    /// has no events of its own: a plain [`Self::do_step`].
    fn do_step_to_event(&mut self, t: f64, h: f64, log: LogSink<'_>) -> (StepResult, Option<f64>) {
        (self.do_step(t, h, log), None)
    }

    /// The model's next time event after the current time (FMI 3.0 `nextEventTime` of
    /// `fmi3UpdateDiscreteStates`), if it has one.
    fn next_event_time(&self) -> Option<f64> {
        None
    }

    // ----- FMU state ------------------------------------------------------------------------

    /// Version of the byte layout of [`Self::serialize`]. The glue stores it in the header of a
    /// serialized state and refuses bytes of another version: bump it whenever the layout
    /// changes without the GUID changing.
    const STATE_VERSION: u32 = 1;

    /// Appends the whole model, field by field, to `out` (see [`super::serial::Writer`]).
    /// `Self::deserialize(&bytes)` must give a model that behaves bit for bit like `self`.
    fn serialize(&self, out: &mut Vec<u8>);

    /// A model from exactly the bytes [`Self::serialize`] wrote (the glue has checked the
    /// envelope: GUID, versions, length, checksum). `Err` says what is invalid (a boolean or
    /// enumeration out of range, trailing bytes, …); see [`super::serial::Reader`].
    fn deserialize(bytes: &[u8]) -> Result<Self, String>;

    // ----- input and output derivatives -----------------------------------------------------

    /// `maxOutputDerivativeOrder` of modelDescription.xml: the glue refuses higher orders of
    /// `fmi2GetRealOutputDerivatives` before asking the model.
    const MAX_OUTPUT_DERIVATIVE_ORDER: i32 = 0;

    /// `fmi2SetRealInputDerivatives`: the `order`-th time derivative (`order >= 1`) of the Real
    /// input `vr` at the current communication point, so that the input follows the Taylor
    /// polynomial `u(t) = u(t_c) + u'(t_c) (t - t_c)` from there. The glue has checked that `vr`
    /// is a Real input that may be set now and that `value` is finite. Setting the input's
    /// value ([`Self::set_real`]) resets its derivatives to zero. `Err` refuses (e.g. an order
    /// the model does not interpolate); the glue adds variable, order and value.
    fn set_real_input_derivative(&mut self, vr: u32, order: i32, value: f64) -> Result<(), String> {
        let _ = (vr, value);
        Err(format!(
            "input derivatives of order {order} are not supported (canInterpolateInputs=\"false\")"
        ))
    }

    /// `fmi2GetRealOutputDerivatives`: the `order`-th time derivative
    /// (`1 <= order <= MAX_OUTPUT_DERIVATIVE_ORDER`) of the Real output `vr` at the current
    /// time. `Err` says why it is not available for this output.
    fn get_real_output_derivative(&self, vr: u32, order: i32) -> Result<f64, String> {
        let _ = (vr, order);
        Err("output derivatives are not supported (maxOutputDerivativeOrder=\"0\")".into())
    }
}

/// What `fmi2NewDiscreteStates` reports (the fields of the standard's `fmi2EventInfo`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EventInfo {
    /// Another `fmi2NewDiscreteStates` is needed at this instant (event iteration).
    pub new_discrete_states_needed: bool,
    /// The model wants the simulation to end.
    pub terminate_simulation: bool,
    /// The nominals of the continuous states changed (the importer asks again).
    pub nominals_of_continuous_states_changed: bool,
    /// The event re-initialised continuous states (the importer reads them again and
    /// restarts its integrator from them).
    pub values_of_continuous_states_changed: bool,
    /// The next time event, if the model has one.
    pub next_event_time: Option<f64>,
}

/// What `fmi2CompletedIntegratorStep` reports.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StepEvent {
    /// The importer must enter Event Mode now (a step event).
    pub enter_event_mode: bool,
    /// The model wants the simulation to end.
    pub terminate_simulation: bool,
}

/// A model that the FMI 2.0 Model Exchange glue can drive as well (FMI 2.0.4 chapter 3): the
/// importer owns the integrator and calls these methods through `fmi2SetTime`,
/// `fmi2SetContinuousStates`, `fmi2GetDerivatives`, `fmi2GetEventIndicators`, … .
///
/// The glue checks the state machine (instantiated → initialization → event mode ⇄
/// continuous-time mode → terminated), that the instance was instantiated as
/// `fmi2ModelExchange`, the array lengths against [`Self::NUMBER_OF_CONTINUOUS_STATES`] and
/// [`Self::NUMBER_OF_EVENT_INDICATORS`], that times and states set are finite, and that the
/// derivatives and event indicators returned are finite (`fmi2Discard` naming the element
/// otherwise, so the importer can retry with a smaller step).
///
/// In Continuous-Time Mode the discrete state ("mode") is frozen: derivatives and event
/// indicators are functions of the time, the continuous states and the inputs only. Event
/// indicators are continuous across the instants where a mode switches, so that the importer
/// sees a sign change exactly once per event; the mode switches in [`Self::new_discrete_states`].
pub trait ModelExchange: CoSimModel {
    /// Length of the state and derivative vectors (`numberOfContinuousStates`).
    const NUMBER_OF_CONTINUOUS_STATES: usize;
    /// Length of the event-indicator vector (`numberOfEventIndicators`).
    const NUMBER_OF_EVENT_INDICATORS: usize;

    /// Called by `fmi2ExitInitializationMode` of a Model Exchange instance, after
    /// [`CoSimModel::exit_initialization`] succeeded: switch to being driven by an external
    /// integrator from time `t`. `Err` says why the model cannot.
    fn enter_model_exchange(&mut self, t: f64) -> Result<(), String>;

    /// `fmi2SetTime` (finite; not necessarily increasing: an integrator may go back inside
    /// its step).
    fn set_time(&mut self, t: f64);

    /// `fmi2SetContinuousStates`: `x` has [`Self::NUMBER_OF_CONTINUOUS_STATES`] finite values.
    fn set_continuous_states(&mut self, x: &[f64]);

    /// `fmi2GetContinuousStates`.
    fn get_continuous_states(&self, x: &mut [f64]);

    /// `fmi2GetNominalsOfContinuousStates`: a typical magnitude (> 0) of each state, for the
    /// importer's absolute tolerances.
    fn get_nominals_of_continuous_states(&self, nominals: &mut [f64]);

    /// `fmi2GetDerivatives` at the current time, states and inputs, in the current mode.
    fn get_derivatives(&self, dx: &mut [f64]);

    /// `fmi2GetEventIndicators`: a state event is due where an indicator changes its sign
    /// (from `z > 0` to `z <= 0` or back).
    fn get_event_indicators(&self, z: &mut [f64]);

    /// `fmi2EnterEventMode`.
    fn enter_event_mode(&mut self) {}

    /// `fmi2NewDiscreteStates` at the current time and states: switch the modes the event
    /// indicators call for. Messages of [`LogCategory::Events`] go through `log`.
    fn new_discrete_states(
        &mut self,
        log: &mut dyn FnMut(LogCategory, &str),
    ) -> Result<EventInfo, String>;

    /// `fmi2EnterContinuousTimeMode`.
    fn enter_continuous_time_mode(&mut self) {}

    /// `fmi2CompletedIntegratorStep`: the importer accepted a step ending at the current time
    /// and states (for monitoring such as peak values; the right-hand side must not change).
    fn completed_integrator_step(&mut self, log: &mut dyn FnMut(LogCategory, &str)) -> StepEvent;
}
