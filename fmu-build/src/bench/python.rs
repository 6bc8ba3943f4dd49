//! The Python baselines: the same LQI controller written as a PythonFMU (pythonfmu from
//! PyPI), stepped by the same Rust master as our LqRviController, and the A-F suite in fmpy.
//!
//! A PythonFMU's binary leaves the Python C API unresolved: the host must have libpython
//! loaded and know where the standard library is. So the PythonFMU half runs in a child
//! process of this binary (`fmu-build bench-python-child`) started with LD_PRELOAD and
//! PYTHONHOME; the child also times our controller, so both figures share one process.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

use vtol_fmi::controller::law::ControllerKind;
use vtol_fmi::controller::params::MeasuredDerivative;

use super::inputs::Trajectory;
use super::steps::c_abi_step;
use crate::master::Archive;

/// What the Python side of the benchmarks measured.
pub struct PythonFigures {
    /// ns per step of our controller, in the child.
    pub ours_ns: f64,
    /// ns per step of the PythonFMU controller, in the child.
    pub python_ns: f64,
    /// Largest |u_ours - u_python| over the agreement run, V.
    pub max_du: f64,
    /// Steps of the agreement run.
    pub agreement_steps: u64,
    /// The interpreter and pythonfmu version.
    pub versions: String,
    /// Seconds for A-F, both controllers, in a hand-written fmpy loop.
    pub fmpy_suite_s: f64,
}

/// The interpreter to use: `--python`, else the test venv, else `python3`.
pub fn interpreter(root: &Path, explicit: Option<PathBuf>) -> PathBuf {
    explicit.unwrap_or_else(|| {
        let venv = root.join(".venv/bin/python");
        if venv.exists() {
            venv
        } else {
            PathBuf::from("python3")
        }
    })
}

