//! Conformance: one scripted command sequence played against `rig-emulator` (the Rust imitation
//! every RigAdapter test talks to) and against the unmodified firmware in simavr gives the same
//! HELLO_ACKs, the same sequence of status values, the same error count and the same arming
//! time. Every difference is a bug in one of them.

mod common;

use std::time::{Duration, Instant};

use common::{Host, RigSim, ARM, ESTOP};
use rig_adapter::emulator::{spawn, EmulatorConfig};
use rig_adapter::protocol::{status, Cmd, Frame, HelloAck, Tlm};

#[derive(Debug)]
struct Record {
    acks: Vec<Option<HelloAck>>,
    /// The status byte of every telemetry frame, consecutive repeats removed.
    states: Vec<u8>,
    rx_err: u8,
    /// From the first ARM command after a HELLO to the first telemetry that says ARMED (rig clock).
    arming: Duration,
    /// The telemetry period after HELLO asked for 65 ms, from the frames' t_us (the median).
    slow_period_us: Option<u32>,
}

fn names(s: u8) -> String {
    let bits = [
        (status::ARMED, "ARMED"),
        (status::FAULT_WDT, "WDT"),
        (status::FAULT_ANGLE, "ANGLE"),
        (status::FAULT_ESTOP, "ESTOP"),
        (status::RX_ERR, "RX_ERR"),
        (status::JUST_BOOTED, "JUST_BOOTED"),
        (status::ARMING, "ARMING"),
    ];
    let v: Vec<&str> = bits.iter().filter(|(b, _)| s & b != 0).map(|(_, n)| *n).collect();
    if v.is_empty() {
        "idle".into()
    } else {
        v.join("|")
    }
}

/// The watchdog the script asks for while it commands the rig (the rig clamps to 20-500 ms).
const WATCHDOG_MS: u16 = 400;

/// Waits (up to `max`) for telemetry that shows the rig idle: after a HELLO, before arming,
/// so that the idle state is reported by both rigs whatever the host's scheduling (the
/// emulator, descheduled, once handled the HELLO and the first ARM commands between two
/// telemetry frames and never reported idle).
fn idle(h: &Host, max: Duration) {
    let until = Instant::now() + max;
    while h.latest().is_none_or(|t| t.status != 0) && Instant::now() < until {
        std::thread::sleep(Duration::from_millis(2));
    }
}

/// From the last telemetry sent before the rig handled the first ARM command to the first
/// that says ARMED, on the rig's own clock (t_us): a host's wall clock is no measure of
/// simulated time on a loaded machine, where simavr runs behind real time and then catches
/// up. The first frame is stamped before the command arrived, so 200 ms is a strict bound.
fn arming_time(tlm: &[Tlm], first_arm: u16) -> Duration {
    let since = |t: &Tlm| t.ack_seq.wrapping_sub(first_arm) < 0x8000;
    let at = tlm.iter().position(since).expect("telemetry after the first ARM");
    let from = tlm[..at].last().expect("telemetry before the first ARM").t_us;
    let armed = tlm[at..].iter().find(|t| t.status & status::ARMED != 0).expect("ARMED").t_us;
    Duration::from_micros(u64::from(armed.wrapping_sub(from)))
}

