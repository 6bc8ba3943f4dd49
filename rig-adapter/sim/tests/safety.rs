//! The firmware's safety rules, read from its pins in simulated time (rig-sim's trace: every
//! pulse change, every frame each side received, with its cycle). The host side is a script
//! on the pseudo-terminal; every time below is simulated time from the trace.

mod common;

use std::process::Command;
use std::time::Duration;

use common::{firmware_elf, Event, Host, RigSim, ARM, ESTOP};
use rig_adapter::protocol::status;

/// One tick of the firmware (its checks run at 500 Hz) and one PWM period (a new OCR1x takes
/// effect at the next period, 400 Hz): the latency from a decision to the pin.
const TICK: f64 = 0.002;
const PWM_PERIOD: f64 = 0.0025;
/// From the trace's stamp of a command to the firmware handling it: the trace stamps a frame
/// when rig-sim hands its last byte to the simulated UART, which clocks the bytes it was handed
/// at once in at 40 us each (250 kbaud; a CMD frame is about 12 bytes on the wire), and the main loop takes
/// the frame up to one iteration later (~250 us). Seen: a watchdog off 104.7 ms after the stamp
/// with 100 ms + TICK + PWM_PERIOD = 104.5 ms.
const RX_LATENCY: f64 = 12.0 * 40e-6 + 250e-6;

fn host_cmds(ev: &[Event]) -> impl Iterator<Item = &Event> {
    ev.iter().filter(|e| e.kind == "host" && e.detail.starts_with("cmd "))
}

fn first(ev: &[Event], after: f64, f: impl Fn(&Event) -> bool) -> Option<&Event> {
    ev.iter().find(|e| e.t > after && f(e))
}

fn is_hello(e: &Event) -> bool {
    e.kind == "host" && e.detail.starts_with("hello ")
}

fn is_on(e: &Event) -> bool {
    e.kind == "pulse" && !e.pulses_at(1000.0)
}

/// Every pulse in the trace lies in [1000, 2000] us.
fn assert_in_range(ev: &[Event]) {
    for e in ev.iter().filter(|e| e.kind == "pulse") {
        for ch in ["a", "b"] {
            let w = e.field(ch).expect("pulse width");
            assert!((1000.0..=2000.0).contains(&w), "pulse {ch} = {w} us at {:.4} s", e.t);
        }
    }
}

#[test]
fn the_pulses_stay_off_from_boot_until_armed_and_arming_needs_200_ms_of_off_pulses() {
    let sim = RigSim::start("arming", &["--duration", "6"]);
    let mut h = Host::open(&sim.path);
    // ARM with a pulse, then ARM with the off pulse, both before any HELLO: refused.
    h.cmds_for(Duration::from_millis(200), ARM, 1500, 1500);
    h.cmds_for(Duration::from_millis(300), ARM, 1000, 1000);
    h.cmds_for(Duration::from_millis(100), ARM, 1500, 1500);
    // A 400 ms watchdog: the subject is the dwell, and a host paused past a 100 ms one on a
    // busy machine would latch a fault mid-script.
    assert!(h.hello_ack(400, 2000, None, Duration::from_secs(5)).is_some());
    // A pulse while disarmed, and an interrupted dwell (150 ms off, then a pulse).
    h.cmds_for(Duration::from_millis(200), ARM, 1500, 1500);
    h.cmds_for(Duration::from_millis(150), ARM, 1000, 1000);
    h.cmds_for(Duration::from_millis(100), ARM, 1500, 1500);
    // Now a full dwell, then a pulse.
    assert!(h.cmds_until(ARM, 1000, 1000, status::ARMED, Duration::from_secs(5)));
    h.cmds_for(Duration::from_millis(200), ARM, 1500, 1300);
    h.cmd(0, 1000, 1000);
    std::thread::sleep(Duration::from_millis(150));
    drop(h);
    let ev = sim.finish(Duration::from_millis(0));
    let boot = ev.iter().find(|e| e.kind == "boot").expect("boot");
    let first_pulse = ev.iter().find(|e| e.kind == "pulse").expect("a pulse");
    assert!(first_pulse.pulses_at(1000.0), "the first pulse is the off pulse: {first_pulse:?}");
    assert!(first_pulse.t - boot.t <= PWM_PERIOD + 1e-4, "the off pulse from the first PWM period");
    let hello = ev.iter().find(|e| is_hello(e)).expect("hello");
    let on = first(&ev, 0.0, is_on).expect("the motors went on once armed");
    assert!(on.t > hello.t, "no pulse before the HELLO");
    // The run of off-pulse ARM commands before the first pulse: the one that armed the rig
    // came at least 200 ms after the run's first.
    let cmds: Vec<&Event> = host_cmds(&ev).filter(|e| e.t < on.t).collect();
    let arm_off =
        |e: &Event| e.field("flags") == Some(1.0) && e.field("a") == Some(1000.0) && e.field("b") == Some(1000.0);
    let last_off = cmds.iter().rposition(|e| arm_off(e)).expect("ARM commands");
    let run_start = cmds[..last_off].iter().rposition(|e| !arm_off(e)).map_or(0, |i| i + 1);
    let dwell = cmds[last_off].t - cmds[run_start].t;
    assert!(dwell >= 0.2, "armed after {dwell:.4} s of off pulses");
    assert!(on.field("a") == Some(1500.0) && on.field("b") == Some(1300.0), "{on:?}");
    // Disarm (ARM = 0) turns the pulses off within a tick and a PWM period.
    let disarm = host_cmds(&ev).find(|e| e.field("flags") == Some(0.0) && e.t > on.t).expect("the disarm");
    let off = first(&ev, on.t, |e| e.pulses_at(1000.0)).expect("off again");
    assert!(off.t - disarm.t <= RX_LATENCY + TICK + PWM_PERIOD, "off {:.4} s after the disarm", off.t - disarm.t);
    assert_in_range(&ev);
}

