//! Physics of the rotor–auxiliary-bearing system (docs/model.md sections 1–5 and 8): parameters,
//! contact laws, the right-hand side, the gap functions and the outputs. No solver, no FMI.

pub mod actuator;
pub mod contact;
pub mod levitated;
pub mod outputs;
pub mod parameters;
pub mod system;
mod trig;

pub use contact::BACKWARD_WHIRL_RATIO;
pub use outputs::Outputs;
pub use parameters::{
    BearingParameters, ContactLaw, DriveMode, FrictionModel, Mount, ParameterError, Parameters,
    RaceModel,
};
pub use system::{ContactEvent, ContactEventKind, ContactMode, Inputs, Ramp, RotorSystem, State};

/// Whether a mode-signed quantity is positive from a point on: the sign of `value`, or of its
/// `rate` where the value is exactly 0, or `current` where both are 0 (a quantity that sits on
/// its threshold keeps its mode). Model Exchange's event handling and the actuator's clamps
/// decide a mode with it.
pub fn positive_from(value: f64, rate: f64, current: bool) -> bool {
    if value != 0.0 {
        value > 0.0
    } else if rate != 0.0 {
        rate > 0.0
    } else {
        current
    }
}