fn play(path: &str) -> Record {
    let mut h = Host::open(path);
    let wait = Duration::from_secs(1);
    std::thread::sleep(Duration::from_millis(100));
    // 1. ARM before any HELLO: refused.
    h.cmds_for(Duration::from_millis(300), ARM, 1000, 1000);
    // 2. HELLO, with a 400 ms watchdog: the phases below must not trip it when this host
    // pauses (a busy 2-core machine deschedules it for over 100 ms now and then; with the
    // 100 ms watchdog the script once saw a WDT the firmware and the emulator did not share).
    let mut acks = vec![h.hello_ack(WATCHDOG_MS, 2000, None, wait)];
    idle(&h, wait);
    // 3. Arm: off pulses until ARMED.
    let first_arm = h.cmd(ARM, 1000, 1000);
    assert!(h.cmds_until(ARM, 1000, 1000, status::ARMED, wait), "never armed");
    let arming = arming_time(&h.telemetry(), first_arm);
    // 4. Pulses, then out of range ones (clamped by the rig).
    h.cmds_for(Duration::from_millis(100), ARM, 1500, 1200);
    h.cmds_for(Duration::from_millis(50), ARM, 2500, 500);
    // 5. A corrupted frame, a truncated one, and a frame of a type the rig does not take.
    let mut bad = Frame::Cmd(Cmd { seq: 900, flags: ARM, pulse_a_us: 1000, pulse_b_us: 1000 }).encode();
    bad[4] ^= 0x21;
    h.raw(&bad);
    let whole = Frame::Cmd(Cmd { seq: 901, flags: ARM, pulse_a_us: 1000, pulse_b_us: 1000 }).encode();
    h.raw(&[&whole[..5], &[0]].concat());
    let tlm = Tlm { seq: 1, t_us: 0, enc_count: 0, ack_seq: 0, status: 0, rx_err: 0 };
    h.raw(&Frame::Tlm(tlm).encode());
    h.cmds_for(Duration::from_millis(50), ARM, 1000, 1000);
    // 6. ESTOP latches: ARM commands afterwards do nothing.
    h.cmd(ESTOP, 1000, 1000);
    h.cmds_for(Duration::from_millis(100), ARM, 1500, 1500);
    // 7. A new HELLO clears it; arm again, then go silent until the watchdog trips.
    acks.push(h.hello_ack(WATCHDOG_MS, 2000, None, wait));
    idle(&h, wait);
    assert!(h.cmds_until(ARM, 1000, 1000, status::ARMED, wait), "never re-armed");
    std::thread::sleep(Duration::from_millis(2 * u64::from(WATCHDOG_MS)));
    // 8. A 65 ms telemetry period (33 ticks, 66000 us, which wrapped a u16 before): the rig gives its longest, 64 ms.
    acks.push(h.hello_ack(100, 65_000, None, wait));
    let n = h.telemetry().len();
    std::thread::sleep(Duration::from_millis(600));
    let slow: Vec<Tlm> = h.telemetry()[n..].to_vec();
    // The median period: one frame the emulator's thread sent late on a loaded machine moves
    // one difference (seen: 62.3 ms), not the rig's period.
    let mut periods: Vec<u32> = slow.windows(2).map(|w| w[1].t_us.wrapping_sub(w[0].t_us)).collect();
    periods.sort_unstable();
    let slow_period_us = periods.get(periods.len() / 2).copied();
    // 9. An angle limit of 10 counts around a zero 500 counts away: the arm is outside it.
    acks.push(h.hello_ack(100, 2000, Some((10, 500)), wait));
    h.cmds_for(Duration::from_millis(300), ARM, 1000, 1000);
    // 10. A plain HELLO clears everything.
    acks.push(h.hello_ack(100, 2000, None, wait));
    std::thread::sleep(Duration::from_millis(50));
    let tlm = h.telemetry();
    let mut states: Vec<u8> = tlm.iter().map(|t| t.status).collect();
    states.dedup();
    let rx_err = tlm.last().map_or(0, |t| t.rx_err);
    Record { acks, states, rx_err, arming, slow_period_us }
}

#[test]
fn the_emulator_and_the_firmware_in_simavr_answer_one_script_alike() {
    let emu = spawn(EmulatorConfig::default()).expect("emulator");
    let e = play(&emu.path);
    emu.stop();
    let sim = RigSim::start("conformance", &["--duration", "30"]);
    let f = play(&sim.path);
    drop(sim);
    let show = |r: &Record| r.states.iter().map(|&s| names(s)).collect::<Vec<_>>().join(" -> ");
    eprintln!("emulator: {}\nfirmware: {}", show(&e), show(&f));
    // The seq echoes differ (how many commands a timed phase sent); every other field agrees.
    let fields = |r: &Record| r.acks.iter().map(|a| a.map(|a| HelloAck { seq: 0, ..a })).collect::<Vec<_>>();
    assert_eq!(fields(&e), fields(&f), "HELLO_ACKs");
    assert!(f.acks.iter().all(Option::is_some), "every HELLO is answered");
    assert_eq!(show(&e), show(&f), "status sequences");
    // Expected, written out: boot, refused ARM, HELLO, arming, armed (with one RX_ERR report
    // for the three bad frames), ESTOP latched, HELLO, arming, armed, watchdog, HELLO,
    // the angle limit, HELLO.
    assert_eq!(
        show(&f),
        "JUST_BOOTED -> idle -> ARMING -> ARMED -> ARMED|RX_ERR -> ARMED -> ESTOP -> idle -> ARMING -> ARMED -> WDT -> \
         idle -> ANGLE -> idle"
    );
    assert_eq!((e.rx_err, f.rx_err), (3, 3), "bad frames counted");
    let ack = |r: &Record, i: usize| r.acks[i].expect("ack");
    assert_eq!(ack(&f, 2).tlm_period_us, 64_000, "the longest period, not a wrapped one");
    assert_eq!(ack(&f, 3).angle_limit_counts, 10);
    assert_eq!(ack(&f, 4).angle_limit_counts, 640, "each HELLO sets the limit");
    // The firmware reads t_us a few cycles after its tick: within 40 us of 64 ms. The emulator
    // stamps the wall clock from a loop that polls the pty every 1 ms: within 1.5 ms.
    assert!(f.slow_period_us.is_some_and(|p| p.abs_diff(64_000) <= 40), "firmware {:?}", f.slow_period_us);
    assert!(e.slow_period_us.is_some_and(|p| p.abs_diff(64_000) <= 1500), "emulator {:?}", e.slow_period_us);
    // Arming needs 200 ms of off pulses on both (on the rig's clock, see arming_time); the
    // host's loop and the pty add up to ~60 ms.
    for (who, r) in [("emulator", &e), ("firmware", &f)] {
        assert!(r.arming >= Duration::from_millis(200), "{who} armed after {:?}", r.arming);
        assert!(r.arming <= Duration::from_millis(300), "{who} armed after {:?}", r.arming);
    }
}
