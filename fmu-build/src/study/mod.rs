//! `fmu-build study`: does the rate-varying integral help, against the rival an engineer would
//! pick, within the uncertainty of the searches that tune them? On the linear and the rig-like
//! plant (both with one sample of delay), each contender (the LQI, the LQI with anti-windup,
//! the LQ-RVI under each reading of Eq. 37) is tuned by several independent, equal searches per
//! case (the step with Eq. 40's J_e, the step with J_e net of the holding voltage, a smooth
//! reference); each optimum is ablated (its modulator, braking term or anti-windup off at the
//! same Q), its margins taken on the plant's linearisation, its bounds probed beyond; the best
//! designs run Table 2's experiments, references that excite the braking term, steps that do
//! not saturate, a Monte Carlo of model error compared sample by sample, and sensor sweeps; the
//! friction sweep tunes them again at each level. Writes out/study/{study.md, study.json,
//! study-readme.md, study-tables.md, figures}; every sentence is a claim over study.json.

mod conclusion;
mod conclusion_robust;
mod figure;
mod figure_robust;
pub mod margins;
pub mod paired;
pub mod plan;
pub mod references;
mod report;
mod report_robust;
pub mod robust;
pub mod search_job;
pub mod stats;
pub mod summary;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde_json::{json, Value};
use vtol_fmi::scenario::ScenarioId;

use crate::run::output::rows;
use crate::run::overrides::{Override, Target};
use crate::run::presets::{Controller, PlantModel, Preset, RviForm};
use crate::run::{run_one, RunOptions};
use crate::tune::archives::shared;
use crate::tune::cost::CostKind;
use crate::tune::search::Limits;
use crate::tune::space::{NAMES, Q, RVI, STUDY_AXES};
use plan::key;
use search_job::CONTENDERS;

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
    /// Independent searches per contender and case.
    pub replicates: u64,
    /// Each main search: limits (k_max is every search's exact number of trials).
    pub main: Limits,
    /// Independent searches per contender at each friction level.
    pub sweep_replicates: u64,
    /// Each search of the friction sweep.
    pub sweep: Limits,
    /// Friction levels of the sweep: stiction tau_s, N m (Coulomb tau_c = 0.6 tau_s, the
    /// rig-like plant's ratio 0.03 / 0.05).
    pub levels: Vec<f64>,
    /// Scenarios of the Table 2 rows.
    pub scenarios: Vec<ScenarioId>,
    /// Monte Carlo samples of model error per plant (issue 25.3: at least 500).
    pub samples: u64,
    /// The rig-like plant's sensor sweeps: name, unit, points.
    pub sensors: Vec<(&'static str, &'static str, Vec<f64>)>,
    /// The references of issue 36.5.
    pub references: Vec<references::Reference>,
}

impl Budget {
    /// The full study or the quick one. The full one: 8 replicates of 300 trials (64 coarse)
    /// per contender and case (the t interval's half-width 0.84 sd, against 1.24 sd with the
    /// issue's minimum of 5), 4 of 120 (32) per contender and friction level, 500 Monte Carlo
    /// samples per plant: about 85 000 trials, a quarter of an hour on two idle cores and
    /// within half an hour on two shared ones.
    pub fn new(quick: bool) -> Budget {
        // Two local starts in the full study (its best two points, each on half the remaining
        // budget); one in the quick one, whose budget does not fill two simplexes.
        let starts = if quick { 1 } else { 2 };
        let limits = |k_max, coarse| Limits { k_max, coarse, starts, threshold: Some(0.0), replicate: None };
        if quick {
            Budget {
                replicates: 2,
                main: limits(12, 4),
                sweep_replicates: 2,
                sweep: limits(5, 2),
                levels: vec![0.0, 0.1],
                scenarios: vec![ScenarioId::A, ScenarioId::D],
                samples: 4,
                sensors: robust::sweeps(true),
                references: references::references(true),
            }
        } else {
            Budget {
                replicates: 8,
                main: limits(300, 64),
                sweep_replicates: 4,
                sweep: limits(120, 32),
                levels: vec![0.0, 0.025, 0.05, 0.075, 0.1],
                scenarios: ScenarioId::ALL.to_vec(),
                samples: 500,
                sensors: robust::sweeps(false),
                references: references::references(false),
            }
        }
    }
}

