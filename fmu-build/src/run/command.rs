//! `fmu-build run`'s command line: its options, and every check that refuses a setting that
//! cannot do what it says before anything is loaded, run or written: a variable an option
//! owns, a start value outside its declared range, a connected input, an option that does
//! nothing in this run, a duration that ends before a scenario's events, a tuned file whose
//! context an option contradicts, an output that would not fit on the disk.

use std::path::{Path, PathBuf};

use serde_json::Value;
use vtol_fmi::scenario::{ScenarioId, ScenarioSignals};

use super::cosim::Master;
use super::overrides::{self, Origin, Override, Target};
use super::presets::{Controller, PlantModel, Preset, RviForm};
use super::settings::{self, Setting};
use super::{RunOptions, STEP};

/// Options of `run`.
#[derive(clap::Args)]
pub struct RunArgs {
    /// Scenario: A..F, a list such as A,D, or all.
    #[arg(long, default_value = "all")]
    scenario: String,
    /// Controller.
    #[arg(long, value_enum, default_value = "both")]
    controller: ControllerChoice,
    /// Plant strength and gains [default: calibrated, or the tuned file's].
    #[arg(long, value_enum)]
    preset: Option<Preset>,
    /// Reading of Eq. 37 (the controller's rvi_form items) [default: recursive, or the tuned
    /// file's]; the LQ-RVI's only.
    #[arg(long, value_parser = crate::item_parser(RviForm::names()))]
    rvi_form: Option<String>,
    /// Master algorithm [default: gauss-seidel; the rig-like plant model runs jacobi].
    #[arg(long, value_enum)]
    master: Option<Master>,
    /// The plant: the AeroPendulum model, or the rig through RigAdapter.
    #[arg(long, value_enum, default_value = "model")]
    plant: PlantChoice,
    /// The model's options [default: linear, or the tuned file's]: linear (Eq. 10), or
    /// rig-like (SPEC.md section 3: sin gravity, friction and stiction, dead zone, 2400-count
    /// encoder with a dirty derivative, and one sample of delay, so the Jacobi master).
    #[arg(long, value_enum)]
    plant_model: Option<PlantModel>,
    /// The rig's serial device (with --plant rig), e.g. the path rig-emulator prints; without
    /// it RigAdapter chooses (RIG_ADAPTER_PORT, else the only Arduino Uno on USB, else
    /// /dev/ttyACM0) and the run says which port it used.
    #[arg(long)]
    port: Option<String>,
    /// Pace the model to the wall clock, simulated seconds per second, 0.01 to 1000 (e.g. 1:
    /// as the rig runs, to try the live view without hardware). The rig paces itself.
    #[arg(long, value_parser = parse_factor, allow_negative_numbers = true)]
    realtime: Option<f64>,
    /// What to show while it runs: auto is the live view for runs paced in real time on a
    /// terminal, one status line a second on stderr off a terminal, else a progress bar.
    #[arg(long, value_enum, default_value = "auto")]
    view: super::view::ViewChoice,
    /// Longest wait for the arm to come to rest between two rig runs, s (with --plant rig)
    /// [default: 60].
    #[arg(long, value_parser = crate::parse_duration)]
    rest_timeout: Option<f64>,
    /// Extra plant start values, NAME=VALUE, repeatable (e.g. arm_delay=0.05 for the emulator).
    #[arg(long = "plant-set", value_parser = crate::parse_assignment)]
    plant_set: Vec<(String, String)>,
    /// A tuned LQ-RVI: the best.json `fmu-build tune` writes (its Q, R, Ka, alpha_max,
    /// delta_max, with the Riccati design), for the LQ-RVI runs, the LQI keeping the preset;
    /// or a tuned pair `fmu-build study` writes (pairs/PLANT-READING.json), both tuned. The
    /// run takes the plant model, reading, master and settings it was tuned with.
    #[arg(long)]
    controller_params: Option<PathBuf>,
    /// Extra start values of both controllers, NAME=VALUE, repeatable (e.g. the design model
    /// `fmu-build linearize` prints, with gain_source=riccati).
    #[arg(long = "controller-set", value_parser = crate::parse_assignment)]
    controller_set: Vec<(String, String)>,
    /// Extra start values of the signal source, NAME=VALUE, repeatable (e.g. prefilter_tau=0.5
    /// for a smooth reference, with --controller-set reference_derivative=inputs so that the
    /// controller uses its derivatives).
    #[arg(long = "signals-set", value_parser = crate::parse_assignment)]
    signals_set: Vec<(String, String)>,
    /// Output folder (relative to the current directory) [default: out, or for the rig a new
    /// folder per sitting, out/rig-<UTC date>-<time>]. A folder that holds a rig sitting is
    /// never written over: it is refused unless --continue.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Add this run's scenarios and controllers to the rig sitting in --out (same settings; a
    /// run already measured there is refused); the summary then covers the whole sitting.
    #[arg(long = "continue", requires = "out")]
    continue_sitting: bool,
    /// Folder of the packaged FMUs [default: dist/ of the workspace this tool was built from].
    #[arg(long)]
    dist: Option<PathBuf>,
    /// Length of each experiment, s (at least one 2 ms step; at least to the scenario's last
    /// event unless --allow-short).
    #[arg(long, default_value_t = super::DURATION, value_parser = crate::parse_duration, allow_negative_numbers = true)]
    duration: f64,
    /// Run a --duration that ends before a scenario's events (D's pulses, E's payload, F's
    /// second step): the metrics those events define are then "-".
    #[arg(long)]
    allow_short: bool,
    /// After each experiment the reference ramps from where it ended to 0 (the arm's rest) at
    /// this rate, deg/s, up to 180, and the motors stop once the arm has stayed within 3 deg
    /// of 0 for --land-hold (or after --land-timeout); the landing's rows go to
    /// <scenario>/<controller>.landing.csv, outside the metrics. 0: no landing (the motors stop
    /// at the experiment's end and the arm falls from where it is) [default: 10 on the rig, 0
    /// for the model].
    #[arg(long, value_parser = parse_land_rate, allow_negative_numbers = true)]
    land_rate: Option<f64>,
    /// How long the arm must stay within 3 deg of rest after the ramp before the motors stop,
    /// s, 0 to 60 [default: 2].
    #[arg(long, value_parser = parse_land_seconds, allow_negative_numbers = true)]
    land_hold: Option<f64>,
    /// The longest wait after the ramp for the arm to land and be held, s, 0 to 60; the motors
    /// stop then wherever the arm is, and the report says so [default: 30].
    #[arg(long, value_parser = parse_land_seconds, allow_negative_numbers = true)]
    land_timeout: Option<f64>,
    /// Which FMUs: FMI 2.0 (dist/) or FMI 3.0 (dist/fmi3/); the same models, the same
    /// master and ordering.
    #[arg(long, value_enum, default_value = "2")]
    fmi: crate::master::Fmi,
}

