//! `fmu-build study`: does the rate-varying integral help? Tuned LQI against tuned LQ-RVI
//! (same search, same budget, same cost) on the linear and the rig-like plant under each
//! reading of Eq. 37, the RVI terms alone on top of the tuned LQI, a second cost that weighs
//! settling and overshoot, Table 2 rows of both tuned controllers, and the improvement against
//! friction. Writes out/study/{study.md, study.json, study.png}; the conclusion is generated
//! from the numbers, each sentence with the study.json keys behind it.

mod conclusion;
mod conclusion_robust;
mod figure;
mod figure_robust;
pub mod plan;
mod report;
mod report_robust;
pub mod robust;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde_json::{json, Value};
use vtol_fmi::scenario::ScenarioId;

use crate::run::output::rows;
use crate::run::overrides::{Override, Target};
use crate::run::presets::{Controller, PlantModel, Preset, RviForm};
use crate::run::{run_one, Archives, RunOptions};
use crate::tune::cost::{lqrvi_values, CostKind, Trial, Tuning};
use crate::tune::search::{search_with, Limits};
use crate::tune::space::{Space, NAMES, Q, RVI, START};
use crate::tune::{designed_gains, gains_json};
use plan::key;

/// What to run.
#[derive(Debug, Clone)]
pub struct StudyOptions {
    /// The small variant for the test suite.
    pub quick: bool,
    /// Folder of the packaged FMUs.
    pub dist: PathBuf,
}

/// Trials and coverage of one study.
#[derive(Debug, Clone)]
pub struct Budget {
    /// Each main search: limits.
    pub main: Limits,
    /// Each search of the friction sweep.
    pub sweep: Limits,
    /// Each search on the trials that excite every term (smooth, suite): the main searches'
    /// in the full study; fewer in the quick one, whose A-F trials cost six runs each.
    pub trials: Limits,
    /// Friction levels of the sweep: stiction tau_s, N m (Coulomb tau_c = 0.6 tau_s, the
    /// rig-like plant's ratio 0.03 / 0.05).
    pub levels: Vec<f64>,
    /// Scenarios of the Table 2 rows.
    pub scenarios: Vec<ScenarioId>,
    /// Monte Carlo samples of model error per plant (issue 25.3: at least 500).
    pub samples: u64,
    /// The rig-like plant's sensor sweeps: name, unit, points.
    pub sensors: Vec<(&'static str, &'static str, Vec<f64>)>,
}

impl Budget {
    /// The full study or the quick one.
    pub fn new(quick: bool) -> Budget {
        // One Nelder-Mead search per tuning (starts = 1) makes every search reproducible (with
        // several side by side on one budget, which spends the last trials depends on
        // scheduling); the parallelism is across the searches instead.
        if quick {
            Budget {
                main: Limits { k_max: 10, coarse: 4, starts: 1, threshold: Some(0.0) },
                sweep: Limits { k_max: 6, coarse: 3, starts: 1, threshold: Some(0.0) },
                trials: Limits { k_max: 4, coarse: 2, starts: 1, threshold: Some(0.0) },
                levels: vec![0.0, 0.1],
                scenarios: vec![ScenarioId::A, ScenarioId::D],
                samples: 4,
                sensors: robust::sweeps(true),
            }
        } else {
            Budget {
                main: Limits { k_max: 300, coarse: 64, starts: 1, threshold: Some(0.0) },
                sweep: Limits { k_max: 120, coarse: 32, starts: 1, threshold: Some(0.0) },
                trials: Limits { k_max: 300, coarse: 64, starts: 1, threshold: Some(0.0) },
                levels: vec![0.0, 0.025, 0.05, 0.075, 0.1],
                scenarios: ScenarioId::ALL.to_vec(),
                samples: 500,
                sensors: robust::sweeps(false),
            }
        }
    }
}

