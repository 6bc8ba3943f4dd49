//! Loading packaged FMUs the way a master does, FMI 2.0 (through the fmi-rs importer) or
//! FMI 3.0 (`fmi3`), behind one interface, so the runner drives either generation with the
//! same code and ordering.

pub mod fmi2;
pub mod fmi3;
pub mod messages;

/// Whether the user sees an FMU's events (status OK messages) beside its problems: the rig
/// adapter's (the port it chose, the firmware, the round trip, the stop) matter at the rig.
fn shows_events(identifier: &str) -> bool {
    identifier == "RigAdapter"
}

use std::io::Read;
use std::path::Path;

/// Which FMI a packaged FMU is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Fmi {
    /// FMI 2.0 (`dist/<Name>.fmu`).
    #[value(name = "2")]
    V2,
    /// FMI 3.0 (`dist/fmi3/<Name>.fmu`).
    #[value(name = "3")]
    V3,
}

impl Fmi {
    /// The folder of this generation's FMUs under `dist`.
    pub fn dir(self, dist: &Path) -> std::path::PathBuf {
        match self {
            Fmi::V2 => dist.to_path_buf(),
            Fmi::V3 => dist.join("fmi3"),
        }
    }

    /// "FMI 2.0" or "FMI 3.0".
    pub fn label(self) -> &'static str {
        match self {
            Fmi::V2 => "FMI 2.0",
            Fmi::V3 => "FMI 3.0",
        }
    }
}

/// Reads every entry of the archive (each checked against its CRC-32), so that a damaged
/// FMU is named with the entry that is damaged, not with an unzip tool's generic failure.
pub fn check_archive(path: &Path) -> Result<(), String> {
    let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| {
        format!("{}: not a readable FMU (zip) archive: {e}; rebuild it (fmu-build build)", path.display())
    })?;
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(|e| {
            format!("{}: entry {i} of the archive is damaged: {e}; rebuild it (fmu-build build)", path.display())
        })?;
        let name = entry.name().map(|n| n.into_owned()).unwrap_or_else(|_| format!("entry {i}"));
        std::io::copy(&mut entry, &mut std::io::sink()).map_err(|e| {
            format!("{}: {name} in the archive is damaged ({e}); rebuild it (fmu-build build)", path.display())
        })?;
    }
    Ok(())
}

/// Loads `binary` (an unzipped FMU's shared library) once, so that one that cannot load is
/// named with the FMU and the loader's own reason.
pub fn check_binary(fmu: &Path, binary: &Path, inside: &str) -> Result<(), String> {
    crate::binary::Binary::load(binary, inside, &fmu.display().to_string()).map(|_| ())
}

/// The fmiVersion of a packaged FMU, read from its modelDescription.xml.
fn version_of(path: &Path) -> Result<Fmi, String> {
    let file = std::fs::File::open(path).map_err(|e| {
        format!(
            "{}: {e}: `cargo run --release -p fmu-build -- build` makes the FMUs (or pass --dist FOLDER where \
             they are)",
            path.display()
        )
    })?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .map_err(|e| format!("{}: modelDescription.xml: {e}", path.display()))?
        .read_to_string(&mut xml)
        .map_err(|e| format!("{}: modelDescription.xml: {e}", path.display()))?;
    Ok(if xml.contains("fmiVersion=\"3.") { Fmi::V3 } else { Fmi::V2 })
}

/// One packaged FMU of either generation, unzipped; instances are made from it.
pub enum Archive {
    /// FMI 2.0 (both boxed: they are large, and a run opens three).
    V2(Box<fmi2::Archive>),
    /// FMI 3.0.
    V3(Box<fmi3::Archive>),
}

impl Archive {
    /// Unzips and reads `path`, FMI 2.0 or 3.0 as its modelDescription says.
    pub fn open(path: &Path) -> Result<Archive, String> {
        let version = version_of(path)?;
        check_archive(path)?;
        match version {
            Fmi::V2 => fmi2::Archive::open(path).map(|a| Archive::V2(Box::new(a))),
            Fmi::V3 => fmi3::Archive::open(path).map(|a| Archive::V3(Box::new(a))),
        }
    }

    /// The FMI 2.0 archive, if this is one (for the C host's benchmark, which dlopens it).
    pub fn as_fmi2(&self) -> Option<&fmi2::Archive> {
        match self {
            Archive::V2(a) => Some(a),
            Archive::V3(_) => None,
        }
    }

    /// (modelIdentifier, GUID or instantiationToken): which FMU ran, exactly.
    pub fn identity(&self) -> (String, String) {
        match self {
            Archive::V2(a) => (a.identifier().to_string(), a.guid().to_string()),
            Archive::V3(a) => (a.identifier().to_string(), a.token()),
        }
    }