/// Which laws run.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum ControllerChoice {
    Lqi,
    Lqrvi,
    Both,
}

/// What the loop closes around.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum PlantChoice {
    Model,
    Rig,
}

/// The folder of a new rig sitting: rig-<UTC date>-<time>.
fn sitting_folder() -> String {
    let secs = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let (days, rem) = (secs / 86400, secs % 86400);
    // The civil date of a day count (Howard Hinnant's days_from_civil, inverted).
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("rig-{year:04}{month:02}{day:02}-{:02}{:02}{:02}", rem / 3600, rem % 3600 / 60, rem % 60)
}

/// The default wait for rest between two rig runs, s.
const REST_TIMEOUT: f64 = 60.0;
/// About what a row of the run's CSV takes on disk (every column in full precision).
pub const CSV_BYTES_PER_ROW: f64 = 380.0;
/// What a run's outputs need beyond their CSVs (plots, metrics.json, report.md), bytes.
const OTHER_BYTES: f64 = 2e6;

/// A real-time factor: 0.01 to 1000 simulated seconds per second (slower would take over a
/// minute and a half per 2 ms step of the rig's loop to show anything; faster is no pacing).
pub fn parse_factor(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(f) if (0.01..=1000.0).contains(&f) => Ok(f),
        Ok(f) => Err(format!("{f} is not a pace from 0.01 to 1000 simulated seconds per second")),
        Err(e) => Err(format!("'{s}': {e}")),
    }
}

