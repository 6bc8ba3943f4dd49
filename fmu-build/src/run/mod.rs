//! `fmu-build run`: the article's experiments A-F through the packaged FMUs.

pub mod article;
pub mod cosim;
pub mod output;
pub mod plot;
pub mod presets;
pub mod report;
pub mod suite;

use std::path::PathBuf;

use vtol_fmi::metrics::{compute, Metrics, Samples};
use vtol_fmi::scenario::{Scenario, ScenarioId};

use crate::master::{Archive, Fmi};
use cosim::{Loop, Master, Trace};
use presets::{Controller, Preset, RviForm};

/// Communication step = controller sample time, s.
pub const STEP: f64 = 0.002;
/// Length of every experiment, s.
pub const DURATION: f64 = 60.0;

/// What to run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Scenarios.
    pub scenarios: Vec<ScenarioId>,
    /// Controllers.
    pub controllers: Vec<Controller>,
    /// Plant strength and gains.
    pub preset: Preset,
    /// Reading of Eq. 37.
    pub rvi_form: RviForm,
    /// Master algorithm.
    pub master: Master,
    /// The plant FMU (AeroPendulum, or RigAdapter).
    pub plant_fmu: PathBuf,
    /// The plant model's options (and, for the rig-like plant, the controller's sensor path
    /// and the master's delay).
    pub plant_model: presets::PlantModel,
    /// Start values for the plant beyond the preset.
    pub plant_extra: Vec<(String, f64)>,
    /// String start values for the plant (the rig's port).
    pub plant_strings: Vec<(String, String)>,
    /// Start values for the LQ-RVI controller after the preset's (tuned or perturbed
    /// parameters; the LQI baseline keeps the preset).
    pub lqrvi_extra: Vec<(String, f64)>,
    /// Start values for the LQI controller after the preset's (a tuned LQI).
    pub lqi_extra: Vec<(String, f64)>,
    /// Folder of the packaged FMUs (the FMI 2.0 ones; FMI 3.0's are in its `fmi3/`).
    pub dist: PathBuf,
    /// Which generation of the FMUs runs.
    pub fmi: Fmi,
    /// Length of each run, s.
    pub duration: f64,
}

impl RunOptions {
    /// What the measured columns come from: "rig" when the plant is RigAdapter (the rig, its
    /// emulator or the firmware in simavr), else "sim".
    pub fn source(&self) -> &'static str {
        let stem = self.plant_fmu.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        if stem == "RigAdapter" {
            "rig"
        } else {
            "sim"
        }
    }
}

/// One scenario and controller.
pub struct RunResult {
    /// Which scenario.
    pub scenario: ScenarioId,
    /// Which controller.
    pub controller: Controller,
    /// Every signal.
    pub trace: Trace,
    /// Metrics over t_k, k = 0..n-1.
    pub metrics: Metrics,
}

/// The FMUs a run loads, unzipped once.
pub struct Archives {
    signals: Archive,
    controller: Archive,
    plant: Archive,
}

impl Archives {
    /// Opens the packaged FMUs.
    pub fn open(opts: &RunOptions) -> Result<Archives, String> {
        Ok(Archives {
            signals: Archive::open(&opts.fmi.dir(&opts.dist).join("ScenarioSignals.fmu"))?,
            controller: Archive::open(&opts.fmi.dir(&opts.dist).join("LqRviController.fmu"))?,
            plant: Archive::open(&opts.plant_fmu)?,
        })
    }
}

/// Runs one scenario with one controller.
pub fn run_one(
    archives: &Archives,
    opts: &RunOptions,
    id: ScenarioId,
    controller: Controller,
    on_step: impl FnMut(usize),
) -> Result<RunResult, String> {
    let scenario = Scenario::new(id);
    let name = format!("{}_{}", id.letter(), controller.name());
    let signals = archives.signals.instantiate(&format!("signals_{name}"))?;
    let ctrl = archives.controller.instantiate(&format!("controller_{name}"))?;
    let plant = archives.plant.instantiate(&format!("plant_{name}"))?;
    let n = (opts.duration / STEP).round() as usize;
    let stop = Some(n as f64 * STEP);
    // Every instance enters initialisation mode with its start values; the loop then
    // resolves the initial values and ends initialisation (Loop::initialize).
    signals.enter(0.0, stop, &presets::signal_params(&scenario), &[])?;
    let mut ctrl_params = presets::controller_params(opts.preset, controller, opts.rvi_form);
    ctrl_params.extend(opts.plant_model.controller_params());
    let extra = if controller == Controller::LqRvi { &opts.lqrvi_extra } else { &opts.lqi_extra };
    ctrl_params.extend(extra.iter().map(|(k, v)| (k.as_str(), *v)));
    ctrl.enter(0.0, stop, &ctrl_params, &[])?;
    let mut plant_params = presets::plant_params(opts.preset, &scenario);
    plant_params.extend(opts.plant_model.plant_params());
    plant_params.retain(|(name, _)| plant.has(name));
    let extra: Vec<(&str, f64)> = opts.plant_extra.iter().map(|(k, v)| (k.as_str(), *v)).collect();
    plant_params.extend(extra);
    let strings: Vec<(&str, &str)> = opts.plant_strings.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect();
    plant.enter(0.0, stop, &plant_params, &strings)?;
    let closed_loop = Loop::new(&signals, &ctrl, &plant)?;
    let master = opts.plant_model.master(opts.master);
    closed_loop.initialize(master)?;
    let trace = closed_loop.run(master, STEP, n, on_step)?;
    for inst in [&signals, &ctrl, &plant] {
        inst.terminate();
    }
    let cols = ["t", "theta_ref", "theta", "u"].map(|c| trace.column(c));
    let samples = Samples { t: &cols[0][..n], r: &cols[1][..n], theta: &cols[2][..n], u: &cols[3][..n] };
    let metrics = compute(&samples, &scenario.events());
    Ok(RunResult { scenario: id, controller, trace, metrics })
}
