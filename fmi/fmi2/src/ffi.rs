//! The FMI 2.0 functions, generic over the model: `export_fmi2!` makes each `fmi2Xxx` C
//! symbol call the function of the same name here (`fmi2DoStep` → [`do_step`]). The argument
//! list of each function is written here only: the macro names the function and takes the C
//! parameter types from the header's `fmi2XxxTYPE`, so a signature here that differs from the
//! header's does not compile.
//!
//! All `unsafe` of the glue is here and in `instance::run`: raw pointers become checked
//! slices and strings (a NULL pointer with a non-zero length is an `fmi2Error` naming the
//! argument), and every body runs inside `catch_unwind`.
//!
//! # Safety
//! Every function is `unsafe`: the importer must pass pointers that are NULL or valid for the
//! lengths it passes, as the FMI 2.0 standard requires, and a component returned by
//! [`instantiate`] of the same model type.

#![allow(clippy::missing_safety_doc)]
// The bindgen constants of the header keep their C names (`fmi2StatusKind_fmi2Terminated`).
#![allow(non_upper_case_globals)]

use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

use crate::sys::*;
use fmi_core::index::ValueType;
use fmi_core::logging::Log;
use fmi_core::model_exchange::Names;
use fmi_core::pointers::{c_str, input, out_value, output};
use fmi_core::values::{any_value, not_supported};
use fmi_core::{CoSimModel, Failure, ModelExchange};

use super::instance::{run, Instance, Outcome};
use super::logging::log_raw;
use super::state_machine::{self, FnSpec, Interface, State};

const OK: Outcome = Ok(fmi2Status_fmi2OK);

// ----- inquiry ------------------------------------------------------------------------------

pub fn get_types_platform() -> *const c_char {
    fmi2TypesPlatform.as_ptr().cast()
}

pub fn get_version() -> *const c_char {
    fmi2Version.as_ptr().cast()
}

// ----- creation, destruction, logging -------------------------------------------------------

// The two `fmi2Instantiate` entries: the C arguments, then whether Model Exchange instances
// are offered.
fmi_core::entries_per_bound! {
    (
        instance_name: fmi2String,
        fmu_type: fmi2Type,
        fmu_guid: fmi2String,
        fmu_resource_location: fmi2String,
        functions: *const fmi2CallbackFunctions,
        visible: fmi2Boolean,
        logging_on: fmi2Boolean,
    ) -> fmi2Component;
    |model_exchange| {
        let (guid, resources) = (fmu_guid, fmu_resource_location);
        unsafe {
            instantiate_as::<M>(instance_name, fmu_type, guid, resources, functions, visible,
                logging_on, model_exchange)
        }
    };
    /// `fmi2Instantiate` of a Co-Simulation-only FMU: `fmuType = fmi2ModelExchange` is refused.
    instantiate<CoSimModel>: false;
    /// `fmi2Instantiate` of an FMU with both interface types: the instance is Co-Simulation or
    /// Model Exchange as `fmuType` says.
    instantiate_me<ModelExchange>: true;
}

#[allow(clippy::too_many_arguments)]
unsafe fn instantiate_as<M: CoSimModel>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
    model_exchange: bool,
) -> fmi2Component {
    let attempt = catch_unwind(AssertUnwindSafe(|| unsafe {
        // Without callbacks or a logger nothing can be reported: just refuse.
        let Some(&callbacks) = functions.as_ref() else {
            return ptr::null_mut();
        };
        if callbacks.logger.is_none() {
            return ptr::null_mut();
        }
        let name_ptr = if instance_name.is_null() {
            c"".as_ptr()
        } else {
            instance_name
        };
        let refuse = |message: String| {
            log_raw(
                &callbacks,
                name_ptr,
                fmi2Status_fmi2Error,
                "logStatusError",
                &format!("fmi2Instantiate: {message}"),
            );
            ptr::null_mut()
        };
        let name = match c_str(instance_name) {
            None => return refuse("argument instanceName is NULL".into()),
            Some(name) if name.is_empty() => {
                return refuse("argument instanceName is empty".into())
            }
            Some(name) => name,
        };
        let interface = match fmu_type {
            fmi2Type_fmi2CoSimulation => Interface::CoSimulation,
            fmi2Type_fmi2ModelExchange if model_exchange => Interface::ModelExchange,
            fmi2Type_fmi2ModelExchange => {
                return refuse(format!(
                    "fmuType = {fmu_type} (fmi2ModelExchange) is not supported: {} implements \
                     Co-Simulation only",
                    M::MODEL_IDENTIFIER
                ))
            }
            other => {
                return refuse(format!(
                    "fmuType = {other} is not an fmi2Type (fmi2ModelExchange = \
                     {fmi2Type_fmi2ModelExchange}, fmi2CoSimulation = {fmi2Type_fmi2CoSimulation})"
                ))
            }
        };
        match c_str(fmu_guid) {
            None => return refuse("argument fmuGUID is NULL".into()),
            Some(guid) if guid != M::GUID => {
                return refuse(format!(
                    "fmuGUID = \"{guid}\" does not match the GUID \"{}\" of {} (a modelDescription.xml \
                     of another FMU or version?)",
                    M::GUID,
                    M::MODEL_IDENTIFIER
                ))
            }
            Some(_) => {}
        }
        let resources = c_str(fmu_resource_location);
        match catch_unwind(AssertUnwindSafe(|| {
            Box::new(Instance::<M>::new(
                callbacks,
                &name,
                resources,
                logging_on != 0,
                interface,
            ))
        })) {
            Ok(instance) => instance.into_component(),
            Err(_) => {
                log_raw(
                    &callbacks,
                    name_ptr,
                    fmi2Status_fmi2Fatal,
                    "logStatusFatal",
                    "fmi2Instantiate: internal error (panic) while creating the model",
                );
                ptr::null_mut()
            }
        }
    }));
    attempt.unwrap_or(ptr::null_mut())
}

