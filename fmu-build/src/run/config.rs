//! The one record of what a run of `fmu-build run` was: preset, plant FMU and model, master,
//! reading, FMI version, duration, every override with its value, the gains each controller
//! reported, the FMUs' GUIDs and the project's version. The console header, metrics.json,
//! report.md and the plots' titles all say what they say from it, so no output can contradict
//! the run it describes.

use serde_json::{json, Value};

use super::cosim::Master;
use super::presets::{Controller, PlantModel, Preset, RviForm};
use super::{RunOptions, RunResult};

/// The gains a controller reported after its initialisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// gain_th, gain_thd, gain_thdd, gain_eps.
    pub k: [f64; 4],
    /// The Riccati residual (0 for explicit gains).
    pub residual: f64,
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
    /// The reading of Eq. 37.
    pub reading: RviForm,
    /// "FMI 2.0" or "FMI 3.0".
    pub fmi: &'static str,
    /// Length of each run, s.
    pub duration: f64,
    /// The user's start values, `plant.NAME=VALUE` and `controller.NAME=VALUE`, as given.
    pub overrides: Vec<String>,
    /// The controllers that ran and the gains each reported.
    pub gains: Vec<(Controller, Option<Gains>)>,
    /// (modelIdentifier, GUID or instantiationToken) of every FMU loaded.
    pub fmus: Vec<(String, String)>,
    /// Paced to the wall clock at this factor (the rig always is).
    pub realtime: Option<f64>,
    /// The settings that did nothing, each with the reason (also warned about on stderr).
    pub ignored: Vec<String>,
}

