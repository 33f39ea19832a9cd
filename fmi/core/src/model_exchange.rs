//! The slice-level bodies of the Model Exchange calls, the same in FMI 2.0 and FMI 3.0: the
//! vector lengths, the pointer checks, the model's call and the finiteness of what it
//! computed. Each glue passes the names its header gives the arguments ([`Names`]).
//!
//! # Safety
//! As for [`crate::pointers`]: the importer passes pointers that are NULL or valid for the
//! lengths it passes.

#![allow(clippy::missing_safety_doc)]

use crate::logging::Log;
use crate::pointers::{input, out_value, output};
use crate::traits::ModelExchange;
use crate::Failure;

/// The argument names of one version's Model Exchange functions, as messages say them.
#[derive(Clone, Copy, Debug)]
pub struct Names {
    /// The length of a continuous-state vector (`nx`, `nContinuousStates`).
    pub n_states: &'static str,
    /// The continuous states (`x`, `continuousStates`).
    pub states: &'static str,
    /// The nominals (`x_nominal`, `nominals`).
    pub nominals: &'static str,
    /// The length of the event-indicator vector (`ni`, `nEventIndicators`).
    pub n_indicators: &'static str,
}

/// The `n` of a vector argument must be the FMU's fixed length.
pub fn check_length(n: usize, name: &str, expected: usize, what: &str) -> Result<(), Failure> {
    if n == expected {
        Ok(())
    } else {
        Err(Failure::error(format!(
            "{name} = {n}, but the FMU has {expected} {what}"
        )))
    }
}

fn check_state_count<M: ModelExchange>(n: usize, names: &Names) -> Result<(), Failure> {
    check_length(
        n,
        names.n_states,
        M::NUMBER_OF_CONTINUOUS_STATES,
        "continuous states",
    )
}

/// A non-finite element computed by the model: a Discard, so that the importer can retry
/// with a smaller step (FMI 2.0.4 §2.1.3, FMI 3.0 §2.2.3).
pub fn check_finite(values: &[f64], what: &str) -> Result<(), Failure> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(Failure::discard(format!(
            "{what}[{i}] = {:?} is not finite at the current time and states",
            values[i]
        ))),
    }
}

/// `SetTime`: a finite time, kept in `clock_time` and given to the model.
pub fn set_time<M: ModelExchange>(
    model: &mut M,
    clock_time: &mut f64,
    time: f64,
) -> Result<(), Failure> {
    if !time.is_finite() {
        return Err(Failure::error(format!("time = {time:?}: must be finite")));
    }
    *clock_time = time;
    model.set_time(time);
    Ok(())
}

pub unsafe fn set_continuous_states<M: ModelExchange>(
    model: &mut M,
    x: *const f64,
    n: usize,
    names: &Names,
) -> Result<(), Failure> {
    check_state_count::<M>(n, names)?;
    let x = unsafe { input(x, n, names.states, names.n_states)? };
    // A Discard, not an Error: a non-finite state usually comes from the importer's
    // integrator overshooting (an explicit step that blew up), and the standards have
    // Discard for a call the FMU cannot carry out with these values while the instance stays
    // usable, so the importer can retry with a smaller step. The states are left as they were.
    if let Some(i) = x.iter().position(|v| !v.is_finite()) {
        return Err(Failure::discard(format!(
            "{}[{i}] = {:?} is not finite; the continuous states are unchanged",
            names.states, x[i]
        )));
    }
    model.set_continuous_states(x);
    Ok(())
}

pub unsafe fn get_continuous_states<M: ModelExchange>(
    model: &M,
    x: *mut f64,
    n: usize,
    names: &Names,
) -> Result<(), Failure> {
    check_state_count::<M>(n, names)?;
    model.get_continuous_states(unsafe { output(x, n, names.states, names.n_states)? });
    Ok(())
}

