//! The RigAdapter model through the FMI layer in-process, against the emulator on a real
//! pseudo-terminal: the normal lifecycle and every row of RIG.md's fault table. Each case
//! checks the status, that the emulator's last frames are STOP frames, and that no thread
//! or file descriptor is left behind.
// Tests call the FMI C functions directly, with arguments built to the FMI 2.0 contract (or
// breaking it on purpose, which the layer must survive): that contract is every block's reason.
#![allow(clippy::undocumented_unsafe_blocks)]

#[path = "../../tests/common/inproc.rs"]
mod inproc;

use std::ffi::CString;
use std::time::{Duration, Instant};

use inproc::{vr, Inst};
use rig_adapter::emulator::{spawn, EmulatorConfig, EmulatorHandle, FaultPlan};
use rig_adapter::model::RigAdapter;
use rig_adapter::params::RigParams;
use rig_adapter::protocol::{Cmd, Frame};
use vtol_fmi::fmi2::api;
use vtol_fmi::fmi2::ffi::{status_kind, Fmi2Status};

type Rig = Inst<RigAdapter>;

/// The cases count this process's threads and descriptors: they run one at a time.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn fds() -> usize {
    std::fs::read_dir("/proc/self/fd").map(|d| d.count()).unwrap_or(0)
}

/// Threads of the rig's link and of the emulator (by name: libtest's own threads come and go).
fn threads() -> usize {
    std::fs::read_dir("/proc/self/task")
        .map(|d| {
            d.filter_map(Result::ok)
                .filter(|t| std::fs::read_to_string(t.path().join("comm")).is_ok_and(|c| c.trim().starts_with("rig-")))
                .count()
        })
        .unwrap_or(0)
}

fn set_string(rig: &Rig, name: &str, value: &str) -> Fmi2Status {
    let v = CString::new(value).unwrap();
    let r = vr::<RigAdapter>(name);
    unsafe { api::set_string::<RigAdapter>(rig.c, &r, 1, [v.as_ptr()].as_ptr()) }
}

fn set_reals(rig: &Rig, pairs: &[(&str, f64)]) {
    for (n, v) in pairs {
        assert_eq!(rig.set_real(&[vr::<RigAdapter>(n)], &[*v]), Fmi2Status::Ok, "{n}");
    }
}

/// A rig instance configured for the emulator at `path` (short timeouts for tests).
fn rig_for(path: &str) -> Rig {
    let rig = Rig::new("rig");
    configure(&rig, path);
    rig
}

/// The test settings (again after fmi2Reset, which restores every start value).
fn configure(rig: &Rig, path: &str) {
    assert_eq!(set_string(rig, "port", path), Fmi2Status::Ok);
    // Generous timing (RIG.md: a 2-core machine running the emulator, the test and the
    // reader at once shows pauses of tens of ms): comm_timeout and the rig watchdog at 0.3 s.
    set_reals(rig, &[("arm_delay", 0.05), ("hello_timeout", 1.0), ("comm_timeout", 0.3), ("max_lateness", 0.25)]);
    assert_eq!(rig.set_integer(&[vr::<RigAdapter>("rig_watchdog_ms")], &[300]), Fmi2Status::Ok);
}

fn start(rig: &Rig) -> Fmi2Status {
    assert_eq!(rig.setup(None), Fmi2Status::Ok);
    assert_eq!(rig.enter_init(), Fmi2Status::Ok);
    rig.exit_init()
}

fn is_stop(f: &Frame) -> bool {
    matches!(f, Frame::Cmd(Cmd { flags: 0, pulse_a_us: 1000, pulse_b_us: 1000, .. }))
}

