//! The machinery both glues (crates `fmi2` and `fmi3`) share for their
//! state machines and for the frame of every function that takes an instance: the state enum
//! with one bit per state ([`fmi_states!`]), the table of allowed-state masks per function
//! ([`fmi_fn_specs!`], [`FnSpec`]), the "illegal call sequence" check, one log message per
//! failure with the move to Error (a Fatal instance stays Fatal), and a panic turned into
//! Fatal (docs/architecture.md). Each glue names its own types, statuses, states and texts
//! through [`StateSet`] and [`Frame`]; the rules are written here once.

use std::any::Any;
use std::fmt;
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::panic_message;
use crate::traits::LogCategory;

/// The states of one glue's state machine, each one bit of a `u16` mask.
pub trait StateSet: Copy + Eq + fmt::Display + 'static {
    /// Every state, in the order the "allowed in …" messages list them.
    const EVERY: &'static [Self];
    /// Where a function returning an error status leaves the instance.
    const ERROR: Self;
    /// Where a panic leaves the instance (only freeing it remains).
    const FATAL: Self;
    fn bit(self) -> u16;
    fn name(self) -> &'static str;
}

/// The state enum of a glue, with one bit per state: `bit`, `from_bit`, `name` (the variant's
/// name), `Display` and [`StateSet`] (whose Error and Fatal states are the variants `Error`
/// and `Fatal`, which every glue has).
#[doc(hidden)]
#[macro_export]
macro_rules! fmi_states {
    (
        $(#[$enum_meta:meta])*
        pub enum $name:ident {
            $($(#[$meta:meta])* $variant:ident = $bit:expr,)*
        }
    ) => {
        $(#[$enum_meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        #[repr(u16)]
        pub enum $name {
            $($(#[$meta])* $variant = $bit,)*
        }

        impl $name {
            const EVERY: &'static [$name] = &[$($name::$variant),*];

            pub const fn bit(self) -> u16 {
                self as u16
            }

            /// The state whose [`Self::bit`] is `bit`.
            pub fn from_bit(bit: u16) -> Option<$name> {
                $name::EVERY.iter().copied().find(|s| s.bit() == bit)
            }

            pub const fn name(self) -> &'static str {
                match self {
                    $($name::$variant => stringify!($variant),)*
                }
            }
        }

        impl ::std::fmt::Display for $name {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl $crate::frame::StateSet for $name {
            const EVERY: &'static [$name] = $name::EVERY;
            const ERROR: $name = $name::Error;
            const FATAL: $name = $name::Fatal;

            fn bit(self) -> u16 {
                $name::bit(self)
            }

            fn name(self) -> &'static str {
                $name::name(self)
            }
        }
    };
}

/// Names of the states in a mask, for "allowed in …" messages.
pub fn describe_mask<S: StateSet>(mask: u16) -> String {
    let names: Vec<&str> = S::EVERY
        .iter()
        .filter(|s| mask & s.bit() != 0)
        .map(|s| s.name())
        .collect();
    if names.is_empty() {
        "no state".to_owned()
    } else {
        names.join(", ")
    }
}

/// One exported function: its C name, the states in which it may be called and, for the
/// functions of one interface type only, that type (`K`, the glue's kind of interface).
#[derive(Clone, Copy, Debug)]
pub struct FnSpec<K> {
    pub name: &'static str,
    pub allowed: u16,
    /// `None` for the functions of both interface types.
    pub only: Option<K>,
}

impl<K: Copy + PartialEq> FnSpec<K> {
    pub fn allows<S: StateSet>(&self, state: S) -> bool {
        self.allowed & state.bit() != 0
    }

    /// Whether an instance of interface type `kind` has this function.
    pub fn belongs_to_kind(&self, kind: K) -> bool {
        self.only.is_none_or(|only| only == kind)
    }
}

/// The table of a glue's functions: `IDENT = "cName": mask, only;` gives one `pub const` of
/// the glue's `FnSpec` each (the name `FnSpec` must be in scope) and `ALL_SPECS`, every
/// function of the table, for tests that walk the whole state machine.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi_fn_specs {
    ($($ident:ident = $name:literal: $mask:expr, $only:expr;)*) => {
        $(pub const $ident: FnSpec = FnSpec { name: $name, allowed: $mask, only: $only };)*
        /// Every function of the table, for tests that walk the whole state machine.
        pub const ALL_SPECS: &[FnSpec] = &[$($ident),*];
    };
}

/// One glue's instance as the shared frame of its functions sees it.
pub trait Frame {
    /// The glue's status type (`fmi2Status`, `fmi3Status`).
    type Status: Copy + PartialEq;
    type State: StateSet;
    /// What [`FnSpec::only`] names.
    type Kind: Copy + PartialEq;
    /// The glue's failure: a status and the one message logged with it.
    type Failure;
    const DISCARD: Self::Status;
    /// The answer to a call without a live instance (nothing to log to).
    const ERROR: Self::Status;
    const FATAL: Self::Status;

    fn state_mut(&mut self) -> &mut Self::State;
    fn kind(&self) -> Self::Kind;
    /// How the instance was instantiated, as the "illegal call sequence" message of a
    /// function of the other interface type says it ("this instance was instantiated …").
    fn instantiated(&self) -> String;
    fn log(&self, category: LogCategory, message: &str);
    fn error(message: String) -> Self::Failure;
    fn into_parts(failure: Self::Failure) -> (Self::Status, String);
}

/// Whether `spec` may be called now: in the instance's state, and on its interface type.
fn check_state<I: Frame>(instance: &mut I, spec: &FnSpec<I::Kind>) -> Result<(), I::Failure> {
    let state = *instance.state_mut();
    if !spec.allows(state) {
        return Err(I::error(format!(
            "illegal call sequence: not allowed in state {state} (allowed in: {})",
            describe_mask::<I::State>(spec.allowed)
        )));
    }
    if !spec.belongs_to_kind(instance.kind()) {
        return Err(I::error(format!(
            "illegal call sequence: this instance was instantiated {}, and {} belongs to the \
             other interface type",
            instance.instantiated(),
            spec.name
        )));
    }
    Ok(())
}

/// Logs a failure once and applies its state transition (a Discard leaves the state; an
/// Error makes the instance unusable until a reset or a restored FMU state; a Fatal instance
/// stays Fatal).
fn fail<I: Frame>(instance: &mut I, function: &str, failure: I::Failure) -> I::Status {
    let (status, message) = I::into_parts(failure);
    let message = format!("{function}: {message}");
    if status == I::DISCARD {
        instance.log(LogCategory::StatusDiscard, &message);
    } else {
        let state = instance.state_mut();
        if *state != I::State::FATAL {
            *state = I::State::ERROR;
        }
        instance.log(LogCategory::StatusError, &message);
    }
    status
}

/// A panic inside a function: Fatal, with one message.
fn fatal<I: Frame>(instance: &mut I, function: &str, payload: &(dyn Any + Send)) -> I::Status {
    *instance.state_mut() = I::State::FATAL;
    instance.log(
        LogCategory::StatusFatal,
        &format!(
            "{function}: internal error (panic: {}); the instance can only be freed",
            panic_message(payload)
        ),
    );
    I::FATAL
}

/// The frame of every function that takes an instance, once the glue has found the instance:
/// the state-machine check, the body, one log message per failure, and panics turned into
/// Fatal. Nothing unwinds out of here.
pub fn run<I: Frame>(
    instance: &mut I,
    spec: &FnSpec<I::Kind>,
    body: impl FnOnce(&mut I) -> Result<I::Status, I::Failure>,
) -> I::Status {
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        check_state(instance, spec)?;
        body(instance)
    }));
    let status = catch_unwind(AssertUnwindSafe(|| match outcome {
        Ok(Ok(status)) => status,
        Ok(Err(failure)) => fail(instance, spec.name, failure),
        Err(payload) => fatal(instance, spec.name, &*payload),
    }));
    status.unwrap_or_else(|_| {
        *instance.state_mut() = I::State::FATAL;
        I::FATAL
    })
}

/// [`run`] on the instance behind an opaque pointer the glue handed out
/// ([`crate::registry::live`]): NULL or a pointer that is not a live instance is
/// `I::ERROR`, with nothing logged (there is no logger to report to).
///
/// # Safety
/// `c` must be NULL or a live instance of type `I` handed out by the glue.
pub unsafe fn run_raw<I: Frame + crate::registry::Tagged>(
    c: *mut std::ffi::c_void,
    spec: &FnSpec<I::Kind>,
    body: impl FnOnce(&mut I) -> Result<I::Status, I::Failure>,
) -> I::Status {
    match unsafe { crate::registry::live::<I>(c) } {
        Some(instance) => run(instance, spec, body),
        None => I::ERROR,
    }
}

#[cfg(test)]
mod tests;
