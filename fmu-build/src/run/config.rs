//! The one record of what a run of `fmu-build run` was: the options that chose it (preset,
//! plant FMU and model, master, FMI version, duration, every override with its origin) and,
//! for every run that initialised, what the FMUs reported they would run (`readback`): the
//! controller and its reading, the scenario, the gain source and gains, the plant's
//! parameters. The console header, metrics.json, report.md, the CSV names and the plots say
//! what they say from it, the labels from the read-back values, so no output can name
//! something other than what the FMUs did.

use serde_json::{json, Value};
use vtol_fmi::scenario::ScenarioId;

use super::cosim::Master;
use super::overrides::{Origin, Override, Target};
use super::presets::{Controller, PlantModel, Preset, RviForm};
use super::readback::ReadBack;
use super::{RunOptions, RunResult};

/// The gains a controller reported after its initialisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// gain_th, gain_thd, gain_thdd, gain_eps.
    pub k: [f64; 4],
    /// The Riccati residual (0 for explicit gains).
    pub residual: f64,
}

/// Where a run's tuned parameters came from (`--controller-params`).
#[derive(Debug, Clone, PartialEq)]
pub struct TunedFrom {
    /// The file.
    pub path: String,
    /// The command that wrote it ("tune", or "study" for a tuned pair).
    pub by: &'static str,
    /// Its "tuned_on" record (plant model, reading, master, trial, overrides).
    pub tuned_on: Value,
    /// Whether it holds a tuned LQI too (a study's pair, or `tune --fair`'s).
    pub lqi_tuned: bool,
    /// The LQ-RVI parameters its search varied.
    pub searched: Vec<String>,
}

/// One run that initialised: what the FMUs reported.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRecord {
    /// The scenario the signal source reported.
    pub scenario: ScenarioId,
    /// The law the controller reported.
    pub controller: Controller,
    /// Every parameter, as reported.
    pub read_back: ReadBack,
    /// The gains it reported after initialisation.
    pub gains: Option<Gains>,
}

/// The record.
#[derive(Debug, Clone)]
pub struct RunConfig {
    /// Plant strength and the preset's gains.
    pub preset: Preset,
    /// The plant FMU's file name.
    pub plant_fmu: String,
    /// The plant is the rig (RigAdapter), not the model.
    pub rig: bool,
    /// The model's options (the rig has none).
    pub plant_model: PlantModel,
    /// The master that ran (the rig-like plant always runs Jacobi).
    pub master: Master,
    /// "FMI 2.0" or "FMI 3.0".
    pub fmi: &'static str,
    /// Length of each run, s.
    pub duration: f64,
    /// Every start value beyond the presets, with its origin.
    pub overrides: Vec<Override>,
    /// The runs that initialised, in the order they ran.
    pub runs: Vec<RunRecord>,
    /// The controllers asked for (a run that never initialised reports nothing).
    pub asked: Vec<Controller>,
    /// (modelIdentifier, GUID or instantiationToken) of every FMU loaded.
    pub fmus: Vec<(String, String)>,
    /// Paced to the wall clock at this factor (the rig always is).
    pub realtime: Option<f64>,
    /// The settings that did nothing, each with the reason (also warned about on stderr).
    pub ignored: Vec<String>,
    /// The tuned parameters' file, if any.
    pub tuned: Option<TunedFrom>,
}

/// The project's version, as the FMUs carry it.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// The table's name of a law ("LQI", "LQ-RVI").
pub fn label(c: Controller) -> &'static str {
    super::plot::label(c)
}

impl RunConfig {
    /// The record of `opts` after `results` ran with the FMUs `fmus`.
    pub fn new(opts: &RunOptions, results: &[RunResult], fmus: Vec<(String, String)>) -> RunConfig {
        let runs = results
            .iter()
            .filter_map(|r| {
                r.read_back.as_ref().map(|rb| RunRecord {
                    scenario: r.scenario,
                    controller: r.controller,
                    read_back: rb.clone(),
                    gains: r.gains,
                })
            })
            .collect();
        RunConfig {
            preset: opts.preset,
            plant_fmu: opts.plant_fmu.file_name().map_or("?".into(), |f| f.to_string_lossy().into_owned()),
            rig: opts.source() == "rig",
            plant_model: opts.plant_model,
            master: opts.plant_model.master(opts.master),
            fmi: opts.fmi.label(),
            duration: opts.duration,
            overrides: opts.overrides.clone(),
            runs,
            asked: opts.controllers.clone(),
            fmus,
            realtime: opts.realtime,
            ignored: opts.ignored.clone(),
            tuned: opts.tuned.clone(),
        }
    }

