//! The FMI 3.0 functions, generic over the model: `export_fmi3!` makes each `fmi3Xxx` C
//! symbol call the function here named in its table row (`fmi3DoStep` → [`do_step`]). Each
//! argument list is written here only; the macro takes the C types from the header's
//! `fmi3XxxTYPE`, so a signature here that differs from the header's does not compile.
//!
//! All `unsafe` of the glue is here and in `instance::run`: raw pointers become checked
//! slices and strings (`fmi_core::pointers`), every body runs inside `catch_unwind`.
//!
//! # Safety
//! Every function is `unsafe`: the importer must pass pointers that are NULL or valid for the
//! lengths it passes, as the FMI 3.0 standard requires, and an instance returned by one of
//! the `instantiate` functions of the same model type.

#![allow(clippy::missing_safety_doc, clippy::too_many_arguments)]
// The bindgen constants of the header keep their C names (`fmi3Status_fmi3OK`).
#![allow(non_upper_case_globals)]

use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

use fmi_core::index::describe;
use fmi_core::logging::Log;
use fmi_core::model_exchange::Names;
use fmi_core::pointers::{c_str, input, out_value, output};
use fmi_core::values::{self, any_value, not_supported};
use fmi_core::{CoSimModel, EventInfo, Failure, ModelExchange};
use model_description::fmi3::AccessType;
use model_description::fmi3::{event_indicator_index, TIME_VALUE_REFERENCE};

use crate::instance::{log_raw, run, Instance, Logger, StepReport, OK};
use crate::state_machine::{self, FnSpec, Interface, State};
use crate::sys::*;

/// Every variable of this FMU is a scalar: one value per value reference (FMI 3.0 §2.2.6.2,
/// `nValues` is the sum of the variables' sizes).
fn check_scalar(n_value_references: usize, n_values: usize) -> Result<(), Failure> {
    if n_values == n_value_references {
        Ok(())
    } else {
        Err(Failure::error(format!(
            "nValues = {n_values}, but nValueReferences = {n_value_references}: every variable \
             of this FMU is a scalar (one value per value reference)"
        )))
    }
}

// ----- inquiry ------------------------------------------------------------------------------

pub fn get_version() -> *const c_char {
    fmi3Version.as_ptr().cast()
}

// ----- creation, destruction, logging -------------------------------------------------------

/// What an `fmi3Instantiate*` checks before it creates an instance: name and token. `Err`
/// is the message to log.
unsafe fn check_instantiation<M: CoSimModel>(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
) -> Result<String, String> {
    let name = match unsafe { c_str(instance_name) } {
        None => return Err("argument instanceName is NULL".into()),
        Some(name) if name.trim().is_empty() => return Err("argument instanceName is empty".into()),
        Some(name) => name,
    };
    match unsafe { c_str(instantiation_token) } {
        None => Err("argument instantiationToken is NULL".into()),
        Some(token) if token != M::GUID => Err(format!(
            "instantiationToken = \"{token}\" does not match the token \"{}\" of {} (a \
             modelDescription.xml of another FMU or version?)",
            M::GUID,
            M::MODEL_IDENTIFIER
        )),
        Some(_) => Ok(name),
    }
}

/// Creates the instance, or logs why not and returns NULL. Nothing unwinds.
unsafe fn instantiate_as<M: CoSimModel>(
    function: &str,
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    logging_on: fmi3Boolean,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    interface: Option<Interface>,
    event_indicators: usize,
) -> fmi3Instance {
    let attempt = catch_unwind(AssertUnwindSafe(|| unsafe {
        let refuse = |message: String| {
            log_raw(
                environment,
                log_message,
                fmi3Status_fmi3Error,
                "logStatusError",
                &format!("{function}: {message}"),
            );
            ptr::null_mut()
        };
        let Some(interface) = interface else {
            return refuse(format!(
                "{} does not implement this interface type",
                M::MODEL_IDENTIFIER
            ));
        };
        if let Err(message) = check_instantiation::<M>(instance_name, instantiation_token) {
            return refuse(message);
        }
        let logger = Logger::new(environment, log_message, logging_on != 0);
        match catch_unwind(AssertUnwindSafe(|| {
            Box::new(Instance::<M>::new(logger, interface, event_indicators))
        })) {
            Ok(instance) => instance.into_raw(),
            Err(_) => {
                log_raw(
                    environment,
                    log_message,
                    fmi3Status_fmi3Fatal,
                    "logStatusFatal",
                    &format!("{function}: internal error (panic) while creating the model"),
                );
                ptr::null_mut()
            }
        }
    }));
    attempt.unwrap_or(ptr::null_mut())
}