fn run_json(cmd: &mut Command, what: &str) -> Result<Value, String> {
    let out = cmd.output().map_err(|e| format!("{what}: cannot start: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "{what} failed ({}): {}{}",
            out.status,
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().rev().find(|l| l.starts_with('{')).ok_or_else(|| format!("{what}: no JSON in {text}"))?;
    serde_json::from_str(line).map_err(|e| format!("{what}: {e}: {line}"))
}

fn num(v: &Value, key: &str) -> Result<f64, String> {
    v[key].as_f64().ok_or_else(|| format!("no number '{key}' in {v}"))
}

fn text(v: &Value, key: &str) -> String {
    v[key].as_str().unwrap_or("?").to_string()
}

/// Builds the PythonFMU, times it against ours in a child process, and times the fmpy suite.
pub fn baselines(root: &Path, dist: &Path, python: &Path, steps: u64) -> Result<PythonFigures, String> {
    let probe = run_json(
        Command::new(python).args([
            "-c",
            "import json, os, sys, sysconfig, pythonfmu, fmpy; print(json.dumps({'home': sys.base_prefix, \
             'lib': os.path.join(sysconfig.get_config_var('LIBDIR'), sysconfig.get_config_var('INSTSONAME')), \
             'version': sys.version.split()[0], 'pythonfmu': pythonfmu.__version__, 'fmpy': fmpy.__version__}))",
        ]),
        &format!("{} with pythonfmu and fmpy (pip install -r tests/requirements.txt)", python.display()),
    )?;
    let build_dir = root.join("target/bench");
    std::fs::create_dir_all(&build_dir).map_err(|e| format!("{}: {e}", build_dir.display()))?;
    let script = root.join("fmu-build/bench/lqi_python.py");
    let status = Command::new(python)
        .args(["-m", "pythonfmu", "build", "-f"])
        .arg(&script)
        .arg("-d")
        .arg(&build_dir)
        .status()
        .map_err(|e| format!("pythonfmu build: {e}"))?;
    if !status.success() {
        return Err(format!("pythonfmu build of {} failed ({status})", script.display()));
    }
    let exe = std::env::current_exe().map_err(|e| format!("cannot find this executable: {e}"))?;
    let child = run_json(
        Command::new(exe)
            .arg("bench-python-child")
            .arg("--pythonfmu")
            .arg(build_dir.join("LqiPython.fmu"))
            .arg("--ours")
            .arg(dist.join("LqRviController.fmu"))
            .arg("--steps")
            .arg(steps.to_string())
            .env("LD_PRELOAD", text(&probe, "lib"))
            .env("PYTHONHOME", text(&probe, "home")),
        "the PythonFMU benchmark child",
    )?;
    let suite = run_json(
        Command::new(python).arg(root.join("tests/python/bench_fmpy_suite.py")).env("VTOL_DIST", dist),
        "the fmpy suite",
    )?;
    Ok(PythonFigures {
        ours_ns: num(&child, "ours_ns")?,
        python_ns: num(&child, "python_ns")?,
        max_du: num(&child, "max_du")?,
        agreement_steps: num(&child, "agreement_steps")? as u64,
        versions: format!(
            "Python {}, pythonfmu {}, fmpy {}",
            text(&probe, "version"),
            text(&probe, "pythonfmu"),
            text(&probe, "fmpy")
        ),
        fmpy_suite_s: num(&suite, "seconds")?,
    })
}

const INPUTS: [&str; 5] = ["theta_ref", "theta", "thetadot", "thetaddot", "e_noise"];

/// The child: our LqRviController (LQI, derivatives from the inputs) and the PythonFMU LQI with
/// our gains, first side by side on varying inputs (they must agree), then timed by the same
/// master loop. Prints one JSON line.
pub fn child(pythonfmu: &Path, ours: &Path, steps: u64) -> Result<(), String> {
    let oa = Archive::open(ours)?;
    let o = oa.instantiate("ours")?;
    let lqi = f64::from(ControllerKind::Lqi.item());
    let from_inputs = f64::from(MeasuredDerivative::Inputs.item());
    o.initialize(0.0, None, &[("controller", lqi), ("derivative_source", from_inputs), ("encoder_cpr", 0.0)])?;
    let mut k = [0.0; 6];
    let names = ["gain_th", "gain_thd", "gain_thdd", "gain_eps", "T", "u_max"];
    let vrs: Vec<u32> = names.iter().map(|n| o.vr(n)).collect::<Result<_, _>>()?;
    o.get(&vrs, &mut k)?;
    let pa = Archive::open(pythonfmu)?;
    let p = pa.instantiate("python")?;
    let py_params: Vec<(&str, f64)> = ["k_th", "k_thd", "k_thdd", "k_eps", "T", "u_max"].into_iter().zip(k).collect();
    p.initialize(0.0, None, &py_params)?;
    let (h, agreement_steps) = (k[4], 20_000u64);
    let oi: Vec<u32> = INPUTS.iter().map(|n| o.vr(n)).collect::<Result<_, _>>()?;
    let pi: Vec<u32> = INPUTS.iter().map(|n| p.vr(n)).collect::<Result<_, _>>()?;
    let (ou, pu) = ([o.vr("u")?], [p.vr("u")?]);
    let (mut uo, mut up, mut max_du) = ([0.0], [0.0], 0.0f64);
    for s in 0..agreement_steps {
        let t = s as f64 * h;
        let x = [1.0, (0.7 * t).sin(), 0.7 * (0.7 * t).cos(), -0.49 * (0.7 * t).sin(), 1e-3 * (13.0 * t).sin()];
        // Both compute the tick in the step from the inputs set before it (SPEC.md section 6).
        o.set(&oi, &x)?;
        o.step(t, h)?;
        o.get(&ou, &mut uo)?;
        p.set(&pi, &x)?;
        p.step(t, h)?;
        p.get(&pu, &mut up)?;
        max_du = max_du.max((uo[0] - up[0]).abs());
    }
    let t0 = agreement_steps as f64 * h;
    // Both timed on the same varying inputs (the agreement's formula, 1,000 rows cycled).
    let values: Vec<f64> = (0..1000)
        .flat_map(|s| {
            let t = s as f64 * h;
            [1.0, (0.7 * t).sin(), 0.7 * (0.7 * t).cos(), -0.49 * (0.7 * t).sin(), 1e-3 * (13.0 * t).sin()]
        })
        .collect();
    let feed = Trajectory { names: &INPUTS, values };
    let ours_ns = c_abi_step(&o, &oi, &feed, &ou, steps, t0, h)?;
    // The PythonFMU is about 10^4 times slower: fewer steps give the same precision.
    let python_ns = c_abi_step(&p, &pi, &feed, &pu, (steps / 100).max(1000), t0, h)?;
    println!(
        "{}",
        serde_json::json!({"ours_ns": ours_ns, "python_ns": python_ns, "max_du": max_du, "agreement_steps": agreement_steps})
    );
    o.terminate();
    p.terminate();
    Ok(())
}
