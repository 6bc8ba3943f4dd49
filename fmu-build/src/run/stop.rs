//! Stopping a run on demand. SIGINT, SIGTERM and SIGHUP (and the live view's stop key) ask
//! the master to stop at the next communication point: it stops stepping, terminates every
//! instance (RigAdapter sends STOP and verifies it), writes what was recorded and exits
//! non-zero. A second request is an emergency: the process exits at once, and the rig
//! adapter's unload hook writes ESTOP on every rig link still open (rig_adapter::exit_guard).

use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::Mutex;

/// Why a run was asked to stop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Request {
    /// A signal, by name.
    Signal(&'static str),
    /// The live view's stop key.
    Key,
}

impl Request {
    /// "SIGINT", or "the stop key".
    pub fn name(self) -> &'static str {
        match self {
            Request::Signal(s) => s,
            Request::Key => "the stop key",
        }
    }
}

const NONE: u8 = 0;
const SIGNALS: [(i32, &str); 3] = [
    (signal_hook::consts::SIGINT, "SIGINT"),
    (signal_hook::consts::SIGTERM, "SIGTERM"),
    (signal_hook::consts::SIGHUP, "SIGHUP"),
];
/// The key's code beside the signals' indices + 1.
const KEY: u8 = 9;

static REQUESTED: AtomicU8 = AtomicU8::new(NONE);
/// What restores the terminal before an emergency exit (the live view's raw mode).
static ON_EMERGENCY: Mutex<Option<fn()>> = Mutex::new(None);
/// Where the running suite's rows are (its staging folder), for the emergency exit's message.
static ROWS_IN: Mutex<Option<std::path::PathBuf>> = Mutex::new(None);

/// Registers where the rows of the running suite are written (None once it has committed).
pub fn rows_in(dir: Option<std::path::PathBuf>) {
    if let Ok(mut g) = ROWS_IN.lock() {
        *g = dir;
    }
}

/// Installs the signal handlers (once per process): a thread waits for the signals.
pub fn install() -> Result<(), String> {
    static DONE: std::sync::Once = std::sync::Once::new();
    let mut result = Ok(());
    DONE.call_once(|| {
        let mut signals = match signal_hook::iterator::Signals::new(SIGNALS.map(|s| s.0)) {
            Ok(s) => s,
            Err(e) => {
                result = Err(format!("cannot install the signal handlers: {e}"));
                return;
            }
        };
        let spawned = std::thread::Builder::new().name("signals".into()).spawn(move || {
            for sig in signals.forever() {
                let index = SIGNALS.iter().position(|s| s.0 == sig).unwrap_or(0);
                request(u8::try_from(index + 1).unwrap_or(1));
            }
        });
        if let Err(e) = spawned {
            result = Err(format!("cannot start the signal thread: {e}"));
        }
    });
    result
}

/// A stop request: the first stops the run gracefully, the second is an emergency.
fn request(code: u8) {
    if REQUESTED.compare_exchange(NONE, code, Ordering::SeqCst, Ordering::SeqCst).is_err() {
        emergency_exit(describe(code));
    }
}

fn describe(code: u8) -> Request {
    match code {
        KEY => Request::Key,
        c => SIGNALS.get(usize::from(c).saturating_sub(1)).map_or(Request::Key, |s| Request::Signal(s.1)),
    }
}

/// The live view's stop key (a second press is the emergency stop).
pub fn request_by_key() {
    request(KEY);
}

/// The live view's emergency-stop key.
pub fn emergency_by_key() -> ! {
    emergency_exit(Request::Key)
}

/// Whether a stop was requested, and by what.
pub fn requested() -> Option<Request> {
    match REQUESTED.load(Ordering::SeqCst) {
        NONE => None,
        c => Some(describe(c)),
    }
}

/// Registers what must run before an emergency exit (restoring the terminal).
pub fn on_emergency(f: Option<fn()>) {
    if let Ok(mut g) = ON_EMERGENCY.lock() {
        *g = f;
    }
}

/// Exits at once. `std::process::exit` runs the loaded libraries' unload hooks, and the rig
/// adapter's writes ESTOP on every open rig link (RigAdapter.fmu's exit guard), so the rig
/// latches its emergency stop whatever the master was doing.
fn emergency_exit(by: Request) -> ! {
    if let Some(f) = ON_EMERGENCY.try_lock().ok().and_then(|g| *g) {
        f();
    }
    let kept = ROWS_IN
        .try_lock()
        .ok()
        .and_then(|g| g.clone())
        .map_or_else(|| "are kept".to_string(), |d| format!("are kept in {}", d.display()));
    super::console::err(&format!(
        "fmu-build: emergency stop by {} (a second stop request): ESTOP to the rig, exiting without writing the \
         outputs (the CSV rows written so far {kept})",
        by.name()
    ));
    std::process::exit(EMERGENCY_EXIT_CODE)
}

/// The exit code of an emergency exit.
pub const EMERGENCY_EXIT_CODE: i32 = 3;
