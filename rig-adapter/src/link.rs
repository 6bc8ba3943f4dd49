//! The serial link: the port, a reader thread that keeps the latest telemetry, and the
//! writes of commands. Dropping the link sends STOP, joins the thread and closes the port.

use std::io::{ErrorKind, Read, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use serialport::{ClearBuffer, SerialPort, TTYPort};

use crate::protocol::{flags, Cmd, Deframer, Frame, HelloAck, Tlm};

/// What the reader thread has seen.
#[derive(Debug, Default, Clone)]
pub struct LinkState {
    /// The latest telemetry and when it arrived.
    pub latest: Option<(Tlm, Instant)>,
    /// The previous telemetry (for rates).
    pub previous: Option<(Tlm, Instant)>,
    /// HELLO_ACKs received, newest last (an unsolicited one means the rig reset).
    pub acks: Vec<HelloAck>,
    /// Frames that failed COBS, CRC or the length check.
    pub bad_frames: u64,
    /// Bad frames since the last good one.
    pub consecutive_bad: u32,
    /// Telemetry frames missing from the seq sequence.
    pub lost_frames: u64,
    /// The port failed (unplugged): the error text.
    pub broken: Option<String>,
    /// When each CMD seq was sent, for the round trip of its ack.
    pub last_rtt: Option<Duration>,
}

/// What a step needs of the link state, copied without allocating.
#[derive(Debug, Clone, Copy, Default)]
pub struct LinkSummary {
    /// The latest telemetry and when it arrived.
    pub latest: Option<(Tlm, Instant)>,
    /// HELLO_ACKs received.
    pub acks: usize,
    /// Frames that failed COBS, CRC or the length check.
    pub bad_frames: u64,
    /// Bad frames since the last good one.
    pub consecutive_bad: u32,
    /// Whether the port failed (the text is in `state().broken`).
    pub broken: bool,
    /// The last command round trip.
    pub last_rtt: Option<Duration>,
    /// Telemetry frames missing from the seq sequence (lost on the line or dropped by the rig).
    pub lost_frames: u64,
}

/// A port a link left open, when the master asked (`keep_ports_open`), for the next link of the
/// same path and baud (the next instance of a sitting: the rest monitor, the next run), so
/// that reopening does not reset the Uno (its
/// DTR reset on open, `host_line`): the rig was stopped and disarmed when it was parked, and its
/// watchdog latches while nobody sends; the next HELLO clears that. A link of another port, or
/// one after `PARK_FOR`, closes it.
struct Parked {
    path: String,
    baud: u32,
    port: TTYPort,
    since: Instant,
}

static PARKED: Mutex<Option<Parked>> = Mutex::new(None);
/// Whether a link that ends parks its port: only when the master asked for it
/// (`rigAdapterKeepPortOpen`), since a parked port stays open, and exclusive, in the master's
/// process (another program, the Arduino IDE flashing, cannot open it meanwhile).
static KEEP_OPEN: AtomicBool = AtomicBool::new(false);

/// Parks the port of every link that ends from now on (`keep`), or stops parking and closes
/// the parked port.
pub fn keep_ports_open(keep: bool) {
    KEEP_OPEN.store(keep, Ordering::SeqCst);
    if !keep {
        if let Ok(mut slot) = PARKED.lock() {
            // The rig was stopped and disarmed when its port was parked: closing is all.
            slot.take();
        }
    }
}
/// How long a parked port waits for the next link.
const PARK_FOR: Duration = Duration::from_secs(600);

/// The parked port of `path` at `baud`, if any (another one is closed).
fn unpark(path: &str, baud: u32) -> Option<TTYPort> {
    let mut slot = PARKED.lock().ok()?;
    let p = slot.take()?;
    (p.path == path && p.baud == baud && p.since.elapsed() < PARK_FOR).then_some(p.port)
}

/// An open link to the rig.
pub struct Link {
    /// The port (taken out only when the link ends, to be parked).
    writer: TTYPort,
    path: String,
    baud: u32,
    /// The encoded frame being sent, reused so that a command allocates nothing.
    out: Vec<u8>,
    state: Arc<Mutex<LinkState>>,
    sent: Arc<Mutex<Vec<(u16, Instant)>>>,
    stop: Arc<AtomicBool>,
    /// Set by `clear_input`, done and cleared by the reader thread.
    flush: Arc<AtomicBool>,
    reader: Option<JoinHandle<()>>,
    seq: u16,
    /// The off pulse, for STOP frames.
    pub off_pulse: u16,
    /// What went out to stop the rig: the record a master reads back.
    pub sent_stops: SentStops,
}

/// The stop frames a link wrote (STOP: disarm with both pulses off; ESTOP: latched until the
/// next HELLO).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SentStops {
    /// STOP frames written.
    pub stop: u32,
    /// ESTOP frames written.
    pub estop: u32,
}