/// A landing rate, deg/s: 0 (none) to 180.
fn parse_land_rate(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(r) if (0.0..=180.0).contains(&r) => Ok(r),
        Ok(r) => Err(format!("{r} is not a landing rate from 0 (no landing) to 180 deg/s")),
        Err(e) => Err(format!("'{s}': {e}")),
    }
}

/// A landing's hold or longest wait, s: 0 to 60.
fn parse_land_seconds(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(h) if (0.0..=60.0).contains(&h) => Ok(h),
        Ok(h) => Err(format!("{h} is not a time from 0 to 60 s")),
        Err(e) => Err(format!("'{s}': {e}")),
    }
}

/// The rig's landing by default: 10 deg/s, 6 s from A's 60 deg, slow beside the LQ-RVI's
/// tracking; the calibrated LQI lags it (its integral unwinds slowly) and lands about 14 s
/// after the ramp began on the model, well inside the longest wait.
const RIG_LAND_RATE: f64 = 10.0;
/// The time the arm stays within 3 deg of rest before the motors stop, by default, s.
const LAND_HOLD: f64 = 2.0;
/// The longest wait after the ramp, by default, s.
const LAND_TIMEOUT: f64 = 30.0;

/// The landing `--land-rate`, `--land-hold` and `--land-timeout` ask for (None: no landing).
fn landing(
    rig: bool,
    rate: Option<f64>,
    hold: Option<f64>,
    timeout: Option<f64>,
) -> Result<Option<super::landing::Landing>, String> {
    let rate = rate.unwrap_or(if rig { RIG_LAND_RATE } else { 0.0 });
    if rate == 0.0 {
        return match (hold, timeout) {
            (None, None) => Ok(None),
            _ => Err("--land-hold and --land-timeout set the landing, and there is no landing (--land-rate 0, \
                      the model's default): give --land-rate too, or drop them"
                .into()),
        };
    }
    let (hold, timeout) = (hold.unwrap_or(LAND_HOLD), timeout.unwrap_or(LAND_TIMEOUT));
    if timeout < hold {
        return Err(format!(
            "--land-timeout {timeout} s is shorter than --land-hold {hold} s: the arm could never be held that long \
             before the longest wait ends"
        ));
    }
    Ok(Some(super::landing::Landing { rate: rate.to_radians(), hold, timeout }))
}

/// A tuned-parameters file with what it was tuned on.
struct Tuned {
    values: crate::tune::TunedValues,
    from: super::config::TunedFrom,
}

/// The word `tuned_on[key]`, if the file says.
fn tuned_name<'a>(tuned: Option<&'a Tuned>, key: &str) -> Option<&'a str> {
    tuned?.from.tuned_on.get(key)?.as_str()
}

/// The value of `tuned_on[key]` as an item of `T`, if the file says.
fn tuned_item<T: std::str::FromStr>(tuned: Option<&Tuned>, key: &str) -> Option<T> {
    tuned?.from.tuned_on.get(key)?.as_str()?.parse().ok()
}

