//! A run's folder as a record of its own: `run.json` (what ran: the options the outputs are
//! written from, and how the command ended) and one `<scenario>/<controller>.run.json` per
//! run (what its FMUs reported, how it ended, what the rig adapter wrote to stop the rig),
//! beside its CSV, each written as the run goes. `fmu-build report DIR` rebuilds metrics.json,
//! report.md and the plots from these files alone, with the code the run itself uses, so a
//! sitting ended by an emergency stop or a kill is summarised after the fact, and a test
//! holds the rebuilt outputs equal to the run's own.

use std::path::{Path, PathBuf};

use serde_json::{json, Value};
use vtol_fmi::scenario::{ScenarioId, ScenarioSignals};

use super::config::{Gains, TunedFrom};
use super::cosim::Master;
use super::overrides::{Origin, Override, Target};
use super::presets::{Controller, PlantModel, Preset, RviForm};
use super::readback::{model_with, ReadBack};
use super::record::{Recorder, RowSink};
use super::{End, RigStop, RunOptions, RunResult, STEP};
use crate::master::Fmi;

/// The suite's record.
pub const SUITE: &str = "run.json";

/// How a suite ended.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Ending {
    /// What ended it early, if anything did.
    pub failure: Option<String>,
    /// Whether a stop request did.
    pub requested: bool,
    /// Which request ("SIGINT", "key", ...).
    pub by: Option<String>,
}

/// A run's record beside its CSV.
pub fn sidecar(dir: &Path, id: ScenarioId, c: Controller) -> PathBuf {
    dir.join(id.letter()).join(format!("{}.run.json", c.name()))
}

fn write(path: &Path, v: &Value) -> Result<(), String> {
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(|e| format!("{}: {e}", parent.display()))?;
    }
    let text = serde_json::to_string_pretty(v).map_err(|e| e.to_string())?;
    std::fs::write(path, text + "\n").map_err(|e| format!("{}: {e}", path.display()))
}

fn read(path: &Path) -> Result<Value, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// Writes `run.json` into `dir`: the options the outputs are written from, the FMUs, and the
/// ending (None while the suite runs).
pub fn save_suite(
    dir: &Path,
    opts: &RunOptions,
    fmus: &[(String, String)],
    ending: Option<&Ending>,
) -> Result<(), String> {
    let overrides: Vec<Value> = opts
        .overrides
        .iter()
        .map(|o| json!({"target": o.target.name(), "name": o.name, "text": o.text, "origin": origin_name(o.origin)}))
        .collect();
    let v = json!({
        "version": super::config::VERSION,
        "scenarios": opts.scenarios.iter().map(|s| s.letter()).collect::<Vec<_>>(),
        "controllers": opts.controllers.iter().map(|c| c.name()).collect::<Vec<_>>(),
        "preset": opts.preset.name(),
        "rvi_form": opts.rvi_form.name(),
        "master": opts.master.name(),
        "plant_fmu": opts.plant_fmu.file_name().map(|f| f.to_string_lossy().into_owned()),
        "plant_model": opts.plant_model.name(),
        "fmi": opts.fmi.label(),
        "duration_s": opts.duration,
        "realtime": opts.realtime,
        "landing": opts.landing.as_ref().map(super::landing::Landing::json),
        "overrides": overrides,
        "ignored": opts.ignored,
        "tuned": opts.tuned.as_ref().map(|t| json!({
            "path": t.path, "by": t.by, "tuned_on": t.tuned_on, "lqi_tuned": t.lqi_tuned, "searched": t.searched,
        })),
        "fmus": fmus.iter().map(|(id, guid)| json!([id, guid])).collect::<Vec<_>>(),
        "ending": ending.map(|e| json!({"failure": e.failure, "requested": e.requested, "by": e.by})),
    });
    write(&dir.join(SUITE), &v)
}

fn origin_name(o: Origin) -> &'static str {
    match o {
        Origin::User => "user",
        Origin::Tuned => "tuned",
        Origin::File => "file",
    }
}