// The two `fmi3InstantiateModelExchange` entries: refused by a Co-Simulation-only FMU (no
// interface), and of an FMU with both interface types; the value is (interface, number of
// event indicators).
fmi_core::entries_per_bound! {
    (
        instance_name: fmi3String,
        instantiation_token: fmi3String,
        _resource_path: fmi3String,
        _visible: fmi3Boolean,
        logging_on: fmi3Boolean,
        environment: fmi3InstanceEnvironment,
        log_message: fmi3LogMessageCallback,
    ) -> fmi3Instance;
    |(interface, indicators)| {
        let function = "fmi3InstantiateModelExchange";
        let (name, token) = (instance_name, instantiation_token);
        unsafe {
            instantiate_as::<M>(function, name, token, logging_on, environment, log_message,
                interface, indicators)
        }
    };
    instantiate_model_exchange<CoSimModel>: (None, 0);
    instantiate_model_exchange_me<ModelExchange>:
        (Some(Interface::ModelExchange), M::NUMBER_OF_EVENT_INDICATORS);
}

// The two `fmi3InstantiateCoSimulation` entries: Co-Simulation only (no event indicators)
// and with Model Exchange (the event indicators are Float64 variables of either instance);
// the value is the number of event indicators.
fmi_core::entries_per_bound! {
    (
        instance_name: fmi3String,
        instantiation_token: fmi3String,
        _resource_path: fmi3String,
        _visible: fmi3Boolean,
        logging_on: fmi3Boolean,
        event_mode_used: fmi3Boolean,
        early_return_allowed: fmi3Boolean,
        // This FMU never calls intermediateUpdate, so it needs no intermediate variables.
        _required_intermediate_variables: *const fmi3ValueReference,
        _n_required_intermediate_variables: usize,
        environment: fmi3InstanceEnvironment,
        log_message: fmi3LogMessageCallback,
        _intermediate_update: fmi3IntermediateUpdateCallback,
    ) -> fmi3Instance;
    |indicators| {
        let interface = Interface::CoSimulation {
            event_mode_used: event_mode_used != 0,
            early_return_allowed: early_return_allowed != 0,
        };
        unsafe {
            instantiate_as::<M>(
                "fmi3InstantiateCoSimulation",
                instance_name,
                instantiation_token,
                logging_on,
                environment,
                log_message,
                Some(interface),
                indicators,
            )
        }
    };
    instantiate_co_simulation<CoSimModel>: 0;
    instantiate_co_simulation_me<ModelExchange>: M::NUMBER_OF_EVENT_INDICATORS;
}

/// Scheduled Execution is not provided: NULL, with a message.
pub unsafe fn instantiate_scheduled_execution<M: CoSimModel>(
    _instance_name: fmi3String,
    _instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    _logging_on: fmi3Boolean,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _clock_update: fmi3ClockUpdateCallback,
    _lock_preemption: fmi3LockPreemptionCallback,
    _unlock_preemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    let _ = catch_unwind(|| {
        log_raw(
            environment,
            log_message,
            fmi3Status_fmi3Error,
            "logStatusError",
            &format!(
                "fmi3InstantiateScheduledExecution: {} does not provide Scheduled Execution \
                 (modelDescription.xml has no <ScheduledExecution> element); use Co-Simulation \
                 or Model Exchange",
                M::MODEL_IDENTIFIER
            ),
        )
    });
    ptr::null_mut()
}

pub unsafe fn free_instance<M: CoSimModel>(c: fmi3Instance) {
    let _ = catch_unwind(|| unsafe { Instance::<M>::free(c) });
}

// ----- initialization, termination, reset ---------------------------------------------------

/// The state after initialization: Co-Simulation with event mode and Model Exchange go to
/// EventMode (FMI 3.0 §3.2, §4.2), Co-Simulation without event mode to StepMode.
fn after_initialization(interface: Interface) -> State {
    if interface.event_mode_used() {
        State::EventMode
    } else {
        State::StepMode
    }
}

