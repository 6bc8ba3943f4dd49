//! The log categories every FMU of this project declares (FMI 2.0 section 2.2.4, FMI 3.0
//! section 2.4.5) and which of them an instance has enabled; each standard's front end
//! sends the messages through its own callback.

use std::ffi::CString;

/// A log category declared in modelDescription.xml.
pub struct LogCategory {
    /// Name as the master passes it to fmiXSetDebugLogging.
    pub name: &'static str,
    /// The status whose calls it carries ("Warning", ...); None for the model's events.
    pub status: Option<&'static str>,
}

impl LogCategory {
    /// What it carries, with the status named as the standard spells it (`prefix` "fmi2" or
    /// "fmi3": "Calls that returned fmi3Warning").
    pub fn description(&self, prefix: &str) -> String {
        match self.status {
            Some(status) => format!("Calls that returned {prefix}{status}"),
            None => "Model events: parameter checks, mode changes, faults".into(),
        }
    }
}

/// The categories every FMU of this project declares, in bit order.
pub const LOG_CATEGORIES: [LogCategory; 5] = [
    LogCategory { name: "logEvents", status: None },
    LogCategory { name: "logStatusWarning", status: Some("Warning") },
    LogCategory { name: "logStatusDiscard", status: Some("Discard") },
    LogCategory { name: "logStatusError", status: Some("Error") },
    LogCategory { name: "logStatusFatal", status: Some("Fatal") },
];

/// How serious a message is; each maps to one category (and to the standard's status).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    /// An event of the model (status OK).
    Event = 0,
    /// A Warning.
    Warning = 1,
    /// A Discard.
    Discard = 2,
    /// An Error.
    Error = 3,
    /// A Fatal.
    Fatal = 4,
}

const ALL: u32 = (1 << LOG_CATEGORIES.len()) - 1;

/// The categories an instance has enabled.
#[derive(Debug, Clone, Copy)]
pub struct Categories {
    enabled: u32,
}

impl Categories {
    /// All categories on if `logging_on`, else none.
    pub fn new(logging_on: bool) -> Self {
        Categories { enabled: if logging_on { ALL } else { 0 } }
    }

    /// fmiXSetDebugLogging: `categories` empty means all. Unknown names are an error that
    /// names them, and nothing changes.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        let mut mask = if categories.is_empty() { ALL } else { 0 };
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

    /// The category of a message of `level` when it is enabled (the logger is called only for
    /// enabled categories, errors included, as the Reference FMUs do).
    pub fn category(&self, level: Level) -> Option<&'static str> {
        let bit = level as u32;
        (self.enabled & (1 << bit) != 0).then(|| LOG_CATEGORIES[bit as usize].name)
    }
}

/// A C string from Rust text; interior NULs become '?' so no message is lost.
pub fn to_cstring(s: &str) -> CString {
    CString::new(s.replace('\0', "?")).unwrap_or_default()
}
