//! fmi2DoStep, the status queries and the calls this FMU does not provide (FMI 2.0 section 4.2).

use std::ffi::c_int;

use super::*;
use crate::fmi2::lifecycle::Call;
use crate::fmi2::model::FmuModel;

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
