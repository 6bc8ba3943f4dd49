//! The RigAdapter model: the plant's interface, backed by the rig over the serial link
//! (RIG.md, lifecycle and fault table). No FMI type here. The fault table, the rate
//! estimates and the pacing are in their own files.

mod faults;
mod notes;
mod pacing;
mod rates;

use std::io::Write;
use std::time::{Duration, Instant};

use serialport::TTYPort;

use crate::link::Link;
use crate::params::{EscMode, RigParams};
use crate::protocol::{self, status, Frame, Hello, HelloAck, Tlm};
use faults::Fault;
use notes::Repeated;
use pacing::Pacer;
use rates::Rates;

/// The inputs, as the plant FMU's.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RigInputs {
    /// Motor voltage, V.
    pub u: f64,
    /// Actuator disturbance added to u before the clamp, V.
    pub u_dist: f64,
    /// Disturbance torque: the rig cannot apply one; a non-zero value is warned about once.
    pub tau_d: f64,
}

/// The outputs and diagnostics at the current communication point.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RigOutputs {
    /// Angle, rad.
    pub theta: f64,
    /// Rate, rad/s (filtered count differences).
    pub thetadot: f64,
    /// Acceleration, rad/s^2 (filtered).
    pub thetaddot: f64,
    /// Age of the sample the outputs come from, s.
    pub sample_age: f64,
    /// Last command round trip, s.
    pub rtt: f64,
    /// The rig's status byte.
    pub rig_status: i32,
    /// Bad frames received.
    pub crc_errors: i32,
    /// Steps that ended after their deadline.
    pub late_steps: i32,
    /// The voltage commanded in the last step, V.
    pub u_applied: f64,
    /// Telemetry frames missing from the seq sequence.
    pub lost_telemetry: i32,
    /// The rig's rolling count of bad frames and lost bytes.
    pub rig_rx_errors: i32,
    /// Steps whose telemetry sample was older than three telemetry periods (routine
    /// jitter within comm_timeout: the outputs hold, the step succeeds).
    pub stale_steps: i32,
    /// How late the last step's wall-clock deadline already was when its command had gone
    /// out, s (0 when on time or not paced).
    pub lateness: f64,
    /// STOP frames this instance wrote (STOP x3 at each stop, and an emergency's).
    pub stop_frames: i32,
    /// ESTOP frames this instance wrote.
    pub estop_frames: i32,
    /// The last stop's confirmation: 1 telemetry showed the motors disarmed after it, 0 none
    /// did within 100 ms, -1 no stop yet (or no link to stop).
    pub stop_verified: i32,
}

/// The duplicated port handle for emergency stops, registered with the exit guard (the
/// guard is dropped first, before the handle closes).
struct Emergency {
    _guard: crate::exit_guard::Guard,
    port: TTYPort,
}

/// A fault with the severity the fault table gives.
#[derive(Debug, Clone, PartialEq)]
pub enum RigFault {
    /// fmi2Discard with fmi2Terminated = true (angle limit).
    Terminate(String),
    /// fmi2Error.
    Error(String),
}

/// Messages for the log.
#[derive(Debug, Default)]
pub struct RigLog {
    /// Warnings (fmi2Warning).
    pub warnings: Vec<String>,
    /// Events.
    pub events: Vec<String>,
}

/// The adapter.
#[derive(Default)]
pub struct RigAdapter {
    /// Parameters.
    pub params: RigParams,
    /// Inputs.
    pub inputs: RigInputs,
    outputs: RigOutputs,
    link: Option<Link>,
    emergency: Option<Emergency>,
    ack: Option<HelloAck>,
    cpr: u32,
    zero_count: i32,
    armed: bool,
    /// `auto_arm`: the rig arms in the first step, once that step is one it can keep.
    arm_at_first_step: bool,
    pacer: Pacer,
    rates: Rates,
    warned_tau_d: bool,
    last_t_us: Option<u32>,
    /// The device opened (the parameter, RIG_ADAPTER_PORT, or the Uno found on USB).
    port: String,
    /// HELLO_ACKs this adapter asked for; one more is a rig that reset.
    solicited_acks: usize,
    /// Stale telemetry (value: the sample's age, s).
    stale: Repeated,
    /// Inputs clamped to V_max (value: |u|, V).
    clamped: Repeated,
    /// Why the motors were stopped for good (a non-finite input, a contained panic, a step
    /// that failed): every later step sends ESTOP and fails, so a master that ignores the
    /// error can never re-arm the rig.
    latched: Option<String>,
}

