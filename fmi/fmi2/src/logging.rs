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
//! Real time: a message that is not delivered costs no allocation (the category filter and
//! `fmi_core::log_enabled` are the core's, `fmi_core::logging`). A delivered message allocates (the prefix, the escaping,
//! the C strings).

use std::ffi::{c_char, CString};

use crate::sys::{
    fmi2CallbackFunctions, fmi2Status, fmi2Status_fmi2Discard, fmi2Status_fmi2Error,
    fmi2Status_fmi2Fatal, fmi2Status_fmi2OK, fmi2Status_fmi2Warning,
};
use fmi_core::logging::{c_string, CategoryFilter, Log};
use fmi_core::LogCategory;

/// The logger of one instance: the importer's callbacks (copied at `fmi2Instantiate`), the
/// instance name and the enabled categories.
pub struct Logger {
    callbacks: fmi2CallbackFunctions,
    instance_name: CString,
    pub(crate) filter: CategoryFilter,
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

impl Log for Logger {
    fn filter(&self) -> &CategoryFilter {
        &self.filter
    }

    fn deliver(&self, category: LogCategory, message: &str) {
        self.log_always(status_of(category), category.name(), message);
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