/// The error a failed open gives: path, OS error, available ports, hints.
pub fn open_error(path: &str, e: &serialport::Error) -> String {
    let ports: Vec<String> = crate::port_choice::system_ports().into_iter().map(|c| c.path).collect();
    format!(
        "cannot open the rig port '{path}': {e}. Available ports: [{}]. Hints: \
         is the rig plugged in and the path right (a udev symlink keyed on the serial number is safest)? \
         Is your user in the 'dialout' group? Is ModemManager or another program holding the port?",
        ports.join(", ")
    )
}

impl Link {
    /// Opens `path` at `baud` with exclusive access.
    pub fn open(path: &str, baud: u32) -> Result<Link, String> {
        let port = match unpark(path, baud) {
            Some(p) => p,
            None => {
                let mut p = serialport::new(path, baud)
                    .timeout(Duration::from_millis(5))
                    .open_native()
                    .map_err(|e| open_error(path, &e))?;
                p.set_exclusive(true).map_err(|e| open_error(path, &e))?;
                p
            }
        };
        // Closing with HUPCL drops DTR, and the next open resets the Uno: keep DTR up, so only
        // the first open of a sitting costs the bootloader's 1-2 s (which HELLO's retries wait).
        let _ = crate::host_line::keep_dtr_on_close(&port);
        let reader_port = port.try_clone_native().map_err(|e| format!("cannot clone the port handle: {e}"))?;
        let state = Arc::new(Mutex::new(LinkState::default()));
        let sent = Arc::new(Mutex::new(Vec::with_capacity(65)));
        let stop = Arc::new(AtomicBool::new(false));
        let flush = Arc::new(AtomicBool::new(false));
        let reader = {
            let shared = Shared { state: state.clone(), sent: sent.clone(), stop: stop.clone(), flush: flush.clone() };
            std::thread::Builder::new()
                .name("rig-reader".into())
                .spawn(move || read_loop(reader_port, shared))
                .map_err(|e| format!("cannot start the reader thread: {e}"))?
        };
        let out = Vec::with_capacity(crate::protocol::MAX_RAW + 4);
        Ok(Link {
            writer: port,
            path: path.to_string(),
            baud,
            out,
            state,
            sent,
            stop,
            flush,
            reader: Some(reader),
            seq: 0,
            off_pulse: 1000,
            sent_stops: SentStops::default(),
        })
    }

    /// A copy of what the reader has seen.
    pub fn state(&self) -> LinkState {
        self.state.lock().map(|s| s.clone()).unwrap_or_default()
    }

    /// What a step checks, without copying the lists.
    pub fn summary(&self) -> LinkSummary {
        self.state
            .lock()
            .map(|s| LinkSummary {
                latest: s.latest,
                acks: s.acks.len(),
                bad_frames: s.bad_frames,
                consecutive_bad: s.consecutive_bad,
                broken: s.broken.is_some(),
                last_rtt: s.last_rtt,
                lost_frames: s.lost_frames,
            })
            .unwrap_or_default()
    }

    /// Forgets everything received so far and flushes the OS input buffer.
    ///
    /// The reader thread does the flush between two of its reads: a flush from this thread
    /// could empty the queue after the reader's poll saw data and before its read, and that
    /// read would then block until the next byte, for ever if none comes (a test hung so).
    pub fn clear_input(&mut self) {
        self.flush.store(true, Ordering::SeqCst);
        let until = Instant::now() + Duration::from_millis(500);
        let reading = |l: &Link| l.reader.as_ref().is_some_and(|h| !h.is_finished());
        while self.flush.load(Ordering::SeqCst) && reading(self) && Instant::now() < until {
            std::thread::sleep(Duration::from_millis(1));
        }
        if self.flush.swap(false, Ordering::SeqCst) {
            // No reader to race with (it has stopped): flush here.
            clear(&self.writer, &self.state);
        }
    }

    /// The next sequence number.
    pub fn next_seq(&mut self) -> u16 {
        self.seq = self.seq.wrapping_add(1);
        self.seq
    }

    /// Writes a frame; an error means the port is gone.
    pub fn send(&mut self, frame: &Frame) -> Result<(), String> {
        if let Frame::Cmd(c) = frame {
            if let Ok(mut s) = self.sent.lock() {
                s.push((c.seq, Instant::now()));
                if s.len() > 64 {
                    s.remove(0);
                }
            }
        }
        frame.encode_into(&mut self.out);
        self.writer.write_all(&self.out).map_err(|e| format!("write to the rig failed: {e}"))
    }

    /// Sends a command with the given flags and pulses.
    pub fn command(&mut self, flags_: u8, pulse_a_us: u16, pulse_b_us: u16) -> Result<u16, String> {
        let seq = self.next_seq();
        self.send(&Frame::Cmd(Cmd { seq, flags: flags_, pulse_a_us, pulse_b_us }))?;
        if flags_ & flags::ESTOP != 0 {
            self.sent_stops.estop += 1;
        }
        Ok(seq)
    }