/// `fmi3ExitInitializationMode` of a Co-Simulation-only FMU.
pub unsafe fn exit_initialization_mode<M: CoSimModel>(c: fmi3Instance) -> fmi3Status {
    unsafe {
        run::<M>(c, &state_machine::EXIT_INITIALIZATION_MODE, |inst| {
            inst.model.exit_initialization().map_err(Failure::error)?;
            inst.log_initialization_message();
            inst.state = after_initialization(inst.interface);
            OK
        })
    }
}

/// `fmi3ExitInitializationMode` of an FMU with both interface types.
pub unsafe fn exit_initialization_mode_me<M: ModelExchange>(c: fmi3Instance) -> fmi3Status {
    unsafe {
        run::<M>(c, &state_machine::EXIT_INITIALIZATION_MODE, |inst| {
            inst.model.exit_initialization().map_err(Failure::error)?;
            inst.log_initialization_message();
            if inst.interface == Interface::ModelExchange {
                let t = inst.clock.time;
                inst.model.enter_model_exchange(t).map_err(Failure::error)?;
            }
            inst.state = after_initialization(inst.interface);
            OK
        })
    }
}

/// Co-Simulation: Event Mode only where the importer said it uses it.
fn check_event_mode_used(interface: Interface) -> Result<(), Failure> {
    if interface.event_mode_used() {
        Ok(())
    } else {
        Err(Failure::error(
            "illegal call sequence: the instance was instantiated with eventModeUsed = false, \
             so it has no Event Mode after initialization",
        ))
    }
}

pub unsafe fn enter_event_mode<M: CoSimModel>(c: fmi3Instance) -> fmi3Status {
    unsafe {
        run::<M>(c, &state_machine::ENTER_EVENT_MODE, |inst| {
            check_event_mode_used(inst.interface)?;
            inst.state = State::EventMode;
            OK
        })
    }
}

pub unsafe fn enter_event_mode_me<M: ModelExchange>(c: fmi3Instance) -> fmi3Status {
    unsafe {
        run::<M>(c, &state_machine::ENTER_EVENT_MODE, |inst| {
            check_event_mode_used(inst.interface)?;
            if inst.interface == Interface::ModelExchange {
                inst.model.enter_event_mode();
            }
            inst.state = State::EventMode;
            OK
        })
    }
}

// ----- getting and setting values -------------------------------------------------------------

/// The model's event indicators, for the Float64 variables that read them (`None` without
/// Model Exchange).
type Indicators<M> = Option<fn(&M, &mut [f64])>;

/// `fmi3GetFloat64`: the table's Real variables, `time`, and (with Model Exchange) the event
/// indicators. Every value reference is checked before any value is written.
unsafe fn get_float64_with<M: CoSimModel>(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    values: *mut fmi3Float64,
    n_values: usize,
    indicators: Indicators<M>,
) -> fmi3Status {
    unsafe {
        run::<M>(c, &state_machine::GET_FLOAT64, |inst| {
            check_scalar(n_vrs, n_values)?;
            let vrs = input(vrs, n_vrs, "valueReferences", "nValueReferences")?;
            let values = output(values, n_values, "values", "nValues")?;
            let count = inst.event_indicators as u32;
            let mut needs_indicators = false;
            for &vr in vrs {
                if vr == TIME_VALUE_REFERENCE {
                    continue;
                }
                if event_indicator_index(vr, count).is_some() {
                    needs_indicators = true;
                    continue;
                }
                inst.variable(AccessType::Float64, vr)?;
            }
            let mut z = vec![0.0; if needs_indicators { count as usize } else { 0 }];
            if let (true, Some(fill)) = (needs_indicators, indicators) {
                fill(&inst.model, &mut z);
            }
            for (slot, &vr) in values.iter_mut().zip(vrs) {
                *slot = if vr == TIME_VALUE_REFERENCE {
                    inst.current_time()
                } else if let Some(i) = event_indicator_index(vr, count) {
                    z[i as usize]
                } else {
                    inst.model.get_real(vr)
                };
            }
            OK
        })
    }
}

pub unsafe fn get_float64<M: CoSimModel>(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    unsafe { get_float64_with::<M>(c, vrs, n_vrs, values, n_values, None) }
}

pub unsafe fn get_float64_me<M: ModelExchange>(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        get_float64_with::<M>(
            c,
            vrs,
            n_vrs,
            values,
            n_values,
            Some(|m: &M, z: &mut [f64]| m.get_event_indicators(z)),
        )
    }
}

