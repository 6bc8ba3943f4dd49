//! The last line of defence when a master goes away without fmi2Terminate or
//! fmi2FreeInstance: a process that calls exit() (the runner's emergency stop, Python at
//! interpreter exit, a master that dlcloses the binary with an instance alive) runs this
//! library's unload hook, which writes ESTOP on every rig link still open. Only a kill that
//! runs no code (SIGKILL, a crash) is left to the rig's own watchdog.
//!
//! Written by hand (no crate does this): the hook runs while the process exits, possibly on
//! another thread than the one stepping the rig, so it takes no lock; the open links are a
//! fixed table of atomics.

use std::io::Write;
use std::mem::ManuallyDrop;
use std::os::fd::{FromRawFd, RawFd};
use std::sync::atomic::{AtomicI64, Ordering};

use crate::protocol::{self, flags, Frame};

/// Open links at most (a master with more rigs than this is not protected past it).
const SLOTS: usize = 16;
const EMPTY: i64 = -1;

/// Each slot: a duplicated descriptor of an open link (low 32 bits) and its off pulse.
static LIVE: [AtomicI64; SLOTS] = [const { AtomicI64::new(EMPTY) }; SLOTS];

/// An open link's place in the table; dropping it takes the link out (before its
/// descriptor is closed: keep the guard declared before the port it guards).
#[derive(Debug)]
pub struct Guard {
    slot: Option<usize>,
}

/// Registers the descriptor `fd` (kept open by the caller as long as the guard lives), whose
/// rig's off pulse is `off`.
pub fn register(fd: RawFd, off: u16) -> Guard {
    let Ok(fd) = u32::try_from(fd) else { return Guard { slot: None } };
    let value = i64::from(fd) | (i64::from(off) << 32);
    let slot = LIVE.iter().position(|s| s.compare_exchange(EMPTY, value, Ordering::SeqCst, Ordering::SeqCst).is_ok());
    Guard { slot }
}

impl Drop for Guard {
    fn drop(&mut self) {
        if let Some(i) = self.slot {
            LIVE[i].store(EMPTY, Ordering::SeqCst);
        }
    }
}

/// Writes ESTOP three times on every registered link.
pub fn estop_all() -> usize {
    let mut sent = 0;
    for slot in &LIVE {
        let v = slot.load(Ordering::SeqCst);
        if v == EMPTY {
            continue;
        }
        let fd = (v & 0xFFFF_FFFF) as RawFd;
        let off = ((v >> 32) & 0xFFFF) as u16;
        let frame =
            Frame::Cmd(protocol::Cmd { seq: 0xFFFE, flags: flags::ESTOP, pulse_a_us: off, pulse_b_us: off }).encode();
        // SAFETY: `fd` is a descriptor the link keeps open while it is registered; the File is
        // never dropped (ManuallyDrop), so the descriptor stays the link's.
        let mut port = ManuallyDrop::new(unsafe { std::fs::File::from_raw_fd(fd) });
        for _ in 0..3 {
            if port.write_all(&frame).is_ok() {
                sent += 1;
            }
        }
        // Onto the wire before the process goes on to exit: the last close of a tty may drop
        // what is still queued (a pseudo-terminal's does).
        let _ = rustix::termios::tcdrain(&*port);
    }
    sent
}

extern "C" fn on_unload() {
    let _ = estop_all();
}

// Runs at exit() and at dlclose of the binary (ELF .fini_array), on whichever thread exits.
#[used]
#[link_section = ".fini_array"]
static ON_UNLOAD: extern "C" fn() = on_unload;
