//! The rig emulator: the firmware's state machine (HELLO, arming, watchdog, angle limit,
//! telemetry) around the AeroPendulum model with encoder quantisation, on a pseudo-terminal,
//! with seeded fault injection. It follows `firmware/rig_firmware/rig_firmware.ino` rule for
//! rule (the conformance test in `rig-adapter/sim` plays one script against both): no ARM
//! before a HELLO after boot, the watchdog while arming too, telemetry on the 2 ms tick, RX_ERR
//! since the last telemetry, every HELLO sets the angle limit (only tighter than the maximum)
//! and its zero, and a reset forgets everything.

use std::io::{ErrorKind, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use serialport::{SerialPort, TTYPort};
use vtol_fmi::plant::params::PlantParams;
use vtol_fmi::plant::AeroPendulum;

use crate::params::RigParams;
use crate::protocol::{self, flags, status, Deframer, Frame, HelloAck, Tlm};

/// Faults to inject (deterministic for a given seed).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FaultPlan {
    /// Seed of the byte positions that `corrupt_every` flips.
    pub seed: u64,
    /// Drop every Nth telemetry frame (0 = never).
    pub drop_every: u32,
    /// Corrupt one byte of every Nth telemetry frame (0 = never).
    pub corrupt_every: u32,
    /// From this time (s after the first HELLO), corrupt every frame.
    pub corrupt_all_from: Option<f64>,
    /// Stop sending telemetry for `stall.1` s from `stall.0` s.
    pub stall: Option<(f64, f64)>,
    /// Reboot at this time: 1.5 s of silence, then the boot state with JUST_BOOTED.
    pub reset_at: Option<f64>,
    /// Close the pseudo-terminal at this time (the host sees the device vanish).
    pub unplug_at: Option<f64>,
    /// Ignore commands from this time (the watchdog then fires).
    pub ignore_commands_from: Option<f64>,
    /// Answer HELLO with this protocol major version.
    pub wrong_version: Option<u8>,
    /// Never answer HELLO (wrong device).
    pub silent: bool,
}

/// The emulated rig's configuration.
#[derive(Debug, Clone)]
pub struct EmulatorConfig {
    /// Encoder counts per revolution.
    pub cpr: u32,
    /// The voltage map the firmware's pulses stand for (the adapter's defaults).
    pub map: RigParams,
    /// The plant behind the motors.
    pub plant: PlantParams,
    /// Firmware angle limit, counts (the maximum a HELLO can only tighten).
    pub angle_limit_counts: u32,
    /// Faults.
    pub faults: FaultPlan,
    /// The Uno's reset on open (`host_line`): the bootloader's time after a host opens the port
    /// with DTR down (zero: no reset on open).
    pub boot_on_open: Duration,
    /// Where to write the trace: every frame received, every change of the pulses and of the
    /// arm state, `time kind details` with the time in 1/16 us since the emulator started
    /// (rig-sim's cycle unit at 16 MHz, so one parser reads both traces).
    pub trace: Option<std::path::PathBuf>,
}

impl Default for EmulatorConfig {
    fn default() -> Self {
        let plant = PlantParams { arm: vtol_fmi::arm::MotorArm::CALIBRATED, ..PlantParams::default() };
        EmulatorConfig {
            cpr: 2400,
            map: RigParams::default(),
            plant,
            angle_limit_counts: 640,
            faults: FaultPlan::default(),
            boot_on_open: Duration::ZERO,
            trace: None,
        }
    }
}

/// The bootloader's time of the rig's stand-ins by default: an Uno's is 1-2 s.
pub const BOOT_ON_OPEN: Duration = Duration::from_millis(1200);

/// A running emulator with the device path a host opens.
pub struct EmulatorHandle {
    /// The pseudo-terminal's slave path.
    pub path: String,
    /// Every frame the emulator received, in order.
    pub received: Arc<Mutex<Vec<Frame>>>,
    /// When the motors went on (true) or off (false), and when a fault first took effect.
    pub events: Arc<Mutex<EmulatorEvents>>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

/// Timestamps the soak test needs.
#[derive(Debug, Default, Clone)]
pub struct EmulatorEvents {
    /// Arm state changes: (when, armed).
    pub motors: Vec<(Instant, bool)>,
    /// When the injected fault first took effect.
    pub fault_at: Option<Instant>,
}

impl EmulatorHandle {
    /// The last `n` frames received.
    pub fn last_frames(&self, n: usize) -> Vec<Frame> {
        let r = self.received.lock().map(|r| r.clone()).unwrap_or_default();
        r[r.len().saturating_sub(n)..].to_vec()
    }

