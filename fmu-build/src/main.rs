//! `fmu-build`: builds and packages the project's FMUs.

mod bench;
mod binary;
mod catalogue;
mod claims;
mod closed_loop;
mod icon;
mod linearize;
mod master;
mod package;
mod run;
mod ssp;
mod study;
mod tune;
mod value_refs;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use package::Layout;

/// Builds, packages and runs the VTOL aero-pendulum FMUs.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    /// Workspace root (defaults to the one this tool was built from).
    #[arg(long, global = true)]
    root: Option<PathBuf>,
    #[command(subcommand)]
    command: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Compile every FMU and pack dist/<Name>.fmu (fails if modelDescription/ has drifted).
    Build {
        /// Output folder for the .fmu files [default: dist, or dist-integer with
        /// --integer-enumerations].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Declare every Enumeration variable as an Integer (items in its description; the
        /// same value references, values, binaries and GUIDs) for masters that ignore
        /// Enumerations, such as libcosim 0.11.2; FMI 2.0 FMUs and the two SSPs only.
        #[arg(long)]
        integer_enumerations: bool,
        /// Build against glibc 2.17 with cargo-zigbuild, fully stripped (the binaries a
        /// release ships; needs `pip install cargo-zigbuild ziglang`).
        #[arg(long)]
        portable: bool,
    },
    /// Print the markdown tables of every FMU's variables (the book's FMU reference), or with
    /// `--write` put them into docs/book/src/reference/<Name>.md.
    Doc {
        /// Rewrite each reference page's table (between its `<!-- variables -->` markers).
        #[arg(long)]
        write: bool,
    },
    /// Measure per-step cost, the suite (ours and fmpy), the PythonFMU baseline, instance
    /// scaling and the rig loop on the emulator; write BENCHMARKS.md.
    Bench {
        /// Steps per per-step measurement.
        #[arg(long, default_value_t = 200_000)]
        steps: u64,
        /// Steps of each rig loop on the emulator (500 Hz real time: 100,000 take 200 s); 0 skips.
        #[arg(long, default_value_t = 100_000)]
        rig_steps: u64,
        /// Steps of each of the four rig runs measuring the live view's cost (0 skips).
        #[arg(long, default_value_t = 15_000)]
        live_view_steps: usize,
        /// Only the live view's cost: replace that section of the report, keep the rest.
        #[arg(long)]
        live_view_only: bool,
        /// Python with pythonfmu and fmpy for the baselines [default: .venv/bin/python, else python3].
        #[arg(long)]
        python: Option<PathBuf>,
        /// Skip the Python baselines (PythonFMU, fmpy).
        #[arg(long)]
        no_python: bool,
        /// Where to write the report.
        #[arg(long, default_value = "BENCHMARKS.md")]
        out: PathBuf,
    },
    /// (internal) The PythonFMU half of `bench`, run with libpython preloaded.
    #[command(hide = true)]
    BenchPythonChild {
        /// The PythonFMU.
        #[arg(long)]
        pythonfmu: PathBuf,
        /// Our LqRviController.fmu.
        #[arg(long)]
        ours: PathBuf,
        /// Steps for our controller (the PythonFMU gets a hundredth).
        #[arg(long)]
        steps: u64,
    },
    /// Run the article's experiments through the packaged FMUs: tables, CSVs, plots, report.
    Run(run::command::RunArgs),
    /// Rebuild metrics.json, report.md and the plots of a run's folder from its CSVs and records
    /// (a sitting ended by an emergency stop or a kill, summarised after the fact).
    Report {
        /// The run's folder (its --out).
        dir: PathBuf,
    },
    /// Section 4's offline tuning of LQ-RVI, in simulation through the FMUs (parallel trials).
    Tune(TuneArgs),
    /// Table 3: Ka, alpha_max and delta_max at +-10 %, experiment A, beside the article.
    Sensitivity(SensitivityArgs),
    /// A, B, C, D of a Model Exchange FMU with directional derivatives at an operating point,
    /// trimmed with --free (for AeroPendulum also the controller's design model).
    Linearize {
        /// The FMU.
        fmu: PathBuf,
        /// Start values, inputs and states, NAME=VALUE, repeatable ("60deg" is radians; an
        /// enumeration takes its item name), e.g. --at theta=60deg --at gravity=sin.
        #[arg(long = "at", value_parser = parse_assignment)]
        at: Vec<(String, String)>,
        /// Inputs the trim may move (with the states not given: every state derivative goes
        /// to zero), e.g. --free u.
        #[arg(long)]
        free: Vec<String>,
        /// The JSON [default: out/linearize.json].
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Does the rate-varying integral help? Tuned LQI against tuned LQ-RVI on the linear and
    /// the rig-like plant under each reading of Eq. 37 (out/study: study.md, study.json, study.png).
    Study {
        /// The small variant (the test suite's): a few trials per search, A and D, two friction levels.
        #[arg(long)]
        quick: bool,
        /// Folder of the packaged FMUs [default: dist/ of the workspace this tool was built from].
        #[arg(long)]
        dist: Option<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "out/study")]
        out: PathBuf,
        /// Only write the study's plan of independent jobs to DIR/plan.json (run them with
        /// --job anywhere, then --merge DIR).
        #[arg(long, value_name = "DIR", conflicts_with_all = ["job", "merge"])]
        plan: Option<PathBuf>,
        /// Run the jobs of a plan or batch file (a plan.json, or one with fewer jobs), writing
        /// each result into --results, where the results they need must be.
        #[arg(long, value_name = "FILE", requires = "results", conflicts_with = "merge")]
        job: Option<PathBuf>,
        /// With --job: the results folder (DIR/results of the plan's folder, for --merge).
        #[arg(long, value_name = "DIR")]
        results: Option<PathBuf>,
        /// Assemble study.json (and the report) from DIR/plan.json and DIR/results into --out.
        #[arg(long, value_name = "DIR")]
        merge: Option<PathBuf>,
        /// Only redraw the figures (study.png, robustness.png, sensors.png) of a study.json into
        /// --out, running nothing.
        #[arg(long, value_name = "FILE", conflicts_with_all = ["plan", "job", "merge", "quick"])]
        redraw: Option<PathBuf>,
    },
    /// Print the generated modelDescription.xml files, or write them to modelDescription/.
    Xml {
        /// Overwrite modelDescription/<Name>.xml with the generated XML.
        #[arg(long)]
        write: bool,
        /// With --write: accept a change of existing variables' value references (a master's
        /// saved connections and parameter sets use them; the GUID changes with them).
        #[arg(long, requires = "write")]
        renumber: bool,
    },
}