/// The run options of a case: calibrated preset, the Jacobi master (one sample from the
/// measurement to the voltage: the rig-like plant's transport delay, and on the linear plant
/// the floor that keeps its optimum from infinite gain, issue 36.3), the AeroPendulum FMU.
fn base(dist: &Path, plant: PlantModel, form: RviForm, stiction: Option<f64>) -> RunOptions {
    RunOptions {
        scenarios: vec![ScenarioId::A],
        controllers: vec![Controller::LqRvi],
        preset: Preset::Calibrated,
        rvi_form: form,
        master: crate::run::cosim::Master::Jacobi,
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

/// The cases every contender is tuned on: name, trial, cost.
pub const CASES: [(&str, &str, CostKind); 3] =
    [("step", "step", CostKind::Eq40), ("step_net", "step", CostKind::Net), ("smooth", "smooth", CostKind::Eq40)];

/// The run options of the study's trial `name` ("step": experiment A's +60 deg step for
/// 40 s; "smooth": the same move through the prefilter, both controllers taking its
/// derivatives) for a case.
fn case_base(
    dist: &Path,
    plant: PlantModel,
    form: RviForm,
    stiction: Option<f64>,
    name: &str,
) -> Result<RunOptions, String> {
    let mut b = base(dist, plant, form, stiction);
    match name {
        "step" => Ok(b),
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
            Ok(b)
        }
        other => Err(format!("no trial {other} (the study's: step, smooth)")),
    }
}

/// The plant's linearisation at the 60 deg set point, from `linearize` on the packaged
/// AeroPendulum FMU (trimmed, u free): the linear plant with the calibrated Kt; the rig-like
/// plant with its sin gravity (cos 60 deg halves the stiffness) and without its friction and
/// dead zone, which have no small-signal model (a stuck arm has none at all). Cached per plant.
pub fn linearization(dist: &Path, plant: PlantModel) -> Result<margins::Plant, String> {
    static CACHE: OnceLock<Mutex<BTreeMap<(PathBuf, String), margins::Plant>>> = OnceLock::new();
    let cache = CACHE.get_or_init(|| Mutex::new(BTreeMap::new()));
    let k = (dist.to_path_buf(), plant.name().to_string());
    if let Some(p) = cache.lock().map_err(|_| "the linearisation cache is poisoned")?.get(&k) {
        return Ok(p.clone());
    }
    let mut at = vec![("Kt".to_string(), Preset::Calibrated.kt().to_string()), ("theta".into(), "60deg".into())];
    if plant == PlantModel::RigLike {
        at.push(("gravity".into(), "sin".into()));
    }
    let opts = crate::linearize::LinearizeOptions {
        fmu: dist.join("AeroPendulum.fmu"),
        at,
        free: vec!["u".into()],
        out: PathBuf::new(),
    };
    let l = crate::linearize::linearization(&opts)?;
    let u = l.input("u").ok_or("AeroPendulum has no input u")?;
    let rows: Vec<usize> = ["theta", "thetadot", "thetaddot"]
        .iter()
        .map(|n| l.output(n).ok_or_else(|| format!("AeroPendulum has no output {n}")))
        .collect::<Result<_, _>>()?;
    let n = l.a.len();
    let p = margins::Plant {
        a: nalgebra::DMatrix::from_fn(n, n, |i, j| l.a[i][j]),
        b: nalgebra::DVector::from_fn(n, |i, _| l.b[i][u]),
        c: nalgebra::DMatrix::from_fn(3, n, |i, j| l.c[rows[i]][j]),
    };
    cache.lock().map_err(|_| "the linearisation cache is poisoned")?.insert(k, p.clone());
    Ok(p)
}

/// What every search ran on: the project's version and the FMUs (identifier and GUID), the
/// preset, FMI version and master (per search, its plant model and reading are in its own
/// "tuned_on").
fn config(dist: &Path) -> Result<Value, String> {
    let b = base(dist, PlantModel::Linear, RviForm::Recursive, None);
    let fmus = shared(&b)?.identities();
    Ok(json!({
        "version": crate::run::config::VERSION,
        "fmus": fmus.iter().map(|(id, guid)| json!({"identifier": id, "guid": guid})).collect::<Vec<_>>(),
        "preset": b.preset.name(),
        "fmi": b.fmi.label(),
        "master": b.master.name(),
        "trial": format!("experiment A, {} s", crate::tune::cost::TRIAL_SECONDS),
    }))
}

/// Writes out/study/pairs/PLANT-READING.json: the best LQI and LQ-RVI of the step's J_e
/// searches of one plant and reading, which `fmu-build run --controller-params` runs as they
/// are; returns the file's path as study.json records it.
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
        "replicate": {"lqi": lqi["replicate"], "lqrvi": rvi["replicate"]},
        "units": "J_e in deg^2 s + V^2 s (e in deg, u in V, 40 s)",
        "use": format!("fmu-build run --controller-params {} --plant-model {} --rvi-form {} (the best tuned LQI against the best tuned LQ-RVI)", path.display(), plant.name(), form.name()),
    });
    std::fs::write(&path, format!("{doc:#}\n")).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(name)
}

