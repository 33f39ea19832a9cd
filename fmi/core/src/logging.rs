//! The logging context a glue hands to the model: the category filter of one instance
//! (`loggingOn` and the categories of `SetDebugLogging`, the same rules in FMI 2.0 and
//! FMI 3.0), the log closure of a model's call, and [`log_enabled`], which tells a model
//! inside such a call whether a category would reach the importer.
//!
//! Real time: a message that is not delivered costs no allocation. The closure a model logs
//! through ([`Log::with_model_log`]) formats nothing for a disabled category, and while the
//! model runs [`log_enabled`] tells it whether a category would be delivered, so that it need
//! not format its own message either.

use std::cell::Cell;
use std::ffi::CString;

use crate::traits::{LogCategory, LOG_ALL};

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

/// A glue's logger as the version-neutral code sees it: its category filter and how a
/// message of a category reaches the importer (the glue picks the status and the C call).
pub trait Log {
    fn filter(&self) -> &CategoryFilter;
    /// Passes `message` to the importer unconditionally, with the status of `category`.
    fn deliver(&self, category: LogCategory, message: &str);

    /// Passes `message` to the importer if its category is enabled.
    fn log(&self, category: LogCategory, message: &str) {
        if self.filter().is_enabled(category) {
            self.deliver(category, message);
        }
    }

    /// Runs `f` with the log closure of a model's call inside the FMI function `function`
    /// ([`CategoryFilter::with_model_log`], delivered through [`Self::deliver`]).
    fn with_model_log<R>(
        &self,
        function: &str,
        f: impl FnOnce(&mut dyn FnMut(LogCategory, &str)) -> R,
    ) -> R {
        let deliver = |category: LogCategory, message: &str| self.deliver(category, message);
        self.filter().with_model_log(function, &deliver, f)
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
pub fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\\0")).unwrap_or_default()
}
