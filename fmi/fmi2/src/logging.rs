//! The importer's logger callback, filtered by the categories of `fmi2SetDebugLogging`.
//!
//! Policy (FMI 2.0.4 §2.1.3 and §2.1.5):
//! - messages of `fmi2Error` and `fmi2Fatal` are *always* passed to the logger, whatever
//!   `loggingOn` and the categories say: the standard describes those statuses as "the logger
//!   was called", and an importer must learn why an instance became unusable;
//! - every other message (events, warnings, discards) is passed only when its category, or
//!   `logAll`, is enabled. `loggingOn=fmi2True` at `fmi2Instantiate` enables every category,
//!   `fmi2False` none.
//! - the message is passed as the printf format with every `%` doubled, and no variadic
//!   arguments: importers that format (fmpy, fmusim) print it literally, and importers that do
//!   not format show `%%` instead of losing the message, as they would with a `"%s"` format.
//! - every `#` is doubled as well: FMI 2.0.4 §2.1.5 reserves `#<type><vr>#` in a message as a
//!   reference to a variable, which importers built on the FMI Library replace with its name
//!   (and `##` with `#`), so a literal `#` ("contact #3", an instance name) must be `##`.
//!
//! Real time: a message that is not delivered costs no allocation. The closure a model logs
//! through ([`Logger::with_model_log`]) formats nothing for a disabled category, and while the
//! model runs [`log_enabled`] tells it whether a category would be delivered, so that it need
//! not format its own message either. A delivered message allocates (the prefix, the escaping,
//! the C strings).

use std::cell::Cell;
use std::ffi::{c_char, CString};

use crate::sys::{
    fmi2CallbackFunctions, fmi2Status, fmi2Status_fmi2Discard, fmi2Status_fmi2Error,
    fmi2Status_fmi2Fatal, fmi2Status_fmi2OK, fmi2Status_fmi2Warning,
};

use super::traits::{LogCategory, LOG_ALL};

/// Every category enabled (what `logAll` means).
const ALL_BITS: u32 = (1 << LogCategory::ALL.len()) - 1;

/// The category filter of one instance (`loggingOn` and the categories of
/// `fmi2SetDebugLogging`, or of `fmi3SetDebugLogging`: the same rules), independent of how a
/// message reaches the importer. Shared by the FMI 2.0 and the FMI 3.0 glue.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CategoryFilter {
    enabled: u32,
}

impl CategoryFilter {
    /// Every category enabled for `logging_on`, none otherwise.
    pub fn new(logging_on: bool) -> Self {
        CategoryFilter {
            enabled: if logging_on { ALL_BITS } else { 0 },
        }
    }

    /// Whether a message of `category` is delivered.
    pub fn is_enabled(&self, category: LogCategory) -> bool {
        self.delivered() & category.bit() != 0
    }

    /// The categories whose messages reach the importer: the enabled ones, and always
    /// `logStatusError` and `logStatusFatal`.
    fn delivered(&self) -> u32 {
        self.enabled | LogCategory::StatusError.bit() | LogCategory::StatusFatal.bit()
    }

    /// Applies `SetDebugLogging`. The categories are checked first, so an unknown name
    /// changes nothing; `Err` names it.
    pub fn set_debug_logging(
        &mut self,
        logging_on: bool,
        categories: &[&str],
    ) -> Result<(), String> {
        let mut mask = 0;
        for &name in categories {
            mask |= category_bit(name).ok_or_else(|| {
                let known: Vec<&str> = LogCategory::ALL
                    .iter()
                    .map(|c| c.name())
                    .chain([LOG_ALL])
                    .collect();
                format!(
                    "unknown log category \"{name}\" (known: {})",
                    known.join(", ")
                )
            })?;
        }
        self.enabled = match (logging_on, categories.is_empty()) {
            (true, true) => ALL_BITS,
            (false, true) => 0,
            // "only debug messages according to the categories argument shall be output"
            (true, false) => mask,
            (false, false) => self.enabled & !mask,
        };
        Ok(())
    }

    /// Runs `f` with the log closure of a model's call inside the FMI function `function`: a
    /// message goes to `deliver` as `"<function>: <message>"` if its category is enabled, and
    /// is not even formatted otherwise. While `f` runs, [`log_enabled`] answers for this
    /// filter (afterwards it answers as before, also if `f` panics).
    pub fn with_model_log<R>(
        &self,
        function: &str,
        deliver: &dyn Fn(LogCategory, &str),
        f: impl FnOnce(&mut dyn FnMut(LogCategory, &str)) -> R,
    ) -> R {
        let _scope = Scope::enter(self.delivered());
        let mut log = |category: LogCategory, message: &str| {
            if self.is_enabled(category) {
                deliver(category, &format!("{function}: {message}"));
            }
        };
        f(&mut log)
    }
}

/// The logger of one instance: the importer's callbacks (copied at `fmi2Instantiate`), the
/// instance name and the enabled categories.
pub(crate) struct Logger {
    callbacks: fmi2CallbackFunctions,
    instance_name: CString,
    filter: CategoryFilter,
}

