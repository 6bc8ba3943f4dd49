//! The bodies of the FMI 2.0 functions, generic over the model. `export_fmu!` wraps each in
//! an `extern "C"` symbol. Every body runs under `catch_unwind` (FMI-EXPORT.md item 6): a
//! panic that reached the C boundary would abort the master's process.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::slice;

use super::ffi::*;
use super::instance::{Instance, INSTANCE_MAGIC};
use super::lifecycle::{Call, LifeState};
use crate::fmu::model::FmuModel;
use crate::fmu::registry::{self, Kind};
use crate::fmu::variables::Variable;

/// What an argument check returns: a status, or a reason logged with fmi2Error.
pub(super) type CallResult = Result<Fmi2Status, String>;

pub(super) use crate::fmu::c_args::{c_str, panic_message};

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
            let _ = catch_unwind(AssertUnwindSafe(|| inst.run.model.emergency_stop()));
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

pub(super) use crate::fmu::access::{lookup, wrong_type, Refusal};

/// Whether `v` may be set in the instance's state (the neutral rule of `Variable::settable_in`).
#[inline]
pub(super) fn check_settable<M>(v: &Variable<M>, vr: Fmi2ValueReference, state: LifeState) -> Result<(), String> {
    crate::fmu::access::check_settable(v, vr, state.phase(), &state)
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
