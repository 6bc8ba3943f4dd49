//! Per-step cost through the C ABI against the same arithmetic called directly, the whole
//! suite in our runner, and scaling with the number of instances stepped together.

use std::time::{Duration, Instant};

use vtol_fmi::arm::MotorArm;
use vtol_fmi::controller::{ControllerInputs, LqRviController};
use vtol_fmi::plant::params::PlantParams;
use vtol_fmi::plant::AeroPendulum;
use vtol_fmi::scenario::{Scenario, ScenarioId, ScenarioSignals};

use super::inputs::Trajectory;
use super::ns_per;
use crate::master::Instance;
use crate::run::presets::Controller;
use crate::run::{run_one, Archives, RunOptions};

/// One FMU's per-step cost.
pub struct StepCost {
    /// The FMU.
    pub name: &'static str,
    /// ns per step through the C ABI.
    pub c_abi: f64,
    /// ns per step of the same arithmetic called directly.
    pub direct: f64,
}

/// ns per set-inputs, fmi2DoStep, get-outputs cycle of `inst` (median of 5 runs of `n`): the
/// order FMI 2.0 section 4.2.4 allows after initialisation, which both masters use. Step k
/// sets `feed`'s row k (cycled) to `inputs`, the value references of `feed.names`.
pub fn c_abi_step(
    inst: &Instance,
    inputs: &[u32],
    feed: &Trajectory,
    outputs: &[u32],
    n: u64,
    t0: f64,
    h: f64,
) -> Result<f64, String> {
    if inputs.len() != feed.names.len() || (!inputs.is_empty() && feed.rows() == 0) {
        return Err(format!("{} inputs but rows of {} values", inputs.len(), feed.names.len()));
    }
    let mut out = vec![0.0; outputs.len()];
    let mut t = t0;
    let mut k = 0;
    let mut err = Ok(());
    let ns = ns_per(n, 5, || {
        for _ in 0..n {
            if let Err(e) =
                inst.set(inputs, feed.row(k)).and_then(|_| inst.step(t, h)).and_then(|_| inst.get(outputs, &mut out))
            {
                err = Err(e);
                return;
            }
            t += h;
            k += 1;
        }
    });
    err.map(|_| ns)
}

/// ns per step of the plant model called directly (`arm`), fed the loop's rows (u, u_dist,
/// tau_d): the arithmetic a step must do.
pub fn plant_direct(n: u64, arm: MotorArm, feed: &Trajectory) -> Result<f64, String> {
    let mut step = plant_stepper(arm, feed)?;
    Ok(ns_per(n, 5, || step(n)))
}

/// Runs `n` steps of the plant model called directly (`arm`), fed the loop's rows from where
/// the previous call stopped, reading theta, thetadot and thetaddot after each.
pub fn plant_stepper(arm: MotorArm, feed: &Trajectory) -> Result<impl FnMut(u64) + '_, String> {
    let mut p = AeroPendulum::new(PlantParams { arm, ..Default::default() });
    p.initialize()?;
    let mut k = 0;
    Ok(move |n| {
        let mut acc = 0.0;
        for _ in 0..n {
            let r = feed.row(k);
            p.inputs = vtol_fmi::plant::PlantInputs { u: r[0], u_dist: r[1], tau_d: r[2] };
            let _ = p.step(0.002);
            acc += p.theta() + p.thetadot() + p.thetaddot();
            k += 1;
        }
        std::hint::black_box(acc);
    })
}

/// ns per tick of the default controller called directly, fed the loop's rows (theta_ref,
/// theta, thetadot, thetaddot, e_noise).
pub fn controller_direct(n: u64, feed: &Trajectory) -> Result<f64, String> {
    let mut step = controller_stepper(feed)?;
    Ok(ns_per(n, 5, || step(n)))
}

/// Runs `n` ticks of the default controller called directly, fed the loop's rows from where
/// the previous call stopped, reading u after each.
pub fn controller_stepper(feed: &Trajectory) -> Result<impl FnMut(u64) + '_, String> {
    let mut c = LqRviController::default();
    c.initialize(0.0)?;
    let (mut t, mut k) = (0.0, 0);
    Ok(move |n| {
        let mut acc = 0.0;
        for _ in 0..n {
            let r = feed.row(k);
            c.set_inputs(ControllerInputs {
                theta_ref: r[0],
                theta: r[1],
                thetadot: r[2],
                thetaddot: r[3],
                e_noise: r[4],
                ..Default::default()
            });
            c.step(t, 0.002);
            acc += c.output().u;
            t += 0.002;
            k += 1;
        }
        std::hint::black_box(acc);
    })
}

/// The per-step cost of each FMU against its direct floor, both fed the loop's inputs.
pub fn step_costs(
    archives: &Archives,
    n: u64,
    plant_in: &Trajectory,
    controller_in: &Trajectory,
) -> Result<Vec<StepCost>, String> {
    let mut rows = Vec::new();
    // Plant: u in, theta/thetadot/thetaddot out.
    let i = archives.plant().instantiate("bench")?;
    i.initialize(0.0, None, &[("Kt", 0.20706)])?;
    let ins: Vec<u32> = plant_in.names.iter().map(|v| i.vr(v)).collect::<Result<_, _>>()?;
    let outs = [i.vr("theta")?, i.vr("thetadot")?, i.vr("thetaddot")?];
    let c_abi = c_abi_step(&i, &ins, plant_in, &outs, n, 0.0, 0.002)?;
    let direct = plant_direct(n, MotorArm::CALIBRATED, plant_in)?;
    rows.push(StepCost { name: "AeroPendulum", c_abi, direct });
    // Controller: five inputs in, u out.
    let i = archives.controller().instantiate("bench")?;
    i.initialize(0.0, None, &[])?;
    let ins: Vec<u32> = controller_in.names.iter().map(|v| i.vr(v)).collect::<Result<_, _>>()?;
    let outs = [i.vr("u")?];
    let c_abi = c_abi_step(&i, &ins, controller_in, &outs, n, 0.0, 0.002)?;
    let direct = controller_direct(n, controller_in)?;
    rows.push(StepCost { name: "LqRviController", c_abi, direct });
    // Signals: no input, four outputs.
    let i = archives.signals().instantiate("bench")?;
    i.initialize(0.0, None, &[])?;
    let outs: Vec<u32> =
        ["theta_ref", "u_dist", "tau_d", "e_noise"].iter().map(|v| i.vr(v)).collect::<Result<_, _>>()?;
    let c_abi = c_abi_step(&i, &[], &Trajectory { names: &[], values: Vec::new() }, &outs, n, 0.0, 0.002)?;
    let mut s = ScenarioSignals::default();
    s.scenario = Scenario::new(ScenarioId::D);
    s.initialize(0.0)?;
    let (mut t, mut acc) = (0.0, 0.0);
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

/// ns per instance-step with `counts` plant instances stepped together.
pub fn scaling(archives: &Archives, counts: &[usize], steps: u64) -> Result<Vec<(usize, f64)>, String> {
    let a = archives.plant();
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

/// Wall time of scenarios A-F, both controllers, in our runner.
pub fn suite(archives: &Archives, opts: &RunOptions) -> Result<Duration, String> {
    let start = Instant::now();
    for &id in ScenarioId::ALL {
        for c in [Controller::Lqi, Controller::LqRvi] {
            run_one(archives, opts, id, c, |_| {})?;
        }
    }
    Ok(start.elapsed())
}
