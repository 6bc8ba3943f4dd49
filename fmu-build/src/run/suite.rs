//! Runs the chosen scenarios and controllers and writes every output of `fmu-build run`.

use std::fs;
use std::path::Path;
use std::time::Instant;

use vtol_fmi::scenario::ScenarioId;

use super::config::RunConfig;
use super::console;
use super::outdir::{self, Staging};
use super::record::Recorder;
use super::view::{self, ViewChoice};
use super::{output, plot, report, run_recorded, why, Archives, End, RunOptions, RunResult};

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

/// How the suite runs: the view, the wait for rest between rig runs.
pub struct SuiteOptions {
    /// What the user sees.
    pub view: ViewChoice,
    /// Longest wait for the arm to come to rest between two rig runs, s.
    pub rest_timeout: f64,
}

impl SuiteOptions {
    /// A progress bar, the default rest timeout (the tuner's comparison runs).
    pub fn quiet() -> SuiteOptions {
        SuiteOptions { view: ViewChoice::Bar, rest_timeout: 60.0 }
    }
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
fn outcome(failure: Option<&str>, results: &[RunResult], stopped_by_request: bool) -> serde_json::Value {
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
    let by = if stopped_by_request { super::stop::requested().map(|r| r.word()) } else { None };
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

/// Runs every combination, prints the tables, writes CSVs (as the runs go), plots,
/// metrics.json and report.md, all through a staging folder committed at the end
/// (`outdir`). A stop request or a failure ends the suite: what was recorded is committed
/// with the outcome said first in report.md and metrics.json and the partial run marked; a
/// suite that recorded nothing leaves `out` as it was.
pub fn run_suite(opts: &RunOptions, suite: &SuiteOptions, out: &Path) -> Result<Exit, String> {
    let started = Instant::now();
    super::stop::install()?;
    let archives = Archives::open(opts)?;
    if let Some(rig) = archives.rig() {
        super::rig_hooks::install(rig);
    }
    let staging = Staging::create(out)?;
    super::stop::rows_in(Some(staging.dir().to_path_buf()));
    for dir in outdir::leftovers(out) {
        console::err(&format!(
            "fmu-build: note: {} holds the rows of an earlier run that never finished (kept as it is)",
            dir.display()
        ));
    }
    let rig = opts.source() == "rig";
    let paced = rig || opts.realtime.is_some();
    let mut view = view::make(suite.view, paced, rig)?;
    let mut results: Vec<RunResult> = Vec::new();
    let total = opts.scenarios.len() * opts.controllers.len();
    let n = super::steps(opts.duration);
    let mut failure: Option<String> = None;
    let mut requested = false;
    super::stop::set_phase(super::stop::Phase::Live);
    'runs: for &id in &opts.scenarios {
        for &c in &opts.controllers {
            let label = format!("{} {}", id.letter(), c.name());
            if let (Some(rig), false) = (archives.rig(), results.is_empty()) {
                let mut show = |w: f64, th: f64, rate: f64| view.resting(w, th, rate);
                if let Err(e) = super::rest::wait(rig, opts, suite.rest_timeout, &mut show) {
                    failure = Some(format!("before {label}: {e}"));
                    requested = super::stop::requested().is_some();
                    break 'runs;
                }
            }
            view.run_started(&label, n, results.len(), total);
            let mut on_row = |rec: &Recorder| view.row(rec);
            let r = match run_recorded(&archives, opts, id, c, staging.dir(), &mut on_row) {
                Ok(r) => r,
                Err(e) => {
                    failure = Some(format!("{label}: {e}"));
                    break 'runs;
                }
            };
            let (stopped, fault) = match &r.end {
                End::Complete => (None, false),
                End::Stopped { why, requested: by_request, .. } => {
                    requested = *by_request;
                    (Some(format!("{label}: {why}")), !by_request)
                }
            };
            view.run_ended(stopped.as_deref(), fault);
            // A run that recorded nothing (its initialisation failed) has no metrics to show.
            if !r.trace.is_empty() {
                results.push(r);
            }
            if stopped.is_some() {
                failure = stopped;
                break 'runs;
            }
        }
    }
    // Every instance is freed: a second stop request has nothing left to stop.
    super::stop::set_phase(super::stop::Phase::Writing);
    view.close();
    drop(view);
    let simulated = started.elapsed();
    if results.is_empty() {
        staging.abandon()?;
        super::stop::rows_in(None);
        let why = failure.unwrap_or_else(|| "no run recorded a row".into());
        let note = format!("{why}; nothing was recorded, and {} is as it was", out.display());
        return if requested {
            Ok(Exit { code: super::stop::STOPPED_EXIT_CODE as u8, note: Some(note) })
        } else {
            Err(note)
        };
    }
    let config = RunConfig::new(opts, &results, archives.identities());
    let header = config.header();
    // Each scenario as its signal source's parameters describe it.
    let scenarios: Vec<(ScenarioId, String)> = opts
        .scenarios
        .iter()
        .filter_map(|id| {
            let r = results.iter().find(|r| r.scenario == *id)?;
            let what = r.read_back.as_ref().map_or_else(|| id.what().to_string(), |rb| why::describe(*id, &rb.signals));
            Some((*id, what))
        })
        .collect();
    // The files first: the console may be gone (SIGHUP), the files are what count.
    for (id, what) in &scenarios {
        let runs: Vec<&RunResult> = results.iter().filter(|r| r.scenario == *id).collect();
        let title = config.title(id.letter(), what);
        plot::plot(&staging.dir().join(id.letter()).join("plot.png"), &title, &runs)?;
    }
    let claims = why::claims(&config, &results)?;
    let outcome = outcome(failure.as_deref(), &results, requested);
    staging.write("metrics.json", &output::metrics_json(&results, &config, &claims, &outcome))?;
    let status = if requested { "STOPPED" } else { "FAILED" };
    let mut md = report::report(&results, &config, &scenarios, &claims, failure.as_deref().map(|f| (status, f)));
    md.push_str(&study_link(out));
    staging.write("report.md", &md)?;
    staging.commit()?;
    super::stop::rows_in(None);
    console::out(&format!("Run: {header}"));
    console::out(&report::compares(&config));
    for (id, what) in &scenarios {
        console::out("");
        console::out(output::table(&results, *id, what, opts.source()).trim_end_matches('\n'));
    }
    let runs = results.len();
    console::out(&format!(
        "\n{runs} {} of {} s at 500 Hz {} in {:.2} s (all outputs written in {:.2} s) -> {}",
        if runs == 1 { "run" } else { "runs" },
        crate::claims::g(opts.duration, 9),
        if rig { "on the rig" } else { "simulated" },
        simulated.as_secs_f64(),
        started.elapsed().as_secs_f64(),
        out.display()
    ));
    let partial = results.iter().any(|r| r.end != End::Complete);
    let kept = match (partial, requested) {
        (true, _) => " (the run cut short is marked partial in metrics.json and report.md)",
        (false, true) => " (no run was cut short; report.md and metrics.json say what ended the command)",
        (false, false) => " (report.md and metrics.json say what ended the command)",
    };
    let degraded: Vec<String> = results
        .iter()
        .filter(|r| r.link.as_ref().is_some_and(|l| l.degraded()))
        .map(|r| format!("{} {}", r.scenario.letter(), r.controller.name()))
        .collect();
    match failure {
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
        Some(why) if requested => Ok(Exit {
            code: super::stop::STOPPED_EXIT_CODE as u8,
            note: Some(format!("{why}; every row recorded so far is in {}{kept}", out.display())),
        }),
        Some(why) => Err(format!("{why}; every row recorded so far is in {}{kept}", out.display())),
    }
}
