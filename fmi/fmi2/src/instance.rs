//! One FMU instance: the importer's callbacks, the state machine, the model and the
//! communication-point bookkeeping. Everything here is safe Rust; `ffi` turns raw pointers
//! into the arguments of these methods.

use std::any::Any;
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::sys::{
    fmi2CallbackFunctions, fmi2Component, fmi2Status, fmi2Status_fmi2Discard, fmi2Status_fmi2Error,
    fmi2Status_fmi2Fatal, fmi2Status_fmi2OK,
};
use model_description::{BaseType, Causality, Initial, Variability, Variable};

use super::fmu_state::{Registry, Snapshot};
use super::frame::{self, Frame};
use super::logging::Logger;
use super::state_machine::{FnSpec, Interface, State};
use super::traits::{CoSimModel, LogCategory, StepResult};

/// Marks a live instance, so that a pointer that is not one of ours (or was freed and
/// overwritten) is refused instead of used.
const MAGIC: u64 = 0x5275_7374_464d_4932;

/// How a call failed: the status returned to the importer and the one message logged with it.
/// Messages name the variable or argument, the value and the reason; the glue prefixes the
/// function name.
#[derive(Debug)]
pub struct Failure {
    status: fmi2Status,
    message: String,
}

impl Failure {
    pub(crate) fn error(message: impl Into<String>) -> Self {
        Failure {
            status: fmi2Status_fmi2Error,
            message: message.into(),
        }
    }

    pub(crate) fn discard(message: impl Into<String>) -> Self {
        Failure {
            status: fmi2Status_fmi2Discard,
            message: message.into(),
        }
    }
}

pub(crate) type Outcome = Result<fmi2Status, Failure>;

/// The FMI base types as far as value references are concerned (enumerations are Integers;
/// each type has its own value-reference space).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum ValueType {
    Real,
    Integer,
    Boolean,
    String,
}

impl ValueType {
    pub fn of(base_type: BaseType) -> Self {
        match base_type {
            BaseType::Real => ValueType::Real,
            BaseType::Integer | BaseType::Enumeration(_) => ValueType::Integer,
            BaseType::Boolean => ValueType::Boolean,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            ValueType::Real => "Real",
            ValueType::Integer => "Integer",
            ValueType::Boolean => "Boolean",
            ValueType::String => "String",
        }
    }
}

/// `(type, value reference) → variable`, sorted for binary search. With aliases (several
/// variables sharing a value reference) the first in table order wins.
pub struct VariableIndex {
    variables: &'static [Variable],
    sorted: Vec<(ValueType, u32, usize)>,
}

impl VariableIndex {
    pub fn new(variables: &'static [Variable]) -> Self {
        let mut sorted: Vec<_> = variables
            .iter()
            .enumerate()
            .map(|(i, v)| (ValueType::of(v.base_type), v.value_reference, i))
            .collect();
        sorted.sort();
        VariableIndex { variables, sorted }
    }

    pub fn find(&self, value_type: ValueType, vr: u32) -> Option<&'static Variable> {
        let start = self
            .sorted
            .partition_point(|&(t, r, _)| (t, r) < (value_type, vr));
        match self.sorted.get(start) {
            Some(&(t, r, i)) if t == value_type && r == vr => Some(&self.variables[i]),
            _ => None,
        }
    }

    /// The variable, or a message that says no variable of that type has `vr` (mentioning a
    /// variable of another type with that value reference, a likely mix-up).
    pub fn lookup(&self, value_type: ValueType, vr: u32) -> Result<&'static Variable, String> {
        self.find(value_type, vr).ok_or_else(|| {
            let mut message = format!(
                "unknown value reference {vr}: no {} variable has it",
                value_type.name()
            );
            if let Some(other) = self.variables.iter().find(|v| v.value_reference == vr) {
                message += &format!(
                    " (vr {vr} is the {} variable '{}')",
                    ValueType::of(other.base_type).name(),
                    other.name
                );
            }
            message
        })
    }
}

