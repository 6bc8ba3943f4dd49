//! fmi2DoStep, the status queries and the calls this FMU does not provide (FMI 2.0 section 4.2).

use super::*;
use crate::fmi2::lifecycle::Call;
use crate::fmu::model::FmuModel;

/// A function that this FMU declares it does not provide: logged, fmi2Error.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn unsupported<M: FmuModel>(c: Fmi2Component, call: Call, why: &'static str) -> Fmi2Status {
    // SAFETY: `c` and the pointer arguments meet this function's # Safety contract, which is
    // with_instance's: the handle is checked there before use, the arrays hold nvr elements.
    unsafe { with_instance::<M>(c, call, |_| Err(format!("not supported: {why}"))) }
}

/// fmi2DoStep (section 4.2.2): rejects a non-finite or non-positive step, a communication
/// point that is not the end of the previous step, and a step past the stop time.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn do_step<M: FmuModel>(c: Fmi2Component, t: f64, h: f64, _no_set_prior: Fmi2Boolean) -> Fmi2Status {
    // SAFETY: `c` and the pointer arguments meet this function's # Safety contract, which is
    // with_instance's: the handle is checked there before use, the arrays hold nvr elements.
    unsafe {
        with_instance::<M>(c, Call::DoStep, |inst| match inst.run.step(t, h)? {
            Ok(()) => Ok(inst.flush_model_log()),
            Err(e) => Ok(inst.fail("fmi2DoStep", e)),
        })
    }
}

/// fmi2GetStatus / fmi2GetIntegerStatus / fmi2GetStringStatus: only meaningful for
/// asynchronous steps, which this FMU does not run; section 4.2.3: a status the FMU cannot
/// give returns fmi2Discard (the instance is fine, fmi2Error would oblige a reset).
///
/// # Safety
/// See `with_instance`.
pub unsafe fn status_unsupported<M: FmuModel>(c: Fmi2Component, call: Call, kind: Fmi2StatusKind) -> Fmi2Status {
    // SAFETY: `c` and the pointer arguments meet this function's # Safety contract, which is
    // with_instance's: the handle is checked there before use, the arrays hold nvr elements.
    unsafe {
        with_instance::<M>(c, call, |inst| {
            Ok(status_not_available(
                inst,
                call,
                format!(
                    "status kind {kind} is not provided (fmi2DoStep is synchronous; \
                     use fmi2GetRealStatus(fmi2LastSuccessfulTime) or fmi2GetBooleanStatus(fmi2Terminated))"
                ),
            ))
        })
    }
}

/// Logs why a status is not available and returns fmi2Discard (section 4.2.3).
fn status_not_available<M: FmuModel>(inst: &mut Instance<M>, call: Call, why: String) -> Fmi2Status {
    inst.logger.log(Fmi2Status::Discard, &format!("{}: {why}", call.name()));
    Fmi2Status::Discard
}

/// fmi2GetRealStatus: fmi2LastSuccessfulTime.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn get_real_status<M: FmuModel>(c: Fmi2Component, kind: Fmi2StatusKind, value: *mut f64) -> Fmi2Status {
    // SAFETY: `c` and the pointer arguments meet this function's # Safety contract, which is
    // with_instance's: the handle is checked there before use, the arrays hold nvr elements.
    unsafe {
        with_instance::<M>(c, Call::GetRealStatus, |inst| {
            if value.is_null() {
                return Err("value pointer is null".into());
            }
            if kind != status_kind::LAST_SUCCESSFUL_TIME {
                let why = format!("status kind {kind} is not a Real status (use fmi2LastSuccessfulTime)");
                return Ok(status_not_available(inst, Call::GetRealStatus, why));
            }
            *value = inst.run.last_successful_time;
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2GetBooleanStatus: fmi2Terminated (true after a failed step).
///
/// # Safety
/// See `with_instance`.
pub unsafe fn get_boolean_status<M: FmuModel>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: `c` and the pointer arguments meet this function's # Safety contract, which is
    // with_instance's: the handle is checked there before use, the arrays hold nvr elements.
    unsafe {
        with_instance::<M>(c, Call::GetBooleanStatus, |inst| {
            if value.is_null() {
                return Err("value pointer is null".into());
            }
            if kind != status_kind::TERMINATED {
                let why = format!("status kind {kind} is not a Boolean status (use fmi2Terminated)");
                return Ok(status_not_available(inst, Call::GetBooleanStatus, why));
            }
            *value = if inst.run.terminate_requested { FMI2_TRUE } else { FMI2_FALSE };
            Ok(Fmi2Status::Ok)
        })
    }
}