/// The run options of a case: calibrated preset, Gauss-Seidel (Jacobi for the rig-like
/// plant, its delay), the AeroPendulum FMU.
fn base(dist: &Path, plant: PlantModel, form: RviForm, stiction: Option<f64>) -> RunOptions {
    RunOptions {
        scenarios: vec![ScenarioId::A],
        controllers: vec![Controller::LqRvi],
        preset: Preset::Calibrated,
        rvi_form: form,
        master: crate::run::cosim::Master::GaussSeidel,
        plant_fmu: dist.join("AeroPendulum.fmu"),
        plant_model: plant,
        plant_extra: stiction.map_or_else(Vec::new, |s| vec![("tau_s".into(), s), ("tau_c".into(), 0.6 * s)]),
        plant_strings: vec![],
        lqrvi_extra: vec![],
        lqi_extra: vec![],
        signals_extra: vec![],
        dist: dist.to_path_buf(),
        fmi: crate::master::Fmi::V2,
        duration: crate::tune::cost::TRIAL_SECONDS,
        overrides: vec![],
        ignored: vec![],
        tuned: None,
        realtime: None,
        landing: None,
    }
}

/// The time constant of the smooth trial's reference prefilter, s: the signals' w^2/(s+w)^2
/// (w = 1/tau) turns A's +60 deg step into a move of about 3 s whose rate and acceleration
/// have opposite signs once it decelerates, which the braking compensator needs.
pub const SMOOTH_TAU: f64 = 0.5;

/// The trials of the study (issue 25.1): "step" (experiment A's +60 deg step for 40 s, the
/// article's), "smooth" (the same move through the prefilter, both controllers taking its
/// derivatives: reference_derivative = inputs), "suite" (A to F, each on its own 60 s run,
/// weighted equally).
pub const TRIALS: [&str; 3] = ["step", "smooth", "suite"];

/// The run options and the trial of the study's trial `name` for a case.
fn trial_base(
    dist: &Path,
    plant: PlantModel,
    form: RviForm,
    stiction: Option<f64>,
    name: &str,
) -> Result<(RunOptions, Trial), String> {
    let mut b = base(dist, plant, form, stiction);
    match name {
        "step" => Ok((b, Trial::A)),
        "smooth" => {
            b.signals_extra = vec![("prefilter_tau".into(), SMOOTH_TAU)];
            let inputs = f64::from(vtol_fmi::controller::params::ReferenceDerivative::Inputs.item());
            for extra in [&mut b.lqi_extra, &mut b.lqrvi_extra] {
                extra.push(("reference_derivative".into(), inputs));
            }
            // As `run` records a user's --signals-set and --controller-set.
            b.overrides = vec![
                Override::user(Target::Signals, "prefilter_tau", &SMOOTH_TAU.to_string()),
                Override::user(Target::Controller, "reference_derivative", "inputs"),
            ];
            Ok((b, Trial::A))
        }
        "suite" => {
            b.scenarios = ScenarioId::ALL.to_vec();
            Ok((b, Trial::Suite))
        }
        other => Err(format!("no trial {other} (the study's: {})", TRIALS.join(", "))),
    }
}

/// What every search ran on: the project's version and the FMUs (identifier and GUID), the
/// preset, FMI version and trial (per search, its plant model, reading and master, which the
/// plant model sets, are in its own "tuned_on").
fn config(dist: &Path) -> Result<Value, String> {
    let b = base(dist, PlantModel::Linear, RviForm::Recursive, None);
    let fmus = Archives::open(&b)?.identities();
    Ok(json!({
        "version": crate::run::config::VERSION,
        "fmus": fmus.iter().map(|(id, guid)| json!({"identifier": id, "guid": guid})).collect::<Vec<_>>(),
        "preset": b.preset.name(),
        "fmi": b.fmi.label(),
        "trial": format!("experiment A, {} s", crate::tune::cost::TRIAL_SECONDS),
        "overrides": b.overrides.iter().map(Override::record).collect::<Vec<_>>(),
    }))
}

