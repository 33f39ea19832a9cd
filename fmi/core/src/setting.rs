//! The setting rules (which variables may be set in which phase) and the checks of the
//! experiment settings, the same in FMI 2.0 and FMI 3.0.

use model_description::{Causality, Initial, Variability, Variable};

use crate::index::describe;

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