pub unsafe fn get_nominals_of_continuous_states<M: ModelExchange>(
    model: &M,
    nominals: *mut f64,
    n: usize,
    names: &Names,
) -> Result<(), Failure> {
    check_state_count::<M>(n, names)?;
    let nominals = unsafe { output(nominals, n, names.nominals, names.n_states)? };
    model.get_nominals_of_continuous_states(nominals);
    check_finite(nominals, names.nominals)
}

pub unsafe fn get_derivatives<M: ModelExchange>(
    model: &M,
    derivatives: *mut f64,
    n: usize,
    names: &Names,
) -> Result<(), Failure> {
    check_state_count::<M>(n, names)?;
    let dx = unsafe { output(derivatives, n, "derivatives", names.n_states)? };
    model.get_derivatives(dx);
    check_finite(dx, "derivatives")
}

pub unsafe fn get_event_indicators<M: ModelExchange>(
    model: &M,
    event_indicators: *mut f64,
    n: usize,
    names: &Names,
) -> Result<(), Failure> {
    check_length(
        n,
        names.n_indicators,
        M::NUMBER_OF_EVENT_INDICATORS,
        "event indicators",
    )?;
    let z = unsafe { output(event_indicators, n, "eventIndicators", names.n_indicators)? };
    model.get_event_indicators(z);
    check_finite(z, "eventIndicators")
}

/// `CompletedIntegratorStep`: the two out-flags written, `Ok(terminate)`. `function` names
/// the call in the model's log messages.
pub unsafe fn completed_integrator_step<M: ModelExchange, B: From<bool>>(
    model: &mut M,
    logger: &impl Log,
    function: &str,
    enter_event_mode: *mut B,
    terminate_simulation: *mut B,
) -> Result<bool, Failure> {
    let enter = unsafe { out_value(enter_event_mode, "enterEventMode")? };
    let terminate = unsafe { out_value(terminate_simulation, "terminateSimulation")? };
    let event = logger.with_model_log(function, |log| model.completed_integrator_step(log));
    *enter = event.enter_event_mode.into();
    *terminate = event.terminate_simulation.into();
    Ok(event.terminate_simulation)
}

/// One glue's instance of a Model Exchange model, as the bodies of `SetTime`,
/// `EnterContinuousTimeMode` and `CompletedIntegratorStep` see it.
pub trait Glue {
    type Model: ModelExchange;
    type Logger: Log;
    /// The C name of `CompletedIntegratorStep`, for the model's log messages.
    const COMPLETED_INTEGRATOR_STEP: &'static str;
    /// The parts these calls change, borrowed together.
    fn parts(&mut self) -> Parts<'_, Self::Model, Self::Logger>;
    /// The state machine to Continuous-Time Mode.
    fn to_continuous_time_mode(&mut self);
}

/// What [`Glue::parts`] lends: the model, the logger, the clock's time and whether the model
/// asked to end the simulation.
pub struct Parts<'a, M, L> {
    pub model: &'a mut M,
    pub logger: &'a L,
    pub time: &'a mut f64,
    pub terminated: &'a mut bool,
}

/// `SetTime` of an instance.
pub fn set_time_of<I: Glue>(inst: &mut I, time: f64) -> Result<(), Failure> {
    let parts = inst.parts();
    set_time(parts.model, parts.time, time)
}

/// `EnterContinuousTimeMode`: the model, then the state machine.
pub fn enter_continuous_time_mode<I: Glue>(inst: &mut I) -> Result<(), Failure> {
    inst.parts().model.enter_continuous_time_mode();
    inst.to_continuous_time_mode();
    Ok(())
}

/// `CompletedIntegratorStep` of an instance (see [`completed_integrator_step`]).
pub unsafe fn completed_integrator_step_of<I: Glue, B: From<bool>>(
    inst: &mut I,
    enter_event_mode: *mut B,
    terminate_simulation: *mut B,
) -> Result<(), Failure> {
    let parts = inst.parts();
    *parts.terminated = unsafe {
        completed_integrator_step(
            parts.model,
            parts.logger,
            I::COMPLETED_INTEGRATOR_STEP,
            enter_event_mode,
            terminate_simulation,
        )?
    };
    Ok(())
}

