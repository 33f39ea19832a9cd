//! One FMI 3.0 instance: the importer's logger, the state machine, the model and the time
//! bookkeeping, and the frame ([`run`]) of every function that takes an instance. Safe Rust
//! except the pointer round trip; `ffi` turns the raw arguments into these methods' ones.
//! The category filter, the value-reference index, the setting rules, the FMU-state
//! registry and the frame are the core's (`fmi_core`).

use fmi_core::index::{describe, ValueType, VariableIndex};
use fmi_core::logging::{c_string, CategoryFilter, Log};
use fmi_core::registry::Registry;
use fmi_core::setting::{settable, SettingPhase};
use fmi_core::snapshot::Experiment;
use fmi_core::{step, values, CoSimModel, Failure, LogCategory, StepResult};
use model_description::fmi3::{access_type, AccessType};
use model_description::Variable;

use crate::fmu_state::Snapshot;
use crate::state_machine::{FnSpec, Interface, Kind, State};
use crate::sys::{
    fmi3Instance, fmi3InstanceEnvironment, fmi3LogMessageCallback, fmi3Status,
    fmi3Status_fmi3Discard, fmi3Status_fmi3Error, fmi3Status_fmi3Fatal, fmi3Status_fmi3OK,
    fmi3Status_fmi3Warning,
};

/// Marks a live instance, so that a pointer that is not one of ours is refused.
const MAGIC: u64 = 0x5275_7374_464d_4933;

pub(crate) type Outcome = Result<fmi3Status, Failure>;
pub(crate) const OK: Outcome = Ok(fmi3Status_fmi3OK);

/// The status a message of this category is logged with.
pub(crate) const fn status_of(category: LogCategory) -> fmi3Status {
    match category {
        LogCategory::Events => fmi3Status_fmi3OK,
        LogCategory::StatusWarning => fmi3Status_fmi3Warning,
        LogCategory::StatusDiscard => fmi3Status_fmi3Discard,
        LogCategory::StatusError => fmi3Status_fmi3Error,
        LogCategory::StatusFatal => fmi3Status_fmi3Fatal,
    }
}

/// The importer's `logMessage` callback and its environment, and the category filter
/// (the same categories and rules as FMI 2.0: docs/fmi-conformance.md). FMI 3.0 passes the
/// message as plain text (no printf format, no `#r1#` variable references), so nothing is
/// escaped.
pub struct Logger {
    environment: fmi3InstanceEnvironment,
    callback: fmi3LogMessageCallback,
    pub(crate) filter: CategoryFilter,
}

impl Logger {
    pub(crate) fn new(
        environment: fmi3InstanceEnvironment,
        callback: fmi3LogMessageCallback,
        logging_on: bool,
    ) -> Self {
        Logger {
            environment,
            callback,
            filter: CategoryFilter::new(logging_on),
        }
    }

    pub(crate) fn log_always(&self, status: fmi3Status, category: &str, message: &str) {
        log_raw(self.environment, self.callback, status, category, message);
    }
}

impl Log for Logger {
    fn filter(&self) -> &CategoryFilter {
        &self.filter
    }

    fn deliver(&self, category: LogCategory, message: &str) {
        self.log_always(status_of(category), category.name(), message);
    }
}

/// Calls the importer's `logMessage` (if any).
pub(crate) fn log_raw(
    environment: fmi3InstanceEnvironment,
    callback: fmi3LogMessageCallback,
    status: fmi3Status,
    category: &str,
    message: &str,
) {
    let Some(callback) = callback else { return };
    let category = c_string(category);
    let message = c_string(message);
    // SAFETY: the importer's callback, with NUL-terminated strings alive during the call.
    unsafe { callback(environment, status, category.as_ptr(), message.as_ptr()) };
}

/// Time bookkeeping, reset together with the model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Clock {
    /// Co-Simulation: the end of the last successful step (the next
    /// `currentCommunicationPoint`); Model Exchange: the time of `fmi3SetTime`.
    pub(crate) time: f64,
    /// The model asked to end the simulation.
    pub(crate) terminated: bool,
}

impl Clock {
    fn at(time: f64) -> Self {
        Clock {
            time,
            terminated: false,
        }
    }
}

/// What `fmi3DoStep` reports besides its status.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct StepReport {
    pub(crate) event_handling_needed: bool,
    pub(crate) terminate_simulation: bool,
    pub(crate) early_return: bool,
    pub(crate) last_successful_time: f64,
}

/// An instance of the FMU; the `fmi3Instance` is a pointer to a boxed `Instance`.
pub struct Instance<M: CoSimModel> {
    magic: u64,
    pub(crate) logger: Logger,
    pub(crate) state: State,
    pub(crate) interface: Interface,
    pub(crate) model: M,
    pub(crate) experiment: Experiment,
    pub(crate) clock: Clock,
    /// Number of event indicators this export serves (0 without Model Exchange).
    pub(crate) event_indicators: usize,
    index: VariableIndex,
    pub(crate) fmu_states: Registry,
}