/// The explicit choice, else the tuned file's, else the default; a choice that contradicts
/// the file is refused with the reason.
fn resolve<T: PartialEq + Copy>(
    option: &str,
    given: Option<T>,
    tuned: Option<&Tuned>,
    from_file: Option<T>,
    default: T,
    name: impl Fn(T) -> String,
) -> Result<T, String> {
    match (given, from_file) {
        (Some(g), Some(f)) if g != f => Err(format!(
            "{option} {} contradicts {}, which was tuned with {option} {}: drop {option}, or tune again for it",
            name(g),
            tuned.map_or(String::new(), |t| t.from.path.clone()),
            name(f)
        )),
        (Some(g), _) => Ok(g),
        (None, Some(f)) => Ok(f),
        (None, None) => Ok(default),
    }
}

/// Runs `fmu-build run` with `root` the workspace (the default FMUs' folder).
pub fn run_command(root: &Path, args: RunArgs) -> Result<super::summary::Exit, String> {
    let scenarios: Vec<ScenarioId> = if args.scenario.eq_ignore_ascii_case("all") {
        ScenarioId::ALL.to_vec()
    } else {
        args.scenario
            .split(',')
            .map(|s| ScenarioId::from_letter(s.trim()).ok_or_else(|| format!("unknown scenario '{s}' (A..F or all)")))
            .collect::<Result<_, _>>()?
    };
    if let Some(twice) = scenarios.iter().enumerate().find(|(i, s)| scenarios[..*i].contains(s)).map(|(_, s)| s) {
        return Err(format!("--scenario names {} twice: each scenario runs once", twice.letter()));
    }
    let rig = args.plant == PlantChoice::Rig;
    if args.port.is_some() && !rig {
        return Err("--port is the rig's serial device: it needs --plant rig".into());
    }
    if args.rest_timeout.is_some() && !rig {
        return Err(
            "--rest-timeout is the wait for the rig's arm to rest between two runs: it needs --plant rig".into()
        );
    }
    if rig && args.plant_model.is_some() {
        return Err("--plant-model chooses the model's options: the rig (--plant rig) has its own physics".into());
    }
    if args.controller == ControllerChoice::Lqi && args.rvi_form.is_some() {
        return Err("--rvi-form chooses the LQ-RVI's reading of Eq. 37: with --controller lqi no LQ-RVI runs (drop \
                    --rvi-form, or run --controller lqrvi or both)"
            .into());
    }
    let controllers = match args.controller {
        ControllerChoice::Lqi => vec![Controller::Lqi],
        ControllerChoice::Lqrvi => vec![Controller::LqRvi],
        ControllerChoice::Both => vec![Controller::Lqi, Controller::LqRvi],
    };
    let tuned = match &args.controller_params {
        Some(p) => Some(read_tuned(p, args.preset)?),
        None => None,
    };
    let tuned = tuned.as_ref();
    let from_file = tuned_name(tuned, "preset").and_then(Preset::from_name);
    let preset = resolve("--preset", args.preset, tuned, from_file, Preset::Calibrated, |p| p.name().to_string())?;
    let rvi_form = args.rvi_form.as_deref().map(str::parse::<RviForm>).transpose()?;
    let rvi_form = resolve("--rvi-form", rvi_form, tuned, tuned_item(tuned, "reading"), RviForm::Recursive, |r| {
        r.name().to_string()
    })?;
    let (plant_model, master) = if rig {
        (PlantModel::Linear, args.master.unwrap_or(Master::GaussSeidel))
    } else {
        let model = resolve(
            "--plant-model",
            args.plant_model,
            tuned,
            tuned_name(tuned, "plant_model").and_then(PlantModel::from_name),
            PlantModel::Linear,
            |m| m.name().to_string(),
        )?;
        let from_file = tuned_name(tuned, "master").and_then(Master::from_name);
        // The rig-like model always runs Jacobi: the file's master follows from its model.
        let master = resolve("--master", args.master, tuned, from_file, Master::GaussSeidel, |m| m.name().to_string())?;
        (model, master)
    };
    if plant_model == PlantModel::RigLike && master == Master::GaussSeidel && args.master.is_some() {
        return Err("--plant-model rig-like has one sample of delay, which is the Jacobi master's: it cannot run \
                    --master gauss-seidel (drop --master)"
            .into());
    }
    // The tuned file's own settings (a smooth reference, say) go with it.
    let (file_controller, file_signals) = tuned.map_or((vec![], vec![]), |t| file_settings(&t.from.tuned_on));
    let clash = |user: &[(String, String)], file: &[(String, String)], flag: &str| -> Result<(), String> {
        match user.iter().find(|(k, _)| file.iter().any(|(f, _)| f == k)) {
            Some((k, v)) => Err(format!(
                "{flag} {k}={v}: the tuned file sets {k} (it was tuned with it): drop it, or tune again with it"
            )),
            None => Ok(()),
        }
    };
    clash(&args.controller_set, &file_controller, "--controller-set")?;
    clash(&args.signals_set, &file_signals, "--signals-set")?;
    let plant_settings = match args.plant {
        PlantChoice::Model => {
            settings::check::<vtol_fmi::plant::AeroPendulum>("--plant-set", &args.plant_set, settings::PLANT_OWNED)?
        }
        PlantChoice::Rig => {
            settings::check::<rig_adapter::model::RigAdapter>("--plant-set", &args.plant_set, settings::PLANT_OWNED)?
        }
    };
    let controller_settings = settings::check::<vtol_fmi::controller::LqRviController>(
        "--controller-set",
        &args.controller_set,
        settings::CONTROLLER_OWNED,
    )?;
    let signal_settings =
        settings::check::<ScenarioSignals>("--signals-set", &args.signals_set, settings::SIGNALS_OWNED)?;
    let file_controller =
        settings::check::<vtol_fmi::controller::LqRviController>("the tuned file", &file_controller, &[])?;
    let file_signals = settings::check::<ScenarioSignals>("the tuned file", &file_signals, &[])?;
    if let Some(t) = tuned {
        let file_keys: Vec<&str> = t.values.lqrvi.iter().chain(&t.values.lqi).map(|(k, _)| k.as_str()).collect();
        if let Some(s) = controller_settings.iter().find(|s| file_keys.contains(&s.name.as_str())) {
            return Err(format!(
                "--controller-set {}={}: {} sets {} (tuned or designed with the tuned values): drop one of the two",
                s.name, s.text, t.from.path, s.name
            ));
        }
    }
    let all_signals: Vec<Setting> = [file_signals.clone(), signal_settings.clone()].concat();
    check_events(&scenarios, &all_signals, args.duration, args.allow_short)?;
    for w in super::config::ignored_settings(&args.controller_set) {
        super::console::err(&format!("fmu-build: warning: {w}"));
    }
    let dist = args.dist.unwrap_or_else(|| root.join("dist"));
    let fmus = args.fmi.dir(&dist);
    let (plant_fmu, plant_strings) = if rig {
        // Without --port the FMU's own choice (RIG_ADAPTER_PORT, the Uno on USB); its log says which.
        (fmus.join("RigAdapter.fmu"), args.port.map(|p| ("port".to_string(), p)).into_iter().collect())
    } else {
        (fmus.join("AeroPendulum.fmu"), vec![])
    };
    if args.continue_sitting && !rig {
        return Err("--continue adds runs to a rig sitting: it needs --plant rig".into());
    }
    let out =
        args.out
            .clone()
            .unwrap_or_else(|| if rig { PathBuf::from("out").join(sitting_folder()) } else { "out".into() });
    let sitting = super::sitting::rig_sitting(&out)?;
    match (&sitting, args.continue_sitting) {
        (Some(what), false) => {
            return Err(format!(
                "{} holds a rig sitting ({what}): what a sitting measured is never written over. Choose another --out \
                 (without --out each sitting gets a folder of its own), or add --continue to add runs to it",
                out.display()
            ))
        }
        (None, true) => {
            return Err(format!("--continue: {} holds no rig sitting to continue", out.display()));
        }
        _ => {}
    }
    check_space(&out, args.duration, scenarios.len() * controllers.len(), rig)?;
    let mut record: Vec<Override> = [
        overrides::users(Target::Plant, &plant_settings),
        overrides::users(Target::Controller, &controller_settings),
        overrides::users(Target::Signals, &signal_settings),
    ]
    .concat();
    let from_file = |target: Target, s: &[Setting]| -> Vec<Override> {
        s.iter()
            .map(|s| Override { target, name: s.name.clone(), text: s.text.clone(), origin: Origin::File })
            .collect()
    };
    record.extend(from_file(Target::Controller, &file_controller));
    record.extend(from_file(Target::Signals, &file_signals));
    if let Some(t) = tuned {
        record.extend(t.values.overrides(&t.from));
    }
    let controller_values = [settings::values(&file_controller), settings::values(&controller_settings)].concat();
    let opts = RunOptions {
        scenarios,
        controllers,
        preset,
        rvi_form,
        master,
        plant_fmu,
        plant_model,
        plant_extra: settings::values(&plant_settings),
        plant_strings,
        lqrvi_extra: [controller_values.clone(), tuned.map_or(vec![], |t| t.values.lqrvi.clone())].concat(),
        lqi_extra: [controller_values, tuned.map_or(vec![], |t| t.values.lqi.clone())].concat(),
        signals_extra: settings::values(&all_signals),
        dist,
        fmi: args.fmi,
        duration: args.duration,
        overrides: record,
        ignored: super::config::ignored_settings(&args.controller_set),
        tuned: tuned.map(|t| t.from.clone()),
        realtime: args.realtime,
        landing: landing(rig, args.land_rate, args.land_hold, args.land_timeout)?,
    };
    let suite = super::suite::SuiteOptions {
        view: args.view,
        rest_timeout: args.rest_timeout.unwrap_or(REST_TIMEOUT),
        continue_sitting: args.continue_sitting,
    };
    if args.continue_sitting {
        super::sitting::check_continue(&out, &opts)?;
    }
    super::suite::run_suite(&opts, &suite, &out)
}

