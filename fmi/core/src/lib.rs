//! The version-neutral FMI core under the FMI 2.0 glue (crate `fmi2`) and the FMI 3.0 glue
//! (crate `fmi3`): everything the two write once, knowing no version's C types and no model.
//! Each glue keeps only its header types, its state table, its instance (callbacks, state,
//! clock) and thin `extern "C"` wrappers with the version-specific rules; neither depends on
//! the other. Layout:
//! - [`traits`]: the model traits ([`CoSimModel`], [`ModelExchange`]), [`StepResult`],
//!   [`LogCategory`], [`EventInfo`], [`StepEvent`];
//! - [`access`]: the table-driven default getters, setters and FMU-state bytes of a model
//!   whose rows carry an [`access::Access`] ([`field!`]);
//! - [`frame`]: the state enum macro, the table of allowed states per function and the frame
//!   of every function (state check, one message per failure, Error and Fatal, panics);
//! - [`pointers`]: raw pointers from the importer turned into checked slices and strings;
//! - [`serial`]: the byte writer and reader of FMU states and the sealed envelope;
//! - [`registry`]: the FMU-state pointers an instance handed out; [`snapshot`]: the
//!   experiment and the instance state of an FMU state;
//! - [`logging`]: the category filter, the log closure handed to the model, [`log_enabled`];
//! - [`index`]: the value-reference index; [`setting`]: the setting rules and the
//!   experiment checks;
//! - [`export`]: the C exports of a glue's table of functions ([`export_glue!`]);
//! - [`glue`]: the calls both glues' instances answer alike (logging settings, termination,
//!   reset, FMU states) and the macros of their thin functions;
//! - [`values`], [`model_exchange`], [`step`]: the slice-level bodies of the getters and
//!   setters, of the Model Exchange calls and of a Co-Simulation step that both glues call.

pub mod access;
pub mod export;
pub mod frame;
pub mod glue;
pub mod index;
pub mod logging;
pub mod model_exchange;
pub mod pointers;
pub mod registry;
pub mod serial;
pub mod setting;
pub mod snapshot;
pub mod step;
pub mod traits;
pub mod values;

#[cfg(any(test, feature = "toy"))]
pub mod toy;

#[cfg(test)]
mod tests;

use std::any::Any;

pub use access::Access;
pub use logging::log_enabled;
pub use traits::{
    CoSimModel, EventInfo, LogCategory, LogSink, ModelExchange, StepEvent, StepResult, LOG_ALL,
};

/// How bad a failure is, as the version-neutral code says it (each glue maps it to its
/// `Discard` or `Error` status).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Severity {
    /// The call could not be carried out with these values; the instance stays usable.
    Discard,
    /// The instance is unusable until a reset or a restored FMU state.
    Error,
}

/// How a call failed: its severity and the one message logged with it. Messages name the
/// variable or argument, the value and the reason; the frame prefixes the function name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Failure {
    pub severity: Severity,
    pub message: String,
}

impl Failure {
    pub fn error(message: impl Into<String>) -> Self {
        Failure {
            severity: Severity::Error,
            message: message.into(),
        }
    }

    pub fn discard(message: impl Into<String>) -> Self {
        Failure {
            severity: Severity::Discard,
            message: message.into(),
        }
    }
}

/// The message of a panic's payload (a `&str` or a `String`), or "(no message)".
pub fn panic_message(payload: &(dyn Any + Send)) -> &str {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("(no message)")
}

/// A glue's module of bindgen bindings: `$file`, which the glue's build script wrote into its
/// `OUT_DIR`, with bindgen's C names and unused items allowed, after the glue's own items
/// (which the bindings may use).
#[doc(hidden)]
#[macro_export]
macro_rules! bindings {
    ($(#[$meta:meta])* pub mod $name:ident = $file:literal { $($item:item)* }) => {
        $(#[$meta])*
        pub mod $name {
            #![allow(
                non_upper_case_globals,
                non_camel_case_types,
                non_snake_case,
                dead_code,
                clippy::all
            )]
            $($item)*
            include!(concat!(env!("OUT_DIR"), "/", $file));
        }
    };
}
