//! `rig-soak`: the rig loop against the emulator for a while (10 minutes by default) with
//! seeded faults. Prints steps run, faults injected, faults detected, and the share of faults
//! after which the motors were off within the watchdog time (must be 100 %). Not part of the
//! test run: `cargo run --release -p rig-adapter --bin rig-soak -- --minutes 10`.

use std::time::{Duration, Instant};

use clap::Parser;
use rig_adapter::emulator::{spawn, EmulatorConfig, FaultPlan};
use rig_adapter::model::{RigAdapter, RigLog};

/// Soaks the rig adapter against the emulator with injected faults.
#[derive(Parser)]
#[command(version, about)]
struct Args {
    /// How long to run, minutes.
    #[arg(long, default_value_t = 10.0)]
    minutes: f64,
    /// Seed of the fault plan.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Rig watchdog, ms (the bound for "motors off in time").
    #[arg(long, default_value_t = 300)]
    watchdog_ms: i32,
}

const KINDS: [&str; 6] = ["none", "corrupt", "stall", "reset", "unplug", "ignore_commands"];

fn main() -> std::process::ExitCode {
    let a = Args::parse();
    let mut rng = a.seed.max(1);
    let mut next = move || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        rng
    };
    let (mut steps, mut injected, mut detected, mut off_in_time, mut cycles) = (0u64, 0u64, 0u64, 0u64, 0u64);
    let mut worst = Duration::ZERO;
    let end = Instant::now() + Duration::from_secs_f64(a.minutes * 60.0);
    while Instant::now() < end {
        cycles += 1;
        let kind = KINDS[(next() % KINDS.len() as u64) as usize];
        let at = 0.6 + (next() % 1500) as f64 / 1000.0;
        let mut faults = FaultPlan { seed: next(), ..Default::default() };
        match kind {
            "corrupt" => faults.corrupt_all_from = Some(at),
            "stall" => faults.stall = Some((at, 2.0)),
            "reset" => faults.reset_at = Some(at),
            "unplug" => faults.unplug_at = Some(at),
            "ignore_commands" => faults.ignore_commands_from = Some(at),
            _ => {}
        }
        let emu = match spawn(EmulatorConfig { faults, ..Default::default() }) {
            Ok(e) => e,
            Err(e) => {
                eprintln!("rig-soak: {e}");
                return std::process::ExitCode::FAILURE;
            }
        };
        let mut rig = RigAdapter::default();
        rig.params.port = emu.path.clone();
        rig.params.arm_delay = 0.05;
        rig.params.comm_timeout = 0.2;
        rig.params.rig_watchdog_ms = a.watchdog_ms;
        rig.params.max_lateness = 0.25;
        let mut log = RigLog::default();
        if let Err(e) = rig.initialize(0.0, &mut log) {
            eprintln!("cycle {cycles}: initialisation failed: {e:?}");
            continue;
        }
        let mut failed = false;
        for k in 0..1750 {
            let theta = rig.outputs().theta;
            rig.inputs.u = (3.0 + 10.0 * (0.3 - theta)).clamp(-12.0, 12.0);
            steps += 1;
            if rig.step(k as f64 * 0.002, 0.002, &mut log).is_err() {
                failed = true;
                break;
            }
        }
        drop(rig);
        std::thread::sleep(Duration::from_millis(50));
        let events = emu.events.lock().map(|e| e.clone()).unwrap_or_default();
        emu.stop();
        if kind == "none" {
            continue;
        }
        if let Some(fault_at) = events.fault_at {
            injected += 1;
            detected += u64::from(failed);
            let off = events.motors.iter().find(|(t, on)| !on && *t >= fault_at).map(|(t, _)| *t);
            let armed_at_fault = events.motors.iter().rev().find(|(t, _)| *t <= fault_at).is_some_and(|(_, on)| *on);
            let latency = match off {
                Some(t) => t.duration_since(fault_at),
                None if !armed_at_fault => Duration::ZERO,
                None => Duration::MAX,
            };
            worst = worst.max(latency);
            // When the rig ignores commands only its own watchdog can stop it, on the first
            // loop pass after watchdog_ms: the firmware checks every 2 ms tick, the emulator's
            // thread on this VM is sometimes scheduled up to ~15 ms late. 20 ms are allowed.
            let bound = Duration::from_millis(u64::try_from(a.watchdog_ms).unwrap_or(100) + 20);
            if latency <= bound {
                off_in_time += 1;
            } else {
                eprintln!("cycle {cycles} ({kind} at {at:.2} s): motors off after {latency:?}");
            }
        }
    }
    let share = if injected == 0 { 100.0 } else { 100.0 * off_in_time as f64 / injected as f64 };
    println!(
        "| cycles | steps run | faults injected | faults detected | motors off within {} ms (+20) | worst |",
        a.watchdog_ms
    );
    println!("|---|---|---|---|---|---|");
    println!("| {cycles} | {steps} | {injected} | {detected} | {share:.1} % | {worst:?} |");
    if share == 100.0 {
        std::process::ExitCode::SUCCESS
    } else {
        std::process::ExitCode::FAILURE
    }
}