#[test]
fn after_the_host_goes_silent_the_pulses_are_off_within_the_watchdog_and_a_tick() {
    let sim = RigSim::start("watchdog", &["--duration", "12"]);
    let mut h = Host::open(&sim.path);
    // The HELLO of each trial that armed (a trial a host pause broke while arming starts over
    // with a new HELLO; see the check of those below).
    let mut trials = Vec::new();
    for watchdog_ms in [30u16, 100] {
        trials.push(h.arm(watchdog_ms, None));
        h.cmds_for(Duration::from_millis(150), ARM, 1600, 1600);
        std::thread::sleep(Duration::from_millis(300));
    }
    drop(h);
    let ev = sim.finish(Duration::from_millis(0));
    let mut checked = Vec::new();
    let hellos: Vec<&Event> = ev.iter().filter(|e| is_hello(e)).collect();
    for (i, hello) in hellos.iter().enumerate() {
        let watchdog = hello.field("watchdog_ms").expect("watchdog") / 1e3;
        let end = hellos.get(i + 1).map_or(f64::MAX, |e| e.t);
        let cmds: Vec<&Event> = host_cmds(&ev).filter(|e| e.t > hello.t && e.t < end).collect();
        if !hello.field("seq").is_some_and(|s| trials.contains(&(s as u16))) {
            // A broken trial: the firmware latched its watchdog fault because the host really
            // was silent for longer than the watchdog (in simulated time) while arming.
            let gap = cmds.windows(2).map(|w| w[1].t - w[0].t).fold(0.0, f64::max);
            eprintln!("watchdog {watchdog} s: a trial broken by a {gap:.4} s host pause, started over");
            assert!(gap > watchdog, "a trial failed to arm with no host pause over the watchdog ({gap:.4} s)");
            assert!(first(&ev, hello.t, is_on).is_none_or(|e| e.t > end), "pulses in a trial that never armed");
            continue;
        }
        let on = first(&ev, hello.t, is_on).expect("motors on");
        let off = first(&ev, on.t, |e| e.pulses_at(1000.0)).expect("off");
        // The host's last command before the pulses went off: the end of the script's commands,
        // or the start of a pause a busy machine put in them (the watchdog is just as due then).
        let last_cmd = cmds.iter().rfind(|e| e.t < off.t).expect("commands");
        let after = off.t - last_cmd.t;
        eprintln!("watchdog {watchdog} s: pulses off {after:.4} s after the last command");
        assert!(after > watchdog, "off before the watchdog ran out ({after:.4} s)");
        assert!(after <= watchdog + RX_LATENCY + TICK + PWM_PERIOD, "off {after:.4} s after the last command");
        checked.push(watchdog);
    }
    assert_eq!(checked, [0.03, 0.1]);
    assert_in_range(&ev);
}