    /// STOP: disarm with both pulses off, three times, then drain the output.
    pub fn stop(&mut self) -> Result<(), String> {
        let mut result = Ok(());
        for _ in 0..3 {
            match self.command(0, self.off_pulse, self.off_pulse) {
                Ok(_) => self.sent_stops.stop += 1,
                Err(e) => result = Err(e),
            }
        }
        let _ = self.writer.flush();
        result
    }

    /// STOP, wait up to `wait` for telemetry that shows the motors disarmed and acknowledges
    /// a command sent with or after the STOP (older telemetry proves nothing).
    pub fn stop_and_verify(&mut self, wait: Duration) -> Result<bool, String> {
        let first_stop = self.seq.wrapping_add(1);
        self.stop()?;
        let until = Instant::now() + wait;
        while Instant::now() < until {
            if let Some((t, _)) = self.state().latest {
                let acknowledges_stop = t.ack_seq.wrapping_sub(first_stop) as i16 >= 0;
                if acknowledges_stop && t.status & crate::protocol::status::ARMED == 0 {
                    return Ok(true);
                }
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        Ok(false)
    }

    /// A duplicated raw handle that can write a pre-encoded STOP without any lock (panics).
    pub fn emergency_writer(&self) -> Option<TTYPort> {
        self.writer.try_clone_native().ok()
    }

    /// Whether CMD with ARM is acknowledged: `flags` must not set reserved bits.
    pub fn arm_flags() -> u8 {
        flags::ARM
    }
}

impl Drop for Link {
    fn drop(&mut self) {
        let _ = self.stop();
        self.stop.store(true, Ordering::SeqCst);
        if let Some(h) = self.reader.take() {
            let _ = h.join();
        }
        // A port that still works is left open for the next link (a clone of the handle: this
        // one closes with the link).
        let broken = self.state.lock().map_or(true, |s| s.broken.is_some());
        if !broken && KEEP_OPEN.load(Ordering::SeqCst) {
            if let (Ok(port), Ok(mut slot)) = (self.writer.try_clone_native(), PARKED.lock()) {
                *slot = Some(Parked { path: self.path.clone(), baud: self.baud, port, since: Instant::now() });
            }
        }
    }
}

/// What the reader thread shares with the link.
struct Shared {
    state: Arc<Mutex<LinkState>>,
    sent: Arc<Mutex<Vec<(u16, Instant)>>>,
    stop: Arc<AtomicBool>,
    flush: Arc<AtomicBool>,
}

/// Flushes the OS input queue and forgets what was received (the HELLO_ACKs stay).
fn clear(port: &TTYPort, state: &Mutex<LinkState>) {
    let _ = port.clear(ClearBuffer::Input);
    if let Ok(mut s) = state.lock() {
        *s = LinkState { acks: std::mem::take(&mut s.acks), ..Default::default() };
    }
}

fn read_loop(mut port: TTYPort, shared: Shared) {
    let Shared { state, sent, stop, flush } = shared;
    let mut deframer = Deframer::default();
    let mut buf = [0u8; 512];
    while !stop.load(Ordering::SeqCst) {
        if flush.load(Ordering::SeqCst) {
            clear(&port, &state);
            deframer = Deframer::default();
            flush.store(false, Ordering::SeqCst);
        }
        match port.read(&mut buf) {
            Ok(0) => std::thread::sleep(Duration::from_millis(1)),
            Ok(n) => {
                let now = Instant::now();
                let Ok(mut s) = state.lock() else { return };
                deframer.push(&buf[..n], |r| match r {
                    Ok(Frame::Tlm(t)) => {
                        s.consecutive_bad = 0;
                        if let Some((prev, _)) = s.latest {
                            let gap = t.seq.wrapping_sub(prev.seq);
                            if gap > 1 && gap < 0x8000 {
                                s.lost_frames += u64::from(gap - 1);
                            }
                        }
                        if let Ok(sent) = sent.lock() {
                            if let Some((_, at)) = sent.iter().rev().find(|(q, _)| *q == t.ack_seq) {
                                s.last_rtt = Some(now.duration_since(*at));
                            }
                        }
                        s.previous = s.latest;
                        s.latest = Some((t, now));
                    }
                    Ok(Frame::HelloAck(a)) => {
                        s.consecutive_bad = 0;
                        s.acks.push(a);
                    }
                    Ok(_) => s.consecutive_bad = 0,
                    Err(_) => {
                        s.bad_frames += 1;
                        s.consecutive_bad += 1;
                    }
                });
            }
            Err(e) if matches!(e.kind(), ErrorKind::TimedOut | ErrorKind::Interrupted | ErrorKind::WouldBlock) => {}
            Err(e) => {
                if let Ok(mut s) = state.lock() {
                    s.broken = Some(e.to_string());
                }
                return;
            }
        }
    }
}
