//! An FMI 3.0 FMU's binary opened with dlopen, its C functions called directly: what a
//! master does, without an importer library in between (the FMI 3.0 twin of `dl`).
// Tests call the FMI C functions directly, with arguments built to the FMI 3.0 contract (or
// breaking it on purpose, which the layer must survive): that contract is every block's reason.
#![allow(clippy::undocumented_unsafe_blocks)]
#![allow(dead_code)]

use std::ffi::{c_int, c_uint, c_void, CStr, CString};
use std::io::Read;
use std::path::PathBuf;
use std::sync::Mutex;

use libloading::Library;
use vtol_fmi::fmi3::ffi::*;
use vtol_fmi::fmi3::functions::*;

pub type Sink = Mutex<Vec<(c_int, String)>>;

pub unsafe extern "C" fn record(env: *mut c_void, status: c_uint, _category: Fmi3String, msg: Fmi3String) {
    let sink = unsafe { &*(env as *const Sink) };
    let m = unsafe { CStr::from_ptr(msg) }.to_string_lossy().into_owned();
    sink.lock().unwrap().push((status as c_int, m));
}

/// An unzipped FMI 3.0 FMU with its binary loaded.
pub struct Fmu {
    pub name: String,
    pub lib: Library,
    pub token: CString,
    pub resources: CString,
    pub me: bool,
    /// name -> (value reference, type, causality), from the FMI 2.0 twin's description
    /// (the same references: tests/fmi3_importer.rs and test_fmi3.py check it).
    pub vars: Vec<(String, u32, String, String)>,
    /// Where it is unzipped (removed on drop; the mapped library survives the unlink).
    dir: PathBuf,
}

impl Fmu {
    pub fn open(name: &str) -> Fmu {
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
        let path = root.join("dist").join("fmi3").join(format!("{name}.fmu"));
        let dir = root.join("target").join(format!("fmi3-hardening-{name}-{}", std::process::id()));
        let mut zip = zip::ZipArchive::new(std::fs::File::open(&path).expect("built FMI 3.0 FMU")).expect("zip");
        zip.extract(&dir).expect("unzip");
        let mut xml = String::new();
        std::fs::File::open(dir.join("modelDescription.xml")).unwrap().read_to_string(&mut xml).unwrap();
        let token = xml.split("instantiationToken=\"").nth(1).and_then(|r| r.split('"').next()).unwrap();
        let lib = unsafe { Library::new(dir.join(format!("binaries/x86_64-linux/{name}.so"))) }.expect("dlopen");
        let twin = fmi_rs::fmi2::builder::FMU2Builder::new(&super::dist_fmu(name)).expect("FMI 2.0 twin");
        let vars = twin
            .model_description
            .modelVariables
            .iter()
            .map(|v| {
                (v.name.clone(), v.valueReference, v.variableType.name().to_string(), format!("{:?}", v.causality))
            })
            .collect();
        Fmu {
            name: name.into(),
            lib,
            token: CString::new(token).unwrap(),
            resources: CString::new(format!("{}/resources/", dir.display())).unwrap(),
            me: xml.contains("<ModelExchange"),
            vars,
            dir,
        }
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.vars.iter().find(|v| v.0 == name).map(|v| v.1).unwrap_or_else(|| panic!("{name}"))
    }

    pub fn first(&self, causality: &str, ty: &str) -> Option<u32> {
        self.vars.iter().find(|v| v.3.eq_ignore_ascii_case(causality) && v.2 == ty).map(|v| v.1)
    }

    /// A function by its typed symbol (the signature table's type).
    pub fn get<F: Copy>(&self, symbol: vtol_fmi::fmu::c_functions::Symbol<F>) -> F {
        *unsafe { self.lib.get::<F>(symbol.bytes()) }.unwrap_or_else(|e| panic!("{}: {e}", symbol.name()))
    }

