//! The summary of a suite, from its runs and its record: the plots, metrics.json and
//! report.md, the console's tables, and the exit status. `fmu-build run` writes it when its
//! runs end, `fmu-build report DIR` from a folder's files alone, with this one code.

use std::fs;
use std::path::Path;

use vtol_fmi::scenario::ScenarioId;

use super::config::RunConfig;
use super::console;
use super::sitting::Ending;
use super::{output, plot, report, why, End, RunResult};

/// The fair study's verdict and a link to it, when `fmu-build study` has written one beside
/// this report (out/study/study.json); else nothing.
fn study_link(out: &Path) -> String {
    let Ok(text) = fs::read_to_string(out.join("study").join("study.json")) else { return String::new() };
    let Ok(doc) = serde_json::from_str::<serde_json::Value>(&text) else { return String::new() };
    let lines = doc["conclusion"].as_array().cloned().unwrap_or_default();
    let verdict = lines
        .iter()
        .filter_map(|l| l["text"].as_str())
        .find(|t| t.starts_with("Verdict") || t.starts_with("No verdict"))
        .unwrap_or("(the study has no verdict)");
    let quick =
        if doc["quick"].as_bool() == Some(true) { " (the quick variant: too few trials to conclude)" } else { "" };
    format!(
        "\n## Does the rate-varying integral help? The fair study{quick}\n\nThe tables above compare the preset \
         gains, as printed. Tuned against tuned ([study/study.md](study/study.md)): {verdict}\n"
    )
}

/// How `fmu-build run` ended when it wrote its outputs: the exit status and what to say.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Exit {
    /// The process's exit status: 0 complete, `stop::STOPPED_EXIT_CODE` stopped by a request,
    /// `stop::DEGRADED_EXIT_CODE` complete on a degraded rig link.
    pub code: u8,
    /// What to say on stderr, if anything.
    pub note: Option<String>,
}

impl Exit {
    /// Complete, nothing to say.
    pub fn ok() -> Exit {
        Exit { code: 0, note: None }
    }

    /// The error a caller that wants a complete run sees (tune's comparison).
    pub fn into_result(self) -> Result<(), String> {
        match (self.code, self.note) {
            (0, _) => Ok(()),
            (_, note) => Err(note.unwrap_or_else(|| "the run did not complete".into())),
        }
    }
}

/// How the command ended, for metrics.json's "outcome" and the report's first line.
fn outcome(ending: &Ending, results: &[RunResult]) -> serde_json::Value {
    let (failure, stopped_by_request) = (ending.failure.as_deref(), ending.requested);
    let partial: Vec<String> = results
        .iter()
        .filter(|r| r.end != End::Complete)
        .map(|r| format!("{}/{}", r.scenario.letter(), r.controller.name()))
        .collect();
    let status = match (failure, stopped_by_request) {
        (None, _) => "complete",
        (Some(_), true) => "stopped",
        (Some(_), false) => "failed",
    };
    let by = if stopped_by_request { ending.by.as_deref() } else { None };
    let rig_stops: serde_json::Map<String, serde_json::Value> = results
        .iter()
        .filter_map(|r| {
            let s = r.rig_stop?;
            let key = format!("{}/{}", r.scenario.letter(), r.controller.name());
            Some((
                key,
                serde_json::json!({"stop_frames": s.stop, "estop_frames": s.estop, "stop_verified": s.verified}),
            ))
        })
        .collect();
    let degraded: Vec<String> = results
        .iter()
        .filter(|r| r.link.as_ref().is_some_and(|l| l.degraded()))
        .map(|r| format!("{}/{}", r.scenario.letter(), r.controller.name()))
        .collect();
    serde_json::json!({
        "status": status, "error": failure, "by": by, "runs": results.len(), "partial": partial,
        "rig_stop_frames": rig_stops, "link_degraded": degraded,
    })
}

/// Each scenario of `order` that ran, as its signal source's parameters describe it.
pub fn scenarios(order: &[ScenarioId], results: &[RunResult]) -> Vec<(ScenarioId, String)> {
    order
        .iter()
        .filter_map(|id| {
            let r = results.iter().find(|r| r.scenario == *id)?;
            let what = r.read_back.as_ref().map_or_else(|| id.what().to_string(), |rb| why::describe(*id, &rb.signals));
            Some((*id, what))
        })
        .collect()
}

/// Writes the plots, metrics.json and report.md of `results` into `dir` (a staging folder of
/// `out`, where a study beside them is looked for).
pub fn write(
    dir: &Path,
    out: &Path,
    results: &[RunResult],
    config: &RunConfig,
    order: &[ScenarioId],
    ending: &Ending,
) -> Result<(), String> {
    let scenarios = scenarios(order, results);
    for (id, what) in &scenarios {
        let runs: Vec<&RunResult> = results.iter().filter(|r| r.scenario == *id).collect();
        let title = config.title(id.letter(), what);
        let folder = dir.join(id.letter());
        fs::create_dir_all(&folder).map_err(|e| format!("{}: {e}", folder.display()))?;
        plot::plot(&folder.join("plot.png"), &title, &runs)?;
    }
    let claims = why::claims(config, results)?;
    let outcome = outcome(ending, results);
    let put = |name: &str, text: &str| {
        let p = dir.join(name);
        fs::write(&p, text).map_err(|e| format!("{}: {e}", p.display()))
    };
    put("metrics.json", &output::metrics_json(results, config, &claims, &outcome))?;
    let status = if ending.requested { "STOPPED" } else { "FAILED" };
    let mut md = report::report(results, config, &scenarios, &claims, ending.failure.as_deref().map(|f| (status, f)));
    md.push_str(&study_link(out));
    put("report.md", &md)
}

/// The console's header and tables.
pub fn print(results: &[RunResult], config: &RunConfig, order: &[ScenarioId], source: &str) {
    console::out(&format!("Run: {}", config.header()));
    console::out(&report::compares(config));
    for (id, what) in scenarios(order, results) {
        console::out("");
        console::out(output::table(results, id, &what, source).trim_end_matches('\n'));
    }
}

/// The exit of a suite whose outputs are in `out`.
pub fn exit(results: &[RunResult], ending: &Ending, out: &Path) -> Result<Exit, String> {
    let partial = results.iter().any(|r| r.end != End::Complete);
    let kept = match (partial, ending.requested) {
        (true, _) => " (the run cut short is marked partial in metrics.json and report.md)",
        (false, true) => " (no run was cut short; report.md and metrics.json say what ended the command)",
        (false, false) => " (report.md and metrics.json say what ended the command)",
    };
    let degraded: Vec<String> = results
        .iter()
        .filter(|r| r.link.as_ref().is_some_and(|l| l.degraded()))
        .map(|r| format!("{} {}", r.scenario.letter(), r.controller.name()))
        .collect();
    match &ending.failure {
        None if !degraded.is_empty() => Ok(Exit {
            code: super::stop::DEGRADED_EXIT_CODE as u8,
            note: Some(format!(
                "every run completed, but the rig link was degraded in {} (marked * in the tables; the figures are \
                 in report.md and metrics.json's \"link\"): check the cable, the USB hub and the machine's load, and \
                 run again",
                degraded.join(", ")
            )),
        }),
        None => Ok(Exit::ok()),
        Some(why) if ending.requested => Ok(Exit {
            code: super::stop::STOPPED_EXIT_CODE as u8,
            note: Some(format!("{why}; every row recorded so far is in {}{kept}", out.display())),
        }),
        Some(why) => Err(format!("{why}; every row recorded so far is in {}{kept}", out.display())),
    }
}
