//! `fmu-build run`: the article's experiments A-F through the packaged FMUs.

pub mod article;
pub mod command;
pub mod config;
pub mod console;
pub mod cosim;
pub mod landing;
pub mod link;
pub mod live;
pub mod outdir;
pub mod output;
pub mod overrides;
pub mod plot;
pub mod presets;
pub mod readback;
pub mod rebuild;
pub mod record;
pub mod report;
pub mod rest;
pub mod rig_hooks;
pub mod settings;
pub mod signals;
pub mod sitting;
pub mod stop;
pub mod suite;
pub mod summary;
pub mod view;
pub mod why;

use std::path::PathBuf;

use std::time::{Duration, Instant};

use vtol_fmi::metrics::{compute, Metrics, Samples};
use vtol_fmi::scenario::{Scenario, ScenarioId};

use crate::master::{Archive, Fmi, Instance};
use cosim::{Loop, Master, Trace, MAX_COLUMNS};
use presets::{Controller, Preset, RviForm};
use record::{Recorder, RowSink};

/// Communication step = controller sample time, s.
pub const STEP: f64 = 0.002;
/// Length of every experiment, s.
pub const DURATION: f64 = 60.0;
/// Longest sleep of a paced run between two looks at the stop requests.
const PACING_SLICE: Duration = Duration::from_millis(20);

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
    /// Start values for the signal source after the scenario's (prefilter_tau: a smooth
    /// reference with its derivatives).
    pub signals_extra: Vec<(String, f64)>,
    /// Folder of the packaged FMUs (the FMI 2.0 ones; FMI 3.0's are in its `fmi3/`).
    pub dist: PathBuf,
    /// Which generation of the FMUs runs.
    pub fmi: Fmi,
    /// Length of each run, s.
    pub duration: f64,
    /// Every start value beyond the presets, with its origin (for the record of the run).
    pub overrides: Vec<overrides::Override>,
    /// The settings that do nothing in this run, with the reason (warned about before it runs).
    pub ignored: Vec<String>,
    /// Where the tuned parameters came from (`--controller-params`).
    pub tuned: Option<config::TunedFrom>,
    /// Pace the master to the wall clock at this many simulated seconds per second (the
    /// model runs as the rig would; the rig adapter paces itself). None: as fast as it goes.
    pub realtime: Option<f64>,
    /// How `fmu-build run`'s runs land after the experiment (the rig's by default); None: the
    /// motors stop at the experiment's end, wherever the arm is.
    pub landing: Option<landing::Landing>,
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

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum End {
    /// Every step ran.
    Complete,
    /// Cut short at `t` (the last row recorded) by a stop request or a failure: `why` says
    /// which, with the simulated time and the step.
    Stopped {
        /// Simulated time of the last recorded row, s.
        t: f64,
        /// Steps completed.
        steps: usize,
        /// What stopped it.
        why: String,
        /// A stop request (signal or key), not a failure.
        requested: bool,
    },
}

/// One scenario and controller.
pub struct RunResult {
    /// Which scenario.
    pub scenario: ScenarioId,
    /// Which controller.
    pub controller: Controller,
    /// Every signal (`run`: a thinned copy, for the plot).
    pub trace: Trace,
    /// Metrics over t_k, k = 0..n-1 (of the rows recorded, when the run was cut short).
    pub metrics: Metrics,
    /// How it ended.
    pub end: End,
    /// max and RMS |theta - theta_model| (rig runs, with the model run beside them).
    pub vs_model: Option<record::VsModel>,
    /// max and RMS |theta - theta_model_rig_like| (rig runs): the rig against the rig-like model.
    pub vs_rig_like: Option<record::VsModel>,
    /// The gains the controller reported after its initialisation.
    pub gains: Option<config::Gains>,
    /// Every parameter the three FMUs reported before the run (`fmu-build run`'s runs).
    pub read_back: Option<readback::ReadBack>,
    /// The scenario's events as the signal source's parameters place them.
    pub events: Vec<vtol_fmi::scenario::Event>,
    /// The CSV the rows went to (`fmu-build run`'s runs).
    pub csv: Option<PathBuf>,
    /// The simulated time of the last row recorded, s.
    pub t_end: f64,
    /// What the rig adapter wrote to stop the rig, read back from it after the run.
    pub rig_stop: Option<RigStop>,
    /// The rig link judged (rig runs).
    pub link: Option<link::Verdict>,
    /// How the run landed after the experiment (`fmu-build run`'s runs with a landing).
    pub landing: Option<landing::Landed>,
}

