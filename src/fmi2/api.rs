//! The bodies of the FMI 2.0 functions, generic over the model. `export_fmu!` wraps each in
//! an `extern "C"` symbol. Every body runs under `catch_unwind` (FMI-EXPORT.md item 6): a
//! panic that reached the C boundary would abort the master's process.

use std::ffi::{c_char, c_int, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::slice;

use super::ffi::*;
use super::fmu_state::{self, StateBlob};
use super::instance::{Instance, INSTANCE_MAGIC};
use super::lifecycle::{Call, LifeState};
use super::logging::Logger;
use super::model::{FmuModel, ModelEnv, Severity};
use super::model_description::guid;
use super::registry::{self, Kind};
use super::uri::resource_path;
use super::variables::{Access, Causality, Variable};

/// What an argument check returns: a status, or a reason logged with fmi2Error.
type CallResult = Result<Fmi2Status, String>;

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}

/// Runs `body` on the instance behind `c` when `call` is legal in its state (section
/// 4.2.4). An argument error is logged and returns fmi2Error with the instance unchanged;
/// a panic is logged and leaves the instance in the Error state.
///
/// # Safety
/// `c` must be null or a handle returned by `instantiate::<M>` and not yet freed.
unsafe fn with_instance<M: FmuModel>(
    c: Fmi2Component,
    call: Call,
    body: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> Fmi2Status {
    if c.is_null() {
        return Fmi2Status::Error;
    }
    if !registry::is_live(c as usize, Kind::Instance) {
        // Freed, foreign or garbage: never dereferenced.
        return Fmi2Status::Error;
    }
    let ptr = c as *mut Instance<M>;
    // SAFETY: a live handle made by `instantiate::<M>` of this binary (registry above).
    let inst = unsafe { &mut *ptr };
    if inst.magic != INSTANCE_MAGIC {
        return Fmi2Status::Error;
    }
    if !call.allowed_in(inst.state) {
        let why = if call == Call::CancelStep {
            " (fmi2DoStep is synchronous here: there is never a step in progress to cancel)"
        } else {
            ""
        };
        inst.logger
            .log(Fmi2Status::Error, &format!("{}: Illegal call sequence.{why} (state {:?})", call.name(), inst.state));
        return Fmi2Status::Error;
    }
    match catch_unwind(AssertUnwindSafe(|| body(inst))) {
        Ok(Ok(status)) => status,
        Ok(Err(reason)) => {
            // SAFETY: same pointer as above; the closure's borrow has ended.
            let inst = unsafe { &mut *ptr };
            inst.logger.log(Fmi2Status::Error, &format!("{}: {reason}", call.name()));
            Fmi2Status::Error
        }
        Err(payload) => {
            // SAFETY: as above. The model may be half-updated, hence the Error state.
            let inst = unsafe { &mut *ptr };
            let _ = catch_unwind(AssertUnwindSafe(|| inst.model.emergency_stop()));
            inst.state = LifeState::Error;
            inst.logger.log(
                Fmi2Status::Error,
                &format!(
                    "{}: internal error (contained panic: {}); reset or free the instance",
                    call.name(),
                    panic_message(payload.as_ref())
                ),
            );
            Fmi2Status::Error
        }
    }
}

/// Reads a C string argument; None for null or invalid UTF-8.
unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        return None;
    }
    // SAFETY: the master passes NUL-terminated strings (FMI 2.0 section 2.1.2).
    unsafe { CStr::from_ptr(p) }.to_str().ok()
}

/// Checks an array argument pair and views it as slices.
unsafe fn arrays<'a, T>(
    vr: *const Fmi2ValueReference,
    values: *const T,
    nvr: usize,
) -> Result<(&'a [Fmi2ValueReference], *const T), String> {
    if vr.is_null() || values.is_null() {
        return Err(format!("null vr or value array with nvr = {nvr}"));
    }
    // SAFETY: the master passes nvr elements (FMI 2.0 section 2.1.7).
    Ok((unsafe { slice::from_raw_parts(vr, nvr) }, values))
}

fn lookup<M: FmuModel>(vr: Fmi2ValueReference) -> Result<&'static Variable<M>, String> {
    M::variables().get(vr as usize).ok_or_else(|| {
        format!(
            "unknown value reference {vr} ({} declares 0..{})",
            M::info().identifier,
            M::variables().len().saturating_sub(1)
        )
    })
}

