//! The study as a plan of jobs (issue 25.4): every search and every Table 2 run is a job
//! with a key, the keys of the jobs whose results it needs, and what to run, so that the jobs
//! can run anywhere (`study --job`, on this machine or on a cluster's workers) and the
//! results be assembled in one fixed order (`study --merge`), giving the study.json of a
//! local run byte for byte. Every search is reproducible (one Nelder-Mead start, a Halton
//! coarse sample), so where a job runs does not change its result.

use std::collections::BTreeMap;
use std::path::Path;

use indicatif::ProgressBar;
use serde_json::{json, Value};

use super::{base, lqi_tuning, lqrvi_tuning, rvi_only_tuning, searched, table2, trial_base, Budget};
use crate::run::presets::{PlantModel, RviForm};
use crate::tune::cost::CostKind;

/// The plants of the main comparison.
pub const PLANTS: [PlantModel; 2] = [PlantModel::Linear, PlantModel::RigLike];

/// One job: its key, the keys it needs, what it runs (`work`, JSON so that a plan file is
/// readable and a cluster's driver need not know our types).
#[derive(Debug, Clone, PartialEq)]
pub struct Job {
    /// Unique within the plan, '/'-separated ("lqi/linear/eq40").
    pub key: String,
    /// Jobs whose results this one reads.
    pub needs: Vec<String>,
    /// `{"kind": "search", "plant", "form", "stiction", "tuning", "cost", "limits"}` or
    /// `{"kind": "table2", "plant", "form"}`.
    pub work: Value,
}

impl Job {
    fn search(key: String, needs: Vec<String>, case: Case, tuning: &str, cost: CostKind, limits: &str) -> Job {
        Job::search_on(key, needs, case, tuning, cost, limits, "step")
    }

    /// A search on the study's trial `trial` (`super::TRIALS`).
    fn search_on(
        key: String,
        needs: Vec<String>,
        case: Case,
        tuning: &str,
        cost: CostKind,
        limits: &str,
        trial: &str,
    ) -> Job {
        let work = json!({
            "kind": "search", "plant": case.0.name(), "form": case.1.name(), "stiction": case.2,
            "tuning": tuning, "cost": cost_key(cost), "limits": limits, "trial": trial,
        });
        Job { key, needs, work }
    }

    /// The job as a plan file holds it.
    pub fn to_json(&self) -> Value {
        json!({"key": self.key, "needs": self.needs, "work": self.work})
    }

    /// A job of a plan file.
    pub fn from_json(v: &Value) -> Result<Job, String> {
        let key = v["key"].as_str().ok_or("a job without a key")?.to_string();
        let needs = v["needs"]
            .as_array()
            .ok_or_else(|| format!("job {key}: no needs list"))?
            .iter()
            .map(|n| n.as_str().map(str::to_string).ok_or_else(|| format!("job {key}: a need that is not a key")))
            .collect::<Result<_, _>>()?;
        Ok(Job { key, needs, work: v["work"].clone() })
    }

    /// The trials this job runs at most (for the progress bar).
    pub fn trials(&self, budget: &Budget) -> u64 {
        match self.work["limits"].as_str() {
            Some("main") => budget.main.k_max as u64,
            Some("sweep") => budget.sweep.k_max as u64,
            Some("trials") => budget.trials.k_max as u64,
            _ => self.runs(budget),
        }
    }
}

impl Job {
    /// The runs of a Monte Carlo or sweep job (every contender on each sample or point).
    fn runs(&self, budget: &Budget) -> u64 {
        let per = super::robust::contenders(&[]).len() as u64;
        match self.work["kind"].as_str() {
            Some("robust") => per * self.work["count"].as_u64().unwrap_or(0),
            Some("sensors") => {
                let what = self.work["what"].as_str().unwrap_or("");
                per * budget.sensors.iter().find(|s| s.0 == what).map_or(0, |s| s.2.len() as u64)
            }
            _ => 0,
        }
    }
}

/// Plant, reading, stiction level.
type Case = (PlantModel, RviForm, Option<f64>);

fn cost_key(c: CostKind) -> &'static str {
    match c {
        CostKind::Eq40 => "eq40",
        CostKind::SettleOvershoot => "so",
    }
}