/// How long a telemetry timeout waits for the telemetry to come back, to tell a rig that
/// reset (the Uno's bootloader takes 1-2 s) from a silent one.
const RESET_GRACE: Duration = Duration::from_millis(2500);

fn stop_frame(off: u16) -> Vec<u8> {
    Frame::Cmd(protocol::Cmd { seq: 0xFFFF, flags: 0, pulse_a_us: off, pulse_b_us: off }).encode()
}

impl RigAdapter {
    /// The outputs.
    pub fn outputs(&self) -> RigOutputs {
        self.outputs
    }

    fn link(&mut self) -> Result<&mut Link, RigFault> {
        self.link.as_mut().ok_or_else(|| RigFault::Error("the rig link is not open".into()))
    }

    /// STOP and fail with `msg`.
    fn stop_with(&mut self, fault: RigFault) -> RigFault {
        if let Some(l) = self.link.as_mut() {
            let _ = l.stop();
        }
        self.record_stops();
        self.armed = false;
        fault
    }

    /// Copies the link's count of stop frames into the outputs (read back after fmi2Terminate
    /// or fmi2Error, when the link is gone).
    fn record_stops(&mut self) {
        if let Some(l) = self.link.as_ref() {
            self.outputs.stop_frames = i32::try_from(l.sent_stops.stop).unwrap_or(i32::MAX);
            self.outputs.estop_frames = i32::try_from(l.sent_stops.estop).unwrap_or(i32::MAX);
        }
    }

    /// Opens the port, handshakes, checks the rig, captures the zero (RIG.md lifecycle). The
    /// rig is armed in the first step: only then is the communication step known, and a step
    /// the rig cannot keep is refused before anything is armed (`check_step`).
    pub fn initialize(&mut self, start_time: f64, log: &mut RigLog) -> Result<(), RigFault> {
        self.outputs.stop_verified = -1;
        self.params.validate().map_err(RigFault::Error)?;
        let p = self.params.clone();
        let baud =
            u32::try_from(p.baud).map_err(|_| RigFault::Error(format!("parameter baud = {} is invalid", p.baud)))?;
        let default_port = RigParams::default().port;
        let env = std::env::var(crate::port_choice::PORT_ENV).ok();
        let (port, why) = crate::port_choice::choose(&p.port, &default_port, env, crate::port_choice::system_ports);
        log.events.push(format!("using port {port} from {why}"));
        let mut link = Link::open(&port, baud).map_err(RigFault::Error)?;
        self.port = port.clone();
        link.off_pulse = p.off_pulse().round() as u16;
        self.emergency = link.emergency_writer().map(|port| {
            use std::os::fd::AsRawFd;
            Emergency { _guard: crate::exit_guard::register(port.as_raw_fd(), link.off_pulse), port }
        });
        self.link = Some(link);
        let ack = self.hello(&p, None, p.hello_timeout)?;
        self.check_rig(&p, &ack)?;
        log.events.push(format!(
            "rig on {}: firmware {}, protocol {}.{}, {} counts/rev, watchdog {} ms, telemetry every {} us, board {:08x}",
            port, ack.fw_version, ack.proto_major, ack.proto_minor, ack.enc_cpr, ack.watchdog_ms, ack.tlm_period_us, ack.board_uid
        ));
        self.cpr = ack.enc_cpr;
        self.ack = Some(ack);
        let link = self.link()?;
        link.clear_input();
        let rtts = self.measure_rtt()?;
        if !rtts.is_empty() {
            log.events.push(format!(
                "round trip: p50 {:.3} ms, p95 {:.3} ms",
                rtts[rtts.len() / 2].as_secs_f64() * 1e3,
                rtts[rtts.len() * 95 / 100].as_secs_f64() * 1e3
            ));
        }
        // Without a zero capture the angle counts from the rig's boot, and nothing waits for
        // the arm to be at rest (a monitor of a swinging arm, between two runs).
        self.zero_count = if p.zero_capture { self.capture_zero()?.enc_count } else { 0 };
        self.limit_rig_angle(&p, log)?;
        self.update_outputs(false)?;
        // The final update must not see a reboot (a reset during initialisation moved the
        // encoder zero).
        if let Some((tlm, _)) = self.link()?.summary().latest {
            faults::check_status(&p, &tlm, None, false).map_err(|f| self.fail(f))?;
        }
        self.arm_at_first_step = p.auto_arm;
        if !p.auto_arm {
            self.pacer.start(start_time);
        }
        Ok(())
    }

