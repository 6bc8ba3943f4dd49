//! An FMI 3.0 Co-Simulation importer for the runner: unzip, dlopen
//! `binaries/x86_64-linux/<id>.so`, the C API of fmi3FunctionTypes.h, names resolved to
//! value references once. Written here because the Rust FMI 3.0 importer on crates.io
//! (`fmi`) generates its bindings with bindgen, which needs libclang, and the main command
//! must build with the Rust toolchain alone; the C types come from `vtol_fmi::fmi3::ffi`.

use std::collections::HashMap;
use std::ffi::{c_uint, c_void, CString};
use std::path::{Path, PathBuf};

use quick_xml::events::Event;
use quick_xml::Reader;
use vtol_fmi::fmi3::ffi::{Fmi3Instance, Fmi3Status, Fmi3String};
use vtol_fmi::fmi3::functions::*;

use crate::binary::{text, Binary};

/// The functions the runner calls, resolved once (their types from the signature table).
struct Api {
    instantiate: fmi3InstantiateCoSimulation::Type,
    free: fmi3FreeInstance::Type,
    enter_init: fmi3EnterInitializationMode::Type,
    exit_init: fmi3ExitInitializationMode::Type,
    terminate: fmi3Terminate::Type,
    set_float64: fmi3SetFloat64::Type,
    get_float64: fmi3GetFloat64::Type,
    set_int32: fmi3SetInt32::Type,
    get_int32: fmi3GetInt32::Type,
    set_int64: fmi3SetInt64::Type,
    get_int64: fmi3GetInt64::Type,
    set_string: fmi3SetString::Type,
    set_boolean: fmi3SetBoolean::Type,
    do_step: fmi3DoStep::Type,
}

/// The instance environment of an FMU whose events are shown (see the FMI 2.0 importer).
static SHOW_EVENTS: u8 = 1;

/// The FMUs' messages (`super::messages`), without the models' event messages (as the FMI
/// 2.0 importer); `env` is `SHOW_EVENTS` for the rig adapter, whose events are shown.
unsafe extern "C" fn log_to_stderr(env: *mut c_void, status: c_uint, category: Fmi3String, message: Fmi3String) {
    let show_events = std::ptr::eq(env.cast_const(), std::ptr::from_ref(&SHOW_EVENTS).cast());
    if status == Fmi3Status::Ok as c_uint && !show_events {
        return;
    }
    if status == Fmi3Status::Ok as c_uint {
        super::messages::emit(format!("[RigAdapter] {}", text(message).trim_end()), false);
    } else {
        super::messages::emit(format!("[status {status}] [{}] {}", text(category), text(message).trim_end()), true);
    }
}

/// One packaged FMI 3.0 FMU, unzipped; instances are made from it.
pub struct Archive {
    /// Its binary, unzipped.
    so: PathBuf,
    _dir: tempfile::TempDir,
    resources: CString,
    _binary: Binary,
    api: Api,
    token: CString,
    identifier: String,
    /// name -> (value reference, type element).
    vrs: HashMap<String, (u32, String)>,
}

/// What the runner reads from modelDescription.xml.
struct Description {
    token: String,
    identifier: String,
    vrs: HashMap<String, (u32, String)>,
}

