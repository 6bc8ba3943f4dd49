//! What the simulated-firmware tests share: the firmware ELF (built with avr-gcc), a rig-sim
//! process, a scripted host on a pseudo-terminal, and the trace's events.
#![allow(dead_code)] // each test binary uses its part

use std::io::{BufRead, BufReader, ErrorKind, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};

use rig_adapter::protocol::{flags, status, Cmd, Deframer, Frame, Hello, HelloAck, Tlm};
use serialport::SerialPort;

/// The firmware ELF, built once per test binary by `firmware/build_avr.sh` (the script the
/// user runs), unmodified; `RIG_FIRMWARE_ELF` names another build (e.g. an older firmware).
pub fn firmware_elf() -> PathBuf {
    static ELF: OnceLock<PathBuf> = OnceLock::new();
    ELF.get_or_init(|| {
        if let Some(p) = std::env::var_os("RIG_FIRMWARE_ELF") {
            return PathBuf::from(p);
        }
        let dir = std::env::temp_dir().join(format!("rig-fw-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../firmware/build_avr.sh");
        let out = Command::new("bash").arg(&script).arg(&dir).output().expect("bash to run build_avr.sh");
        assert!(
            out.status.success(),
            "build_avr.sh failed (avr-gcc and avr-libc installed? tests/run.sh installs them): {}",
            String::from_utf8_lossy(&out.stderr)
        );
        dir.join("rig_firmware.elf")
    })
    .clone()
}

/// A running rig-sim with its pseudo-terminal path and trace file.
pub struct RigSim {
    child: Child,
    /// The device path the host opens.
    pub path: String,
    /// The trace file.
    pub trace: PathBuf,
    /// The report file.
    pub report: PathBuf,
}

impl RigSim {
    /// Starts rig-sim on the firmware ELF with extra arguments. The board does not reset when
    /// the host opens the port (`--boot-on-open-ms 0`, unless `extra` says otherwise): these
    /// tests hold the firmware's own timing from its first open, and the Uno's reset on open
    /// (the bootloader's 1.2 s without pulses) is tests/python/test_uno_reset.py's subject.
    pub fn start(name: &str, extra: &[&str]) -> RigSim {
        let boot: &[&str] = if extra.contains(&"--boot-on-open-ms") { &[] } else { &["--boot-on-open-ms", "0"] };
        let dir = std::env::temp_dir().join(format!("rig-sim-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let (trace, report) = (dir.join("trace.txt"), dir.join("report.json"));
        let mut child = Command::new(env!("CARGO_BIN_EXE_rig-sim"))
            .arg("--elf")
            .arg(firmware_elf())
            .arg("--trace")
            .arg(&trace)
            .arg("--report")
            .arg(&report)
            .args(boot)
            .args(extra)
            .stdout(Stdio::piped())
            .spawn()
            .expect("start rig-sim");
        let mut line = String::new();
        BufReader::new(child.stdout.take().expect("stdout")).read_line(&mut line).expect("rig-sim's first line");
        let path = line.trim().to_string();
        assert!(path.starts_with("/dev/"), "rig-sim printed {path:?} (was it built with simavr?)");
        RigSim { child, path, trace, report }
    }

    /// Stops rig-sim: SIGTERM if it is still running after `wait` (it ends at its next slice
    /// with the trace flushed), SIGKILL only if it has not exited 10 s later.
    pub fn finish(mut self, wait: Duration) -> Vec<Event> {
        let exited = |c: &mut Child, within: Duration| {
            let until = Instant::now() + within;
            loop {
                if let Ok(Some(_)) = c.try_wait() {
                    return true;
                }
                if Instant::now() >= until {
                    return false;
                }
                std::thread::sleep(Duration::from_millis(20));
            }
        };
        if !exited(&mut self.child, wait) {
            let _ = Command::new("kill").arg("-TERM").arg(self.child.id().to_string()).status();
            if !exited(&mut self.child, Duration::from_secs(10)) {
                let _ = self.child.kill();
            }
        }
        let _ = self.child.wait();
        read_trace(&self.trace)
    }
}

impl Drop for RigSim {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// One line of the trace.
#[derive(Debug, Clone)]
pub struct Event {
    /// Simulated time, s.
    pub t: f64,
    /// "boot", "pulse", "host", "rig", "unplug".
    pub kind: String,
    /// The rest of the line.
    pub detail: String,
}

impl Event {
    /// A `key=value` field of the detail.
    pub fn field(&self, key: &str) -> Option<f64> {
        self.detail.split(' ').find_map(|kv| kv.strip_prefix(key)?.strip_prefix('=')?.parse().ok())
    }
    /// Whether this is a pulse event with both channels at `us`.
    pub fn pulses_at(&self, us: f64) -> bool {
        self.kind == "pulse" && self.field("a") == Some(us) && self.field("b") == Some(us)
    }
}

/// Parses a trace file.
pub fn read_trace(path: &Path) -> Vec<Event> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    text.lines()
        .filter_map(|l| {
            let mut it = l.splitn(3, ' ');
            let cycle: u64 = it.next()?.parse().ok()?;
            let kind = it.next()?.to_string();
            Some(Event { t: cycle as f64 / 16e6, kind, detail: it.next().unwrap_or("").to_string() })
        })
        .collect()
}

/// A scripted host: raw frames out, every frame received in, with arrival times.
pub struct Host {
    port: Box<dyn SerialPort>,
    seq: u16,
    /// Frames received: (when, frame).
    pub received: Arc<Mutex<Vec<(Instant, Frame)>>>,
    stop: Arc<std::sync::atomic::AtomicBool>,
    reader: Option<std::thread::JoinHandle<()>>,
}

impl Host {
    /// Opens the device.
    pub fn open(path: &str) -> Host {
        let port = serialport::new(path, 250_000).timeout(Duration::from_millis(5)).open().expect("open the pty");
        let mut rx = port.try_clone().expect("clone the port");
        let received = Arc::new(Mutex::new(Vec::new()));
        let stop = Arc::new(std::sync::atomic::AtomicBool::new(false));
        let reader = {
            let (received, stop) = (received.clone(), stop.clone());
            std::thread::spawn(move || {
                let mut d = Deframer::default();
                let mut buf = [0u8; 512];
                while !stop.load(std::sync::atomic::Ordering::SeqCst) {
                    match rx.read(&mut buf) {
                        Ok(n) if n > 0 => {
                            let now = Instant::now();
                            let mut r = received.lock().expect("lock");
                            d.push(&buf[..n], |f| {
                                if let Ok(f) = f {
                                    r.push((now, f));
                                }
                            });
                        }
                        Ok(_) => {}
                        Err(e) if e.kind() == ErrorKind::TimedOut => {}
                        Err(_) => std::thread::sleep(Duration::from_millis(2)),
                    }
                }
            })
        };
        // The reader is up before the first frame goes out.
        std::thread::sleep(Duration::from_millis(50));
        Host { port, seq: 0, received, stop, reader: Some(reader) }
    }

    /// Sends raw bytes.
    pub fn raw(&mut self, bytes: &[u8]) {
        self.port.write_all(bytes).expect("write");
    }

    /// Sends a HELLO; `zero` = (angle limit, zero count) for the 1.1 form.
    pub fn hello(&mut self, watchdog_ms: u16, tlm_period_us: u16, zero: Option<(u32, i32)>) -> u16 {
        self.seq = self.seq.wrapping_add(1);
        let f = Frame::Hello(Hello {
            seq: self.seq,
            proto_major: 1,
            proto_minor: 1,
            watchdog_ms,
            tlm_period_us,
            angle_limit_counts: zero.map_or(0, |z| z.0),
            zero_count: zero.map(|z| z.1),
        });
        self.raw(&f.encode());
        self.seq
    }

    /// Sends a HELLO until its HELLO_ACK arrives (RigAdapter resends every 100 ms; here once a
    /// second, since a loaded machine can run simavr slower than real time and a resent HELLO
    /// is a trial of its own in the trace).
    pub fn hello_ack(
        &mut self,
        watchdog_ms: u16,
        tlm_period_us: u16,
        zero: Option<(u32, i32)>,
        max: Duration,
    ) -> Option<HelloAck> {
        let since = Instant::now();
        while since.elapsed() < max {
            let seq = self.hello(watchdog_ms, tlm_period_us, zero);
            if let Some(a) = self.ack(seq, Duration::from_secs(1).min(max)) {
                return Some(a);
            }
        }
        None
    }

    /// One arming trial: a single HELLO (its ack awaited up to 5 s), then off-pulse ARM
    /// commands `gap()` apart until telemetry that reports on them says ARMED, for up to `max`
    /// of wall time. The HELLO's seq, or None when the rig latched a fault instead (a host
    /// paused past the watchdog, which a busy machine does) or did not arm in time.
    pub fn try_arm(
        &mut self,
        watchdog_ms: u16,
        zero: Option<(u32, i32)>,
        max: Duration,
        mut gap: impl FnMut() -> Duration,
    ) -> Option<u16> {
        let hello = self.hello(watchdog_ms, 2000, zero);
        self.ack(hello, Duration::from_secs(5))?;
        let first = self.cmd(ARM, 1000, 1000);
        let since = Instant::now();
        while since.elapsed() < max {
            std::thread::sleep(gap());
            if let Some(t) = self.latest_since(first) {
                if t.status & status::ARMED != 0 {
                    return Some(hello);
                }
                if t.status & (status::FAULT_WDT | status::FAULT_ANGLE | status::FAULT_ESTOP) != 0 {
                    return None;
                }
            }
            self.cmd(ARM, 1000, 1000);
        }
        None
    }

    /// Arms the rig with a 2 ms command period, starting over with a new HELLO (up to five
    /// trials) when a host pause broke a trial; the HELLO's seq of the trial that armed.
    pub fn arm(&mut self, watchdog_ms: u16, zero: Option<(u32, i32)>) -> u16 {
        (0..5)
            .find_map(|_| self.try_arm(watchdog_ms, zero, Duration::from_secs(5), || Duration::from_millis(2)))
            .expect("the rig did not arm in five trials")
    }

    /// Sends one CMD.
    pub fn cmd(&mut self, flags: u8, a: u16, b: u16) -> u16 {
        self.seq = self.seq.wrapping_add(1);
        let f = Frame::Cmd(Cmd { seq: self.seq, flags, pulse_a_us: a, pulse_b_us: b });
        self.raw(&f.encode());
        self.seq
    }

    /// Sends a CMD every 2 ms for `d`.
    pub fn cmds_for(&mut self, d: Duration, flags: u8, a: u16, b: u16) {
        let until = Instant::now() + d;
        while Instant::now() < until {
            self.cmd(flags, a, b);
            std::thread::sleep(Duration::from_millis(2));
        }
    }

    /// Sends commands with the given pulses until telemetry that reports on them shows `bit`
    /// set (or `max`).
    pub fn cmds_until(&mut self, flags: u8, a: u16, b: u16, bit: u8, max: Duration) -> bool {
        let since = Instant::now();
        let first = self.cmd(flags, a, b);
        while since.elapsed() < max {
            std::thread::sleep(Duration::from_millis(2));
            if self.latest_since(first).is_some_and(|t| t.status & bit != 0) {
                return true;
            }
            self.cmd(flags, a, b);
        }
        false
    }

    /// Waits for the HELLO_ACK of `seq`.
    pub fn ack(&self, seq: u16, max: Duration) -> Option<HelloAck> {
        let since = Instant::now();
        while since.elapsed() < max {
            let found = self.received.lock().expect("lock").iter().rev().find_map(|(_, f)| match f {
                Frame::HelloAck(a) if a.seq == seq => Some(*a),
                _ => None,
            });
            if found.is_some() {
                return found;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        None
    }

    /// The newest telemetry.
    pub fn latest(&self) -> Option<Tlm> {
        self.received.lock().expect("lock").iter().rev().find_map(|(_, f)| match f {
            Frame::Tlm(t) => Some(*t),
            _ => None,
        })
    }

    /// The newest telemetry if it reports on command `seq` or a later one: a frame the rig
    /// sent before it handled `seq` says nothing about it, and a loaded host reads frames late.
    pub fn latest_since(&self, seq: u16) -> Option<Tlm> {
        self.latest().filter(|t| t.ack_seq.wrapping_sub(seq) < 0x8000)
    }

    /// Every telemetry frame so far.
    pub fn telemetry(&self) -> Vec<Tlm> {
        self.received
            .lock()
            .expect("lock")
            .iter()
            .filter_map(|(_, f)| match f {
                Frame::Tlm(t) => Some(*t),
                _ => None,
            })
            .collect()
    }
}

impl Drop for Host {
    fn drop(&mut self) {
        self.stop.store(true, std::sync::atomic::Ordering::SeqCst);
        if let Some(r) = self.reader.take() {
            let _ = r.join();
        }
    }
}

/// ARM with both pulses at the off value.
pub const ARM: u8 = flags::ARM;
/// ESTOP.
pub const ESTOP: u8 = flags::ESTOP;