/// A run's record as it is saved: what its FMUs reported, how it ended (None while it runs:
/// a run that never finishes is one that the process did not end).
pub struct RunRecordFile<'a> {
    /// Which scenario.
    pub scenario: ScenarioId,
    /// Which law.
    pub controller: Controller,
    /// The FMUs' parameters.
    pub read_back: &'a ReadBack,
    /// The gains the controller reported.
    pub gains: Option<Gains>,
    /// How it ended.
    pub end: Option<&'a End>,
    /// What the rig adapter wrote to stop the rig.
    pub rig_stop: Option<RigStop>,
    /// How the run landed after the experiment.
    pub landing: Option<&'a super::landing::Landed>,
}

/// Writes a run's record beside its CSV.
pub fn save_run(dir: &Path, r: &RunRecordFile) -> Result<(), String> {
    let end = match r.end {
        None | Some(End::Complete) => Value::Null,
        Some(End::Stopped { t, steps, why, requested }) => {
            json!({"t": t, "steps": steps, "why": why, "requested": requested})
        }
    };
    let v = json!({
        "scenario": r.scenario.letter(),
        "controller": r.controller.name(),
        "finished": r.end.is_some(),
        "read_back": r.read_back.json(),
        "gains": r.gains.map(|g| json!({"k": g.k, "residual": g.residual})),
        "end": end,
        "rig_stop": r.rig_stop.map(|s| json!({"stop": s.stop, "estop": s.estop, "verified": s.verified})),
        "landing": r.landing.map(super::landing::Landed::json),
    });
    write(&sidecar(dir, r.scenario, r.controller), &v)
}

/// What a folder holds of a rig sitting, in words ("4 runs, the last on A lqrvi"), or None:
/// its record says the plant was the rig, or an unfinished run's does.
pub fn rig_sitting(dir: &Path) -> Result<Option<String>, String> {
    let mut records = vec![dir.join(SUITE)];
    records.extend(super::outdir::leftovers(dir).into_iter().map(|d| d.join(SUITE)));
    for path in records.into_iter().filter(|p| p.exists()) {
        let v = read(&path)?;
        if v["plant_fmu"].as_str() == Some("RigAdapter.fmu") {
            let folder = path.parent().unwrap_or(dir);
            let mut runs = Vec::new();
            for s in v["scenarios"].as_array().into_iter().flatten().filter_map(Value::as_str) {
                for c in v["controllers"].as_array().into_iter().flatten().filter_map(Value::as_str) {
                    if folder.join(s).join(format!("{c}.csv")).exists() {
                        runs.push(format!("{s} {c}"));
                    }
                }
            }
            let unfinished = if folder == dir { "" } else { ", unfinished: `fmu-build report` summarises it" };
            return Ok(Some(format!(
                "{} run(s) measured: {}{unfinished}",
                runs.len(),
                if runs.is_empty() { "none".to_string() } else { runs.join(", ") }
            )));
        }
    }
    Ok(None)
}