/// Writes out/study/pairs/PLANT-READING.json: the tuned LQI and LQ-RVI (J_e searches) of one
/// plant and reading, which `fmu-build run --controller-params` runs as they are; returns
/// the file's path as study.json records it.
fn pair_file(out: &Path, plant: PlantModel, form: RviForm, lqi: &Value, rvi: &Value) -> Result<String, String> {
    let dir = out.join("pairs");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let name = format!("pairs/{}-{}.json", plant.name(), form.name());
    let path = out.join(&name);
    let mut lqi_params = lqi["params"].clone();
    if let Some(o) = lqi_params.as_object_mut() {
        // An LQI has no RVI terms: the search left them at 0, and the file leaves them out.
        o.retain(|k, _| !["Ka", "alpha_max", "delta_max"].contains(&k.as_str()));
    }
    let doc = json!({
        "best": rvi["params"],
        "lqi": lqi_params,
        "J_e": {"lqi": lqi["cost"], "lqrvi": rvi["cost"]},
        "tuned_on": rvi["tuned_on"],
        "searched": {"lqi": Q.map(|i| NAMES[i]), "lqrvi": Q.iter().chain(&RVI).map(|&i| NAMES[i]).collect::<Vec<_>>()},
        "designed_gains": {"lqi": lqi["designed_gains"], "lqrvi": rvi["designed_gains"]},
        "on_range_bound": {"lqi": lqi["on_bound"], "lqrvi": rvi["on_bound"]},
        "units": "J_e in deg^2 s + V^2 s (e in deg, u in V, 40 s)",
        "use": format!("fmu-build run --controller-params {} --plant-model {} --rvi-form {} (tuned LQI against tuned LQ-RVI)", path.display(), plant.name(), form.name()),
    });
    std::fs::write(&path, format!("{doc:#}\n")).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(name)
}

/// One search's outcome as study.json keeps it (its best parameters as "vector", its cost as
/// "cost").
fn searched(base: &RunOptions, limits: Limits, tuning: &Tuning, bar: &ProgressBar) -> Result<Value, String> {
    let o = search_with(base, limits, tuning, Some(bar))?;
    let best = o.best().ok_or("a search ran no trial")?;
    let params: serde_json::Map<String, Value> =
        NAMES.iter().zip(best.params).map(|(n, v)| ((*n).to_string(), json!(v))).collect();
    let given: Vec<Value> =
        o.trials.iter().filter(|t| t.phase == "given").map(|t| json!({"params": t.params, "cost": t.cost})).collect();
    Ok(json!({
        "cost": best.cost,
        "params": params,
        "vector": best.params,
        "start_cost": o.j0,
        "trials": o.trials.len(),
        "on_bound": tuning.space.on_bound(&best.params),
        "bounds_hit": tuning.space.bounds_hit(&best.params).into_iter().map(|(name, upper)| json!({
            "parameter": name,
            "end": if upper { "upper" } else { "lower" },
            "reason": bound_reason(name, upper),
        })).collect::<Vec<_>>(),
        "tuned_on": crate::tune::tuned_on(base, tuning.trial),
        "activity": activity_json(base, tuning, &best.params)?,
        "designed_gains": gains_json(designed_gains(base, tuning.controller, &best.params)),
        "modulator_off": tuning.controller == Controller::LqRvi && best.params[6] < 0.01 * tuning.space.rvi_hi[1],
        "given": given,
    }))
}

/// How often the optimum's RVI terms acted on its own trial (null for an LQI, which has
/// none): the shares of samples, in %, braking (|Ka brk| >= `cost::BRAKING`) and with m < 0.99.
fn activity_json(base: &RunOptions, tuning: &Tuning, p: &[f64; 8]) -> Result<Value, String> {
    if tuning.controller != Controller::LqRvi {
        return Ok(Value::Null);
    }
    let (brk, m) = crate::tune::cost::activity(&Archives::open(base)?, base, tuning, p)?;
    Ok(json!({"brk_pct": 100.0 * brk, "m_below_0_99_pct": 100.0 * m}))
}

/// Why an optimum may sit on a range's end, where the end is no choice of ours; None: the
/// optimum may lie beyond the range.
fn bound_reason(name: &str, upper: bool) -> Option<&'static str> {
    match (name, upper) {
        ("Ka" | "alpha_max" | "delta_max", false) => Some("the term switched off (it is >= 0 by definition)"),
        (q, false) if q.starts_with("q_") => {
            Some("that state unweighed (a weight is >= 0; 1e-7 is 1e-6 of R's, nothing to the gains)")
        }
        _ => None,
    }
}

