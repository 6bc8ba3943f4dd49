//! The Model Exchange functions (FMI 2.0 section 3.2) and fmi2GetDirectionalDerivative
//! (section 2.1.9). The master integrates; the model gives derivatives, event indicators and
//! its event updates. State masks in `lifecycle`.

use std::slice;

use super::*;
use crate::fmu::model::{EventUpdate, Exchange};

pub use crate::fmi2::ffi::Fmi2EventInfo;

fn nx<M: FmuModel>() -> usize {
    M::capabilities().continuous_states().len()
}

fn nz<M: FmuModel>() -> usize {
    M::capabilities().number_of_event_indicators()
}

/// Checks an array pointer and its length against the model's count.
fn counted<M: FmuModel>(p: *const f64, n: usize, want: usize, what: &str) -> Result<(), String> {
    if n != want {
        return Err(format!("{what}: n = {n}, but {} has {want}", M::info().identifier));
    }
    if p.is_null() && n > 0 {
        return Err(format!("{what}: null array with n = {n}"));
    }
    Ok(())
}

/// fmi2EnterEventMode.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn enter_event_mode<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: the handle is checked by with_instance before use.
    unsafe {
        with_instance::<M>(c, Call::EnterEventMode, |inst| {
            inst.state = LifeState::EventMode;
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2NewDiscreteStates: one event iteration; fills every field of `info` on every call.
///
/// # Safety
/// See `with_instance`; `info` null or writable.
pub unsafe fn new_discrete_states<M: FmuModel>(c: Fmi2Component, info: *mut Fmi2EventInfo) -> Fmi2Status {
    // SAFETY: the handle is checked by with_instance before use; info is checked for null.
    unsafe {
        with_instance::<M>(c, Call::NewDiscreteStates, |inst| {
            if info.is_null() {
                return Err("null fmi2EventInfo".into());
            }
            let result = inst.run.event_update();
            match result {
                Ok(u) => {
                    let EventUpdate {
                        new_discrete_states_needed,
                        terminate_simulation,
                        values_of_continuous_states_changed,
                        next_event_time,
                    } = u;
                    // SAFETY: non-null (checked above), the master's struct for this call.
                    let out = &mut *info;
                    *out = Fmi2EventInfo {
                        new_discrete_states_needed: i32::from(new_discrete_states_needed),
                        terminate_simulation: i32::from(terminate_simulation),
                        nominals_of_continuous_states_changed: 0,
                        values_of_continuous_states_changed: i32::from(values_of_continuous_states_changed),
                        next_event_time_defined: i32::from(next_event_time.is_some()),
                        next_event_time: next_event_time.unwrap_or(0.0),
                    };
                    Ok(inst.flush_model_log())
                }
                Err(e) => Ok(inst.fail("fmi2NewDiscreteStates", e)),
            }
        })
    }
}

/// fmi2EnterContinuousTimeMode.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn enter_continuous_time_mode<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: the handle is checked by with_instance before use.
    unsafe {
        with_instance::<M>(c, Call::EnterContinuousTimeMode, |inst| {
            inst.state = LifeState::ContinuousTimeMode;
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2CompletedIntegratorStep: nothing to do (no step events, no dynamic state selection);
/// both out-flags are always written.
///
/// # Safety
/// See `with_instance`; the flag pointers null or writable.
pub unsafe fn completed_integrator_step<M: FmuModel>(
    c: Fmi2Component,
    _no_set_fmu_state_prior: Fmi2Boolean,
    enter_event_mode: *mut Fmi2Boolean,
    terminate_simulation: *mut Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: the handle is checked by with_instance before use; the flags for null.
    unsafe {
        with_instance::<M>(c, Call::CompletedIntegratorStep, |_| {
            if enter_event_mode.is_null() || terminate_simulation.is_null() {
                return Err("null enterEventMode or terminateSimulation".into());
            }
            // SAFETY: non-null, the master's flags for this call.
            *enter_event_mode = 0;
            // SAFETY: as above.
            *terminate_simulation = 0;
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2SetTime.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn set_time<M: FmuModel>(c: Fmi2Component, t: f64) -> Fmi2Status {
    // SAFETY: the handle is checked by with_instance before use.
    unsafe {
        with_instance::<M>(c, Call::SetTime, |inst| {
            if !t.is_finite() {
                return Err(format!("time {t} is not finite"));
            }
            inst.run.time = t;
            (M::capabilities().exchange()?.set_time)(&mut inst.run.model, t);
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2SetContinuousStates: a non-finite state is refused and nothing is set.
///
/// # Safety
/// See `with_instance`; `x` holds `n` values.
pub unsafe fn set_continuous_states<M: FmuModel>(c: Fmi2Component, x: *const f64, n: usize) -> Fmi2Status {
    // SAFETY: the handle is checked by with_instance; x is checked for null and length.
    unsafe {
        with_instance::<M>(c, Call::SetContinuousStates, |inst| {
            counted::<M>(x, n, nx::<M>(), "fmi2SetContinuousStates")?;
            // SAFETY: non-null with n elements (checked above; the master's contract).
            let x = if n == 0 { &[][..] } else { slice::from_raw_parts(x, n) };
            crate::fmu::access::check_states::<M>(x)?;
            (M::capabilities().exchange()?.set_continuous_states)(&mut inst.run.model, x);
            Ok(Fmi2Status::Ok)
        })
    }
}

/// Which of the model's Model Exchange array functions a getter calls.
type Selector<M> = fn(&Exchange<M>) -> fn(&M, &mut [f64]);

/// One of the array getters of Model Exchange: checks the count, fills the array.
unsafe fn get_array<M: FmuModel>(
    c: Fmi2Component,
    call: Call,
    out: *mut f64,
    n: usize,
    want: fn() -> usize,
    fill: Selector<M>,
) -> Fmi2Status {
    // SAFETY: the handle is checked by with_instance; out is checked for null and length.
    unsafe {
        with_instance::<M>(c, call, |inst| {
            counted::<M>(out, n, want(), call.name())?;
            if n == 0 {
                return Ok(Fmi2Status::Ok);
            }
            // SAFETY: non-null with n writable elements (checked above; the master's contract).
            let out = slice::from_raw_parts_mut(out, n);
            fill(&M::capabilities().exchange()?)(&inst.run.model, out);
            if out.iter().all(|v| v.is_finite()) {
                Ok(Fmi2Status::Ok)
            } else {
                inst.logger.log(Fmi2Status::Discard, &format!("{}: a value is not finite: {out:?}", call.name()));
                Ok(Fmi2Status::Discard)
            }
        })
    }
}

/// fmi2GetDerivatives.
///
/// # Safety
/// See `with_instance`; `dx` holds `n` writable values.
pub unsafe fn get_derivatives<M: FmuModel>(c: Fmi2Component, dx: *mut f64, n: usize) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { get_array::<M>(c, Call::GetDerivatives, dx, n, nx::<M>, |e| e.get_derivatives) }
}

/// fmi2GetEventIndicators.
///
/// # Safety
/// See `with_instance`; `z` holds `n` writable values.
pub unsafe fn get_event_indicators<M: FmuModel>(c: Fmi2Component, z: *mut f64, n: usize) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { get_array::<M>(c, Call::GetEventIndicators, z, n, nz::<M>, |e| e.get_event_indicators) }
}

/// fmi2GetContinuousStates.
///
/// # Safety
/// See `with_instance`; `x` holds `n` writable values.
pub unsafe fn get_continuous_states<M: FmuModel>(c: Fmi2Component, x: *mut f64, n: usize) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { get_array::<M>(c, Call::GetContinuousStates, x, n, nx::<M>, |e| e.get_continuous_states) }
}

/// fmi2GetNominalsOfContinuousStates.
///
/// # Safety
/// See `with_instance`; `x` holds `n` writable values.
pub unsafe fn get_nominals<M: FmuModel>(c: Fmi2Component, x: *mut f64, n: usize) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { get_array::<M>(c, Call::GetNominalsOfContinuousStates, x, n, nx::<M>, |e| e.get_nominals) }
}

/// fmi2GetDirectionalDerivative (FMI 2.0 section 2.1.9): dvUnknown = (d unknown / d known)
/// dvKnown at the current time, states and inputs, from the model's exact partials; a pair
/// the model does not provide is an error naming it. No side effects.
///
/// # Safety
/// See `with_instance`; the arrays hold the counts given, `dv_unknown` writable.
pub unsafe fn get_directional_derivative<M: FmuModel>(
    c: Fmi2Component,
    unknown: *const Fmi2ValueReference,
    n_unknown: usize,
    known: *const Fmi2ValueReference,
    n_known: usize,
    dv_known: *const f64,
    dv_unknown: *mut f64,
) -> Fmi2Status {
    // SAFETY: the handle is checked by with_instance; every array for null before use.
    unsafe {
        with_instance::<M>(c, Call::GetDirectionalDerivative, |inst| {
            if !M::capabilities().provides_directional_derivative() {
                return Err(format!("{} has providesDirectionalDerivative=\"false\"", M::info().identifier));
            }
            if (n_unknown > 0 && (unknown.is_null() || dv_unknown.is_null()))
                || (n_known > 0 && (known.is_null() || dv_known.is_null()))
            {
                return Err("a null array with a nonzero count".into());
            }
            let (u, k, seed) = if n_unknown == 0 {
                return Ok(Fmi2Status::Ok);
            } else if n_known == 0 {
                (slice::from_raw_parts(unknown, n_unknown), &[][..], &[][..])
            } else {
                (
                    slice::from_raw_parts(unknown, n_unknown),
                    slice::from_raw_parts(known, n_known),
                    slice::from_raw_parts(dv_known, n_known),
                )
            };
            // Into a scratch first: a refused call leaves dvUnknown as it was.
            let mut scratch = crate::fmu::scratch::Scratch::new();
            let out = scratch.slice(n_unknown);
            crate::fmu::access::directional_derivative(&inst.run.model, u, k, seed, out)?;
            // SAFETY: non-null with n_unknown writable elements (checked above).
            slice::from_raw_parts_mut(dv_unknown, n_unknown).copy_from_slice(out);
            Ok(Fmi2Status::Ok)
        })
    }
}