    /// Refuses a communication step the rig cannot keep, naming the step, the limit and the
    /// parameter to change; the motors are stopped (in the first step they were never armed).
    /// A step paced to the wall clock sends one command (the heartbeat) and reads the
    /// telemetry once, so its wall time must be shorter than the rig's watchdog (as the rig
    /// acknowledged it) and no longer than `comm_timeout`. With `realtime = false` the master
    /// keeps the pace, and the rig's watchdog guards it.
    fn check_step(&mut self, h: f64) -> Result<(), RigFault> {
        let p = &self.params;
        if !p.realtime {
            return Ok(());
        }
        let wall = h / p.realtime_factor;
        let watchdog_ms = self.ack.map_or(p.rig_watchdog_ms, |a| i32::from(a.watchdog_ms));
        let watchdog = f64::from(watchdog_ms) * 1e-3;
        let why = if wall.is_nan() || wall >= watchdog {
            format!(
                "the rig's watchdog is {watchdog_ms} ms (rig_watchdog_ms), and the adapter sends one command per \
                 step, so the rig would trip between two: take steps shorter than {} s, or raise \
                 rig_watchdog_ms (the rig clamps it to 20-500)",
                watchdog * p.realtime_factor
            )
        } else if wall > p.comm_timeout {
            format!(
                "the adapter checks the telemetry once per step, so with comm_timeout = {} s it could not notice a \
                 lost link in time: take steps of at most {} s, or raise comm_timeout",
                p.comm_timeout,
                p.comm_timeout * p.realtime_factor
            )
        } else {
            return Ok(());
        };
        let paced = if p.realtime_factor == 1.0 {
            String::new()
        } else {
            format!(" ({:.1} ms of wall time at realtime_factor = {})", wall * 1e3, p.realtime_factor)
        };
        let state = if self.arm_at_first_step { "the rig was not armed" } else { "motors stopped" };
        Err(self.stop_with(RigFault::Error(format!(
            "refused: a communication step of {h} s{paced} is too long for the rig: {why}; {state}"
        ))))
    }

    /// Gives the rig its angle limit around the captured zero (protocol 1.1): the rig's own
    /// limit then trips slightly beyond theta_limit wherever the arm was when the board booted.
    /// A 1.0 rig counts its limit from the boot position, which is said in the log.
    fn limit_rig_angle(&mut self, p: &RigParams, log: &mut RigLog) -> Result<(), RigFault> {
        let Some(ack) = self.ack else { return Ok(()) };
        let cpr = f64::from(self.cpr.max(1));
        if ack.proto_minor < 1 {
            log.warnings.push(format!(
                "the rig's firmware speaks protocol 1.{}: its own angle limit ({} counts) counts from where the \
                 arm was at boot, not from the captured zero; update the firmware",
                ack.proto_minor, ack.angle_limit_counts
            ));
            return Ok(());
        }
        // 5 % and two counts beyond the host's trip, so that the host trips first.
        let limit = ((p.theta_limit + p.theta_offset.abs()) * 1.05 / std::f64::consts::TAU * cpr).ceil() + 2.0;
        let limit = limit.clamp(1.0, f64::from(u32::MAX)) as u32;
        let got = self.hello(p, Some((limit, self.zero_count)), 1.0)?;
        log.events.push(format!(
            "rig angle limit: {} counts ({:.3} rad) from the captured zero {}",
            got.angle_limit_counts,
            f64::from(got.angle_limit_counts) * std::f64::consts::TAU / cpr,
            self.zero_count
        ));
        self.ack = Some(got);
        Ok(())
    }

