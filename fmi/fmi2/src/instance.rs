//! One FMU instance: the importer's callbacks, the state machine, the model and the
//! communication-point bookkeeping. Everything here is safe Rust; `ffi` turns raw pointers
//! into the arguments of these methods.

use crate::sys::{
    fmi2CallbackFunctions, fmi2Component, fmi2Status, fmi2Status_fmi2Discard, fmi2Status_fmi2Error,
    fmi2Status_fmi2Fatal, fmi2Status_fmi2OK,
};
use fmi_core::index::{describe, ValueType, VariableIndex};
use fmi_core::logging::Log;
use fmi_core::registry::Registry;
use fmi_core::setting::{settable, SettingPhase};
use fmi_core::snapshot::Experiment;
use fmi_core::{step, values, CoSimModel, Failure, LogCategory, StepResult};
use model_description::{Causality, Variable};

use super::fmu_state::Snapshot;
use super::logging::Logger;
use super::state_machine::{FnSpec, Interface, State};

/// Marks a live instance, so that a pointer that is not one of ours (or was freed and
/// overwritten) is refused instead of used.
const MAGIC: u64 = 0x5275_7374_464d_4932;

pub(crate) type Outcome = Result<fmi2Status, Failure>;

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
            fmu_states: Registry::new("fmi2GetFMUstate or fmi2DeSerializeFMUstate"),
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

    /// `SetFMUstate`: everything of the snapshot, including the state machine's state (so
    /// restoring a state saved before an error leaves the Error state), if this instance can
    /// be in its state.
    pub(crate) fn restore(&mut self, snapshot: &Snapshot<M>) -> Result<(), Failure> {
        if !self.can_be_in(snapshot.saved.state) {
            return Err(Failure::error(format!(
                "argument FMUstate was taken in state {} of an instance of the other \
                 interface type: this instance is {}",
                snapshot.saved.state,
                self.interface.name()
            )));
        }
        self.put_back(&snapshot.saved);
        Ok(())
    }

    /// What `fmi2SetupExperiment` sets besides the experiment and the clock's time
    /// (`fmi_core::impl_glue!`): the last successful time.
    pub(crate) fn on_setup_experiment(&mut self, start_time: f64) {
        self.clock.last_successful_time = start_time;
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
        let lookup = |vr| self.index.lookup(value_type, vr).map(|_| ());
        values::get_values(
            &self.model,
            vrs,
            out,
            |vr| lookup(vr).map_err(Failure::error),
            read,
        )?;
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
        write: impl FnMut(&mut M, u32, T) -> Result<(), String>,
    ) -> Outcome {
        let Instance {
            model,
            index,
            state,
            ..
        } = self;
        let settable = |vr| {
            let variable = index.lookup(value_type, vr).map_err(Failure::error)?;
            check_settable(variable, *state).map_err(Failure::error)?;
            Ok(variable)
        };
        values::set_values(model, vrs, values, settable, check_value, write)?;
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
        let lookup = |vr| {
            self.index
                .lookup(ValueType::Real, vr)
                .map_err(Failure::error)
        };
        values::get_output_derivatives(&self.model, vrs, orders, out, lookup)?;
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
        let time = self.clock.time;
        let end = step::step_end(
            time,
            current_point,
            step_size,
            self.experiment.stop_time,
            "fmi2SetupExperiment",
        )?;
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
                Err(step::failed(time, end, &reason))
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
        step::stopped(from, to, reached, terminate, reason)
    }
}

fmi_core::impl_glue! {
    handle: fmi2Component,
    status: fmi2Status,
    discard: fmi2Status_fmi2Discard,
    error: fmi2Status_fmi2Error,
    fatal: fmi2Status_fmi2Fatal,
    kind: Interface,
    instantiated: "as",
    fmu_state: "FMUstate",
    size_function: "fmi2SerializedFMUstateSize",
    completed_integrator_step: "fmi2CompletedIntegratorStep",
    raw: from_component into_component
}
