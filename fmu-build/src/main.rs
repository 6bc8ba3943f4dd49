//! `fmu-build`: builds and packages the project's FMUs.

mod catalogue;
mod package;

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
    /// Print the generated modelDescription.xml files, or write them to modelDescription/.
    Xml {
        /// Overwrite modelDescription/<Name>.xml with the generated XML.
        #[arg(long)]
        write: bool,
    },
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
            Ok(())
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

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-build: error: {e}");
            ExitCode::FAILURE
        }
    }
}