/// `variable 'name' (vr 3)`, the way every message names a variable.
pub fn describe(variable: &Variable) -> String {
    format!(
        "variable '{}' (vr {})",
        variable.name, variable.value_reference
    )
}

/// The FMI 2.0 rules for which variables `fmi2Set*` may change in which state
/// (FMI 2.0.4 §4.2.4, footnotes to `fmi2SetXXX`).
pub(crate) fn check_settable(variable: &Variable, state: State) -> Result<(), String> {
    let phase = match state {
        State::Instantiated => SettingPhase::Instantiated,
        State::InitializationMode => SettingPhase::Initialization,
        State::ContinuousTimeMode => SettingPhase::ContinuousTime,
        _ => SettingPhase::Running,
    };
    settable(variable, phase, state.name(), "fmi2")
}

/// Where a variable is being set, as far as the setting rules care (the same in FMI 2.0 and
/// FMI 3.0).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SettingPhase {
    /// Before initialization: inputs and everything with a start value that is not
    /// calculated.
    Instantiated,
    /// Initialization Mode: inputs and `initial="exact"` variables.
    Initialization,
    /// Model Exchange's Continuous-Time Mode: continuous-time inputs only.
    ContinuousTime,
    /// After initialization otherwise (Event Mode, a Co-Simulation step's end): inputs and
    /// tunable parameters.
    Running,
}

/// The setting rules (FMI 2.0.4 §4.2.4, FMI 3.0 §2.2.10): whether `variable` may be set in
/// `phase`; `state` names the state in messages and `api` (`"fmi2"`, `"fmi3"`) prefixes the
/// function names they mention. Allocates only to say why not (it runs for every element of
/// every `Set*`).
pub fn settable(
    variable: &Variable,
    phase: SettingPhase,
    state: &str,
    api: &str,
) -> Result<(), String> {
    let what = || describe(variable);
    let is_input = variable.causality == Causality::Input;
    // An omitted `initial` means the standard's default (exact for parameters).
    let initial = variable.effective_initial();
    let calculated = matches!(
        variable.causality,
        Causality::CalculatedParameter | Causality::Independent
    ) || (initial == Some(Initial::Calculated) && !is_input);
    if variable.variability == Variability::Constant {
        return Err(format!("{} is a constant and cannot be set", what()));
    }
    if calculated {
        return Err(format!(
            "{} is calculated by the FMU (causality {:?}, initial {:?}) and cannot be set",
            what(),
            variable.causality,
            initial
        ));
    }
    let allowed = match phase {
        SettingPhase::Instantiated => {
            is_input || matches!(initial, Some(Initial::Exact | Initial::Approx))
        }
        SettingPhase::Initialization => is_input || initial == Some(Initial::Exact),
        // Model Exchange: relations are frozen between events, so only continuous-time inputs
        // may change there; discrete inputs and tunable parameters wait for Event Mode.
        SettingPhase::ContinuousTime => is_input && variable.variability == Variability::Continuous,
        SettingPhase::Running => {
            is_input
                || (variable.causality == Causality::Parameter
                    && variable.variability == Variability::Tunable)
        }
    };
    if allowed {
        return Ok(());
    }
    let what = what();
    Err(match phase {
        SettingPhase::Initialization => format!(
            "{what} has initial=\"approx\" and can only be set before {api}EnterInitializationMode"
        ),
        SettingPhase::ContinuousTime
            if is_input || variable.variability == Variability::Tunable =>
        {
            format!(
                "{what} (variability {:?}) cannot be set in ContinuousTimeMode: only \
                 continuous-time inputs can; set it in EventMode ({api}EnterEventMode first)",
                variable.variability
            )
        }
        _ if variable.causality == Causality::Parameter => format!(
            "{what} is a fixed parameter and can only be set before {api}ExitInitializationMode"
        ),
        _ => format!(
            "{what} (causality {:?}) cannot be set in state {state}: only inputs and tunable \
             parameters can be set after initialization",
            variable.causality
        ),
    })
}