/// A typed getter of the table (Int32: Integer; Int64: Enumeration; Boolean).
unsafe fn get_table<M: CoSimModel, T>(
    c: fmi3Instance,
    spec: &FnSpec,
    access: AccessType,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    values: *mut T,
    n_values: usize,
    read: impl Fn(&M, u32) -> T,
) -> fmi3Status {
    unsafe {
        run::<M>(c, spec, |inst| {
            check_scalar(n_vrs, n_values)?;
            let vrs = input(vrs, n_vrs, "valueReferences", "nValueReferences")?;
            let values = output(values, n_values, "values", "nValues")?;
            let lookup = |vr| inst.variable(access, vr).map(|_| ());
            values::get_values(&inst.model, vrs, values, lookup, read)?;
            OK
        })
    }
}

/// A getter or setter of a type this FMU has no variables of: `fmi3OK` for no value
/// references, else an unknown value reference (naming the variable of another type that has
/// it, if one does).
unsafe fn no_variables<M: CoSimModel>(
    c: fmi3Instance,
    spec: &FnSpec,
    type_name: &str,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        run::<M>(c, spec, |inst| {
            check_scalar(n_vrs, n_values)?;
            let vrs = input(vrs, n_vrs, "valueReferences", "nValueReferences")?;
            match vrs.first() {
                None => OK,
                Some(&vr) => {
                    let mut message = format!(
                        "unknown value reference {vr}: this FMU has no {type_name} variables"
                    );
                    if let Some(name) = inst.fmi3_float64_name(vr) {
                        message += &format!(" ({name} is a Float64)");
                    } else if let Some(v) = M::variables().iter().find(|v| v.value_reference == vr)
                    {
                        message += &format!(" ({} is of another type)", describe(v));
                    }
                    Err(Failure::error(message))
                }
            }
        })
    }
}

/// The getters and setters of the types without variables, one row each: the function, its
/// state-machine entry, the type's name and the C value type.
macro_rules! typeless_access {
    ($($get:ident, $get_spec:ident, $set:ident, $set_spec:ident: $name:literal, $c_type:ty;)*) => {$(
        pub unsafe fn $get<M: CoSimModel>(
            c: fmi3Instance,
            vrs: *const fmi3ValueReference,
            n_vrs: usize,
            _values: *mut $c_type,
            n_values: usize,
        ) -> fmi3Status {
            unsafe { no_variables::<M>(c, &state_machine::$get_spec, $name, vrs, n_vrs, n_values) }
        }
        pub unsafe fn $set<M: CoSimModel>(
            c: fmi3Instance,
            vrs: *const fmi3ValueReference,
            n_vrs: usize,
            _values: *const $c_type,
            n_values: usize,
        ) -> fmi3Status {
            unsafe { no_variables::<M>(c, &state_machine::$set_spec, $name, vrs, n_vrs, n_values) }
        }
    )*};
}

typeless_access! {
    get_float32, GET_FLOAT32, set_float32, SET_FLOAT32: "Float32", fmi3Float32;
    get_int8, GET_INT8, set_int8, SET_INT8: "Int8", fmi3Int8;
    get_uint8, GET_UINT8, set_uint8, SET_UINT8: "UInt8", fmi3UInt8;
    get_int16, GET_INT16, set_int16, SET_INT16: "Int16", fmi3Int16;
    get_uint16, GET_UINT16, set_uint16, SET_UINT16: "UInt16", fmi3UInt16;
    get_uint32, GET_UINT32, set_uint32, SET_UINT32: "UInt32", fmi3UInt32;
    get_uint64, GET_UINT64, set_uint64, SET_UINT64: "UInt64", fmi3UInt64;
    get_string, GET_STRING, set_string, SET_STRING: "String", fmi3String;
}

pub unsafe fn get_binary<M: CoSimModel>(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    _value_sizes: *mut usize,
    _values: *mut fmi3Binary,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        no_variables::<M>(
            c,
            &state_machine::GET_BINARY,
            "Binary",
            vrs,
            n_vrs,
            n_values,
        )
    }
}

pub unsafe fn set_binary<M: CoSimModel>(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    _value_sizes: *const usize,
    _values: *const fmi3Binary,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        no_variables::<M>(
            c,
            &state_machine::SET_BINARY,
            "Binary",
            vrs,
            n_vrs,
            n_values,
        )
    }
}

