//! What a run writes: the Table 2 style tables, per-scenario CSVs, metrics.json.

use std::collections::BTreeMap;

use serde_json::{json, Map, Value};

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

/// A measured cell of a Table 2 row.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// The value.
    Value(f64),
    /// A settling or recovery that did not happen within the run.
    NotSettled,
    /// A metric this run does not define (its event came after the end), with the reason.
    Undefined(String),
    /// The controller did not run.
    NotRun,
}

impl Cell {
    /// The value, if there is one.
    pub fn value(&self) -> Option<f64> {
        match self {
            Cell::Value(v) => Some(*v),
            _ => None,
        }
    }

    /// As the tables show it: the value, "n/s" (not settled), "-" (not defined, not run).
    pub fn short(&self) -> String {
        match self {
            Cell::Value(v) => format!("{v:.2}"),
            Cell::NotSettled => "n/s".into(),
            Cell::Undefined(_) | Cell::NotRun => "-".into(),
        }
    }
}

/// Whether `c`'s run of `id` had a degraded rig link (its cells are marked "*").
pub fn degraded(results: &[RunResult], id: ScenarioId, c: Controller) -> bool {
    find(results, id, c).and_then(|r| r.link.as_ref()).is_some_and(|l| l.degraded())
}

/// The cell of `metric` in `r` (None: the controller did not run).
pub fn cell(r: Option<&RunResult>, metric: Metric) -> Cell {
    match r {
        None => Cell::NotRun,
        Some(r) => match (r.undefined(metric), value(&r.metrics, metric)) {
            (Some(why), _) => Cell::Undefined(why),
            (None, Some(v)) => Cell::Value(v),
            (None, None) => Cell::NotSettled,
        },
    }
}

/// One Table 2 row: simulated LQI, LQ-RVI, improvement; the article's three beside them.
pub struct Row {
    /// Which metric.
    pub metric: Metric,
    /// Measured LQI.
    pub lqi: Cell,
    /// Measured LQ-RVI.
    pub lqrvi: Cell,
    /// Article LQI and LQ-RVI.
    pub paper: (f64, f64),
}

impl Row {
    /// Measured improvement, %.
    pub fn sim_improvement(&self) -> Option<f64> {
        improvement(self.lqi.value()?, self.lqrvi.value()?)
    }

    /// The article's improvement, %.
    pub fn paper_improvement(&self) -> Option<f64> {
        improvement(self.paper.0, self.paper.1)
    }
}

/// The rows of one scenario.
pub fn rows(results: &[RunResult], id: ScenarioId) -> Vec<Row> {
    metrics_of(id)
        .iter()
        .zip(table2(id))
        .map(|(&metric, paper)| Row {
            metric,
            lqi: cell(find(results, id, Controller::Lqi), metric),
            lqrvi: cell(find(results, id, Controller::LqRvi), metric),
            paper,
        })
        .collect()
}

/// The table of one scenario as text ("n/s": not settled, "-": not run or not defined by
/// the run); `source` ("sim" or "rig") labels the measured columns; `what` is the scenario as
/// its signal source's parameters describe it.
pub fn table(results: &[RunResult], id: ScenarioId, what: &str, source: &str) -> String {
    let mut out = format!("Scenario {}: {what}\n", id.letter());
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
    let mark = |c: Controller, cell: &Cell| {
        if degraded(results, id, c) {
            format!("{}*", cell.short())
        } else {
            cell.short()
        }
    };
    for row in rows(results, id) {
        out.push_str(&format!(
            "{:<14}{:>10}{:>12}{:>9}  |{:>11.2}{:>14.2}{:>9}\n",
            format!("{} [{}]", row.metric.key(), row.metric.unit()),
            mark(Controller::Lqi, &row.lqi),
            mark(Controller::LqRvi, &row.lqrvi),
            row.sim_improvement().map_or("-".into(), |v| format!("{v:.1}")),
            row.paper.0,
            row.paper.1,
            row.paper_improvement().map_or("-".into(), |v| format!("{v:.1}")),
        ));
    }
    for line in undefined_lines(&rows(results, id)) {
        out.push_str(&format!("{line}\n"));
    }
    for r in results.iter().filter(|r| r.scenario == id) {
        out.push_str(&notes(r));
    }
    out
}