    /// The first run of `c` (its read-back parameters hold for every scenario).
    pub fn run_of(&self, c: Controller) -> Option<&RunRecord> {
        self.runs.iter().find(|r| r.controller == c)
    }

    /// Whether `c` ran (as the controller reported its law).
    pub fn ran(&self, c: Controller) -> bool {
        self.run_of(c).is_some()
    }

    /// The laws that ran, in the order they first ran.
    pub fn controllers(&self) -> Vec<Controller> {
        let mut out: Vec<Controller> = Vec::new();
        for r in &self.runs {
            if !out.contains(&r.controller) {
                out.push(r.controller);
            }
        }
        out
    }

    /// The reading of Eq. 37 the LQ-RVI reported, if it ran.
    pub fn reading(&self) -> Option<RviForm> {
        self.run_of(Controller::LqRvi)?.read_back.controller.item("rvi_form")?.parse().ok()
    }

    /// The user's plant overrides.
    fn plant_overrides(&self) -> Vec<String> {
        self.overrides.iter().filter(|o| o.is_plant()).map(Override::short).collect()
    }

    /// The plant in words: "the rig (RigAdapter.fmu)", "the linear model (AeroPendulum.fmu)",
    /// with the user's plant overrides, which change what the model is.
    pub fn plant(&self) -> String {
        let base = if self.rig {
            format!("the rig ({})", self.plant_fmu)
        } else {
            format!("the {} model ({})", self.plant_model.name(), self.plant_fmu)
        };
        let changed = self.plant_overrides();
        if changed.is_empty() {
            base
        } else {
            format!("{base} with {}", changed.join(", "))
        }
    }

    /// The plant, short (a plot's title).
    fn plant_short(&self) -> String {
        let base = if self.rig { "the rig".to_string() } else { format!("{} model", self.plant_model.name()) };
        let changed = self.plant_overrides();
        if changed.is_empty() {
            base
        } else {
            format!("{base}, {}", changed.join(", "))
        }
    }