pub unsafe fn free_instance<M: CoSimModel>(c: fmi2Component) {
    let _ = catch_unwind(|| unsafe { Instance::<M>::free(c) });
}

// ----- initialization, termination, reset ---------------------------------------------------

pub unsafe fn enter_initialization_mode<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        run::<M>(c, &state_machine::ENTER_INITIALIZATION_MODE, |inst| {
            inst.state = State::InitializationMode;
            OK
        })
    }
}

/// `fmi2ExitInitializationMode` of a Co-Simulation-only FMU: to StepComplete.
pub unsafe fn exit_initialization_mode<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        run::<M>(c, &state_machine::EXIT_INITIALIZATION_MODE, |inst| {
            if inst.interface != Interface::CoSimulation {
                return Err(Failure::error(
                    "a Model Exchange instance of an FMU exported without Model Exchange",
                ));
            }
            inst.model.exit_initialization().map_err(Failure::error)?;
            inst.log_initialization_message();
            inst.state = State::StepComplete;
            OK
        })
    }
}

/// `fmi2ExitInitializationMode` of an FMU with both interface types: a Co-Simulation instance
/// goes to StepComplete, a Model Exchange instance to EventMode (FMI 2.0.4 section 3.2.3).
pub unsafe fn exit_initialization_mode_me<M: ModelExchange>(c: fmi2Component) -> fmi2Status {
    unsafe {
        run::<M>(c, &state_machine::EXIT_INITIALIZATION_MODE, |inst| {
            inst.model.exit_initialization().map_err(Failure::error)?;
            inst.log_initialization_message();
            inst.state = match inst.interface {
                Interface::CoSimulation => State::StepComplete,
                Interface::ModelExchange => {
                    let t = inst.clock.time;
                    inst.model.enter_model_exchange(t).map_err(Failure::error)?;
                    State::EventMode
                }
            };
            OK
        })
    }
}

// ----- getting and setting values -------------------------------------------------------------

unsafe fn get<M: CoSimModel, T>(
    c: fmi2Component,
    spec: &FnSpec,
    value_type: ValueType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    read: impl Fn(&M, u32) -> T,
) -> fmi2Status {
    unsafe {
        run::<M>(c, spec, |inst| {
            let vrs = input(vr, nvr, "vr", "nvr")?;
            let values = output(value, nvr, "value", "nvr")?;
            inst.get_values(value_type, vrs, values, read)
        })
    }
}

// The C arguments plus the two per-type rules: the value check and the model's setter.
#[allow(clippy::too_many_arguments)]
unsafe fn set<M: CoSimModel, T: Copy + std::fmt::Debug>(
    c: fmi2Component,
    spec: &FnSpec,
    value_type: ValueType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    check: impl Fn(T) -> Result<(), String>,
    write: impl FnMut(&mut M, u32, T) -> Result<(), String>,
) -> fmi2Status {
    unsafe {
        run::<M>(c, spec, |inst| {
            let vrs = input(vr, nvr, "vr", "nvr")?;
            let values = input(value, nvr, "value", "nvr")?;
            inst.set_values(value_type, vrs, values, check, write)
        })
    }
}

/// A Real value must be finite (docs/fmi-conformance.md: NaN and infinite inputs are refused).
fn finite_real(v: f64) -> Result<(), String> {
    if v.is_finite() {
        Ok(())
    } else {
        Err("a Real value must be finite".into())
    }
}