fn read_description(xml: &str) -> Result<Description, String> {
    let mut reader = Reader::from_str(xml);
    let (mut token, mut identifier, mut vrs, mut version) = (None, None, HashMap::new(), None);
    let mut in_variables = false;
    loop {
        let ev = reader.read_event().map_err(|e| format!("modelDescription.xml: {e}"))?;
        let (e, empty) = match &ev {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(e) if e.name().0 == "ModelVariables" => {
                in_variables = false;
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let tag = e.name().0.to_string();
        let attr = |name: &str| {
            e.attributes()
                .flatten()
                .find(|a| a.key.0 == name)
                .and_then(|a| quick_xml::escape::unescape(&a.value).ok().map(|v| v.into_owned()))
        };
        match tag.as_str() {
            "fmiModelDescription" => {
                version = attr("fmiVersion");
                token = attr("instantiationToken");
            }
            "CoSimulation" => identifier = attr("modelIdentifier"),
            "ModelVariables" if !empty => in_variables = true,
            _ if in_variables => {
                if let (Some(name), Some(vr)) = (attr("name"), attr("valueReference")) {
                    let vr = vr.parse::<u32>().map_err(|e| format!("{name}: valueReference {vr}: {e}"))?;
                    vrs.insert(name, (vr, tag.clone()));
                }
            }
            _ => {}
        }
    }
    if !version.is_some_and(|v| v.starts_with("3.")) {
        return Err("not an FMI 3.0 modelDescription (fmiVersion is not 3.x)".into());
    }
    Ok(Description {
        token: token.ok_or("no instantiationToken")?,
        identifier: identifier.ok_or("no <CoSimulation> interface")?,
        vrs,
    })
}

fn unzip(path: &Path, dir: &Path) -> Result<(), String> {
    let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", path.display()))?;
    zip.extract(dir).map_err(|e| format!("{}: cannot unzip: {e}", path.display()))
}

impl Archive {
    /// Unzips `path`, reads its modelDescription and loads its binary.
    pub fn open(path: &Path) -> Result<Archive, String> {
        let dir = tempfile::tempdir().map_err(|e| format!("cannot make a folder to unzip into: {e}"))?;
        unzip(path, dir.path())?;
        let xml = std::fs::read_to_string(dir.path().join("modelDescription.xml"))
            .map_err(|e| format!("{}: modelDescription.xml: {e}", path.display()))?;
        let d = read_description(&xml).map_err(|e| format!("{}: {e}", path.display()))?;
        let so = dir.path().join("binaries").join("x86_64-linux").join(format!("{}.so", d.identifier));
        let inside = format!("binaries/x86_64-linux/{}.so", d.identifier);
        let binary = Binary::load(&so, &inside, &path.display().to_string())?;
        let api = Api {
            instantiate: binary.get(fmi3InstantiateCoSimulation::SYMBOL)?,
            free: binary.get(fmi3FreeInstance::SYMBOL)?,
            enter_init: binary.get(fmi3EnterInitializationMode::SYMBOL)?,
            exit_init: binary.get(fmi3ExitInitializationMode::SYMBOL)?,
            terminate: binary.get(fmi3Terminate::SYMBOL)?,
            set_float64: binary.get(fmi3SetFloat64::SYMBOL)?,
            get_float64: binary.get(fmi3GetFloat64::SYMBOL)?,
            set_int32: binary.get(fmi3SetInt32::SYMBOL)?,
            get_int32: binary.get(fmi3GetInt32::SYMBOL)?,
            set_int64: binary.get(fmi3SetInt64::SYMBOL)?,
            get_int64: binary.get(fmi3GetInt64::SYMBOL)?,
            set_string: binary.get(fmi3SetString::SYMBOL)?,
            set_boolean: binary.get(fmi3SetBoolean::SYMBOL)?,
            do_step: binary.get(fmi3DoStep::SYMBOL)?,
        };
        // resourcePath: an absolute path with a trailing separator (FMI 3.0 section 2.3.1).
        let resources: PathBuf = dir.path().join("resources");
        let resources = CString::new(format!("{}/", resources.display())).map_err(|e| e.to_string())?;
        Ok(Archive {
            so,
            _dir: dir,
            resources,
            _binary: binary,
            api,
            token: CString::new(d.token).map_err(|e| e.to_string())?,
            identifier: d.identifier,
            vrs: d.vrs,
        })
    }

    /// A new Co-Simulation instance (loggingOn, no event mode, no early return; `events`:
    /// show its events where the FMU's are shown).
    pub fn instantiate(&self, name: &str, events: bool) -> Result<Instance<'_>, String> {
        let cname = CString::new(name).map_err(|e| e.to_string())?;
        // SAFETY: the function from this archive's binary, with valid strings and a logger
        // that lives as long as the program.
        let c = unsafe {
            (self.api.instantiate)(
                cname.as_ptr(),
                self.token.as_ptr(),
                self.resources.as_ptr(),
                0,
                1,
                0,
                0,
                std::ptr::null(),
                0,
                if events && super::shows_events(&self.identifier) {
                    std::ptr::from_ref(&SHOW_EVENTS).cast_mut().cast()
                } else {
                    std::ptr::null_mut()
                },
                Some(log_to_stderr),
                None,
            )
        };
        if c.is_null() {
            return Err(format!("{}: fmi3InstantiateCoSimulation returned NULL (see its log above)", self.identifier));
        }
        Ok(Instance { archive: self, c, name: name.to_string(), failed: std::cell::Cell::new(false) })
    }

    /// The value reference and type element of a variable.
    pub fn var(&self, name: &str) -> Option<&(u32, String)> {
        self.vrs.get(name)
    }

    /// The instantiationToken of its modelDescription.
    pub fn token(&self) -> String {
        self.token.to_string_lossy().into_owned()
    }

    /// The modelIdentifier.
    pub fn identifier(&self) -> &str {
        &self.identifier
    }

    /// Its binary, unzipped.
    pub fn binary(&self) -> &Path {
        &self.so
    }
}

/// A running FMI 3.0 instance; freed on drop.
pub struct Instance<'a> {
    archive: &'a Archive,
    c: Fmi3Instance,
    name: String,
    /// A call returned fmi3Error or fmi3Fatal: FMI 3.0 (section 2.3.1's state machine) then
    /// allows only fmi3FreeInstance, fmi3Reset and the getters, so no fmi3Terminate follows.
    failed: std::cell::Cell<bool>,
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: made by this archive's fmi3InstantiateCoSimulation and freed only here.
        unsafe { (self.archive.api.free)(self.c) };
    }
}

