//! A packaged FMU's binary opened with dlopen, its C functions called directly: what a
//! master does, without a importer library in between.
// Tests call the FMI C functions directly, with arguments built to the FMI 2.0 contract (or
// breaking it on purpose, which the layer must survive): that contract is every block's reason.
#![allow(clippy::undocumented_unsafe_blocks)]
#![allow(dead_code)]

use std::ffi::{c_char, c_int, c_void, CString};
use std::path::PathBuf;

use fmi_rs::fmi2::builder::FMU2Builder;
use libloading::Library;
use vtol_fmi::fmi2::ffi::*;

use super::dist_fmu;
use super::inproc::{callbacks, Sink};

type C = Fmi2Component;
type Vr = Fmi2ValueReference;

/// The functions, typed.
pub struct Api {
    pub instantiate: unsafe extern "C" fn(
        Fmi2String,
        c_int,
        Fmi2String,
        Fmi2String,
        *const Fmi2CallbackFunctions,
        c_int,
        c_int,
    ) -> C,
    pub free: unsafe extern "C" fn(C),
    pub set_debug_logging: unsafe extern "C" fn(C, c_int, usize, *const Fmi2String) -> Fmi2Status,
    pub setup: unsafe extern "C" fn(C, c_int, f64, f64, c_int, f64) -> Fmi2Status,
    pub enter: unsafe extern "C" fn(C) -> Fmi2Status,
    pub exit: unsafe extern "C" fn(C) -> Fmi2Status,
    pub terminate: unsafe extern "C" fn(C) -> Fmi2Status,
    pub reset: unsafe extern "C" fn(C) -> Fmi2Status,
    pub get_real: unsafe extern "C" fn(C, *const Vr, usize, *mut f64) -> Fmi2Status,
    pub get_integer: unsafe extern "C" fn(C, *const Vr, usize, *mut c_int) -> Fmi2Status,
    pub get_boolean: unsafe extern "C" fn(C, *const Vr, usize, *mut c_int) -> Fmi2Status,
    pub get_string: unsafe extern "C" fn(C, *const Vr, usize, *mut Fmi2String) -> Fmi2Status,
    pub set_real: unsafe extern "C" fn(C, *const Vr, usize, *const f64) -> Fmi2Status,
    pub set_integer: unsafe extern "C" fn(C, *const Vr, usize, *const c_int) -> Fmi2Status,
    pub set_boolean: unsafe extern "C" fn(C, *const Vr, usize, *const c_int) -> Fmi2Status,
    pub set_string: unsafe extern "C" fn(C, *const Vr, usize, *const Fmi2String) -> Fmi2Status,
    pub get_state: unsafe extern "C" fn(C, *mut Fmi2FmuState) -> Fmi2Status,
    pub set_state: unsafe extern "C" fn(C, Fmi2FmuState) -> Fmi2Status,
    pub free_state: unsafe extern "C" fn(C, *mut Fmi2FmuState) -> Fmi2Status,
    pub state_size: unsafe extern "C" fn(C, Fmi2FmuState, *mut usize) -> Fmi2Status,
    pub serialize: unsafe extern "C" fn(C, Fmi2FmuState, *mut c_char, usize) -> Fmi2Status,
    pub deserialize: unsafe extern "C" fn(C, *const c_char, usize, *mut Fmi2FmuState) -> Fmi2Status,
    pub directional: unsafe extern "C" fn(C, *const Vr, usize, *const Vr, usize, *const f64, *mut f64) -> Fmi2Status,
    pub set_input_derivatives: unsafe extern "C" fn(C, *const Vr, usize, *const c_int, *const f64) -> Fmi2Status,
    pub get_output_derivatives: unsafe extern "C" fn(C, *const Vr, usize, *const c_int, *mut f64) -> Fmi2Status,
    pub do_step: unsafe extern "C" fn(C, f64, f64, c_int) -> Fmi2Status,
    pub cancel_step: unsafe extern "C" fn(C) -> Fmi2Status,
    pub get_status: unsafe extern "C" fn(C, c_int, *mut c_int) -> Fmi2Status,
    pub get_real_status: unsafe extern "C" fn(C, c_int, *mut f64) -> Fmi2Status,
    pub get_integer_status: unsafe extern "C" fn(C, c_int, *mut c_int) -> Fmi2Status,
    pub get_boolean_status: unsafe extern "C" fn(C, c_int, *mut c_int) -> Fmi2Status,
    pub get_string_status: unsafe extern "C" fn(C, c_int, *mut Fmi2String) -> Fmi2Status,
}

/// An opened FMU: the unzipped archive, the library, its functions, names -> vrs.
pub struct Fmu {
    pub builder: FMU2Builder,
    pub api: Api,
    _lib: Library,
    pub guid: CString,
    pub resources: CString,
    pub name: String,
    /// Whether the modelDescription declares <ModelExchange> too.
    pub model_exchange: bool,
}

macro_rules! sym {
    ($lib:expr, $name:literal) => {
        // SAFETY: the FMI 2.0 signatures of these symbols are the ones declared in Api.
        *unsafe { $lib.get($name) }.expect(concat!("symbol ", stringify!($name)))
    };
}

