//! The version-neutral part of a Co-Simulation step (`fmi2DoStep`, `fmi3DoStep`): the checks
//! of its arguments against the instance's time and stop time, and the messages of a step
//! the model could not complete.

use crate::Failure;

/// How far `currentCommunicationPoint` may be from the previous step's end (and a step's end
/// beyond the stop time) and still count as equal: a few thousand ulps of accumulated
/// round-off of `t += h` in the importer.
pub fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// The end of a step from `current_point` by `step_size` of an instance at `time` (clipped
/// to the stop time), or why the step is refused. `stop_source` names the function that set
/// the stop time.
pub fn step_end(
    time: f64,
    current_point: f64,
    step_size: f64,
    stop_time: Option<f64>,
    stop_source: &str,
) -> Result<f64, Failure> {
    if !(step_size.is_finite() && step_size > 0.0) {
        return Err(Failure::error(format!(
            "communicationStepSize = {step_size:?}: must be finite and > 0"
        )));
    }
    if !current_point.is_finite() || (current_point - time).abs() > time_tolerance(time) {
        return Err(Failure::error(format!(
            "currentCommunicationPoint = {current_point:?} is not the end of the previous \
             step, t = {time:?}: this FMU can only continue from there"
        )));
    }
    let mut end = current_point + step_size;
    if let Some(stop) = stop_time {
        if end > stop + time_tolerance(stop) {
            return Err(Failure::error(format!(
                "step from {current_point:?} by communicationStepSize = {step_size:?} ends \
                 at {end:?}, after stopTime = {stop:?} of {stop_source}"
            )));
        }
        end = end.min(stop);
    }
    if end <= time {
        return Err(Failure::error(format!(
            "communicationStepSize = {step_size:?} is too small to advance from t = {time:?}"
        )));
    }
    Ok(end)
}

/// A step that ended in a Discard or a Terminate at `reached`, the model's last successful
/// time.
pub fn stopped(from: f64, to: f64, reached: f64, terminate: bool, reason: &str) -> Failure {
    let what = if terminate {
        "the model requested termination"
    } else {
        "the step could not be completed"
    };
    Failure::discard(format!(
        "step from t = {from:?} to {to:?} stopped at last successful time {reached:?}: \
         {what}: {reason}"
    ))
}

/// A step the model failed with an error.
pub fn failed(from: f64, to: f64, reason: &str) -> Failure {
    Failure::error(format!("step from t = {from:?} to {to:?} failed: {reason}"))
}