/// A Float64 value must be finite (docs/fmi-conformance.md: NaN and infinite inputs are
/// refused).
fn finite_real(v: f64) -> Result<(), String> {
    if v.is_finite() {
        Ok(())
    } else {
        Err("a Float64 value must be finite".into())
    }
}

unsafe fn set_table<M: CoSimModel, T: Copy + std::fmt::Debug>(
    c: fmi3Instance,
    spec: &FnSpec,
    access: AccessType,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    values: *const T,
    n_values: usize,
    check: impl Fn(T) -> Result<(), String>,
    write: impl FnMut(&mut M, u32, T) -> Result<(), String>,
) -> fmi3Status {
    unsafe {
        run::<M>(c, spec, |inst| {
            check_scalar(n_vrs, n_values)?;
            let vrs = input(vrs, n_vrs, "valueReferences", "nValueReferences")?;
            let values = input(values, n_values, "values", "nValues")?;
            inst.set_values(access, vrs, values, check, write)
        })
    }
}

pub unsafe fn set_float64<M: CoSimModel>(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    values: *const fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        set_table::<M, _>(
            c,
            &state_machine::SET_FLOAT64,
            AccessType::Float64,
            vrs,
            n_vrs,
            values,
            n_values,
            finite_real,
            M::set_real,
        )
    }
}

/// The typed getters and setters of the table besides Float64, one row each: the two
/// functions and their state-machine entries, the C value type, the access type, the
/// model's reader, the value check and the model's writer. `fmi3GetInt64`/`fmi3SetInt64`
/// serve the Enumerations (FMI 3.0 §2.2.6.2), which the table holds as i32: a value outside
/// that range is refused (no item of any enumeration has one).
macro_rules! typed_access {
    ($($get:ident, $get_spec:ident, $set:ident, $set_spec:ident: $c_type:ty, $access:ident,
        $read:expr, $check:expr, $write:expr;)*) => {$(
        pub unsafe fn $get<M: CoSimModel>(
            c: fmi3Instance,
            vrs: *const fmi3ValueReference,
            n_vrs: usize,
            values: *mut $c_type,
            n_values: usize,
        ) -> fmi3Status {
            let spec = &state_machine::$get_spec;
            let access = AccessType::$access;
            unsafe { get_table::<M, _>(c, spec, access, vrs, n_vrs, values, n_values, $read) }
        }

        pub unsafe fn $set<M: CoSimModel>(
            c: fmi3Instance,
            vrs: *const fmi3ValueReference,
            n_vrs: usize,
            values: *const $c_type,
            n_values: usize,
        ) -> fmi3Status {
            let spec = &state_machine::$set_spec;
            let access = AccessType::$access;
            unsafe {
                set_table::<M, _>(c, spec, access, vrs, n_vrs, values, n_values, $check, $write)
            }
        }
    )*};
}

typed_access! {
    get_int32, GET_INT32, set_int32, SET_INT32: fmi3Int32, Int32,
        M::get_integer, any_value, M::set_integer;
    get_int64, GET_INT64, set_int64, SET_INT64: fmi3Int64, Enumeration,
        |m: &M, vr| fmi3Int64::from(m.get_integer(vr)),
        |v: fmi3Int64| {
            i32::try_from(v)
                .map(|_| ())
                .map_err(|_| "no enumeration item has this value".to_string())
        },
        |m: &mut M, vr, v: fmi3Int64| m.set_integer(vr, v as i32);
    get_boolean, GET_BOOLEAN, set_boolean, SET_BOOLEAN: fmi3Boolean, Boolean,
        |m: &M, vr| fmi3Boolean::from(m.get_boolean(vr)), any_value,
        |m: &mut M, vr, v: fmi3Boolean| m.set_boolean(vr, v != 0);
}

// ----- variable dependencies, derivatives, clocks, configuration: not provided ---------------

/// "providesPerElementDependencies" is false: why the dependency functions refuse.
const DEPENDENCIES: &str = "providesPerElementDependencies=\"false\"; the dependencies are \
                            those of <ModelStructure> in modelDescription.xml";
const NO_CLOCKS: &str = "it has no Clock variables";
const NO_CONFIGURATION: &str = "it has no structural parameters, so no Configuration Mode";

/// The functions this FMU does not provide, one row each: the function, its state-machine
/// entry, its arguments and why not.
macro_rules! not_provided {
    ($($name:ident, $spec:ident: ($($arg:ident: $ty:ty),*) => $why:expr;)*) => {$(
        pub unsafe fn $name<M: CoSimModel>(c: fmi3Instance, $($arg: $ty),*) -> fmi3Status {
            let _ = ($($arg),*);
            unsafe { run::<M>(c, &state_machine::$spec, |_| not_supported($why)) }
        }
    )*};
}

