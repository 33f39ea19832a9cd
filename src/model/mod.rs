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