/// The experiment of `fmi2SetupExperiment` (and of `fmi3EnterInitializationMode`, which
/// takes the same three settings) checked: a tolerance, if given, finite and > 0, a finite
/// start time, a stop time, if given, finite and not before the start time.
pub fn check_experiment(
    tolerance: Option<f64>,
    start_time: f64,
    stop_time: Option<f64>,
) -> Result<(), String> {
    if let Some(tol) = tolerance {
        if !(tol.is_finite() && tol > 0.0) {
            return Err(format!("tolerance = {tol:?}: must be finite and > 0"));
        }
    }
    if !start_time.is_finite() {
        return Err(format!("startTime = {start_time:?}: must be finite"));
    }
    if let Some(stop) = stop_time {
        if !stop.is_finite() || stop < start_time {
            return Err(format!(
                "stopTime = {stop:?}: must be finite and not before startTime = {start_time:?}"
            ));
        }
    }
    Ok(())
}

/// Experiment settings of `fmi2SetupExperiment`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Experiment {
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
}

impl Default for Experiment {
    fn default() -> Self {
        Experiment {
            start_time: 0.0,
            stop_time: None,
        }
    }
}

/// Co-Simulation time bookkeeping, reset together with the model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Clock {
    /// End of the last successful communication step (the next `currentCommunicationPoint`).
    pub(crate) time: f64,
    /// `fmi2LastSuccessfulTime`.
    pub(crate) last_successful_time: f64,
    /// `fmi2DoStepStatus`: the status of the last `fmi2DoStep`.
    pub(crate) last_step_status: fmi2Status,
    /// `fmi2Terminated`: the model asked to end the simulation.
    pub(crate) terminated: bool,
}

impl Clock {
    fn at(time: f64) -> Self {
        Clock {
            time,
            last_successful_time: time,
            last_step_status: fmi2Status_fmi2OK,
            terminated: false,
        }
    }
}

/// How far `currentCommunicationPoint` may be from the previous step's end (and a step's end
/// beyond the stop time) and still count as equal: a few thousand ulps of accumulated
/// round-off of `t += h` in the importer.
pub(crate) fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// An instance of the FMU; the `fmi2Component` is a pointer to a boxed `Instance`.
///
/// An FMU-state snapshot ([`Snapshot`]) is `(state, experiment, clock, model.clone())`: all
/// plain values. The logger and the resource location are not part of it.
pub struct Instance<M: CoSimModel> {
    magic: u64,
    pub(crate) logger: Logger,
    pub(crate) state: State,
    /// `fmuType` of `fmi2Instantiate`: fixed for the instance's life (also over `fmi2Reset`).
    pub(crate) interface: Interface,
    pub(crate) model: M,
    /// `fmuResourceLocation` (a URI; may be absent), kept for models that will need files.
    #[allow(dead_code)]
    pub(crate) resource_location: Option<String>,
    pub(crate) experiment: Experiment,
    pub(crate) clock: Clock,
    index: VariableIndex,
    /// The FMU states this instance handed out and the importer has not freed yet.
    pub(crate) fmu_states: Registry,
}

impl<M: CoSimModel> Drop for Instance<M> {
    fn drop(&mut self) {
        self.fmu_states.free_all::<Snapshot<M>>();
    }
}

impl<M: CoSimModel> Instance<M> {
    pub(crate) fn new(
        callbacks: fmi2CallbackFunctions,
        instance_name: &str,
        resource_location: Option<String>,
        logging_on: bool,
        interface: Interface,
    ) -> Self {
        Instance {
            magic: MAGIC,
            logger: Logger::new(callbacks, instance_name, logging_on),
            state: State::Instantiated,
            interface,
            model: M::new(),
            resource_location,
            experiment: Experiment::default(),
            clock: Clock::at(0.0),
            index: VariableIndex::new(M::variables()),
            fmu_states: Registry::default(),
        }
    }