impl Logger {
    /// `callbacks.logger` must be `Some` (checked by `fmi2Instantiate`).
    pub(crate) fn new(
        callbacks: fmi2CallbackFunctions,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        Logger {
            callbacks,
            instance_name: c_string(instance_name),
            filter: CategoryFilter::new(logging_on),
        }
    }

    pub(crate) fn is_enabled(&self, category: LogCategory) -> bool {
        self.filter.is_enabled(category)
    }

    /// Runs `f` with the log closure of a model's call inside the FMI function `function`
    /// ([`CategoryFilter::with_model_log`], delivered to the importer's logger).
    pub(crate) fn with_model_log<R>(
        &self,
        function: &str,
        f: impl FnOnce(&mut dyn FnMut(LogCategory, &str)) -> R,
    ) -> R {
        let deliver = |category: LogCategory, message: &str| {
            self.log_always(status_of(category), category.name(), message)
        };
        self.filter.with_model_log(function, &deliver, f)
    }

    /// Applies `fmi2SetDebugLogging` ([`CategoryFilter::set_debug_logging`]).
    pub(crate) fn set_debug_logging(
        &mut self,
        logging_on: bool,
        categories: &[&str],
    ) -> Result<(), String> {
        self.filter.set_debug_logging(logging_on, categories)
    }

    /// Passes `message` to the importer if its category is enabled.
    pub(crate) fn log(&self, category: LogCategory, message: &str) {
        if self.is_enabled(category) {
            self.log_always(status_of(category), category.name(), message);
        }
    }

    /// Passes `message` to the importer unconditionally.
    pub(crate) fn log_always(&self, status: fmi2Status, category: &str, message: &str) {
        log_raw(
            &self.callbacks,
            self.instance_name.as_ptr(),
            status,
            category,
            message,
        );
    }
}

thread_local! {
    /// The categories [`log_enabled`] reports as delivered: every category outside a model
    /// call of the glue, the instance's inside one.
    static DELIVERED: Cell<u32> = const { Cell::new(u32::MAX) };
}

/// Whether a message of `category` passed to the log closure now would reach the importer.
///
/// Inside a model's method that the glue calls with a log closure (`do_step`,
/// `new_discrete_states`, `completed_integrator_step`), the answer follows the instance's
/// `fmi2SetDebugLogging` (and `logStatusError`/`logStatusFatal` are always delivered); anywhere
/// else, e.g. a model's unit test calling `do_step` with its own closure, it is `true`. A model
/// asks before it formats a message, so that a disabled category costs nothing (no allocation
/// inside `fmi2DoStep`: docs/fmi-conformance.md, real-time use).
pub fn log_enabled(category: LogCategory) -> bool {
    DELIVERED
        .try_with(|mask| mask.get() & category.bit() != 0)
        .unwrap_or(true)
}

/// Sets what [`log_enabled`] answers on this thread, until dropped.
struct Scope {
    previous: u32,
}

impl Scope {
    fn enter(delivered: u32) -> Scope {
        Scope {
            previous: DELIVERED.with(|mask| mask.replace(delivered)),
        }
    }
}

impl Drop for Scope {
    fn drop(&mut self) {
        let _ = DELIVERED.try_with(|mask| mask.set(self.previous));
    }
}

/// `message` as the logger's format: `%` and `#` doubled (see the module documentation).
pub(crate) fn escape(message: &str) -> String {
    message.replace('%', "%%").replace('#', "##")
}

/// Calls the importer's logger (if any) with `message` escaped as a printf format and
/// without variable references.
pub(crate) fn log_raw(
    callbacks: &fmi2CallbackFunctions,
    instance_name: *const c_char,
    status: fmi2Status,
    category: &str,
    message: &str,
) {
    let Some(logger) = callbacks.logger else {
        return;
    };
    let category = c_string(category);
    let format = c_string(&escape(message));
    // SAFETY: the logger is the importer's callback, called with valid NUL-terminated strings
    // that outlive the call and a format without conversion specifications.
    unsafe {
        logger(
            callbacks.componentEnvironment,
            instance_name,
            status,
            category.as_ptr(),
            format.as_ptr(),
        )
    };
}

/// The status a message of this category is logged with.
pub(crate) const fn status_of(category: LogCategory) -> fmi2Status {
    match category {
        LogCategory::Events => fmi2Status_fmi2OK,
        LogCategory::StatusWarning => fmi2Status_fmi2Warning,
        LogCategory::StatusDiscard => fmi2Status_fmi2Discard,
        LogCategory::StatusError => fmi2Status_fmi2Error,
        LogCategory::StatusFatal => fmi2Status_fmi2Fatal,
    }
}

fn category_bit(name: &str) -> Option<u32> {
    if name == LOG_ALL {
        return Some(ALL_BITS);
    }
    LogCategory::ALL
        .iter()
        .find(|c| c.name() == name)
        .map(|c| c.bit())
}

/// A C string of `text`, with interior NUL bytes (which C cannot carry) shown as `\0`.
pub(crate) fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\\0")).unwrap_or_default()
}