/// The jobs' keys, stated once for the plan that makes them and the merge that reads them.
pub mod key {
    /// A main LQI search ("eq40" or "so").
    pub fn lqi(plant: &str, cost: &str) -> String {
        format!("lqi/{plant}/{cost}")
    }
    /// A main LQ-RVI search.
    pub fn lqrvi(plant: &str, form: &str, cost: &str) -> String {
        format!("lqrvi/{plant}/{form}/{cost}")
    }
    /// The RVI terms alone on the tuned LQI.
    pub fn rvi_only(plant: &str, form: &str) -> String {
        format!("rvi_only/{plant}/{form}")
    }
    /// The Table 2 rows of a tuned pair.
    pub fn table2(plant: &str, form: &str) -> String {
        format!("table2/{plant}/{form}")
    }
    /// The LQI tuned on a trial other than the step ("smooth", "suite"; J_e).
    pub fn trial_lqi(plant: &str, trial: &str) -> String {
        format!("lqi/{plant}/{trial}")
    }
    /// The LQ-RVI tuned on such a trial.
    pub fn trial_lqrvi(plant: &str, form: &str, trial: &str) -> String {
        format!("lqrvi/{plant}/{form}/{trial}")
    }
    /// The RVI terms alone on the LQI tuned on such a trial.
    pub fn trial_rvi_only(plant: &str, form: &str, trial: &str) -> String {
        format!("rvi_only/{plant}/{form}/{trial}")
    }
    /// Monte Carlo job `chunk` of a plant (samples chunk * robust::CHUNK on).
    pub fn robust(plant: &str, chunk: u64) -> String {
        format!("robust/{plant}/{chunk}")
    }
    /// The rig-like plant's sweep of `what` (encoder_cpr, sensor_delay, v_db).
    pub fn sensors(what: &str) -> String {
        format!("sensors/{what}")
    }
    /// Friction level `i`'s LQI.
    pub fn sweep_lqi(i: usize) -> String {
        format!("sweep/{i}/lqi")
    }
    /// Friction level `i`'s LQ-RVI.
    pub fn sweep_lqrvi(i: usize, form: &str) -> String {
        format!("sweep/{i}/lqrvi/{form}")
    }
    /// Friction level `i`'s RVI terms alone.
    pub fn sweep_rvi_only(i: usize, form: &str) -> String {
        format!("sweep/{i}/rvi_only/{form}")
    }
}

/// The jobs of a study, in the order the merge reads them.
pub fn plan(budget: &Budget) -> Vec<Job> {
    let mut jobs = Vec::new();
    for plant in PLANTS {
        let p = plant.name();
        let lqi = key::lqi(p, "eq40");
        for cost in [CostKind::Eq40, CostKind::SettleOvershoot] {
            let key = key::lqi(p, cost_key(cost));
            jobs.push(Job::search(key, vec![], (plant, RviForm::Recursive, None), "lqi", cost, "main"));
        }
        for &form in RviForm::ALL {
            let f = form.name();
            let case = (plant, form, None);
            for cost in [CostKind::Eq40, CostKind::SettleOvershoot] {
                let key = key::lqrvi(p, f, cost_key(cost));
                jobs.push(Job::search(key, vec![], case, "lqrvi", cost, "main"));
            }
            jobs.push(Job::search(key::rvi_only(p, f), vec![lqi.clone()], case, "rvi_only", CostKind::Eq40, "main"));
            jobs.push(Job {
                key: key::table2(p, f),
                needs: vec![lqi.clone(), key::lqrvi(p, f, "eq40")],
                work: json!({"kind": "table2", "plant": p, "form": f}),
            });
        }
        // The trials that excite every term (issue 25.1), J_e as on the step.
        for trial in &super::TRIALS[1..] {
            let lqi = key::trial_lqi(p, trial);
            let case = (plant, RviForm::Recursive, None);
            jobs.push(Job::search_on(lqi.clone(), vec![], case, "lqi", CostKind::Eq40, "trials", trial));
            for &form in RviForm::ALL {
                let (f, case) = (form.name(), (plant, form, None));
                let key = key::trial_lqrvi(p, f, trial);
                jobs.push(Job::search_on(key, vec![], case, "lqrvi", CostKind::Eq40, "trials", trial));
                let key = key::trial_rvi_only(p, f, trial);
                let needs = vec![lqi.clone()];
                jobs.push(Job::search_on(key, needs, case, "rvi_only", CostKind::Eq40, "trials", trial));
            }
        }
    }
    // Robustness (issue 25.3): the tuned pairs of the main searches and the article's pair.
    for plant in PLANTS {
        let p = plant.name();
        let chunk = super::robust::CHUNK as u64;
        for c in 0..budget.samples.div_ceil(chunk) {
            let (first, count) = (c * chunk, chunk.min(budget.samples - c * chunk));
            jobs.push(Job {
                key: key::robust(p, c),
                needs: tuned_pair(p),
                work: json!({"kind": "robust", "plant": p, "form": "recursive", "first": first, "count": count}),
            });
        }
    }
    for (what, _, _) in &budget.sensors {
        let p = PlantModel::RigLike.name();
        jobs.push(Job {
            key: key::sensors(what),
            needs: tuned_pair(p),
            work: json!({"kind": "sensors", "plant": p, "form": "recursive", "what": what}),
        });
    }
    for (i, &level) in budget.levels.iter().enumerate() {
        let lqi = key::sweep_lqi(i);
        let rig = |form| (PlantModel::RigLike, form, Some(level));
        jobs.push(Job::search(lqi.clone(), vec![], rig(RviForm::Recursive), "lqi", CostKind::Eq40, "sweep"));
        for &form in RviForm::ALL {
            let f = form.name();
            jobs.push(Job::search(key::sweep_lqrvi(i, f), vec![], rig(form), "lqrvi", CostKind::Eq40, "sweep"));
            let key = key::sweep_rvi_only(i, f);
            jobs.push(Job::search(key, vec![lqi.clone()], rig(form), "rvi_only", CostKind::Eq40, "sweep"));
        }
    }
    jobs
}

