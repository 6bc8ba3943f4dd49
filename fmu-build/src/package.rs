//! Builds the FMU binaries with Cargo and packs them into `.fmu` archives (FMI 2.0 section
//! 2.3: modelDescription.xml and model.png at the root, `binaries/linux64/<modelIdentifier>.so`,
//! `documentation/index.html`). The portable build links against a glibc 2.17 baseline (the
//! manylinux2014 level) with cargo-zigbuild, so the binaries load on RHEL/Rocky 8, Ubuntu
//! 20.04, Debian 11 and later; the plain build needs only the Rust toolchain.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::catalogue::{FmuSpec, Standard};

/// Where things are.
pub struct Layout {
    /// The workspace root (holds Cargo.toml and modelDescription/).
    pub root: PathBuf,
    /// Where `.fmu` files are written.
    pub dist: PathBuf,
}

impl Layout {
    /// The committed modelDescription of an FMU.
    pub fn committed_xml(&self, id: &str) -> PathBuf {
        self.root.join("modelDescription").join(format!("{id}.xml"))
    }

    /// The committed FMI 3.0 modelDescription of an FMU.
    pub fn committed_xml3(&self, id: &str) -> PathBuf {
        self.root.join("modelDescription").join("fmi3").join(format!("{id}.xml"))
    }

    /// The committed FMI 3.0 terminalsAndIcons.xml of an FMU.
    pub fn committed_terminals3(&self, id: &str) -> PathBuf {
        self.root.join("modelDescription").join("fmi3").join(format!("{id}.terminalsAndIcons.xml"))
    }

    fn target_dir(&self) -> PathBuf {
        std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| self.root.join("target"))
    }

    /// The portable build's own target folder: zigbuild's linker settings apply to the host
    /// triple too, so sharing target/ would rebuild the host's build scripts every time.
    fn portable_target_dir(&self) -> PathBuf {
        self.target_dir().join("portable")
    }

    /// Where the cdylib of `spec` is after the build.
    fn binary(&self, lib_name: &str, build: Build) -> PathBuf {
        let file = format!("lib{lib_name}.so");
        match build {
            Build::Host => self.target_dir().join("release").join(file),
            Build::Portable => self.portable_target_dir().join(HOST_TRIPLE).join("release").join(file),
        }
    }
}

/// Which binaries to build and pack.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Build {
    /// This machine's toolchain and glibc (the README's main command; Rust toolchain only).
    Host,
    /// cargo-zigbuild against glibc 2.17, fully stripped: the binaries a release ships.
    Portable,
}

const HOST_TRIPLE: &str = "x86_64-unknown-linux-gnu";
/// The glibc baseline of the portable build (manylinux2014).
pub const PORTABLE_GLIBC: &str = "2.17";

/// Compiles the cdylibs of `specs` in release mode.
pub fn cargo_build(layout: &Layout, specs: &[FmuSpec], build: Build) -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(&layout.root);
    match build {
        Build::Host => {
            cmd.args(["build", "--release", "--locked"]);
        }
        Build::Portable => {
            let target = format!("{HOST_TRIPLE}.{PORTABLE_GLIBC}");
            cmd.args(["zigbuild", "--release", "--locked", "--target", &target]);
            cmd.env("CARGO_TARGET_DIR", layout.portable_target_dir());
        }
    }
    for s in specs {
        cmd.args(["-p", &s.package(Standard::Fmi2), "-p", &s.package(Standard::Fmi3)]);
    }
    // Cargo reports on stderr; keep our stdout for results.
    let status = cmd.status().map_err(|e| format!("cannot run cargo: {e}"))?;
    if status.success() {
        Ok(())
    } else if build == Build::Portable {
        Err(format!(
            "cargo zigbuild failed ({status}); --portable needs cargo-zigbuild and zig on PATH: \
             `pip install cargo-zigbuild ziglang` (tests/run.sh installs both into .venv)"
        ))
    } else {
        Err(format!("cargo build failed ({status})"))
    }
}

/// The generated descriptions of one FMU, checked against the committed ones.
pub struct Descriptions {
    /// FMI 2.0 modelDescription.xml.
    pub fmi2: String,
    /// FMI 3.0 modelDescription.xml.
    pub fmi3: String,
    /// FMI 3.0 terminalsAndIcons.xml, if the model has a terminal.
    pub terminals: Option<String>,
}

/// Fails with a clear message when a generated description differs from the committed one.
pub fn check_drift(layout: &Layout, spec: &FmuSpec) -> Result<Descriptions, String> {
    let terminals = (spec.fmi3.terminals)();
    if let Some(t) = &terminals {
        same_as_committed(&layout.committed_terminals3(spec.identifier), t)?;
    }
    Ok(Descriptions {
        fmi2: same_as_committed(&layout.committed_xml(spec.identifier), &(spec.xml)())?,
        fmi3: same_as_committed(&layout.committed_xml3(spec.identifier), &(spec.fmi3.xml)())?,
        terminals,
    })
}

