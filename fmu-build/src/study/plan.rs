//! The study as a plan of jobs (issue 25.4): every replicate of every search and every
//! evaluation is a job with a key, the keys of the jobs whose results it needs, and what to
//! run, so that the jobs can run anywhere (`study --job`, on this machine or on a cluster's
//! workers) and the results be assembled in one fixed order (`study --merge`), giving the
//! study.json of a local run byte for byte. Every search is reproducible (one Nelder-Mead
//! start, the replicate's shifted Halton sample, rankings that ignore completion order), so
//! where a job runs does not change its result.

use std::collections::BTreeMap;
use std::path::Path;

use indicatif::ProgressBar;
use serde_json::{json, Value};

use super::search_job::{self, CONTENDERS};
use super::{case_base, Budget, CASES};
use crate::run::presets::{PlantModel, RviForm};

/// The plants of the main comparison.
pub const PLANTS: [PlantModel; 2] = [PlantModel::Linear, PlantModel::RigLike];

/// One job: its key, the keys it needs, what it runs (`work`, JSON so that a plan file is
/// readable and a cluster's driver need not know our types).
#[derive(Debug, Clone, PartialEq)]
pub struct Job {
    /// Unique within the plan, '/'-separated ("search/linear/step/lqi/0").
    pub key: String,
    /// Jobs whose results this one reads.
    pub needs: Vec<String>,
    /// `{"kind": "search" | "table2" | "references" | "robust" | "sensors", ...}`.
    pub work: Value,
}

impl Job {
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

    /// The trials or runs this job takes at most (for the progress bar).
    pub fn trials(&self, budget: &Budget) -> u64 {
        match self.work["limits"].as_str() {
            Some("main") => budget.main.k_max as u64,
            Some("sweep") => budget.sweep.k_max as u64,
            _ => self.runs(budget),
        }
    }

    /// The runs of an evaluation job.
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

/// The jobs' keys, stated once for the plan that makes them and the merge that reads them.
pub mod key {
    /// Replicate `r` of `contender`'s search on `case` of `plant`.
    pub fn search(plant: &str, case: &str, contender: &str, r: u64) -> String {
        format!("search/{plant}/{case}/{contender}/{r}")
    }
    /// The Table 2 rows of a plant's best designs.
    pub fn table2(plant: &str) -> String {
        format!("table2/{plant}")
    }
    /// The references that excite the braking term, and steps that do not saturate.
    pub fn references(plant: &str) -> String {
        format!("references/{plant}")
    }
    /// Monte Carlo job `chunk` of a plant (samples chunk * robust::CHUNK on).
    pub fn robust(plant: &str, chunk: u64) -> String {
        format!("robust/{plant}/{chunk}")
    }
    /// The rig-like plant's sweep of `what` (encoder_cpr, sensor_delay, v_db).
    pub fn sensors(what: &str) -> String {
        format!("sensors/{what}")
    }
    /// Replicate `r` of `contender`'s search at friction level `i`.
    pub fn sweep(i: usize, contender: &str, r: u64) -> String {
        format!("sweep/{i}/{contender}/{r}")
    }
}

/// What a replicate's search job runs: on `plant`'s `case`, at `stiction` (None: the plant's own).
fn search_work(plant: PlantModel, case: &str, contender: &str, r: u64, limits: &str, stiction: Option<f64>) -> Value {
    json!({"kind": "search", "plant": plant.name(), "case": case, "contender": contender,
           "replicate": r, "limits": limits, "stiction": stiction})
}

/// The keys of every replicate of every contender on `plant`'s `case`, contender by contender.
pub fn replicates(plant: &str, case: &str, n: u64) -> Vec<String> {
    CONTENDERS.iter().flat_map(|c| (0..n).map(move |r| key::search(plant, case, c, r))).collect()
}

/// The jobs of a study, in the order the merge reads them.
pub fn plan(budget: &Budget) -> Vec<Job> {
    let mut jobs = Vec::new();
    let n = budget.replicates;
    for plant in PLANTS {
        let p = plant.name();
        for (case, ..) in CASES {
            for contender in CONTENDERS {
                for r in 0..n {
                    let needs = if contender == "lqi" { vec![] } else { vec![key::search(p, case, "lqi", r)] };
                    let work = search_work(plant, case, contender, r, "main", None);
                    jobs.push(Job { key: key::search(p, case, contender, r), needs, work });
                }
            }
        }
        let step = replicates(p, "step", n);
        jobs.push(Job { key: key::table2(p), needs: step.clone(), work: json!({"kind": "table2", "plant": p}) });
        let mut both = replicates(p, "smooth", n);
        both.extend(step.clone());
        jobs.push(Job { key: key::references(p), needs: both, work: json!({"kind": "references", "plant": p}) });
    }
    // Robustness (issues 25.3, 36.4): each plant's best designs of the step and the article's.
    for plant in PLANTS {
        let p = plant.name();
        let chunk = super::robust::CHUNK as u64;
        for c in 0..budget.samples.div_ceil(chunk) {
            let (first, count) = (c * chunk, chunk.min(budget.samples - c * chunk));
            jobs.push(Job {
                key: key::robust(p, c),
                needs: replicates(p, "step", n),
                work: json!({"kind": "robust", "plant": p, "first": first, "count": count}),
            });
        }
    }
    for (what, _, _) in &budget.sensors {
        let p = PlantModel::RigLike.name();
        jobs.push(Job {
            key: key::sensors(what),
            needs: replicates(p, "step", n),
            work: json!({"kind": "sensors", "plant": p, "what": what}),
        });
    }
    for (i, &level) in budget.levels.iter().enumerate() {
        for contender in CONTENDERS {
            for r in 0..budget.sweep_replicates {
                let needs = if contender == "lqi" { vec![] } else { vec![key::sweep(i, "lqi", r)] };
                let work = search_work(PlantModel::RigLike, "step", contender, r, "sweep", Some(level));
                jobs.push(Job { key: key::sweep(i, contender, r), needs, work });
            }
        }
    }
    jobs
}

fn plant_of(name: &str) -> Result<PlantModel, String> {
    PLANTS.into_iter().find(|p| p.name() == name).ok_or_else(|| format!("no plant model {name}"))
}

/// The 8 parameters a search result found (its "vector").
pub fn params(result: &Value) -> Result<[f64; 8], String> {
    let v: Vec<f64> =
        result["vector"].as_array().map(|a| a.iter().filter_map(Value::as_f64).collect()).unwrap_or_default();
    v.try_into().map_err(|_| "a search result without its 8 parameters".to_string())
}

/// The best replicate (lowest cost; of equals the first) among `keys`' results.
pub fn best<'a>(results: &'a BTreeMap<String, Value>, keys: &[String]) -> Result<&'a Value, String> {
    let mut best: Option<&Value> = None;
    for k in keys {
        let r = results.get(k).ok_or_else(|| format!("no result for job {k}"))?;
        let c = r["cost"].as_f64().unwrap_or(f64::INFINITY);
        if best.is_none_or(|b| c < b["cost"].as_f64().unwrap_or(f64::INFINITY)) {
            best = Some(r);
        }
    }
    best.ok_or_else(|| "no replicate".to_string())
}

