//! The core on its own, with the toy oscillator and no FMI version's C types: the
//! slice-level bodies of the getters and setters, the Model Exchange calls, the step checks,
//! the pointer checks, the FMU-state registry and the category filter. (The frame's rules are
//! tested in `frame/tests.rs`; each glue tests its C functions on the same toy.)

use std::cell::RefCell;
use std::ptr;

use crate::index::{ValueType, VariableIndex};
use crate::logging::{CategoryFilter, Log};
use crate::model_exchange::{self as me, Names};
use crate::registry::{Registry, Tagged};
use crate::setting::{settable, SettingPhase};
use crate::toy::*;
use crate::{step, values, CoSimModel, Failure, LogCategory, Severity};

const NAMES: Names = Names {
    n_states: "nStates",
    states: "states",
    nominals: "nominals",
    n_indicators: "nIndicators",
};

fn index() -> VariableIndex {
    VariableIndex::new(Oscillator::variables())
}

#[test]
fn a_getter_checks_every_value_reference_before_it_writes_any_value() {
    let model = Oscillator::new();
    let index = index();
    let lookup = |vr| {
        index
            .lookup(ValueType::Real, vr)
            .map(|_| ())
            .map_err(Failure::error)
    };
    let mut out = [f64::NAN; 2];
    values::get_values(
        &model,
        &[MASS, DAMPING],
        &mut out,
        lookup,
        Oscillator::get_real,
    )
    .unwrap();
    assert_eq!(out, [1.0, 0.5]);

    let mut out = [-1.0; 2];
    let failure = values::get_values(&model, &[MASS, 99], &mut out, lookup, Oscillator::get_real)
        .unwrap_err();
    assert_eq!(failure.severity, Severity::Error);
    assert_eq!(
        failure.message,
        "unknown value reference 99: no Real variable has it"
    );
    assert_eq!(out, [-1.0; 2], "nothing written");
}

#[test]
fn a_setter_checks_every_element_before_the_model_sees_any() {
    let mut model = Oscillator::new();
    let index = index();
    let settable_now = |vr| {
        let variable = index.lookup(ValueType::Real, vr).map_err(Failure::error)?;
        settable(variable, SettingPhase::Running, "StepComplete", "fmiX")
            .map_err(Failure::error)?;
        Ok(variable)
    };
    let finite = |v: f64| {
        if v.is_finite() {
            Ok(())
        } else {
            Err("must be finite".to_owned())
        }
    };
    let refused = |model: &mut Oscillator, vrs: &[u32], values: &[f64]| {
        let set = Oscillator::set_real;
        values::set_values(model, vrs, values, settable_now, finite, set)
            .unwrap_err()
            .message
    };
    // The second element is refused, so the first is not written either.
    assert_eq!(
        refused(&mut model, &[FORCE, DAMPING], &[2.0, f64::NAN]),
        "variable 'd' (vr 2) = NaN: must be finite"
    );
    assert_eq!(model.get_real(FORCE), 0.0);
    // A value the model refuses is named with the variable.
    assert_eq!(
        refused(&mut model, &[DAMPING], &[-1.0]),
        "variable 'd' (vr 2) = -1.0: a damping coefficient must be >= 0"
    );
    // A fixed parameter after initialization: the setting rules' message.
    assert_eq!(
        refused(&mut model, &[MASS], &[2.0]),
        "variable 'm' (vr 1) is a fixed parameter and can only be set before \
         fmiXExitInitializationMode"
    );
}

#[test]
fn output_derivatives_are_for_outputs_of_a_supported_order() {
    let model = Oscillator::new();
    let index = index();
    let lookup = |vr| index.lookup(ValueType::Real, vr).map_err(Failure::error);
    let mut out = [0.0];
    let failure =
        values::get_output_derivatives(&model, &[MASS], &[1], &mut out, lookup).unwrap_err();
    assert_eq!(
        failure.message,
        "variable 'm' (vr 1) has causality Parameter: only outputs have output derivatives"
    );
    let failure = values::get_output_derivatives(&model, &[X], &[2], &mut out, lookup).unwrap_err();
    assert_eq!(
        failure.message,
        "derivative of order 2 of variable 'x' (vr 3): the order must lie in 1..=1 \
         (maxOutputDerivativeOrder=\"1\")"
    );
    values::get_output_derivatives(&model, &[X], &[1], &mut out, lookup).unwrap();
    assert_eq!(out, [model.get_real(V)]);
}