/// The LQI's search: Q (R held at the start's 0.1, see `space::STUDY_LOG`).
fn lqi_tuning(cost: CostKind, trial: Trial) -> Tuning {
    Tuning { controller: Controller::Lqi, space: Space::study(&Q, START), cost, start: START, given: vec![], trial }
}

/// The LQ-RVI's search: Q and the three RVI terms (R held as for the LQI).
fn lqrvi_tuning(cost: CostKind, trial: Trial) -> Tuning {
    Tuning {
        controller: Controller::LqRvi,
        space: Space::study(&[Q.as_slice(), RVI.as_slice()].concat(), START),
        cost,
        start: START,
        given: vec![],
        trial,
    }
}

/// The RVI terms alone on the tuned LQI's Q and R: starts at the article's start values of
/// the three, and also tries no RVI at all (Ka = alpha_max = 0: exactly the LQI) and the
/// article's published values.
fn rvi_only_tuning(lqi: &[f64; 8], trial: Trial) -> Tuning {
    let mut off = *lqi;
    off[5..].copy_from_slice(&[0.0, 0.0, 0.0]);
    let mut article = *lqi;
    article[5..].copy_from_slice(&[8.18, 36.8, 25.6]);
    let mut start = *lqi;
    start[5..].copy_from_slice(&START[5..]);
    Tuning {
        controller: Controller::LqRvi,
        space: Space::study(&RVI, start),
        cost: CostKind::Eq40,
        start,
        given: vec![off, article],
        trial,
    }
}

/// Table 2 rows of the tuned LQI against the tuned LQ-RVI.
fn table2(base: &RunOptions, lqi: &[f64; 8], lqrvi: &[f64; 8], scenarios: &[ScenarioId]) -> Result<Value, String> {
    let mut opts = base.clone();
    opts.duration = crate::run::DURATION;
    opts.lqi_extra = lqrvi_values(base.preset.kt(), lqi);
    opts.lqrvi_extra = lqrvi_values(base.preset.kt(), lqrvi);
    let archives = Archives::open(&opts)?;
    let mut results = Vec::new();
    for &id in scenarios {
        for c in [Controller::Lqi, Controller::LqRvi] {
            results.push(run_one(&archives, &opts, id, c, |_| {})?);
        }
    }
    let mut out = Vec::new();
    for &id in scenarios {
        for row in rows(&results, id) {
            let (sim, paper) = (row.sim_improvement(), row.paper_improvement());
            out.push(json!({
                "scenario": id.letter().to_string(),
                "metric": row.metric.key(),
                "unit": row.metric.unit(),
                "lqi": row.lqi.value(),
                "lqrvi": row.lqrvi.value(),
                "improvement_pct": sim,
                "paper_improvement_pct": paper,
                "same_direction": sim.zip(paper).map(|(s, p)| s.signum() == p.signum() && s.abs() > 1e-9),
            }));
        }
    }
    Ok(Value::Array(out))
}

fn improvement(lqi: f64, rvi: f64) -> f64 {
    100.0 * (lqi - rvi) / lqi
}

/// How `study` runs.
#[derive(Debug, Clone)]
pub enum Mode {
    /// Every job here, in parallel over the cores, then the merge (the default).
    Local,
    /// Only write the plan: DIR/plan.json.
    Plan(PathBuf),
    /// Run the jobs of a plan or batch file; results into the folder (where their needs are).
    Job {
        /// The plan or batch file.
        batch: PathBuf,
        /// The results folder.
        results: PathBuf,
    },
    /// Assemble study.json from DIR/plan.json and the results in DIR/results.
    Merge(PathBuf),
}

fn bar(total: u64) -> ProgressBar {
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} trials {elapsed} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