/// The thin wrappers of the Model Exchange calls, for a glue whose `ffi` module has
/// `run::<M>(instance, &spec, body)`, `OK` and `state_machine` in scope and whose instance
/// implements [`Glue`]: `SetTime`, `EnterContinuousTimeMode`, `CompletedIntegratorStep`,
/// and the five calls on a vector (`SetContinuousStates`, `GetContinuousStates`,
/// `GetNominalsOfContinuousStates`, the derivatives and `GetEventIndicators`), each the body
/// here of the same name. A glue gives its C types (instance, status, boolean, real), the
/// [`Names`] its header gives the arguments, and the name and state-machine entry of the one
/// call the two versions name differently, the derivatives (`fmi2GetDerivatives`,
/// `fmi3GetContinuousStateDerivatives`).
#[doc(hidden)]
#[macro_export]
macro_rules! model_exchange_vector_calls {
    ($instance:ty, $status:ty, $boolean:ty, $real:ty; $names:expr;
     $derivatives:ident = $derivatives_spec:expr;) => {
        /// The argument names of this version's Model Exchange functions.
        const NAMES: $crate::model_exchange::Names = $names;

        pub unsafe fn set_time<M: $crate::ModelExchange>(c: $instance, time: f64) -> $status {
            unsafe {
                run::<M>(c, &state_machine::SET_TIME, |inst| {
                    $crate::model_exchange::set_time_of(inst, time)?;
                    OK
                })
            }
        }

        pub unsafe fn enter_continuous_time_mode<M: $crate::ModelExchange>(c: $instance) -> $status {
            unsafe {
                run::<M>(c, &state_machine::ENTER_CONTINUOUS_TIME_MODE, |inst| {
                    $crate::model_exchange::enter_continuous_time_mode(inst)?;
                    OK
                })
            }
        }

        pub unsafe fn completed_integrator_step<M: $crate::ModelExchange>(
            c: $instance,
            _no_set_fmu_state_prior_to_current_point: $boolean,
            enter_event_mode: *mut $boolean,
            terminate_simulation: *mut $boolean,
        ) -> $status {
            unsafe {
                run::<M>(c, &state_machine::COMPLETED_INTEGRATOR_STEP, |inst| {
                    $crate::model_exchange::completed_integrator_step_of(
                        inst,
                        enter_event_mode,
                        terminate_simulation,
                    )?;
                    OK
                })
            }
        }
        $crate::model_exchange_vector_calls!(@rows $instance, $status;
            set_continuous_states(x: *const $real), state_machine::SET_CONTINUOUS_STATES =>
                set_continuous_states(&mut);
            get_continuous_states(x: *mut $real), state_machine::GET_CONTINUOUS_STATES =>
                get_continuous_states(&);
            get_nominals_of_continuous_states(nominals: *mut $real),
                state_machine::GET_NOMINALS_OF_CONTINUOUS_STATES =>
                get_nominals_of_continuous_states(&);
            $derivatives(derivatives: *mut $real), $derivatives_spec => get_derivatives(&);
            get_event_indicators(event_indicators: *mut $real),
                state_machine::GET_EVENT_INDICATORS => get_event_indicators(&););
    };
    (@rows $instance:ty, $status:ty;
     $($name:ident($arg:ident: $ptr:ty), $spec:expr => $body:ident($($borrow:tt)*);)*) => {$(
        pub unsafe fn $name<M: $crate::ModelExchange>(c: $instance, $arg: $ptr, n: usize) -> $status {
            unsafe {
                run::<M>(c, &$spec, |inst| {
                    $crate::model_exchange::$body($($borrow)* inst.model, $arg, n, &NAMES)?;
                    OK
                })
            }
        }
    )*};
}