/// What the tuning and sensitivity runs simulate.
#[derive(clap::Args)]
struct ModelArgs {
    /// Plant strength (and the LQI baseline's gains).
    #[arg(long, value_enum, default_value = "calibrated")]
    preset: run::presets::Preset,
    /// Reading of Eq. 37 (the controller's rvi_form items).
    #[arg(long, default_value = "recursive", value_parser = item_parser(run::presets::RviForm::names()))]
    rvi_form: String,
    /// The plant model's options (see `run --help`).
    #[arg(long, value_enum, default_value = "linear")]
    plant_model: run::presets::PlantModel,
    /// Folder of the packaged FMUs [default: dist/ of the workspace this tool was built from].
    #[arg(long)]
    dist: Option<PathBuf>,
    /// Extra LQ-RVI start values, NAME=VALUE, repeatable; an enumeration takes its item name
    /// (e.g. reference_derivative=dirty and tau_r=0.1: with the default backward differences
    /// a step never brakes, so Ka and delta_max have no effect in experiment A).
    #[arg(long = "controller-set", value_parser = parse_assignment)]
    controller_set: Vec<(String, String)>,
    /// Extra start values of the signal source, NAME=VALUE, repeatable (prefilter_tau=0.5:
    /// tune on a smooth reference, with --controller-set reference_derivative=inputs).
    #[arg(long = "signals-set", value_parser = parse_assignment)]
    signals_set: Vec<(String, String)>,
}

