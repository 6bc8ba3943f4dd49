//! The C boundary's safety path, written once for both standards (issue 24.2): a handle is
//! checked (null, live in the registry, magic) before it is read, a call is refused when the
//! instance's interface or state does not allow it (FMI 2.0 sections 3.2.3 and 4.2.4, FMI 3.0
//! section 2.3.1), and the body runs under `catch_unwind`, a panic stopping the model and
//! leaving the instance in the Error state. Each front end (`fmi2`, `fmi3`) says what its
//! status, state and interface are through [`Guarded`].

use std::ffi::c_void;
use std::panic::{catch_unwind, AssertUnwindSafe};

use super::c_args::panic_message;
use super::registry::{self, Kind};

/// Which interface an instance runs: the same two in both standards (fmi2Instantiate's
/// fmuType; which fmi3Instantiate* made it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    /// Co-Simulation: the FMU integrates itself (fmi2DoStep, fmi3DoStep).
    CoSimulation,
    /// Model Exchange: the master integrates the continuous states.
    ModelExchange,
}

/// One standard's enumeration of its C functions, as far as the boundary's rules need it.
pub trait CallKind: Copy {
    /// The C name (for the log).
    fn name(self) -> &'static str;
    /// A function of the Model Exchange interface only.
    fn is_model_exchange(self) -> bool;
    /// A function of the Co-Simulation interface only.
    fn is_co_simulation_only(self) -> bool;
}

/// Implements [`CallKind`] for a front end's `Call` from its inherent `name`,
/// `is_model_exchange` and `is_co_simulation_only` (which its callers use without the trait).
#[macro_export]
#[doc(hidden)]
macro_rules! impl_call_kind {
    ($call:ty) => {
        impl $crate::fmu::boundary::CallKind for $call {
            fn name(self) -> &'static str {
                <$call>::name(self)
            }
            #[inline]
            fn is_model_exchange(self) -> bool {
                <$call>::is_model_exchange(self)
            }
            #[inline]
            fn is_co_simulation_only(self) -> bool {
                <$call>::is_co_simulation_only(self)
            }
        }
    };
}

impl Interface {
    /// Whether an instance of this interface has `call` at all: a Model Exchange function on a
    /// Co-Simulation instance, or a Co-Simulation one on a Model Exchange instance, is refused
    /// whatever the state (FMI 2.0 sections 3.2.3 and 4.2.4, FMI 3.0 section 2.3.1).
    #[inline]
    pub fn has(self, call: impl CallKind) -> bool {
        match self {
            Interface::CoSimulation => !call.is_model_exchange(),
            Interface::ModelExchange => !call.is_co_simulation_only(),
        }
    }
}