#[test]
fn a_step_is_checked_against_the_time_and_the_stop_time() {
    assert_eq!(step::step_end(0.0, 0.0, 0.5, None, "setup"), Ok(0.5));
    // Within the tolerance of the stop time: clipped to it.
    assert_eq!(
        step::step_end(0.0, 0.0, 1.0 + 1e-12, Some(1.0), "setup"),
        Ok(1.0)
    );
    let message = |r: Result<f64, Failure>| r.unwrap_err().message;
    assert_eq!(
        message(step::step_end(0.0, 0.0, 0.0, None, "setup")),
        "communicationStepSize = 0.0: must be finite and > 0"
    );
    assert_eq!(
        message(step::step_end(1.0, 0.5, 0.1, None, "setup")),
        "currentCommunicationPoint = 0.5 is not the end of the previous step, t = 1.0: this \
         FMU can only continue from there"
    );
    assert_eq!(
        message(step::step_end(0.0, 0.0, 2.0, Some(1.0), "setup")),
        "step from 0.0 by communicationStepSize = 2.0 ends at 2.0, after stopTime = 1.0 of setup"
    );
    let stopped = step::stopped(0.0, 1.0, 0.25, true, "why");
    assert_eq!(stopped.severity, Severity::Discard);
    assert_eq!(
        stopped.message,
        "step from t = 0.0 to 1.0 stopped at last successful time 0.25: the model requested \
         termination: why"
    );
}

#[test]
fn model_exchange_vectors_check_lengths_pointers_and_finiteness() {
    let mut model = Oscillator::new();
    let mut x = [0.0; 2];
    unsafe {
        me::get_continuous_states(&model, x.as_mut_ptr(), 2, &NAMES).unwrap();
        assert_eq!(x, [1.0, 0.0]);
        let failure = me::get_continuous_states(&model, x.as_mut_ptr(), 3, &NAMES).unwrap_err();
        assert_eq!(
            failure.message,
            "nStates = 3, but the FMU has 2 continuous states"
        );
        let failure = me::get_derivatives(&model, ptr::null_mut(), 2, &NAMES).unwrap_err();
        assert_eq!(
            failure.message,
            "argument derivatives is NULL but nStates = 2"
        );

        // A non-finite state is a Discard and changes nothing.
        let bad = [0.5, f64::INFINITY];
        let failure = me::set_continuous_states(&mut model, bad.as_ptr(), 2, &NAMES).unwrap_err();
        assert_eq!(
            failure,
            Failure::discard("states[1] = inf is not finite; the continuous states are unchanged")
        );
        me::get_continuous_states(&model, x.as_mut_ptr(), 2, &NAMES).unwrap();
        assert_eq!(x, [1.0, 0.0]);

        let good = [0.5, 2.0];
        me::set_continuous_states(&mut model, good.as_ptr(), 2, &NAMES).unwrap();
        let mut z = [0.0];
        me::get_event_indicators(&model, z.as_mut_ptr(), 1, &NAMES).unwrap();
        assert_eq!(z, [0.5]);
    }
    assert_eq!(
        me::check_finite(&[1.0, f64::NAN], "derivatives"),
        Err(Failure::discard(
            "derivatives[1] = NaN is not finite at the current time and states"
        ))
    );
    let mut time = 0.0;
    assert!(me::set_time(&mut model, &mut time, f64::NAN).is_err());
    me::set_time(&mut model, &mut time, 0.25).unwrap();
    assert_eq!(time, 0.25);
}

struct Recording {
    filter: CategoryFilter,
    delivered: RefCell<Vec<(LogCategory, String)>>,
}

