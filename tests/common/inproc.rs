//! Calls the generic FMI layer in-process, with a logger that records every message.
// Tests call the FMI C functions directly, with arguments built to the FMI 2.0 contract (or
// breaking it on purpose, which the layer must survive): that contract is every block's reason.
#![allow(clippy::undocumented_unsafe_blocks)]
#![allow(dead_code)]

use std::ffi::{c_char, c_uint, c_void, CStr, CString};
use std::sync::Mutex;

use vtol_fmi::fmi2::api;
use vtol_fmi::fmi2::ffi::*;
use vtol_fmi::fmi2::model_description::guid;
use vtol_fmi::fmu::FmuModel;

/// Messages received by the logger: (status, category, message).
pub type Sink = Mutex<Vec<(i32, String, String)>>;

type SixArgLogger =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_uint, *const c_char, *const c_char, *const c_char);

unsafe extern "C" fn record(
    env: *mut c_void,
    _name: *const c_char,
    status: c_uint,
    category: *const c_char,
    format: *const c_char,
    msg: *const c_char,
) {
    let sink = unsafe { &*(env as *const Sink) };
    let fmt = unsafe { CStr::from_ptr(format) }.to_string_lossy().into_owned();
    assert_eq!(fmt, "%s", "the message must never be the format string");
    let cat = unsafe { CStr::from_ptr(category) }.to_string_lossy().into_owned();
    let m = unsafe { CStr::from_ptr(msg) }.to_string_lossy().into_owned();
    sink.lock().unwrap().push((status as i32, cat, m));
}

/// Callbacks whose logger records into `sink`.
///
/// Stable Rust cannot define a C-variadic function, so the recorder takes the six
/// arguments the layer always passes (`"%s"` and the message). On x86-64 System V and
/// Linux AArch64 a variadic call passes those exactly as a six-argument call does.
pub fn callbacks(sink: &Sink) -> Fmi2CallbackFunctions {
    // SAFETY: see above; only used with the layer's fixed "%s", msg call.
    let logger = unsafe {
        std::mem::transmute::<
            SixArgLogger,
            unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, c_uint, Fmi2String, Fmi2String, ...),
        >(record)
    };
    Fmi2CallbackFunctions {
        logger: Some(logger),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: sink as *const Sink as *mut c_void,
    }
}

/// One in-process instance with its log.
pub struct Inst<M: FmuModel> {
    pub c: Fmi2Component,
    pub sink: Box<Sink>,
    _callbacks: Box<Fmi2CallbackFunctions>,
    _m: std::marker::PhantomData<M>,
}

impl<M: FmuModel> Inst<M> {
    pub fn new(name: &str) -> Self {
        Self::try_new(name, &guid::<M>(), FMI2_CO_SIMULATION).expect("instantiate")
    }

    /// loggingOn = true: every category enabled (FMI 2.0 section 2.1.5).
    pub fn try_new(name: &str, g: &str, kind: Fmi2Type) -> Result<Self, Vec<(i32, String, String)>> {
        Self::try_new_logging(name, g, kind, true)
    }

    pub fn try_new_logging(
        name: &str,
        g: &str,
        kind: Fmi2Type,
        logging_on: bool,
    ) -> Result<Self, Vec<(i32, String, String)>> {
        let sink: Box<Sink> = Box::new(Mutex::new(Vec::new()));
        let cb = Box::new(callbacks(&sink));
        let name = CString::new(name).unwrap();
        let g = CString::new(g).unwrap();
        let c = unsafe {
            api::instantiate::<M>(name.as_ptr(), kind, g.as_ptr(), c"file:///tmp".as_ptr(), &*cb, 0, logging_on as i32)
        };
        if c.is_null() {
            let msgs = sink.lock().unwrap().clone();
            return Err(msgs);
        }
        Ok(Inst { c, sink, _callbacks: cb, _m: std::marker::PhantomData })
    }

    pub fn log_text(&self) -> String {
        self.sink.lock().unwrap().iter().map(|(_, _, m)| m.as_str()).collect::<Vec<_>>().join("\n")
    }

    /// Messages logged so far (no allocation: a step's count before and after).
    pub fn log_len(&self) -> usize {
        self.sink.lock().map(|s| s.len()).unwrap_or(0)
    }

    pub fn clear_log(&self) {
        self.sink.lock().unwrap().clear();
    }

    pub fn last_message(&self) -> String {
        self.sink.lock().unwrap().last().map(|(_, _, m)| m.clone()).unwrap_or_default()
    }

    pub fn setup(&self, stop: Option<f64>) -> Fmi2Status {
        unsafe { api::setup_experiment::<M>(self.c, 0, 0.0, 0.0, stop.is_some() as i32, stop.unwrap_or(0.0)) }
    }

    pub fn enter_init(&self) -> Fmi2Status {
        unsafe { api::enter_initialization_mode::<M>(self.c) }
    }

    pub fn exit_init(&self) -> Fmi2Status {
        unsafe { api::exit_initialization_mode::<M>(self.c) }
    }

    /// Instantiated -> StepComplete.
    pub fn init(&self) {
        assert_eq!(self.setup(None), Fmi2Status::Ok);
        assert_eq!(self.enter_init(), Fmi2Status::Ok);
        assert_eq!(self.exit_init(), Fmi2Status::Ok, "{}", self.log_text());
    }

    pub fn step(&self, t: f64, h: f64) -> Fmi2Status {
        unsafe { api::do_step::<M>(self.c, t, h, 1) }
    }

    pub fn set_real(&self, vr: &[u32], v: &[f64]) -> Fmi2Status {
        unsafe { api::set_real::<M>(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }

    pub fn get_real(&self, vr: &[u32]) -> (Fmi2Status, Vec<f64>) {
        let mut v = vec![0.0; vr.len()];
        let s = unsafe { api::get_real::<M>(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
        (s, v)
    }

    pub fn set_integer(&self, vr: &[u32], v: &[i32]) -> Fmi2Status {
        unsafe { api::set_integer::<M>(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }

    pub fn get_integer(&self, vr: &[u32]) -> (Fmi2Status, Vec<i32>) {
        let mut v = vec![0; vr.len()];
        let s = unsafe { api::get_integer::<M>(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
        (s, v)
    }

    pub fn terminate(&self) -> Fmi2Status {
        unsafe { api::terminate::<M>(self.c) }
    }

    pub fn reset(&self) -> Fmi2Status {
        unsafe { api::reset::<M>(self.c) }
    }
}

impl<M: FmuModel> Drop for Inst<M> {
    fn drop(&mut self) {
        unsafe { api::free_instance::<M>(self.c) }
    }
}

/// The value reference of a variable by name.
pub fn vr<M: FmuModel>(name: &str) -> u32 {
    M::variables().iter().position(|v| v.name == name).unwrap_or_else(|| panic!("no variable {name}")) as u32
}
