//! The bodies of the FMI 3.0 functions, generic over the model. `export_fmi3!` wraps each
//! in an `extern "C"` symbol. Every body runs under `catch_unwind`: a panic that reached the
//! C boundary would abort the master's process.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::slice;

use super::ffi::*;
use super::instance::{Instance, Interface, INSTANCE_MAGIC};
use super::lifecycle::{Call, LifeState};
use crate::fmu::c_args::panic_message;
use crate::fmu::model::FmuModel;
use crate::fmu::registry::{self, Kind};

/// What an argument check returns: a status, or a reason logged with fmi3Error.
pub(super) type CallResult = Result<Fmi3Status, String>;

/// Runs `body` on the instance behind `c` when `call` is legal for its interface and state
/// (FMI 3.0 section 2.3.1). An argument error is logged and returns fmi3Error with the
/// instance unchanged; a panic is logged and leaves the instance in the Error state.
///
/// # Safety
/// `c` must be null or a handle returned by this binary's instantiate and not yet freed
/// (anything else is refused by the registry without being read).
pub(super) unsafe fn with_instance<M: FmuModel>(
    c: Fmi3Instance,
    call: Call,
    body: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> Fmi3Status {
    if c.is_null() || !registry::is_live(c as usize, Kind::Instance) {
        // Null, freed, foreign or garbage: never dereferenced.
        return Fmi3Status::Error;
    }
    let ptr = c as *mut Instance<M>;
    // SAFETY: a live handle made by instantiate::<M> of this binary (registry above).
    let inst = unsafe { &mut *ptr };
    if inst.magic != INSTANCE_MAGIC {
        return Fmi3Status::Error;
    }
    let wrong_interface = match inst.interface {
        Interface::CoSimulation => call.is_model_exchange(),
        Interface::ModelExchange => call.is_co_simulation_only(),
    };
    if wrong_interface || !call.allowed_in(inst.state) {
        let why = if wrong_interface {
            format!("a {:?} instance", inst.interface)
        } else {
            format!("state {:?}", inst.state)
        };
        inst.logger.log(Fmi3Status::Error, &format!("{}: Illegal call sequence. ({why})", call.name()));
        return Fmi3Status::Error;
    }
    match catch_unwind(AssertUnwindSafe(|| body(inst))) {
        Ok(Ok(status)) => status,
        Ok(Err(reason)) => {
            // SAFETY: same pointer as above; the closure's borrow has ended.
            let inst = unsafe { &mut *ptr };
            inst.logger.log(Fmi3Status::Error, &format!("{}: {reason}", call.name()));
            Fmi3Status::Error
        }
        Err(payload) => {
            // SAFETY: as above. The model may be half-updated, hence the Error state.
            let inst = unsafe { &mut *ptr };
            let _ = catch_unwind(AssertUnwindSafe(|| inst.run.model.emergency_stop()));
            inst.state = LifeState::Error;
            inst.logger.log(
                Fmi3Status::Error,
                &format!(
                    "{}: internal error (contained panic: {}); reset or free the instance",
                    call.name(),
                    panic_message(payload.as_ref())
                ),
            );
            Fmi3Status::Error
        }
    }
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
