//! Per-step cost as a C host sees it: the packaged binary opened with dlopen and its FMI
//! functions called through plain function pointers (no importer library in between), in
//! the two call orders FMI 2.0 allows after initialisation, beside the model's own
//! arithmetic called directly in the same run.

use std::ffi::{c_char, c_uint, c_void, CString};
use std::path::Path;

use vtol_fmi::arm::MotorArm;
use vtol_fmi::fmi2::ffi::{
    Fmi2CallbackFunctions, Fmi2Component, Fmi2Status, Fmi2ValueReference as Vr, FMI2_CO_SIMULATION,
};
use vtol_fmi::fmi2::functions::*;

use super::inputs::Trajectory;
use crate::binary::{fmi2_logger, Binary};
use crate::master::fmi2::Archive;
use crate::run::Archives;

/// A logger that drops everything (the instances run with loggingOn = false, so it is
/// never called).
unsafe extern "C" fn quiet(
    _: *mut c_void,
    _: *const c_char,
    _: c_uint,
    _: *const c_char,
    _: *const c_char,
    _: *const c_char,
) {
}

/// One FMU's cost per step, ns.
pub struct HostCost {
    /// The FMU.
    pub name: &'static str,
    /// Set the loop's inputs, fmi2DoStep, get the loop's outputs (what the runner reads).
    pub loop_outputs: f64,
    /// Set the inputs, fmi2DoStep, get every output (what an SSP master records).
    pub every_output: f64,
    /// The same arithmetic called directly in Rust.
    pub direct: f64,
    /// The floor FMU (fmu-build/bench/floor_fmu.c) with the same inputs and loop outputs,
    /// set, stepped and read the same way; Err: why it was not measured (no C compiler).
    pub floor: Result<f64, String>,
    /// How many inputs and loop outputs.
    pub shape: (usize, usize),
}

/// The floor FMU's source, compiled by the bench (`cc -O2`) for each shape it measures.
const FLOOR_SOURCE: &str = include_str!("../../bench/floor_fmu.c");

/// Compiles the floor FMU with `nin` inputs and `nout` outputs into `dir`.
fn build_floor(dir: &Path, nin: usize, nout: usize) -> Result<std::path::PathBuf, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let src = dir.join("floor_fmu.c");
    std::fs::write(&src, FLOOR_SOURCE).map_err(|e| format!("{}: {e}", src.display()))?;
    let so = dir.join(format!("floor_{nin}_{nout}.so"));
    let out = std::process::Command::new(std::env::var("CC").unwrap_or_else(|_| "cc".into()))
        .args(["-O2", "-shared", "-fPIC", &format!("-DNIN={nin}"), &format!("-DNOUT={nout}"), "-o"])
        .arg(&so)
        .arg(&src)
        .arg("-lm")
        .output()
        .map_err(|e| format!("no C compiler (cc: {e})"))?;
    if !out.status.success() {
        return Err(format!("cc failed: {}", String::from_utf8_lossy(&out.stderr).trim()));
    }
    Ok(so)
}

struct Host {
    _binary: Binary,
    c: Fmi2Component,
    set: fmi2SetReal::Type,
    get: fmi2GetReal::Type,
    step: fmi2DoStep::Type,
    free: fmi2FreeInstance::Type,
}

impl Host {
    fn open(archive: &Archive, dir: &Path, id: &str) -> Result<Host, String> {
        Host::load(&dir.join(format!("binaries/linux64/{id}.so")), archive.guid(), id)
    }

    /// An initialised Co-Simulation instance of the FMI 2.0 binary `so`.
    fn load(so: &Path, guid: &str, id: &str) -> Result<Host, String> {
        let binary = Binary::load(so, &so.display().to_string(), id)?;
        let instantiate = binary.get(fmi2Instantiate::SYMBOL)?;
        let setup = binary.get(fmi2SetupExperiment::SYMBOL)?;
        let enter = binary.get(fmi2EnterInitializationMode::SYMBOL)?;
        let exit = binary.get(fmi2ExitInitializationMode::SYMBOL)?;
        let (set, get) = (binary.get(fmi2SetReal::SYMBOL)?, binary.get(fmi2GetReal::SYMBOL)?);
        let (step, free) = (binary.get(fmi2DoStep::SYMBOL)?, binary.get(fmi2FreeInstance::SYMBOL)?);
        let callbacks = Box::leak(Box::new(Fmi2CallbackFunctions {
            logger: fmi2_logger(quiet),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: std::ptr::null_mut(),
        }));
        let name = CString::new(format!("bench-{id}")).map_err(|e| e.to_string())?;
        let guid = CString::new(guid).map_err(|e| e.to_string())?;
        // SAFETY: valid C strings and callbacks that outlive the instance (leaked above).
        let c =
            unsafe { instantiate(name.as_ptr(), FMI2_CO_SIMULATION, guid.as_ptr(), std::ptr::null(), callbacks, 0, 0) };
        if c.is_null() {
            return Err(format!("{id}: fmi2Instantiate returned NULL"));
        }
        // SAFETY: a live instance of this library.
        let ok = unsafe {
            setup(c, 0, 0.0, 0.0, 0, 0.0) == Fmi2Status::Ok && enter(c) == Fmi2Status::Ok && exit(c) == Fmi2Status::Ok
        };
        if !ok {
            return Err(format!("{id}: initialisation failed"));
        }
        Ok(Host { _binary: binary, c, set, get, step, free })
    }
}

