//! RigAdapter's extension functions (`rig_adapter::extension`), looked up in the binary the
//! run loaded, so that a stop request cancels a rig's arming at once, an emergency exit knows
//! how many ESTOP frames went out, and a sitting's instances share one open port (an Uno
//! resets once, at the sitting's first open). dlopen of the path the importer loaded returns
//! the same library (its handle counted once more), so these act on the very instances the
//! run steps.

use std::sync::OnceLock;

use libloading::Library;

use crate::master::Archive;

type Cancel = unsafe extern "C" fn();
type Emergency = unsafe extern "C" fn() -> usize;
type KeepOpen = unsafe extern "C" fn(std::os::raw::c_int);

/// The library and its functions, for the process's lifetime.
struct Hooks {
    _lib: Library,
    cancel: Cancel,
    emergency: Emergency,
    keep_open: Option<KeepOpen>,
}

static HOOKS: OnceLock<Option<Hooks>> = OnceLock::new();

fn call_cancel() {
    if let Some(Some(h)) = HOOKS.get() {
        // SAFETY: `rigAdapterCancelArming` of the loaded RigAdapter binary: no arguments, takes
        // no lock, safe from any thread.
        unsafe { (h.cancel)() }
    }
}

fn call_emergency() -> usize {
    match HOOKS.get() {
        // SAFETY: `rigAdapterEmergencyStop`, as above; returns the frames written.
        Some(Some(h)) => unsafe { (h.emergency)() },
        _ => 0,
    }
}

/// Registers the hooks of the rig adapter `rig` with `stop` (a binary without them: none).
pub fn install(rig: &Archive) {
    let hooks = HOOKS.get_or_init(|| {
        // SAFETY: the binary the run already loaded (its initialisers ran then).
        let lib = unsafe { Library::new(rig.binary()) }.ok()?;
        // SAFETY: the signatures `rig_adapter::extension` exports.
        let cancel = unsafe { lib.get::<Cancel>(b"rigAdapterCancelArming\0") }.ok().map(|s| *s)?;
        // SAFETY: as above.
        let emergency = unsafe { lib.get::<Emergency>(b"rigAdapterEmergencyStop\0") }.ok().map(|s| *s)?;
        // SAFETY: as above.
        let keep_open = unsafe { lib.get::<KeepOpen>(b"rigAdapterKeepPortOpen\0") }.ok().map(|s| *s);
        Some(Hooks { _lib: lib, cancel, emergency, keep_open })
    });
    if hooks.is_some() {
        super::stop::rig_hooks(Some(super::stop::RigHooks { cancel: call_cancel, emergency: call_emergency }));
    }
    keep_port_open(true);
}

/// Whether the instances of the sitting leave their port open for the next one (the rest
/// monitor, the next run); `false` closes a port left open (the sitting is over).
pub fn keep_port_open(keep: bool) {
    if let Some(Some(Hooks { keep_open: Some(f), .. })) = HOOKS.get() {
        // SAFETY: `rigAdapterKeepPortOpen` of the loaded binary: one int, takes its own lock.
        unsafe { f(std::os::raw::c_int::from(keep)) }
    }
}