/// "M_p and t_rec are not defined: why", one line per reason.
pub fn undefined_lines(rows: &[Row]) -> Vec<String> {
    let mut by_reason: Vec<(String, Vec<&str>)> = Vec::new();
    for row in rows {
        for c in [&row.lqi, &row.lqrvi] {
            if let Cell::Undefined(why) = c {
                match by_reason.iter_mut().find(|(w, _)| w == why) {
                    Some((_, keys)) if !keys.contains(&row.metric.key()) => keys.push(row.metric.key()),
                    Some(_) => {}
                    None => by_reason.push((why.clone(), vec![row.metric.key()])),
                }
            }
        }
    }
    by_reason
        .into_iter()
        .map(|(why, keys)| {
            format!("{} {} not defined: {why}", keys.join(" and "), if keys.len() == 1 { "is" } else { "are" })
        })
        .collect()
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
    if let Some(link) = &r.link {
        let label = super::plot::label(r.controller);
        if link.degraded() {
            out.push_str(&format!(
                "{label}: LINK DEGRADED ({}): its numbers measure the link as much as the controller (*); {}\n",
                link.exceeded.join(", "),
                link.words()
            ));
        } else {
            out.push_str(&format!("{label}: link good ({})\n", link.words()));
        }
    }
    if let Some(stop) = &r.rig_stop {
        out.push_str(&format!(
            "{}: the rig adapter wrote {} (its own record, read back after the run)\n",
            super::plot::label(r.controller),
            stop.words()
        ));
    }
    if let Some(l) = &r.landing {
        out.push_str(&l.words(super::plot::label(r.controller)));
        out.push('\n');
    }
    for (vs, model) in [(r.vs_model, "the linear model"), (r.vs_rig_like, "the rig-like model")] {
        if let Some(vs) = vs.filter(|v| v.n > 0) {
            out.push_str(&format!(
                "{} on the rig against {model} run beside it (same scenario and controller): max |theta_rig - \
                 theta_model| = {:.4} rad ({:.2} deg), RMS {:.4} rad ({:.2} deg) over {} rows\n",
                super::plot::label(r.controller),
                vs.max,
                vs.max.to_degrees(),
                vs.rms(),
                vs.rms().to_degrees(),
                vs.n
            ));
        }
    }
    out
}

/// metrics.json: {scenario: {controller: {metric: value}}}, null where not settled or not
/// defined (then "undefined": {metric: why}), each run's "read_back" (what its FMUs
/// reported), "config": the record of the run (`config::RunConfig`), "claims": the report's
/// explanations with their numbers, "outcome": how the whole command ended; a run
/// cut short also has `"partial": true`, `"t_end"` (s) and `"stopped"` (why), a run that
/// landed its `"landing"` (`landing::Landed::json`), and a rig run
/// `theta_vs_model_max` and `theta_vs_model_rms` (rad; the linear model) and `theta_vs_rig_like_*`.
pub fn metrics_json(
    results: &[RunResult],
    config: &super::config::RunConfig,
    claims: &[crate::claims::Claim],
    outcome: &Value,
) -> String {
    let mut all: BTreeMap<&str, Value> = BTreeMap::new();
    let mut runs: BTreeMap<&str, BTreeMap<&str, Map<String, Value>>> = BTreeMap::new();
    for r in results {
        let entry = runs.entry(r.scenario.letter()).or_default().entry(r.controller.name()).or_default();
        let mut undefined = Map::new();
        for metric in metrics_of(r.scenario) {
            let c = cell(Some(r), metric);
            entry.insert(metric.key().to_string(), json!(c.value()));
            if let Cell::Undefined(why) = c {
                undefined.insert(metric.key().to_string(), json!(why));
            }
        }
        if !undefined.is_empty() {
            entry.insert("undefined".into(), Value::Object(undefined));
        }
        if let Some(rb) = &r.read_back {
            entry.insert("read_back".into(), rb.json());
        }
        if let Some(link) = &r.link {
            entry.insert("link".into(), link.json());
        }
        if let Some(l) = &r.landing {
            entry.insert("landing".into(), l.json());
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
        if let Some(vs) = &r.vs_rig_like {
            entry.insert("theta_vs_rig_like_max".into(), json!(vs.max));
            entry.insert("theta_vs_rig_like_rms".into(), json!(vs.rms()));
        }
    }
    for (scenario, controllers) in runs {
        all.insert(scenario, json!(controllers));
    }
    // The record of the run beside the scenarios (its keys sort after their letters).
    all.insert("config", config.json());
    all.insert("claims", crate::claims::json(claims));
    all.insert("outcome", outcome.clone());
    serde_json::to_string_pretty(&all).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}