/// A NAME=VALUE as given.
type Pair = (String, String);

/// The controller and signal settings a tuning ran with (its "overrides": as `run` records
/// a user's `--controller-set` and `--signals-set`).
fn file_settings(tuned_on: &Value) -> (Vec<Pair>, Vec<Pair>) {
    let (mut controller, mut signals) = (Vec::new(), Vec::new());
    for o in tuned_on["overrides"].as_array().into_iter().flatten().filter_map(Value::as_str) {
        let o = o.trim_end_matches(" (tuned)");
        let (to, kv) = o.split_once('.').unwrap_or(("", o));
        if let Some((k, v)) = kv.split_once('=') {
            let pair = (k.to_string(), v.to_string());
            match to {
                "controller" => controller.push(pair),
                "signals" => signals.push(pair),
                _ => {}
            }
        }
    }
    (controller, signals)
}

/// Reads a tuned-parameters file and what it was tuned on; the design model's Kt is the
/// file's preset's (or the one given).
fn read_tuned(path: &Path, preset: Option<Preset>) -> Result<Tuned, String> {
    let doc = crate::tune::read_json(path)?;
    let tuned_on = doc.get("tuned_on").cloned().unwrap_or(Value::Null);
    let preset =
        preset.or_else(|| tuned_on.get("preset")?.as_str().and_then(Preset::from_name)).unwrap_or(Preset::Calibrated);
    let values = crate::tune::tuned_values(path, preset.kt())?;
    let searched = values.searched.clone();
    let lqi_tuned = !values.lqi.is_empty();
    Ok(Tuned {
        from: super::config::TunedFrom {
            path: path.display().to_string(),
            by: if doc.get("lqi").is_some() { "study" } else { "tune" },
            tuned_on,
            lqi_tuned,
            searched,
        },
        values,
    })
}