/// Table 2 rows of every contender's best design of the step (`designs`, CONTENDERS order):
/// per scenario and metric, each contender's value and its improvement over the LQI's, and
/// the article's improvement of LQ-RVI over LQI beside it.
fn table2(base: &RunOptions, designs: &[[f64; 8]], scenarios: &[ScenarioId]) -> Result<Value, String> {
    let archives = shared(base)?;
    let mut out = Vec::new();
    for &id in scenarios {
        // `rows` pairs an LQI run with an LQ-RVI run: each contender runs as the second.
        let mut pair = Vec::with_capacity(2);
        let mut per: BTreeMap<String, Value> = BTreeMap::new();
        for (name, p) in CONTENDERS.iter().zip(designs) {
            let (law, form) = search_job::law(name)?;
            let mut opts = base.clone();
            opts.duration = crate::run::DURATION;
            opts.rvi_form = form;
            let extra = if law == Controller::LqRvi { &mut opts.lqrvi_extra } else { &mut opts.lqi_extra };
            extra.extend(search_job::values(base.preset.kt(), law, p));
            let mut r = run_one(&archives, &opts, id, law, |_| {})?;
            if *name == "lqi" {
                pair.push(r);
                continue;
            }
            r.controller = Controller::LqRvi;
            pair.truncate(1);
            pair.push(r);
            for row in rows(&pair, id) {
                let e = per.entry(row.metric.key().to_string()).or_insert_with(|| {
                    json!({"scenario": id.letter(), "metric": row.metric.key(), "unit": row.metric.unit(),
                           "lqi": row.lqi.value(), "paper_improvement_pct": row.paper_improvement()})
                });
                e[*name] = json!({"value": row.lqrvi.value(), "improvement_pct": row.sim_improvement()});
            }
        }
        out.extend(per.into_values());
    }
    Ok(Value::Array(out))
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
    /// Redraw the figures of a study.json (the figures' code changed, the study did not).
    Redraw(PathBuf),
}

