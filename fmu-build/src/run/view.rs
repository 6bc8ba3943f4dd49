//! What the user sees while `fmu-build run` runs: a progress bar for runs as fast as the
//! machine goes; for runs paced in real time (the rig, or the model with --realtime) the
//! live view (`live`, a terminal UI) or, where stderr is not a terminal, one status line a
//! second on stderr.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use super::record::Recorder;

/// The state of a run as the views show it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Opening the port, handshaking, capturing the zero, arming (the rig), or initialising.
    Starting,
    /// Stepping.
    Running,
    /// The reference ramping to 0 after the experiment, the motors still on.
    Landing,
    /// Waiting for the arm to come to rest between two rig runs.
    Resting,
    /// Stopped (done, or by a stop request).
    Stopped,
    /// Stopped by a fault (the rig's, the link's, a failed step).
    Fault,
}

impl Phase {
    /// The word shown.
    pub fn word(self, rig: bool) -> &'static str {
        match (self, rig) {
            (Phase::Starting, true) => "arming",
            (Phase::Starting, false) => "starting",
            (Phase::Running, true) => "armed",
            (Phase::Running, false) => "running",
            (Phase::Landing, _) => "landing",
            (Phase::Resting, _) => "waiting for rest",
            (Phase::Stopped, _) => "stopped",
            (Phase::Fault, _) => "FAULT",
        }
    }
}

/// A view of the suite's runs.
pub trait View {
    /// A run starts: `label` ("A lqi"), `n` steps, `index` of `total` runs.
    fn run_started(&mut self, label: &str, n: usize, index: usize, total: usize);
    /// The run's latest row is in the recorder.
    fn row(&mut self, rec: &Recorder);
    /// Waiting for the arm to come to rest: seconds waited, angle and rate.
    fn resting(&mut self, waited: f64, theta: f64, rate: f64);
    /// The run ended; `why` when it was cut short, `fault` when by a failure.
    fn run_ended(&mut self, why: Option<&str>, fault: bool);
    /// The suite is over: the view gives the terminal back.
    fn close(&mut self);
}

/// How the suite shows itself, from `--view` and the terminal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ViewChoice {
    /// The live view for runs paced in real time when stdout and stdin are a terminal, status
    /// lines on stderr when not; a progress bar for runs as fast as the machine goes.
    Auto,
    /// The terminal UI (needs a terminal).
    Live,
    /// One status line a second on stderr.
    Lines,
    /// A progress bar.
    Bar,
}

/// The view for a suite (`paced`: real-time runs; `rig`: the plant is the rig).
pub fn make(choice: ViewChoice, paced: bool, rig: bool) -> Result<Box<dyn View>, String> {
    let terminal = std::io::stdout().is_terminal() && std::io::stdin().is_terminal();
    match choice {
        ViewChoice::Live => {
            if !terminal {
                return Err("--view live needs a terminal on stdin and stdout".into());
            }
            Ok(Box::new(super::live::Live::start(rig)?))
        }
        ViewChoice::Lines => Ok(Box::new(Lines::new(rig))),
        ViewChoice::Bar => Ok(Box::new(Bar::new())),
        ViewChoice::Auto if paced && terminal => Ok(Box::new(super::live::Live::start(rig)?)),
        ViewChoice::Auto if paced => Ok(Box::new(Lines::new(rig))),
        ViewChoice::Auto => Ok(Box::new(Bar::new())),
    }
}

/// indicatif's bar over the runs.
struct Bar {
    bar: Option<indicatif::ProgressBar>,
}

impl Bar {
    fn new() -> Bar {
        Bar { bar: None }
    }
}

impl View for Bar {
    fn run_started(&mut self, label: &str, _n: usize, index: usize, total: usize) {
        let bar = self.bar.get_or_insert_with(|| {
            let b = indicatif::ProgressBar::new(total as u64);
            b.set_style(
                indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} {msg}")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b
        });
        bar.set_position(index as u64);
        bar.set_message(label.to_string());
    }
    fn row(&mut self, _rec: &Recorder) {}
    fn resting(&mut self, _waited: f64, _theta: f64, _rate: f64) {}
    fn run_ended(&mut self, _why: Option<&str>, _fault: bool) {
        if let Some(b) = &self.bar {
            b.inc(1);
        }
    }
    fn close(&mut self) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
    }
}

/// The index of a column of the recorder's rows.
pub fn column(rec: &Recorder, name: &str) -> Option<usize> {
    rec.plot.trace.columns.iter().position(|c| *c == name)
}

/// One line a second on stderr.
struct Lines {
    rig: bool,
    label: String,
    n: usize,
    last: Instant,
}

impl Lines {
    fn new(rig: bool) -> Lines {
        Lines { rig, label: String::new(), n: 0, last: Instant::now() - Duration::from_secs(2) }
    }
}

/// The status line of a run at its latest row.
pub fn status_line(rec: &Recorder, label: &str, n: usize, rig: bool) -> String {
    let at = |name: &str| column(rec, name).and_then(|i| rec.latest.get(i).copied()).unwrap_or(f64::NAN);
    let t = at("t");
    let (phase, end) = match rec.landing_until {
        Some(end) => (Phase::Landing, end),
        None => (Phase::Running, n as f64 * super::STEP),
    };
    let remaining = (end - t).max(0.0);
    // A landing ends once the arm has been held at rest: its end is the longest wait's.
    let at_most = if phase == Phase::Landing { " at most" } else { "" };
    let mut line = format!(
        "{label}: {} t = {t:.1} s ({remaining:.1} s left{at_most}) theta_ref {:.1} deg theta {:.1} deg u {:.2} V eps {:.3}",
        phase.word(rig),
        at("theta_ref").to_degrees(),
        at("theta").to_degrees(),
        at("u"),
        at("eps")
    );
    if rig {
        line.push_str(&format!(
            " | lateness {:.2} ms, late {} stale {} lost {} rx_err {} age {:.1} ms",
            at("lateness") * 1e3,
            at("late_steps"),
            at("stale_steps"),
            at("lost_telemetry"),
            at("rig_rx_errors"),
            at("sample_age") * 1e3
        ));
    }
    line
}

impl View for Lines {
    fn run_started(&mut self, label: &str, n: usize, index: usize, total: usize) {
        self.label = label.to_string();
        self.n = n;
        super::console::err(&format!("run {} of {total}: {label}: {}", index + 1, Phase::Starting.word(self.rig)));
    }
    fn row(&mut self, rec: &Recorder) {
        if self.last.elapsed() >= Duration::from_secs(1) {
            self.last = Instant::now();
            super::console::err(&status_line(rec, &self.label, self.n, self.rig));
        }
    }
    fn resting(&mut self, waited: f64, theta: f64, rate: f64) {
        if self.last.elapsed() >= Duration::from_secs(1) {
            self.last = Instant::now();
            super::console::err(&format!(
                "waiting for the arm to come to rest ({waited:.0} s): theta {:.2} deg, rate {:.2} deg/s",
                theta.to_degrees(),
                rate.to_degrees()
            ));
        }
    }
    fn run_ended(&mut self, why: Option<&str>, fault: bool) {
        match why {
            Some(w) if fault => super::console::err(&format!("{}: FAULT: {w}", self.label)),
            Some(w) => super::console::err(&format!("{}: stopped: {w}", self.label)),
            None => super::console::err(&format!("{}: done", self.label)),
        }
    }
    fn close(&mut self) {}
}