/// Refuses to continue the sitting in `dir` with other settings than its own, or with a run
/// it has already measured (a sitting adds runs, it never replaces one).
pub fn check_continue(dir: &Path, opts: &RunOptions) -> Result<(), String> {
    let v = read(&dir.join(SUITE))?;
    let same = [
        ("preset", json!(opts.preset.name())),
        ("rvi_form", json!(opts.rvi_form.name())),
        ("master", json!(opts.master.name())),
        ("fmi", json!(opts.fmi.label())),
        ("duration_s", json!(opts.duration)),
    ];
    let differ: Vec<String> = same
        .iter()
        .filter(|(k, now)| v[*k] != *now)
        .map(|(k, now)| format!("{k}: the sitting's {} against this run's {now}", v[*k]))
        .collect();
    let word = |o: &Value, k: &str| o[k].as_str().unwrap_or_default().to_string();
    let theirs: Vec<String> = v["overrides"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|o| format!("{}.{}={}", word(o, "target"), word(o, "name"), word(o, "text")))
        .collect();
    let ours: Vec<String> =
        opts.overrides.iter().map(|o| format!("{}.{}={}", o.target.name(), o.name, o.text)).collect();
    let mut differ = differ;
    if theirs != ours {
        differ.push("the start values (--plant-set, --controller-set, --signals-set)".into());
    }
    if !differ.is_empty() {
        return Err(format!(
            "--continue adds runs to a sitting with its own settings, and {} has other ones ({}): run with the \
             sitting's settings, or start a new sitting",
            dir.display(),
            differ.join("; ")
        ));
    }
    for &id in &opts.scenarios {
        for &c in &opts.controllers {
            if dir.join(id.letter()).join(format!("{}.csv", c.name())).exists() {
                return Err(format!(
                    "--continue: {}/{}.csv is already measured in this sitting; a sitting adds runs, it never \
                     replaces one (choose other scenarios or controllers, or start a new sitting)",
                    id.letter(),
                    c.name()
                ));
            }
        }
    }
    Ok(())
}

/// Writes into `staging` the sitting's record for a continued suite: the sitting's scenarios
/// and controllers with this one's, and this one's ending.
pub fn save_continued(
    staging: &Path,
    dir: &Path,
    opts: &RunOptions,
    fmus: &[(String, String)],
    ending: Option<&Ending>,
) -> Result<(), String> {
    let before = read(&dir.join(SUITE))?;
    let mut all = opts.clone();
    let scenarios: Vec<ScenarioId> = before["scenarios"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|s| ScenarioId::from_letter(s.as_str()?))
        .chain(opts.scenarios.iter().copied())
        .collect();
    all.scenarios = ScenarioId::ALL.iter().copied().filter(|s| scenarios.contains(s)).collect();
    let controllers: Vec<Controller> = before["controllers"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|c| Controller::from_name(c.as_str()?))
        .chain(opts.controllers.iter().copied())
        .collect();
    all.controllers = Controller::ALL.iter().copied().filter(|c| controllers.contains(c)).collect();
    save_suite(staging, &all, fmus, ending)
}

/// A suite read back from its folder: the options, the runs (CSVs and records), the ending.
pub struct Loaded {
    /// The options the outputs are written from (as the suite had them).
    pub opts: RunOptions,
    /// The FMUs it ran.
    pub fmus: Vec<(String, String)>,
    /// Every run that recorded a row, in the suite's order.
    pub results: Vec<RunResult>,
    /// How it ended (a suite that never wrote its ending: ended by the process).
    pub ending: Ending,
}

fn str_of<'a>(v: &'a Value, key: &str) -> Result<&'a str, String> {
    v[key].as_str().ok_or_else(|| format!("{SUITE}: no \"{key}\""))
}

