//! Loading packaged FMUs the way a master does (unzip, dlopen the binary, the C API), through
//! the fmi-rs importer, with names resolved to value references once.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use fmi_rs::fmi2::builder::FMU2Builder;
use fmi_rs::fmi2::log::Logger;
use fmi_rs::fmi2::types::fmi2Status;
use fmi_rs::fmi2::{CS, FMU2};

/// The FMUs' messages (to stderr, or to a live view: `super::messages`), without the event
/// messages of the models: the instances are made with loggingOn (an FMU logs nothing
/// otherwise, errors included: FMI 2.0 section 2.1.5), and fmi-rs's importer has no
/// fmi2SetDebugLogging to turn the logEvents category off. The rig adapter's events (the
/// port it chose, the firmware, the round trip, the stop) are shown: a user at the rig needs them.
struct StatusLogger {
    /// Show this FMU's events, prefixed with its identifier.
    events: Option<String>,
}

impl Logger for StatusLogger {
    fn log_call(&self, _status: fmi2Status, _message: &str) {}

    fn log_message(&self, status: fmi2Status, category: &str, message: &str) {
        if !matches!(status, fmi2Status::Ok | fmi2Status::Pending) {
            super::messages::emit(format!("[{status:?}] [{category}] {}", message.trim_end()), true);
        } else if let Some(who) = &self.events {
            super::messages::emit(format!("[{who}] {}", message.trim_end()), false);
        }
    }
}

/// One packaged FMU, unzipped; instances are made from it.
pub struct Archive {
    builder: FMU2Builder,
    vrs: HashMap<String, (u32, String)>,
    identifier: String,
}

impl Archive {
    /// Unzips and reads `path`.
    pub fn open(path: &Path) -> Result<Archive, String> {
        if !path.exists() {
            return Err(format!(
                "{} does not exist: `cargo run --release -p fmu-build -- build` makes the FMUs \
                 (or pass --dist FOLDER where they are)",
                path.display()
            ));
        }
        let builder = FMU2Builder::new(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        if let Some(cs) = builder.model_description.coSimulation.as_ref() {
            let inside = format!("binaries/linux64/{}.so", cs.modelIdentifier);
            super::check_binary(path, &builder.unzipdir.path().join(&inside), &inside)?;
        }
        let md = &builder.model_description;
        let vrs = md
            .modelVariables
            .iter()
            .map(|v| (v.name.clone(), (v.valueReference, v.variableType.name().to_string())))
            .collect();
        let identifier = md
            .coSimulation
            .as_ref()
            .map(|c| c.modelIdentifier.clone())
            .ok_or_else(|| format!("{} is not a co-simulation FMU", path.display()))?;
        Ok(Archive { builder, vrs, identifier })
    }

    /// A new instance (`events`: show its events where the FMU's are shown).
    pub fn instantiate(&self, name: &str, events: bool) -> Result<Instance<'_>, String> {
        let b = &self.builder;
        let cs = b.model_description.coSimulation.as_ref().ok_or_else(|| format!("{}: not CS", self.identifier))?;
        let fmu = FMU2::<CS>::new(
            b.unzipdir.path(),
            &self.identifier,
            name,
            &b.model_description.guid,
            false,
            true,
            false,
            Arc::new(StatusLogger {
                events: (events && super::shows_events(&self.identifier)).then(|| self.identifier.clone()),
            }),
            !cs.canNotUseMemoryManagementFunctions,
        )
        .map_err(|e| format!("{}: instantiate: {e}", self.identifier))?;
        Ok(Instance { archive: self, fmu, name: name.to_string(), failed: std::cell::Cell::new(false) })
    }

    /// The modelDescription as fmi-rs read it.
    pub fn model_description(&self) -> &fmi_rs::model_description::fmi2::ModelDescription {
        &self.builder.model_description
    }

    /// The value reference of a variable, if the FMU has it.
    pub fn vr(&self, name: &str) -> Option<u32> {
        self.vrs.get(name).map(|(vr, _)| *vr)
    }

    /// The modelIdentifier.
    pub fn identifier(&self) -> &str {
        &self.identifier
    }

    /// The GUID of its modelDescription.
    pub fn guid(&self) -> &str {
        &self.builder.model_description.guid
    }

    /// Where it is unzipped.
    pub fn dir(&self) -> &Path {
        self.builder.unzipdir.path()
    }

    /// The value references of every Real output, in declaration order.
    pub fn outputs(&self) -> Vec<u32> {
        self.builder
            .model_description
            .modelVariables
            .iter()
            .filter(|v| format!("{:?}", v.causality).eq_ignore_ascii_case("output") && v.variableType.name() == "Real")
            .map(|v| v.valueReference)
            .collect()
    }