impl Log for Recording {
    fn filter(&self) -> &CategoryFilter {
        &self.filter
    }
    fn deliver(&self, category: LogCategory, message: &str) {
        self.delivered
            .borrow_mut()
            .push((category, message.to_owned()));
    }
}

#[test]
fn the_model_log_is_prefixed_filtered_and_errors_always_pass() {
    let mut filter = CategoryFilter::new(false);
    filter.set_debug_logging(true, &["logEvents"]).unwrap();
    let logger = Recording {
        filter,
        delivered: RefCell::new(Vec::new()),
    };
    logger.with_model_log("fmiXDoStep", |log| {
        assert!(crate::log_enabled(LogCategory::Events));
        assert!(!crate::log_enabled(LogCategory::StatusWarning));
        log(LogCategory::Events, "an event");
        log(LogCategory::StatusWarning, "not delivered");
        log(LogCategory::StatusError, "always");
    });
    // Outside a model call, log_enabled answers true.
    assert!(crate::log_enabled(LogCategory::StatusWarning));
    assert_eq!(
        *logger.delivered.borrow(),
        [
            (LogCategory::Events, "fmiXDoStep: an event".to_owned()),
            (LogCategory::StatusError, "fmiXDoStep: always".to_owned()),
        ]
    );
    let mut filter = CategoryFilter::new(true);
    assert_eq!(
        filter.set_debug_logging(true, &["logNothing"]),
        Err(
            "unknown log category \"logNothing\" (known: logEvents, logStatusWarning, \
             logStatusDiscard, logStatusError, logStatusFatal, logAll)"
                .to_owned()
        )
    );
}

#[derive(Debug)]
struct Snap {
    tag: u64,
    value: u32,
}

impl Tagged for Snap {
    const TAG: u64 = 0x5eed;
    fn tag(&self) -> u64 {
        self.tag
    }
    fn clear_tag(&mut self) {
        self.tag = 0;
    }
}

#[test]
fn the_registry_refuses_pointers_it_did_not_hand_out() {
    let mut registry = Registry::new("fmiXGetFMUState");
    let mut slot: *mut std::ffi::c_void = ptr::null_mut();
    registry
        .store(
            &mut slot,
            Snap {
                tag: Snap::TAG,
                value: 1,
            },
        )
        .unwrap();
    assert_eq!(registry.len(), 1);
    // Storing into a slot that holds one of ours reuses it.
    let first = slot;
    registry
        .store(
            &mut slot,
            Snap {
                tag: Snap::TAG,
                value: 2,
            },
        )
        .unwrap();
    assert_eq!(slot, first);
    assert_eq!(registry.get::<Snap>(slot).unwrap().value, 2);
    let mut foreign = 0u64;
    let foreign = (&mut foreign as *mut u64).cast();
    assert_eq!(
        registry.get::<Snap>(foreign).unwrap_err(),
        format!(
            "= {foreign:p} is not an FMU state of this instance (one returned by its \
             fmiXGetFMUState and not yet freed)"
        )
    );
    registry.free::<Snap>(slot).unwrap();
    assert!(registry.is_empty());
    assert!(registry.get::<Snap>(ptr::null_mut()).is_err());
}

#[test]
fn pointers_are_checked_before_they_are_read() {
    unsafe {
        let empty: &[f64] = crate::pointers::input(ptr::null(), 0, "x", "n").unwrap();
        assert!(empty.is_empty());
        assert_eq!(
            crate::pointers::input::<f64>(ptr::null(), 2, "x", "n").unwrap_err(),
            Failure::error("argument x is NULL but n = 2")
        );
        assert_eq!(
            crate::pointers::out_value::<f64>(ptr::null_mut(), "value").unwrap_err(),
            Failure::error("argument value is NULL")
        );
        let names = [c"a".as_ptr(), ptr::null()];
        assert_eq!(
            crate::pointers::c_strings(names.as_ptr(), 2, "categories", "n").unwrap_err(),
            Failure::error("categories[1] is NULL")
        );
    }
}
