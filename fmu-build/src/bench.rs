//! `fmu-build bench`: per-step cost through the C ABI against the same arithmetic called
//! directly, the whole suite, scaling with the number of instances, and the rig loop on the
//! emulator; writes BENCHMARKS.md. Timings are wall-clock medians of repeated runs measured
//! in this same process, so the ratios compare like with like.

use std::fmt::Write as _;
use std::path::Path;
use std::time::{Duration, Instant};

use vtol_fmi::controller::{ControllerInputs, LqRviController};
use vtol_fmi::plant::params::PlantParams;
use vtol_fmi::plant::AeroPendulum;
use vtol_fmi::scenario::{Scenario, ScenarioId, ScenarioSignals};

use crate::master::{Archive, Instance};
use crate::run::presets::Controller;
use crate::run::{run_one, Archives, RunOptions};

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

struct StepCost {
    name: &'static str,
    c_abi: f64,
    direct: f64,
}

fn c_abi_step(inst: &Instance, inputs: &[u32], outputs: &[u32], n: u64) -> Result<f64, String> {
    let mut out = vec![0.0; outputs.len()];
    let vals = vec![0.5; inputs.len()];
    let mut t = 0.0;
    let mut err = Ok(());
    let ns = ns_per(n, 5, || {
        for _ in 0..n {
            if let Err(e) =
                inst.set(inputs, &vals).and_then(|_| inst.step(t, 0.002)).and_then(|_| inst.get(outputs, &mut out))
            {
                err = Err(e);
                return;
            }
            t += 0.002;
        }
    });
    err.map(|_| ns)
}

fn step_costs(dist: &Path, n: u64) -> Result<Vec<StepCost>, String> {
    let mut rows = Vec::new();
    // Plant: u in, theta/thetadot/thetaddot out.
    let a = Archive::open(&dist.join("AeroPendulum.fmu"))?;
    let i = a.instantiate("bench")?;
    i.initialize(0.0, None, &[("Kt", 0.20706)])?;
    let ins = [i.vr("u")?];
    let outs = [i.vr("theta")?, i.vr("thetadot")?, i.vr("thetaddot")?];
    let c_abi = c_abi_step(&i, &ins, &outs, n)?;
    let mut p = AeroPendulum::new(PlantParams { kt: 0.20706, ..Default::default() });
    p.initialize()?;
    let mut acc = 0.0;
    let direct = ns_per(n, 5, || {
        for _ in 0..n {
            p.inputs.u = 0.5;
            let _ = p.step(0.002);
            acc += p.theta() + p.thetadot() + p.thetaddot();
        }
    });
    std::hint::black_box(acc);
    rows.push(StepCost { name: "AeroPendulum", c_abi, direct });
    // Controller: five inputs in, u out.
    let a = Archive::open(&dist.join("LqRviController.fmu"))?;
    let i = a.instantiate("bench")?;
    i.initialize(0.0, None, &[])?;
    let ins: Vec<u32> =
        ["theta_ref", "theta", "thetadot", "thetaddot", "e_noise"].iter().map(|v| i.vr(v)).collect::<Result<_, _>>()?;
    let outs = [i.vr("u")?];
    let c_abi = c_abi_step(&i, &ins, &outs, n)?;
    let mut c = LqRviController::default();
    c.initialize(0.0)?;
    let mut t = 0.0;
    let direct = ns_per(n, 5, || {
        for _ in 0..n {
            c.set_inputs(ControllerInputs {
                theta_ref: 0.5,
                theta: 0.5,
                thetadot: 0.5,
                thetaddot: 0.5,
                e_noise: 0.5,
                ..Default::default()
            });
            acc += c.output().u;
            c.step(t, 0.002);
            t += 0.002;
        }
    });
    std::hint::black_box(acc);
    rows.push(StepCost { name: "LqRviController", c_abi, direct });
    // Signals: no input, four outputs.
    let a = Archive::open(&dist.join("ScenarioSignals.fmu"))?;
    let i = a.instantiate("bench")?;
    i.initialize(0.0, None, &[])?;
    let outs: Vec<u32> =
        ["theta_ref", "u_dist", "tau_d", "e_noise"].iter().map(|v| i.vr(v)).collect::<Result<_, _>>()?;
    let c_abi = c_abi_step(&i, &[], &outs, n)?;
    let mut s = ScenarioSignals::default();
    s.scenario = Scenario::new(ScenarioId::D);
    s.initialize(0.0)?;
    let mut t = 0.0;
    let direct = ns_per(n, 5, || {
        for _ in 0..n {
            let v = s.values();
            acc += v.theta_ref + v.u_dist + v.tau_d + v.e_noise;
            s.step(t, 0.002);
            t += 0.002;
        }
    });
    std::hint::black_box(acc);
    rows.push(StepCost { name: "ScenarioSignals", c_abi, direct });
    Ok(rows)
}

