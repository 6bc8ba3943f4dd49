//! What a run writes: the Table 2 style tables, per-scenario CSVs, metrics.json.

use std::collections::BTreeMap;

use vtol_fmi::metrics::Metrics;
use vtol_fmi::scenario::ScenarioId;

use super::article::{improvement, metrics_of, table2, Metric};
use super::presets::Controller;
use super::RunResult;

/// A metric's value, None where not settled (or not defined for the run).
pub fn value(m: &Metrics, metric: Metric) -> Option<f64> {
    match metric {
        Metric::Ess => Some(m.e_ss),
        Metric::Os => m.os,
        Metric::Ts => m.t_s,
        Metric::Mp => m.m_p,
        Metric::Trec => m.t_rec,
        Metric::Ums => Some(m.u_ms),
    }
}

fn find(results: &[RunResult], id: ScenarioId, c: Controller) -> Option<&RunResult> {
    results.iter().find(|r| r.scenario == id && r.controller == c)
}

fn cell(v: Option<f64>) -> String {
    v.map_or("n/s".to_string(), |v| format!("{v:.2}"))
}

/// One Table 2 row: simulated LQI, LQ-RVI, improvement; the article's three beside them.
pub struct Row {
    /// Which metric.
    pub metric: Metric,
    /// Simulated LQI.
    pub lqi: Option<f64>,
    /// Simulated LQ-RVI.
    pub lqrvi: Option<f64>,
    /// Article LQI and LQ-RVI.
    pub paper: (f64, f64),
}

impl Row {
    /// Simulated improvement, %.
    pub fn sim_improvement(&self) -> Option<f64> {
        improvement(self.lqi?, self.lqrvi?)
    }

    /// The article's improvement, %.
    pub fn paper_improvement(&self) -> Option<f64> {
        improvement(self.paper.0, self.paper.1)
    }
}

/// The rows of one scenario.
pub fn rows(results: &[RunResult], id: ScenarioId) -> Vec<Row> {
    let metric_of = |c, metric| find(results, id, c).and_then(|r| value(&r.metrics, metric));
    metrics_of(id)
        .iter()
        .zip(table2(id))
        .map(|(&metric, paper)| Row {
            metric,
            lqi: metric_of(Controller::Lqi, metric),
            lqrvi: metric_of(Controller::LqRvi, metric),
            paper,
        })
        .collect()
}

/// The table of one scenario as text ("n/s": not settled, "-": not run); `source` ("sim" or
/// "rig") labels the measured columns.
pub fn table(results: &[RunResult], id: ScenarioId, header: &str, source: &str) -> String {
    let ran = |c| find(results, id, c).is_some();
    let mut out = format!("Scenario {}: {}  [{header}]\n", id.letter(), id.what());
    out.push_str(&format!(
        "{:<14}{:>10}{:>12}{:>9}  |{:>11}{:>14}{:>9}\n",
        "metric",
        format!("LQI {source}"),
        format!("LQ-RVI {source}"),
        "impr.%",
        "LQI paper",
        "LQ-RVI paper",
        "impr.%"
    ));
    for row in rows(results, id) {
        let sim = |c: Controller, v: Option<f64>| if ran(c) { cell(v) } else { "-".into() };
        out.push_str(&format!(
            "{:<14}{:>10}{:>12}{:>9}  |{:>11.2}{:>14.2}{:>9}\n",
            format!("{} [{}]", row.metric.key(), row.metric.unit()),
            sim(Controller::Lqi, row.lqi),
            sim(Controller::LqRvi, row.lqrvi),
            row.sim_improvement().map_or("-".into(), |v| format!("{v:.1}")),
            row.paper.0,
            row.paper.1,
            row.paper_improvement().map_or("-".into(), |v| format!("{v:.1}")),
        ));
    }
    for r in results.iter().filter(|r| r.scenario == id) {
        out.push_str(&notes(r));
    }
    out
}

/// What a run's table and report add below its rows: a partial run's end, a rig run's
/// distance from the model run.
pub fn notes(r: &RunResult) -> String {
    let mut out = String::new();
    if let super::End::Stopped { t, why, .. } = &r.end {
        out.push_str(&format!(
            "{} is PARTIAL: its metrics cover t = 0 to {t:.3} s only ({why})\n",
            super::plot::label(r.controller)
        ));
    }
    if let Some(vs) = r.vs_model.filter(|v| v.n > 0) {
        out.push_str(&format!(
            "{} on the rig against the model run of the same scenario and controller: max |theta_rig - theta_model| \
             = {:.4} rad ({:.2} deg), RMS {:.4} rad ({:.2} deg) over {} rows\n",
            super::plot::label(r.controller),
            vs.max,
            vs.max.to_degrees(),
            vs.rms(),
            vs.rms().to_degrees(),
            vs.n
        ));
    }
    out
}

/// metrics.json: {scenario: {controller: {metric: value}}}, null where not settled, and
/// "config": the record of the run (`config::RunConfig`); a run
/// cut short also has `"partial": true`, `"t_end"` (s) and `"stopped"` (why), and a rig run
/// `theta_vs_model_max` and `theta_vs_model_rms` (rad).
pub fn metrics_json(results: &[RunResult], config: &super::config::RunConfig) -> String {
    use serde_json::{json, Map, Value};
    let mut all: BTreeMap<&str, Value> = BTreeMap::new();
    let mut runs: BTreeMap<&str, BTreeMap<&str, Map<String, Value>>> = BTreeMap::new();
    for r in results {
        let entry = runs.entry(r.scenario.letter()).or_default().entry(r.controller.name()).or_default();
        for metric in metrics_of(r.scenario) {
            entry.insert(metric.key().to_string(), json!(value(&r.metrics, metric)));
        }
        if let super::End::Stopped { t, why, .. } = &r.end {
            entry.insert("partial".into(), json!(true));
            entry.insert("t_end".into(), json!(t));
            entry.insert("stopped".into(), json!(why));
        }
        if let Some(vs) = &r.vs_model {
            entry.insert("theta_vs_model_max".into(), json!(vs.max));
            entry.insert("theta_vs_model_rms".into(), json!(vs.rms()));
        }
    }
    for (scenario, controllers) in runs {
        all.insert(scenario, json!(controllers));
    }
    // The record of the run beside the scenarios (its key sorts after their letters).
    all.insert("config", config.json());
    serde_json::to_string_pretty(&all).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}