    /// `fmi2SetFMUstate`: everything of the snapshot, including the state machine's state (so
    /// restoring a state saved before an error leaves the Error state).
    /// Whether an instance of this interface type can be in `state` (a deserialized FMU state
    /// of the other type cannot be restored here).
    pub(crate) fn can_be_in(&self, state: State) -> bool {
        let model_exchange_only = matches!(state, State::EventMode | State::ContinuousTimeMode);
        let co_simulation_only = matches!(
            state,
            State::StepComplete | State::StepInProgress | State::StepFailed | State::StepCanceled
        );
        match self.interface {
            Interface::CoSimulation => !model_exchange_only,
            Interface::ModelExchange => !co_simulation_only,
        }
    }

    pub(crate) fn restore(&mut self, snapshot: &Snapshot<M>) {
        self.model = snapshot.model.clone();
        self.experiment = snapshot.experiment;
        self.clock = snapshot.clock;
        self.state = snapshot.state;
    }

    /// The instance behind `c`, or `None` for NULL or a pointer that is not a live instance.
    ///
    /// # Safety
    /// `c` must be NULL or a pointer returned by [`Self::into_component`] and not yet freed.
    pub unsafe fn from_component<'a>(c: fmi2Component) -> Option<&'a mut Self> {
        let instance = unsafe { (c as *mut Self).as_mut()? };
        (instance.magic == MAGIC).then_some(instance)
    }

    /// The model inside (for a model's own tests, which look behind the C functions).
    pub fn model(&self) -> &M {
        &self.model
    }

    pub(crate) fn into_component(self: Box<Self>) -> fmi2Component {
        Box::into_raw(self) as fmi2Component
    }

    /// Frees the instance behind `c` (a no-op for NULL or a pointer that is not an instance).
    ///
    /// # Safety
    /// As for [`Self::from_component`]; `c` must not be used afterwards.
    pub(crate) unsafe fn free(c: fmi2Component) {
        if let Some(instance) = unsafe { Self::from_component(c) } {
            instance.magic = 0;
            let boxed = unsafe { Box::from_raw(instance as *mut Self) };
            // A panicking Drop of the model must not unwind into the importer.
            let _ = catch_unwind(AssertUnwindSafe(move || drop(boxed)));
        }
    }

    /// `fmi2Reset`: start values, experiment defaults, state Instantiated; the logging settings
    /// stay as the importer set them.
    pub(crate) fn reset(&mut self) {
        self.model = M::new();
        self.experiment = Experiment::default();
        self.clock = Clock::at(0.0);
        self.state = State::Instantiated;
    }

    // ----- value access -------------------------------------------------------------------

    /// Reads `vrs` into `out` (same length); every value reference is checked first.
    pub(crate) fn get_values<T>(
        &self,
        value_type: ValueType,
        vrs: &[u32],
        out: &mut [T],
        read: impl Fn(&M, u32) -> T,
    ) -> Outcome {
        for &vr in vrs {
            self.index.lookup(value_type, vr).map_err(Failure::error)?;
        }
        for (slot, &vr) in out.iter_mut().zip(vrs) {
            *slot = read(&self.model, vr);
        }
        Ok(fmi2Status_fmi2OK)
    }

    /// Writes `values` to `vrs`. Every value reference, setting rule and value check is
    /// applied to all elements before the model sees any of them.
    pub(crate) fn set_values<T: Copy + std::fmt::Debug>(
        &mut self,
        value_type: ValueType,
        vrs: &[u32],
        values: &[T],
        check_value: impl Fn(T) -> Result<(), String>,
        mut write: impl FnMut(&mut M, u32, T) -> Result<(), String>,
    ) -> Outcome {
        for (&vr, &value) in vrs.iter().zip(values) {
            let variable = self.index.lookup(value_type, vr).map_err(Failure::error)?;
            check_settable(variable, self.state).map_err(Failure::error)?;
            check_value(value).map_err(|why| {
                Failure::error(format!("{} = {value:?}: {why}", describe(variable)))
            })?;
        }
        for (&vr, &value) in vrs.iter().zip(values) {
            write(&mut self.model, vr, value).map_err(|why| {
                let variable = self.index.find(value_type, vr).expect("checked above");
                Failure::error(format!("{} = {value:?}: {why}", describe(variable)))
            })?;
        }
        Ok(fmi2Status_fmi2OK)
    }