/// The `controller.NAME=VALUE` overrides as (NAME, VALUE).
fn controller_settings(overrides: &[String]) -> Vec<(String, String)> {
    overrides
        .iter()
        .filter_map(|o| o.strip_prefix("controller.")?.split_once('='))
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

/// The project's version, as the FMUs carry it.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

impl RunConfig {
    /// The record of `opts` after `results` ran with the FMUs `fmus`.
    pub fn new(opts: &RunOptions, results: &[RunResult], fmus: Vec<(String, String)>) -> RunConfig {
        let gains = opts
            .controllers
            .iter()
            .map(|&c| (c, results.iter().find(|r| r.controller == c).and_then(|r| r.gains)))
            .collect();
        RunConfig {
            preset: opts.preset,
            plant_fmu: opts.plant_fmu.file_name().map_or("?".into(), |f| f.to_string_lossy().into_owned()),
            rig: opts.source() == "rig",
            plant_model: opts.plant_model,
            master: opts.plant_model.master(opts.master),
            reading: opts.rvi_form,
            fmi: opts.fmi.label(),
            duration: opts.duration,
            overrides: opts.overrides.clone(),
            gains,
            fmus,
            realtime: opts.realtime,
            ignored: ignored_settings(&controller_settings(&opts.overrides)),
        }
    }

    /// The plant in words: "the rig (RigAdapter.fmu)", "the linear model (AeroPendulum.fmu)",
    /// with the user's plant overrides, which change what the model is.
    pub fn plant(&self) -> String {
        let base = if self.rig {
            format!("the rig ({})", self.plant_fmu)
        } else {
            format!("the {} model ({})", self.plant_model.name(), self.plant_fmu)
        };
        let changed: Vec<&str> = self.overrides.iter().filter_map(|o| o.strip_prefix("plant.")).collect();
        if changed.is_empty() {
            base
        } else {
            format!("{base} with {}", changed.join(", "))
        }
    }

    /// The plant, short (a plot's title).
    fn plant_short(&self) -> String {
        let base = if self.rig { "the rig".to_string() } else { format!("{} model", self.plant_model.name()) };
        let changed: Vec<&str> = self.overrides.iter().filter_map(|o| o.strip_prefix("plant.")).collect();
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

    /// Whether LQ-RVI ran (its reading matters only then).
    pub fn ran(&self, c: Controller) -> bool {
        self.gains.iter().any(|(g, _)| *g == c)
    }

    /// Where the gains came from, in words.
    pub fn gain_words(&self) -> String {
        use vtol_fmi::controller::params::GainSource;
        let riccati_item = GainSource::Riccati.item().to_string();
        let riccati = self.overrides.iter().any(|o| {
            o.split_once("gain_source=").is_some_and(|(_, v)| {
                let v = v.split_whitespace().next().unwrap_or("");
                v == "riccati" || v.trim_end_matches(".0") == riccati_item
            })
        });
        let explicit_changed = self.overrides.iter().any(|o| o.contains(".k_"));
        let tuned = |who: &str| self.overrides.iter().any(|o| o.starts_with(who) && o.ends_with("(tuned)"));
        let preset = format!("the {} preset's (sign-corrected published)", self.preset.name());
        if tuned("lqrvi.") && !tuned("lqi.") {
            format!("LQI {preset}, LQ-RVI Riccati design from tuned Q and R")
        } else if tuned("lqi.") {
            "Riccati design from tuned Q and R".into()
        } else if riccati {
            "Riccati design".into()
        } else if explicit_changed {
            "explicit, overridden".into()
        } else {
            preset
        }
    }

    /// One line for the console and the report's "Run:".
    pub fn header(&self) -> String {
        let mut h = format!(
            "preset {}, plant {}, master {}, {}, {}, {} s per run",
            self.preset.name(),
            self.plant(),
            self.master_name(),
            if self.ran(Controller::LqRvi) { format!("reading {}", self.reading.name()) } else { "LQI only".into() },
            self.fmi,
            self.duration
        );
        if let Some(f) = self.realtime {
            h.push_str(&format!(", paced at {f}x real time"));
        }
        h.push_str(&format!(", gains: {}", self.gain_words()));
        if !self.overrides.is_empty() {
            h.push_str(&format!(", overrides: {}", self.overrides.join(" ")));
        }
        h
    }

    /// The gains in use, per controller, as the controllers reported them.
    pub fn gain_lines(&self) -> Vec<String> {
        self.gains
            .iter()
            .map(|(c, g)| match g {
                Some(g) => format!(
                    "{}: k_th {:.6}, k_thd {:.6}, k_thdd {:.6}, k_eps {:.6} (Riccati residual {:.1e})",
                    super::plot::label(*c),
                    g.k[0],
                    g.k[1],
                    g.k[2],
                    g.k[3],
                    g.residual
                ),
                None => format!("{}: not reported (the run did not initialise)", super::plot::label(*c)),
            })
            .collect()
    }

    /// A plot's title (scenario, plant, master, reading, gains) and subtitle (what the
    /// scenario is, preset, FMI, the controller's overrides).
    pub fn title(&self, letter: &str, what: &str) -> (String, String) {
        let reading = if self.ran(Controller::LqRvi) { format!(" | {}", self.reading.name()) } else { String::new() };
        let gains = self.gain_words();
        let gains = if gains.starts_with("the ") { "preset gains".to_string() } else { gains };
        let title = format!("Scenario {letter} | {} | {}{reading} | {gains}", self.plant_short(), self.master_name());
        let mut sub = format!("{what}; preset {}, {}", self.preset.name(), self.fmi);
        let controller: Vec<&str> =
            self.overrides.iter().filter(|o| !o.starts_with("plant.")).map(String::as_str).collect();
        if !controller.is_empty() {
            sub.push_str(&format!("; {}", controller.join(" ")));
        }
        (title, sub)
    }

    /// The record as metrics.json's "config".
    pub fn json(&self) -> Value {
        let gains: serde_json::Map<String, Value> = self
            .gains
            .iter()
            .map(|(c, g)| {
                let v = g.map_or(Value::Null, |g| {
                    json!({"k_th": g.k[0], "k_thd": g.k[1], "k_thdd": g.k[2], "k_eps": g.k[3], "riccati_residual": g.residual})
                });
                (c.name().to_string(), v)
            })
            .collect();
        json!({
            "preset": self.preset.name(),
            "plant_fmu": self.plant_fmu,
            "plant": if self.rig { "rig" } else { "model" },
            "plant_model": if self.rig { Value::Null } else { json!(self.plant_model.name()) },
            "master": self.master_name(),
            "reading": self.reading.name(),
            "fmi": self.fmi,
            "duration_s": self.duration,
            "realtime": self.realtime,
            "overrides": self.overrides,
            "gain_source": self.gain_words(),
            "gains": gains,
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