/// The eight typed getters and setters, one row each: name, C value type, the state-machine
/// entry, the value type, and the model's reader (getters) or value check and writer
/// (setters). There are no String variables: any value reference of that type is unknown.
macro_rules! typed_access {
    ($(get $name:ident: $c_type:ty, $spec:ident, $kind:ident, $read:expr;)*
     $(set $set_name:ident: $set_type:ty, $set_spec:ident, $set_kind:ident, $check:expr, $write:expr;)*) => {
        $(
            pub unsafe fn $name<M: CoSimModel>(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut $c_type,
            ) -> fmi2Status {
                unsafe {
                    get::<M, _>(c, &state_machine::$spec, ValueType::$kind, vr, nvr, value, $read)
                }
            }
        )*
        $(
            pub unsafe fn $set_name<M: CoSimModel>(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const $set_type,
            ) -> fmi2Status {
                unsafe {
                    set::<M, _>(
                        c,
                        &state_machine::$set_spec,
                        ValueType::$set_kind,
                        vr,
                        nvr,
                        value,
                        $check,
                        $write,
                    )
                }
            }
        )*
    };
}

typed_access! {
    get get_real: fmi2Real, GET_REAL, Real, M::get_real;
    get get_integer: fmi2Integer, GET_INTEGER, Integer, M::get_integer;
    get get_boolean: fmi2Boolean, GET_BOOLEAN, Boolean,
        |m: &M, vr| fmi2Boolean::from(m.get_boolean(vr));
    get get_string: fmi2String, GET_STRING, String, |_: &M, _| ptr::null();
    set set_real: fmi2Real, SET_REAL, Real, finite_real, M::set_real;
    set set_integer: fmi2Integer, SET_INTEGER, Integer, any_value, M::set_integer;
    set set_boolean: fmi2Boolean, SET_BOOLEAN, Boolean, any_value,
        |m: &mut M, vr, v| m.set_boolean(vr, v != 0);
    set set_string: fmi2String, SET_STRING, String, any_value,
        |_: &mut M, _, _| Err("there are no String variables".into());
}

// ----- SetDebugLogging, Terminate, Reset and the FMU state: the core's bodies (fmi_core::glue)

fmi_core::common_calls!(
    fmi2Component,
    fmi2Status,
    fmi2FMUstate,
    fmi2Boolean,
    fmi2String,
    fmi2Byte,
    fmi2Real;
    experiment: setup_experiment SETUP_EXPERIMENT
);

// ----- derivatives ----------------------------------------------------------------------------

pub unsafe fn get_directional_derivative<M: CoSimModel>(
    c: fmi2Component,
    _v_unknown_ref: *const fmi2ValueReference,
    _n_unknown: usize,
    _v_known_ref: *const fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        run::<M>(c, &state_machine::GET_DIRECTIONAL_DERIVATIVE, |_| {
            not_supported("providesDirectionalDerivative=\"false\"")
        })
    }
}

pub unsafe fn set_real_input_derivatives<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        run::<M>(c, &state_machine::SET_REAL_INPUT_DERIVATIVES, |inst| {
            let vrs = input(vr, nvr, "vr", "nvr")?;
            let orders = input(order, nvr, "order", "nvr")?;
            let values = input(value, nvr, "value", "nvr")?;
            inst.set_input_derivatives(vrs, orders, values)
        })
    }
}

pub unsafe fn get_real_output_derivatives<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        run::<M>(c, &state_machine::GET_REAL_OUTPUT_DERIVATIVES, |inst| {
            let vrs = input(vr, nvr, "vr", "nvr")?;
            let orders = input(order, nvr, "order", "nvr")?;
            let values = output(value, nvr, "value", "nvr")?;
            inst.get_output_derivatives(vrs, orders, values)
        })
    }
}

// ----- Co-Simulation stepping and status ------------------------------------------------------

pub unsafe fn do_step<M: CoSimModel>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    unsafe {
        run::<M>(c, &state_machine::DO_STEP, |inst| {
            inst.do_step(current_communication_point, communication_step_size)
        })
    }
}

/// Never legal: this FMU never runs a step asynchronously, so no step is ever in progress.
pub unsafe fn cancel_step<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    unsafe { run::<M>(c, &state_machine::CANCEL_STEP, |_| OK) }
}

fn status_kind_name(kind: fmi2StatusKind) -> Result<&'static str, Failure> {
    Ok(match kind {
        fmi2StatusKind_fmi2DoStepStatus => "fmi2DoStepStatus",
        fmi2StatusKind_fmi2PendingStatus => "fmi2PendingStatus",
        fmi2StatusKind_fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime",
        fmi2StatusKind_fmi2Terminated => "fmi2Terminated",
        other => {
            return Err(Failure::error(format!(
                "s = {other} is not an fmi2StatusKind"
            )))
        }
    })
}

/// `fmi2Discard` is the standard's answer for a status the FMU cannot provide.
fn unavailable(kind: fmi2StatusKind, answered_by: &str) -> Outcome {
    let name = status_kind_name(kind)?;
    Err(Failure::discard(format!(
        "s = {name} is not available here (it is answered by {answered_by})"
    )))
}

