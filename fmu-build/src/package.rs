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

use crate::catalogue::FmuSpec;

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

    fn target_dir(&self) -> PathBuf {
        std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| self.root.join("target"))
    }

    /// The portable build's own target folder: zigbuild's linker settings apply to the host
    /// triple too, so sharing target/ would rebuild the host's build scripts every time.
    fn portable_target_dir(&self) -> PathBuf {
        self.target_dir().join("portable")
    }

    /// Where the cdylib of `spec` is after the build.
    fn binary(&self, spec: &FmuSpec, build: Build) -> PathBuf {
        let file = format!("lib{}.so", spec.lib_name);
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
        cmd.args(["-p", s.package]);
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

/// Fails with a clear message when the generated XML differs from the committed one.
pub fn check_drift(layout: &Layout, spec: &FmuSpec) -> Result<String, String> {
    let generated = (spec.xml)();
    let path = layout.committed_xml(spec.identifier);
    let committed = fs::read_to_string(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    if committed != generated {
        return Err(format!(
            "{} differs from the XML generated from the code; if the interface change is \
             intended, run `cargo run --release -p fmu-build -- xml --write` and commit it",
            path.display()
        ));
    }
    Ok(generated)
}

/// Writes the generated XML of every FMU to modelDescription/.
pub fn write_committed_xml(layout: &Layout, specs: &[FmuSpec]) -> Result<(), String> {
    for spec in specs {
        let path = layout.committed_xml(spec.identifier);
        if let Some(dir) = path.parent() {
            fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        }
        fs::write(&path, (spec.xml)()).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// Packs one FMU archive and returns its path.
pub fn pack(layout: &Layout, spec: &FmuSpec, xml: &str, build: Build) -> Result<PathBuf, String> {
    let so = layout.binary(spec, build);
    let binary = fs::read(&so).map_err(|e| format!("cannot read {}: {e}", so.display()))?;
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
