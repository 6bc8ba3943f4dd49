//! `rig-emulator`: opens a pseudo-terminal pair, prints the device path, and behaves like
//! the rig's firmware around the AeroPendulum model, with optional seeded faults.

use clap::Parser;
use rig_adapter::emulator::{spawn, EmulatorConfig, FaultPlan};

/// Emulates the aero-pendulum rig on a pseudo-terminal.
#[derive(Parser)]
#[command(version, about)]
struct Args {
    /// Encoder counts per revolution.
    #[arg(long, default_value_t = 2400)]
    cpr: u32,
    /// Plant torque constant (0.20706: the calibrated preset).
    #[arg(long, default_value_t = 0.20706)]
    kt: f64,
    /// Seed of the fault injection.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Drop every Nth telemetry frame.
    #[arg(long, default_value_t = 0)]
    drop_every: u32,
    /// Corrupt every Nth telemetry frame.
    #[arg(long, default_value_t = 0)]
    corrupt_every: u32,
    /// Corrupt every telemetry frame from T s after the first HELLO (bad frames in a row).
    #[arg(long)]
    corrupt_all_from: Option<f64>,
    /// Stall telemetry at T s for D s: "T,D".
    #[arg(long)]
    stall: Option<String>,
    /// Reboot at T s after the first HELLO.
    #[arg(long)]
    reset_at: Option<f64>,
    /// Unplug at T s after the first HELLO.
    #[arg(long)]
    unplug_at: Option<f64>,
    /// Ignore commands from T s (the watchdog fires).
    #[arg(long)]
    ignore_commands_from: Option<f64>,
    /// Answer HELLO with this protocol major version.
    #[arg(long)]
    wrong_version: Option<u8>,
    /// The Uno's reset on open: the bootloader's time, ms, after a host opens the port with DTR
    /// down (the first open, or after a close with HUPCL set), during which bytes are lost; 0:
    /// no reset on open.
    #[arg(long, default_value_t = rig_adapter::emulator::BOOT_ON_OPEN.as_millis() as u64)]
    boot_on_open_ms: u64,
    /// Stop after this many seconds (default: run until killed).
    #[arg(long)]
    duration: Option<f64>,
    /// Write every frame received, every pulse change and every reboot here, one line each:
    /// `time kind details`, the time in 1/16 us since the start (rig-sim's cycles at 16 MHz,
    /// so one parser reads both traces), e.g. `4712032 host cmd seq=9 flags=0 a=1000 b=1000`.
    #[arg(long)]
    trace: Option<std::path::PathBuf>,
}

fn main() -> std::process::ExitCode {
    let a = Args::parse();
    let stall = a.stall.as_deref().and_then(|s| {
        let (t, d) = s.split_once(',')?;
        Some((t.trim().parse().ok()?, d.trim().parse().ok()?))
    });
    let mut cfg = EmulatorConfig {
        cpr: a.cpr,
        trace: a.trace.clone(),
        boot_on_open: std::time::Duration::from_millis(a.boot_on_open_ms),
        ..Default::default()
    };
    cfg.plant.arm.kt = a.kt;
    cfg.faults = FaultPlan {
        seed: a.seed,
        drop_every: a.drop_every,
        corrupt_every: a.corrupt_every,
        corrupt_all_from: a.corrupt_all_from,
        stall,
        reset_at: a.reset_at,
        unplug_at: a.unplug_at,
        ignore_commands_from: a.ignore_commands_from,
        wrong_version: a.wrong_version,
        ..Default::default()
    };
    match spawn(cfg) {
        Ok(h) => {
            println!("{}", h.path);
            let start = std::time::Instant::now();
            while a.duration.is_none_or(|d| start.elapsed().as_secs_f64() < d) {
                std::thread::sleep(std::time::Duration::from_millis(100));
            }
            h.stop();
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("rig-emulator: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}
