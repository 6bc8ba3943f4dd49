//! The fault table of RIG.md, checked on what the link saw: each check returns the fault
//! and whether the motors must be stopped for it (a broken port cannot take a STOP).

use crate::link::LinkSummary;
use crate::params::RigParams;
use crate::protocol::{status, Tlm};

use super::RigFault;

/// A fault and whether STOP must be sent for it.
pub struct Fault {
    /// What happened, with its severity.
    pub fault: RigFault,
    /// Send STOP (false when the port itself is gone).
    pub stop: bool,
    /// A telemetry timeout: the rig may be rebooting (its bootloader is silent for 1-2 s),
    /// which only the telemetry after it tells.
    pub timeout: bool,
}

/// The port is gone, seen by the reader (hang-up, EOF) or by a failed write: one fault, one
/// wording, whichever side noticed first.
pub fn link_broke(detail: &str) -> RigFault {
    RigFault::Error(format!(
        "the rig link broke ({detail}): unplugged? STOP could not be sent; the rig's watchdog or \
         signal-loss failsafe turns the motors off"
    ))
}

fn stop(fault: RigFault) -> Fault {
    Fault { fault, stop: true, timeout: false }
}

/// The link-level checks: port, bad frames, resets seen as HELLO_ACKs, telemetry present and
/// fresh. Returns the latest telemetry and its age, s.
pub fn check_link(
    p: &RigParams,
    s: &LinkSummary,
    running: bool,
    solicited_acks: usize,
    broken: impl Fn() -> String,
) -> Result<(Tlm, f64), Fault> {
    if s.broken {
        return Err(Fault { fault: link_broke(&broken()), stop: false, timeout: false });
    }
    if s.consecutive_bad >= u32::try_from(p.max_consecutive_bad.max(1)).unwrap_or(10) {
        return Err(stop(RigFault::Error(format!(
            "{} consecutive bad frames (max_consecutive_bad = {}): line noise, wrong baud?",
            s.consecutive_bad, p.max_consecutive_bad
        ))));
    }
    if running && s.acks > solicited_acks {
        return Err(stop(RigFault::Error("unsolicited HELLO_ACK: the rig reset, the zero reference is lost".into())));
    }
    let Some((tlm, at)) = s.latest else {
        return Err(stop(RigFault::Error("no telemetry from the rig".into())));
    };
    let age = at.elapsed().as_secs_f64();
    if age > p.comm_timeout {
        let fault = RigFault::Error(format!(
            "telemetry timeout: the newest sample is {:.1} ms old (comm_timeout = {} s)",
            age * 1e3,
            p.comm_timeout
        ));
        return Err(Fault { fault, stop: true, timeout: true });
    }
    Ok((tlm, age))
}

/// The rig's own status while running: reboot, clock jump, watchdog, angle limit, disarm.
pub fn check_status(p: &RigParams, tlm: &Tlm, last_t_us: Option<u32>, armed: bool) -> Result<(), Fault> {
    if tlm.status & status::JUST_BOOTED != 0 {
        return Err(stop(RigFault::Error("the rig rebooted (JUST_BOOTED): the zero reference is lost".into())));
    }
    if let Some(last) = last_t_us {
        if (tlm.t_us.wrapping_sub(last) as i32) < 0 {
            return Err(stop(RigFault::Error("the rig clock jumped back: the rig reset".into())));
        }
    }
    if tlm.status & status::FAULT_WDT != 0 {
        return Err(stop(RigFault::Error("the rig watchdog tripped (FAULT_WDT): motors are off".into())));
    }
    if tlm.status & status::FAULT_ANGLE != 0 {
        return Err(stop(RigFault::Terminate("the rig's angle limit tripped (FAULT_ANGLE)".into())));
    }
    // Armed is the only healthy state while running: ARMING means the rig is arming again
    // (it reset or disarmed, and a command re-armed it), which must not pass silently.
    if armed && p.auto_arm && tlm.status & status::ARMED == 0 {
        let why = if tlm.status & status::ARMING != 0 { "is arming again" } else { "disarmed" };
        return Err(stop(RigFault::Error(format!("the rig {why} unexpectedly: reset or fault; motors stopped"))));
    }
    Ok(())
}

/// The host-side angle trip.
pub fn check_angle(p: &RigParams, theta: f64) -> Result<(), Fault> {
    if theta.abs() > p.theta_limit {
        return Err(stop(RigFault::Terminate(format!(
            "|theta| = {:.3} rad exceeds theta_limit = {} rad: motors stopped",
            theta.abs(),
            p.theta_limit
        ))));
    }
    Ok(())
}
