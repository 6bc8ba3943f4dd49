//! Three functions RigAdapter.so exports beside the FMI ones, for a master that can act on a
//! stop request while an FMI call is still waiting on the rig (FMI 2.0 and 3.0 forbid a second
//! call on an instance during fmi2DoStep, and the first step waits `arm_delay` for the ESCs),
//! and for one that runs several instances on one rig in a row:
//!
//! - `rigAdapterCancelArming()`: every wait before the rig runs (the handshake, the zero
//!   capture, the arming in the first step) ends within one heartbeat (10 ms): STOP, and the
//!   call that waited returns fmi2Error, "cancelled by the master";
//! - `rigAdapterEmergencyStop()`: writes ESTOP three times on every open rig link now, and
//!   returns the frames written (the unload hook does it again as the process exits);
//! - `rigAdapterKeepPortOpen(int keep)`: with keep != 0, an instance that ends leaves its port
//!   open for the next instance on the same port and baud, so that reopening does not reset
//!   an Uno (DTR); with 0 (the default) every instance closes its port, and a port left open
//!   is closed now.
//!
//! The first two are safe from any thread (a signal handler's thread, a terminal's key loop): they
//! take no lock. A master that knows nothing of them gets the FMI behaviour: the arming ends,
//! then its fmi2Terminate stops the rig. The cancel holds for the rest of the process.

use std::sync::atomic::{AtomicBool, Ordering};

static CANCELLED: AtomicBool = AtomicBool::new(false);

/// Whether the master cancelled the waits before the rig runs.
pub fn cancelled() -> bool {
    CANCELLED.load(Ordering::SeqCst)
}

/// Cancels every wait before the rig runs, in every instance of this process.
#[no_mangle]
pub extern "C" fn rigAdapterCancelArming() {
    CANCELLED.store(true, Ordering::SeqCst);
}

/// Writes ESTOP on every open rig link at once; the frames written.
#[no_mangle]
pub extern "C" fn rigAdapterEmergencyStop() -> usize {
    crate::exit_guard::estop_all()
}

/// Leaves the port of every instance that ends open for the next one on the same port
/// (`keep` != 0), or closes every port left open and stops doing so (0, the default).
#[no_mangle]
pub extern "C" fn rigAdapterKeepPortOpen(keep: std::os::raw::c_int) {
    crate::link::keep_ports_open(keep != 0);
}