/// Refuses a duration that ends before a scenario's events, naming them, unless allowed.
fn check_events(scenarios: &[ScenarioId], signals: &[Setting], duration: f64, allow_short: bool) -> Result<(), String> {
    let mut missed = Vec::new();
    let mut needed: f64 = 0.0;
    for &id in scenarios {
        let mut values = vec![("scenario".to_string(), f64::from(id.item()))];
        values.extend(settings::values(signals));
        let s: ScenarioSignals = super::readback::model_with(&values);
        let events = s.scenario.events();
        for (what, t) in super::why::missed_events(id, &events, duration) {
            missed.push(format!("{what} at {} s", crate::claims::g4(t)));
        }
        let last = events.iter().map(|e| e.time()).fold(0.0, f64::max);
        let extent = if id == ScenarioId::D { s.scenario.pulse_width } else { 0.0 };
        needed = needed.max(last + extent);
    }
    if missed.is_empty() || allow_short {
        return Ok(());
    }
    Err(format!(
        "--duration {} s ends before {}: those runs would show only the start of their scenario. Run at least {} s \
         (the article's runs are {} s), or add --allow-short to run them anyway (the metrics those events define \
         are then \"-\")",
        crate::claims::g(duration, 9),
        missed.join(", "),
        crate::claims::g4(needed + STEP),
        super::DURATION
    ))
}