#[test]
fn estop_and_the_angle_limit_latch_the_off_pulse_until_a_new_hello() {
    let sim = RigSim::start("latch", &["--duration", "8"]);
    let mut h = Host::open(&sim.path);
    let wait = Duration::from_secs(5);
    // A 400 ms watchdog throughout: the subject is the latches, and a host paused past a
    // shorter one on a busy machine would latch the watchdog's fault instead.
    let mut acked = Vec::new();
    // ESTOP while running, then ARM commands with a pulse: nothing moves.
    acked.extend(h.hello_ack(400, 2000, None, wait).map(|a| a.seq));
    assert!(h.cmds_until(ARM, 1000, 1000, status::ARMED, wait));
    h.cmds_for(Duration::from_millis(100), ARM, 1100, 1000);
    h.cmd(ESTOP, 1000, 1000);
    h.cmds_for(Duration::from_millis(300), ARM, 1400, 1000);
    h.cmds_for(Duration::from_millis(300), ARM, 1000, 1000);
    h.cmds_for(Duration::from_millis(100), ARM, 1400, 1000);
    // An angle limit of 40 counts (6 deg) from where the arm rests; full thrust on one motor
    // swings the arm through it.
    let zero = h.latest().expect("telemetry").enc_count;
    acked.extend(h.hello_ack(400, 2000, Some((40, zero)), wait).map(|a| a.seq));
    assert!(h.cmds_until(ARM, 1000, 1000, status::ARMED, wait));
    assert!(h.cmds_until(ARM, 2000, 1000, status::FAULT_ANGLE, Duration::from_secs(2)), "the limit never tripped");
    h.cmds_for(Duration::from_millis(300), ARM, 2000, 1000);
    h.cmds_for(Duration::from_millis(300), ARM, 1000, 1000);
    h.cmds_for(Duration::from_millis(100), ARM, 2000, 1000);
    // A new HELLO clears the latch, and arming starts over (nothing moves without it).
    acked.extend(h.hello_ack(400, 2000, None, wait).map(|a| a.seq));
    assert_eq!(acked.len(), 3, "a HELLO went unanswered");
    h.cmds_for(Duration::from_millis(100), ARM, 1400, 1000);
    drop(h);
    let ev = sim.finish(Duration::from_millis(0));
    let estop = host_cmds(&ev).find(|e| e.field("flags") == Some(2.0)).expect("estop");
    // The HELLOs that were answered (one more is sent only if an answer took over a second).
    let hellos: Vec<f64> = ev
        .iter()
        .filter(|e| is_hello(e) && e.field("seq").is_some_and(|s| acked.contains(&(s as u16))))
        .map(|e| e.t)
        .collect();
    assert_eq!(hellos.len(), 3);
    let off = first(&ev, estop.t, |e| e.pulses_at(1000.0)).expect("off after ESTOP");
    assert!(off.t - estop.t <= PWM_PERIOD + 1e-3, "off {:.4} s after ESTOP", off.t - estop.t);
    assert!(first(&ev, off.t, is_on).is_none_or(|e| e.t > hellos[1]), "a pulse between ESTOP and HELLO");
    let trip = ev
        .iter()
        .find(|e| {
            e.kind == "rig" && e.t > hellos[1] && e.field("status").is_some_and(|s| s as u8 & status::FAULT_ANGLE != 0)
        })
        .expect("FAULT_ANGLE in telemetry");
    let count = trip.field("count").expect("count");
    assert!(count.abs() > 40.0, "tripped at count {count}");
    let off = first(&ev, trip.t - TICK, |e| e.pulses_at(1000.0)).expect("off after the trip");
    assert!(off.t - trip.t <= PWM_PERIOD, "off {:.4} s after the trip was reported", off.t - trip.t);
    assert!(first(&ev, off.t, is_on).is_none(), "a pulse after the angle trip");
    assert_in_range(&ev);
}