impl Fmu {
    pub fn open(name: &str) -> Fmu {
        let builder = FMU2Builder::new(&dist_fmu(name)).expect("unzip");
        let so: PathBuf = builder.unzipdir.path().join(format!("binaries/linux64/{name}.so"));
        // SAFETY: our own FMU binary; its initialisers have no side effects.
        let lib = unsafe { Library::new(&so) }.expect("dlopen");
        let api = Api {
            instantiate: sym!(lib, b"fmi2Instantiate"),
            free: sym!(lib, b"fmi2FreeInstance"),
            set_debug_logging: sym!(lib, b"fmi2SetDebugLogging"),
            setup: sym!(lib, b"fmi2SetupExperiment"),
            enter: sym!(lib, b"fmi2EnterInitializationMode"),
            exit: sym!(lib, b"fmi2ExitInitializationMode"),
            terminate: sym!(lib, b"fmi2Terminate"),
            reset: sym!(lib, b"fmi2Reset"),
            get_real: sym!(lib, b"fmi2GetReal"),
            get_integer: sym!(lib, b"fmi2GetInteger"),
            get_boolean: sym!(lib, b"fmi2GetBoolean"),
            get_string: sym!(lib, b"fmi2GetString"),
            set_real: sym!(lib, b"fmi2SetReal"),
            set_integer: sym!(lib, b"fmi2SetInteger"),
            set_boolean: sym!(lib, b"fmi2SetBoolean"),
            set_string: sym!(lib, b"fmi2SetString"),
            get_state: sym!(lib, b"fmi2GetFMUstate"),
            set_state: sym!(lib, b"fmi2SetFMUstate"),
            free_state: sym!(lib, b"fmi2FreeFMUstate"),
            state_size: sym!(lib, b"fmi2SerializedFMUstateSize"),
            serialize: sym!(lib, b"fmi2SerializeFMUstate"),
            deserialize: sym!(lib, b"fmi2DeSerializeFMUstate"),
            directional: sym!(lib, b"fmi2GetDirectionalDerivative"),
            set_input_derivatives: sym!(lib, b"fmi2SetRealInputDerivatives"),
            get_output_derivatives: sym!(lib, b"fmi2GetRealOutputDerivatives"),
            do_step: sym!(lib, b"fmi2DoStep"),
            cancel_step: sym!(lib, b"fmi2CancelStep"),
            get_status: sym!(lib, b"fmi2GetStatus"),
            get_real_status: sym!(lib, b"fmi2GetRealStatus"),
            get_integer_status: sym!(lib, b"fmi2GetIntegerStatus"),
            get_boolean_status: sym!(lib, b"fmi2GetBooleanStatus"),
            get_string_status: sym!(lib, b"fmi2GetStringStatus"),
        };
        let guid = CString::new(builder.model_description.guid.clone()).unwrap();
        let resources = CString::new(format!("file://{}/resources", builder.unzipdir.path().display())).unwrap();
        let model_exchange = builder.model_description.modelExchange.is_some();
        Fmu { builder, api, _lib: lib, guid, resources, name: name.to_string(), model_exchange }
    }

    pub fn vr(&self, name: &str) -> Vr {
        self.builder.model_description.variable_by_name(name).expect("variable").valueReference
    }

    /// Variables of a causality and type ("Real", "Integer", "Enumeration", ...).
    pub fn vars(&self, causality: &str, ty: &str) -> Vec<(String, Vr)> {
        self.builder
            .model_description
            .modelVariables
            .iter()
            .filter(|v| format!("{:?}", v.causality).eq_ignore_ascii_case(causality) && v.variableType.name() == ty)
            .map(|v| (v.name.clone(), v.valueReference))
            .collect()
    }
}

/// An instance with its log; freed on drop (unless already freed).
pub struct Inst<'a> {
    pub fmu: &'a Fmu,
    pub c: C,
    pub sink: Box<Sink>,
    _cb: Box<Fmi2CallbackFunctions>,
    pub freed: bool,
}

impl<'a> Inst<'a> {
    pub fn new(fmu: &'a Fmu, name: &str) -> Inst<'a> {
        let sink: Box<Sink> = Box::default();
        let cb = Box::new(callbacks(&sink));
        let n = CString::new(name).unwrap();
        let c = unsafe {
            (fmu.api.instantiate)(n.as_ptr(), FMI2_CO_SIMULATION, fmu.guid.as_ptr(), fmu.resources.as_ptr(), &*cb, 0, 1)
        };
        assert!(!c.is_null(), "instantiate {}", fmu.name);
        Inst { fmu, c, sink, _cb: cb, freed: false }
    }

    pub fn log(&self) -> String {
        self.sink.lock().unwrap().iter().map(|m| m.2.clone()).collect::<Vec<_>>().join("\n")
    }

    pub fn clear(&self) {
        self.sink.lock().unwrap().clear();
    }

    pub fn init(&self) -> Fmi2Status {
        unsafe {
            assert_eq!((self.fmu.api.setup)(self.c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
            assert_eq!((self.fmu.api.enter)(self.c), Fmi2Status::Ok);
            (self.fmu.api.exit)(self.c)
        }
    }

    pub fn free(&mut self) {
        unsafe { (self.fmu.api.free)(self.c) };
        self.freed = true;
    }
}

impl Drop for Inst<'_> {
    fn drop(&mut self) {
        if !self.freed {
            unsafe { (self.fmu.api.free)(self.c) };
        }
    }
}

/// Null for a pointer argument of any type.
pub fn null<T>() -> *mut T {
    std::ptr::null_mut()
}

/// A dummy opaque pointer.
pub fn dangling() -> *mut c_void {
    0x1000 as *mut c_void
}
