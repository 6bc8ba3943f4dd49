//! `rig-sim`: the rig firmware's ELF (rig-adapter/firmware/build_avr.sh), unmodified, in simavr
//! as an ATmega328P at 16 MHz, wired to a simulated rig (ESC pulses from Timer1 to motor
//! voltage, the AeroPendulum model, the quadrature encoder) and to a pseudo-terminal. Started
//! like `rig-emulator`: the device path is the first line of stdout; it runs until killed or
//! `--duration`. Simulated time is locked to the wall clock times `--realtime-factor`.
//!
//! `--fuzz-uart S` instead streams random bytes and random valid frames at the UART for S s of
//! simulated time, as fast as the machine goes, and prints what the pins did as JSON.

mod avr;
mod fuzz;
mod line;
mod rig;
mod sim;

use std::io::{ErrorKind, Write};
use std::path::PathBuf;
use std::time::{Duration, Instant};

use clap::Parser;
use serialport::{SerialPort, TTYPort};

use line::{ByteFaults, Trace};
use sim::Sim;

/// Runs the rig firmware in simavr around a simulated rig, on a pseudo-terminal.
#[derive(Parser)]
#[command(version, about)]
struct Args {
    /// The firmware ELF (built by rig-adapter/firmware/build_avr.sh) [default: the one tests/run.sh
    /// builds into target/firmware/ of the checkout this tool was built from, found from any
    /// directory].
    #[arg(long)]
    elf: Option<PathBuf>,
    /// The Uno's reset on open: the bootloader's time, ms, after a host opens the port with DTR
    /// down (the first open, or after a close with HUPCL set), during which bytes are lost and
    /// after which the MCU resets; 0: no reset on open.
    #[arg(long, default_value_t = rig_adapter::emulator::BOOT_ON_OPEN.as_millis() as u64)]
    boot_on_open_ms: u64,
    /// Stop after this many seconds of simulated time (default: run until killed).
    #[arg(long)]
    duration: Option<f64>,
    /// Simulated seconds per wall-clock second (0: as fast as possible).
    #[arg(long, default_value_t = 1.0)]
    realtime_factor: f64,
    /// Plant torque constant (0.20706: the calibrated preset).
    #[arg(long, default_value_t = 0.20706)]
    kt: f64,
    /// Seed of the line faults and of --fuzz-uart.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Probability that a byte from the host is lost.
    #[arg(long, default_value_t = 0.0)]
    drop_to_rig: f64,
    /// Probability that a byte from the host is corrupted.
    #[arg(long, default_value_t = 0.0)]
    corrupt_to_rig: f64,
    /// Probability that a byte to the host is lost.
    #[arg(long, default_value_t = 0.0)]
    drop_to_host: f64,
    /// Probability that a byte to the host is corrupted.
    #[arg(long, default_value_t = 0.0)]
    corrupt_to_host: f64,
    /// Cut the serial line at this simulated time, s (the board stays powered: its watchdog
    /// must stop the motors).
    #[arg(long)]
    unplug_at: Option<f64>,
    /// Write every pulse change, frame and boot here (`cycle kind details`, 16 cycles per us);
    /// SIGUSR1 writes a `mark` line at the current cycle (a test marks when it acts).
    #[arg(long)]
    trace: Option<PathBuf>,
    /// Write the figures (timing, CPU, link load, speed) here as JSON at the end.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Instead of a pseudo-terminal: random input at the UART for this many simulated seconds.
    #[arg(long)]
    fuzz_uart: Option<f64>,
}

fn main() -> std::process::ExitCode {
    let a = Args::parse();
    match run(&a) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("rig-sim: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run(a: &Args) -> Result<(), String> {
    let trace: Option<Box<dyn Write>> = match &a.trace {
        Some(p) => Some(Box::new(std::io::BufWriter::new(
            std::fs::File::create(p).map_err(|e| format!("cannot create {}: {e}", p.display()))?,
        ))),
        None => None,
    };
    let profile = a.report.is_some();
    let elf = a.elf.clone().unwrap_or_else(default_elf);
    let mut sim = Sim::new(&elf, a.kt, a.seed, Trace::new(trace), profile)?;
    sim.to_rig = ByteFaults { drop: a.drop_to_rig, corrupt: a.corrupt_to_rig };
    sim.to_host = ByteFaults { drop: a.drop_to_host, corrupt: a.corrupt_to_host };
    let started = Instant::now();
    if let Some(secs) = a.fuzz_uart {
        let summary = fuzz::run(&mut sim, secs, a.seed)?;
        sim.flush();
        println!("{summary}");
        return write_report(a, &sim, started.elapsed().as_secs_f64());
    }
    let result = serve(a, &mut sim, started);
    sim.flush();
    let wall = started.elapsed().as_secs_f64();
    eprintln!("rig-sim: simulated {:.2} s in {wall:.2} s of wall-clock time ({:.2}x)", sim.time(), sim.time() / wall);
    write_report(a, &sim, wall)?;
    result
}

/// The ELF tests/run.sh builds: target/firmware/ of this tool's checkout.
fn default_elf() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/firmware/rig_firmware.elf")
}