fn wrong_type<M>(v: &Variable<M>, vr: Fmi2ValueReference, wanted: &str) -> String {
    format!("value reference {vr} is '{}', a {} variable, not {wanted}", v.name, v.type_tag())
}

fn check_settable<M>(v: &Variable<M>, vr: Fmi2ValueReference, state: LifeState) -> Result<(), String> {
    if v.settable_in(state) {
        return Ok(());
    }
    let why = match v.causality {
        Causality::Output | Causality::Local | Causality::CalculatedParameter => {
            format!("is an {}, which the FMU computes", v.causality.as_str())
        }
        Causality::Parameter => {
            format!("is a {} parameter, settable only before fmi2ExitInitializationMode", v.variability.as_str())
        }
        Causality::Input => "is an input".to_string(),
    };
    Err(format!("variable '{}' (vr {vr}) {why} and cannot be set in state {state:?}", v.name))
}

fn check_range<M>(v: &Variable<M>, vr: Fmi2ValueReference, x: f64) -> Result<(), String> {
    if !x.is_finite() {
        return Err(format!("value {x} for '{}' (vr {vr}) rejected: not finite", v.name));
    }
    if v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m) {
        return Err(format!(
            "value {x} for '{}' (vr {vr}) is outside [{}, {}]",
            v.name,
            v.min.map_or("-inf".into(), |m| m.to_string()),
            v.max.map_or("inf".into(), |m| m.to_string())
        ));
    }
    Ok(())
}

/// fmi2GetTypesPlatform.
pub fn types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// fmi2GetVersion.
pub fn version() -> *const c_char {
    c"2.0".as_ptr()
}

/// fmi2Instantiate (section 2.1.5): checks the GUID, the FMU type, the instance name and
/// the logger, and logs the reason before returning NULL.
///
/// # Safety
/// Pointer arguments must be null or valid for the FMI 2.0 contract.
pub unsafe fn instantiate<M: FmuModel>(
    instance_name: Fmi2String,
    fmu_type: c_int,
    fmu_guid: Fmi2String,
    resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-null, points to the master's callback struct.
        let callbacks = unsafe { *functions };
        if callbacks.logger.is_none() {
            return std::ptr::null_mut();
        }
        let name = unsafe { c_str(instance_name) }.unwrap_or("");
        let logger = Logger::new(callbacks, if name.is_empty() { "?" } else { name }, logging_on != 0);
        let refuse = |why: String| {
            logger.log(Fmi2Status::Error, &format!("fmi2Instantiate: {why}"));
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return refuse("instanceName is null or empty".into());
        }
        if fmu_type != FMI2_CO_SIMULATION {
            return refuse(format!(
                "{} is a Co-Simulation FMU; fmuType {fmu_type} was requested",
                M::info().identifier
            ));
        }
        let expected = guid::<M>();
        match unsafe { c_str(fmu_guid) } {
            Some(g) if g == expected => {}
            Some(g) => {
                return refuse(format!(
                    "GUID mismatch: the master passed {g}, this binary is {expected} \
                     (modelDescription.xml and binary are from different builds)"
                ))
            }
            None => return refuse("fmuGUID is null".into()),
        }
        let location = unsafe { c_str(resource_location) };
        let env = ModelEnv { resource_dir: location.and_then(resource_path) };
        if env.resource_dir.is_none() && location.is_some_and(|l| !l.is_empty()) {
            logger.log(
                Fmi2Status::Warning,
                &format!("fmi2Instantiate: resource location {location:?} is not a local file URI"),
            );
        }
        let c = Box::into_raw(Box::new(Instance::<M>::new(logger, env))) as Fmi2Component;
        registry::register(c as usize, Kind::Instance);
        c
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// fmi2FreeInstance: releases the instance; null is ignored.
///
/// # Safety
/// `c` must be null or a live handle of `instantiate::<M>`.
pub unsafe fn free_instance<M: FmuModel>(c: Fmi2Component) {
    if c.is_null() {
        return;
    }
    // Only a live handle is freed, once: a repeated or foreign free is ignored.
    if !registry::unregister(c as usize, Kind::Instance) {
        return;
    }
    let ptr = c as *mut Instance<M>;
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: live handle; the magic is cleared before the memory is released.
        unsafe {
            (*ptr).magic = 0;
            drop(Box::from_raw(ptr));
        }
    }));
}