impl<M: CoSimModel> Instance<M> {
    pub(crate) fn new(logger: Logger, interface: Interface, event_indicators: usize) -> Self {
        Instance {
            magic: MAGIC,
            logger,
            state: State::Instantiated,
            interface,
            model: M::new(),
            experiment: Experiment::default(),
            clock: Clock::at(0.0),
            event_indicators,
            index: VariableIndex::new(M::variables()),
            fmu_states: Registry::new("fmi3GetFMUState or fmi3DeserializeFMUState"),
        }
    }

    /// `SetFMUstate`: everything of the snapshot, including the state machine's state (so
    /// restoring a state saved before an error leaves the Error state), if this instance can
    /// be in its state.
    pub(crate) fn restore(&mut self, snapshot: &Snapshot<M>) -> Result<(), Failure> {
        if snapshot.interface.kind() != self.interface.kind()
            || !self.can_be_in(snapshot.saved.state)
        {
            return Err(Failure::error(format!(
                "argument FMUState was taken in state {} of an instance for {}: this \
                 instance is for {}",
                snapshot.saved.state,
                snapshot.interface.name(),
                self.interface.name()
            )));
        }
        self.put_back(&snapshot.saved);
        Ok(())
    }

    /// Whether an instance of this interface type can be in `state` (a deserialized FMU
    /// state of another interface type cannot be restored here).
    pub(crate) fn can_be_in(&self, state: State) -> bool {
        match self.interface {
            Interface::CoSimulation {
                event_mode_used, ..
            } => {
                state != State::ContinuousTimeMode && (event_mode_used || state != State::EventMode)
            }
            Interface::ModelExchange => !matches!(state, State::StepMode | State::StepDiscarded),
        }
    }

    /// What `fmi3EnterInitializationMode` sets besides the experiment and the clock's time
    /// (`fmi_core::impl_glue!`): the state Initialization Mode.
    pub(crate) fn on_setup_experiment(&mut self, _start_time: f64) {
        self.state = State::InitializationMode;
    }

    // ----- value access -------------------------------------------------------------------

    /// The table's variable of `vr` that the `fmi3Get/Set{access}` functions serve, or why not.
    /// FMI 3.0 §2.2.6.2 serves an Enumeration through `fmi3GetInt64`/`fmi3SetInt64`, so an
    /// Integer and an Enumeration are told apart here, though FMI 2 serves both as Integers
    /// (docs/fmi-conformance.md, "FMI 3.0").
    pub(crate) fn variable(
        &self,
        access: AccessType,
        vr: u32,
    ) -> Result<&'static Variable, Failure> {
        find_variable::<M>(&self.index, access, vr)
    }

    /// Writes `values` to `vrs`: every value reference, setting rule and value check first.
    pub(crate) fn set_values<T: Copy + std::fmt::Debug>(
        &mut self,
        access: AccessType,
        vrs: &[u32],
        values: &[T],
        check_value: impl Fn(T) -> Result<(), String>,
        write: impl FnMut(&mut M, u32, T) -> Result<(), String>,
    ) -> Outcome {
        let Instance {
            model,
            index,
            state,
            event_indicators,
            ..
        } = self;
        let settable = |vr| settable_variable::<M>(index, *state, *event_indicators, access, vr);
        values::set_values(model, vrs, values, settable, check_value, write)?;
        OK
    }

    /// The Float64 variables FMI 3.0 adds to the table: `time` and the event indicators.
    pub(crate) fn fmi3_float64_name(&self, vr: u32) -> Option<String> {
        fmi3_float64_name(self.event_indicators, vr)
    }

    /// The current time as `time` reads it.
    pub(crate) fn current_time(&self) -> f64 {
        match self.state {
            State::Instantiated => self.experiment.start_time,
            _ => self.clock.time,
        }
    }

    /// After a successful `exit_initialization`: the model's message, under logEvents.
    pub(crate) fn log_initialization_message(&self) {
        if let Some(message) = self.model.initialization_message() {
            self.logger.log(
                LogCategory::Events,
                &format!("fmi3ExitInitializationMode: {message}"),
            );
        }
    }

    // ----- Co-Simulation ------------------------------------------------------------------

    /// `fmi3DoStep`. Without early return the model's `do_step` (as `fmi2DoStep`); with
    /// `eventModeUsed` and `earlyReturnAllowed` its `do_step_to_event`, which stops right
    /// after the first event inside the step.
    pub(crate) fn do_step(
        &mut self,
        current_point: f64,
        step_size: f64,
        report: &mut StepReport,
    ) -> Outcome {
        let time = self.clock.time;
        report.last_successful_time = time;
        let end = step::step_end(
            time,
            current_point,
            step_size,
            self.experiment.stop_time,
            "fmi3EnterInitializationMode",
        )?;
        let early = self.interface.returns_early();
        let Instance { model, logger, .. } = self;
        let (result, event) = logger.with_model_log("fmi3DoStep", |log| {
            if early {
                model.do_step_to_event(time, end - time, log)
            } else {
                (model.do_step(time, end - time, log), None)
            }
        });
        match result {
            StepResult::Ok => {
                // An event strictly inside the step: the model stopped there.
                let reached = match event {
                    Some(t_event) if t_event < end => t_event,
                    _ => end,
                };
                self.clock.time = reached;
                report.last_successful_time = reached;
                report.early_return = reached < end;
                report.event_handling_needed = event.is_some();
                if event.is_some() {
                    let kind = if report.early_return {
                        "early return"
                    } else {
                        "event at the end of the step"
                    };
                    self.logger.log(
                        LogCategory::Events,
                        &format!(
                            "fmi3DoStep: {kind} at t = {reached:?} (step from {time:?} to \
                             {end:?}); eventHandlingNeeded = true"
                        ),
                    );
                }
                OK
            }
            StepResult::Discard(reason) => Err(self.step_failed(time, end, false, &reason, report)),
            StepResult::Terminate(reason) => {
                Err(self.step_failed(time, end, true, &reason, report))
            }
            StepResult::Error(reason) => Err(step::failed(time, end, &reason)),
        }
    }

    /// A Discard or Terminate: the model stays at its last successful time.
    fn step_failed(
        &mut self,
        from: f64,
        to: f64,
        terminate: bool,
        reason: &str,
        report: &mut StepReport,
    ) -> Failure {
        let reached = self.model.time();
        self.state = State::StepDiscarded;
        self.clock.time = reached;
        self.clock.terminated = terminate;
        report.last_successful_time = reached;
        report.terminate_simulation = terminate;
        report.early_return = false;
        step::stopped(from, to, reached, terminate, reason)
    }
}