/// Options of `tune`.
#[derive(clap::Args)]
struct TuneArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Most trials (co-simulations) in all; the article used 25 on the rig, a simulated trial
    /// costs about 10 ms.
    #[arg(long, default_value_t = 400, value_parser = parse_count)]
    k_max: usize,
    /// Stop when J_e reaches this, a positive finite cost [default: 0.01 J_e of the start
    /// point, the article's rule].
    #[arg(long, value_parser = parse_threshold, allow_negative_numbers = true)]
    threshold: Option<f64>,
    /// Size of the coarse global sample (Halton points) before Nelder-Mead.
    #[arg(long, default_value_t = 64)]
    coarse: usize,
    /// Nelder-Mead searches side by side, at least 1 [default: one per core].
    #[arg(long, value_parser = parse_count)]
    starts: Option<usize>,
    /// Skip the A-F comparison of the tuned LQ-RVI against LQI.
    #[arg(long)]
    no_compare: bool,
    /// Compare against an LQI tuned by the same search with the same budget (Q and R only),
    /// instead of the preset's untuned LQI.
    #[arg(long)]
    fair: bool,
    /// Output folder.
    #[arg(long, default_value = "out/tune")]
    out: PathBuf,
}

/// Options of `sensitivity`.
#[derive(clap::Args)]
struct SensitivityArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Nominal Ka [default: the controller's, 8.18].
    #[arg(long)]
    ka: Option<f64>,
    /// Nominal alpha_max [default: 36.8].
    #[arg(long)]
    alpha_max: Option<f64>,
    /// Nominal delta_max [default: 25.6].
    #[arg(long)]
    delta_max: Option<f64>,
    /// Output folder.
    #[arg(long, default_value = "out/sensitivity")]
    out: PathBuf,
}

/// Run options for experiment A with LQ-RVI on the model (tuning and sensitivity); `owned`:
/// the controller's variables the command sets itself, refused in --controller-set.
fn model_options(
    root: &std::path::Path,
    m: &ModelArgs,
    owned: &[run::settings::Owned],
) -> Result<run::RunOptions, String> {
    use run::overrides::{users, Target};
    let dist = m.dist.clone().unwrap_or_else(|| root.join("dist"));
    let controller =
        run::settings::check::<vtol_fmi::controller::LqRviController>("--controller-set", &m.controller_set, owned)?;
    let signals = run::settings::check::<vtol_fmi::scenario::ScenarioSignals>(
        "--signals-set",
        &m.signals_set,
        run::settings::SIGNALS_OWNED,
    )?;
    Ok(run::RunOptions {
        scenarios: vec![vtol_fmi::scenario::ScenarioId::A],
        controllers: vec![run::presets::Controller::LqRvi],
        preset: m.preset,
        rvi_form: item(&m.rvi_form)?,
        master: run::cosim::Master::GaussSeidel,
        plant_fmu: dist.join("AeroPendulum.fmu"),
        plant_model: m.plant_model,
        plant_extra: vec![],
        plant_strings: vec![],
        lqrvi_extra: run::settings::values(&controller),
        lqi_extra: vec![],
        signals_extra: run::settings::values(&signals),
        dist,
        fmi: master::Fmi::V2,
        duration: run::DURATION,
        overrides: [users(Target::Controller, &controller), users(Target::Signals, &signals)].concat(),
        ignored: vec![],
        tuned: None,
        realtime: None,
        landing: None,
    })
}

fn default_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Accepts an enumeration's item names (from the model's declaration, listed in --help).
pub(crate) fn item_parser(names: Vec<&'static str>) -> clap::builder::PossibleValuesParser {
    clap::builder::PossibleValuesParser::new(names)
}

/// An item the parser above accepted.
fn item<E: std::str::FromStr<Err = String>>(name: &str) -> Result<E, String> {
    name.parse()
}

