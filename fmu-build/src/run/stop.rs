//! Stopping a run on demand. SIGINT, SIGTERM and SIGHUP (and the live view's stop key) ask
//! the master to stop at the next communication point: it stops stepping, terminates every
//! instance (RigAdapter sends STOP and verifies it), writes what was recorded and exits
//! with the stopped status. A request while a rig is arming cancels the arming within one
//! heartbeat (RigAdapter's `rigAdapterCancelArming`). A second request while instances are
//! live, or the emergency key, is an emergency: the process exits at once, after RigAdapter
//! wrote ESTOP on every open rig link (`rigAdapterEmergencyStop`, and its unload hook again
//! as the process exits). A second request once nothing is live (the outputs being written)
//! stops nothing more and says so.

use std::path::PathBuf;
use std::sync::atomic::{AtomicU8, AtomicUsize, Ordering};
use std::sync::Mutex;

/// Why a run was asked to stop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Request {
    /// A signal, by name.
    Signal(&'static str),
    /// The live view's stop key.
    Key,
    /// The live view's emergency-stop key.
    EmergencyKey,
}

impl Request {
    /// "SIGINT", "the stop key (s)", "the emergency-stop key (e)".
    pub fn name(self) -> &'static str {
        match self {
            Request::Signal(s) => s,
            Request::Key => "the stop key (s)",
            Request::EmergencyKey => "the emergency-stop key (e)",
        }
    }

    /// The record's word: "SIGINT", "key", "emergency key".
    pub fn word(self) -> &'static str {
        match self {
            Request::Signal(s) => s,
            Request::Key => "key",
            Request::EmergencyKey => "emergency key",
        }
    }
}

/// Where the suite is, which decides what a second request does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Phase {
    /// Nothing is live yet (or any more): opening the FMUs, writing the outputs.
    Idle = 0,
    /// Instances are live: initialising, arming, stepping, waiting for rest.
    Live = 1,
    /// Every instance is terminated and freed; the outputs are being written.
    Writing = 2,
}

const NONE: u8 = 0;
const SIGNALS: [(i32, &str); 3] = [
    (signal_hook::consts::SIGINT, "SIGINT"),
    (signal_hook::consts::SIGTERM, "SIGTERM"),
    (signal_hook::consts::SIGHUP, "SIGHUP"),
];
/// The keys' codes beside the signals' indices + 1.
const KEY: u8 = 9;
const EMERGENCY_KEY: u8 = 10;

static REQUESTED: AtomicU8 = AtomicU8::new(NONE);
static PHASE: AtomicU8 = AtomicU8::new(Phase::Idle as u8);
/// The communication point the master is at (steps completed), for the messages.
static STEP: AtomicUsize = AtomicUsize::new(0);
/// What restores the terminal before an emergency exit (the live view's raw mode).
static ON_EMERGENCY: Mutex<Option<fn()>> = Mutex::new(None);
/// Where the running suite's rows are (its staging folder), for the emergency exit's message.
static ROWS_IN: Mutex<Option<PathBuf>> = Mutex::new(None);
/// The rig adapter's hooks: cancel an arming, write ESTOP on every open link (frames written).
static RIG_HOOKS: Mutex<Option<RigHooks>> = Mutex::new(None);

