//! What a run writes: the Table 2 style tables, per-scenario CSVs, metrics.json.

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;

use vtol_fmi::metrics::Metrics;
use vtol_fmi::scenario::ScenarioId;

use super::article::{improvement, metrics_of, table2, Metric};
use super::cosim::COLUMNS;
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
    out
}

/// Writes `<dir>/<controller>.csv` with every recorded signal.
pub fn write_csv(dir: &Path, result: &RunResult) -> Result<(), String> {
    fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let path = dir.join(format!("{}.csv", result.controller.name()));
    let err = |e: csv::Error| format!("{}: {e}", path.display());
    let mut w = csv::Writer::from_path(&path).map_err(err)?;
    w.write_record(COLUMNS).map_err(err)?;
    for row in &result.trace.rows {
        w.write_record(row.iter().map(|v| format!("{v}"))).map_err(err)?;
    }
    w.flush().map_err(|e| format!("{}: {e}", path.display()))
}

/// metrics.json: {scenario: {controller: {metric: value}}}, null where not settled.
pub fn metrics_json(results: &[RunResult]) -> String {
    let mut all: BTreeMap<&str, BTreeMap<&str, BTreeMap<&str, Option<f64>>>> = BTreeMap::new();
    for r in results {
        let entry = all.entry(r.scenario.letter()).or_default().entry(r.controller.name()).or_default();
        for metric in metrics_of(r.scenario) {
            entry.insert(metric.key(), value(&r.metrics, metric));
        }
    }
    serde_json::to_string_pretty(&all).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}