fn run(cli: Cli) -> Result<run::summary::Exit, String> {
    let root = cli.root.unwrap_or_else(default_root);
    let root = root.canonicalize().map_err(|e| format!("workspace root {}: {e}", root.display()))?;
    let specs = catalogue::all();
    if matches!(cli.command, Cmd::Build { .. } | Cmd::Xml { .. } | Cmd::Doc { .. }) {
        catalogue::check_all(&specs)?;
    }
    let done: Result<(), String> = match cli.command {
        Cmd::Build { out, portable, integer_enumerations } => {
            let out = out.unwrap_or_else(|| PathBuf::from(if integer_enumerations { "dist-integer" } else { "dist" }));
            let dist = if out.is_absolute() { out } else { root.join(out) };
            let layout = Layout { root, dist };
            let xmls = specs.iter().map(|s| package::check_drift(&layout, s)).collect::<Result<Vec<_>, _>>()?;
            let build = if portable { package::Build::Portable } else { package::Build::Host };
            package::cargo_build(&layout, &specs, build)?;
            for (spec, d) in specs.iter().zip(&xmls) {
                if integer_enumerations {
                    let xml = (spec.xml_integer)();
                    println!("packaged {}", package::pack(&layout, spec, &xml, build)?.display());
                    continue;
                }
                println!("packaged {}", package::pack(&layout, spec, &d.fmi2, build)?.display());
                println!("packaged {}", package::pack3(&layout, spec, d, build)?.display());
            }
            let manifest = layout.dist.join("catalogue.json");
            std::fs::write(&manifest, catalogue::manifest(&specs))
                .map_err(|e| format!("cannot write {}: {e}", manifest.display()))?;
            // The loops of both standards' FMUs (dist-integer/ has FMI 2.0 FMUs only).
            let fmi3 = layout.dist.join("fmi3");
            let dirs = if integer_enumerations { vec![&layout.dist] } else { vec![&layout.dist, &fmi3] };
            for dir in dirs {
                println!("packaged {}", ssp::pack_model_loop(dir)?.display());
                println!("packaged {}", ssp::pack_rig_loop(dir)?.display());
            }
            Ok(())
        }
        Cmd::Run(args) => return run::command::run_command(&root, args),
        Cmd::Report { dir } => return run::rebuild::report_command(&dir),
        Cmd::Tune(a) => {
            let base = model_options(&root, &a.model, run::settings::TUNE_OWNED)?;
            let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
            let limits = tune::search::Limits {
                k_max: a.k_max,
                coarse: a.coarse,
                starts: a.starts.unwrap_or(cores),
                threshold: a.threshold,
                replicate: None,
            };
            let out = a.out;
            if a.fair && a.no_compare {
                return Err("--fair tunes an LQI for the A-F comparison, which --no-compare skips: drop one".into());
            }
            tune::tune(&base, limits, &out, !a.no_compare, a.fair)
        }
        Cmd::Linearize { fmu, at, free, out } => {
            let out = out.unwrap_or_else(linearize::default_out);
            linearize::linearize(&linearize::LinearizeOptions { fmu, at, free, out })
        }
        Cmd::Study { quick, dist, out, plan, job, results, merge, redraw } => {
            let abs = |p: PathBuf| p;
            let dist = dist.unwrap_or_else(|| root.join("dist"));
            let mode = match (plan, job, results, merge) {
                _ if redraw.is_some() => study::Mode::Redraw(redraw.unwrap_or_default()),
                (Some(dir), ..) => study::Mode::Plan(abs(dir)),
                (None, Some(batch), Some(results), _) => study::Mode::Job { batch: abs(batch), results: abs(results) },
                (None, None, None, Some(dir)) => study::Mode::Merge(abs(dir)),
                (None, None, Some(_), _) => return Err("--results goes with --job".into()),
                _ => study::Mode::Local,
            };
            study::study(&study::StudyOptions { quick, dist }, &mode, &out)
        }
        Cmd::Sensitivity(a) => {
            let base = model_options(&root, &a.model, run::settings::SENSITIVITY_OWNED)?;
            let out = a.out;
            tune::sensitivity(&base, tune::nominal([a.ka, a.alpha_max, a.delta_max]), &out)
        }
        Cmd::BenchPythonChild { pythonfmu, ours, steps } => bench::python_child(&pythonfmu, &ours, steps),
        Cmd::Bench { steps, rig_steps, live_view_steps, live_view_only, python, no_python, out } => {
            let dist = root.join("dist");
            let opts = run::RunOptions {
                scenarios: vtol_fmi::scenario::ScenarioId::ALL.to_vec(),
                controllers: vec![run::presets::Controller::Lqi, run::presets::Controller::LqRvi],
                preset: run::presets::Preset::Calibrated,
                rvi_form: run::presets::RviForm::Recursive,
                master: run::cosim::Master::GaussSeidel,
                plant_fmu: dist.join("AeroPendulum.fmu"),
                plant_model: run::presets::PlantModel::Linear,
                plant_extra: vec![],
                plant_strings: vec![],
                lqrvi_extra: vec![],
                lqi_extra: vec![],
                signals_extra: vec![],
                dist,
                fmi: master::Fmi::V2,
                duration: run::DURATION,
                overrides: vec![],
                ignored: vec![],
                tuned: None,
                realtime: None,
                landing: None,
            };
            let python = (!no_python).then(|| bench::default_python(&root, python));
            let bo =
                bench::BenchOptions { steps, rig_steps, live_view_steps, live_view_only, python, root: root.clone() };
            bench::bench(&opts, &bo, &out)
        }
        Cmd::Doc { write } => {
            for s in &specs {
                if write {
                    let page = root.join(catalogue::reference_page(s.identifier));
                    let text = std::fs::read_to_string(&page).map_err(|e| format!("{}: {e}", page.display()))?;
                    let text = catalogue::with_table(&text, s)
                        .ok_or_else(|| format!("{}: no <!-- variables:{} --> markers", page.display(), s.identifier))?;
                    std::fs::write(&page, text).map_err(|e| format!("{}: {e}", page.display()))?;
                    eprintln!("wrote {}", page.display());
                } else {
                    println!("{}\n", catalogue::table_block(s));
                }
            }
            Ok(())
        }
        Cmd::Xml { write, renumber } => {
            let layout = Layout { dist: root.join("dist"), root };
            if write {
                package::write_committed_xml(&layout, &specs, renumber)
            } else {
                for s in &specs {
                    print!("{}", (s.xml)());
                }
                Ok(())
            }
        }
    };
    done.map(|()| run::summary::Exit::ok())
}