/// Reads the suite in `dir` (its record and every run's CSV and record).
pub fn load(dir: &Path) -> Result<Loaded, String> {
    let v = read(&dir.join(SUITE))?;
    let scenarios: Vec<ScenarioId> =
        v["scenarios"].as_array().into_iter().flatten().filter_map(|s| ScenarioId::from_letter(s.as_str()?)).collect();
    let controllers: Vec<Controller> =
        v["controllers"].as_array().into_iter().flatten().filter_map(|c| Controller::from_name(c.as_str()?)).collect();
    let word = |key: &str| str_of(&v, key);
    let plant_fmu = word("plant_fmu")?.to_string();
    let plant_id = plant_fmu.trim_end_matches(".fmu").to_string();
    let overrides = v["overrides"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|o| {
            let target = match o["target"].as_str() {
                Some("plant") => Target::Plant,
                Some("controller") => Target::Controller,
                Some("signals") => Target::Signals,
                Some("lqi") => Target::Lqi,
                _ => Target::LqRvi,
            };
            let origin = match o["origin"].as_str() {
                Some("tuned") => Origin::Tuned,
                Some("file") => Origin::File,
                _ => Origin::User,
            };
            let text = |k: &str| o[k].as_str().unwrap_or_default().to_string();
            Override { target, name: text("name"), text: text("text"), origin }
        })
        .collect();
    let tuned = v["tuned"].as_object().map(|t| TunedFrom {
        path: t.get("path").and_then(Value::as_str).unwrap_or_default().to_string(),
        by: if t.get("by").and_then(Value::as_str) == Some("study") { "study" } else { "tune" },
        tuned_on: t.get("tuned_on").cloned().unwrap_or(Value::Null),
        lqi_tuned: t.get("lqi_tuned").and_then(Value::as_bool).unwrap_or(false),
        searched: t
            .get("searched")
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
            .filter_map(|s| s.as_str().map(str::to_string))
            .collect(),
    });
    let fmus: Vec<(String, String)> = v["fmus"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|p| Some((p[0].as_str()?.to_string(), p[1].as_str()?.to_string())))
        .collect();
    let opts = RunOptions {
        scenarios: scenarios.clone(),
        controllers: controllers.clone(),
        preset: Preset::from_name(word("preset")?).ok_or("run.json: unknown preset")?,
        rvi_form: word("rvi_form")?.parse::<RviForm>()?,
        master: Master::from_name(word("master")?).ok_or("run.json: unknown master")?,
        plant_fmu: dir.join(&plant_fmu),
        plant_model: PlantModel::from_name(word("plant_model")?).ok_or("run.json: unknown plant model")?,
        plant_extra: vec![],
        plant_strings: vec![],
        lqrvi_extra: vec![],
        lqi_extra: vec![],
        signals_extra: vec![],
        dist: dir.to_path_buf(),
        fmi: if word("fmi")? == Fmi::V3.label() { Fmi::V3 } else { Fmi::V2 },
        duration: v["duration_s"].as_f64().ok_or("run.json: no duration")?,
        overrides,
        ignored: v["ignored"].as_array().into_iter().flatten().filter_map(|s| s.as_str().map(str::to_string)).collect(),
        tuned,
        realtime: v["realtime"].as_f64(),
        landing: super::landing::Landing::from_json(&v["landing"]),
    };
    let mut results = Vec::new();
    for &id in &scenarios {
        for &c in &controllers {
            let csv = dir.join(id.letter()).join(format!("{}.csv", c.name()));
            let side = sidecar(dir, id, c);
            if csv.exists() && side.exists() {
                if let Some(r) = result_from_files(&csv, &read(&side)?, &plant_id, opts.duration)? {
                    results.push(r);
                }
            }
        }
    }
    let ending = match v["ending"].as_object() {
        Some(e) => Ending {
            failure: e.get("failure").and_then(Value::as_str).map(str::to_string),
            requested: e.get("requested").and_then(Value::as_bool).unwrap_or(false),
            by: e.get("by").and_then(Value::as_str).map(str::to_string),
        },
        None => Ending {
            failure: Some("the process ended before the suite did (killed, or an emergency stop)".into()),
            requested: false,
            by: None,
        },
    };
    Ok(Loaded { opts, fmus, results, ending })
}