/// The keys of a plant's tuned pair: its LQI, then its LQ-RVI under each reading (J_e, the
/// step), in the order `robust::contenders` reads them.
pub fn tuned_pair(plant: &str) -> Vec<String> {
    let mut keys = vec![key::lqi(plant, "eq40")];
    keys.extend(RviForm::ALL.iter().map(|f| key::lqrvi(plant, f.name(), "eq40")));
    keys
}

fn plant_of(name: &str) -> Result<PlantModel, String> {
    PLANTS.into_iter().find(|p| p.name() == name).ok_or_else(|| format!("no plant model {name}"))
}

fn form_of(name: &str) -> Result<RviForm, String> {
    RviForm::ALL.iter().copied().find(|f| f.name() == name).ok_or_else(|| format!("no reading {name}"))
}

/// The 8 parameters a search result found (its "vector").
pub fn params(result: &Value) -> Result<[f64; 8], String> {
    let v: Vec<f64> =
        result["vector"].as_array().map(|a| a.iter().filter_map(Value::as_f64).collect()).unwrap_or_default();
    v.try_into().map_err(|_| "a search result without its 8 parameters".to_string())
}

/// Runs one job, the results of its needs given; returns its result.
pub fn run(
    dist: &Path,
    budget: &Budget,
    job: &Job,
    results: &BTreeMap<String, Value>,
    bar: &ProgressBar,
) -> Result<Value, String> {
    let need = |i: usize| -> Result<&Value, String> {
        let key = job.needs.get(i).ok_or_else(|| format!("job {} names too few needs", job.key))?;
        results.get(key).ok_or_else(|| format!("job {} needs the result of {key}, which has not run", job.key))
    };
    let w = &job.work;
    let text = |k: &str| w[k].as_str().ok_or_else(|| format!("job {}: no {k}", job.key));
    let plant = plant_of(text("plant")?)?;
    let form = form_of(text("form")?)?;
    match text("kind")? {
        "table2" => {
            let b = base(dist, plant, form, None);
            table2(&b, &params(need(0)?)?, &params(need(1)?)?, &budget.scenarios)
        }
        "search" => {
            let (b, trial) = trial_base(dist, plant, form, w["stiction"].as_f64(), text("trial")?)?;
            let cost = match text("cost")? {
                "eq40" => CostKind::Eq40,
                "so" => CostKind::SettleOvershoot,
                other => return Err(format!("job {}: no cost {other}", job.key)),
            };
            let tuning = match text("tuning")? {
                "lqi" => lqi_tuning(cost, trial),
                "lqrvi" => lqrvi_tuning(cost, trial),
                "rvi_only" => rvi_only_tuning(&params(need(0)?)?, trial),
                other => return Err(format!("job {}: no tuning {other}", job.key)),
            };
            let limits = match text("limits")? {
                "sweep" => budget.sweep,
                "trials" => budget.trials,
                _ => budget.main,
            };
            searched(&b, limits, &tuning, bar)
        }
        kind @ ("robust" | "sensors") => {
            let tuned = (0..job.needs.len()).map(|i| params(need(i)?)).collect::<Result<Vec<_>, _>>()?;
            let b = base(dist, plant, form, None);
            let r = if kind == "robust" {
                let n = |k: &str| w[k].as_u64().ok_or_else(|| format!("job {}: no {k}", job.key));
                super::robust::monte_carlo(&b, &tuned, n("first")?, n("count")?)
            } else {
                let what = text("what")?;
                let points = &budget.sensors.iter().find(|s| s.0 == what).ok_or(format!("no sweep {what}"))?.2;
                super::robust::sweep(&b, &tuned, what, points)
            }?;
            bar.inc(job.runs(budget));
            Ok(r)
        }
        other => Err(format!("job {}: no kind {other}", job.key)),
    }
}

