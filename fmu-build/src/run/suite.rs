//! Runs the chosen scenarios and controllers and writes every output of `fmu-build run`.

use std::path::Path;
use std::time::Instant;

use super::config::RunConfig;
use super::console;
use super::outdir::{self, Staging};
use super::record::Recorder;
use super::sitting::{self, Ending};
use super::summary::{self, Exit};
use super::view::{self, ViewChoice};
use super::{run_recorded, Archives, End, RunOptions, RunResult};

/// How the suite runs: the view, the wait for rest between rig runs.
pub struct SuiteOptions {
    /// What the user sees.
    pub view: ViewChoice,
    /// Longest wait for the arm to come to rest between two rig runs, s.
    pub rest_timeout: f64,
    /// Add the runs to the rig sitting already in the folder (`--continue`).
    pub continue_sitting: bool,
}

impl SuiteOptions {
    /// A progress bar, the default rest timeout (the tuner's comparison runs).
    pub fn quiet() -> SuiteOptions {
        SuiteOptions { view: ViewChoice::Bar, rest_timeout: 60.0, continue_sitting: false }
    }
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
    if suite.continue_sitting {
        sitting::save_continued(staging.dir(), out, opts, &archives.identities(), None)?;
    } else {
        sitting::save_suite(staging.dir(), opts, &archives.identities(), None)?;
    }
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
            // Between two rig runs, and before the first of a continued sitting (its last run
            // may have just ended), the arm must come to rest for the next zero capture.
            let first = results.is_empty() && !suite.continue_sitting;
            if let (Some(rig), false) = (archives.rig(), first) {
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
            // A landing cut short (a stop request, a fault) ends the suite too; the
            // experiment's rows and metrics are whole.
            let (stopped, fault) = match (stopped, r.landing.as_ref().and_then(|l| l.cut.as_ref())) {
                (None, Some((why, by_request))) => {
                    requested = *by_request;
                    (Some(format!("{label}: the landing: {why}")), !by_request)
                }
                (stopped, _) => (stopped, fault),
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
    // Every instance is freed: a second stop request has nothing left to stop, and the
    // sitting's port is closed.
    super::stop::set_phase(super::stop::Phase::Writing);
    super::rig_hooks::keep_port_open(false);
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
    let ending = Ending { failure, requested, by: super::stop::requested().map(|r| r.word().to_string()) };
    if suite.continue_sitting {
        // The new runs join the sitting's; the summary covers them all.
        sitting::save_continued(staging.dir(), out, opts, &archives.identities(), Some(&ending))?;
        staging.commit_keeping()?;
        super::stop::rows_in(None);
        return super::rebuild::summarise(out);
    }
    let config = RunConfig::new(opts, &results, archives.identities());
    // The files first: the console may be gone (SIGHUP), the files are what count.
    sitting::save_suite(staging.dir(), opts, &archives.identities(), Some(&ending))?;
    summary::write(staging.dir(), out, &results, &config, &opts.scenarios, &ending)?;
    staging.commit()?;
    super::stop::rows_in(None);
    summary::print(&results, &config, &opts.scenarios, opts.source());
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
    summary::exit(&results, &ending, out)
}
