//! The bodies of the FMI 2.0 functions, generic over the model. `export_fmu!` wraps each in
//! an `extern "C"` symbol. Every body runs under `catch_unwind` (FMI-EXPORT.md item 6): a
//! panic that reached the C boundary would abort the master's process.

use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::slice;

use super::ffi::*;
use super::instance::{Instance, INSTANCE_MAGIC};
use super::lifecycle::{Call, LifeState};
use super::model::FmuModel;
use super::registry::{self, Kind};
use super::variables::{Causality, Variable};

/// What an argument check returns: a status, or a reason logged with fmi2Error.
pub(super) type CallResult = Result<Fmi2Status, String>;

pub(super) fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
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
pub(super) unsafe fn with_instance<M: FmuModel>(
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
    // A Model Exchange function on a Co-Simulation instance, or a Co-Simulation-only one on a
    // Model Exchange instance, is refused whatever the state (FMI 2.0 sections 3.2.3, 4.2.4).
    let wrong_interface = match inst.interface {
        super::instance::Interface::CoSimulation => call.is_model_exchange(),
        super::instance::Interface::ModelExchange => call.is_co_simulation_only(),
    };
    if wrong_interface {
        inst.logger.log(
            Fmi2Status::Error,
            &format!("{}: Illegal call sequence. (a {:?} instance)", call.name(), inst.interface),
        );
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
pub(super) unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        return None;
    }
    // SAFETY: the master passes NUL-terminated strings (FMI 2.0 section 2.1.2).
    unsafe { CStr::from_ptr(p) }.to_str().ok()
}

/// Checks an array argument pair and views it as slices (the values read-only).
///
/// # Safety
/// Non-null pointers must point to `nvr` elements each (FMI 2.0 section 2.1.7).
pub(super) unsafe fn arrays<'a, T>(
    vr: *const Fmi2ValueReference,
    values: *const T,
    nvr: usize,
) -> Result<(&'a [Fmi2ValueReference], &'a [T]), String> {
    if vr.is_null() || values.is_null() {
        return Err(format!("null vr or value array with nvr = {nvr}"));
    }
    // SAFETY: the master passes nvr elements of each (FMI 2.0 section 2.1.7).
    Ok(unsafe { (slice::from_raw_parts(vr, nvr), slice::from_raw_parts(values, nvr)) })
}

/// As `arrays`, the values writable (the getters' output arrays).
///
/// # Safety
/// Non-null pointers must point to `nvr` elements each, the values writable.
pub(super) unsafe fn arrays_mut<'a, T>(
    vr: *const Fmi2ValueReference,
    values: *mut T,
    nvr: usize,
) -> Result<(&'a [Fmi2ValueReference], &'a mut [T]), String> {
    if vr.is_null() || values.is_null() {
        return Err(format!("null vr or value array with nvr = {nvr}"));
    }
    // SAFETY: as above; the master gives the output array to this call alone.
    Ok(unsafe { (slice::from_raw_parts(vr, nvr), slice::from_raw_parts_mut(values, nvr)) })
}

pub(super) fn lookup<M: FmuModel>(vr: Fmi2ValueReference) -> Result<&'static Variable<M>, String> {
    M::variables().get(vr as usize).ok_or_else(|| {
        format!(
            "unknown value reference {vr} ({} declares 0..{})",
            M::info().identifier,
            M::variables().len().saturating_sub(1)
        )
    })
}

pub(super) fn wrong_type<M>(v: &Variable<M>, vr: Fmi2ValueReference, wanted: &str) -> String {
    format!("value reference {vr} is '{}', a {} variable, not {wanted}", v.name, v.type_tag())
}

#[inline]
pub(super) fn check_settable<M>(v: &Variable<M>, vr: Fmi2ValueReference, state: LifeState) -> Result<(), String> {
    if v.settable_in(state) {
        Ok(())
    } else {
        Err(not_settable(v, vr, state))
    }
}

/// Why a value cannot be set (the slow path, kept out of the per-step code).
#[cold]
fn not_settable<M>(v: &Variable<M>, vr: Fmi2ValueReference, state: LifeState) -> String {
    let why = match v.causality {
        Causality::Output | Causality::Local | Causality::CalculatedParameter => {
            format!("is an {}, which the FMU computes", v.causality.as_str())
        }
        Causality::Parameter => {
            format!("is a {} parameter, settable only before fmi2ExitInitializationMode", v.variability.as_str())
        }
        Causality::Input => "is an input".to_string(),
    };
    format!("variable '{}' (vr {vr}) {why} and cannot be set in state {state:?}", v.name)
}

/// Why a value was refused: most reasons are errors; a value outside the variable's
/// [min, max] is a discard (FMI 2.0 section 2.2.7: the instance is fine, only this value is
/// not taken).
pub(super) enum Refusal {
    /// Logged under logStatusError, fmi2Error.
    Error(String),
    /// Logged under logStatusDiscard, fmi2Discard.
    Discard(String),
}

impl From<String> for Refusal {
    fn from(reason: String) -> Self {
        Refusal::Error(reason)
    }
}

#[inline]
pub(super) fn check_range<M>(v: &Variable<M>, vr: Fmi2ValueReference, x: f64) -> Result<(), Refusal> {
    let in_range = x.is_finite() && v.min.is_none_or(|m| x >= m) && v.max.is_none_or(|m| x <= m);
    if in_range {
        Ok(())
    } else {
        Err(out_of_range(v, vr, x))
    }
}

/// Why a value is refused (the slow path, kept out of the per-step code).
#[cold]
fn out_of_range<M>(v: &Variable<M>, vr: Fmi2ValueReference, x: f64) -> Refusal {
    if !x.is_finite() {
        return Refusal::Error(format!("value {x} for '{}' (vr {vr}) rejected: not finite", v.name));
    }
    Refusal::Discard(format!(
        "value {x} for '{}' (vr {vr}) is outside [{}, {}] and was not set",
        v.name,
        v.min.map_or("-inf".into(), |m| m.to_string()),
        v.max.map_or("inf".into(), |m| m.to_string())
    ))
}

mod calls;
mod model_exchange;
mod state;
mod step;
mod values;

pub use calls::*;
pub use model_exchange::*;
pub use state::*;
pub use step::*;
pub use values::*;