/// A run rebuilt from its CSV and its record: the rows fed to the same tally as the run's
/// recorder (metrics, plot rows, the rig against the model), the rest from the record. None
/// for a run that recorded no row.
fn result_from_files(csv: &Path, side: &Value, plant: &str, duration: f64) -> Result<Option<RunResult>, String> {
    let id = ScenarioId::from_letter(side["scenario"].as_str().unwrap_or_default())
        .ok_or_else(|| format!("{}: no scenario", csv.display()))?;
    let controller = Controller::from_name(side["controller"].as_str().unwrap_or_default())
        .ok_or_else(|| format!("{}: no controller", csv.display()))?;
    let read_back = match &side["read_back"] {
        Value::Null => None,
        v => Some(ReadBack::from_json(v, plant)?),
    };
    let events = match &read_back {
        Some(rb) => model_with::<ScenarioSignals>(&rb.signals.values::<ScenarioSignals>()).scenario.events(),
        None => vtol_fmi::scenario::Scenario::new(id).events(),
    };
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", csv.display());
    let mut reader = csv::Reader::from_path(csv).map_err(|e| err(&e))?;
    let header: Vec<String> = reader.headers().map_err(|e| err(&e))?.iter().map(str::to_string).collect();
    let names: Vec<&'static str> = header.iter().map(|c| column_name(c)).collect();
    let mut tally = Recorder::tally(&names, &events)?;
    // The rows stream into the tally (a run of any length in the same memory); a row cut short
    // by a kill is not a row.
    let (mut record, mut row, mut n) = (csv::StringRecord::new(), vec![0.0; names.len()], 0usize);
    while reader.read_record(&mut record).map_err(|e| err(&e))? {
        if record.len() != names.len() {
            break;
        }
        match record.iter().zip(row.iter_mut()).try_for_each(|(f, x)| f.parse::<f64>().map(|v| *x = v)) {
            Ok(()) => {
                tally.push(&row)?;
                n += 1;
            }
            Err(_) => break,
        }
    }
    if n == 0 {
        return Ok(None);
    }
    let finished = side["finished"].as_bool().unwrap_or(false);
    let end = match (&side["end"], finished) {
        (Value::Null, true) => End::Complete,
        (e, true) => End::Stopped {
            t: e["t"].as_f64().unwrap_or(0.0),
            steps: e["steps"].as_u64().unwrap_or(0) as usize,
            why: e["why"].as_str().unwrap_or_default().to_string(),
            requested: e["requested"].as_bool().unwrap_or(false),
        },
        (_, false) => {
            let steps = n.saturating_sub(1);
            End::Stopped {
                t: steps as f64 * STEP,
                steps,
                why: format!(
                    "the process ended during this run, at t = {:.3} s (step {steps}), without finishing it (killed, \
                     or an emergency stop); the rows are those it had written",
                    steps as f64 * STEP
                ),
                requested: false,
            }
        }
    };
    let _ = duration;
    let gains = side["gains"].as_object().map(|g| {
        let k = g.get("k").and_then(Value::as_array).cloned().unwrap_or_default();
        let at = |i: usize| k.get(i).and_then(Value::as_f64).unwrap_or(f64::NAN);
        Gains { k: [at(0), at(1), at(2), at(3)], residual: g.get("residual").and_then(Value::as_f64).unwrap_or(0.0) }
    });
    let rig_stop = side["rig_stop"].as_object().map(|s| {
        let at = |k: &str| s.get(k).and_then(Value::as_i64).unwrap_or(0);
        RigStop { stop: at("stop"), estop: at("estop"), verified: at("verified") }
    });
    let link = match &read_back {
        Some(rb) if plant == "RigAdapter" => {
            let period = rb.plant.num("telemetry_period_us").unwrap_or(2000.0) * 1e-6;
            super::signals::link_figures(csv)?.map(|f| super::link::judge(f, STEP, period))
        }
        _ => None,
    };
    Ok(Some(RunResult {
        scenario: id,
        controller,
        metrics: tally.metrics(),
        trace: std::mem::take(&mut tally.plot.trace),
        end,
        vs_model: tally.vs_model,
        vs_rig_like: tally.vs_rig_like,
        gains,
        read_back,
        events,
        csv: Some(csv.to_path_buf()),
        t_end: n.saturating_sub(1) as f64 * STEP,
        rig_stop,
        link,
        landing: super::landing::Landed::from_json(&side["landing"]),
    }))
}

/// The columns the runner writes, as static names (a CSV's own header names them).
fn column_name(c: &str) -> &'static str {
    super::cosim::BASE_COLUMNS
        .iter()
        .copied()
        .chain(super::cosim::PLANT_RECORDED.iter().map(|(n, _)| *n))
        .chain(super::cosim::MODEL_COLUMNS)
        .find(|n| *n == c)
        .unwrap_or("unknown")
}