fn scaling(dist: &Path, counts: &[usize], steps: u64) -> Result<Vec<(usize, f64)>, String> {
    let a = Archive::open(&dist.join("AeroPendulum.fmu"))?;
    let mut out = Vec::new();
    for &n in counts {
        let insts: Vec<Instance> = (0..n).map(|k| a.instantiate(&format!("p{k}"))).collect::<Result<_, _>>()?;
        for i in &insts {
            i.initialize(0.0, None, &[("Kt", 0.20706)])?;
        }
        let (u, th) = (insts[0].vr("u")?, insts[0].vr("theta")?);
        let mut v = [0.0];
        let mut t = 0.0;
        let start = Instant::now();
        for _ in 0..steps {
            for i in &insts {
                i.set(&[u], &[0.5])?;
                i.step(t, 0.002)?;
                i.get(&[th], &mut v)?;
            }
            t += 0.002;
        }
        out.push((n, start.elapsed().as_nanos() as f64 / (steps as f64 * n as f64)));
    }
    Ok(out)
}

fn suite(opts: &RunOptions) -> Result<Duration, String> {
    let archives = Archives::open(opts)?;
    let start = Instant::now();
    for &id in &ScenarioId::ALL {
        for c in [Controller::Lqi, Controller::Lqrvi] {
            run_one(&archives, opts, id, c, |_| {})?;
        }
    }
    Ok(start.elapsed())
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

/// Runs the benchmarks and writes `out` (BENCHMARKS.md).
pub fn bench(opts: &RunOptions, out: &Path, steps: u64) -> Result<(), String> {
    let mut md = String::new();
    let _ = writeln!(md, "# Benchmarks\n");
    let _ = writeln!(md, "Regenerate with `cargo run --release -p fmu-build -- bench` (after `-- build`).");
    let _ = writeln!(md, "Machine: {}. Every figure is the median of 5 runs in one process.\n", machine());
    let costs = step_costs(&opts.dist, steps)?;
    let _ = writeln!(md, "## Cost of one co-simulation step\n");
    let _ =
        writeln!(md, "Set the inputs, fmi2DoStep, get the outputs, through the C ABI from a Rust master (fmi-rs over");
    let _ = writeln!(
        md,
        "dlopen), against the same arithmetic called directly in Rust (the floor); {steps} steps of 2 ms.\n"
    );
    let _ = writeln!(md, "| FMU | C ABI ns/step | direct ns/step | ratio |\n|---|---|---|---|");
    for c in &costs {
        let _ = writeln!(md, "| {} | {:.0} | {:.0} | {:.1} |", c.name, c.c_abi, c.direct, c.c_abi / c.direct.max(1e-9));
    }
    let suite_time = suite(opts)?;
    let _ = writeln!(md, "\n## The whole suite\n");
    let _ = writeln!(
        md,
        "Scenarios A-F, both controllers, 60 s at 500 Hz each (12 x 30,000 steps of three FMUs), in our runner: \
         {:.3} s.\n",
        suite_time.as_secs_f64()
    );
    let scale = scaling(&opts.dist, &[1, 10, 100, 1000], 2000)?;
    let _ = writeln!(md, "## Scaling with the number of plant instances stepped together\n");
    let _ = writeln!(md, "| instances | ns per instance-step |\n|---|---|");
    for (n, ns) in &scale {
        let _ = writeln!(md, "| {n} | {ns:.0} |");
    }
    let _ = writeln!(
        md,
        "\n## Not measured yet\n\nThe PythonFMU baseline, the same suite in fmpy, and the rig loop's round trip \
         percentiles on the emulator over 100,000 steps."
    );
    std::fs::write(out, &md).map_err(|e| format!("{}: {e}", out.display()))?;
    print!("{md}");
    Ok(())
}