fn getter_for(kind: fmi2StatusKind) -> &'static str {
    match kind {
        fmi2StatusKind_fmi2DoStepStatus => "fmi2GetStatus",
        fmi2StatusKind_fmi2LastSuccessfulTime => "fmi2GetRealStatus",
        fmi2StatusKind_fmi2Terminated => "fmi2GetBooleanStatus",
        _ => "fmi2GetStringStatus",
    }
}

/// One status getter: `answer` gives the value of kind `s` if this getter is the one that
/// answers it (each kind has one getter of its type), `None` otherwise.
unsafe fn status<M: CoSimModel, T>(
    c: fmi2Component,
    spec: &FnSpec,
    s: fmi2StatusKind,
    value: *mut T,
    answer: impl Fn(&Instance<M>, fmi2StatusKind) -> Option<T>,
) -> fmi2Status {
    unsafe {
        run::<M>(c, spec, |inst| {
            let value = out_value(value, "value")?;
            *value = match answer(inst, s) {
                Some(answered) => answered,
                None => return unavailable(s, getter_for(s)),
            };
            OK
        })
    }
}

/// The five status getters, one row each: name, C value type, state-machine entry, answer.
macro_rules! status_getters {
    ($($name:ident: $c_type:ty, $spec:ident, $answer:expr;)*) => {$(
        pub unsafe fn $name<M: CoSimModel>(
            c: fmi2Component,
            s: fmi2StatusKind,
            value: *mut $c_type,
        ) -> fmi2Status {
            unsafe { status::<M, _>(c, &state_machine::$spec, s, value, $answer) }
        }
    )*};
}

status_getters! {
    get_status: fmi2Status, GET_STATUS, |inst: &Instance<M>, s| {
        (s == fmi2StatusKind_fmi2DoStepStatus).then_some(inst.clock.last_step_status)
    };
    get_real_status: fmi2Real, GET_REAL_STATUS, |inst: &Instance<M>, s| {
        (s == fmi2StatusKind_fmi2LastSuccessfulTime).then_some(inst.clock.last_successful_time)
    };
    // No status kind has an Integer value.
    get_integer_status: fmi2Integer, GET_INTEGER_STATUS, |_: &Instance<M>, _| None;
    get_boolean_status: fmi2Boolean, GET_BOOLEAN_STATUS, |inst: &Instance<M>, s| {
        (s == fmi2StatusKind_fmi2Terminated).then_some(fmi2Boolean::from(inst.clock.terminated))
    };
    get_string_status: fmi2String, GET_STRING_STATUS, |_: &Instance<M>, s| {
        (s == fmi2StatusKind_fmi2PendingStatus)
            .then_some(c"no asynchronous step is pending".as_ptr())
    };
}

// ----- Model Exchange -------------------------------------------------------------------------

// The FMI 2.0 names of the Model Exchange arguments, and its name of the derivatives' call.
fmi_core::model_exchange_vector_calls! {
    fmi2Component, fmi2Status, fmi2Boolean, fmi2Real;
    Names { n_states: "nx", states: "x", nominals: "x_nominal", n_indicators: "ni" };
    get_derivatives = state_machine::GET_DERIVATIVES;
}

pub unsafe fn enter_event_mode<M: ModelExchange>(c: fmi2Component) -> fmi2Status {
    unsafe {
        run::<M>(c, &state_machine::ENTER_EVENT_MODE, |inst| {
            inst.model.enter_event_mode();
            inst.state = State::EventMode;
            OK
        })
    }
}

pub unsafe fn new_discrete_states<M: ModelExchange>(
    c: fmi2Component,
    event_info: *mut fmi2EventInfo,
) -> fmi2Status {
    unsafe {
        run::<M>(c, &state_machine::NEW_DISCRETE_STATES, |inst| {
            let out = out_value(event_info, "fmi2eventInfo")?;
            let Instance { model, logger, .. } = inst;
            let info = logger
                .with_model_log("fmi2NewDiscreteStates", |log| {
                    model.new_discrete_states(log)
                })
                .map_err(Failure::error)?;
            *out = fmi2EventInfo {
                newDiscreteStatesNeeded: info.new_discrete_states_needed.into(),
                terminateSimulation: info.terminate_simulation.into(),
                nominalsOfContinuousStatesChanged: info
                    .nominals_of_continuous_states_changed
                    .into(),
                valuesOfContinuousStatesChanged: info.values_of_continuous_states_changed.into(),
                nextEventTimeDefined: info.next_event_time.is_some().into(),
                nextEventTime: info.next_event_time.unwrap_or(0.0),
            };
            inst.clock.terminated = info.terminate_simulation;
            OK
        })
    }
}