/// The best design of each contender on `plant`'s `case` (CONTENDERS order).
pub fn best_designs(
    results: &BTreeMap<String, Value>,
    plant: &str,
    case: &str,
    n: u64,
) -> Result<Vec<[f64; 8]>, String> {
    CONTENDERS
        .iter()
        .map(|c| {
            let keys: Vec<String> = (0..n).map(|r| key::search(plant, case, c, r)).collect();
            params(best(results, &keys)?)
        })
        .collect()
}

/// Runs one job, the results of its needs given; returns its result.
pub fn run(
    dist: &Path,
    budget: &Budget,
    job: &Job,
    results: &BTreeMap<String, Value>,
    bar: &ProgressBar,
) -> Result<Value, String> {
    let w = &job.work;
    let text = |k: &str| w[k].as_str().ok_or_else(|| format!("job {}: no {k}", job.key));
    let plant = plant_of(text("plant")?)?;
    let p = plant.name();
    let need = |k: &str| -> Result<&Value, String> {
        results.get(k).ok_or_else(|| format!("job {} needs the result of {k}, which has not run", job.key))
    };
    match text("kind")? {
        "search" => {
            let contender = text("contender")?;
            let (_, form) = search_job::law(contender)?;
            let case = text("case")?;
            let (_, trial, cost) = CASES.iter().find(|c| c.0 == case).copied().ok_or(format!("no case {case}"))?;
            let b = case_base(dist, plant, form, w["stiction"].as_f64(), trial)?;
            let lqi = match job.needs.first() {
                Some(k) => Some(params(need(k)?)?),
                None => None,
            };
            let limits = if text("limits")? == "sweep" { budget.sweep } else { budget.main };
            let linear = super::linearization(dist, plant)?;
            let r = w["replicate"].as_u64().ok_or_else(|| format!("job {}: no replicate", job.key))?;
            let j = search_job::Job { contender, replicate: r, cost, lqi, plant, linear: &linear };
            search_job::run(&b, limits, &j, bar)
        }
        "table2" => {
            let b = super::base(dist, plant, RviForm::Recursive, None);
            super::table2(&b, &best_designs(results, p, "step", budget.replicates)?, &budget.scenarios)
        }
        "references" => {
            let step = best_designs(results, p, "step", budget.replicates)?;
            let smooth = best_designs(results, p, "smooth", budget.replicates)?;
            super::references::run(dist, plant, &step, &smooth, &budget.references)
        }
        kind @ ("robust" | "sensors") => {
            let tuned = best_designs(results, p, "step", budget.replicates)?;
            let b = super::base(dist, plant, RviForm::Recursive, None);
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