#[test]
fn time_never_jumps_back_and_arming_takes_200_ms_at_any_command_phase() {
    let sim = RigSim::start("phases", &["--duration", "30", "--seed", "7"]);
    let mut h = Host::open(&sim.path);
    let mut rng = 0x2545_F491_4F6C_DD1Du64;
    let mut next = move || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        rng
    };
    // The HELLO of each trial that armed; a trial a host pause broke starts over (checked below).
    let mut trials = Vec::new();
    for _ in 0..12 {
        // A 400 ms watchdog: the subject is the arming dwell. Bursts of ARM commands at random
        // phases of the 2 ms tick (50-1950 us apart), for up to 5 s of wall time (arming is
        // 200 ms of simulated time, and a loaded machine runs simavr slower than real time).
        let mut gap = || Duration::from_micros(50 + next() % 1900);
        let seq = (0..5).find_map(|_| h.try_arm(400, None, Duration::from_secs(5), &mut gap));
        trials.push(seq.expect("the rig did not arm in five trials"));
        h.cmds_for(Duration::from_millis(20), 0, 1000, 1000);
    }
    drop(h);
    let ev = sim.finish(Duration::from_millis(0));
    let hellos: Vec<&Event> = ev.iter().filter(|e| is_hello(e)).collect();
    let mut checked = 0;
    for (i, hello) in hellos.iter().enumerate() {
        let (t, end) = (hello.t, hellos.get(i + 1).map_or(f64::MAX, |e| e.t));
        let cmds: Vec<&Event> = host_cmds(&ev).filter(|e| e.t > t && e.t < end).collect();
        let armed = ev.iter().find(|e| {
            e.kind == "rig" && e.t > t && e.t < end && e.field("status").is_some_and(|s| s as u8 & status::ARMED != 0)
        });
        if !hello.field("seq").is_some_and(|s| trials.contains(&(s as u16))) {
            // Broken by the host: silent for longer than the watchdog, and never armed.
            let gap = cmds.windows(2).map(|w| w[1].t - w[0].t).fold(0.0, f64::max);
            eprintln!("a trial broken by a {gap:.4} s host pause, started over");
            assert!(gap > 0.4, "trial {i} failed to arm with no host pause over the watchdog ({gap:.4} s)");
            assert!(armed.is_none(), "trial {i} armed and was still started over");
            continue;
        }
        let first_arm = cmds.iter().find(|e| e.field("flags") == Some(1.0)).expect("arm");
        let dwell = armed.expect("armed").t - first_arm.t;
        assert!(dwell >= 0.2, "trial {i}: armed {dwell:.5} s after the first ARM");
        checked += 1;
    }
    assert_eq!(checked, 12);
    // The firmware's clock in telemetry only moves forward, one tick at a time (read after
    // the tick's flag, so late by up to one loop iteration: measured up to ~250 us).
    let t_us: Vec<f64> = ev.iter().filter(|e| e.kind == "rig").filter_map(|e| e.field("t_us")).collect();
    assert!(t_us.len() > 1000);
    for w in t_us.windows(2) {
        let d = w[1] - w[0];
        assert!(d > 0.0 && (d - 2000.0).abs() <= 400.0, "t_us went from {} to {}", w[0], w[1]);
    }
}

#[test]
fn random_bytes_and_frames_for_a_minute_never_move_a_pulse_out_of_range() {
    let out = Command::new(env!("CARGO_BIN_EXE_rig-sim"))
        .arg("--elf")
        .arg(firmware_elf())
        .args(["--fuzz-uart", "60", "--seed", "11"])
        .output()
        .expect("rig-sim");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let s: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON summary");
    eprintln!("{s}");
    assert_eq!(s["out_of_range"], false, "{s}");
    assert!(s["pulse_min_us"].as_f64() == Some(1000.0) && s["pulse_max_us"].as_f64() == Some(2000.0), "{s}");
    // The firmware never hung or reset (its 60 ms AVR watchdog would reboot it).
    assert_eq!(s["boots"], 1, "{s}");
    assert!(s["pwm_periods"].as_u64().is_some_and(|n| n >= 60 * 400 - 10), "{s}");
    // Abused and driven: random bytes, and drive phases that armed the rig (pulses up to 2000).
    assert!(s["random_bytes"].as_u64().is_some_and(|n| n > 50_000), "{s}");
    assert!(s["drive_phases"].as_u64().is_some_and(|n| n > 10), "{s}");
}
