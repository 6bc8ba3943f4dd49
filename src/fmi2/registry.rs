//! Live handles of this binary: instances and FMU states. A handle that is not live (freed
//! twice, used after free, from another FMU, or garbage) is refused without being read, so
//! misuse by a master cannot turn into a use-after-free (FMI-EXPORT.md item 12 and issue 6).
//!
//! This is the library's only global: addresses, never model state.

use std::sync::RwLock;

// Every FMI call checks its handle here: FxHash of an address costs a multiply, where the
// default SipHash cost about 100 instructions per call (callgrind).
use rustc_hash::FxHashMap as HashMap;

/// What a handle points to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// An fmi2Component.
    Instance,
    /// An fmi2FMUstate.
    State,
}

static LIVE: RwLock<Option<HashMap<usize, Kind>>> = RwLock::new(None);

/// Records a new handle.
pub fn register(addr: usize, kind: Kind) {
    let mut live = LIVE.write().unwrap_or_else(|e| e.into_inner());
    live.get_or_insert_with(HashMap::default).insert(addr, kind);
}

/// Forgets a handle; false if it was not live with that kind.
pub fn unregister(addr: usize, kind: Kind) -> bool {
    let mut live = LIVE.write().unwrap_or_else(|e| e.into_inner());
    match live.as_mut() {
        Some(m) if m.get(&addr) == Some(&kind) => {
            m.remove(&addr);
            if m.is_empty() {
                // Release the map with the last handle, so that unloading the binary (masters
                // dlclose it) strands no memory.
                *live = None;
            }
            true
        }
        _ => false,
    }
}

/// Whether `addr` is a live handle of that kind.
pub fn is_live(addr: usize, kind: Kind) -> bool {
    let live = LIVE.read().unwrap_or_else(|e| e.into_inner());
    live.as_ref().is_some_and(|m| m.get(&addr) == Some(&kind))
}