/// The rig adapter's own record of the frames it wrote to stop the rig (its outputs
/// `stop_frames`, `estop_frames`, `stop_verified`, read after fmi2Terminate or an error).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RigStop {
    /// STOP frames written.
    pub stop: i64,
    /// ESTOP frames written.
    pub estop: i64,
    /// 1: telemetry showed the motors disarmed after the last stop; 0: not; -1: no stop.
    pub verified: i64,
}

impl RigStop {
    /// Reads the record from the rig adapter `inst` (None for a plant without one).
    fn read(inst: &Instance) -> Option<RigStop> {
        Some(RigStop {
            stop: inst.get_integer("stop_frames").ok()?,
            estop: inst.get_integer("estop_frames").ok()?,
            verified: inst.get_integer("stop_verified").ok()?,
        })
    }

    /// In words: "STOP x3 (the motors verified disarmed)".
    pub fn words(&self) -> String {
        let verified = match self.verified {
            1 => " (telemetry then showed the motors disarmed)",
            0 => " (no telemetry confirmed the motors disarmed)",
            _ => "",
        };
        match (self.stop, self.estop) {
            (0, 0) => "no STOP or ESTOP frame".into(),
            (s, 0) => format!("STOP x{s}{verified}"),
            (0, e) => format!("ESTOP x{e}"),
            (s, e) => format!("STOP x{s}{verified} and ESTOP x{e}"),
        }
    }
}

impl RunResult {
    /// Why `metric` is not defined by this run (an event it needs came after the last row),
    /// or None where it is.
    pub fn undefined(&self, metric: article::Metric) -> Option<String> {
        use article::Metric;
        let needs = matches!(
            (self.scenario, metric),
            (ScenarioId::D | ScenarioId::E, Metric::Mp | Metric::Trec) | (ScenarioId::F, Metric::Os | Metric::Ts)
        );
        let missed = why::missed_events(self.scenario, &self.events, self.t_end);
        (needs && !missed.is_empty()).then(|| {
            let (what, t) = &missed[0];
            format!(
                "{what} at {} s comes at or after the run's end at {} s",
                crate::claims::g4(*t),
                crate::claims::g4(self.t_end)
            )
        })
    }
}

/// The FMUs a run loads, unzipped once.
pub struct Archives {
    signals: Archive,
    controller: Archive,
    plant: Archive,
    /// The model plant, for the model run beside a rig run.
    model: Option<Archive>,
}

impl Archives {
    /// Opens the packaged FMUs.
    pub fn open(opts: &RunOptions) -> Result<Archives, String> {
        let dir = opts.fmi.dir(&opts.dist);
        let model = if opts.source() == "rig" { Some(Archive::open(&dir.join("AeroPendulum.fmu"))?) } else { None };
        Ok(Archives {
            signals: Archive::open(&dir.join("ScenarioSignals.fmu"))?,
            controller: Archive::open(&dir.join("LqRviController.fmu"))?,
            plant: Archive::open(&opts.plant_fmu)?,
            model,
        })
    }

    /// The signal source.
    pub fn signals(&self) -> &Archive {
        &self.signals
    }

    /// The controller.
    pub fn controller(&self) -> &Archive {
        &self.controller
    }

    /// The plant (the model, or the rig's adapter).
    pub fn plant(&self) -> &Archive {
        &self.plant
    }

    /// (modelIdentifier, GUID) of every FMU a run loads.
    pub fn identities(&self) -> Vec<(String, String)> {
        [Some(&self.signals), Some(&self.controller), Some(&self.plant), self.model.as_ref()]
            .into_iter()
            .flatten()
            .map(Archive::identity)
            .collect()
    }