/// The emulator's last three received frames become STOP frames. The emulator reads on its
/// own thread, which this VM can deschedule for tens of ms: what the adapter wrote before
/// returning gets up to 1 s to arrive.
fn assert_last_frames_stop(emu: &EmulatorHandle) {
    let until = Instant::now() + Duration::from_secs(1);
    loop {
        let last = emu.last_frames(3);
        if last.len() == 3 && last.iter().all(is_stop) {
            return;
        }
        assert!(Instant::now() < until, "last frames {last:?}");
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Steps with u until `n` steps ran or a step fails; returns the last status.
fn run(rig: &Rig, n: usize, u: f64) -> (Fmi2Status, usize) {
    let u_vr = vr::<RigAdapter>("u");
    for k in 0..n {
        assert_eq!(rig.set_real(&[u_vr], &[u]), Fmi2Status::Ok);
        let s = rig.step(k as f64 * 0.002, 0.002);
        if s != Fmi2Status::Ok && s != Fmi2Status::Warning {
            return (s, k);
        }
    }
    (Fmi2Status::Ok, n)
}

/// Runs `body` with an emulator, then checks that nothing leaked.
fn with_emulator(faults: FaultPlan, body: impl FnOnce(&EmulatorHandle)) {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let (fd0, th0) = (fds(), threads());
    let emu = spawn(EmulatorConfig { faults, ..Default::default() }).expect("emulator");
    body(&emu);
    emu.stop();
    std::thread::sleep(Duration::from_millis(20));
    assert_eq!(fds(), fd0, "file descriptors leaked");
    assert_eq!(threads(), th0, "threads leaked");
    assert_eq!(th0, 0);
}

#[test]
fn normal_run_moves_the_arm_and_terminate_stops_the_motors() {
    with_emulator(FaultPlan::default(), |emu| {
        let rig = rig_for(&emu.path);
        assert_eq!(start(&rig), Fmi2Status::Ok, "{}", rig.log_text());
        let (s, k) = run(&rig, 500, 4.0);
        assert_eq!((s, k), (Fmi2Status::Ok, 500), "{}", rig.log_text());
        let (_, th) = rig.get_real(&[vr::<RigAdapter>("theta")]);
        assert!(th[0] > 0.05, "theta after 1 s at 4 V: {}", th[0]);
        assert_eq!(rig.terminate(), Fmi2Status::Ok);
        assert_last_frames_stop(emu);
        drop(rig);
    });
}

#[test]
fn a_port_left_at_its_default_comes_from_rig_adapter_port_and_the_log_says_so() {
    with_emulator(FaultPlan::default(), |emu| {
        // A master that cannot set the String parameter leaves it at its default.
        std::env::set_var("RIG_ADAPTER_PORT", &emu.path);
        let rig = Rig::new("rig");
        configure(&rig, &RigParams::default().port);
        let s = start(&rig);
        std::env::remove_var("RIG_ADAPTER_PORT");
        assert_eq!(s, Fmi2Status::Ok, "{}", rig.log_text());
        let log = rig.log_text();
        assert!(
            log.contains(&format!("using port {} from the environment variable RIG_ADAPTER_PORT", emu.path)),
            "{log}"
        );
        // After the zero capture the rig gets its own limit around that zero (protocol 1.1):
        // theta_limit 1.4 rad is 535 counts, 5 % and two counts more is 564.
        assert!(log.contains("rig angle limit: 564 counts"), "{log}");
        let hellos: Vec<_> = emu
            .last_frames(10_000)
            .into_iter()
            .filter_map(|f| match f {
                Frame::Hello(h) => Some(h),
                _ => None,
            })
            .collect();
        assert_eq!(hellos.first().map(|h| h.zero_count), Some(None), "the first HELLO is the 1.0 form");
        assert!(hellos.last().is_some_and(|h| h.zero_count.is_some() && h.angle_limit_counts == 564), "{hellos:?}");
        assert_eq!(rig.terminate(), Fmi2Status::Ok);
        drop(rig);
    });
}

#[test]
fn port_missing_fails_initialisation_with_hints() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let rig = rig_for("/dev/does-not-exist-rig");
    assert_eq!(start(&rig), Fmi2Status::Error);
    let log = rig.log_text();
    assert!(log.contains("/dev/does-not-exist-rig") && log.contains("dialout"), "{log}");
}

#[test]
fn wrong_device_times_out_the_handshake() {
    with_emulator(FaultPlan { silent: true, ..Default::default() }, |emu| {
        let rig = rig_for(&emu.path);
        assert_eq!(start(&rig), Fmi2Status::Error);
        assert!(rig.log_text().contains("no valid HELLO_ACK"), "{}", rig.log_text());
        // Shown only if the test fails: whether the STOP frames could be written.
        eprintln!("rig log:\n{}", rig.log_text());
        assert_last_frames_stop(emu);
    });
}

#[test]
fn protocol_mismatch_fails_initialisation() {
    with_emulator(FaultPlan { wrong_version: Some(2), ..Default::default() }, |emu| {
        let rig = rig_for(&emu.path);
        assert_eq!(start(&rig), Fmi2Status::Error);
        assert!(rig.log_text().contains("protocol 2.1"), "{}", rig.log_text());
        assert_last_frames_stop(emu);
    });
    with_emulator(FaultPlan::default(), |emu| {
        let rig = rig_for(&emu.path);
        assert_eq!(rig.set_integer(&[vr::<RigAdapter>("encoder_cpr")], &[1024]), Fmi2Status::Ok);
        assert_eq!(start(&rig), Fmi2Status::Error);
        assert!(rig.log_text().contains("encoder_cpr = 1024"), "{}", rig.log_text());
    });
}

#[test]
fn single_bad_frames_and_dropped_frames_are_counted_not_fatal() {
    with_emulator(FaultPlan { corrupt_every: 7, drop_every: 5, seed: 42, ..Default::default() }, |emu| {
        let rig = rig_for(&emu.path);
        assert_eq!(start(&rig), Fmi2Status::Ok, "{}", rig.log_text());
        let (s, k) = run(&rig, 300, 2.0);
        assert_eq!((s, k), (Fmi2Status::Ok, 300), "{}", rig.log_text());
        let mut errs = [0i32];
        let r = vr::<RigAdapter>("crc_errors");
        unsafe { api::get_integer::<RigAdapter>(rig.c, &r, 1, errs.as_mut_ptr()) };
        assert!(errs[0] > 10, "crc_errors {}", errs[0]);
        assert_eq!(rig.terminate(), Fmi2Status::Ok);
        assert_last_frames_stop(emu);
    });
}

fn fault_case(plan: FaultPlan, want: Fmi2Status, message: &str) {
    with_emulator(plan, |emu| {
        let rig = rig_for(&emu.path);
        assert_eq!(start(&rig), Fmi2Status::Ok, "{}", rig.log_text());
        let (s, k) = run(&rig, 2500, 1.0);
        assert_eq!(s, want, "step {k}: {}", rig.log_text());
        assert!(rig.log_text().contains(message), "{}", rig.log_text());
        drop(rig);
        if !message.contains("unplugged") {
            assert_last_frames_stop(emu);
        }
    });
}

#[test]
fn many_consecutive_bad_frames_stop_the_motors() {
    fault_case(
        FaultPlan { corrupt_all_from: Some(0.8), ..Default::default() },
        Fmi2Status::Error,
        "consecutive bad frames",
    );
}

#[test]
fn telemetry_timeout_stops_the_motors() {
    fault_case(FaultPlan { stall: Some((0.8, 2.0)), ..Default::default() }, Fmi2Status::Error, "telemetry timeout");
}

#[test]
fn rig_reset_mid_run_is_an_error_named_a_reset() {
    // The telemetry times out first (comm_timeout) while the rig boots; the adapter waits for it
    // to come back and names the reset, whatever comm_timeout is.
    fault_case(FaultPlan { reset_at: Some(0.8), ..Default::default() }, Fmi2Status::Error, "the rig reset");
}

#[test]
fn unplug_is_an_error_that_says_stop_was_impossible() {
    fault_case(FaultPlan { unplug_at: Some(0.8), ..Default::default() }, Fmi2Status::Error, "unplugged");
}

#[test]
fn rig_watchdog_trip_is_an_error() {
    fault_case(FaultPlan { ignore_commands_from: Some(0.8), ..Default::default() }, Fmi2Status::Error, "FAULT_WDT");
}

#[test]
fn angle_limit_terminates_with_discard() {
    with_emulator(FaultPlan::default(), |emu| {
        let rig = rig_for(&emu.path);
        set_reals(&rig, &[("theta_limit", 0.3)]);
        assert_eq!(start(&rig), Fmi2Status::Ok, "{}", rig.log_text());
        let (s, k) = run(&rig, 3000, 12.0);
        assert_eq!(s, Fmi2Status::Discard, "step {k}: {}", rig.log_text());
        assert!(rig.log_text().contains("theta_limit"), "{}", rig.log_text());
        let mut terminated = 0;
        unsafe { api::get_boolean_status::<RigAdapter>(rig.c, status_kind::TERMINATED, &mut terminated) };
        assert_eq!(terminated, 1);
        drop(rig);
        assert_last_frames_stop(emu);
    });
}

#[test]
fn nan_input_stops_and_out_of_range_clamps_with_a_warning() {
    with_emulator(FaultPlan::default(), |emu| {
        let rig = rig_for(&emu.path);
        assert_eq!(start(&rig), Fmi2Status::Ok);
        assert_eq!(rig.set_real(&[vr::<RigAdapter>("u")], &[50.0]), Fmi2Status::Ok);
        assert_eq!(rig.step(0.0, 0.002), Fmi2Status::Warning);
        let (_, ua) = rig.get_real(&[vr::<RigAdapter>("u_applied")]);
        assert_eq!(ua[0], 12.0);
        // NaN is refused at fmi2SetReal (not stored) and stops the motors at once.
        assert_eq!(rig.set_real(&[vr::<RigAdapter>("u")], &[f64::NAN]), Fmi2Status::Error);
        std::thread::sleep(Duration::from_millis(20));
        assert_last_frames_stop(emu);
        drop(rig);
        assert_last_frames_stop(emu);
    });
}

/// A master that ignores the fmi2Error of a NaN input and keeps stepping never re-arms the
/// rig: the stop is latched, the next step sends ESTOP and fails (issue 11's safety review).
#[test]
fn a_nan_stop_is_latched_and_never_re_armed() {
    with_emulator(FaultPlan::default(), |emu| {
        let rig = rig_for(&emu.path);
        assert_eq!(start(&rig), Fmi2Status::Ok);
        assert_eq!(run(&rig, 10, 0.0).0, Fmi2Status::Ok);
        let before = emu.last_frames(1_000_000).len();
        assert_eq!(rig.set_real(&[vr::<RigAdapter>("u")], &[f64::NAN]), Fmi2Status::Error);
        assert_eq!(rig.step(10.0 * 0.002, 0.002), Fmi2Status::Error);
        assert!(rig.log_text().contains("stay off"), "{}", rig.log_text());
        for k in 11..20 {
            assert_ne!(rig.step(k as f64 * 0.002, 0.002), Fmi2Status::Ok);
        }
        std::thread::sleep(Duration::from_millis(50));
        let after = emu.last_frames(1_000_000);
        // From the stop the NaN sent (the first command without ARM): `before` can count too
        // few frames on a loaded machine (the last commands before the NaN still on their way
        // to the emulator), so the stop frame, not the count, marks where "after" begins.
        let is_arm =
            |f: &Frame| matches!(f, Frame::Cmd(Cmd { flags, .. }) if flags & rig_adapter::protocol::flags::ARM != 0);
        let stop = after[before..]
            .iter()
            .position(|f| matches!(f, Frame::Cmd(_)) && !is_arm(f))
            .expect("a stop command after the NaN");
        let armed_after: Vec<_> = after[before + stop..].iter().filter(|f| is_arm(f)).collect();
        assert!(armed_after.is_empty(), "ARM sent after the NaN stop: {armed_after:?}");
        drop(rig);
        assert_last_frames_stop(emu);
    });
}

#[test]
fn master_too_slow_stops_the_motors() {
    with_emulator(FaultPlan::default(), |emu| {
        let rig = rig_for(&emu.path);
        set_reals(&rig, &[("max_lateness", 0.05)]);
        assert_eq!(start(&rig), Fmi2Status::Ok);
        assert_eq!(run(&rig, 10, 1.0).0, Fmi2Status::Ok);
        std::thread::sleep(Duration::from_millis(150));
        std::thread::sleep(Duration::from_millis(50)); // the emulator has read what was sent
        let before = emu.received.lock().map(|r| r.len()).unwrap_or(0);
        assert_eq!(rig.step(10.0 * 0.002, 0.002), Fmi2Status::Error);
        assert!(rig.log_text().contains("this step starts"), "{}", rig.log_text());
        // The late step sent STOP, not one more command with the (stale) voltage.
        std::thread::sleep(Duration::from_millis(50));
        let after: Vec<Frame> = emu.received.lock().map(|r| r[before..].to_vec()).unwrap_or_default();
        assert!(!after.is_empty() && after.iter().all(is_stop), "{after:?}");
        drop(rig);
        assert_last_frames_stop(emu);
    });
}

#[test]
fn time_rollback_is_refused_and_state_cannot_be_saved() {
    with_emulator(FaultPlan::default(), |emu| {
        let rig = rig_for(&emu.path);
        assert_eq!(start(&rig), Fmi2Status::Ok);
        assert_eq!(run(&rig, 5, 0.0).0, Fmi2Status::Ok);
        assert_eq!(rig.step(0.0, 0.002), Fmi2Status::Error);
        assert!(rig.last_message().contains("not the end of the previous step"));
        let mut s = std::ptr::null_mut();
        assert_eq!(unsafe { api::get_fmu_state::<RigAdapter>(rig.c, &mut s) }, Fmi2Status::Error);
        assert!(rig.last_message().contains("canGetAndSetFMUstate"));
        drop(rig);
        assert_last_frames_stop(emu);
    });
}

#[test]
fn reset_and_free_stop_the_motors_and_close_the_port() {
    with_emulator(FaultPlan::default(), |emu| {
        let rig = rig_for(&emu.path);
        assert_eq!(start(&rig), Fmi2Status::Ok);
        // u = 0 keeps the arm at rest, so the second initialisation can capture the zero.
        assert_eq!(run(&rig, 50, 0.0).0, Fmi2Status::Ok);
        assert_eq!(rig.reset(), Fmi2Status::Ok);
        assert_last_frames_stop(emu);
        // After the reset the port is free again: a new initialisation can open it.
        configure(&rig, &emu.path);
        assert_eq!(start(&rig), Fmi2Status::Ok, "{}", rig.log_text());
        assert_eq!(run(&rig, 50, 3.0).0, Fmi2Status::Ok);
        drop(rig);
        assert_last_frames_stop(emu);
    });
}

#[test]
fn stale_telemetry_is_counted_and_reported_once_not_a_warning() {
    // A 60 ms pause: more than 3 telemetry periods, less than comm_timeout (0.3 s here).
    // Routine jitter: the outputs hold, every step returns fmi2OK (a master that stops at
    // fmi2Warning runs on), stale_steps counts the steps, the log reports it once (then at
    // most every 5 s of simulated time) and the terminate summarises it.
    with_emulator(FaultPlan { stall: Some((0.8, 0.06)), ..Default::default() }, |emu| {
        let rig = rig_for(&emu.path);
        assert_eq!(start(&rig), Fmi2Status::Ok, "{}", rig.log_text());
        let u_vr = vr::<RigAdapter>("u");
        for k in 0..600 {
            assert_eq!(rig.set_real(&[u_vr], &[0.5]), Fmi2Status::Ok);
            let s = rig.step(k as f64 * 0.002, 0.002);
            assert_eq!(s, Fmi2Status::Ok, "step {k}: {}", rig.log_text());
        }
        let (status, stale) = rig.get_integer(&[vr::<RigAdapter>("stale_steps")]);
        assert_eq!(status, Fmi2Status::Ok);
        assert!(stale[0] >= 5, "{} stale steps: {}", stale[0], rig.log_text());
        let log = rig.log_text();
        assert_eq!(log.matches("stale telemetry at t = ").count(), 1, "{log}");
        assert_eq!(rig.terminate(), Fmi2Status::Ok);
        let log = rig.log_text();
        assert!(log.contains(&format!("stale telemetry {} times in this run", stale[0])), "{log}");
        drop(rig);
        assert_last_frames_stop(emu);
    });
}

/// A paced step the rig cannot keep is refused in the first fmi2DoStep, before the rig is
/// armed, with a message naming the step, the limit and the parameter: the FMI Compliance
/// Checker's default step (0.12 s) against the default 100 ms watchdog, and 60 ms against a
/// comm_timeout of 50 ms. No ARM command reaches the rig, the refusal is latched (the next
/// step fails too, and nothing arms), and a step the rig can keep arms it and runs.
#[test]
fn a_step_the_rig_cannot_keep_is_refused_before_arming() {
    let is_arm =
        |f: &Frame| matches!(f, Frame::Cmd(Cmd { flags, .. }) if flags & rig_adapter::protocol::flags::ARM != 0);
    // (Real settings, rig_watchdog_ms, the step, what the message says.)
    type Case = (&'static [(&'static str, f64)], i32, f64, &'static [&'static str]);
    let cases: [Case; 2] = [
        (&[], 100, 0.12, &["0.12 s", "watchdog is 100 ms", "rig_watchdog_ms", "shorter than 0.1 s", "not armed"]),
        (&[("comm_timeout", 0.05)], 300, 0.06, &["0.06 s", "comm_timeout = 0.05 s", "at most 0.05 s", "not armed"]),
    ];
    for (reals, watchdog_ms, h, says) in cases {
        with_emulator(FaultPlan::default(), |emu| {
            let rig = rig_for(&emu.path);
            set_reals(&rig, reals);
            assert_eq!(rig.set_integer(&[vr::<RigAdapter>("rig_watchdog_ms")], &[watchdog_ms]), Fmi2Status::Ok);
            assert_eq!(start(&rig), Fmi2Status::Ok, "{}", rig.log_text());
            assert_eq!(rig.step(0.0, h), Fmi2Status::Error);
            let log = rig.log_text();
            for s in says {
                assert!(log.contains(s), "{s}: {log}");
            }
            assert_ne!(rig.step(0.0, 0.002), Fmi2Status::Ok, "latched");
            std::thread::sleep(Duration::from_millis(50));
            let armed: Vec<Frame> = emu.last_frames(1_000_000).into_iter().filter(is_arm).collect();
            assert!(armed.is_empty(), "ARM reached the rig: {armed:?}");
            drop(rig);
            assert_last_frames_stop(emu);
        });
    }
    // The same settings with a step the rig keeps: armed in the first step, and it runs.
    with_emulator(FaultPlan::default(), |emu| {
        let rig = rig_for(&emu.path);
        assert_eq!(start(&rig), Fmi2Status::Ok);
        assert!(emu.last_frames(1_000_000).iter().all(|f| !is_arm(f)), "armed at initialisation");
        assert_eq!(run(&rig, 20, 0.0).0, Fmi2Status::Ok, "{}", rig.log_text());
        assert!(rig.log_text().contains("armed at the first step"), "{}", rig.log_text());
        assert!(emu.last_frames(1_000_000).iter().any(is_arm));
        drop(rig);
        assert_last_frames_stop(emu);
    });
}