/// Draws study.png, robustness.png and sensors.png of `doc` into `out`.
fn figures(doc: &Value, out: &Path) -> Result<(), String> {
    figure::plot(&out.join("study.png"), doc)?;
    figure_robust::plot_robustness(&out.join("robustness.png"), doc)?;
    figure_robust::plot_sensors(&out.join("sensors.png"), doc)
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
/// `out/{study.md, study.json, ...}`.
pub fn study(opts: &StudyOptions, mode: &Mode, out: &Path) -> Result<(), String> {
    let started = Instant::now();
    match mode {
        Mode::Local => {
            let budget = Budget::new(opts.quick);
            let jobs = plan::plan(&budget);
            let results = execute(&opts.dist, &budget, &jobs, BTreeMap::new(), None)?;
            write_study(opts, &budget, &results, out, Some(started.elapsed().as_secs_f64()))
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
        Mode::Redraw(file) => {
            let text = std::fs::read_to_string(file).map_err(|e| format!("{}: {e}", file.display()))?;
            let doc: Value = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", file.display()))?;
            std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
            figures(&doc, out)?;
            println!("wrote {}/{{study.png, robustness.png, sensors.png}} from {}", out.display(), file.display());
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
            write_study(&o, &Budget::new(quick), &results, out, None)
        }
    }
}

/// study.json's "robustness" (per plant, the Monte Carlo's statistics over all its jobs) and
/// "sensors" (the rig-like plant's sweeps: each contender's J_e per point and each one's
/// improvement over its own source's LQI, null where either is unstable).
fn robustness_json(budget: &Budget, results: &BTreeMap<String, Value>) -> Result<(Value, Value), String> {
    let mut plants = serde_json::Map::new();
    for (i, plant) in plan::PLANTS.iter().enumerate() {
        let p = plant.name();
        let chunk = robust::CHUNK as u64;
        let chunks: Vec<&Value> = (0..budget.samples.div_ceil(chunk))
            .map(|c| results.get(&key::robust(p, c)).ok_or_else(|| format!("no result for job {}", key::robust(p, c))))
            .collect::<Result<_, _>>()?;
        plants.insert(p.to_string(), robust::statistics(&chunks, 1000 * i as u64));
    }
    let robustness = json!({
        "trial": format!("experiment A, {} s, on each sample", crate::tune::cost::TRIAL_SECONDS),
        "seed": robust::SEED,
        "samples": budget.samples,
        "ranges": robust::ranges(),
        "definitions": {
            "unsettled": format!("|e| leaves the {} deg band in the run's last {} s, or |u| sits at u_max on {} % of it or more (or the run fails)",
                robust::BAND_DEG, robust::LAST_SECONDS, 100.0 * robust::LIMIT_CYCLE_SHARE),
            "unstable": format!(
                "the run fails (non-finite values included), or it is unsettled and its error does not shrink: the \
                 largest |e| of its last {0} s is at least that of the {0} s before, or it holds a limit cycle: |u| at \
                 u_max on {1} % of its last {0} s or more (limit_cycle), where a settled arm needs its holding voltage",
                robust::LAST_SECONDS, 100.0 * robust::LIMIT_CYCLE_SHARE),
            "saturated": format!("|u| at u_max for more than {} s at a stretch", robust::SATURATED_FOR),
            "statistics": "J_e, E_ss, OS, t_s over the samples that did not go unstable; quantiles by the nearest rank; t_s of a run that never settles counts as 40 s",
            "vs_lqi": "paired with its own source's LQI on the same samples: J / J_lqi - 1 in %, an unstable run's J infinite (+inf when only this one is, -1 when only the LQI is; both unstable: left out, counted apart); bootstrap (2000 draws, seeded) 95 % intervals of the median and of the mean over the samples both ran stably; the exact two-sided sign test; CVaR5: the mean J_e of the worst 5 % of the samples (null when an unstable run is among them), and its paired gain with a bootstrap interval",
            "verdict": "lower or higher where the median's interval excludes 0 and the sign test gives p < 0.05, mixed where the mean's interval then lies wholly on the other side of 0, else a tie",
        },
        "plants": plants,
    });
    let mut sweeps = serde_json::Map::new();
    for (what, unit, points) in &budget.sensors {
        let r = results.get(&key::sensors(what)).ok_or_else(|| format!("no result for the sweep of {what}"))?;
        let j = &r["J_e"];
        let mut imp = serde_json::Map::new();
        for source in ["tuned", "article"] {
            for c in &CONTENDERS[1..] {
                let (l, v) = (&j[format!("{source}/lqi")], &j[format!("{source}/{c}")]);
                let pct: Vec<Value> = (0..points.len())
                    .map(|i| match (l[i].as_f64(), v[i].as_f64()) {
                        (Some(a), Some(b)) => json!(100.0 * (a - b) / a),
                        _ => Value::Null,
                    })
                    .collect();
                imp.insert(format!("{source}/{c}"), json!(pct));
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

/// Assembles study.json from the results of every job and writes the study's files.
fn write_study(
    opts: &StudyOptions,
    budget: &Budget,
    results: &BTreeMap<String, Value>,
    out: &Path,
    seconds: Option<f64>,
) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let get = |k: &str| results.get(k).ok_or_else(|| format!("no result for job {k}"));
    let n = budget.replicates;
    let mut plants_json = serde_json::Map::new();
    for plant in plan::PLANTS {
        let p = plant.name();
        let mut cases = serde_json::Map::new();
        for (case, trial, cost) in CASES {
            let reps = summary::replicates(results, |c, r| key::search(p, case, c, r), n)?;
            let mut s = summary::case(&reps);
            s["trial"] = json!(trial);
            s["cost"] = json!(cost.name());
            cases.insert(case.to_string(), s);
        }
        let mut pairs = serde_json::Map::new();
        let step = &cases["step"]["contenders"];
        let best_of = |c: &str| -> Value {
            let r = step[c]["best"]["replicate"].as_u64().unwrap_or(0) as usize;
            step[c]["replicates"][r].clone()
        };
        for form in RviForm::ALL {
            pairs.insert(
                form.name().to_string(),
                json!(pair_file(out, plant, *form, &best_of("lqi"), &best_of(form.name()))?),
            );
        }
        plants_json.insert(
            p.to_string(),
            json!({
                "hold_voltage": search_job::holding_voltage(plant, Preset::Calibrated.kt(), 60f64.to_radians()),
                "sensor_path": {"delay_samples": search_job::sensor_path(plant).delay, "dirty_tau": search_job::sensor_path(plant).dirty},
                "cases": cases,
                "table2": get(&key::table2(p))?,
                "references": get(&key::references(p))?["references"],
                "pairs": pairs,
            }),
        );
    }
    let mut levels = Vec::new();
    for (i, &tau_s) in budget.levels.iter().enumerate() {
        let reps = summary::replicates(results, |c, r| key::sweep(i, c, r), budget.sweep_replicates)?;
        let mut s = summary::case(&reps);
        s["tau_s"] = json!(tau_s);
        s["tau_c"] = json!(0.6 * tau_s);
        levels.push(s);
    }
    let (robustness, sensors) = robustness_json(budget, results)?;
    let limits = |l: &Limits| json!({"k_max": l.k_max, "coarse": l.coarse, "starts": l.starts});
    let mut doc = json!({
        "config": config(&opts.dist)?,
        "quick": opts.quick,
        "budget": {
            "replicates": budget.replicates, "main": limits(&budget.main),
            "sweep_replicates": budget.sweep_replicates, "sweep": limits(&budget.sweep),
            "every_search": "exactly k_max trials: the start, the given points, the replicate's shifted Halton sample, then Nelder-Mead restarted until the budget is spent",
        },
        "cases": {
            "step": "experiment A's +60 deg step, 40 s, J_e of Eq. 40",
            "step_net": "the same step, J_net: Eq. 40 with u - u_hold (the holding voltage at 60 deg, plants.*.hold_voltage)",
            "smooth": format!("experiment A's move through the signals' prefilter w^2/(s+w)^2, tau = {SMOOTH_TAU} s, both controllers with reference_derivative = inputs, 40 s, J_e"),
        },
        "contenders": {
            "lqi": "the LQI (Eq. 26), Q tuned",
            "lqi_aw": "the LQI with anti-windup by clamping (SPEC.md section 3, not the article's), Q tuned, also started from the LQI replicate's optimum",
            "recursive": "the LQ-RVI, Eq. 37 as printed, Q and Ka, alpha_max, delta_max tuned, also started from the LQI replicate's optimum with every RVI term off (exactly that LQI)",
            "output_modulation": "the LQ-RVI, output-modulation reading, as above",
            "increment": "the LQ-RVI, increment reading, as above",
        },
        "axes": STUDY_AXES.iter().zip(NAMES).map(|(a, n)| (n.to_string(), json!(a.describe()))).collect::<serde_json::Map<_, _>>(),
        "definitions": {
            "cost": "each contender's tuned cost is the mean over its replicates (min, max, sd and the t interval beside it); the best replicate is the design an engineer would pick",
            "margin": "vs_lqi_pct: 100 (mean J_lqi - mean J_c) / mean J_lqi, > 0: c cheaper; 95 % interval of the difference of means with the standard error sqrt(s_l^2 / n + s_c^2 / n) and Student's t with n - 1 degrees of freedom (unpaired, conservative); better or worse only where the interval excludes 0, else a tie",
            "effect": "an ablation's effect: per replicate 100 (J_off - J_opt) / J_opt at the same Q (> 0: the term helps), the mean's t interval, beside the contender's replicate spread (100 sd / mean)",
            "reevaluated": "the designs tuned for the case's cost, each measured on J_e, J_net, IAE, ITAE and J_err + rho J_u (rho 0.1, 10) and compared as vs_lqi_pct: not retuned for those costs",
            "bounds": "an optimum within 1 % of an axis's end; where the end may bind, the cost one tenth of the axis beyond it is measured (beyond.cost)",
            "margins": "gain, phase and delay margins of the designed gains on linearize's linearisation of the plant at 60 deg, the sampled loop broken at the plant's input with its sensor path (one sample of delay; the rig-like plant's dirty derivatives); the RVI terms vanish in it (m = 1 to first order, brk = 0)",
        },
        "plants": plants_json,
        "sweep": {"plant": PlantModel::RigLike.name(), "levels": levels},
        "robustness": robustness,
        "sensors": sensors,
    });
    let claims = conclusion::claims(&doc);
    doc["conclusion"] = crate::claims::json(&claims);
    figures(&doc, out)?;
    // The wall time is the report's, not study.json's: study.json is the same wherever the
    // jobs ran (a cluster's merge gives the local run's bytes).
    let mut shown = doc.clone();
    if let Some(t) = seconds {
        shown["seconds"] = json!(t);
    }
    let md = report::markdown(&shown, &claims);
    std::fs::write(out.join("study.md"), &md).map_err(|e| format!("{}: {e}", out.display()))?;
    let readme = report::summary(&shown, &claims, "study/study.png");
    std::fs::write(out.join("study-readme.md"), readme).map_err(|e| format!("{}: {e}", out.display()))?;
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