    /// `fmi2SetRealInputDerivatives`: every element is checked (a Real input that may be set
    /// now, order >= 1, a finite value) before the model sees any of them.
    pub(crate) fn set_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Outcome {
        let describe_element = |variable: &Variable, order: i32, value: f64| {
            format!(
                "derivative of order {order} of {} = {value:?}",
                describe(variable)
            )
        };
        for ((&vr, &order), &value) in vrs.iter().zip(orders).zip(values) {
            let variable = self
                .index
                .lookup(ValueType::Real, vr)
                .map_err(Failure::error)?;
            if variable.causality != Causality::Input {
                return Err(Failure::error(format!(
                    "{} has causality {:?}: only Real inputs have input derivatives",
                    describe(variable),
                    variable.causality
                )));
            }
            check_settable(variable, self.state).map_err(Failure::error)?;
            if order < 1 {
                return Err(Failure::error(format!(
                    "{}: the order must be >= 1",
                    describe_element(variable, order, value)
                )));
            }
            if !value.is_finite() {
                return Err(Failure::error(format!(
                    "{}: a derivative must be finite",
                    describe_element(variable, order, value)
                )));
            }
        }
        for ((&vr, &order), &value) in vrs.iter().zip(orders).zip(values) {
            self.model
                .set_real_input_derivative(vr, order, value)
                .map_err(|why| {
                    let variable = self.index.find(ValueType::Real, vr).expect("checked above");
                    Failure::error(format!(
                        "{}: {why}",
                        describe_element(variable, order, value)
                    ))
                })?;
        }
        Ok(fmi2Status_fmi2OK)
    }

    /// `fmi2GetRealOutputDerivatives`: Real outputs, `1 <= order <= maxOutputDerivativeOrder`.
    pub(crate) fn get_output_derivatives(
        &self,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
    ) -> Outcome {
        let max = M::MAX_OUTPUT_DERIVATIVE_ORDER;
        for (&vr, &order) in vrs.iter().zip(orders) {
            let variable = self
                .index
                .lookup(ValueType::Real, vr)
                .map_err(Failure::error)?;
            if variable.causality != Causality::Output {
                return Err(Failure::error(format!(
                    "{} has causality {:?}: only outputs have output derivatives",
                    describe(variable),
                    variable.causality
                )));
            }
            if !(1..=max).contains(&order) {
                return Err(Failure::error(format!(
                    "derivative of order {order} of {}: the order must lie in 1..={max} \
                     (maxOutputDerivativeOrder=\"{max}\")",
                    describe(variable)
                )));
            }
        }
        for ((slot, &vr), &order) in out.iter_mut().zip(vrs).zip(orders) {
            *slot = self
                .model
                .get_real_output_derivative(vr, order)
                .map_err(|why| {
                    let variable = self.index.find(ValueType::Real, vr).expect("checked above");
                    Failure::error(format!(
                        "derivative of order {order} of {}: {why}",
                        describe(variable)
                    ))
                })?;
        }
        Ok(fmi2Status_fmi2OK)
    }

    /// After a successful `exit_initialization`: the model's message, under logEvents.
    pub(crate) fn log_initialization_message(&self) {
        if let Some(message) = self.model.initialization_message() {
            self.logger.log(
                LogCategory::Events,
                &format!("fmi2ExitInitializationMode: {message}"),
            );
        }
    }

    // ----- Co-Simulation ------------------------------------------------------------------