/// Runs `jobs` that `done` does not hold yet, wave by wave, each wave in parallel; returns
/// every result, `done`'s included (`written`: also write each result as it comes).
fn execute(
    dist: &Path,
    budget: &Budget,
    jobs: &[plan::Job],
    mut done: BTreeMap<String, Value>,
    written: Option<&Path>,
) -> Result<BTreeMap<String, Value>, String> {
    let waves = plan::waves(jobs, &done)?;
    let bar = bar(waves.iter().flatten().map(|j| j.trials(budget)).sum());
    for wave in waves {
        let out: Vec<Result<(String, Value), String>> = wave
            .par_iter()
            .map(|j| {
                bar.set_message(j.key.clone());
                let r = plan::run(dist, budget, j, &done, &bar)?;
                if let Some(dir) = written {
                    plan::write_result(dir, &j.key, &r)?;
                }
                Ok((j.key.clone(), r))
            })
            .collect();
        for r in out {
            let (k, v) = r?;
            done.insert(k, v);
        }
    }
    bar.finish_and_clear();
    Ok(done)
}

/// Runs the study (or its plan, a batch of its jobs, or its merge: `mode`) and writes
/// `out/{study.md, study.json, study.png}`.
pub fn study(opts: &StudyOptions, mode: &Mode, out: &Path) -> Result<(), String> {
    let started = Instant::now();
    match mode {
        Mode::Local => {
            let budget = Budget::new(opts.quick);
            let jobs = plan::plan(&budget);
            let results = execute(&opts.dist, &budget, &jobs, BTreeMap::new(), None)?;
            write_study(opts, &budget, &jobs, &results, out, Some(started.elapsed().as_secs_f64()))
        }
        Mode::Plan(dir) => {
            let jobs = plan::plan(&Budget::new(opts.quick));
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            let path = dir.join("plan.json");
            let text = format!("{:#}\n", plan::plan_json(opts.quick, &jobs));
            std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
            println!("wrote {} ({} jobs)", path.display(), jobs.len());
            Ok(())
        }
        Mode::Job { batch, results } => {
            let (quick, jobs) = plan::read_plan(batch)?;
            let budget = Budget::new(quick);
            let all = plan::plan(&budget);
            if let Some(j) = jobs.iter().find(|j| !all.contains(j)) {
                return Err(format!("{}: job {} is not one of this version's study plan", batch.display(), j.key));
            }
            // Only this batch's jobs run (those already in the results folder are kept: a
            // retried batch does not redo them); their needs must be in the batch or there.
            let needed: Vec<plan::Job> = all
                .iter()
                .filter(|a| jobs.iter().any(|j| j.needs.contains(&a.key) || j.key == a.key))
                .cloned()
                .collect();
            let done = plan::read_results(results, &needed)?;
            let before = jobs.iter().filter(|j| done.contains_key(&j.key)).count();
            execute(&opts.dist, &budget, &jobs, done, Some(results))?;
            eprintln!(
                "ran {} of the batch's {} jobs into {} in {:.1} s",
                jobs.len() - before,
                jobs.len(),
                results.display(),
                started.elapsed().as_secs_f64()
            );
            Ok(())
        }
        Mode::Merge(dir) => {
            let (quick, jobs) = plan::read_plan(&dir.join("plan.json"))?;
            let results = plan::read_results(&dir.join("results"), &jobs)?;
            if let Some(j) = jobs.iter().find(|j| !results.contains_key(&j.key)) {
                let missing = jobs.iter().filter(|j| !results.contains_key(&j.key)).count();
                return Err(format!(
                    "{}: {missing} of {} jobs have no result (the first: {}); run them with --job",
                    dir.join("results").display(),
                    jobs.len(),
                    j.key
                ));
            }
            let o = StudyOptions { quick, dist: opts.dist.clone() };
            write_study(&o, &Budget::new(quick), &jobs, &results, out, None)
        }
    }
}

