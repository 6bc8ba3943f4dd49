//! Messages to the master's fmi3LogMessageCallback (FMI 3.0 section 2.3.1), in the categories
//! of `fmu::logging`. The FMU formats the message; the callback may be null.

use std::ffi::c_uint;

use super::ffi::{Fmi3InstanceEnvironment, Fmi3LogMessageCallback, Fmi3Status};
use crate::fmu::logging::{to_cstring, Categories, Level};

/// The logger of one instance, with its enabled categories.
pub struct Logger {
    callback: Fmi3LogMessageCallback,
    environment: Fmi3InstanceEnvironment,
    /// The instance name, which FMI 3.0's callback does not carry: it starts each message.
    instance_name: String,
    categories: Categories,
}

// SAFETY: the callback is a C function pointer and the environment an opaque pointer owned
// by the master; FMI 3.0 lets the master call an instance from one thread at a time.
unsafe impl Send for Logger {}

impl Logger {
    /// A logger that sends to `callback`, all categories on if `logging_on`.
    pub fn new(
        callback: Fmi3LogMessageCallback,
        environment: Fmi3InstanceEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        Logger {
            callback,
            environment,
            instance_name: instance_name.to_string(),
            categories: Categories::new(logging_on),
        }
    }

    /// fmi3SetDebugLogging: `categories` empty means all; unknown names change nothing.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        self.categories.set_debug_logging(on, categories)
    }

    /// Logs `msg` with `status` when its category is enabled.
    pub fn log(&self, status: Fmi3Status, msg: &str) {
        let level = match status {
            Fmi3Status::Ok => Level::Event,
            Fmi3Status::Warning => Level::Warning,
            Fmi3Status::Discard => Level::Discard,
            Fmi3Status::Error => Level::Error,
            Fmi3Status::Fatal => Level::Fatal,
        };
        let (Some(category), Some(callback)) = (self.categories.category(level), self.callback) else {
            return;
        };
        let category = to_cstring(category);
        let msg = to_cstring(&format!("{}: {msg}", self.instance_name));
        // SAFETY: the master's callback with its environment, given at instantiation; both
        // strings live until it returns. Not variadic: nothing in the message is a format.
        unsafe { callback(self.environment, status as c_uint, category.as_ptr(), msg.as_ptr()) };
    }
}
