//! One case of an ensemble (docs/ensembles.md, "One case"), on the FMU's model in-process:
//! the same calls, in the same order and with the same times, as an importer makes on the
//! packaged FMU (fmi2SetupExperiment, the setters, fmi2ExitInitializationMode, fmi2DoStep
//! from t by h, t = t + h), so the rows equal those of the Python engine bit for bit.

use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};

use fmi_core::{panic_message, CoSimModel, StepResult};
use model_description::BaseType;
use rotor_aux_bearing::adapter::RotorFmu;
use rotor_aux_bearing::interface::vr;

use super::{Ensemble, Value, Var};

/// A case's outcome: the values of the ensemble's outputs at the end, or why it failed.
pub type Outcome = Result<Vec<Value>, String>;

/// Runs case `i` of `ensemble`; a panic of the model is a failed case too.
pub fn run(ensemble: &Ensemble, i: u64) -> Outcome {
    let values = ensemble.values(i);
    catch_unwind(AssertUnwindSafe(|| run_values(ensemble, &values)))
        .unwrap_or_else(|payload| Err(format!("the model panicked: {}", panic_message(&*payload))))
}

fn run_values(ensemble: &Ensemble, values: &BTreeMap<&'static str, Value>) -> Outcome {
    let run = &ensemble.run;
    let mut fmu = RotorFmu::new();
    fmu.setup_experiment(0.0, run.tolerance);
    for (name, value) in values {
        let vr = super::variable(name, "")?.value_reference;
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
    let mut amb_active = fmu.get_boolean(vr::AMB_ACTIVE);
    let mut t = 0.0;
    for _ in 0..run.steps {
        if amb_active && t >= fail_at {
            fmu.set_boolean(vr::AMB_ACTIVE, false)
                .map_err(|e| format!("amb.active = false at t = {t}: {e}"))?;
            amb_active = false;
        }
        // As the FMI glue computes a step's end: from the communication point, clipped to
        // the experiment's stop time.
        let end = (t + run.step).min(run.stop);
        match fmu.do_step(t, end - t, &mut |_, _| {}) {
            StepResult::Ok => {}
            StepResult::Discard(why) | StepResult::Terminate(why) | StepResult::Error(why) => {
                return Err(format!("step from t = {t}: {why}"))
            }
        }
        t += run.step;
    }
    Ok(ensemble.outputs.iter().map(|v| read(&fmu, v)).collect())
}

fn read(fmu: &RotorFmu, v: Var) -> Value {
    match v.base_type {
        BaseType::Real => Value::Real(fmu.get_real(v.value_reference)),
        BaseType::Boolean => Value::Boolean(fmu.get_boolean(v.value_reference)),
        BaseType::Integer | BaseType::Enumeration(_) => {
            Value::Integer(fmu.get_integer(v.value_reference))
        }
    }
}