/// Every optimum on a range's end, search by search in the plan's order, with its reason
/// when the end is no choice of ours (null: the optimum may lie beyond the range).
fn bounds_hit(jobs: &[plan::Job], results: &BTreeMap<String, Value>) -> Value {
    let mut out = Vec::new();
    for j in jobs {
        let Some(hits) = results.get(&j.key).and_then(|r| r["bounds_hit"].as_array()) else { continue };
        for h in hits {
            out.push(json!({"search": j.key, "parameter": h["parameter"], "end": h["end"], "reason": h["reason"]}));
        }
    }
    Value::Array(out)
}

/// study.json's "robustness" (per plant, the Monte Carlo's statistics over all its jobs, in
/// the plan's order) and "sensors" (the rig-like plant's sweeps: each contender's J_e per
/// point and each LQ-RVI's improvement over its own pair's LQI, null where either is
/// unstable).
fn robustness_json(
    budget: &Budget,
    jobs: &[plan::Job],
    results: &BTreeMap<String, Value>,
) -> Result<(Value, Value), String> {
    let mut plants = serde_json::Map::new();
    for plant in plan::PLANTS {
        let chunks: Vec<&Value> = jobs
            .iter()
            .filter(|j| j.work["kind"] == "robust" && j.work["plant"] == plant.name())
            .map(|j| results.get(&j.key).ok_or_else(|| format!("no result for job {}", j.key)))
            .collect::<Result<_, _>>()?;
        plants.insert(plant.name().to_string(), robust::statistics(&chunks));
    }
    let robustness = json!({
        "trial": format!("experiment A, {} s, on each sample", crate::tune::cost::TRIAL_SECONDS),
        "seed": robust::SEED,
        "samples": budget.samples,
        "ranges": robust::ranges(),
        "definitions": {
            "unstable": format!(
                "the run fails (non-finite values included), or the largest |e| over its last {} s is not below the \
                 step's {} deg",
                robust::LAST_SECONDS, robust::STEP_DEG
            ),
            "unsettled": "unstable, or not settled (2 %) within the trial",
            "saturated": format!("|u| at u_max for more than {} s at a stretch", robust::SATURATED_FOR),
            "statistics": "over the samples that did not go unstable; quantiles by the nearest rank; t_s of a run that never settles counts as 40 s",
            "beats_lqi_pct": "share of the samples on which this LQ-RVI's J_e is below its own pair's LQI's on the same sample",
            "worst_J_e_improvement_pct": "100 (worst LQI J_e - worst LQ-RVI J_e) / worst LQI J_e, > 0: the LQ-RVI's worst case is better",
        },
        "plants": plants,
    });
    let mut sweeps = serde_json::Map::new();
    for (what, unit, points) in &budget.sensors {
        let r = results.get(&plan::key::sensors(what)).ok_or_else(|| format!("no result for the sweep of {what}"))?;
        let j = &r["J_e"];
        let mut imp = serde_json::Map::new();
        for source in ["tuned", "article"] {
            for form in RviForm::ALL {
                let (l, v) = (&j[format!("{source}/lqi")], &j[format!("{source}/{}", form.name())]);
                let pct: Vec<Value> = (0..points.len())
                    .map(|i| match (l[i].as_f64(), v[i].as_f64()) {
                        (Some(a), Some(b)) => json!(improvement(a, b)),
                        _ => Value::Null,
                    })
                    .collect();
                imp.insert(format!("{source}/{}", form.name()), json!(pct));
            }
        }
        let flat = j.as_object().cloned().unwrap_or_default();
        sweeps.insert(
            (*what).to_string(),
            json!({"unit": unit, "points": points, "J_e": robust::nest(flat), "improvement_pct": robust::nest(imp)}),
        );
    }
    let sensors = json!({
        "plant": PlantModel::RigLike.name(),
        "trial": format!("experiment A, {} s; one parameter changed from the rig-like plant's (encoder 2400 counts/rev, no sensor delay beyond its one sample of transport, dead zone 0.5 V)", crate::tune::cost::TRIAL_SECONDS),
        "sweeps": sweeps,
    });
    Ok((robustness, sensors))
}