/// Waves of jobs: each wave needs only results of the waves before it (a need that no job of
/// the plan makes is an error, as is a circle).
pub fn waves(jobs: &[Job], done: &BTreeMap<String, Value>) -> Result<Vec<Vec<Job>>, String> {
    let mut have: std::collections::BTreeSet<String> = done.keys().cloned().collect();
    let mut left: Vec<Job> = jobs.iter().filter(|j| !have.contains(&j.key)).cloned().collect();
    let mut waves = Vec::new();
    while !left.is_empty() {
        let (ready, rest): (Vec<Job>, Vec<Job>) =
            left.into_iter().partition(|j| j.needs.iter().all(|n| have.contains(n)));
        if ready.is_empty() {
            let j = &rest[0];
            return Err(format!("job {} needs {:?}, which neither this batch nor the results hold", j.key, j.needs));
        }
        have.extend(ready.iter().map(|j| j.key.clone()));
        waves.push(ready);
        left = rest;
    }
    Ok(waves)
}

/// The file a job's result is written to under a results folder.
pub fn result_file(results: &Path, key: &str) -> std::path::PathBuf {
    results.join(format!("{}.json", key.replace('/', ".")))
}

/// Reads every result file under `results` that a job of `jobs` names.
pub fn read_results(results: &Path, jobs: &[Job]) -> Result<BTreeMap<String, Value>, String> {
    let mut out = BTreeMap::new();
    for j in jobs {
        let f = result_file(results, &j.key);
        if let Ok(text) = std::fs::read_to_string(&f) {
            let v: Value = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", f.display()))?;
            if v["key"] != json!(j.key) {
                return Err(format!("{}: holds the result of {}, not {}", f.display(), v["key"], j.key));
            }
            out.insert(j.key.clone(), v["result"].clone());
        }
    }
    Ok(out)
}

/// Writes one result (with its key, so a misplaced file is caught).
pub fn write_result(results: &Path, key: &str, result: &Value) -> Result<(), String> {
    std::fs::create_dir_all(results).map_err(|e| format!("{}: {e}", results.display()))?;
    let f = result_file(results, key);
    let tmp = f.with_extension("json.part");
    let text = format!("{:#}\n", json!({"key": key, "result": result}));
    // Written whole, then renamed: a worker killed mid-write leaves no half result behind.
    std::fs::write(&tmp, text).map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, &f).map_err(|e| format!("{}: {e}", f.display()))
}

/// A plan file: the study's variant and its jobs.
pub fn plan_json(quick: bool, jobs: &[Job]) -> Value {
    json!({"study": "fmu-build study", "quick": quick, "jobs": jobs.iter().map(Job::to_json).collect::<Vec<_>>()})
}

/// The variant and jobs of a plan (or batch) file.
pub fn read_plan(path: &Path) -> Result<(bool, Vec<Job>), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let v: Value = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let quick = v["quick"].as_bool().ok_or_else(|| format!("{}: not a study plan (no \"quick\")", path.display()))?;
    let jobs = v["jobs"]
        .as_array()
        .ok_or_else(|| format!("{}: no jobs", path.display()))?
        .iter()
        .map(Job::from_json)
        .collect::<Result<_, _>>()?;
    Ok((quick, jobs))
}