    /// The master's name as the command line spells it.
    pub fn master_name(&self) -> &'static str {
        self.master.name()
    }

    /// Where `c`'s gains came from, in words, from what it reported: the preset's published
    /// gains, explicit others, or the Riccati design (from tuned Q and R when a tuning set them).
    pub fn gain_source(&self, c: Controller) -> String {
        let Some(run) = self.run_of(c) else { return "not reported (it did not initialise)".into() };
        let rb = &run.read_back.controller;
        match rb.item("gain_source") {
            Some("explicit") => {
                let k = ["k_th", "k_thd", "k_thdd", "k_eps"].map(|n| rb.num(n).unwrap_or(f64::NAN));
                if k == self.preset.gains() {
                    format!("the {} preset's (sign-corrected published)", self.preset.name())
                } else {
                    "explicit, not the preset's".into()
                }
            }
            Some("riccati") => {
                let tuned = self.overrides.iter().any(|o| {
                    o.origin == Origin::Tuned
                        && matches!((o.target, c), (Target::Lqi, Controller::Lqi) | (Target::LqRvi, Controller::LqRvi))
                });
                if tuned {
                    "Riccati design from tuned Q and R".into()
                } else {
                    "Riccati design".into()
                }
            }
            other => format!("{other:?}"),
        }
    }

    /// The gains of every law that ran, in words: one phrase when they agree.
    pub fn gain_words(&self) -> String {
        let laws = self.controllers();
        let words: Vec<(Controller, String)> = laws.iter().map(|&c| (c, self.gain_source(c))).collect();
        match words.as_slice() {
            [] => "none reported".into(),
            [(_, w)] => w.clone(),
            [(_, a), rest @ ..] if rest.iter().all(|(_, w)| w == a) => a.clone(),
            _ => words.iter().map(|(c, w)| format!("{} {w}", label(*c))).collect::<Vec<_>>().join(", "),
        }
    }

    /// The reading in words for the header: "reading increment", or "LQI only".
    fn reading_words(&self) -> String {
        match (self.reading(), self.ran(Controller::Lqi)) {
            (Some(r), _) => format!("reading {}", r.name()),
            (None, true) => "LQI only".into(),
            (None, false) => "no controller initialised".into(),
        }
    }

    /// One line for the console and the report's "Run:" (overrides once, numbers short).
    pub fn header(&self) -> String {
        let mut h = format!(
            "preset {}, plant {}, master {}, {}, {}, {} s per run",
            self.preset.name(),
            self.plant(),
            self.master_name(),
            self.reading_words(),
            self.fmi,
            crate::claims::g(self.duration, 9)
        );
        if let Some(f) = self.realtime {
            h.push_str(&format!(", paced at {f}x real time"));
        }
        h.push_str(&format!(", gains: {}", self.gain_words()));
        let others: Vec<String> = self.overrides.iter().filter(|o| !o.is_plant()).map(Override::short).collect();
        if !others.is_empty() {
            h.push_str(&format!(", overrides: {}", others.join(" ")));
        }
        h
    }

    /// The gains in use, per controller, as the controllers reported them.
    pub fn gain_lines(&self) -> Vec<String> {
        let mut laws = self.controllers();
        for c in &self.asked {
            if !laws.contains(c) {
                laws.push(*c);
            }
        }
        laws.iter()
            .map(|&c| match self.run_of(c).and_then(|r| r.gains) {
                Some(g) => format!(
                    "{}: k_th {:.6}, k_thd {:.6}, k_thdd {:.6}, k_eps {:.6} (Riccati residual {:.1e})",
                    label(c),
                    g.k[0],
                    g.k[1],
                    g.k[2],
                    g.k[3],
                    g.residual
                ),
                None => format!("{}: not reported (the run did not initialise)", label(c)),
            })
            .collect()
    }

    /// A plot's title (scenario, plant, master, reading, gains) and subtitle (what the
    /// scenario is, preset, FMI, the controllers' overrides), each to be wrapped to fit.
    pub fn title(&self, letter: &str, what: &str) -> (String, String) {
        let reading = self.reading().map_or(String::new(), |r| format!(" | {}", r.name()));
        let gains = self.gain_words();
        let gains = if gains.starts_with("the ") { "preset gains".to_string() } else { gains };
        let title = format!("Scenario {letter} | {} | {}{reading} | {gains}", self.plant_short(), self.master_name());
        let mut sub = format!("{what}; preset {}, {}", self.preset.name(), self.fmi);
        let others: Vec<String> = self.overrides.iter().filter(|o| !o.is_plant()).map(Override::short).collect();
        if !others.is_empty() {
            sub.push_str(&format!("; {}", others.join(" ")));
        }
        (title, sub)
    }

    /// Why this run's metrics are not graded against the article's Table 2 (empty: they are).
    /// The article's runs are 60 s on its plant with its gains; a run of other length, a
    /// changed plant or signal, the rig-like model (our values), other gains or a changed
    /// law is shown beside Table 2 but not judged against it.
    pub fn not_the_article(&self) -> Vec<String> {
        let mut why = Vec::new();
        if self.duration != super::DURATION {
            why.push(format!(
                "its runs are {} s long, the article's {} s",
                crate::claims::g(self.duration, 9),
                super::DURATION
            ));
        }
        if !self.rig && self.plant_model != PlantModel::Linear {
            why.push(format!(
                "the plant is the {} model (SPEC.md section 3's values, not the article's)",
                self.plant_model.name()
            ));
        }
        let changed = |t: Target| -> Vec<String> {
            self.overrides.iter().filter(|o| o.target == t && o.origin == Origin::User).map(Override::short).collect()
        };
        let plant = changed(Target::Plant);
        if !plant.is_empty() {
            why.push(format!("the plant is changed ({})", plant.join(", ")));
        }
        let signals = changed(Target::Signals);
        if !signals.is_empty() {
            why.push(format!("the scenario signals are changed ({})", signals.join(", ")));
        }
        let controller = changed(Target::Controller);
        if !controller.is_empty() {
            why.push(format!("the controllers are changed ({})", controller.join(", ")));
        }
        for c in self.controllers() {
            let w = self.gain_source(c);
            if !w.starts_with("the ") {
                why.push(format!("the {}'s gains are not the published ones ({w})", label(c)));
            }
        }
        if self.tuned.is_some() {
            why.push("its controllers' parameters are tuned (--controller-params)".into());
        }
        why
    }

    /// The record as metrics.json's "config".
    pub fn json(&self) -> Value {
        let gains: serde_json::Map<String, Value> = self
            .controllers()
            .iter()
            .map(|&c| {
                let v = self.run_of(c).and_then(|r| r.gains).map_or(Value::Null, |g| {
                    json!({"k_th": g.k[0], "k_thd": g.k[1], "k_thdd": g.k[2], "k_eps": g.k[3], "riccati_residual": g.residual})
                });
                (c.name().to_string(), v)
            })
            .collect();
        let gain_source: serde_json::Map<String, Value> =
            self.controllers().iter().map(|&c| (c.name().to_string(), json!(self.gain_source(c)))).collect();
        json!({
            "preset": self.preset.name(),
            "plant_fmu": self.plant_fmu,
            "plant": if self.rig { "rig" } else { "model" },
            "plant_model": if self.rig { Value::Null } else { json!(self.plant_model.name()) },
            "master": self.master_name(),
            "reading": self.reading().map(|r| r.name()),
            "controllers": self.controllers().iter().map(|c| c.name()).collect::<Vec<_>>(),
            "fmi": self.fmi,
            "duration_s": self.duration,
            "realtime": self.realtime,
            "overrides": self.overrides.iter().map(Override::record).collect::<Vec<_>>(),
            "gain_source": self.gain_words(),
            "gain_sources": gain_source,
            "gains": gains,
            "graded_against_the_article": self.not_the_article().is_empty(),
            "not_graded_because": self.not_the_article(),
            "tuned_from": self.tuned.as_ref().map(|t| json!({
                "file": t.path, "by": t.by, "tuned_on": t.tuned_on, "lqi_tuned": t.lqi_tuned, "searched": t.searched,
            })),
            "fmus": self.fmus.iter().map(|(id, guid)| json!({"identifier": id, "guid": guid})).collect::<Vec<_>>(),
            "ignored_settings": self.ignored,
            "version": VERSION,
        })
    }
}