not_provided! {
    get_clock, GET_CLOCK: (vrs: *const fmi3ValueReference, n: usize, values: *mut fmi3Clock)
        => NO_CLOCKS;
    set_clock, SET_CLOCK: (vrs: *const fmi3ValueReference, n: usize, values: *const fmi3Clock)
        => NO_CLOCKS;
    get_number_of_variable_dependencies, GET_NUMBER_OF_VARIABLE_DEPENDENCIES:
        (vr: fmi3ValueReference, n_dependencies: *mut usize) => DEPENDENCIES;
    get_variable_dependencies, GET_VARIABLE_DEPENDENCIES: (dependent: fmi3ValueReference,
        element_indices_of_dependent: *mut usize, independents: *mut fmi3ValueReference,
        element_indices_of_independents: *mut usize, dependency_kinds: *mut fmi3DependencyKind,
        n_dependencies: usize) => DEPENDENCIES;
    get_directional_derivative, GET_DIRECTIONAL_DERIVATIVE: (unknowns: *const fmi3ValueReference,
        n_unknowns: usize, knowns: *const fmi3ValueReference, n_knowns: usize,
        seed: *const fmi3Float64, n_seed: usize, sensitivity: *mut fmi3Float64,
        n_sensitivity: usize) => "providesDirectionalDerivatives=\"false\"";
    get_adjoint_derivative, GET_ADJOINT_DERIVATIVE: (unknowns: *const fmi3ValueReference,
        n_unknowns: usize, knowns: *const fmi3ValueReference, n_knowns: usize,
        seed: *const fmi3Float64, n_seed: usize, sensitivity: *mut fmi3Float64,
        n_sensitivity: usize) => "providesAdjointDerivatives=\"false\"";
    enter_configuration_mode, ENTER_CONFIGURATION_MODE: () => NO_CONFIGURATION;
    exit_configuration_mode, EXIT_CONFIGURATION_MODE: () => NO_CONFIGURATION;
    get_interval_decimal, GET_INTERVAL_DECIMAL: (vrs: *const fmi3ValueReference, n: usize,
        intervals: *mut fmi3Float64, qualifiers: *mut fmi3IntervalQualifier) => NO_CLOCKS;
    get_interval_fraction, GET_INTERVAL_FRACTION: (vrs: *const fmi3ValueReference, n: usize,
        counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64,
        qualifiers: *mut fmi3IntervalQualifier) => NO_CLOCKS;
    get_shift_decimal, GET_SHIFT_DECIMAL: (vrs: *const fmi3ValueReference, n: usize,
        shifts: *mut fmi3Float64) => NO_CLOCKS;
    get_shift_fraction, GET_SHIFT_FRACTION: (vrs: *const fmi3ValueReference, n: usize,
        counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64) => NO_CLOCKS;
    set_interval_decimal, SET_INTERVAL_DECIMAL: (vrs: *const fmi3ValueReference, n: usize,
        intervals: *const fmi3Float64) => NO_CLOCKS;
    set_interval_fraction, SET_INTERVAL_FRACTION: (vrs: *const fmi3ValueReference, n: usize,
        counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) => NO_CLOCKS;
    set_shift_decimal, SET_SHIFT_DECIMAL: (vrs: *const fmi3ValueReference, n: usize,
        shifts: *const fmi3Float64) => NO_CLOCKS;
    set_shift_fraction, SET_SHIFT_FRACTION: (vrs: *const fmi3ValueReference, n: usize,
        counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) => NO_CLOCKS;
    evaluate_discrete_states, EVALUATE_DISCRETE_STATES: () =>
        "providesEvaluateDiscreteStates=\"false\": the discrete states change only in Event \
         Mode (fmi3UpdateDiscreteStates)";
    activate_model_partition, ACTIVATE_MODEL_PARTITION:
        (clock_reference: fmi3ValueReference, activation_time: fmi3Float64)
        => "no Scheduled Execution, so no model partitions";
}

// ----- SetDebugLogging, Terminate, Reset and the FMU state: the core's bodies (fmi_core::glue)