pub(crate) fn parse_assignment(s: &str) -> Result<(String, String), String> {
    let (k, v) = s.split_once('=').ok_or_else(|| format!("'{s}' is not NAME=VALUE"))?;
    Ok((k.trim().to_string(), v.trim().to_string()))
}

/// A run's length: a positive, finite number of seconds, at least one step, at most
/// `MAX_STEPS` steps (checked before anything is allocated or written).
pub(crate) fn parse_duration(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(d) if d.is_finite() && d > 0.0 => {
            let steps = (d / run::STEP).round();
            if d < run::STEP * (1.0 - 1e-9) {
                Err(format!("{d} s is shorter than one {} ms step", run::STEP * 1e3))
            } else if steps > MAX_STEPS {
                Err(format!(
                    "{} s is {} steps, more than {MAX_STEPS:.0} ({:.0} days; each run's CSV would take about {} GB)",
                    claims::g(d, 6),
                    claims::g(steps, 6),
                    MAX_STEPS * run::STEP / 86400.0,
                    claims::g(steps * run::command::CSV_BYTES_PER_ROW / 1e9, 3)
                ))
            } else {
                Ok(d)
            }
        }
        Ok(d) => Err(format!("{d} is not a positive, finite number of seconds")),
        Err(e) => Err(format!("'{s}': {e}")),
    }
}

/// A count of at least 1.
fn parse_count(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        Ok(n) => Err(format!("{n}: at least 1")),
        Err(e) => Err(format!("'{s}': {e}")),
    }
}

/// A tuning's stop threshold: a positive, finite cost.
fn parse_threshold(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(t) if t.is_finite() && t > 0.0 => Ok(t),
        Ok(t) => Err(format!("{t} is not a positive, finite cost")),
        Err(e) => Err(format!("'{s}': {e}")),
    }
}

/// The longest run: a billion steps (23 days at 500 Hz).
const MAX_STEPS: f64 = 1e9;

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(exit) => {
            if let Some(note) = exit.note {
                run::console::err(&format!("fmu-build: {note}"));
            }
            ExitCode::from(exit.code)
        }
        Err(e) => {
            run::console::err(&format!("fmu-build: error: {e}"));
            ExitCode::FAILURE
        }
    }
}