    /// Stops the emulator and waits for it.
    pub fn stop(mut self) {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for EmulatorHandle {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// Starts an emulator on a new pseudo-terminal pair.
pub fn spawn(config: EmulatorConfig) -> Result<EmulatorHandle, String> {
    let (mut master, slave) = TTYPort::pair().map_err(|e| format!("cannot open a pseudo-terminal pair: {e}"))?;
    let path = slave.name().ok_or("the pseudo-terminal has no name")?;
    master.set_timeout(Duration::from_millis(1)).map_err(|e| e.to_string())?;
    let received = Arc::new(Mutex::new(Vec::new()));
    let events = Arc::new(Mutex::new(EmulatorEvents::default()));
    let stop = Arc::new(AtomicBool::new(false));
    let trace = match &config.trace {
        Some(p) => {
            let f = std::fs::File::create(p).map_err(|e| format!("cannot create the trace {}: {e}", p.display()))?;
            let now = Instant::now();
            Some(TraceFile { out: std::io::BufWriter::new(f), start: now, flushed: now, line: String::new() })
        }
        None => None,
    };
    let thread = {
        let (received, stop, ev) = (received.clone(), stop.clone(), events.clone());
        std::thread::Builder::new()
            .name("rig-emulator".into())
            .spawn(move || {
                let mut fw = Firmware::new(config);
                fw.trace = trace;
                fw.events = ev;
                fw.run(master, slave, received, stop)
            })
            .map_err(|e| e.to_string())?
    };
    Ok(EmulatorHandle { path, received, events, stop, thread: Some(thread) })
}

/// The trace file, flushed every 50 ms (a test that kills the emulator loses little).
struct TraceFile {
    out: std::io::BufWriter<std::fs::File>,
    start: Instant,
    flushed: Instant,
    line: String,
}

impl TraceFile {
    fn line(&mut self, what: std::fmt::Arguments) {
        let cycle = self.start.elapsed().as_nanos() * 16 / 1000;
        let _ = writeln!(self.out, "{cycle} {what}");
        self.tick();
    }

    /// Flushes when the last flush is 50 ms old.
    fn tick(&mut self) {
        if self.flushed.elapsed() >= Duration::from_millis(50) {
            let _ = self.out.flush();
            self.flushed = Instant::now();
        }
    }

    fn frame(&mut self, who: &str, f: &Frame) {
        let mut line = std::mem::take(&mut self.line);
        line.clear();
        protocol::describe(f, &mut line);
        self.line(format_args!("{who} {line}"));
        self.line = line;
    }
}

impl Drop for TraceFile {
    fn drop(&mut self) {
        let _ = self.out.flush();
    }
}

struct Firmware {
    cfg: EmulatorConfig,
    trace: Option<TraceFile>,
    traced_pulses: Option<(u16, u16)>,
    plant: AeroPendulum,
    boot: Instant,
    hello_at: Option<Instant>,
    armed: bool,
    arming_since: Option<Instant>,
    faults: u8,
    just_booted: bool,
    watchdog: Duration,
    period: Duration,
    last_cmd: Instant,
    ack_seq: u16,
    seq: u16,
    pulses: (u16, u16),
    rx_err: u8,
    rx_err_since_tlm: bool,
    angle_limit: u32,
    angle_zero: i32,
    tlm_count: u32,
    rng: u64,
    events: Arc<Mutex<EmulatorEvents>>,
    was_armed: bool,
}

impl Firmware {
    fn new(cfg: EmulatorConfig) -> Self {
        let mut plant = AeroPendulum::new(cfg.plant.clone());
        let _ = plant.initialize();
        let off = cfg.map.off_pulse().round() as u16;
        let rng = cfg.faults.seed | 1;
        let angle_limit = cfg.angle_limit_counts;
        Firmware {
            cfg,
            trace: None,
            traced_pulses: None,
            plant,
            boot: Instant::now(),
            hello_at: None,
            armed: false,
            arming_since: None,
            faults: 0,
            just_booted: true,
            watchdog: Duration::from_millis(100),
            period: Duration::from_micros(2000),
            last_cmd: Instant::now(),
            ack_seq: 0,
            seq: 0,
            pulses: (off, off),
            rx_err: 0,
            rx_err_since_tlm: false,
            angle_limit,
            angle_zero: 0,
            tlm_count: 0,
            rng,
            events: Arc::default(),
            was_armed: false,
        }
    }

    fn off(&self) -> u16 {
        self.cfg.map.off_pulse().round() as u16
    }

    fn since_hello(&self) -> Option<f64> {
        self.hello_at.map(|t| t.elapsed().as_secs_f64())
    }

    fn after(&self, t: Option<f64>) -> bool {
        let hit = matches!((t, self.since_hello()), (Some(t), Some(now)) if now >= t);
        if hit {
            if let Ok(mut e) = self.events.lock() {
                e.fault_at.get_or_insert_with(Instant::now);
            }
        }
        hit
    }

    /// Records arm state changes; an unplug or reset turns the motors off too.
    fn note_motors(&mut self, force_off: bool) {
        let armed = self.armed && !force_off;
        if armed != self.was_armed {
            self.was_armed = armed;
            if let Ok(mut e) = self.events.lock() {
                e.motors.push((Instant::now(), armed));
            }
        }
    }

    fn disarm(&mut self) {
        self.armed = false;
        self.arming_since = None;
        self.pulses = (self.off(), self.off());
    }

    fn handle(&mut self, frame: Frame, out: &mut Vec<Vec<u8>>) {
        match frame {
            Frame::Hello(h) => {
                if self.cfg.faults.silent {
                    return;
                }
                self.hello_at.get_or_insert_with(Instant::now);
                self.disarm();
                self.faults = 0;
                self.watchdog = Duration::from_millis(u64::from(h.watchdog_ms.clamp(20, 500)));
                // The firmware's tick is 2 ms: the period is a whole number of ticks, 1 to 32.
                let ticks = ((u32::from(h.tlm_period_us.max(1000)) + 1000) / 2000).clamp(1, 32);
                self.period = Duration::from_micros(u64::from(ticks * 2000));
                let max = self.cfg.angle_limit_counts;
                self.angle_limit =
                    if h.angle_limit_counts != 0 && h.angle_limit_counts < max { h.angle_limit_counts } else { max };
                self.angle_zero = h.zero_count.unwrap_or(0);
                let map = &self.cfg.map;
                out.push(
                    Frame::HelloAck(HelloAck {
                        seq: h.seq,
                        proto_major: self.cfg.faults.wrong_version.unwrap_or(protocol::PROTO_MAJOR),
                        proto_minor: protocol::PROTO_MINOR,
                        fw_version: 1,
                        watchdog_ms: self.watchdog.as_millis() as u16,
                        tlm_period_us: self.period.as_micros() as u16,
                        pulse_min_us: map.pulse_min_us as u16,
                        pulse_max_us: map.pulse_max_us as u16,
                        pulse_off_us: self.off(),
                        pwm_hz: 400,
                        enc_cpr: self.cfg.cpr,
                        esc_mode: u8::from(map.esc_mode == crate::params::EscMode::Bidirectional),
                        board_uid: 0x5EED_0001,
                        angle_limit_counts: self.angle_limit,
                    })
                    .encode(),
                );
            }
            Frame::Cmd(c) => {
                if self.after(self.cfg.faults.ignore_commands_from) {
                    return;
                }
                self.last_cmd = Instant::now();
                self.ack_seq = c.seq;
                if c.flags & flags::ESTOP != 0 {
                    self.faults |= status::FAULT_ESTOP;
                    self.disarm();
                } else if c.flags & flags::ARM == 0 {
                    self.disarm();
                } else if self.faults == 0 && !self.just_booted {
                    // No ARM before a HELLO after boot.
                    let off = self.off();
                    if self.armed {
                        let clamp =
                            |p: u16| p.clamp(self.cfg.map.pulse_min_us as u16, self.cfg.map.pulse_max_us as u16);
                        self.pulses = (clamp(c.pulse_a_us), clamp(c.pulse_b_us));
                    } else if c.pulse_a_us == off && c.pulse_b_us == off {
                        let since = *self.arming_since.get_or_insert_with(Instant::now);
                        if since.elapsed() >= Duration::from_millis(200) {
                            self.armed = true;
                            self.arming_since = None;
                        }
                    } else {
                        self.arming_since = None;
                    }
                }
            }
            // The firmware decodes only HELLO and CMD: any other type is a bad frame.
            _ => self.bad_frame(),
        }
    }

    fn bad_frame(&mut self) {
        self.rx_err = self.rx_err.wrapping_add(1);
        self.rx_err_since_tlm = true;
    }

    /// A reset (watchdog, DTR): the boot state, nothing kept.
    fn reboot(&mut self) {
        self.disarm();
        self.boot = Instant::now();
        self.just_booted = true;
        self.faults = 0;
        self.watchdog = Duration::from_millis(100);
        self.period = Duration::from_micros(2000);
        self.angle_limit = self.cfg.angle_limit_counts;
        self.angle_zero = 0;
        self.rx_err = 0;
        self.rx_err_since_tlm = false;
        self.ack_seq = 0;
        self.seq = 0;
    }

    fn next_rng(&mut self) -> u64 {
        self.rng ^= self.rng << 13;
        self.rng ^= self.rng >> 7;
        self.rng ^= self.rng << 17;
        self.rng
    }

    fn count(&self) -> i32 {
        let c = self.plant.theta() / std::f64::consts::TAU * f64::from(self.cfg.cpr);
        c.round_ties_even() as i32
    }

    fn telemetry(&mut self) -> Option<Vec<u8>> {
        self.tlm_count += 1;
        self.seq = self.seq.wrapping_add(1);
        let mut st = self.faults;
        if self.armed {
            st |= status::ARMED;
        }
        if self.arming_since.is_some() {
            st |= status::ARMING;
        }
        if self.just_booted {
            st |= status::JUST_BOOTED;
        }
        if self.rx_err_since_tlm {
            st |= status::RX_ERR;
        }
        let t = Tlm {
            seq: self.seq,
            // The firmware's micros() on its tick: a multiple of 8 us.
            t_us: (self.boot.elapsed().as_micros() as u32) / 8 * 8,
            enc_count: self.count(),
            ack_seq: self.ack_seq,
            status: st,
            rx_err: self.rx_err,
        };
        let f = &self.cfg.faults;
        if f.drop_every > 0 && self.tlm_count.is_multiple_of(f.drop_every) {
            return None;
        }
        self.rx_err_since_tlm = false;
        let mut wire = Frame::Tlm(t).encode();
        let corrupt =
            (f.corrupt_every > 0 && self.tlm_count.is_multiple_of(f.corrupt_every)) || self.after(f.corrupt_all_from);
        if corrupt {
            let i = (self.next_rng() as usize) % (wire.len() - 1);
            wire[i] = if wire[i] == 0xFF { 0x01 } else { wire[i] ^ 0x5A }.max(1);
        }
        Some(wire)
    }

    fn run(mut self, mut master: TTYPort, slave: TTYPort, received: Arc<Mutex<Vec<Frame>>>, stop: Arc<AtomicBool>) {
        // Without a reset on open the emulator holds the slave too, so that reads on the
        // master never fail between hosts; with one it must see each host's open and close.
        let mut line = crate::host_line::HostLine::new(self.cfg.boot_on_open);
        let mut slave = if self.cfg.boot_on_open.is_zero() {
            Some(slave)
        } else {
            drop(slave);
            None
        };
        let mut booting: Option<Instant> = None;
        let mut deframer = Deframer::default();
        let mut buf = [0u8; 256];
        let mut next_tlm = Instant::now();
        let mut last_physics = Instant::now();
        let mut silent_until: Option<Instant> = None;
        let mut reset_done = false;
        while !stop.load(Ordering::SeqCst) {
            if self.after(self.cfg.faults.unplug_at) {
                // The device vanishes (a USB-powered board loses power: motors off).
                self.note_motors(true);
                slave.take();
                return;
            }
            if !reset_done && self.after(self.cfg.faults.reset_at) {
                reset_done = true;
                if let Some(t) = self.trace.as_mut() {
                    t.line(format_args!("boot"));
                }
                silent_until = Some(Instant::now() + Duration::from_millis(1500));
                self.reboot();
            }
            if slave.is_none() {
                match line.look(&master) {
                    Some(crate::host_line::LineEvent::Opened { boot_until }) => {
                        if let Some(t) = self.trace.as_mut() {
                            t.line(format_args!("host open: DTR up, the board resets (bootloader, bytes lost)"));
                        }
                        booting = boot_until;
                        self.disarm();
                    }
                    Some(crate::host_line::LineEvent::Closed) => {
                        if let Some(t) = self.trace.as_mut() {
                            t.line(format_args!("host close"));
                        }
                    }
                    None => {}
                }
                if booting.is_some_and(|until| Instant::now() >= until) {
                    booting = None;
                    if let Some(t) = self.trace.as_mut() {
                        t.line(format_args!("boot"));
                    }
                    self.reboot();
                }
            }
            let silent = silent_until.is_some_and(|t| Instant::now() < t) || booting.is_some();
            let mut out = Vec::new();
            match crate::host_line::read_master(&master, &mut buf, Duration::from_millis(1)) {
                Ok(n) if n > 0 => {
                    let mut frames = Vec::new();
                    deframer.push(&buf[..n], |r| frames.push(r));
                    for r in frames {
                        match r {
                            Ok(f) => {
                                // Recorded even while rebooting (what the host sent), handled only when up.
                                if let Some(t) = self.trace.as_mut() {
                                    t.frame("host", &f);
                                }
                                if let Ok(mut log) = received.lock() {
                                    log.push(f.clone());
                                }
                                if silent {
                                    continue;
                                }
                                if matches!(f, Frame::Hello(_)) {
                                    self.just_booted = false;
                                }
                                self.handle(f, &mut out);
                            }
                            Err(e) => {
                                // Traced like a good frame (what the host sent), counted only when up.
                                if let Some(t) = self.trace.as_mut() {
                                    t.line(format_args!("host bad frame: {e:?}"));
                                }
                                if !silent {
                                    self.bad_frame();
                                }
                            }
                        }
                    }
                }
                Ok(_) => {}
                Err(e) if e.kind() == ErrorKind::TimedOut => {}
                Err(_) => std::thread::sleep(Duration::from_millis(1)),
            }
            self.note_motors(false);
            if let Some(t) = self.trace.as_mut() {
                t.tick();
            }
            // The pulses the ESCs get: the commanded ones while armed, else the off pulse.
            let off = self.off();
            let applied = if self.armed { self.pulses } else { (off, off) };
            if self.traced_pulses != Some(applied) {
                self.traced_pulses = Some(applied);
                if let Some(t) = self.trace.as_mut() {
                    t.line(format_args!("pulse a={} b={}", applied.0, applied.1));
                }
            }
            let now = Instant::now();
            let arming = self.arming_since.is_some();
            if (self.armed || arming) && now.duration_since(self.last_cmd) > self.watchdog {
                self.faults |= status::FAULT_WDT;
                self.disarm();
            }
            if self.count().wrapping_sub(self.angle_zero).unsigned_abs() > self.angle_limit {
                self.faults |= status::FAULT_ANGLE;
                self.disarm();
            }
            let dt = now.duration_since(last_physics).as_secs_f64();
            if dt >= 0.001 {
                self.plant.inputs.u = if self.armed { self.cfg.map.voltage(self.pulses.0, self.pulses.1) } else { 0.0 };
                let _ = self.plant.step(dt.min(0.05));
                last_physics = now;
            }
            let stalled = self
                .cfg
                .faults
                .stall
                .is_some_and(|(at, len)| self.since_hello().is_some_and(|t| t >= at && t < at + len));
            if now >= next_tlm {
                next_tlm += self.period;
                if next_tlm < now {
                    next_tlm = now + self.period;
                }
                if !silent && !stalled {
                    if let Some(w) = self.telemetry() {
                        out.push(w);
                    }
                }
            }
            // No host: nothing is written (the bridge has nobody to send to).
            if slave.is_some() || line.is_open() {
                for w in out {
                    // A full buffer (no host reading) drops the frame, as Serial.availableForWrite would.
                    let _ = master.write(&w);
                }
            }
        }
        drop(slave);
    }
}