    /// Sends HELLO every 100 ms until its HELLO_ACK arrives; `zero` = (angle limit, zero count)
    /// sends the protocol 1.1 form.
    fn hello(&mut self, p: &RigParams, zero: Option<(u32, i32)>, timeout: f64) -> Result<HelloAck, RigFault> {
        let until = Instant::now() + Duration::from_secs_f64(timeout);
        let watchdog_ms = u16::try_from(p.rig_watchdog_ms.clamp(0, 65535)).unwrap_or(100);
        let tlm_period_us = u16::try_from(p.telemetry_period_us.clamp(0, 65535)).unwrap_or(2000);
        while Instant::now() < until {
            let link = self.link()?;
            let seq = link.next_seq();
            link.send(&Frame::Hello(Hello {
                seq,
                proto_major: protocol::PROTO_MAJOR,
                proto_minor: protocol::PROTO_MINOR,
                watchdog_ms,
                tlm_period_us,
                angle_limit_counts: zero.map_or(0, |z| z.0),
                zero_count: zero.map(|z| z.1),
            }))
            .map_err(RigFault::Error)?;
            let wait = Instant::now() + Duration::from_millis(100);
            while Instant::now() < wait.min(until) {
                self.check_cancelled("the handshake")?;
                let state = self.link()?.state();
                if let Some(a) = state.acks.iter().rev().find(|a| a.seq == seq) {
                    self.solicited_acks = state.acks.len();
                    return Ok(*a);
                }
                if let Some(e) = state.broken {
                    return Err(RigFault::Error(format!("the rig port failed during the handshake: {e}")));
                }
                std::thread::sleep(Duration::from_millis(2));
            }
        }
        Err(RigFault::Error(format!(
            "no valid HELLO_ACK from '{}' within hello_timeout = {} s: wrong device, baud ({}) or firmware?",
            self.port, p.hello_timeout, p.baud
        )))
    }

    fn check_rig(&self, p: &RigParams, ack: &HelloAck) -> Result<(), RigFault> {
        if ack.proto_major != protocol::PROTO_MAJOR {
            return Err(RigFault::Error(format!(
                "the rig speaks protocol {}.{}, this adapter speaks {}.x: update the firmware or the adapter",
                ack.proto_major,
                ack.proto_minor,
                protocol::PROTO_MAJOR
            )));
        }
        if p.encoder_cpr != 0 && i64::from(ack.enc_cpr) != i64::from(p.encoder_cpr) {
            return Err(RigFault::Error(format!(
                "parameter encoder_cpr = {} but the rig reports {} counts/rev",
                p.encoder_cpr, ack.enc_cpr
            )));
        }
        let off = p.off_pulse().round() as u16;
        if ack.pulse_off_us != off {
            return Err(RigFault::Error(format!(
                "the rig's off pulse is {} us but esc_mode {:?} needs {off} us (sending {} us to a 3D ESC is full reverse)",
                ack.pulse_off_us, p.esc_mode, ack.pulse_off_us
            )));
        }
        let rig_3d = ack.esc_mode == 1;
        if rig_3d != (p.esc_mode == EscMode::Bidirectional) {
            return Err(RigFault::Error(format!(
                "the rig's ESCs are {} but parameter esc_mode is {:?}",
                if rig_3d { "3D (bidirectional)" } else { "unidirectional" },
                p.esc_mode
            )));
        }
        if f64::from(ack.pulse_min_us) > p.pulse_min_us || f64::from(ack.pulse_max_us) < p.pulse_max_us {
            return Err(RigFault::Error(format!(
                "pulse_min_us..pulse_max_us = {}..{} is outside the rig's {}..{} us",
                p.pulse_min_us, p.pulse_max_us, ack.pulse_min_us, ack.pulse_max_us
            )));
        }
        Ok(())
    }