    /// Whether a variable is a Boolean (set from a number: 0 is false).
    fn is_boolean(&self, name: &str) -> bool {
        self.vrs.get(name).is_some_and(|(_, t)| t == "Boolean")
    }

    /// Whether a variable is an Integer or Enumeration.
    fn is_integer(&self, name: &str) -> bool {
        self.vrs.get(name).is_some_and(|(_, t)| t == "Integer" || t == "Enumeration")
    }
}

/// A running instance.
pub struct Instance<'a> {
    archive: &'a Archive,
    fmu: Arc<FMU2<CS>>,
    name: String,
    /// A call returned fmi2Error or fmi2Fatal: FMI 2.0 (section 2.1.3's state machine) then
    /// allows only fmi2FreeInstance, fmi2Reset and the getters, so no fmi2Terminate follows.
    failed: std::cell::Cell<bool>,
}

impl Instance<'_> {
    /// Ok for fmi2OK and fmi2Warning, else the error naming the call (and, for fmi2Error or
    /// fmi2Fatal, the instance marked failed).
    fn check(&self, status: fmi2Status, what: &str) -> Result<(), String> {
        match status {
            fmi2Status::Ok | fmi2Status::Warning => Ok(()),
            other => {
                if matches!(other, fmi2Status::Error | fmi2Status::Fatal) {
                    self.failed.set(true);
                }
                Err(super::messages::call_failed(&self.name, what, &format!("{other:?}")))
            }
        }
    }

    /// The value reference of `name`, or an error naming the FMU and the variable.
    pub fn vr(&self, name: &str) -> Result<u32, String> {
        self.archive.vr(name).ok_or_else(|| format!("{} has no variable '{name}'", self.archive.identifier))
    }

    /// setupExperiment, enter initialisation mode and set the start values by name; the
    /// instance stays in initialisation mode, where a master resolves the initial loop
    /// (get after set is allowed there, FMI 2.0 section 4.2.4).
    pub fn enter(
        &self,
        start: f64,
        stop: Option<f64>,
        params: &[(&str, f64)],
        strings: &[(&str, &str)],
    ) -> Result<(), String> {
        self.check(self.fmu.setupExperiment(None, start, stop), "fmi2SetupExperiment")?;
        self.check(self.fmu.enterInitializationMode(), "fmi2EnterInitializationMode")?;
        for (name, value) in strings {
            let vr = self.vr(name)?;
            self.check(self.fmu.setString(&[vr], &[value]), &format!("setting {name} = {value}"))?;
        }
        for (name, value) in params {
            let vr = self.vr(name)?;
            let status = if self.archive.is_integer(name) {
                self.fmu.setInteger(&[vr], &[*value as i32])
            } else if self.archive.is_boolean(name) {
                self.fmu.setBoolean(&[vr], &[i32::from(*value != 0.0)])
            } else {
                self.fmu.setReal(&[vr], &[*value])
            };
            self.check(status, &format!("setting {name} = {value}"))?;
        }
        Ok(())
    }

    /// fmi2ExitInitializationMode.
    pub fn exit_initialization(&self) -> Result<(), String> {
        self.check(self.fmu.exitInitializationMode(), "fmi2ExitInitializationMode")
    }

    /// fmi2SetReal.
    pub fn set(&self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        self.check(self.fmu.setReal(vrs, values), "fmi2SetReal")
    }

    /// fmi2GetReal into `out`.
    pub fn get(&self, vrs: &[u32], out: &mut [f64]) -> Result<(), String> {
        self.check(self.fmu.getReal(vrs, out), "fmi2GetReal")
    }

    /// fmi2GetInteger of one variable by name.
    pub fn get_integer(&self, name: &str) -> Result<i64, String> {
        let mut out = [0];
        self.check(self.fmu.getInteger(&[self.vr(name)?], &mut out), "fmi2GetInteger")?;
        Ok(i64::from(out[0]))
    }

    /// fmi2GetInteger into `out`.
    pub fn get_integers(&self, vrs: &[u32], out: &mut [i32]) -> Result<(), String> {
        self.check(self.fmu.getInteger(vrs, out), "fmi2GetInteger")
    }

    /// fmi2DoStep.
    pub fn step(&self, t: f64, h: f64) -> Result<(), String> {
        self.check(self.fmu.doStep(t, h, 1), "fmi2DoStep")
    }

    /// fmi2Terminate, unless a call failed with fmi2Error (then only the free on drop is
    /// allowed); errors are reported by the FMU's log.
    pub fn terminate(&self) {
        if !self.failed.get() {
            let _ = self.fmu.terminate();
        }
    }
}
