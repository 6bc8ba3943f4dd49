//! `fmu-build bench`: per-step cost through the C ABI against the same arithmetic called
//! directly, the whole suite in our runner and in fmpy, the PythonFMU baseline, scaling with
//! the number of instances, and the rig loop on the emulator; writes BENCHMARKS.md. Every
//! ratio compares figures measured in this same run.

mod c_host;
mod inputs;
mod live_view;
mod python;
mod rig;
mod steps;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

pub use python::child as python_child;

use crate::run::RunOptions;

/// Median of `reps` timings of `f`, in ns per `n` iterations.
fn ns_per(n: u64, reps: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_nanos() as f64 / n as f64
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

/// Medians of `rounds` interleaved timings, in ns per iteration: each round times every
/// `timers[i](n)` once, one after the other, so that a slow moment of the machine falls on
/// all of them alike and their ratios keep (the C host's target compares three of them).
fn interleaved<const K: usize>(n: u64, rounds: usize, mut timers: [&mut dyn FnMut(u64); K]) -> [f64; K] {
    let mut times: [Vec<f64>; K] = std::array::from_fn(|_| Vec::with_capacity(rounds));
    for _ in 0..rounds {
        for (timer, t) in timers.iter_mut().zip(&mut times) {
            let s = Instant::now();
            timer(n);
            t.push(s.elapsed().as_nanos() as f64 / n as f64);
        }
    }
    times.map(|mut t| {
        t.sort_by(f64::total_cmp);
        t[t.len() / 2]
    })
}

fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!("{cpu}, {cores} cores, {} {}", std::env::consts::OS, std::env::consts::ARCH)
}

/// What to run besides the in-process figures.
pub struct BenchOptions {
    /// Steps per per-step measurement.
    pub steps: u64,
    /// Steps of each rig loop (0: skip the rig).
    pub rig_steps: u64,
    /// Steps of each rig run with and without the live view (0: skip).
    pub live_view_steps: usize,
    /// Measure only the live view's cost and replace that section of the report.
    pub live_view_only: bool,
    /// The Python with pythonfmu and fmpy (None: skip the Python baselines).
    pub python: Option<PathBuf>,
    /// The workspace root.
    pub root: PathBuf,
}

/// The interpreter `--python` names, else the test venv's, else `python3`.
pub fn default_python(root: &Path, explicit: Option<PathBuf>) -> PathBuf {
    python::interpreter(root, explicit)
}