    pub(crate) fn do_step(&mut self, current_point: f64, step_size: f64) -> Outcome {
        if !(step_size.is_finite() && step_size > 0.0) {
            return Err(Failure::error(format!(
                "communicationStepSize = {step_size:?}: must be finite and > 0"
            )));
        }
        let time = self.clock.time;
        if !current_point.is_finite() || (current_point - time).abs() > time_tolerance(time) {
            return Err(Failure::error(format!(
                "currentCommunicationPoint = {current_point:?} is not the end of the previous \
                 step, t = {time:?}: this FMU can only continue from there"
            )));
        }
        let mut end = current_point + step_size;
        if let Some(stop) = self.experiment.stop_time {
            if end > stop + time_tolerance(stop) {
                return Err(Failure::error(format!(
                    "step from {current_point:?} by communicationStepSize = {step_size:?} ends \
                     at {end:?}, after stopTime = {stop:?} of fmi2SetupExperiment"
                )));
            }
            end = end.min(stop);
        }
        if end <= time {
            return Err(Failure::error(format!(
                "communicationStepSize = {step_size:?} is too small to advance from t = {time:?}"
            )));
        }
        let Instance { model, logger, .. } = self;
        let result =
            logger.with_model_log("fmi2DoStep", |log| model.do_step(time, end - time, log));
        match result {
            StepResult::Ok => {
                self.clock = Clock::at(end);
                Ok(fmi2Status_fmi2OK)
            }
            StepResult::Discard(reason) => Err(self.step_failed(time, end, false, &reason)),
            StepResult::Terminate(reason) => Err(self.step_failed(time, end, true, &reason)),
            StepResult::Error(reason) => {
                self.clock.last_step_status = fmi2Status_fmi2Error;
                Err(Failure::error(format!(
                    "step from t = {time:?} to {end:?} failed: {reason}"
                )))
            }
        }
    }

    /// A Discard or Terminate: the model stays at its last successful time.
    fn step_failed(&mut self, from: f64, to: f64, terminate: bool, reason: &str) -> Failure {
        let reached = self.model.time();
        self.state = State::StepFailed;
        self.clock.last_successful_time = reached;
        self.clock.last_step_status = fmi2Status_fmi2Discard;
        self.clock.terminated = terminate;
        let what = if terminate {
            "the model requested termination"
        } else {
            "the step could not be completed"
        };
        Failure::discard(format!(
            "step from t = {from:?} to {to:?} stopped at last successful time {reached:?}: \
             {what}: {reason}"
        ))
    }
}

/// The message of a panic's payload (a `&str` or a `String`), or "(no message)".
pub fn panic_message(payload: &(dyn Any + Send)) -> &str {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("(no message)")
}

impl<M: CoSimModel> Frame for Instance<M> {
    type Status = fmi2Status;
    type State = State;
    type Kind = Interface;
    type Failure = Failure;
    const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
    const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

    fn state_mut(&mut self) -> &mut State {
        &mut self.state
    }

    fn kind(&self) -> Interface {
        self.interface
    }

    fn instantiated(&self) -> String {
        format!("as {}", self.interface.name())
    }

    fn log(&self, category: LogCategory, message: &str) {
        self.logger.log(category, message);
    }

    fn error(message: String) -> Failure {
        Failure::error(message)
    }

    fn into_parts(failure: Failure) -> (fmi2Status, String) {
        (failure.status, failure.message)
    }
}

/// The frame of every function that takes an instance: NULL/foreign pointer check, then
/// [`frame::run`] (the state-machine check, the body, one log message per failure, and panics
/// turned into `fmi2Fatal`). Nothing unwinds out of here.
///
/// # Safety
/// `c` must be NULL or a live component of this FMU; the body's own pointer arguments are
/// its responsibility.
pub(crate) unsafe fn run<M: CoSimModel>(
    c: fmi2Component,
    spec: &FnSpec,
    body: impl FnOnce(&mut Instance<M>) -> Outcome,
) -> fmi2Status {
    // Without an instance there is no logger to report to.
    let Some(instance) = (unsafe { Instance::<M>::from_component(c) }) else {
        return fmi2Status_fmi2Error;
    };
    frame::run(instance, spec, body)
}