/// fmi2SetDebugLogging.
///
/// # Safety
/// See `with_instance`; `categories` must hold `n` strings.
pub unsafe fn set_debug_logging<M: FmuModel>(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::SetDebugLogging, |inst| {
            let mut names = Vec::with_capacity(n);
            if n > 0 {
                if categories.is_null() {
                    return Err(format!("categories is null with nCategories = {n}"));
                }
                for &p in slice::from_raw_parts(categories, n) {
                    names.push(c_str(p).ok_or("a category name is null or not UTF-8")?);
                }
            }
            inst.logger.set_debug_logging(logging_on != 0, &names)?;
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2SetupExperiment.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn setup_experiment<M: FmuModel>(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi2Boolean,
    stop_time: f64,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::SetupExperiment, |inst| {
            if !start_time.is_finite() {
                return Err(format!("startTime {start_time} is not finite"));
            }
            let stop = if stop_time_defined != 0 {
                if stop_time.is_nan() || stop_time < start_time {
                    return Err(format!("stopTime {stop_time} is before startTime {start_time}"));
                }
                Some(stop_time)
            } else {
                None
            };
            inst.start_time = start_time;
            inst.time = start_time;
            inst.stop_time = stop;
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2EnterInitializationMode.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn enter_initialization_mode<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::EnterInitializationMode, |inst| {
            inst.state = LifeState::InitializationMode;
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2ExitInitializationMode: the model checks its parameters and sets its initial state.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn exit_initialization_mode<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::ExitInitializationMode, |inst| {
            let mut log = std::mem::take(&mut inst.log);
            let result = inst.model.initialize(inst.start_time, &mut log);
            inst.log = log;
            match result {
                Ok(()) => {
                    inst.state = LifeState::StepComplete;
                    inst.time = inst.start_time;
                    inst.last_successful_time = inst.start_time;
                    Ok(inst.flush_model_log())
                }
                Err(mut e) => {
                    // A failed initialisation cannot be retried by the master: at least Error.
                    if e.severity == Severity::Discard {
                        e.severity = Severity::Error;
                    }
                    Ok(inst.fail("fmi2ExitInitializationMode", e))
                }
            }
        })
    }
}

/// fmi2Terminate.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn terminate<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::Terminate, |inst| {
            let mut log = std::mem::take(&mut inst.log);
            inst.model.terminate(&mut log);
            inst.log = log;
            inst.state = LifeState::Terminated;
            Ok(inst.flush_model_log())
        })
    }
}

/// fmi2Reset.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn reset<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::Reset, |inst| {
            inst.reset();
            Ok(Fmi2Status::Ok)
        })
    }
}

macro_rules! getter {
    ($fn_name:ident, $call:expr, $t:ty, $what:literal, $pat:pat => $conv:expr) => {
        /// The fmi2GetXxx of this type.
        ///
        /// # Safety
        /// See `with_instance`; the arrays must hold `nvr` elements.
        pub unsafe fn $fn_name<M: FmuModel>(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: *mut $t,
        ) -> Fmi2Status {
            unsafe {
                with_instance::<M>(c, $call, |inst| {
                    if nvr == 0 {
                        return Ok(Fmi2Status::Ok);
                    }
                    let (vrs, out) = arrays(vr, value as *const $t, nvr)?;
                    let out = slice::from_raw_parts_mut(out as *mut $t, nvr);
                    for (slot, &r) in out.iter_mut().zip(vrs) {
                        let v = lookup::<M>(r)?;
                        *slot = match &v.access {
                            $pat => $conv(&inst.model),
                            _ => return Err(wrong_type(v, r, $what)),
                        };
                    }
                    Ok(Fmi2Status::Ok)
                })
            }
        }
    };
}

getter!(get_real, Call::GetReal, f64, "Real", Access::Real { get, .. } => get);
getter!(get_integer, Call::GetInteger, Fmi2Integer, "Integer or Enumeration",
    Access::Integer { get, .. } | Access::Enumeration { get, .. } => get);
getter!(get_boolean, Call::GetBoolean, Fmi2Boolean, "Boolean",
    Access::Boolean { get, .. } => |m| if get(m) { FMI2_TRUE } else { FMI2_FALSE });