/// The pseudo-terminal mode.
fn serve(a: &Args, sim: &mut Sim, started: Instant) -> Result<(), String> {
    let (mut master, slave) = TTYPort::pair().map_err(|e| format!("cannot open a pseudo-terminal pair: {e}"))?;
    let path = slave.name().ok_or("the pseudo-terminal has no name")?;
    master.set_timeout(Duration::from_millis(0)).map_err(|e| e.to_string())?;
    println!("{path}");
    let _ = std::io::stdout().flush();
    // Without a reset on open rig-sim holds the slave too, so that reads on the master never
    // fail between hosts; with one it must see each host's open and close.
    let boot = Duration::from_millis(a.boot_on_open_ms);
    let mut dtr = rig_adapter::host_line::HostLine::new(boot);
    let slave = if boot.is_zero() {
        Some(slave)
    } else {
        drop(slave);
        None
    };
    let mut line = Some((master, slave));
    let mut booting: Option<Instant> = None;
    let mut buf = [0u8; 512];
    let mark = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    signal_hook::flag::register(signal_hook::consts::SIGUSR1, mark.clone())
        .map_err(|e| format!("cannot install the SIGUSR1 handler: {e}"))?;
    // SIGTERM, SIGINT and SIGHUP end the run at the next slice, so the trace and the report
    // are complete when a test or a user stops rig-sim before its `--duration`.
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGTERM, signal_hook::consts::SIGINT, signal_hook::consts::SIGHUP] {
        signal_hook::flag::register(sig, stop.clone()).map_err(|e| format!("cannot install a signal handler: {e}"))?;
    }
    let mut last_note = Instant::now();
    let factor = a.realtime_factor;
    while a.duration.is_none_or(|d| sim.time() < d) && !stop.load(std::sync::atomic::Ordering::SeqCst) {
        if mark.swap(false, std::sync::atomic::Ordering::SeqCst) {
            sim.event(format_args!("mark"));
        }
        if a.unplug_at.is_some_and(|t| sim.time() >= t) && line.is_some() {
            line = None;
            sim.event(format_args!("unplug"));
        }
        let mut open = true;
        if let Some((master, None)) = line.as_ref() {
            use rig_adapter::host_line::LineEvent;
            match dtr.look(master) {
                Some(LineEvent::Opened { boot_until }) => {
                    sim.event(format_args!("host open: DTR up, the board resets (bootloader, bytes lost)"));
                    booting = boot_until;
                }
                Some(LineEvent::Closed) => sim.event(format_args!("host close")),
                None => {}
            }
            if booting.is_some_and(|until| Instant::now() >= until) {
                booting = None;
                sim.reset_board();
            }
            open = dtr.is_open();
        }
        if let Some((master, _)) = line.as_mut() {
            loop {
                match rig_adapter::host_line::read_master(master, &mut buf, Duration::ZERO) {
                    Ok(0) => break,
                    // The bootloader: what the host sends is lost.
                    Ok(n) if booting.is_none() => sim.host_sends(&buf[..n]),
                    Ok(_) => {}
                    Err(e) if matches!(e.kind(), ErrorKind::TimedOut | ErrorKind::WouldBlock) => break,
                    Err(_) => break,
                }
            }
        }
        let out = sim.slice()?;
        if let (Some((master, _)), true, None) = (line.as_mut(), open, booting) {
            // A full pty (no host reading) loses the bytes, as a USB bridge without a reader does.
            let _ = master.write(&out);
        }
        if factor > 0.0 {
            let due = started + Duration::from_secs_f64(sim.time() / factor);
            let now = Instant::now();
            if due > now {
                std::thread::sleep(due - now);
            } else if last_note.elapsed() > Duration::from_secs(5) {
                let ratio = sim.time() / started.elapsed().as_secs_f64();
                if ratio < 0.95 * factor {
                    eprintln!("rig-sim: cannot keep up: simulated time runs at {ratio:.2}x the wall clock (asked {factor:.2}x)");
                }
                last_note = Instant::now();
            }
        }
    }
    Ok(())
}

fn write_report(a: &Args, sim: &Sim, wall: f64) -> Result<(), String> {
    let Some(path) = &a.report else { return Ok(()) };
    let c = &sim.counters;
    let gaps: Vec<f64> = c.tlm_end.windows(2).map(|w| (w[1] - w[0]) as f64 / 16.0).collect();
    let mean = gaps.iter().sum::<f64>() / gaps.len().max(1) as f64;
    let jitter_mean = gaps.iter().map(|g| (g - mean).abs()).sum::<f64>() / gaps.len().max(1) as f64;
    let jitter_worst = gaps.iter().map(|g| (g - mean).abs()).fold(0.0, f64::max);
    let p = sim.profile();
    let ticks = sim.time() / 0.002;
    let busy_per_tick = p.busy as f64 / ticks.max(1.0);
    let report = serde_json::json!({
        "simulated_s": sim.time(),
        "wall_s": wall,
        "speed_vs_real_time": sim.time() / wall,
        "telemetry_frames": c.tlm_end.len(),
        "telemetry_period_mean_us": mean,
        "telemetry_jitter_mean_us": jitter_mean,
        "telemetry_jitter_worst_us": jitter_worst,
        "loop_iterations": p.iterations,
        "loop_idle_cycles": p.idle_min,
        "loop_longest_cycles": p.max_iteration,
        "busy_cycles_per_tick": busy_per_tick,
        "cycles_per_tick": 32000,
        "cpu_busy_fraction": busy_per_tick / 32000.0,
        "tx_bytes_per_tick": c.tx_bytes as f64 / ticks.max(1.0),
        "rx_bytes_per_tick": c.rx_bytes as f64 / ticks.max(1.0),
        "bytes_per_tick_capacity": 50,
        "pulse_min_us": c.pulse_min,
        "pulse_max_us": c.pulse_max,
        "boots": c.boots,
        "theta_final_rad": sim.theta(),
    });
    std::fs::write(path, format!("{report:#}\n")).map_err(|e| format!("cannot write {}: {e}", path.display()))
}