/// The controller settings that do nothing in this run, each with the reason: Q and R when
/// the gains are explicit (the presets' are), explicit gains under the Riccati design.
pub fn ignored_settings(controller_set: &[(String, String)]) -> Vec<String> {
    let riccati = controller_set.iter().rev().find(|(k, _)| k == "gain_source").is_some_and(|(_, v)| {
        v == "riccati"
            || v.parse::<f64>().ok() == Some(f64::from(vtol_fmi::controller::params::GainSource::Riccati.item()))
    });
    let weights = ["q_th", "q_thd", "q_thdd", "q_eps", "R"];
    let gains = ["k_th", "k_thd", "k_thdd", "k_eps"];
    controller_set
        .iter()
        .filter_map(|(k, v)| {
            if !riccati && weights.contains(&k.as_str()) {
                Some(format!(
                    "--controller-set {k}={v} does nothing: the preset's gains are explicit (gain_source = explicit); \
                     add --controller-set gain_source=riccati to design the gains from Q and R"
                ))
            } else if riccati && gains.contains(&k.as_str()) {
                Some(format!(
                    "--controller-set {k}={v} does nothing: gain_source = riccati designs the gains from Q and R \
                     (the explicit k_* are used only with gain_source = explicit)"
                ))
            } else {
                None
            }
        })
        .collect()
}