/// fmi2GetString: the strings stay valid until the next call on this instance.
///
/// # Safety
/// See `with_instance`; the arrays must hold `nvr` elements.
pub unsafe fn get_string<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2String,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::GetString, |inst| {
            if nvr == 0 {
                return Ok(Fmi2Status::Ok);
            }
            let (vrs, out) = arrays(vr, value as *const Fmi2String, nvr)?;
            let out = slice::from_raw_parts_mut(out as *mut Fmi2String, nvr);
            inst.strings.clear();
            for &r in vrs {
                let v = lookup::<M>(r)?;
                let Access::Str { get, .. } = &v.access else {
                    return Err(wrong_type(v, r, "String"));
                };
                inst.strings.push(super::logging::to_cstring(&get(&inst.model)));
            }
            for (slot, s) in out.iter_mut().zip(&inst.strings) {
                *slot = s.as_ptr();
            }
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2SetReal: every value is checked (type, causality, state, finite, min/max) before
/// any is written, so a rejected call changes nothing.
///
/// # Safety
/// See `with_instance`; the arrays must hold `nvr` elements.
pub unsafe fn set_real<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const f64,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::SetReal, |inst| {
            if nvr == 0 {
                return Ok(Fmi2Status::Ok);
            }
            let (vrs, vals) = arrays(vr, value, nvr)?;
            let vals = slice::from_raw_parts(vals, nvr);
            // Two passes, so that nothing is written unless every value is accepted, without
            // allocating on the per-step path.
            for (&r, &x) in vrs.iter().zip(vals) {
                let v = lookup::<M>(r)?;
                if !matches!(v.access, Access::Real { .. }) {
                    return Err(wrong_type(v, r, "Real"));
                }
                check_settable(v, r, inst.state)?;
                if let Err(e) = check_range(v, r, x) {
                    if !x.is_finite() && v.causality == Causality::Input {
                        // A non-finite input means the master's loop is broken: make hardware
                        // safe now (RIG.md: NaN -> STOP + fmi2Error); a no-op for models.
                        inst.model.emergency_stop();
                    }
                    return Err(e);
                }
            }
            for (&r, &x) in vrs.iter().zip(vals) {
                if let Ok(Variable { access: Access::Real { set: Some(set), .. }, .. }) = lookup::<M>(r) {
                    set(&mut inst.model, x);
                }
            }
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2SetInteger (also Enumerations, whose value must be a declared item).
///
/// # Safety
/// See `with_instance`; the arrays must hold `nvr` elements.
pub unsafe fn set_integer<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Integer,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::SetInteger, |inst| {
            if nvr == 0 {
                return Ok(Fmi2Status::Ok);
            }
            let (vrs, vals) = arrays(vr, value, nvr)?;
            let vals = slice::from_raw_parts(vals, nvr);
            let mut setters = Vec::new();
            for (&r, &x) in vrs.iter().zip(vals) {
                let v = lookup::<M>(r)?;
                let set = match &v.access {
                    Access::Integer { set, .. } => {
                        check_range(v, r, f64::from(x))?;
                        set
                    }
                    Access::Enumeration { type_name, set, .. } => {
                        let ty = M::info().enumerations.iter().find(|e| e.name == *type_name);
                        let n = ty.map_or(0, |t| t.items.len()) as i32;
                        if !(1..=n).contains(&x) {
                            let names: Vec<String> = ty
                                .map(|t| {
                                    t.items.iter().enumerate().map(|(i, it)| format!("{}={}", i + 1, it.name)).collect()
                                })
                                .unwrap_or_default();
                            return Err(format!(
                                "value {x} for '{}' (vr {r}) is not an item of {type_name} ({})",
                                v.name,
                                names.join(", ")
                            ));
                        }
                        set
                    }
                    _ => return Err(wrong_type(v, r, "Integer or Enumeration")),
                };
                check_settable(v, r, inst.state)?;
                if let Some(set) = set {
                    setters.push((*set, x));
                }
            }
            for (set, x) in setters {
                set(&mut inst.model, x);
            }
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2SetBoolean.
///
/// # Safety
/// See `with_instance`; the arrays must hold `nvr` elements.
pub unsafe fn set_boolean<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::SetBoolean, |inst| {
            if nvr == 0 {
                return Ok(Fmi2Status::Ok);
            }
            let (vrs, vals) = arrays(vr, value, nvr)?;
            let vals = slice::from_raw_parts(vals, nvr);
            let mut setters = Vec::new();
            for (&r, &x) in vrs.iter().zip(vals) {
                let v = lookup::<M>(r)?;
                let Access::Boolean { set, .. } = &v.access else {
                    return Err(wrong_type(v, r, "Boolean"));
                };
                check_settable(v, r, inst.state)?;
                if let Some(set) = set {
                    setters.push((*set, x != 0));
                }
            }
            for (set, x) in setters {
                set(&mut inst.model, x);
            }
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2SetString.
///
/// # Safety
/// See `with_instance`; the arrays must hold `nvr` elements.
pub unsafe fn set_string<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::SetString, |inst| {
            if nvr == 0 {
                return Ok(Fmi2Status::Ok);
            }
            let (vrs, vals) = arrays(vr, value, nvr)?;
            let vals = slice::from_raw_parts(vals, nvr);
            let mut setters = Vec::new();
            for (&r, &p) in vrs.iter().zip(vals) {
                let v = lookup::<M>(r)?;
                let Access::Str { set, .. } = &v.access else {
                    return Err(wrong_type(v, r, "String"));
                };
                check_settable(v, r, inst.state)?;
                let s = c_str(p).ok_or_else(|| format!("value for '{}' (vr {r}) is null or not UTF-8", v.name))?;
                if let Some(set) = set {
                    setters.push((*set, s));
                }
            }
            for (set, s) in setters {
                set(&mut inst.model, s);
            }
            Ok(Fmi2Status::Ok)
        })
    }
}

fn require_state_support<M: FmuModel>() -> Result<(), String> {
    if M::info().can_get_and_set_state {
        Ok(())
    } else {
        Err(format!(
            "{} declares canGetAndSetFMUstate=\"false\": its state cannot be saved or restored",
            M::info().identifier
        ))
    }
}

/// Views an fmi2FMUstate as our blob, refusing null and foreign pointers.
unsafe fn blob<'a>(state: Fmi2FmuState) -> Result<&'a mut StateBlob, String> {
    if state.is_null() {
        return Err("FMUstate is null".into());
    }
    if !registry::is_live(state as usize, Kind::State) {
        return Err("FMUstate is not a live state of this FMU (freed or foreign)".into());
    }
    // SAFETY: the master passes back a pointer made by get_fmu_state/de_serialize.
    let b = unsafe { &mut *(state as *mut StateBlob) };
    if !b.is_valid() {
        return Err("FMUstate is not a live state of this FMU (freed or foreign)".into());
    }
    Ok(b)
}

/// A new state object, registered as live.
fn new_blob(bytes: Vec<u8>) -> Fmi2FmuState {
    let p = Box::into_raw(Box::new(StateBlob::new(bytes))) as Fmi2FmuState;
    registry::register(p as usize, Kind::State);
    p
}

/// fmi2GetFMUstate: a new state object, or the given one overwritten.
///
/// # Safety
/// See `with_instance`; `state` must be null or point to a writable fmi2FMUstate.
pub unsafe fn get_fmu_state<M: FmuModel>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::GetFmuState, |inst| {
            require_state_support::<M>()?;
            if state.is_null() {
                return Err("FMUstate pointer is null".into());
            }
            let bytes = fmu_state::save(inst, &guid::<M>())?;
            if (*state).is_null() {
                *state = new_blob(bytes);
            } else {
                blob(*state)?.bytes = bytes;
            }
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2SetFMUstate: restores a state; a foreign or corrupt one changes nothing.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn set_fmu_state<M: FmuModel>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::SetFmuState, |inst| {
            require_state_support::<M>()?;
            let b = blob(state)?;
            fmu_state::restore(inst, &b.bytes, &guid::<M>())?;
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2FreeFMUstate: frees and nulls the state; a null state is a no-op.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn free_fmu_state<M: FmuModel>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::FreeFmuState, |_| {
            if state.is_null() || (*state).is_null() {
                return Ok(Fmi2Status::Ok);
            }
            let b = blob(*state)?;
            b.invalidate();
            registry::unregister(*state as usize, Kind::State);
            drop(Box::from_raw(b as *mut StateBlob));
            *state = std::ptr::null_mut();
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2SerializedFMUstateSize.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::SerializedFmuStateSize, |_| {
            require_state_support::<M>()?;
            if size.is_null() {
                return Err("size pointer is null".into());
            }
            *size = blob(state)?.bytes.len();
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2SerializeFMUstate.
///
/// # Safety
/// See `with_instance`; `bytes` must hold `size` bytes.
pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::SerializeFmuState, |_| {
            require_state_support::<M>()?;
            let b = blob(state)?;
            if bytes.is_null() {
                return Err("serializedState buffer is null".into());
            }
            if size < b.bytes.len() {
                return Err(format!("buffer of {size} bytes is smaller than the state ({})", b.bytes.len()));
            }
            std::ptr::copy_nonoverlapping(b.bytes.as_ptr(), bytes as *mut u8, b.bytes.len());
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2DeSerializeFMUstate: checks the header and GUID, then makes a new state object.
///
/// # Safety
/// See `with_instance`; `bytes` must hold `size` bytes.
pub unsafe fn de_serialize_fmu_state<M: FmuModel>(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::DeSerializeFmuState, |_| {
            require_state_support::<M>()?;
            if bytes.is_null() || state.is_null() {
                return Err("null serializedState or FMUstate pointer".into());
            }
            let data = slice::from_raw_parts(bytes as *const u8, size).to_vec();
            fmu_state::check(&data, &guid::<M>())?;
            if (*state).is_null() {
                *state = new_blob(data);
            } else {
                blob(*state)?.bytes = data;
            }
            Ok(Fmi2Status::Ok)
        })
    }
}

/// A function that this FMU declares it does not provide: logged, fmi2Error.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn unsupported<M: FmuModel>(c: Fmi2Component, call: Call, why: &'static str) -> Fmi2Status {
    unsafe { with_instance::<M>(c, call, |_| Err(format!("not supported: {why}"))) }
}

/// fmi2DoStep (section 4.2.2): rejects a non-finite or non-positive step, a communication
/// point that is not the end of the previous step, and a step past the stop time.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn do_step<M: FmuModel>(c: Fmi2Component, t: f64, h: f64, _no_set_prior: Fmi2Boolean) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::DoStep, |inst| {
            if !h.is_finite() || h <= 0.0 {
                return Err(format!("communicationStepSize must be finite and > 0, got {h}"));
            }
            let tol = time_tolerance(inst.time);
            if !t.is_finite() || (t - inst.time).abs() > tol {
                return Err(format!(
                    "currentCommunicationPoint {t} is not the end of the previous step ({})",
                    inst.time
                ));
            }
            if let Some(stop) = inst.stop_time {
                if t + h > stop + time_tolerance(stop) {
                    return Err(format!("a step to {} goes past stopTime {stop}", t + h));
                }
            }
            let mut log = std::mem::take(&mut inst.log);
            let result = inst.model.do_step(t, h, &mut log);
            inst.log = log;
            match result {
                Ok(()) => {
                    inst.time = t + h;
                    inst.last_successful_time = inst.time;
                    Ok(inst.flush_model_log())
                }
                Err(e) => {
                    inst.terminate_requested = true;
                    Ok(inst.fail("fmi2DoStep", e))
                }
            }
        })
    }
}