/// The table's variable of `vr` that the `fmi3Get/Set{access}` functions serve, or why not.
/// FMI 3.0 §2.2.6.2 serves an Enumeration through `fmi3GetInt64`/`fmi3SetInt64`, so an
/// Integer and an Enumeration are told apart here, though FMI 2 serves both as Integers
/// (docs/fmi-conformance.md, "FMI 3.0").
fn find_variable<M: CoSimModel>(
    index: &VariableIndex,
    access: AccessType,
    vr: u32,
) -> Result<&'static Variable, Failure> {
    let value_type = match access {
        AccessType::Float64 => ValueType::Real,
        AccessType::Int32 | AccessType::Enumeration => ValueType::Integer,
        AccessType::Boolean => ValueType::Boolean,
    };
    match index.find(value_type, vr) {
        Some(variable) if access_type(variable.base_type) == access => Ok(variable),
        found => {
            let mut message = format!(
                "unknown value reference {vr}: no variable served by fmi3Get{0}/fmi3Set{0} \
                 has it",
                access.function_suffix()
            );
            let other = found.or_else(|| M::variables().iter().find(|v| v.value_reference == vr));
            if let Some(other) = other {
                let its = access_type(other.base_type);
                let article = if its == AccessType::Enumeration {
                    "an"
                } else {
                    "a"
                };
                message += &format!(
                    " ({} is {article} {}: use fmi3Get{2}/fmi3Set{2})",
                    describe(other),
                    its.element(),
                    its.function_suffix(),
                );
            }
            Err(Failure::error(message))
        }
    }
}

/// The variable of `vr` if it may be set now in `state` (the FMI 3.0 setting phases of the
/// core's rules). The FMI 3.0 additions (`time`, the event indicators) are calculated.
fn settable_variable<M: CoSimModel>(
    index: &VariableIndex,
    state: State,
    event_indicators: usize,
    access: AccessType,
    vr: u32,
) -> Result<&'static Variable, Failure> {
    if access == AccessType::Float64 {
        if let Some(what) = fmi3_float64_name(event_indicators, vr) {
            return Err(Failure::error(format!(
                "{what} is calculated by the FMU and cannot be set"
            )));
        }
    }
    let variable = find_variable::<M>(index, access, vr)?;
    let phase = match state {
        State::Instantiated => SettingPhase::Instantiated,
        State::InitializationMode => SettingPhase::Initialization,
        State::ContinuousTimeMode => SettingPhase::ContinuousTime,
        _ => SettingPhase::Running,
    };
    settable(variable, phase, state.name(), "fmi3").map_err(Failure::error)?;
    Ok(variable)
}

/// The Float64 variables FMI 3.0 adds to the table (modelDescription `fmi3` module):
/// `time` and the event indicators, named as a message names them.
fn fmi3_float64_name(event_indicators: usize, vr: u32) -> Option<String> {
    use model_description::fmi3::{event_indicator_index, TIME_VALUE_REFERENCE};
    if vr == TIME_VALUE_REFERENCE {
        return Some(format!("variable 'time' (vr {vr})"));
    }
    event_indicator_index(vr, event_indicators as u32)
        .map(|i| format!("event indicator {i} (vr {vr})"))
}

fmi_core::impl_glue! {
    handle: fmi3Instance,
    status: fmi3Status,
    discard: fmi3Status_fmi3Discard,
    error: fmi3Status_fmi3Error,
    fatal: fmi3Status_fmi3Fatal,
    kind: Kind,
    instantiated: "for",
    fmu_state: "FMUState",
    size_function: "fmi3SerializedFMUStateSize",
    completed_integrator_step: "fmi3CompletedIntegratorStep",
    raw: from_raw into_raw
}