    /// The rig adapter (when the plant is the rig).
    pub fn rig(&self) -> Option<&Archive> {
        self.model.as_ref().map(|_| &self.plant)
    }
}

/// The three instances of one run, in initialisation mode with their start values.
struct Instances<'a> {
    signals: Instance<'a>,
    ctrl: Instance<'a>,
    plant: Instance<'a>,
}

/// Instantiates signals, controller and `plant` for one run and sets their start values
/// (`rig_values`: the plant's extra and string values, which only the rig's own run takes).
fn instances<'a>(
    archives: &'a Archives,
    plant: &'a Archive,
    opts: &RunOptions,
    id: ScenarioId,
    controller: Controller,
    tag: &str,
    rig_values: bool,
) -> Result<Instances<'a>, String> {
    let scenario = Scenario::new(id);
    let name = format!("{}_{}{tag}", id.letter(), controller.name());
    let signals = archives.signals.instantiate(&format!("signals_{name}"))?;
    let ctrl = archives.controller.instantiate(&format!("controller_{name}"))?;
    let plant = plant.instantiate(&format!("plant_{name}"))?;
    let n = steps(opts.duration);
    let stop = Some(n as f64 * STEP);
    // The controller and the plant go on through the landing, whose length depends on where
    // the experiment ends: their stop time is then left undefined (FMI 2.0 section 2.1.6);
    // the signal source ends with the experiment.
    let loop_stop = if opts.landing.is_some() { None } else { stop };
    // Every instance enters initialisation mode with its start values; the loop then
    // resolves the initial values and ends initialisation (Loop::initialize).
    let mut signal_params = presets::signal_params(&scenario);
    signal_params.extend(opts.signals_extra.iter().map(|(k, v)| (k.as_str(), *v)));
    signals.enter(0.0, stop, &signal_params, &[])?;
    let mut ctrl_params = presets::controller_params(opts.preset, controller, opts.rvi_form);
    ctrl_params.extend(opts.plant_model.controller_params());
    let extra = if controller == Controller::LqRvi { &opts.lqrvi_extra } else { &opts.lqi_extra };
    ctrl_params.extend(extra.iter().map(|(k, v)| (k.as_str(), *v)));
    ctrl.enter(0.0, loop_stop, &ctrl_params, &[])?;
    let mut plant_params = presets::plant_params(opts.preset, &scenario);
    plant_params.extend(opts.plant_model.plant_params());
    plant_params.retain(|(name, _)| plant.has(name));
    let mut strings: Vec<(&str, &str)> = vec![];
    if rig_values {
        plant_params.extend(opts.plant_extra.iter().map(|(k, v)| (k.as_str(), *v)));
        strings.extend(opts.plant_strings.iter().map(|(k, v)| (k.as_str(), v.as_str())));
    }
    plant.enter(0.0, loop_stop, &plant_params, &strings)?;
    Ok(Instances { signals, ctrl, plant })
}

/// Steps in a run of `duration` seconds.
pub fn steps(duration: f64) -> usize {
    (duration / STEP).round() as usize
}

/// Runs one scenario with one controller, every row kept in memory (`tune`, `study`).
pub fn run_one(
    archives: &Archives,
    opts: &RunOptions,
    id: ScenarioId,
    controller: Controller,
    on_step: impl FnMut(usize),
) -> Result<RunResult, String> {
    let scenario = Scenario::new(id);
    let i = instances(archives, &archives.plant, opts, id, controller, "", true)?;
    let closed_loop = Loop::new(&i.signals, &i.ctrl, &i.plant)?;
    let master = opts.plant_model.master(opts.master);
    let n = steps(opts.duration);
    let mut trace = Trace::new(closed_loop.columns().to_vec());
    trace.data.reserve((n + 1) * trace.columns.len());
    closed_loop.initialize(master)?;
    let gains = reported_gains(&i.ctrl);
    let mut on_step = on_step;
    let result = drive(&closed_loop, &[], master, n, &mut trace, None, &mut on_step);
    closed_loop.terminate();
    if let End::Stopped { why, .. } = result {
        return Err(why);
    }
    let cols = ["t", "theta_ref", "theta", "u"].map(|c| trace.column(c));
    let samples = Samples { t: &cols[0][..n], r: &cols[1][..n], theta: &cols[2][..n], u: &cols[3][..n] };
    let metrics = compute(&samples, &scenario.events());
    Ok(RunResult {
        scenario: id,
        controller,
        trace,
        metrics,
        end: End::Complete,
        vs_model: None,
        vs_rig_like: None,
        gains,
        read_back: None,
        events: scenario.events(),
        csv: None,
        t_end: n as f64 * STEP,
        rig_stop: None,
        link: None,
        landing: None,
    })
}

