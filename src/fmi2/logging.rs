//! Messages to the master's logger (FMI 2.0 section 2.1.5), in the categories of
//! `fmu::logging`.

use std::ffi::{c_uint, CString};

use super::ffi::{Fmi2CallbackFunctions, Fmi2Status};
use crate::fmu::logging::{to_cstring, Categories, Level};

/// The logger of one instance, with its enabled categories.
pub struct Logger {
    callbacks: Fmi2CallbackFunctions,
    instance_name: CString,
    categories: Categories,
}

// SAFETY: the callbacks are C function pointers and an opaque environment pointer owned by
// the master; FMI 2.0 lets the master call an instance from any one thread at a time.
unsafe impl Send for Logger {}

impl Logger {
    /// A logger that sends to `callbacks.logger`, all categories on if `logging_on`.
    pub fn new(callbacks: Fmi2CallbackFunctions, instance_name: &str, logging_on: bool) -> Self {
        Logger { callbacks, instance_name: to_cstring(instance_name), categories: Categories::new(logging_on) }
    }

    /// fmi2SetDebugLogging: `categories` empty means all; unknown names change nothing.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        self.categories.set_debug_logging(on, categories)
    }

    /// Logs `msg` with `status` when its category is enabled (FMI 2.0 section 2.1.5).
    pub fn log(&self, status: Fmi2Status, msg: &str) {
        let level = match status {
            Fmi2Status::Ok | Fmi2Status::Pending => Level::Event,
            Fmi2Status::Warning => Level::Warning,
            Fmi2Status::Discard => Level::Discard,
            Fmi2Status::Error => Level::Error,
            Fmi2Status::Fatal => Level::Fatal,
        };
        if let Some(category) = self.categories.category(level) {
            self.emit(status, category, msg);
        }
    }

    fn emit(&self, status: Fmi2Status, category: &str, msg: &str) {
        let Some(logger) = self.callbacks.logger else {
            return;
        };
        let category = to_cstring(category);
        let msg = to_cstring(msg);
        // SAFETY: the logger was non-null at instantiation and is the master's printf-like
        // callback. The message is passed as an argument to a constant "%s" format, never
        // as the format itself, so a '%' in it cannot be misread (FMI-EXPORT.md item 8).
        unsafe {
            logger(
                self.callbacks.component_environment,
                self.instance_name.as_ptr(),
                status as c_uint,
                category.as_ptr(),
                c"%s".as_ptr(),
                msg.as_ptr(),
            );
        }
    }
}