    /// A function by name with a type the caller chooses: only where a test calls a family
    /// of functions (the typed getters, the clock functions) through one erased type.
    pub fn f<T: Copy>(&self, name: &str) -> T {
        let sym = CString::new(name).unwrap();
        *unsafe { self.lib.get::<T>(sym.as_bytes_with_nul()) }.unwrap_or_else(|e| panic!("{name}: {e}"))
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// The symbol of `name` among functions of one type (`pick!(name; fmi3A, fmi3B)`).
#[macro_export]
macro_rules! pick {
    ($name:expr; $($f:ident),+) => {{
        let name = $name;
        $(if name == stringify!($f) { $f::SYMBOL } else)+ { panic!("{name} is none of the functions listed") }
    }};
}

/// The type every instance-only function has (fmi3Terminate, fmi3Reset, ...).
pub type Simple = fmi3Terminate::Type;

/// An instance with its log; freed on drop.
pub struct Inst<'a> {
    pub fmu: &'a Fmu,
    pub c: Fmi3Instance,
    pub sink: Box<Sink>,
    pub me: bool,
}

impl<'a> Inst<'a> {
    pub fn new(fmu: &'a Fmu, me: bool) -> Inst<'a> {
        let sink: Box<Sink> = Box::default();
        let env = &*sink as *const Sink as *mut c_void;
        let c = unsafe {
            if me {
                fmu.get(fmi3InstantiateModelExchange::SYMBOL)(
                    c"m".as_ptr(),
                    fmu.token.as_ptr(),
                    fmu.resources.as_ptr(),
                    0,
                    1,
                    env,
                    Some(record),
                )
            } else {
                fmu.get(fmi3InstantiateCoSimulation::SYMBOL)(
                    c"m".as_ptr(),
                    fmu.token.as_ptr(),
                    fmu.resources.as_ptr(),
                    0,
                    1,
                    0,
                    0,
                    std::ptr::null(),
                    0,
                    env,
                    Some(record),
                    None,
                )
            }
        };
        assert!(!c.is_null(), "{}: instantiate (me = {me})", fmu.name);
        Inst { fmu, c, sink, me }
    }

    pub fn log(&self) -> String {
        self.sink.lock().unwrap().iter().map(|m| m.1.clone()).collect::<Vec<_>>().join("\n")
    }

    pub fn clear(&self) {
        self.sink.lock().unwrap().clear();
    }

    pub fn simple(&self, name: &str) -> Fmi3Status {
        unsafe { self.fmu.f::<Simple>(name)(self.c) }
    }

    pub fn enter_init(&self) -> Fmi3Status {
        unsafe { self.fmu.get(fmi3EnterInitializationMode::SYMBOL)(self.c, 0, 0.0, 0.0, 0, 0.0) }
    }

    pub fn init(&self) -> Fmi3Status {
        assert_eq!(self.enter_init(), Fmi3Status::Ok);
        self.simple("fmi3ExitInitializationMode")
    }

    pub fn set_string(&self, vr: u32, s: &str) -> Fmi3Status {
        let v = CString::new(s).unwrap();
        unsafe { self.fmu.get(fmi3SetString::SYMBOL)(self.c, &vr, 1, &v.as_ptr(), 1) }
    }

    pub fn do_step(&self, t: f64, h: f64) -> Fmi3Status {
        let (mut a, mut b, mut c, mut d) = (9u8, 9u8, 9u8, -1.0);
        let s = unsafe { self.fmu.get(fmi3DoStep::SYMBOL)(self.c, t, h, 1, &mut a, &mut b, &mut c, &mut d) };
        if s == Fmi3Status::Ok {
            assert_eq!((a, b, c), (0, 0, 0), "every out-parameter written");
            assert!((d - (t + h)).abs() < 1e-12);
        }
        s
    }
}

impl Drop for Inst<'_> {
    fn drop(&mut self) {
        unsafe { self.fmu.get(fmi3FreeInstance::SYMBOL)(self.c) };
    }
}