/// What the boundary needs of one standard's instance.
pub trait Guarded {
    /// The standard's status type (fmi2Status, fmi3Status).
    type Status: Copy;
    /// The standard's enumeration of its functions.
    type Call: CallKind;
    /// The status of a refused or failed call.
    const ERROR: Self::Status;
    /// The value every live instance of this binary carries in its header.
    const MAGIC: u64;
    /// The header's magic value, as found.
    fn magic(&self) -> u64;
    /// The interface the instance was made for.
    fn interface(&self) -> Interface;
    /// Whether the instance's state allows `call` (the state mask; on every call, so cheap).
    fn allows(&self, call: Self::Call) -> bool;
    /// The instance's state, for a `call` it does not allow ("state Instantiated"), with the
    /// standard's note on why, if it has one.
    fn state_refusal(&self, call: Self::Call) -> (String, &'static str);
    /// Logs an error with the standard's logger (as its categories and filters say).
    fn log_error(&mut self, msg: &str);
    /// After a contained panic: the model's `emergency_stop` (motors commanded off).
    fn emergency_stop(&mut self);
    /// After a contained panic: the standard's Error state (only reset or free leave it).
    fn enter_error_state(&mut self);
}

/// Logs why `call` is refused: the interface lacks it or the state forbids it (the slow path,
/// kept out of every call's code).
#[cold]
#[inline(never)]
fn refuse<I: Guarded>(inst: &mut I, call: I::Call, interface: Interface) {
    let why = if interface.has(call) {
        let (state, why) = inst.state_refusal(call);
        format!("{why} ({state})")
    } else {
        format!(" (a {interface:?} instance)")
    };
    inst.log_error(&format!("{}: Illegal call sequence.{why}", call.name()));
}

/// Logs an argument error of `call` (the slow path).
#[cold]
#[inline(never)]
fn log_refused<I: Guarded>(inst: &mut I, call: I::Call, reason: &str) {
    inst.log_error(&format!("{}: {reason}", call.name()));
}

/// The instance behind `c` if it is a live handle of this binary for an `I` (null, freed,
/// foreign or garbage: None, never dereferenced).
///
/// # Safety
/// As [`with_instance`].
#[inline(always)]
unsafe fn live<'a, I: Guarded>(c: *mut c_void) -> Option<&'a mut I> {
    if c.is_null() || !registry::is_live(c as usize, Kind::Instance) {
        return None;
    }
    // SAFETY: a live handle made by this binary's instantiate for an `I` (registry above).
    let inst = unsafe { &mut *c.cast::<I>() };
    (inst.magic() == I::MAGIC).then_some(inst)
}

/// The instance behind `c` when `call` is legal for its interface and state, by the checks of
/// [`with_instance`], which logs nothing: for a per-step path that calls no model code (so
/// nothing in it can panic) and hands whatever it does not accept to `with_instance`, which
/// checks again and explains.
///
/// # Safety
/// As [`with_instance`].
#[inline(always)]
pub unsafe fn admitted<'a, I: Guarded>(c: *mut c_void, call: I::Call) -> Option<&'a mut I> {
    // SAFETY: the caller's contract.
    let inst = unsafe { live::<I>(c) }?;
    (inst.interface().has(call) && inst.allows(call)).then_some(inst)
}

/// Runs `body` on the instance behind `c` when `call` is legal for its interface and state.
/// An argument error (`Err(reason)`) is logged and returns the error status with the instance
/// unchanged; a panic is logged and leaves the instance in the Error state.
///
/// # Safety
/// `c` must be null or a handle this binary's instantiate returned for an `I` and not yet freed
/// (anything else is refused by the registry without being read).
// Inlined into each C function, so that its `call` is a constant there and the interface and
// state masks fold to one test (docs/book/src/benchmarks.md: where a step's time goes).
#[inline(always)]
pub unsafe fn with_instance<I: Guarded>(
    c: *mut c_void,
    call: I::Call,
    body: impl FnOnce(&mut I) -> Result<I::Status, String>,
) -> I::Status {
    // SAFETY: the caller's contract.
    let Some(inst) = (unsafe { live::<I>(c) }) else {
        return I::ERROR;
    };
    let ptr: *mut I = inst;
    let interface = inst.interface();
    if !(interface.has(call) && inst.allows(call)) {
        refuse(inst, call, interface);
        return I::ERROR;
    }
    // The argument error is logged inside the closure, so that what crosses catch_unwind is
    // the status alone: a `Result<Status, String>` came back through memory, its 4-byte
    // status stored and reloaded as 8 bytes, a store-forwarding stall of about 5 ns a call
    // on this machine (docs/book/src/benchmarks.md: where a step's time goes).
    let guarded = catch_unwind(AssertUnwindSafe(|| match body(&mut *inst) {
        Ok(status) => status,
        Err(reason) => {
            log_refused(inst, call, &reason);
            I::ERROR
        }
    }));
    match guarded {
        Ok(status) => status,
        Err(payload) => {
            // SAFETY: as above. The model may be half-updated, hence the Error state.
            let inst = unsafe { &mut *ptr };
            let _ = catch_unwind(AssertUnwindSafe(|| inst.emergency_stop()));
            inst.enter_error_state();
            inst.log_error(&format!(
                "{}: internal error (contained panic: {}); reset or free the instance",
                call.name(),
                panic_message(payload.as_ref())
            ));
            I::ERROR
        }
    }
}