/// Tolerance for comparing communication points: masters accumulate time by repeated
/// addition, so allow a few ulps of drift per step over long runs.
pub fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// fmi2GetStatus / fmi2GetIntegerStatus / fmi2GetStringStatus: only meaningful for
/// asynchronous steps, which this FMU does not run.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn status_unsupported<M: FmuModel>(c: Fmi2Component, call: Call, kind: c_int) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, call, |_| {
            Err(format!(
                "status kind {kind} is not provided (fmi2DoStep is synchronous; \
                 use fmi2GetRealStatus(fmi2LastSuccessfulTime) or fmi2GetBooleanStatus(fmi2Terminated))"
            ))
        })
    }
}

/// fmi2GetRealStatus: fmi2LastSuccessfulTime.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn get_real_status<M: FmuModel>(c: Fmi2Component, kind: c_int, value: *mut f64) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::GetRealStatus, |inst| {
            if value.is_null() {
                return Err("value pointer is null".into());
            }
            if kind != status_kind::LAST_SUCCESSFUL_TIME {
                return Err(format!("status kind {kind} is not a Real status (use fmi2LastSuccessfulTime)"));
            }
            *value = inst.last_successful_time;
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2GetBooleanStatus: fmi2Terminated (true after a failed step).
///
/// # Safety
/// See `with_instance`.
pub unsafe fn get_boolean_status<M: FmuModel>(c: Fmi2Component, kind: c_int, value: *mut Fmi2Boolean) -> Fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::GetBooleanStatus, |inst| {
            if value.is_null() {
                return Err("value pointer is null".into());
            }
            if kind != status_kind::TERMINATED {
                return Err(format!("status kind {kind} is not a Boolean status (use fmi2Terminated)"));
            }
            *value = if inst.terminate_requested { FMI2_TRUE } else { FMI2_FALSE };
            Ok(Fmi2Status::Ok)
        })
    }
}
