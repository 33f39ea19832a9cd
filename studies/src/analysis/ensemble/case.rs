//! One case of an ensemble (docs/ensembles.md, "One case"), on the FMU's model in-process:
//! the same calls, in the same order and with the same times, as an importer makes on the
//! packaged FMU (fmi2SetupExperiment, the setters, fmi2ExitInitializationMode, fmi2DoStep
//! from t by h, t = t + h), so the rows equal those of the Python engine bit for bit. One
//! procedure for every model of [`super::MODELS`], through its [`CoSimModel`].

use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};

use fmi_core::{panic_message, CoSimModel, StepResult};
use model_description::BaseType;

use super::{Ensemble, Value, Var};

/// A case's outcome: the values of the ensemble's outputs at the end, or why it failed.
pub type Outcome = Result<Vec<Value>, String>;

/// What a sampled case sees at t = 0 (after initialization) and after every step: the time
/// and a reader of any variable of the model.
pub type Observer<'a> = &'a mut dyn FnMut(f64, &dyn Fn(Var) -> Value);

/// Runs case `i` of `ensemble` on its model; a panic of the model is a failed case too.
pub fn run(ensemble: &Ensemble, i: u64) -> Outcome {
    run_sampled(ensemble, i, &mut |_, _| {})
}

/// [`run`], showing `observe` the model at every communication point (the studies' time
/// histories: one procedure for a case and for a recorded run).
pub fn run_sampled(ensemble: &Ensemble, i: u64, observe: Observer) -> Outcome {
    run_observed(ensemble, i, observe, None)
}

/// [`run_sampled`], and with `at_events` also right after every event the model locates
/// (its time and the model there): each step is taken as an FMI 3.0 importer with early
/// return takes it, a `do_step_to_event` from each event to the step's end, which follows
/// the same integrator steps as one `do_step` (`Integrator::advance_to_first_event`), so the
/// samples are those of [`run_sampled`].
pub fn run_observed(
    ensemble: &Ensemble,
    i: u64,
    observe: Observer,
    at_events: Option<Observer>,
) -> Outcome {
    let values = ensemble.values(i);
    catch_unwind(AssertUnwindSafe(|| {
        (ensemble.model.run)(ensemble, &values, observe, at_events)
    }))
    .unwrap_or_else(|payload| Err(format!("the model panicked: {}", panic_message(&*payload))))
}

/// The case that sets `values`, on model `M` (the ensemble's model).
pub(super) fn run_on<M: CoSimModel>(
    ensemble: &Ensemble,
    values: &BTreeMap<&'static str, Value>,
    observe: Observer,
    mut at_events: Option<Observer>,
) -> Outcome {
    let run = &ensemble.run;
    let model = ensemble.model;
    let mut fmu = M::new();
    fmu.setup_experiment(0.0, run.tolerance);
    for (name, value) in values {
        let vr = model.variable(name, "")?.value_reference;
        let set = match *value {
            Value::Real(x) => fmu.set_real(vr, x),
            Value::Integer(k) => fmu.set_integer(vr, k),
            Value::Boolean(b) => fmu.set_boolean(vr, b),
        };
        set.map_err(|e| format!("setting {name} = {value:?}: {e}"))?;
    }
    fmu.exit_initialization()
        .map_err(|e| format!("initialization: {e}"))?;
    let fail_at = run.fail - 1e-9 * run.fail.abs().max(1.0);
    // Each AMB switch with "still true": the value the case set, else the start value.
    let mut switches: Vec<(&str, u32, bool)> = model
        .fail
        .iter()
        .map(|name| {
            let vr = model.variable(name, "model.fail")?.value_reference;
            Ok((*name, vr, fmu.get_boolean(vr)))
        })
        .collect::<Result<_, String>>()?;
    let mut t = 0.0;
    observe(t, &|v| read(&fmu, v));
    for _ in 0..run.steps {
        if t >= fail_at {
            for (name, vr, active) in switches.iter_mut().filter(|s| s.2) {
                fmu.set_boolean(*vr, false)
                    .map_err(|e| format!("{name} = false at t = {t}: {e}"))?;
                *active = false;
            }
        }
        // As the FMI glue computes a step's end: from the communication point, clipped to
        // the experiment's stop time.
        let end = (t + run.step).min(run.stop);
        let result = match at_events.as_mut() {
            None => fmu.do_step(t, end - t, &mut |_, _| {}),
            Some(at_event) => step_through_events(&mut fmu, t, end, &mut **at_event),
        };
        match result {
            StepResult::Ok => {}
            StepResult::Discard(why) | StepResult::Terminate(why) | StepResult::Error(why) => {
                return Err(format!("step from t = {t}: {why}"))
            }
        }
        t += run.step;
        observe(t, &|v| read(&fmu, v));
    }
    Ok(ensemble.outputs.iter().map(|v| read(&fmu, v)).collect())
}

/// One communication step from `t` to `end` in early-return steps, showing `at_event` the
/// model after each event inside it.
fn step_through_events<M: CoSimModel>(
    fmu: &mut M,
    t: f64,
    end: f64,
    at_event: Observer,
) -> StepResult {
    let mut now = t;
    loop {
        // The step's size such that now + h is the step's end exactly (as one do_step's).
        let mut h = end - now;
        while now + h > end {
            h = h.next_down();
        }
        while now + h < end {
            h = h.next_up();
        }
        match fmu.do_step_to_event(now, h, &mut |_, _| {}) {
            (StepResult::Ok, Some(te)) => {
                at_event(te, &|v| read(&*fmu, v));
                if te >= end {
                    return StepResult::Ok;
                }
                now = te;
            }
            (result, _) => return result,
        }
    }
}

fn read<M: CoSimModel>(fmu: &M, v: Var) -> Value {
    match v.base_type {
        BaseType::Real => Value::Real(fmu.get_real(v.value_reference)),
        BaseType::Boolean => Value::Boolean(fmu.get_boolean(v.value_reference)),
        BaseType::Integer | BaseType::Enumeration(_) => {
            Value::Integer(fmu.get_integer(v.value_reference))
        }
    }
}