fmi_core::common_calls!(
    fmi3Instance,
    fmi3Status,
    fmi3FMUState,
    fmi3Boolean,
    fmi3String,
    fmi3Byte,
    fmi3Float64;
    experiment: enter_initialization_mode ENTER_INITIALIZATION_MODE
);

// ----- Event Mode -----------------------------------------------------------------------------

/// The six outputs of `fmi3UpdateDiscreteStates`, all checked non-NULL first.
struct DiscreteOutputs<'a> {
    need_update: &'a mut fmi3Boolean,
    terminate: &'a mut fmi3Boolean,
    nominals_changed: &'a mut fmi3Boolean,
    values_changed: &'a mut fmi3Boolean,
    next_defined: &'a mut fmi3Boolean,
    next_time: &'a mut fmi3Float64,
}

impl<'a> DiscreteOutputs<'a> {
    unsafe fn new(
        need_update: *mut fmi3Boolean,
        terminate: *mut fmi3Boolean,
        nominals_changed: *mut fmi3Boolean,
        values_changed: *mut fmi3Boolean,
        next_defined: *mut fmi3Boolean,
        next_time: *mut fmi3Float64,
    ) -> Result<Self, Failure> {
        unsafe {
            Ok(DiscreteOutputs {
                need_update: out_value(need_update, "discreteStatesNeedUpdate")?,
                terminate: out_value(terminate, "terminateSimulation")?,
                nominals_changed: out_value(nominals_changed, "nominalsOfContinuousStatesChanged")?,
                values_changed: out_value(values_changed, "valuesOfContinuousStatesChanged")?,
                next_defined: out_value(next_defined, "nextEventTimeDefined")?,
                next_time: out_value(next_time, "nextEventTime")?,
            })
        }
    }

    fn write(self, info: &EventInfo) {
        *self.need_update = info.new_discrete_states_needed.into();
        *self.terminate = info.terminate_simulation.into();
        *self.nominals_changed = info.nominals_of_continuous_states_changed.into();
        *self.values_changed = info.values_of_continuous_states_changed.into();
        *self.next_defined = info.next_event_time.is_some().into();
        *self.next_time = info.next_event_time.unwrap_or(0.0);
    }
}

/// Co-Simulation Event Mode: the discrete states are already up to date (the integrator
/// switched the contact mode where it located the event, and the controller's power loss
/// happened at its time), so nothing needs another update; the model's next time event
/// after the current time, if any, is `nextEventTime`.
fn co_simulation_event_info<M: CoSimModel>(inst: &Instance<M>) -> EventInfo {
    let now = inst.clock.time;
    EventInfo {
        next_event_time: inst.model.next_event_time().filter(|&t| t > now),
        ..EventInfo::default()
    }
}

/// The two `fmi3UpdateDiscreteStates` entries, one row each: the model bound and how the
/// event information is found (Co-Simulation: the model's next time event; Model Exchange:
/// the model's `new_discrete_states`).
macro_rules! update_discrete_states_entries {
    ($($name:ident<$bound:ident>: $info:expr;)*) => {$(
        pub unsafe fn $name<M: $bound>(
            c: fmi3Instance,
            need_update: *mut fmi3Boolean,
            terminate: *mut fmi3Boolean,
            nominals_changed: *mut fmi3Boolean,
            values_changed: *mut fmi3Boolean,
            next_defined: *mut fmi3Boolean,
            next_time: *mut fmi3Float64,
        ) -> fmi3Status {
            unsafe {
                run::<M>(c, &state_machine::UPDATE_DISCRETE_STATES, |inst| {
                    let out = DiscreteOutputs::new(
                        need_update,
                        terminate,
                        nominals_changed,
                        values_changed,
                        next_defined,
                        next_time,
                    )?;
                    let info: fn(&mut Instance<M>) -> Result<EventInfo, Failure> = $info;
                    out.write(&info(inst)?);
                    OK
                })
            }
        }
    )*};
}

update_discrete_states_entries! {
    update_discrete_states<CoSimModel>: |inst| Ok(co_simulation_event_info(inst));
    update_discrete_states_me<ModelExchange>: |inst| {
        Ok(match inst.interface {
                Interface::CoSimulation { .. } => co_simulation_event_info(inst),
                Interface::ModelExchange => {
                    let Instance { model, logger, .. } = inst;
                    let info = logger
                        .with_model_log("fmi3UpdateDiscreteStates", |log| {
                            model.new_discrete_states(log)
                        })
                        .map_err(Failure::error)?;
                    inst.clock.terminated = info.terminate_simulation;
                    info
                }
            })
    };
}