/// Set/step/get cycles on one instance, fed a trajectory's rows one after the other from
/// where the previous run stopped (the instance's time goes on with them).
struct Cycler<'a> {
    host: &'a Host,
    inputs: &'a [Vr],
    feed: &'a Trajectory,
    out: Vec<f64>,
    k: usize,
    t: f64,
    h: f64,
    failed: bool,
}

impl<'a> Cycler<'a> {
    fn new(host: &'a Host, inputs: &'a [Vr], feed: &'a Trajectory, h: f64) -> Self {
        Cycler { host, inputs, feed, out: Vec::new(), k: 0, t: 0.0, h, failed: false }
    }

    /// `n` cycles reading `outputs`.
    fn run(&mut self, n: u64, outputs: &[Vr]) {
        self.out.resize(outputs.len(), 0.0);
        let host = self.host;
        for _ in 0..n {
            let vals = self.feed.row(self.k);
            self.k += 1;
            // SAFETY: a live instance; the arrays hold as many elements as passed.
            let ok = unsafe {
                (host.set)(host.c, self.inputs.as_ptr(), self.inputs.len(), vals.as_ptr()) == Fmi2Status::Ok
                    && (host.step)(host.c, self.t, self.h, 1) == Fmi2Status::Ok
                    && (host.get)(host.c, outputs.as_ptr(), outputs.len(), self.out.as_mut_ptr()) == Fmi2Status::Ok
            };
            self.failed |= !ok;
            self.t += self.h;
        }
    }
}

impl Drop for Host {
    fn drop(&mut self) {
        // SAFETY: the instance was made by this library and is freed once.
        unsafe { (self.free)(self.c) };
    }
}

/// The FMU `id` and the floor FMU of its shape, fed `feed` from a C host, timed in interleaved
/// rounds with the model called directly (`direct`).
fn measure(
    archive: &Archive,
    id: &'static str,
    feed: &Trajectory,
    loop_outputs: &[&str],
    n: u64,
    direct: &mut dyn FnMut(u64),
    floor_dir: &Path,
) -> Result<HostCost, String> {
    let host = Host::open(archive, archive.dir(), id)?;
    let vrs = |names: &[&str]| -> Result<Vec<Vr>, String> {
        names.iter().map(|v| archive.vr(v).ok_or(format!("{id}: no {v}"))).collect()
    };
    let (ins, outs): (Vec<Vr>, Vec<Vr>) = (vrs(feed.names)?, vrs(loop_outputs)?);
    let every: Vec<Vr> = archive.outputs();
    // The floor with the same shape: inputs at 0.., the loop outputs after them.
    let (nin, nout) = (ins.len(), outs.len());
    let floor_host = build_floor(floor_dir, nin, nout).and_then(|so| Host::load(&so, "floor", id));
    let fin: Vec<Vr> = (0..nin as Vr).collect();
    let fout: Vec<Vr> = (nin as Vr..(nin + nout) as Vr).collect();
    // One instance for both call orders (its time goes on from one run to the next).
    let cycler = std::cell::RefCell::new(Cycler::new(&host, &ins, feed, 0.002));
    let mut floor = floor_host.as_ref().ok().map(|f| Cycler::new(f, &fin, feed, 0.002));
    let mut loop_run = |n| cycler.borrow_mut().run(n, &outs);
    let mut every_run = |n| cycler.borrow_mut().run(n, &every);
    let mut floor_run = |n| {
        if let Some(f) = floor.as_mut() {
            f.run(n, &fout);
        }
    };
    let [floor_ns, direct_ns, loop_ns, every_ns] =
        super::interleaved(n, ROUNDS, [&mut floor_run, direct, &mut loop_run, &mut every_run]);
    if cycler.borrow().failed || floor.as_ref().is_some_and(|f| f.failed) {
        return Err(format!("{id}: a call in the benchmark loop failed"));
    }
    let floor = floor_host.map(|_| floor_ns);
    Ok(HostCost {
        name: id,
        loop_outputs: loop_ns,
        every_output: every_ns,
        direct: direct_ns,
        floor,
        shape: (nin, nout),
    })
}

/// Rounds of the interleaved timings (each of `n` steps), whose medians the table gives.
pub const ROUNDS: usize = 7;

/// The plant and the controller, from a C host's side (the FMI 2.0 archives the bench opened),
/// fed the loop's own inputs, beside the floor FMU of the same shape.
pub fn costs(
    archives: &Archives,
    n: u64,
    plant_in: &Trajectory,
    controller_in: &Trajectory,
) -> Result<Vec<HostCost>, String> {
    fn fmi2<'a>(id: &str, m: &'a crate::master::Archive) -> Result<&'a Archive, String> {
        m.as_fmi2().ok_or_else(|| format!("the C host measures the FMI 2.0 {id}"))
    }
    let (plant, controller) =
        (fmi2("AeroPendulum", archives.plant())?, fmi2("LqRviController", archives.controller())?);
    // The plant FMU runs with its default parameters, Table 1's arm.
    let mut plant_direct = super::steps::plant_stepper(MotorArm::TABLE1, plant_in)?;
    let mut controller_direct = super::steps::controller_stepper(controller_in)?;
    let floor_dir = std::env::temp_dir().join(format!("fmu-build-floor-{}", std::process::id()));
    let plant_outs = ["theta", "thetadot", "thetaddot"];
    let costs = (|| {
        Ok(vec![
            measure(plant, "AeroPendulum", plant_in, &plant_outs, n, &mut plant_direct, &floor_dir)?,
            measure(controller, "LqRviController", controller_in, &["u"], n, &mut controller_direct, &floor_dir)?,
        ])
    })();
    let _ = std::fs::remove_dir_all(&floor_dir);
    costs
}