/// Refuses a run whose CSVs would not fit on the output folder's file system.
fn check_space(out: &Path, duration: f64, runs: usize, rig: bool) -> Result<(), String> {
    let rows = (duration / STEP).round() + 1.0;
    // A rig run also writes the model beside it and the link's figures.
    let per_row = if rig { 1.5 * CSV_BYTES_PER_ROW } else { CSV_BYTES_PER_ROW };
    let need = rows * per_row * runs as f64 + OTHER_BYTES;
    let Some(free) = super::outdir::free_bytes(out) else { return Ok(()) };
    if need > free as f64 {
        return Err(format!(
            "{runs} runs of {} s write about {} of CSV into {}, which has {} free: shorten --duration, run fewer \
             scenarios, or choose another --out",
            crate::claims::g(duration, 9),
            bytes(need),
            out.display(),
            bytes(free as f64)
        ));
    }
    Ok(())
}

/// A size in words: "6.8 GB".
fn bytes(b: f64) -> String {
    match b {
        b if b >= 1e9 => format!("{:.1} GB", b / 1e9),
        b if b >= 1e6 => format!("{:.1} MB", b / 1e6),
        b => format!("{:.0} kB", b / 1e3),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_short_duration_is_refused_naming_the_events() {
        let e = check_events(&[ScenarioId::A, ScenarioId::D, ScenarioId::F], &[], 20.0, false).expect_err("refused");
        assert!(e.contains("D's first pulse at 20 s") && e.contains("D's second pulse at 40 s"), "{e}");
        assert!(e.contains("F's second step at 30 s") && e.contains("40.1"), "{e}");
        assert!(check_events(&[ScenarioId::D], &[], 20.0, true).is_ok());
        assert!(check_events(&[ScenarioId::A, ScenarioId::B, ScenarioId::C], &[], 2.0, false).is_ok());
    }

    #[test]
    fn paces_outside_the_range_are_refused() {
        assert!(parse_factor("1e-9").is_err() && parse_factor("5000").is_err() && parse_factor("nan").is_err());
        assert_eq!(parse_factor("0.5"), Ok(0.5));
    }

    #[test]
    fn a_run_too_big_for_the_disk_is_refused() {
        let tmp = tempfile::tempdir().expect("temp dir");
        let e = check_space(tmp.path(), 1e9, 12, false).expect_err("refused");
        assert!(e.contains("free") && e.contains("GB"), "{e}");
        assert!(check_space(tmp.path(), 60.0, 12, false).is_ok());
    }
}
