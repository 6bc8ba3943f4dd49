//! The Arduino Uno's reset on open, as the rig's stand-ins (the emulator, rig-sim) imitate it
//! on their pseudo-terminal. On the real board the USB bridge's DTR line pulses RESET: opening
//! the port asserts DTR, and closing it drops DTR again while the tty's HUPCL flag is set (the
//! default of /dev/ttyACM*), so every open resets the board; its bootloader then listens for
//! 1-2 s, and what the host sends meanwhile is lost, before the sketch starts. The stand-ins
//! reset at every open, as a stock /dev/ttyACM does (a pseudo-terminal's termios starts over at
//! each open, so a host's HUPCL cannot carry over a close there): RigAdapter keeps its port open
//! between the instances of a sitting (`link`'s parked port), so only the first open resets the
//! board, and clears HUPCL, which on a real port keeps DTR up across a close as well.
//!
//! A pseudo-terminal has no DTR: the master side sees the host's open and close as POLLHUP
//! clearing and returning (Linux reports POLLHUP on a master whose slave nobody holds).

use std::os::fd::{AsRawFd, BorrowedFd};
use std::time::{Duration, Instant};

use rustix::event::{poll, PollFd, PollFlags, Timespec};
use rustix::termios::{tcgetattr, tcsetattr, ControlModes, OptionalActions};

/// What a host did to the line since the last look.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineEvent {
    /// A host opened the port: the board resets, and its bootloader listens until the given
    /// instant (bytes either way are lost until then); None without a reset on open.
    Opened {
        /// When the sketch starts, if the open reset the board.
        boot_until: Option<Instant>,
    },
    /// The host closed the port.
    Closed,
}

/// The host side of a pseudo-terminal seen as an Uno's USB line.
#[derive(Debug)]
pub struct HostLine {
    boot: Duration,
    open: bool,
}

/// The descriptor of an open port, borrowed for a call (serialport's TTYPort has only a raw
/// descriptor).
fn borrow(port: &impl AsRawFd) -> BorrowedFd<'_> {
    // SAFETY: the descriptor belongs to `port`, which outlives the borrow (its lifetime).
    unsafe { BorrowedFd::borrow_raw(port.as_raw_fd()) }
}

impl HostLine {
    /// A line whose board boots for `boot` after each open (0: no reset on open).
    pub fn new(boot: Duration) -> HostLine {
        HostLine { boot, open: false }
    }

    /// Whether a host holds the port.
    pub fn is_open(&self) -> bool {
        self.open
    }

    /// Looks at the line through its master (one poll, no wait).
    pub fn look(&mut self, master: &impl AsRawFd) -> Option<LineEvent> {
        let fd = borrow(master);
        let mut fds = [PollFd::new(&fd, PollFlags::empty())];
        let hung = poll(&mut fds, Some(&Timespec { tv_sec: 0, tv_nsec: 0 }))
            .map(|_| fds[0].revents().contains(PollFlags::HUP))
            .unwrap_or(false);
        match (self.open, hung) {
            (false, false) => {
                self.open = true;
                let boot_until = (!self.boot.is_zero()).then(|| Instant::now() + self.boot);
                Some(LineEvent::Opened { boot_until })
            }
            (true, true) => {
                self.open = false;
                Some(LineEvent::Closed)
            }
            _ => None,
        }
    }
}

/// Reads what a host sent through the master, waiting up to `timeout` (TimedOut if nothing
/// came). serialport's read answers POLLHUP with BrokenPipe before it reads, which loses the
/// bytes a host wrote just before it closed (an emergency's ESTOP frames as the process exits);
/// a pseudo-terminal keeps them readable after the close, and a real USB link delivers them,
/// so they are read here whenever POLLIN is up, HUP or not.
pub fn read_master(master: &impl AsRawFd, buf: &mut [u8], timeout: Duration) -> std::io::Result<usize> {
    use std::io::{Error, ErrorKind};
    let fd = borrow(master);
    let mut fds = [PollFd::new(&fd, PollFlags::IN)];
    let wait = Timespec {
        tv_sec: i64::try_from(timeout.as_secs()).unwrap_or(i64::MAX),
        tv_nsec: i64::from(timeout.subsec_nanos()),
    };
    let ready = poll(&mut fds, Some(&wait)).map_err(Error::from)?;
    let events = fds[0].revents();
    if events.contains(PollFlags::IN) {
        return rustix::io::read(fd, buf).map_err(Error::from);
    }
    if ready == 0 {
        return Err(ErrorKind::TimedOut.into());
    }
    Err(Error::new(ErrorKind::BrokenPipe, "no host holds the port"))
}

/// Clears HUPCL on a port the host opened, so that closing it keeps DTR up and the next open
/// does not reset a real Uno (a pseudo-terminal ignores it).
pub fn keep_dtr_on_close(port: &impl AsRawFd) -> Result<(), String> {
    let fd = borrow(port);
    let mut t = tcgetattr(fd).map_err(|e| format!("cannot read the port's settings: {e}"))?;
    if t.control_modes.contains(ControlModes::HUPCL) {
        t.control_modes.remove(ControlModes::HUPCL);
        tcsetattr(fd, OptionalActions::Now, &t).map_err(|e| format!("cannot clear HUPCL: {e}"))?;
    }
    Ok(())
}