// ----- Co-Simulation --------------------------------------------------------------------------

pub unsafe fn enter_step_mode<M: CoSimModel>(c: fmi3Instance) -> fmi3Status {
    unsafe {
        run::<M>(c, &state_machine::ENTER_STEP_MODE, |inst| {
            inst.state = State::StepMode;
            OK
        })
    }
}

/// `fmi3GetOutputDerivatives`: Float64 outputs, `1 <= order <= maxOutputDerivativeOrder`,
/// the model's `get_real_output_derivative` (as `fmi2GetRealOutputDerivatives`).
pub unsafe fn get_output_derivatives<M: CoSimModel>(
    c: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    orders: *const fmi3Int32,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        run::<M>(c, &state_machine::GET_OUTPUT_DERIVATIVES, |inst| {
            check_scalar(n_vrs, n_values)?;
            let vrs = input(vrs, n_vrs, "valueReferences", "nValueReferences")?;
            let orders = input(orders, n_vrs, "orders", "nValueReferences")?;
            let values = output(values, n_values, "values", "nValues")?;
            let lookup = |vr| inst.variable(AccessType::Float64, vr);
            values::get_output_derivatives(&inst.model, vrs, orders, values, lookup)?;
            OK
        })
    }
}

pub unsafe fn do_step<M: CoSimModel>(
    c: fmi3Instance,
    current_communication_point: fmi3Float64,
    communication_step_size: fmi3Float64,
    _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    unsafe {
        run::<M>(c, &state_machine::DO_STEP, |inst| {
            let event_handling_needed = out_value(event_handling_needed, "eventHandlingNeeded")?;
            let terminate_simulation = out_value(terminate_simulation, "terminateSimulation")?;
            let early_return = out_value(early_return, "earlyReturn")?;
            let last_successful_time = out_value(last_successful_time, "lastSuccessfulTime")?;
            let mut report = StepReport::default();
            let outcome = inst.do_step(
                current_communication_point,
                communication_step_size,
                &mut report,
            );
            *event_handling_needed = report.event_handling_needed.into();
            *terminate_simulation = report.terminate_simulation.into();
            *early_return = report.early_return.into();
            *last_successful_time = report.last_successful_time;
            outcome
        })
    }
}

// ----- Model Exchange -------------------------------------------------------------------------

/// A Model Exchange function of an FMU exported without Model Exchange: the state machine
/// refuses it (no instance of this FMU is a Model Exchange one).
pub unsafe fn not_model_exchange<M: CoSimModel>(c: fmi3Instance, spec: &FnSpec) -> fmi3Status {
    unsafe {
        run::<M>(c, spec, |_| {
            Err(Failure::error(format!(
                "{} implements Co-Simulation only",
                M::MODEL_IDENTIFIER
            )))
        })
    }
}

// The FMI 3.0 names of the Model Exchange arguments, and its name of the derivatives' call.
fmi_core::model_exchange_vector_calls! {
    fmi3Instance, fmi3Status, fmi3Boolean, fmi3Float64;
    Names {
        n_states: "nContinuousStates",
        states: "continuousStates",
        nominals: "nominals",
        n_indicators: "nEventIndicators",
    };
    get_continuous_state_derivatives = state_machine::GET_CONTINUOUS_STATE_DERIVATIVES;
}

/// `fmi3GetNumberOfEventIndicators` and `fmi3GetNumberOfContinuousStates`: a fixed length of
/// the model, written to `n` (the argument's name in messages).
macro_rules! number_getters {
    ($($name:ident: $spec:ident, $arg:literal = $value:ident;)*) => {$(
        pub unsafe fn $name<M: ModelExchange>(c: fmi3Instance, n: *mut usize) -> fmi3Status {
            unsafe {
                run::<M>(c, &state_machine::$spec, |_| {
                    *out_value(n, $arg)? = M::$value;
                    OK
                })
            }
        }
    )*};
}

number_getters! {
    get_number_of_event_indicators: GET_NUMBER_OF_EVENT_INDICATORS,
        "nEventIndicators" = NUMBER_OF_EVENT_INDICATORS;
    get_number_of_continuous_states: GET_NUMBER_OF_CONTINUOUS_STATES,
        "nContinuousStates" = NUMBER_OF_CONTINUOUS_STATES;
}
