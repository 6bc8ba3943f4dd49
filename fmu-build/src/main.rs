//! `fmu-build`: builds and packages the project's FMUs.

mod bench;
mod catalogue;
mod master;
mod package;
mod run;
mod ssp;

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
        /// Output folder for the .fmu files.
        #[arg(long, default_value = "dist")]
        out: PathBuf,
    },
    /// Print the markdown tables of every FMU's variables (as in the README).
    Doc,
    /// Measure per-step cost, the suite, instance scaling; write BENCHMARKS.md.
    Bench {
        /// Steps per per-step measurement.
        #[arg(long, default_value_t = 200_000)]
        steps: u64,
        /// Where to write the report.
        #[arg(long, default_value = "BENCHMARKS.md")]
        out: PathBuf,
    },
    /// Run the article's experiments through the packaged FMUs: tables, CSVs, plots, report.
    Run(RunArgs),
    /// Print the generated modelDescription.xml files, or write them to modelDescription/.
    Xml {
        /// Overwrite modelDescription/<Name>.xml with the generated XML.
        #[arg(long)]
        write: bool,
    },
}

/// Options of `run`.
#[derive(clap::Args)]
struct RunArgs {
    /// Scenario: A..F or all.
    #[arg(long, default_value = "all")]
    scenario: String,
    /// Controller.
    #[arg(long, value_enum, default_value = "both")]
    controller: ControllerChoice,
    /// Plant strength and gains.
    #[arg(long, value_enum, default_value = "calibrated")]
    preset: run::presets::Preset,
    /// Reading of Eq. 37.
    #[arg(long, value_enum, default_value = "recursive")]
    rvi_form: run::presets::RviForm,
    /// Master algorithm.
    #[arg(long, value_enum, default_value = "gauss-seidel")]
    master: run::cosim::Master,
    /// The plant: the AeroPendulum model, or the rig through RigAdapter.
    #[arg(long, value_enum, default_value = "model")]
    plant: PlantChoice,
    /// The rig's serial device (with --plant rig), e.g. the path rig-emulator prints.
    #[arg(long)]
    port: Option<String>,
    /// Extra plant start values, NAME=VALUE, repeatable (e.g. arm_delay=0.05 for the emulator).
    #[arg(long = "plant-set", value_parser = parse_assignment)]
    plant_set: Vec<(String, f64)>,
    /// Output folder.
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Folder of the packaged FMUs.
    #[arg(long, default_value = "dist")]
    dist: PathBuf,
    /// Length of each experiment, s.
    #[arg(long, default_value_t = run::DURATION)]
    duration: f64,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum ControllerChoice {
    Lqi,
    Lqrvi,
    Both,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum PlantChoice {
    Model,
    Rig,
}

fn default_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn run(cli: Cli) -> Result<(), String> {
    let root = cli.root.unwrap_or_else(default_root);
    let root = root.canonicalize().map_err(|e| format!("workspace root {}: {e}", root.display()))?;
    let specs = catalogue::all();
    match cli.command {
        Cmd::Build { out } => {
            let dist = if out.is_absolute() { out } else { root.join(out) };
            let layout = Layout { root, dist };
            let xmls = specs.iter().map(|s| package::check_drift(&layout, s)).collect::<Result<Vec<_>, _>>()?;
            package::cargo_build(&layout, &specs)?;
            for (spec, xml) in specs.iter().zip(&xmls) {
                let path = package::pack(&layout, spec, xml)?;
                println!("packaged {}", path.display());
            }
            println!("packaged {}", ssp::pack_model_loop(&layout.dist)?.display());
            println!("packaged {}", ssp::pack_rig_loop(&layout.dist)?.display());
            Ok(())
        }
        Cmd::Run(args) => run_command(&root, args),
        Cmd::Bench { steps, out } => {
            let dist = root.join("dist");
            let opts = run::RunOptions {
                scenarios: vtol_fmi::scenario::ScenarioId::ALL.to_vec(),
                controllers: vec![run::presets::Controller::Lqi, run::presets::Controller::Lqrvi],
                preset: run::presets::Preset::Calibrated,
                rvi_form: run::presets::RviForm::Recursive,
                master: run::cosim::Master::GaussSeidel,
                plant_fmu: dist.join("AeroPendulum.fmu"),
                plant_extra: vec![],
                plant_strings: vec![],
                dist,
                duration: run::DURATION,
            };
            let out = if out.is_absolute() { out } else { root.join(out) };
            bench::bench(&opts, &out, steps)
        }
        Cmd::Doc => {
            for s in &specs {
                println!("<!-- variables:{} -->\n{}<!-- /variables -->\n", s.identifier, (s.doc)());
            }
            Ok(())
        }
        Cmd::Xml { write } => {
            let layout = Layout { dist: root.join("dist"), root };
            if write {
                package::write_committed_xml(&layout, &specs)
            } else {
                for s in &specs {
                    print!("{}", (s.xml)());
                }
                Ok(())
            }
        }
    }
}

fn parse_assignment(s: &str) -> Result<(String, f64), String> {
    let (k, v) = s.split_once('=').ok_or_else(|| format!("'{s}' is not NAME=VALUE"))?;
    let v = v.trim().parse::<f64>().map_err(|e| format!("'{s}': {e}"))?;
    Ok((k.trim().to_string(), v))
}

fn run_command(root: &std::path::Path, args: RunArgs) -> Result<(), String> {
    use run::presets::Controller;
    use vtol_fmi::scenario::ScenarioId;
    let scenarios = if args.scenario.eq_ignore_ascii_case("all") {
        ScenarioId::ALL.to_vec()
    } else {
        args.scenario
            .split(',')
            .map(|s| ScenarioId::from_letter(s.trim()).ok_or_else(|| format!("unknown scenario '{s}' (A..F or all)")))
            .collect::<Result<_, _>>()?
    };
    let controllers = match args.controller {
        ControllerChoice::Lqi => vec![Controller::Lqi],
        ControllerChoice::Lqrvi => vec![Controller::Lqrvi],
        ControllerChoice::Both => vec![Controller::Lqi, Controller::Lqrvi],
    };
    let rel = |p: PathBuf| if p.is_absolute() { p } else { root.join(p) };
    let dist = rel(args.dist);
    let (plant_fmu, plant_strings) = match args.plant {
        PlantChoice::Model => (dist.join("AeroPendulum.fmu"), vec![]),
        PlantChoice::Rig => {
            let port = args.port.ok_or("--plant rig needs --port PATH (the rig, or the path rig-emulator prints)")?;
            (dist.join("RigAdapter.fmu"), vec![("port".to_string(), port)])
        }
    };
    let opts = run::RunOptions {
        scenarios,
        controllers,
        preset: args.preset,
        rvi_form: args.rvi_form,
        master: args.master,
        plant_fmu,
        plant_extra: args.plant_set,
        plant_strings,
        dist,
        duration: args.duration,
    };
    run::suite::run_suite(&opts, &rel(args.out))
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-build: error: {e}");
            ExitCode::FAILURE
        }
    }
}
