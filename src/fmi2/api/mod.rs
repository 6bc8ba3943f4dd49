//! The bodies of the FMI 2.0 functions, generic over the model. `export_fmu!` wraps each in
//! an `extern "C"` symbol. Every body runs under `catch_unwind` (FMI-EXPORT.md item 6): a
//! panic that reached the C boundary would abort the master's process.

use std::slice;

use super::ffi::*;
use super::instance::{Instance, INSTANCE_MAGIC};
use super::lifecycle::{Call, LifeState};
use crate::fmu::model::FmuModel;
use crate::fmu::variables::Variable;

/// What an argument check returns: a status, or a reason logged with fmi2Error.
pub(super) type CallResult = Result<Fmi2Status, String>;

pub(super) use crate::fmu::c_args::{c_str, panic_message};

impl<M: FmuModel> crate::fmu::boundary::Guarded for Instance<M> {
    type Status = Fmi2Status;
    type Call = Call;
    const ERROR: Fmi2Status = Fmi2Status::Error;
    const MAGIC: u64 = INSTANCE_MAGIC;
    fn magic(&self) -> u64 {
        self.magic
    }
    fn interface(&self) -> crate::fmu::boundary::Interface {
        self.interface
    }
    #[inline]
    fn allows(&self, call: Call) -> bool {
        call.allowed_in(self.state)
    }
    fn state_refusal(&self, call: Call) -> (String, &'static str) {
        let why = if call == Call::CancelStep {
            " (fmi2DoStep is synchronous here: there is never a step in progress to cancel)"
        } else {
            ""
        };
        (format!("state {:?}", self.state), why)
    }
    fn log_error(&mut self, msg: &str) {
        self.logger.log(Fmi2Status::Error, msg);
    }
    fn emergency_stop(&mut self) {
        self.run.model.emergency_stop();
    }
    fn enter_error_state(&mut self) {
        self.state = LifeState::Error;
    }
}

/// Runs `body` on the instance behind `c` when `call` is legal in its interface and state
/// (sections 3.2.3 and 4.2.4), through the one boundary of both standards
/// (`fmu::boundary::with_instance`): an argument error is logged and returns fmi2Error with
/// the instance unchanged; a panic is logged and leaves the instance in the Error state.
///
/// # Safety
/// `c` must be null or a handle returned by `instantiate::<M>` and not yet freed.
#[inline(always)]
pub(super) unsafe fn with_instance<M: FmuModel>(
    c: Fmi2Component,
    call: Call,
    body: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> Fmi2Status {
    // SAFETY: the caller's contract, which the boundary checks as far as it can.
    unsafe { crate::fmu::boundary::with_instance::<Instance<M>>(c.cast(), call, body) }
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