fn same_as_committed(path: &Path, generated: &str) -> Result<String, String> {
    let committed = fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    if committed != generated {
        return Err(format!(
            "{} differs from the XML generated from the code; if the interface change is \
             intended, run `cargo run --release -p fmu-build -- xml --write` and commit it",
            path.display()
        ));
    }
    Ok(generated.to_string())
}

/// Writes the generated XML of every FMU to modelDescription/.
pub fn write_committed_xml(layout: &Layout, specs: &[FmuSpec], renumber: bool) -> Result<(), String> {
    for spec in specs {
        let mut files = vec![
            (layout.committed_xml(spec.identifier), (spec.xml)()),
            (layout.committed_xml3(spec.identifier), (spec.fmi3.xml)()),
        ];
        // A value reference is a variable's position in its declaration: refuse a reordering
        // that would renumber variables a master already knows, unless asked to.
        for (path, text) in &files {
            let Ok(committed) = fs::read_to_string(path) else { continue };
            let moved = crate::value_refs::renumbered(&committed, text)?;
            if !moved.is_empty() && !renumber {
                return Err(format!(
                    "{} would change the value reference of {} existing variable(s): {}; masters' saved \
                     connections and parameter sets use them. Append new variables last, or pass --renumber \
                     to accept (the GUID changes with the interface)",
                    path.display(),
                    moved.len(),
                    moved.join(", ")
                ));
            }
        }
        if let Some(t) = (spec.fmi3.terminals)() {
            files.push((layout.committed_terminals3(spec.identifier), t));
        }
        for (path, text) in files {
            if let Some(dir) = path.parent() {
                fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
            }
            fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}

/// Packs one FMU archive and returns its path.
pub fn pack(layout: &Layout, spec: &FmuSpec, xml: &str, build: Build) -> Result<PathBuf, String> {
    let so = layout.binary(&spec.lib_name(Standard::Fmi2), build);
    let binary = fs::read(&so)
        .map_err(|e| format!("cannot read {} (the build of {}): {e}", so.display(), spec.crate_dir(Standard::Fmi2)))?;
    fs::create_dir_all(&layout.dist).map_err(|e| format!("cannot create {}: {e}", layout.dist.display()))?;
    let out = layout.dist.join(format!("{}.fmu", spec.identifier));
    let html = (spec.html)();
    let icon = crate::icon::png(spec.icon)?;
    let entries: Vec<(String, &[u8])> = vec![
        ("modelDescription.xml".into(), xml.as_bytes()),
        ("model.png".into(), &icon),
        (format!("binaries/linux64/{}.so", spec.identifier), &binary),
        ("documentation/index.html".into(), html.as_bytes()),
    ];
    write_zip(&out, &entries)?;
    Ok(out)
}

/// Packs the FMI 3.0 archive `dist/fmi3/<identifier>.fmu` (FMI 3.0 section 2.5.1: the
/// binary under `binaries/x86_64-linux/`, the icon and terminals under `terminalsAndIcons/`)
/// and returns its path.
pub fn pack3(layout: &Layout, spec: &FmuSpec, d: &Descriptions, build: Build) -> Result<PathBuf, String> {
    let so = layout.binary(&spec.lib_name(Standard::Fmi3), build);
    let binary = fs::read(&so)
        .map_err(|e| format!("cannot read {} (the build of {}): {e}", so.display(), spec.crate_dir(Standard::Fmi3)))?;
    let dir = layout.dist.join("fmi3");
    fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let out = dir.join(format!("{}.fmu", spec.identifier));
    let html = (spec.html)();
    let icon = crate::icon::png(spec.icon)?;
    let mut entries: Vec<(String, &[u8])> = vec![
        ("modelDescription.xml".into(), d.fmi3.as_bytes()),
        (format!("binaries/x86_64-linux/{}.so", spec.identifier), &binary),
        ("documentation/index.html".into(), html.as_bytes()),
        ("terminalsAndIcons/icon.png".into(), &icon),
    ];
    if let Some(t) = &d.terminals {
        entries.push(("terminalsAndIcons/terminalsAndIcons.xml".into(), t.as_bytes()));
    }
    write_zip(&out, &entries)?;
    Ok(out)
}

/// Writes a zip with a fixed timestamp, so the same inputs give the same archive.
pub fn write_zip(out: &Path, entries: &[(String, &[u8])]) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", out.display());
    let file = fs::File::create(out).map_err(|e| err(&e))?;
    let mut zip = ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::default())
        .unix_permissions(0o644);
    for (name, data) in entries {
        zip.start_file(name.as_str(), options).map_err(|e| err(&e))?;
        zip.write_all(data).map_err(|e| err(&e))?;
    }
    zip.finish().map_err(|e| err(&e))?;
    Ok(())
}