/// The rig adapter's extension functions (`run::rig_hooks`).
#[derive(Debug, Clone, Copy)]
pub struct RigHooks {
    /// Cancels a wait before the rig runs (the arming in the first step).
    pub cancel: fn(),
    /// Writes ESTOP on every open rig link; returns the frames written.
    pub emergency: fn() -> usize,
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

/// Where the suite is now.
pub fn set_phase(p: Phase) {
    PHASE.store(p as u8, Ordering::SeqCst);
}

fn phase() -> Phase {
    match PHASE.load(Ordering::SeqCst) {
        1 => Phase::Live,
        2 => Phase::Writing,
        _ => Phase::Idle,
    }
}

/// The master completed `k` steps of the current run.
#[inline]
pub fn at_step(k: usize) {
    STEP.store(k, Ordering::Relaxed);
}

/// Registers the rig adapter's hooks (None when no rig runs).
pub fn rig_hooks(h: Option<RigHooks>) {
    if let Ok(mut g) = RIG_HOOKS.lock() {
        *g = h;
    }
}

fn hooks() -> Option<RigHooks> {
    RIG_HOOKS.try_lock().ok().and_then(|g| *g)
}

/// A stop request: the first stops the run gracefully (and cancels a rig's arming), a second
/// while instances are live is an emergency; the emergency key always is.
fn request(code: u8) {
    let by = describe(code);
    if code == EMERGENCY_KEY {
        let _ = REQUESTED.compare_exchange(NONE, code, Ordering::SeqCst, Ordering::SeqCst);
        return second(by, None);
    }
    match REQUESTED.compare_exchange(NONE, code, Ordering::SeqCst, Ordering::SeqCst) {
        Ok(_) => {
            if let Some(h) = hooks() {
                (h.cancel)();
            }
        }
        Err(first) => second(by, Some(describe(first))),
    }
}

/// A second request (or the emergency key): an emergency while anything is live.
fn second(by: Request, first: Option<Request>) {
    match phase() {
        Phase::Live => emergency_exit(by, first),
        p => super::console::err(&format!(
            "fmu-build: {} by {} {}: nothing is running any more, the outputs are written as planned",
            if first.is_some() { "a second stop request" } else { "the emergency stop" },
            by.name(),
            if p == Phase::Writing { "while the outputs are being written" } else { "before anything ran" }
        )),
    }
}

fn describe(code: u8) -> Request {
    match code {
        KEY => Request::Key,
        EMERGENCY_KEY => Request::EmergencyKey,
        c => SIGNALS.get(usize::from(c).saturating_sub(1)).map_or(Request::Key, |s| Request::Signal(s.1)),
    }
}

/// The live view's stop key.
pub fn request_by_key() {
    request(KEY);
}

/// The live view's emergency-stop key.
pub fn emergency_by_key() {
    request(EMERGENCY_KEY);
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

/// Registers where the rows of the running suite are written (None once it has committed).
pub fn rows_in(dir: Option<PathBuf>) {
    if let Ok(mut g) = ROWS_IN.lock() {
        *g = dir;
    }
}

/// Exits at once, after the rig adapter wrote ESTOP on every open rig link (and its unload
/// hook writes it again as the process exits), saying what went out and where the rows are.
fn emergency_exit(by: Request, first: Option<Request>) -> ! {
    let estop = hooks().map(|h| (h.emergency)());
    if let Some(f) = ON_EMERGENCY.try_lock().ok().and_then(|g| *g) {
        f();
    }
    let rows = ROWS_IN.try_lock().ok().and_then(|g| g.clone());
    let why = match first {
        Some(f) => format!("{} after {}", by.name(), f.name()),
        None => by.name().to_string(),
    };
    let rig = match estop {
        Some(0) => "no rig link was open, so no ESTOP went out".to_string(),
        Some(n) => format!("RigAdapter wrote ESTOP {n} times on the open rig link(s) (latched until the next HELLO)"),
        None => "no rig in this run".to_string(),
    };
    let kept = rows.map_or_else(
        || "the rows written so far are kept".to_string(),
        |d| {
            let out = d.parent().map_or_else(|| d.display().to_string(), |p| p.display().to_string());
            format!("the rows written so far are in {} (`fmu-build report {out}` summarises them)", d.display())
        },
    );
    super::console::err(&format!(
        "fmu-build: emergency stop by {why} at step {} of the current run: {rig}; exiting without writing the \
         outputs: {kept}",
        STEP.load(Ordering::Relaxed)
    ));
    std::process::exit(EMERGENCY_EXIT_CODE)
}

/// The exit code of an emergency exit.
pub const EMERGENCY_EXIT_CODE: i32 = 3;
/// The exit code of a suite stopped by a request (its outputs written).
pub const STOPPED_EXIT_CODE: i32 = 4;
/// The exit code of a suite that completed on a degraded rig link.
pub const DEGRADED_EXIT_CODE: i32 = 5;