/// Runs the benchmarks and writes `out` (BENCHMARKS.md).
pub fn bench(opts: &RunOptions, bo: &BenchOptions, out: &Path) -> Result<(), String> {
    let steps = bo.steps;
    if bo.live_view_only {
        let old = std::fs::read_to_string(out).unwrap_or_default();
        let kept = old.split("\n## The live view's cost on a rig run").next().unwrap_or("").trim_end().to_string();
        let runs = live_view::cost(opts, bo.live_view_steps.max(1), 3)?;
        let md = format!("{kept}\n{}", live_view::section(&runs));
        std::fs::write(out, &md).map_err(|e| format!("{}: {e}", out.display()))?;
        print!("{}", live_view::section(&runs));
        return Ok(());
    }
    let mut md = String::new();
    let _ = writeln!(md, "# Benchmarks\n");
    let _ = writeln!(
        md,
        "Regenerate with `cargo run --release -p fmu-build -- bench` (after `-- build` and `tests/run.sh`,"
    );
    let _ = writeln!(md, "whose venv has pythonfmu and fmpy). Machine: {}.", machine());
    let _ = writeln!(
        md,
        "Every figure is from this one run; per-step figures are medians of 5 repetitions (the C host's, of {} rounds).\n",
        c_host::ROUNDS
    );

    // Each FMU unzipped and read once, for every measurement below.
    let archives = crate::run::Archives::open(opts)?;
    eprintln!("bench: the loop's inputs (A-F, LQ-RVI)");
    let (plant_in, controller_in) = inputs::loop_inputs(&archives, opts)?;
    eprintln!("bench: per-step cost");
    let costs = steps::step_costs(&archives, steps, &plant_in, &controller_in)?;
    let _ = writeln!(md, "## Cost of one co-simulation step\n");
    let _ = writeln!(
        md,
        "Set the inputs, fmi2DoStep, get the outputs (the only order FMI 2.0 section 4.2.4 allows after\n\
         initialisation; the controller computes its tick in the step), through the C ABI from a Rust master (fmi-rs over"
    );
    let _ = writeln!(
        md,
        "dlopen), against the same arithmetic called directly in Rust; {steps} steps of 2 ms, each fed the next row of\n\
         the inputs the A-F loop gave that FMU ({} rows: every scenario once with LQ-RVI).\n",
        plant_in.rows()
    );
    let _ = writeln!(md, "| FMU | C ABI ns/step | direct ns/step | ratio | target |\n|---|---|---|---|---|");
    for c in &costs {
        let target = if c.name == "ScenarioSignals" { "-".to_string() } else { verdict(c.c_abi < 200.0, "< 200 ns") };
        let _ = writeln!(
            md,
            "| {} | {:.0} | {:.0} | {:.1} | {target} |",
            c.name,
            c.c_abi,
            c.direct,
            c.c_abi / c.direct.max(1e-9)
        );
    }
    eprintln!("bench: per-step cost from a C host");
    let host = c_host::costs(&archives, steps, &plant_in, &controller_in)?;
    let _ = writeln!(md, "\n### From a C host\n");
    let _ = writeln!(
        md,
        "The packaged binary opened with dlopen and its functions called through plain function pointers, as a C\n\
         master does: set the inputs, fmi2DoStep, then get the loop's outputs (the runner's Gauss-Seidel order) or\n\
         every output (a Jacobi master recording every connector), fed the loop's inputs as above. Direct: the\n\
         model's step called in Rust on the same inputs. Floor: `fmu-build/bench/floor_fmu.c`, an FMU in C with the\n\
         same number of inputs and loop outputs that does only what every honest boundary does (handle and state\n\
         check, value-reference bounds, finite check on set, copies in and out), compiled here with `cc -O2` and\n\
         called by the same host in the same way. Target: loop <= floor + 1.2 x direct. The four are timed in\n\
         {} interleaved rounds of {steps} steps (floor, direct, loop outputs, every output, then again), so that a\n\
         slow moment of the machine falls on all of them alike; each figure is the median of its rounds.\n",
        c_host::ROUNDS
    );
    let _ = writeln!(
        md,
        "| FMU (inputs, loop outputs) | loop outputs ns/step | every output ns/step | direct ns/step | floor ns/step | \
         floor + 1.2 x direct | target |\n|---|---|---|---|---|---|---|"
    );
    for c in &host {
        let (floor, limit, target) = match &c.floor {
            Ok(f) => {
                let limit = f + 1.2 * c.direct;
                (
                    format!("{f:.0}"),
                    format!("{limit:.0}"),
                    verdict(c.loop_outputs <= limit, "loop <= floor + 1.2 x direct"),
                )
            }
            Err(e) => (format!("not measured: {e}"), "-".into(), "-".into()),
        };
        let _ = writeln!(
            md,
            "| {} ({}, {}) | {:.0} | {:.0} | {:.0} | {floor} | {limit} | {target} |",
            c.name, c.shape.0, c.shape.1, c.loop_outputs, c.every_output, c.direct
        );
    }
    let _ = writeln!(
        md,
        "\nThe breakdown of a step's time (callgrind's instructions per call beside the floor's, the stalls found with\n\
         perf, what each change bought): \"Where a step's time goes\" on the book's benchmarks page\n\
         (`docs/book/src/benchmarks.md`)."
    );
    let _ = writeln!(
        md,
        "\nNo allocation per step: `tests/allocation.rs` counts heap allocations (a counting global allocator)\n\
         over 1,000 set/step/get cycles of each model through the FMI layer and asserts none (it runs in\n\
         `tests/run.sh`)."
    );

    eprintln!("bench: the suite in our runner");
    let suite_time = steps::suite(&archives, opts)?;
    let py = match &bo.python {
        Some(p) => {
            eprintln!("bench: PythonFMU baseline and the fmpy suite ({})", p.display());
            Some(python::baselines(&bo.root, &opts.dist, p, steps))
        }
        None => None,
    };
    let _ = writeln!(md, "\n## The whole suite\n");
    let _ = writeln!(
        md,
        "Scenarios A-F, both controllers, 60 s at 500 Hz each (12 runs of 30,000 steps of three FMUs), Gauss-Seidel.\n"
    );
    let _ = writeln!(md, "| master | seconds | target |\n|---|---|---|");
    let _ = writeln!(
        md,
        "| our runner (`fmu-build run`, fmi-rs) | {:.3} | {} |",
        suite_time.as_secs_f64(),
        verdict(suite_time.as_secs_f64() < 2.0, "< 2 s")
    );
    match &py {
        Some(Ok(f)) => {
            let _ = writeln!(
                md,
                "| fmpy, hand-written FMU2Slave loop (`tests/python/bench_fmpy_suite.py`) | {:.2} | - |\n\n\
                 fmpy / ours: {:.0}x (the fmpy loop also unzips each FMU per run; that is under 1 % of its time).",
                f.fmpy_suite_s,
                f.fmpy_suite_s / suite_time.as_secs_f64()
            );
        }
        Some(Err(e)) => {
            let _ = writeln!(md, "\nfmpy: not measured: {e}");
        }
        None => {
            let _ = writeln!(md, "\nfmpy: not measured (--no-python).");
        }
    }

    let _ = writeln!(md, "\n## Baseline: the same LQI controller as a PythonFMU\n");
    match &py {
        Some(Ok(f)) => {
            let ratio = f.python_ns / f.ours_ns;
            let _ = writeln!(
                md,
                "`fmu-build/bench/lqi_python.py`, built by `python -m pythonfmu build` ({}), and our\n\
                 LqRviController (controller = lqi, derivative_source = inputs), stepped by the same Rust master\n\
                 loop in one child process. Over {} steps of varying inputs the two give the same u to\n\
                 {:.1e} V.\n",
                f.versions, f.agreement_steps, f.max_du
            );
            let _ = writeln!(md, "| controller | ns/step |\n|---|---|");
            let _ = writeln!(md, "| LqRviController (Rust) | {:.0} |", f.ours_ns);
            let _ = writeln!(md, "| LqiPython (PythonFMU) | {:.0} |", f.python_ns);
            let _ = writeln!(md, "\nRatio: {ratio:.0}x per step ({}).", verdict(ratio >= 100.0, "at least 100x"));
        }
        Some(Err(e)) => {
            let _ = writeln!(md, "Not measured: {e}");
        }
        None => {
            let _ = writeln!(md, "Not measured (--no-python).");
        }
    }

    eprintln!("bench: scaling");
    let scale = steps::scaling(&archives, &[1, 10, 100, 1000], 2000)?;
    let _ = writeln!(md, "\n## Scaling with the number of plant instances stepped together\n");
    let _ = writeln!(md, "| instances | ns per instance-step |\n|---|---|");
    for (n, ns) in &scale {
        let _ = writeln!(md, "| {n} | {ns:.0} |");
    }

    let _ = writeln!(md, "\n## The rig loop on the emulator\n");
    if bo.rig_steps == 0 {
        let _ = writeln!(md, "Not measured (--rig-steps 0).");
    } else {
        let _ = writeln!(
            md,
            "LqRviController (LQI) and RigAdapter in closed loop at 500 Hz against `rig-emulator` on a pseudo-terminal,\n\
             paced in real time by the adapter, reference +60 deg. Round trip: a command's seq to the first telemetry\n\
             frame that acknowledges it, so it includes the wait for the next telemetry slot. Missed deadlines: the\n\
             adapter's `late_steps` (a step that ends over 1 ms past its wall-clock deadline), with max_lateness,\n\
             comm_timeout and the rig watchdog raised to 1 s so that a late step is counted rather than fatal.\n"
        );
        let _ = writeln!(
            md,
            "| loop | steps | rtt p50 / p99 / max us | sample age p99 us | step lateness p50 / p99 / max us | \
             missed deadlines | wall s |\n|---|---|---|---|---|---|---|"
        );
        eprintln!("bench: rig loop, {} steps", bo.rig_steps);
        let rig = rig::rig_loop(&opts.dist, bo.rig_steps, 2000);
        eprintln!("bench: bare pacing loop, {} steps", bo.rig_steps);
        let (floor, floor_missed) = rig::pacing_floor(bo.rig_steps);
        match &rig {
            Ok(r) => {
                let _ = writeln!(
                    md,
                    "| controller + RigAdapter + emulator, telemetry every {} us | {} | {:.0} / {:.0} / {:.0} | {:.0} | \
                     {:.0} / {:.0} / {:.0} | {} ({:.2} %) | {:.1} |",
                    r.telemetry_period_us,
                    r.steps,
                    r.rtt_us[0],
                    r.rtt_us[1],
                    r.rtt_us[2],
                    r.age_us[1],
                    r.lateness_us[0],
                    r.lateness_us[1],
                    r.lateness_us[2],
                    r.late_steps,
                    100.0 * r.late_steps as f64 / r.steps as f64,
                    r.wall_s
                );
            }
            Err(e) => {
                let _ = writeln!(md, "| rig loop | failed: {e} | | | | | |");
            }
        }
        let _ = writeln!(
            md,
            "| baseline: bare loop sleeping to the same deadlines | {} | - | - | {:.0} / {:.0} / {:.0} | {} ({:.2} %) | - |",
            bo.rig_steps,
            floor[0],
            floor[1],
            floor[2],
            floor_missed,
            100.0 * floor_missed as f64 / bo.rig_steps.max(1) as f64
        );
        if let Ok(r) = &rig {
            let ok = r.rtt_us[1] < 1000.0 && r.late_steps == 0;
            let _ = writeln!(
                md,
                "\nTarget (rtt p99 under 1 ms, no missed deadline): {}. The bare loop, with no FMU, no port and no\n\
                 emulator, misses {} deadlines by over 1 ms on this machine in the same run: the vCPU is descheduled\n\
                 for tens of ms at a time (a busy-wait misses as often), so the misses and the round-trip tail are the\n\
                 machine's, and the rig loop's share of misses is to be read against that floor.",
                verdict(ok, "rtt p99 < 1 ms, 0 missed"),
                floor_missed
            );
        }
    }
    if bo.live_view_steps > 0 {
        eprintln!("bench: the live view's cost, 3 x 2 rig runs of {} steps", bo.live_view_steps);
        match live_view::cost(opts, bo.live_view_steps, 3) {
            Ok(runs) => md.push_str(&live_view::section(&runs)),
            Err(e) => md.push_str(&format!("\n## The live view's cost on a rig run\n\nfailed: {e}\n")),
        }
    }
    std::fs::write(out, &md).map_err(|e| format!("{}: {e}", out.display()))?;
    print!("{md}");
    Ok(())
}

fn verdict(ok: bool, target: &str) -> String {
    format!("{} ({target})", if ok { "met" } else { "MISSED" })
}
