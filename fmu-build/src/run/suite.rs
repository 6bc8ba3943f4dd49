//! Runs the chosen scenarios and controllers and writes every output of `fmu-build run`.

use std::fs;
use std::path::Path;
use std::time::Instant;

use super::config::RunConfig;
use super::console;
use super::record::Recorder;
use super::view::{self, ViewChoice};
use super::{output, plot, report, run_recorded, Archives, End, RunOptions, RunResult};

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

/// Runs every combination, prints the tables, writes CSVs (as the runs go), plots,
/// metrics.json and report.md. A stop request or a failure ends the suite: what was recorded
/// is written with the partial run marked, and the error says what stopped it and when.
pub fn run_suite(opts: &RunOptions, suite: &SuiteOptions, out: &Path) -> Result<(), String> {
    let started = Instant::now();
    super::stop::install()?;
    let archives = Archives::open(opts)?;
    fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let rig = opts.source() == "rig";
    let paced = rig || opts.realtime.is_some();
    let mut view = view::make(suite.view, paced, rig)?;
    let mut results: Vec<RunResult> = Vec::new();
    let total = opts.scenarios.len() * opts.controllers.len();
    let n = super::steps(opts.duration);
    let mut failure: Option<String> = None;
    'runs: for &id in &opts.scenarios {
        for &c in &opts.controllers {
            let label = format!("{} {}", id.letter(), c.name());
            if let (Some(rig), false) = (archives.rig(), results.is_empty()) {
                let mut show = |w: f64, th: f64, rate: f64| view.resting(w, th, rate);
                if let Err(e) = super::rest::wait(rig, opts, suite.rest_timeout, &mut show) {
                    failure = Some(format!("before {label}: {e}"));
                    break 'runs;
                }
            }
            view.run_started(&label, n, results.len(), total);
            let csv = out.join(id.letter()).join(format!("{}.csv", c.name()));
            let mut on_row = |rec: &Recorder| view.row(rec);
            let r = match run_recorded(&archives, opts, id, c, &csv, &mut on_row) {
                Ok(r) => r,
                Err(e) => {
                    failure = Some(format!("{label}: {e}"));
                    break 'runs;
                }
            };
            let (stopped, fault) = match &r.end {
                End::Complete => (None, false),
                End::Stopped { why, requested, .. } => (Some(format!("{label}: {why}")), !requested),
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
    view.close();
    drop(view);
    let simulated = started.elapsed();
    let config = RunConfig::new(opts, &results, archives.identities());
    let header = config.header();
    let ran: Vec<_> = opts.scenarios.iter().copied().filter(|id| results.iter().any(|r| r.scenario == *id)).collect();
    // The files first: the console may be gone (SIGHUP), the files are what count.
    for &id in &ran {
        let runs: Vec<&RunResult> = results.iter().filter(|r| r.scenario == id).collect();
        let title = config.title(id.letter(), id.what());
        plot::plot(&out.join(id.letter()).join("plot.png"), &title, &runs)?;
    }
    let write = |name: &str, text: String| {
        let p = out.join(name);
        fs::write(&p, text).map_err(|e| format!("{}: {e}", p.display()))
    };
    write("metrics.json", output::metrics_json(&results, &config))?;
    let mut md = report::report(&results, &config, &ran);
    md.push_str(&study_link(out));
    write("report.md", md)?;
    for &id in &ran {
        console::out(&output::table(&results, id, &header, opts.source()));
    }
    let runs = results.len();
    console::out(&format!(
        "{runs} {} of {} s at 500 Hz {} in {:.2} s (all outputs written in {:.2} s) -> {}",
        if runs == 1 { "run" } else { "runs" },
        opts.duration,
        if rig { "on the rig" } else { "simulated" },
        simulated.as_secs_f64(),
        started.elapsed().as_secs_f64(),
        out.display()
    ));
    match failure {
        None => Ok(()),
        Some(why) if results.is_empty() => Err(why),
        Some(why) => Err(format!(
            "{why}; every row recorded so far is in {} (the run cut short is marked partial in metrics.json and \
             report.md)",
            out.display()
        )),
    }
}
