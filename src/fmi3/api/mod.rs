//! The bodies of the FMI 3.0 functions, generic over the model. `export_fmi3!` wraps each
//! in an `extern "C"` symbol. Every body runs under `catch_unwind`: a panic that reached the
//! C boundary would abort the master's process.

use std::slice;

use super::ffi::*;
use super::instance::{Instance, Interface, INSTANCE_MAGIC};
use super::lifecycle::{Call, LifeState};
use crate::fmu::c_args::panic_message;
use crate::fmu::model::FmuModel;
use crate::fmu::registry::{self, Kind};

/// What an argument check returns: a status, or a reason logged with fmi3Error.
pub(super) type CallResult = Result<Fmi3Status, String>;

impl<M: FmuModel> crate::fmu::boundary::Guarded for Instance<M> {
    type Status = Fmi3Status;
    type Call = Call;
    const ERROR: Fmi3Status = Fmi3Status::Error;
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
    fn state_refusal(&self, _call: Call) -> (String, &'static str) {
        (format!("state {:?}", self.state), "")
    }
    fn log_error(&mut self, msg: &str) {
        self.logger.log(Fmi3Status::Error, msg);
    }
    fn emergency_stop(&mut self) {
        self.run.model.emergency_stop();
    }
    fn enter_error_state(&mut self) {
        self.state = LifeState::Error;
    }
}

/// Runs `body` on the instance behind `c` when `call` is legal for its interface and state
/// (FMI 3.0 section 2.3.1), through the one boundary of both standards
/// (`fmu::boundary::with_instance`): an argument error is logged and returns fmi3Error with
/// the instance unchanged; a panic is logged and leaves the instance in the Error state.
///
/// # Safety
/// `c` must be null or a handle returned by this binary's instantiate and not yet freed
/// (anything else is refused by the registry without being read).
#[inline(always)]
pub(super) unsafe fn with_instance<M: FmuModel>(
    c: Fmi3Instance,
    call: Call,
    body: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> Fmi3Status {
    // SAFETY: the caller's contract, which the boundary checks as far as it can.
    unsafe { crate::fmu::boundary::with_instance::<Instance<M>>(c.cast(), call, body) }
}

/// Views a counted input array; a null pointer is accepted only with n = 0 (section 2.2.2).
///
/// # Safety
/// A non-null `p` points to `n` elements.
pub(super) unsafe fn input<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(format!("{what} is null with a count of {n}"));
    }
    // SAFETY: non-null with n elements (the caller's contract).
    Ok(unsafe { slice::from_raw_parts(p, n) })
}

/// Views a counted output array, as `input`.
///
/// # Safety
/// A non-null `p` points to `n` writable elements given to this call alone.
pub(super) unsafe fn output<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(format!("{what} is null with a count of {n}"));
    }
    // SAFETY: non-null with n writable elements (the caller's contract).
    Ok(unsafe { slice::from_raw_parts_mut(p, n) })
}

/// Writes an out-parameter that may not be null.
///
/// # Safety
/// A non-null `p` is writable.
pub(super) unsafe fn put<T>(p: *mut T, value: T, what: &str) -> Result<(), String> {
    if p.is_null() {
        return Err(format!("{what} is null"));
    }
    // SAFETY: non-null and writable (the caller's contract).
    unsafe { p.write(value) };
    Ok(())
}

/// A function these FMUs do not provide: logged with the reason, fmi3Error.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn unsupported<M: FmuModel>(c: Fmi3Instance, call: Call, why: &'static str) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance before use.
    unsafe { with_instance::<M>(c, call, |_| Err(format!("not supported: {why}"))) }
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