/// Assembles study.json from the results of every job of `jobs` (the plan) and writes the
/// study's files.
fn write_study(
    opts: &StudyOptions,
    budget: &Budget,
    jobs: &[plan::Job],
    results: &BTreeMap<String, Value>,
    out: &Path,
    seconds: Option<f64>,
) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let get = |key: &str| results.get(key).ok_or_else(|| format!("no result for job {key}"));
    let cost = |key: &str| -> Result<f64, String> { get(key)?["cost"].as_f64().ok_or(format!("{key}: no cost")) };
    let forms = RviForm::ALL;
    let mut plants_json = serde_json::Map::new();
    for plant in plan::PLANTS {
        let p = plant.name();
        let (j_lqi, s_lqi) = (cost(&key::lqi(p, "eq40"))?, cost(&key::lqi(p, "so"))?);
        let mut readings = serde_json::Map::new();
        for &form in forms {
            let f = form.name();
            let (rvi, rvi_so, only) =
                (get(&key::lqrvi(p, f, "eq40"))?, get(&key::lqrvi(p, f, "so"))?, get(&key::rvi_only(p, f))?);
            let j_only = cost(&key::rvi_only(p, f))?.min(j_lqi);
            let pair = pair_file(out, plant, form, get(&key::lqi(p, "eq40"))?, rvi)?;
            readings.insert(
                f.to_string(),
                json!({
                    "lqrvi_eq40": rvi,
                    "lqrvi_so": rvi_so,
                    "rvi_only": only,
                    "improvement_eq40_pct": improvement(j_lqi, cost(&key::lqrvi(p, f, "eq40"))?),
                    "improvement_so_pct": improvement(s_lqi, cost(&key::lqrvi(p, f, "so"))?),
                    "rvi_only_removed_pct": improvement(j_lqi, j_only),
                    "table2": get(&key::table2(p, f))?,
                    "pair": pair,
                }),
            );
        }
        // The trials that excite every term: tuned vs tuned and the RVI terms alone, J_e.
        let mut trials = serde_json::Map::new();
        for trial in &TRIALS[1..] {
            let j_lqi = cost(&key::trial_lqi(p, trial))?;
            let mut per_form = serde_json::Map::new();
            for &form in forms {
                let f = form.name();
                let (rvi_key, only_key) = (key::trial_lqrvi(p, f, trial), key::trial_rvi_only(p, f, trial));
                per_form.insert(
                    f.to_string(),
                    json!({
                        "lqrvi": get(&rvi_key)?,
                        "rvi_only": get(&only_key)?,
                        "improvement_pct": improvement(j_lqi, cost(&rvi_key)?),
                        "rvi_only_removed_pct": improvement(j_lqi, cost(&only_key)?.min(j_lqi)),
                    }),
                );
            }
            trials.insert(trial.to_string(), json!({"lqi": get(&key::trial_lqi(p, trial))?, "readings": per_form}));
        }
        plants_json.insert(
            p.to_string(),
            json!({
                "lqi_eq40": get(&key::lqi(p, "eq40"))?,
                "lqi_so": get(&key::lqi(p, "so"))?,
                "readings": readings,
                "trials": trials,
            }),
        );
    }
    // Per level: the tuned LQI's J_e, and per reading the improvement of the tuned LQ-RVI and
    // the share the RVI terms alone remove.
    let mut lqi_costs = Vec::new();
    let mut per_form: Vec<Vec<f64>> = vec![Vec::new(); forms.len()];
    let mut removed: Vec<Vec<f64>> = vec![Vec::new(); forms.len()];
    for i in 0..budget.levels.len() {
        let j_lqi = cost(&key::sweep_lqi(i))?;
        lqi_costs.push(j_lqi);
        for (k, form) in forms.iter().enumerate() {
            let f = form.name();
            per_form[k].push(improvement(j_lqi, cost(&key::sweep_lqrvi(i, f))?));
            removed[k].push(improvement(j_lqi, cost(&key::sweep_rvi_only(i, f))?.min(j_lqi)));
        }
    }
    let mut sweep = serde_json::Map::new();
    sweep.insert("tau_s".into(), json!(budget.levels));
    sweep.insert("tau_c".into(), json!(budget.levels.iter().map(|s| 0.6 * s).collect::<Vec<_>>()));
    sweep.insert("lqi_cost".into(), json!(lqi_costs));
    let improvements: serde_json::Map<String, Value> =
        forms.iter().zip(&per_form).map(|(f, v)| (f.name().to_string(), json!(v))).collect();
    sweep.insert("improvement_eq40_pct".into(), Value::Object(improvements));
    let removed: serde_json::Map<String, Value> =
        forms.iter().zip(&removed).map(|(f, v)| (f.name().to_string(), json!(v))).collect();
    sweep.insert("rvi_only_removed_pct".into(), Value::Object(removed));
    let (robustness, sensors) = robustness_json(budget, jobs, results)?;
    let mut doc = json!({
        "config": config(&opts.dist)?,
        "quick": opts.quick,
        "budget": {
            "main": {"k_max": budget.main.k_max, "coarse": budget.main.coarse, "starts": budget.main.starts},
            "sweep": {"k_max": budget.sweep.k_max, "coarse": budget.sweep.coarse, "starts": budget.sweep.starts},
            "trials": {"k_max": budget.trials.k_max, "coarse": budget.trials.coarse, "starts": budget.trials.starts},
            "trial": "experiment A, +60 deg, 40 s, calibrated preset, Riccati gains on the calibrated Kt",
        },
        "trials": {
            "step": "experiment A's +60 deg step, 40 s (every search of plants.*.readings and the sweep)",
            "smooth": format!(
                "experiment A's move through the signals' prefilter w^2/(s+w)^2, tau = {SMOOTH_TAU} s, both \
                 controllers with reference_derivative = inputs, 40 s"
            ),
            "suite": "experiments A to F, each on its own 60 s run, J_e the mean of the six",
        },
        "ranges": {"q": [1e-7, 1e5], "R": 0.1, "Ka": [0.0, 20.0], "alpha_max": [0.0, 50.0], "delta_max": [0.0, 50.0]},
        "bounds_hit": bounds_hit(jobs, results),
        "costs": {"eq40": CostKind::Eq40.name(), "so": CostKind::SettleOvershoot.name()},
        "plants": plants_json,
        "sweep": sweep,
        "robustness": robustness,
        "sensors": sensors,
    });
    let conclusion = conclusion::sentences(&doc);
    doc["conclusion"] = json!(conclusion.iter().map(|s| json!({"text": s.text, "keys": s.keys})).collect::<Vec<_>>());
    figure::plot(&out.join("study.png"), &doc)?;
    figure_robust::plot_robustness(&out.join("robustness.png"), &doc)?;
    figure_robust::plot_sensors(&out.join("sensors.png"), &doc)?;
    // The wall time is the report's, not study.json's: study.json is the same wherever the
    // jobs ran (a cluster's merge gives the local run's bytes).
    let mut shown = doc.clone();
    if let Some(t) = seconds {
        shown["seconds"] = json!(t);
    }
    let md = report::markdown(&shown, &conclusion);
    std::fs::write(out.join("study.md"), &md).map_err(|e| format!("{}: {e}", out.display()))?;
    // The summary as the book's study chapter carries it (the figure copied to
    // docs/book/src/study/study.png).
    let readme = report::summary(&shown, &conclusion, "study/study.png");
    std::fs::write(out.join("study-readme.md"), readme).map_err(|e| format!("{}: {e}", out.display()))?;
    // The headline tables as the README carries them.
    let tables = report_robust::readme_tables(&doc);
    std::fs::write(out.join("study-tables.md"), tables).map_err(|e| format!("{}: {e}", out.display()))?;
    std::fs::write(out.join("study.json"), format!("{doc:#}\n")).map_err(|e| format!("{}: {e}", out.display()))?;
    print!("{md}");
    println!(
        "wrote {}/{{study.md, study-readme.md, study-tables.md, study.json, study.png, robustness.png, sensors.png}}{}",
        out.display(),
        seconds.map_or(String::new(), |t| format!(" in {t:.1} s"))
    );
    Ok(())
}