    /// Its unzipped binary.
    pub fn binary(&self) -> std::path::PathBuf {
        match self {
            Archive::V2(a) => a.dir().join("binaries").join("linux64").join(format!("{}.so", a.identifier())),
            Archive::V3(a) => a.binary().to_path_buf(),
        }
    }

    /// A new Co-Simulation instance.
    pub fn instantiate(&self, name: &str) -> Result<Instance<'_>, String> {
        self.instantiate_with(name, true)
    }

    /// A new Co-Simulation instance; `events`: show its events when its FMU's are shown (the
    /// rig's, except those of the monitor that waits for the arm to rest).
    pub fn instantiate_with(&self, name: &str, events: bool) -> Result<Instance<'_>, String> {
        match self {
            Archive::V2(a) => a.instantiate(name, events).map(Instance::V2),
            Archive::V3(a) => a.instantiate(name, events).map(|i| Instance::V3(i, a)),
        }
    }
}

/// A running instance of either generation.
pub enum Instance<'a> {
    /// FMI 2.0.
    V2(fmi2::Instance<'a>),
    /// FMI 3.0, with its archive for names.
    V3(fmi3::Instance<'a>, &'a fmi3::Archive),
}

impl Instance<'_> {
    /// The value reference of `name`, or an error naming the FMU and the variable.
    pub fn vr(&self, name: &str) -> Result<u32, String> {
        match self {
            Instance::V2(i) => i.vr(name),
            Instance::V3(_, a) => {
                a.var(name).map(|(vr, _)| *vr).ok_or_else(|| format!("{} has no variable '{name}'", a.identifier()))
            }
        }
    }

    /// Whether the FMU has a variable of that name.
    pub fn has(&self, name: &str) -> bool {
        self.vr(name).is_ok()
    }

    /// Start time, start values by name, enter and exit initialisation mode.
    pub fn initialize(&self, start: f64, stop: Option<f64>, params: &[(&str, f64)]) -> Result<(), String> {
        self.enter(start, stop, params, &[])?;
        self.exit_initialization()
    }

    /// Enters initialisation mode and sets the start values by name; the instance stays in
    /// initialisation mode, where a master resolves the initial loop.
    pub fn enter(
        &self,
        start: f64,
        stop: Option<f64>,
        params: &[(&str, f64)],
        strings: &[(&str, &str)],
    ) -> Result<(), String> {
        match self {
            Instance::V2(i) => i.enter(start, stop, params, strings),
            Instance::V3(i, a) => {
                i.enter_initialization(start, stop)?;
                let var =
                    |name: &str| a.var(name).ok_or_else(|| format!("{} has no variable '{name}'", a.identifier()));
                for (name, value) in strings {
                    i.set_string(var(name)?.0, value, &format!("setting {name} = {value}"))?;
                }
                for (name, value) in params {
                    let (vr, tag) = var(name)?;
                    i.set_by_type(*vr, tag, *value, &format!("setting {name} = {value}"))?;
                }
                Ok(())
            }
        }
    }

    /// Ends initialisation mode.
    pub fn exit_initialization(&self) -> Result<(), String> {
        match self {
            Instance::V2(i) => i.exit_initialization(),
            Instance::V3(i, _) => i.exit_initialization(),
        }
    }

    /// Sets Real (Float64) values.
    pub fn set(&self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        match self {
            Instance::V2(i) => i.set(vrs, values),
            Instance::V3(i, _) => i.set(vrs, values),
        }
    }

    /// Gets Real (Float64) values into `out`.
    pub fn get(&self, vrs: &[u32], out: &mut [f64]) -> Result<(), String> {
        match self {
            Instance::V2(i) => i.get(vrs, out),
            Instance::V3(i, _) => i.get(vrs, out),
        }
    }

    /// An Integer or Enumeration variable by name.
    pub fn get_integer(&self, name: &str) -> Result<i64, String> {
        match self {
            Instance::V2(i) => i.get_integer(name),
            Instance::V3(i, a) => {
                let (vr, tag) = a.var(name).ok_or_else(|| format!("{} has no variable '{name}'", a.identifier()))?;
                i.get_integer(*vr, tag)
            }
        }
    }

    /// Gets Integer (Int32) values into `out`.
    pub fn get_integers(&self, vrs: &[u32], out: &mut [i32]) -> Result<(), String> {
        match self {
            Instance::V2(i) => i.get_integers(vrs, out),
            Instance::V3(i, _) => i.get_int32s(vrs, out),
        }
    }

    /// One communication step.
    pub fn step(&self, t: f64, h: f64) -> Result<(), String> {
        match self {
            Instance::V2(i) => i.step(t, h),
            Instance::V3(i, _) => i.step(t, h),
        }
    }

    /// Terminate (errors are reported by the FMU's log; the instance is freed on drop).
    pub fn terminate(&self) {
        match self {
            Instance::V2(i) => i.terminate(),
            Instance::V3(i, _) => i.terminate(),
        }
    }
}