    fn off(&self) -> u16 {
        self.params.off_pulse().round() as u16
    }

    fn measure_rtt(&mut self) -> Result<Vec<Duration>, RigFault> {
        let off = self.off();
        let mut rtts = Vec::new();
        for _ in 0..20 {
            self.link()?.command(0, off, off).map_err(RigFault::Error)?;
            std::thread::sleep(Duration::from_millis(5));
            if let Some(r) = self.link()?.state().last_rtt {
                rtts.push(r);
            }
        }
        rtts.sort();
        Ok(rtts)
    }

    /// Waits for telemetry with counts steady for 200 ms (the pendulum at rest).
    fn capture_zero(&mut self) -> Result<Tlm, RigFault> {
        let off = self.off();
        let until = Instant::now() + Duration::from_secs(2);
        let mut steady: Option<(i32, Instant)> = None;
        while Instant::now() < until {
            self.check_cancelled("the zero capture")?;
            self.link()?.command(0, off, off).map_err(RigFault::Error)?;
            if let Some((t, _)) = self.link()?.state().latest {
                match steady {
                    Some((c, since)) if c == t.enc_count => {
                        if since.elapsed() >= Duration::from_millis(200) {
                            return Ok(t);
                        }
                    }
                    _ => steady = Some((t.enc_count, Instant::now())),
                }
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        Err(RigFault::Error(
            "no steady encoder count within 2 s: is the pendulum at rest and telemetry flowing?".into(),
        ))
    }

    fn arm(&mut self, p: &RigParams) -> Result<(), RigFault> {
        let off = self.off();
        let until = Instant::now() + Duration::from_secs(2);
        loop {
            self.check_cancelled("the arming")?;
            self.link()?.command(protocol::flags::ARM, off, off).map_err(RigFault::Error)?;
            if self.link()?.state().latest.is_some_and(|(t, _)| t.status & status::ARMED != 0) {
                break;
            }
            if Instant::now() > until {
                return Err(self.stop_with(RigFault::Error("the rig did not report ARMED within 2 s".into())));
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        // ESC arming time, with heartbeats; a reset or a disarm meanwhile is a fault.
        let wait = Instant::now() + Duration::from_secs_f64(p.arm_delay.max(0.0));
        while Instant::now() < wait {
            self.check_cancelled("the ESCs' arming time (arm_delay)")?;
            self.link()?.command(protocol::flags::ARM, off, off).map_err(RigFault::Error)?;
            if let Some((t, _)) = self.link()?.summary().latest {
                if t.status & status::JUST_BOOTED != 0 || t.status & status::ARMED == 0 {
                    return Err(self.stop_with(RigFault::Error(format!(
                        "the rig reset or disarmed during arm_delay (status {:#04x}): not armed",
                        t.status
                    ))));
                }
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        self.armed = true;
        Ok(())
    }

    /// STOP and fail when the master cancelled the waits before the rig runs
    /// (`extension::rigAdapterCancelArming`), naming the wait it ended.
    fn check_cancelled(&mut self, during: &str) -> Result<(), RigFault> {
        if crate::extension::cancelled() {
            return Err(self.stop_with(RigFault::Error(format!(
                "cancelled by the master during {during}: STOP sent, the rig is not armed"
            ))));
        }
        Ok(())
    }

    /// A telemetry timeout while running: STOP first, then up to `RESET_GRACE` for the
    /// telemetry to come back, which tells a rig that reset (it comes back from a boot:
    /// JUST_BOOTED, its clock restarted, or an unsolicited HELLO_ACK) from a silent one,
    /// whatever `comm_timeout` is.
    fn diagnose_timeout(&mut self, f: Fault) -> RigFault {
        let fault = self.stop_with(f.fault);
        let since = Instant::now();
        let last_t_us = self.last_t_us;
        let stale_at = self.link.as_ref().and_then(|l| l.summary().latest).map(|(_, at)| at);
        while since.elapsed() < RESET_GRACE && !crate::extension::cancelled() {
            let Some(link) = self.link.as_ref() else { break };
            let s = link.summary();
            if s.acks > self.solicited_acks {
                return RigFault::Error(format!(
                    "the rig reset: its telemetry stopped, then it sent an unsolicited HELLO_ACK {:.0} ms later (a \
                     boot); the zero reference is lost, motors stopped",
                    since.elapsed().as_secs_f64() * 1e3
                ));
            }
            if let Some((tlm, at)) = s.latest.filter(|(_, at)| Some(*at) != stale_at) {
                let clock_back = last_t_us.is_some_and(|last| (tlm.t_us.wrapping_sub(last) as i32) < 0);
                if tlm.status & status::JUST_BOOTED != 0 || clock_back {
                    let gap = stale_at.map_or(0.0, |s| at.duration_since(s).as_secs_f64());
                    return RigFault::Error(format!(
                        "the rig reset: its telemetry stopped for {:.0} ms and came back from a boot ({}); the zero \
                         reference is lost, motors stopped",
                        gap * 1e3,
                        if clock_back { "its clock restarted" } else { "JUST_BOOTED" }
                    ));
                }
                // Telemetry is back without a boot: the link stalled.
                break;
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        match fault {
            RigFault::Error(m) => RigFault::Error(format!(
                "{m}; motors stopped (no sign of a rig reset within {} s after it)",
                RESET_GRACE.as_secs_f64()
            )),
            other => other,
        }
    }

    /// A fault the table says stops the motors: STOP first.
    fn fail(&mut self, f: Fault) -> RigFault {
        if f.stop {
            self.stop_with(f.fault)
        } else {
            f.fault
        }
    }

    /// Reads the latest sample into the outputs and checks the faults of the table; Some(age)
    /// when the sample is stale (older than three telemetry periods).
    fn update_outputs(&mut self, running: bool) -> Result<Option<f64>, RigFault> {
        let summary = self.link()?.summary();
        self.outputs.crc_errors = i32::try_from(summary.bad_frames).unwrap_or(i32::MAX);
        self.outputs.lost_telemetry = i32::try_from(summary.lost_frames).unwrap_or(i32::MAX);
        if let Some(rtt) = summary.last_rtt {
            self.outputs.rtt = rtt.as_secs_f64();
        }
        let link = &self.link;
        let broken = || link.as_ref().and_then(|l| l.state().broken).unwrap_or_default();
        let checked =
            faults::check_link(&self.params, &summary, running && self.ack.is_some(), self.solicited_acks, broken);
        let (tlm, age) = match checked {
            Ok(x) => x,
            Err(f) if f.timeout && running => return Err(self.diagnose_timeout(f)),
            Err(f) => return Err(self.fail(f)),
        };
        self.outputs.sample_age = age;
        self.outputs.rig_status = i32::from(tlm.status);
        self.outputs.rig_rx_errors = i32::from(tlm.rx_err);
        if running {
            faults::check_status(&self.params, &tlm, self.last_t_us, self.armed).map_err(|f| self.fail(f))?;
        }
        self.last_t_us = Some(tlm.t_us);
        let p = &self.params;
        let cpr = f64::from(self.cpr.max(1));
        let theta = p.theta_sign * f64::from(tlm.enc_count.wrapping_sub(self.zero_count)) * std::f64::consts::TAU / cpr
            - p.theta_offset;
        self.rates.update(tlm.seq, tlm.t_us, theta, p.velocity_filter_tau);
        self.outputs.theta = theta;
        self.outputs.thetadot = self.rates.thetadot;
        self.outputs.thetaddot = self.rates.thetaddot;
        if running {
            faults::check_angle(&self.params, theta).map_err(|f| self.fail(f))?;
        }
        let period = f64::from(self.ack.map_or(2000, |a| a.tlm_period_us)) * 1e-6;
        Ok((age > 3.0 * period).then_some(age))
    }

    /// One step (RIG.md): check the latest sample, clamp and send u, pace, read the latest
    /// sample, check faults. A failed step disarms and latches: later steps send ESTOP only.
    pub fn step(&mut self, t: f64, h: f64, log: &mut RigLog) -> Result<(), RigFault> {
        if let Some(why) = &self.latched {
            let why = why.clone();
            let off = self.off();
            if let Some(l) = self.link.as_mut() {
                let _ = l.command(protocol::flags::ESTOP, off, off);
            }
            return Err(RigFault::Error(format!(
                "the motors were stopped ({why}) and stay off: terminate, reset or free the instance"
            )));
        }
        let result = self.step_checked(t, h, log);
        if let Err(f) = &result {
            self.armed = false;
            let why = match f {
                RigFault::Error(m) | RigFault::Terminate(m) => m.clone(),
            };
            self.latched = Some(why);
        }
        result
    }

    fn step_checked(&mut self, t: f64, h: f64, log: &mut RigLog) -> Result<(), RigFault> {
        // A step the rig cannot keep is refused before any command (in the first step, before
        // the rig is armed).
        self.check_step(h)?;
        if self.arm_at_first_step {
            self.arm_at_first_step = false;
            let p = self.params.clone();
            self.arm(&p)?;
            // Armed and not rebooted while arming; the pacing clock starts now.
            if let Some((tlm, _)) = self.link()?.summary().latest {
                faults::check_status(&p, &tlm, None, true).map_err(|f| self.fail(f))?;
            }
            log.events.push(format!("armed at the first step (t = {t} s, a step of {h} s)"));
            self.pacer.start(t);
        }
        // The faults the last sample shows stop the motors before a new command goes out.
        if self.armed {
            let summary = self.link()?.summary();
            if let Some((tlm, _)) = summary.latest {
                faults::check_status(&self.params, &tlm, self.last_t_us, self.armed).map_err(|f| self.fail(f))?;
            }
        }
        // A master that comes back late (the start of this step is already past max_lateness)
        // gets STOP, not one more command computed from a stale state.
        if self.params.realtime {
            let late = self.pacer.lateness(t, self.params.realtime_factor);
            if late > self.params.max_lateness {
                let max = self.params.max_lateness;
                return Err(self.stop_with(RigFault::Error(format!(
                    "the master is too slow: this step starts {:.1} ms behind real time (max_lateness = {max} s); \
                     motors stopped",
                    late * 1e3
                ))));
            }
        }
        let u = self.inputs.u + self.inputs.u_dist;
        if !u.is_finite() {
            return Err(self.stop_with(RigFault::Error(format!("u = {u} is not finite: motors stopped"))));
        }
        if self.inputs.tau_d != 0.0 && !self.warned_tau_d {
            self.warned_tau_d = true;
            log.warnings.push("tau_d is not zero, but the rig cannot apply a disturbance torque: ignored".into());
        }
        let v_max = self.params.v_max;
        let clamped = u.clamp(-v_max, v_max);
        if clamped != u {
            if let Some(n) = self.clamped.note(t, u.abs()) {
                let since = if n > 1 { format!(" ({n} clamped steps since the last report)") } else { String::new() };
                log.warnings.push(format!("u = {u} V clamped to {clamped} V (V_max){since}"));
            }
        }
        let (a, b) = self.params.pulses(clamped);
        let flag = if self.armed { protocol::flags::ARM } else { 0 };
        self.link()?.command(flag, a, b).map_err(|e| faults::link_broke(&e))?;
        self.outputs.u_applied = clamped;
        if self.params.realtime {
            let late = self.pacer.wait_until(t + h, self.params.realtime_factor);
            self.outputs.lateness = late;
            if late > 1e-3 {
                self.outputs.late_steps += 1;
            }
            if late > self.params.max_lateness {
                let max = self.params.max_lateness;
                return Err(self.stop_with(RigFault::Error(format!(
                    "the master is too slow: {:.1} ms behind real time (max_lateness = {max} s); motors stopped",
                    late * 1e3
                ))));
            }
        }
        // Routine jitter within comm_timeout: the outputs hold and the step succeeds (a
        // master that stops at fmi2Warning must be able to run the rig); counted in
        // stale_steps, logged as an event at most every few seconds, summarised at the end.
        if let Some(age) = self.update_outputs(true)? {
            self.outputs.stale_steps = self.outputs.stale_steps.saturating_add(1);
            if let Some(n) = self.stale.note(t, age) {
                let since = if n > 1 { format!(" ({n} stale steps since the last report)") } else { String::new() };
                log.events.push(format!(
                    "stale telemetry at t = {:.3} s: the sample is {:.1} ms old; outputs hold{since}",
                    t + h,
                    age * 1e3
                ));
            }
        }
        Ok(())
    }

    /// The end-of-run summary of the recurring conditions.
    fn summarise(&mut self, log: &mut RigLog) {
        if self.stale.count > 0 {
            log.events.push(format!(
                "stale telemetry {} times in this run (outputs held), oldest sample {:.1} ms",
                self.stale.count,
                self.stale.worst * 1e3
            ));
        }
        if self.clamped.count > 0 {
            log.events.push(format!(
                "u clamped to V_max = {} V in {} steps of this run, largest |u| {:.3} V",
                self.params.v_max, self.clamped.count, self.clamped.worst
            ));
        }
        self.stale = Repeated::default();
        self.clamped = Repeated::default();
    }

    /// STOP x3, drain, wait up to 100 ms for disarmed, close (Terminate, Free, Reset).
    pub fn shutdown(&mut self, log: &mut RigLog) {
        self.summarise(log);
        if let Some(mut link) = self.link.take() {
            let verified = link.stop_and_verify(Duration::from_millis(100));
            self.outputs.stop_frames = i32::try_from(link.sent_stops.stop).unwrap_or(i32::MAX);
            self.outputs.estop_frames = i32::try_from(link.sent_stops.estop).unwrap_or(i32::MAX);
            match verified {
                Ok(true) => {
                    self.outputs.stop_verified = 1;
                    log.events.push("rig stopped and disarmed".into())
                }
                Ok(false) => {
                    self.outputs.stop_verified = 0;
                    log.warnings.push("STOP sent, but no telemetry confirmed the motors disarmed".into())
                }
                Err(e) => {
                    self.outputs.stop_verified = 0;
                    log.warnings.push(format!("STOP could not be sent: {e}"))
                }
            }
        }
        self.emergency = None;
        self.armed = false;
    }

    /// After a panic or a non-finite input: write a pre-encoded STOP through the duplicated
    /// handle, no locks, and latch it (no later step arms the rig again).
    pub fn emergency_stop(&mut self) {
        self.armed = false;
        if self.latched.is_none() {
            self.latched = Some("a non-finite input or an internal error stopped the motors".into());
        }
        let frame = stop_frame(self.off());
        if let Some(w) = self.emergency.as_mut() {
            for _ in 0..3 {
                if w.port.write_all(&frame).is_ok() {
                    self.outputs.stop_frames = self.outputs.stop_frames.saturating_add(1);
                }
            }
        }
    }
}

impl Drop for RigAdapter {
    fn drop(&mut self) {
        let mut log = RigLog::default();
        self.shutdown(&mut log);
    }
}