impl Instance<'_> {
    fn check(&self, status: Fmi3Status, what: &str) -> Result<(), String> {
        match status {
            Fmi3Status::Ok | Fmi3Status::Warning => Ok(()),
            other => {
                if matches!(other, Fmi3Status::Error | Fmi3Status::Fatal) {
                    self.failed.set(true);
                }
                Err(super::messages::call_failed(&self.name, what, &format!("{other:?}")))
            }
        }
    }

    /// fmi3EnterInitializationMode with the times.
    pub fn enter_initialization(&self, start: f64, stop: Option<f64>) -> Result<(), String> {
        // SAFETY: a live instance of this archive's binary.
        let s = unsafe {
            (self.archive.api.enter_init)(self.c, 0, 0.0, start, u8::from(stop.is_some()), stop.unwrap_or(0.0))
        };
        self.check(s, "fmi3EnterInitializationMode")
    }

    /// Sets a start value by the variable's type: Float64, Int32, an Enumeration (Int64), or a
    /// Boolean (0 is false).
    pub fn set_by_type(&self, vr: u32, type_tag: &str, value: f64, what: &str) -> Result<(), String> {
        // SAFETY: a live instance; one value reference and one value.
        let s = unsafe {
            match type_tag {
                "Int32" => (self.archive.api.set_int32)(self.c, &vr, 1, &(value as i32), 1),
                "Enumeration" => (self.archive.api.set_int64)(self.c, &vr, 1, &(value as i64), 1),
                "Boolean" => (self.archive.api.set_boolean)(self.c, &vr, 1, &u8::from(value != 0.0), 1),
                _ => (self.archive.api.set_float64)(self.c, &vr, 1, &value, 1),
            }
        };
        self.check(s, what)
    }

    /// fmi3SetString of one variable.
    pub fn set_string(&self, vr: u32, value: &str, what: &str) -> Result<(), String> {
        let v = CString::new(value).map_err(|e| e.to_string())?;
        let p = v.as_ptr();
        // SAFETY: a live instance; one value reference and one string that lives for the call.
        let s = unsafe { (self.archive.api.set_string)(self.c, &vr, 1, &p, 1) };
        self.check(s, what)
    }

    /// fmi3ExitInitializationMode.
    pub fn exit_initialization(&self) -> Result<(), String> {
        // SAFETY: a live instance.
        self.check(unsafe { (self.archive.api.exit_init)(self.c) }, "fmi3ExitInitializationMode")
    }

    /// fmi3SetFloat64.
    pub fn set(&self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        // SAFETY: a live instance; the slices hold the counts passed.
        let s =
            unsafe { (self.archive.api.set_float64)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) };
        self.check(s, "fmi3SetFloat64")
    }

    /// fmi3GetFloat64 into `out`.
    pub fn get(&self, vrs: &[u32], out: &mut [f64]) -> Result<(), String> {
        // SAFETY: a live instance; the slices hold the counts passed.
        let s = unsafe { (self.archive.api.get_float64)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
        self.check(s, "fmi3GetFloat64")
    }

    /// An Int32 or Enumeration (Int64) variable.
    pub fn get_integer(&self, vr: u32, type_tag: &str) -> Result<i64, String> {
        if type_tag == "Enumeration" {
            let mut out = 0i64;
            // SAFETY: a live instance; one value reference, one value.
            let s = unsafe { (self.archive.api.get_int64)(self.c, &vr, 1, &mut out, 1) };
            self.check(s, "fmi3GetInt64").map(|_| out)
        } else {
            let mut out = 0i32;
            // SAFETY: as above.
            let s = unsafe { (self.archive.api.get_int32)(self.c, &vr, 1, &mut out, 1) };
            self.check(s, "fmi3GetInt32").map(|_| i64::from(out))
        }
    }

    /// fmi3GetInt32 into `out`.
    pub fn get_int32s(&self, vrs: &[u32], out: &mut [i32]) -> Result<(), String> {
        // SAFETY: a live instance; the slices hold the counts passed.
        let s = unsafe { (self.archive.api.get_int32)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
        self.check(s, "fmi3GetInt32")
    }

    /// fmi3DoStep; an early return or a request to terminate is an error.
    pub fn step(&self, t: f64, h: f64) -> Result<(), String> {
        let (mut event, mut terminate, mut early, mut last) = (0u8, 0u8, 0u8, 0.0);
        // SAFETY: a live instance; the out-parameters are locals.
        let s =
            unsafe { (self.archive.api.do_step)(self.c, t, h, 1, &mut event, &mut terminate, &mut early, &mut last) };
        self.check(s, "fmi3DoStep")?;
        if terminate != 0 || early != 0 {
            return Err(format!(
                "{}: fmi3DoStep at t = {t} ended early at {last} (terminate = {terminate})",
                self.name
            ));
        }
        Ok(())
    }

    /// fmi3Terminate, unless a call failed with fmi3Error (then only the free on drop is
    /// allowed); errors are reported by the FMU's log.
    pub fn terminate(&self) {
        if !self.failed.get() {
            // SAFETY: a live instance.
            let _ = unsafe { (self.archive.api.terminate)(self.c) };
        }
    }
}