/// Where the models' theta go among a loop's columns: right after thref_ddot (at the end if
/// none).
fn model_column(columns: &[&'static str]) -> usize {
    columns.iter().position(|n| *n == "thref_ddot").map_or(columns.len(), |i| i + 1)
}

/// The columns of a rig run beside which `models` models run: their theta after thref_ddot.
fn with_model_columns(columns: &[&'static str], models: usize) -> Vec<&'static str> {
    let mut c = columns.to_vec();
    let at = model_column(&c);
    for (i, name) in cosim::MODEL_COLUMNS.iter().take(models).enumerate() {
        c.insert(at + i, name);
    }
    c
}

/// Runs one scenario with one controller into `dir/<scenario>/<controller>.csv` as the rows
/// come (`fmu-build run`), named from what the FMUs report once their start values are set
/// (`readback`): a stop request or a failure ends the run with every row so far kept; the
/// model runs beside a rig run (its theta in the theta_model column). `on_row` sees each row
/// and the run's status.
pub fn run_recorded(
    archives: &Archives,
    opts: &RunOptions,
    id: ScenarioId,
    controller: Controller,
    dir: &std::path::Path,
    on_row: &mut dyn FnMut(&Recorder),
) -> Result<RunResult, String> {
    let master = opts.plant_model.master(opts.master);
    let n = steps(opts.duration);
    // The models first: nothing on the rig has moved if they cannot start. The linear model
    // of the rig's settings, and the rig-like one (SPEC.md section 3: friction, dead zone,
    // encoder, one sample of delay, so the Jacobi master), each stepped beside the rig.
    let rig_like = RunOptions { plant_model: presets::PlantModel::RigLike, ..opts.clone() };
    let shadow_opts = [opts, &rig_like];
    let mut shadows = Vec::new();
    if let Some(model) = &archives.model {
        for (o, tag) in shadow_opts.iter().zip(["_model", "_rig_like"]) {
            shadows.push((instances(archives, model, o, id, controller, tag, false)?, o.plant_model.master(o.master)));
        }
    }
    let shadow_loops: Vec<(Loop, Master)> = shadows
        .iter()
        .map(|(s, m)| Loop::new(&s.signals, &s.ctrl, &s.plant).map(|l| (l, *m)))
        .collect::<Result<_, _>>()?;
    for (l, m) in &shadow_loops {
        l.initialize(*m)?;
    }
    let i = instances(archives, &archives.plant, opts, id, controller, "", true)?;
    let mut read_back = readback::ReadBack {
        signals: readback::parameters(archives.signals.identity().0.as_str(), &i.signals, false)?,
        controller: readback::parameters(archives.controller.identity().0.as_str(), &i.ctrl, false)?,
        plant: readback::parameters(archives.plant.identity().0.as_str(), &i.plant, false)?,
    };
    // The labels are what the FMUs report; they must be what was asked for.
    let reported = read_back.controller.item("controller").and_then(Controller::from_name);
    let scenario_reported = read_back.signals.item("scenario").and_then(ScenarioId::from_name);
    if reported != Some(controller) || scenario_reported != Some(id) {
        return Err(format!(
            "the FMUs report controller = {:?} and scenario = {:?} after their start values were set, where the run \
             asked for {} and {}",
            read_back.controller.item("controller"),
            read_back.signals.item("scenario"),
            controller.name(),
            id.name()
        ));
    }
    let scenario: Scenario = readback::model_with::<vtol_fmi::scenario::ScenarioSignals>(
        &read_back.signals.values::<vtol_fmi::scenario::ScenarioSignals>(),
    )
    .scenario;
    let events = scenario.events();
    let csv = dir.join(id.letter()).join(format!("{}.csv", controller.name()));
    let closed_loop = Loop::new(&i.signals, &i.ctrl, &i.plant)?;
    let columns = with_model_columns(closed_loop.columns(), shadow_loops.len());
    let mut recorder = Recorder::create(&csv, &columns, &events)?;
    let record = |read_back: &readback::ReadBack, gains, end, rig_stop, landing| {
        let r = sitting::RunRecordFile { scenario: id, controller, read_back, gains, end, rig_stop, landing };
        sitting::save_run(dir, &r)
    };
    record(&read_back, None, None, None, None)?;
    let mut gains = None;
    let mut landed = None;
    let end = match closed_loop.initialize(master) {
        Ok(()) => {
            gains = reported_gains(&i.ctrl);
            // The calculated parameters (the designed gains) exist once initialisation ends.
            if let Ok(calculated) = readback::parameters("LqRviController", &i.ctrl, true) {
                read_back.controller.0.extend(calculated.0);
            }
            let mut stepper = Stepper::new(&closed_loop, &shadow_loops, master, opts.realtime);
            let mut sink = Observed { recorder: &mut recorder, on_row };
            let end = stepper.experiment(n, &mut sink, &mut |_| {});
            // The experiment's rows are on the disk before the landing begins.
            recorder.finish()?;
            if let (End::Complete, Some(l)) = (&end, &opts.landing) {
                let from = recorder.latest.get(recorder.column("theta_ref").unwrap_or(1)).copied().unwrap_or(0.0);
                let name = format!("{}/{}.landing.csv", id.letter(), controller.name());
                let mut rows = Recorder::create(&dir.join(&name), &columns, &[])?;
                rows.landing_until = Some((n + l.max_steps(from)) as f64 * STEP);
                let mut sink = Observed { recorder: &mut rows, on_row };
                landed = Some(stepper.land(n, from, l, &mut sink, name));
                rows.finish()?;
            }
            closed_loop.terminate();
            end
        }
        // The instances are freed as they are (fmi2FreeInstance is legal in every state); the
        // rig adapter stopped and closed its port when its initialisation failed.
        Err(why) => match stop::requested() {
            Some(by) => End::Stopped {
                t: 0.0,
                steps: 0,
                why: format!("stopped by {} during the initialisation, nothing was recorded ({why})", by.name()),
                requested: true,
            },
            None => End::Stopped {
                t: 0.0,
                steps: 0,
                why: format!("initialisation failed, nothing was recorded: {why}"),
                requested: false,
            },
        },
    };
    for (l, _) in &shadow_loops {
        l.terminate();
    }
    let rig_stop = if archives.model.is_some() { RigStop::read(&i.plant) } else { None };
    recorder.finish()?;
    record(&read_back, gains, Some(&end), rig_stop, landed.as_ref())?;
    let link = if archives.model.is_some() {
        let period = read_back.plant.num("telemetry_period_us").unwrap_or(2000.0) * 1e-6;
        signals::link_figures(&csv)?.map(|f| link::judge(f, STEP, period))
    } else {
        None
    };
    Ok(RunResult {
        scenario: id,
        controller,
        metrics: recorder.metrics(),
        trace: std::mem::take(&mut recorder.plot.trace),
        end,
        vs_model: recorder.vs_model,
        vs_rig_like: recorder.vs_rig_like,
        gains,
        read_back: Some(read_back),
        events,
        csv: Some(csv),
        t_end: recorder.rows.saturating_sub(1) as f64 * STEP,
        rig_stop,
        link,
        landing: landed,
    })
}

/// The gains the controller reports (its calculated parameters), after initialisation.
fn reported_gains(ctrl: &Instance) -> Option<config::Gains> {
    let names = ["gain_th", "gain_thd", "gain_thdd", "gain_eps", "riccati_residual"];
    let vrs: Vec<u32> = names.iter().map(|n| ctrl.vr(n)).collect::<Result<_, _>>().ok()?;
    let mut v = [0.0; 5];
    ctrl.get(&vrs, &mut v).ok()?;
    Some(config::Gains { k: [v[0], v[1], v[2], v[3]], residual: v[4] })
}

/// A recorder whose every row is also shown.
struct Observed<'a, 'b> {
    recorder: &'a mut Recorder,
    on_row: &'b mut dyn FnMut(&Recorder),
}

impl RowSink for Observed<'_, '_> {
    fn push(&mut self, row: &[f64]) -> Result<(), String> {
        self.recorder.push(row)?;
        (self.on_row)(self.recorder);
        Ok(())
    }
}

/// Steps `closed_loop` (and the model loops beside it, each with its master, whose theta go
/// into the row after the loop's columns' thref_ddot) for `n` steps from t = 0, every row into
/// `sink`, until a stop request, a failure or the end. `realtime`: paced to the wall clock at
/// that factor.
fn drive(
    closed_loop: &Loop,
    shadows: &[(Loop, Master)],
    master: Master,
    n: usize,
    sink: &mut dyn RowSink,
    realtime: Option<f64>,
    on_step: &mut dyn FnMut(usize),
) -> End {
    Stepper::new(closed_loop, shadows, master, realtime).experiment(n, sink, on_step)
}

/// Steps a loop and the models beside it, paced from one start, row after row into a sink.
struct Stepper<'s, 'l> {
    closed_loop: &'s Loop<'l>,
    shadows: &'s [(Loop<'l>, Master)],
    master: Master,
    realtime: Option<f64>,
    started: Instant,
    shadow_ok: Vec<bool>,
    row: [f64; MAX_COLUMNS],
    model_row: [f64; MAX_COLUMNS],
    merged: [f64; MAX_COLUMNS],
}

/// Where a stretch of steps stopped: the step, why, and whether by a stop request.
type Cut = (usize, String, bool);

impl<'s, 'l> Stepper<'s, 'l> {
    fn new(
        closed_loop: &'s Loop<'l>,
        shadows: &'s [(Loop<'l>, Master)],
        master: Master,
        realtime: Option<f64>,
    ) -> Stepper<'s, 'l> {
        Stepper {
            closed_loop,
            shadows,
            master,
            realtime,
            started: Instant::now(),
            shadow_ok: vec![true; shadows.len()],
            row: [0.0; MAX_COLUMNS],
            model_row: [0.0; MAX_COLUMNS],
            merged: [0.0; MAX_COLUMNS],
        }
    }

    /// The row at `t` (step `k`) into `sink`, the models' theta merged in.
    fn push(&mut self, t: f64, k: usize, sink: &mut dyn RowSink) -> Result<(), String> {
        let r = self.closed_loop.row(t, &mut self.row);
        if self.shadows.is_empty() {
            return sink.push(r).map_err(|e| format!("recording the row of step {k}: {e}"));
        }
        let model_at = model_column(self.closed_loop.columns());
        let theta_at = self.closed_loop.columns().iter().position(|c| *c == "theta").unwrap_or(2);
        let m = self.shadows.len();
        self.merged[..model_at].copy_from_slice(&r[..model_at]);
        for (i, (s, _)) in self.shadows.iter().enumerate() {
            self.merged[model_at + i] =
                if self.shadow_ok[i] { s.row(t, &mut self.model_row)[theta_at] } else { f64::NAN };
        }
        self.merged[model_at + m..r.len() + m].copy_from_slice(&r[model_at..]);
        sink.push(&self.merged[..r.len() + m]).map_err(|e| format!("recording the row of step {k}: {e}"))
    }

    /// The experiment: the row at t = 0, then `n` steps.
    fn experiment(&mut self, n: usize, sink: &mut dyn RowSink, on_step: &mut dyn FnMut(usize)) -> End {
        let stopped = |(k, why, requested): Cut| End::Stopped { t: k as f64 * STEP, steps: k, why, requested };
        if let Err(e) = self.push(0.0, 0, sink) {
            return stopped((0, e, false));
        }
        let mut over = |k: usize, _theta: f64| {
            on_step(k);
            false
        };
        match self.steps(0..n, ("step", "of "), None, sink, &mut over) {
            Ok(()) => End::Complete,
            Err(cut) => stopped(cut),
        }
    }

    /// Steps `ks` (`word` names a step in the messages: "step 12 of 30000"), each row into
    /// `sink`, until `over` says so after a step (given its index and theta); `reference`:
    /// the landing's reference at the end of step k stands in for the signal source's.
    fn steps(
        &mut self,
        ks: std::ops::Range<usize>,
        word: (&str, &str),
        reference: Option<&dyn Fn(usize) -> [f64; 3]>,
        sink: &mut dyn RowSink,
        over: &mut dyn FnMut(usize, f64) -> bool,
    ) -> Result<(), Cut> {
        let (first, total) = (ks.start, ks.len());
        let (word, of_at_most) = word;
        for k in ks {
            let of = format!("{word} {} {of_at_most}{total}", k - first);
            stop::at_step(k);
            if let Some(by) = stop::requested() {
                let t = k as f64 * STEP;
                return Err((k, format!("stopped at t = {t:.3} s ({of}) by {}", by.name()), true));
            }
            if let Some(reference) = reference {
                let r = reference(k);
                self.closed_loop.land(Some(r));
                self.shadows.iter().for_each(|(s, _)| s.land(Some(r)));
            }
            if let Err(e) = self.closed_loop.step(self.master, k, STEP) {
                let t = k as f64 * STEP;
                // A stop request that cancelled the rig's arming inside this step is the request's.
                if let Some(by) = stop::requested() {
                    let why = format!("stopped at t = {t:.3} s ({of}) by {} ({e})", by.name());
                    return Err((k, why, true));
                }
                let why = format!(
                    "{word} {} {of_at_most}{total} (t = {t:.3} -> {:.3} s) failed: {e}",
                    k - first + 1,
                    t + STEP
                );
                return Err((k, why, false));
            }
            for (i, (s, m)) in self.shadows.iter().enumerate() {
                if self.shadow_ok[i] {
                    if let Err(e) = s.step(*m, k, STEP) {
                        crate::master::messages::emit(format!("a model run beside the rig stopped: {e}"), true);
                        self.shadow_ok[i] = false;
                    }
                }
            }
            if let Some(factor) = self.realtime {
                // In slices, so that a stop request is honoured within one at any pace.
                let due = self.started + Duration::from_secs_f64((k + 1) as f64 * STEP / factor);
                loop {
                    let now = Instant::now();
                    if due <= now || stop::requested().is_some() {
                        break;
                    }
                    std::thread::sleep((due - now).min(PACING_SLICE));
                }
            }
            if let Err(e) = self.push((k + 1) as f64 * STEP, k + 1, sink) {
                return Err((k + 1, e, false));
            }
            if over(k, self.closed_loop.theta()) {
                break;
            }
        }
        Ok(())
    }

    /// The landing after `n` experiment steps whose last reference was `from`: the reference
    /// ramps to 0 and is held until the arm has stayed near 0 for the hold, or the longest
    /// wait is over (`landing`), every row into `sink` (the landing's CSV).
    fn land(
        &mut self,
        n: usize,
        from: f64,
        landing: &landing::Landing,
        sink: &mut Observed,
        csv: String,
    ) -> landing::Landed {
        let reference = |k: usize| landing.reference(from, k + 1 - n);
        let mut touchdown = landing::Touchdown::new(landing, from);
        let mut over = |k: usize, theta: f64| touchdown.landed_after(k + 1 - n, theta);
        let word = ("the landing's step", "of at most ");
        let cut = self.steps(n..n + landing.max_steps(from), word, Some(&reference), sink, &mut over);
        self.closed_loop.land(None);
        self.shadows.iter().for_each(|(s, _)| s.land(None));
        let rows = &sink.recorder;
        let at = |name: &str| rows.latest.get(rows.column(name)?).copied();
        let (t_end, theta_end) = (at("t").unwrap_or(n as f64 * STEP), at("theta").unwrap_or(f64::NAN));
        landing::Landed {
            landing: *landing,
            from,
            done: rows.rows,
            within: touchdown.within,
            theta_end,
            t_end,
            t_start: n as f64 * STEP,
            cut: cut.err().map(|(_, why, requested)| (why, requested)),
            csv,
        }
    }
}
