//! Messages to the master's logger (FMI 2.0 section 2.1.5) with the log categories this
//! layer declares (section 2.2.4).

use std::ffi::{c_int, CString};

use super::ffi::{Fmi2CallbackFunctions, Fmi2Status};

/// A log category declared in modelDescription.xml.
pub struct LogCategory {
    /// Name as the master passes it to fmi2SetDebugLogging.
    pub name: &'static str,
    /// What it carries.
    pub description: &'static str,
}

/// The categories every FMU of this project declares, in bit order.
pub const LOG_CATEGORIES: [LogCategory; 5] = [
    LogCategory { name: "logEvents", description: "Model events: parameter checks, mode changes, faults" },
    LogCategory { name: "logStatusWarning", description: "Calls that returned fmi2Warning" },
    LogCategory { name: "logStatusDiscard", description: "Calls that returned fmi2Discard" },
    LogCategory { name: "logStatusError", description: "Calls that returned fmi2Error" },
    LogCategory { name: "logStatusFatal", description: "Calls that returned fmi2Fatal" },
];

const EVENTS: u32 = 1 << 0;
const WARNING: u32 = 1 << 1;
const DISCARD: u32 = 1 << 2;
const ERROR: u32 = 1 << 3;
const FATAL: u32 = 1 << 4;
const ALL: u32 = EVENTS | WARNING | DISCARD | ERROR | FATAL;

/// The logger of one instance, with its enabled categories.
pub struct Logger {
    callbacks: Fmi2CallbackFunctions,
    instance_name: CString,
    enabled: u32,
}

// SAFETY: the callbacks are C function pointers and an opaque environment pointer owned by
// the master; FMI 2.0 lets the master call an instance from any one thread at a time.
unsafe impl Send for Logger {}

impl Logger {
    /// A logger that sends to `callbacks.logger`, all categories on if `logging_on`.
    pub fn new(callbacks: Fmi2CallbackFunctions, instance_name: &str, logging_on: bool) -> Self {
        Logger { callbacks, instance_name: to_cstring(instance_name), enabled: if logging_on { ALL } else { 0 } }
    }

    /// fmi2SetDebugLogging: `categories` empty means all. Unknown names are an error that
    /// names them, and nothing changes.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        let mut mask = 0;
        if categories.is_empty() {
            mask = ALL;
        }
        for name in categories {
            match LOG_CATEGORIES.iter().position(|c| c.name == *name) {
                Some(i) => mask |= 1 << i,
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|c| c.name).collect();
                    return Err(format!("unknown log category '{name}' (declared: {})", known.join(", ")));
                }
            }
        }
        if on {
            self.enabled |= mask;
        } else {
            self.enabled &= !mask;
        }
        Ok(())
    }

    /// Logs `msg` with `status` when its category is enabled (FMI 2.0 section 2.1.5: the
    /// logger is called only for the categories that loggingOn and fmi2SetDebugLogging
    /// enabled, errors included, as the Reference FMUs do).
    pub fn log(&self, status: Fmi2Status, msg: &str) {
        let (category, bit) = match status {
            Fmi2Status::Ok | Fmi2Status::Pending => ("logEvents", EVENTS),
            Fmi2Status::Warning => ("logStatusWarning", WARNING),
            Fmi2Status::Discard => ("logStatusDiscard", DISCARD),
            Fmi2Status::Error => ("logStatusError", ERROR),
            Fmi2Status::Fatal => ("logStatusFatal", FATAL),
        };
        if self.enabled & bit == 0 {
            return;
        }
        self.emit(status, category, msg);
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
                status as c_int,
                category.as_ptr(),
                c"%s".as_ptr(),
                msg.as_ptr(),
            );
        }
    }
}

/// A C string from Rust text; interior NULs become '?' so no message is lost.
pub fn to_cstring(s: &str) -> CString {
    CString::new(s.replace('\0', "?")).unwrap_or_default()
}
