//! A packaged FMU's binary opened with dlopen, its C functions called directly: what a
//! master does, without a importer library in between.
// Tests call the FMI C functions directly, with arguments built to the FMI 2.0 contract (or
// breaking it on purpose, which the layer must survive): that contract is every block's reason.
#![allow(clippy::undocumented_unsafe_blocks)]
#![allow(dead_code)]

use std::ffi::{c_void, CString};
use std::path::PathBuf;

use fmi_rs::fmi2::builder::FMU2Builder;
use libloading::Library;
use vtol_fmi::fmi2::ffi::*;
use vtol_fmi::fmi2::functions::*;

use super::dist_fmu;
use super::inproc::{callbacks, Sink};

type C = Fmi2Component;
type Vr = Fmi2ValueReference;

/// The functions, typed by the signature table (vtol_fmi::fmi2::functions).
pub struct Api {
    pub instantiate: fmi2Instantiate::Type,
    pub free: fmi2FreeInstance::Type,
    pub set_debug_logging: fmi2SetDebugLogging::Type,
    pub setup: fmi2SetupExperiment::Type,
    pub enter: fmi2EnterInitializationMode::Type,
    pub exit: fmi2ExitInitializationMode::Type,
    pub terminate: fmi2Terminate::Type,
    pub reset: fmi2Reset::Type,
    pub get_real: fmi2GetReal::Type,
    pub get_integer: fmi2GetInteger::Type,
    pub get_boolean: fmi2GetBoolean::Type,
    pub get_string: fmi2GetString::Type,
    pub set_real: fmi2SetReal::Type,
    pub set_integer: fmi2SetInteger::Type,
    pub set_boolean: fmi2SetBoolean::Type,
    pub set_string: fmi2SetString::Type,
    pub get_state: fmi2GetFMUstate::Type,
    pub set_state: fmi2SetFMUstate::Type,
    pub free_state: fmi2FreeFMUstate::Type,
    pub state_size: fmi2SerializedFMUstateSize::Type,
    pub serialize: fmi2SerializeFMUstate::Type,
    pub deserialize: fmi2DeSerializeFMUstate::Type,
    pub directional: fmi2GetDirectionalDerivative::Type,
    pub set_input_derivatives: fmi2SetRealInputDerivatives::Type,
    pub get_output_derivatives: fmi2GetRealOutputDerivatives::Type,
    pub do_step: fmi2DoStep::Type,
    pub cancel_step: fmi2CancelStep::Type,
    pub get_status: fmi2GetStatus::Type,
    pub get_real_status: fmi2GetRealStatus::Type,
    pub get_integer_status: fmi2GetIntegerStatus::Type,
    pub get_boolean_status: fmi2GetBooleanStatus::Type,
    pub get_string_status: fmi2GetStringStatus::Type,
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
    ($lib:expr, $name:ident) => {
        // SAFETY: the symbol's type is its signature in the table, held to fmi2Functions.h.
        *unsafe { $lib.get::<$name::Type>($name::SYMBOL.bytes()) }.expect(concat!("symbol ", stringify!($name)))
    };
}

impl Fmu {
    pub fn open(name: &str) -> Fmu {
        let builder = FMU2Builder::new(&dist_fmu(name)).expect("unzip");
        let so: PathBuf = builder.unzipdir.path().join(format!("binaries/linux64/{name}.so"));
        // SAFETY: our own FMU binary; its initialisers have no side effects.
        let lib = unsafe { Library::new(&so) }.expect("dlopen");
        let api = Api {
            instantiate: sym!(lib, fmi2Instantiate),
            free: sym!(lib, fmi2FreeInstance),
            set_debug_logging: sym!(lib, fmi2SetDebugLogging),
            setup: sym!(lib, fmi2SetupExperiment),
            enter: sym!(lib, fmi2EnterInitializationMode),
            exit: sym!(lib, fmi2ExitInitializationMode),
            terminate: sym!(lib, fmi2Terminate),
            reset: sym!(lib, fmi2Reset),
            get_real: sym!(lib, fmi2GetReal),
            get_integer: sym!(lib, fmi2GetInteger),
            get_boolean: sym!(lib, fmi2GetBoolean),
            get_string: sym!(lib, fmi2GetString),
            set_real: sym!(lib, fmi2SetReal),
            set_integer: sym!(lib, fmi2SetInteger),
            set_boolean: sym!(lib, fmi2SetBoolean),
            set_string: sym!(lib, fmi2SetString),
            get_state: sym!(lib, fmi2GetFMUstate),
            set_state: sym!(lib, fmi2SetFMUstate),
            free_state: sym!(lib, fmi2FreeFMUstate),
            state_size: sym!(lib, fmi2SerializedFMUstateSize),
            serialize: sym!(lib, fmi2SerializeFMUstate),
            deserialize: sym!(lib, fmi2DeSerializeFMUstate),
            directional: sym!(lib, fmi2GetDirectionalDerivative),
            set_input_derivatives: sym!(lib, fmi2SetRealInputDerivatives),
            get_output_derivatives: sym!(lib, fmi2GetRealOutputDerivatives),
            do_step: sym!(lib, fmi2DoStep),
            cancel_step: sym!(lib, fmi2CancelStep),
            get_status: sym!(lib, fmi2GetStatus),
            get_real_status: sym!(lib, fmi2GetRealStatus),
            get_integer_status: sym!(lib, fmi2GetIntegerStatus),
            get_boolean_status: sym!(lib, fmi2GetBooleanStatus),
            get_string_status: sym!(lib, fmi2GetStringStatus),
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
