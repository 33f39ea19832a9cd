//! The FMI 2.0 part: [`Api`] (every `fmi2*` function of a loaded library by its C name), the
//! recording logger of `fmi2::test_support`, [`Fmu`] (one instance with Rust arguments) and
//! the library's loading and instantiation ([`FmuLibrary::api`], [`FmuLibrary::instantiate`]).

mod api;
mod fmu;

use std::sync::Mutex;

use crate::Loaded;

pub use ::fmi2::sys::*;
pub use ::fmi2::test_support::{Record, Recorder, NON_FINITE};
pub use api::{symbols, Api, Group, FUNCTIONS};
pub use fmu::Fmu;

pub use crate::FmuLibrary;

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;
pub const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

/// The standard's log-category names.
/// The Co-Simulation functions an instance in the Terminated or the Error state must refuse
/// with fmi2Error (FMI 2.0 section 4.2.4's state table: after fmi2Terminate, and in Error,
/// only the getters, fmi2Reset, fmi2FreeInstance and the FMU-state functions remain).
pub const REFUSED_WHEN_TERMINATED_OR_IN_ERROR: &[&str] = &[
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2SetRealInputDerivatives",
];

pub const LOG_CATEGORIES: &[&str] = &[
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logAll",
];

impl FmuLibrary {
    /// The library, loaded once per process (it stays loaded: instances may outlive any
    /// scope); panics if it is missing or lacks a common or Co-Simulation function.
    pub fn api(&self) -> &'static Api {
        static LOADED: Loaded<Api> = Mutex::new(Vec::new());
        self.load_once(&LOADED, Api::load)
    }

    /// Asserts what a Co-Simulation-only FMU's FMI 2.0 library exports: `fmi2DoStep` and the
    /// status getters but no Model Exchange function, and `fmi2GetVersion` is "2.0".
    pub fn assert_co_simulation_only(&self) {
        let api = self.api();
        assert!(api.do_step.is_some() && api.get_string_status.is_some());
        assert!(api.set_time.is_none() && api.get_derivatives.is_none());
        let version = unsafe { std::ffi::CStr::from_ptr((api.get_version.unwrap())()) };
        assert_eq!(version.to_str(), Ok("2.0"));
    }

    /// A Co-Simulation instance with the right GUID, no resources and `loggingOn` as given.
    pub fn instantiate(&self, name: &str, logging_on: bool) -> Fmu {
        Fmu::instantiate(
            self.api(),
            &self.guid(),
            name,
            fmi2Type_fmi2CoSimulation,
            logging_on,
        )
    }
}

/// Value references of every Real, Integer (incl. enumerations) and Boolean variable of
/// `variables` with causality output, in table order.
pub fn output_vrs(variables: &[model_description::Variable]) -> (Vec<u32>, Vec<u32>, Vec<u32>) {
    use model_description::{BaseType, Causality};
    let mut out = (Vec::new(), Vec::new(), Vec::new());
    for v in variables {
        if v.causality != Causality::Output {
            continue;
        }
        match v.base_type {
            BaseType::Real => out.0.push(v.value_reference),
            BaseType::Integer | BaseType::Enumeration(_) => out.1.push(v.value_reference),
            BaseType::Boolean => out.2.push(v.value_reference),
        }
    }
    out
}

/// Every output of `f` (as [`output_vrs`] of `variables` lists them), bit for bit (Reals as
/// `to_bits`), in one vector; panics unless all three getters return OK.
pub fn output_bits(f: &Fmu, variables: &[model_description::Variable]) -> Vec<u64> {
    let (reals, ints, bools) = output_vrs(variables);
    let (s, r) = f.get_real(&reals);
    assert_eq!(s, OK, "{}: fmi2GetReal: {:#?}", f.name, f.log.take());
    let (s, i) = f.get_integer(&ints);
    assert_eq!(s, OK, "{}: fmi2GetInteger: {:#?}", f.name, f.log.take());
    let (s, b) = f.get_boolean(&bools);
    assert_eq!(s, OK, "{}: fmi2GetBoolean: {:#?}", f.name, f.log.take());
    r.iter()
        .map(|x| x.to_bits())
        .chain(i.iter().map(|&x| x as u32 as u64))
        .chain(b.iter().map(|&x| x as u32 as u64))
        .collect()
}

/// Asserts that each non-finite value ([`NON_FINITE`]) set on the Real `vr` of a new instance
/// from `make` is refused with fmi2Error and one message naming fmi2SetReal, the variable
/// (`name`, e.g. "'amb.Fx' (vr 1)") and the value, and that `vr` then still reads `keeps`
/// (docs/fmi-conformance.md, "State machine": non-finite Reals are errors naming the variable
/// and value; a refused set changes nothing).
pub fn assert_non_finite_refused(make: impl Fn() -> Fmu, vr: u32, name: &str, keeps: f64) {
    for (value, text) in NON_FINITE {
        let f = make();
        assert_eq!(f.set_real(&[vr], &[value]), ERROR, "{name} = {text}");
        let r = f.expect_one(ERROR, &["fmi2SetReal", name, text, "finite"]);
        assert!(r.message.contains(&format!("= {text}")), "{r:?}");
        assert_eq!(f.real(vr).to_bits(), keeps.to_bits(), "{name} unchanged");
    }
}
