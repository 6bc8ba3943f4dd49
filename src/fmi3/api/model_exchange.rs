//! The Model Exchange functions (FMI 3.0 section 3.2), fmi3UpdateDiscreteStates and the
//! partial derivatives (section 2.2.11). The master integrates; the model gives derivatives,
//! event indicators and its event updates.

use super::*;
use crate::fmu::access::{adjoint_derivative, directional_derivative};
use crate::fmu::model::{EventUpdate, Exchange};

fn nx<M: FmuModel>() -> usize {
    M::capabilities().continuous_states().len()
}

fn nz<M: FmuModel>() -> usize {
    M::capabilities().number_of_event_indicators()
}

/// fmi3UpdateDiscreteStates: one event iteration; every out-parameter written.
///
/// # Safety
/// See `with_instance`; the out-parameters writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn update_discrete_states<M: FmuModel>(
    c: Fmi3Instance,
    discrete_states_need_update: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    nominals_changed: *mut Fmi3Boolean,
    values_changed: *mut Fmi3Boolean,
    next_event_time_defined: *mut Fmi3Boolean,
    next_event_time: *mut f64,
) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance; every out-parameter by put.
    unsafe {
        with_instance::<M>(c, Call::UpdateDiscreteStates, |inst| {
            if [
                discrete_states_need_update,
                terminate_simulation,
                nominals_changed,
                values_changed,
                next_event_time_defined,
            ]
            .iter()
            .any(|p| p.is_null())
                || next_event_time.is_null()
            {
                return Err("a null out-parameter".into());
            }
            let result = inst.run.event_update();
            let u = match result {
                Ok(u) => u,
                Err(e) => return Ok(inst.fail("fmi3UpdateDiscreteStates", e)),
            };
            let EventUpdate {
                new_discrete_states_needed,
                terminate_simulation: terminate,
                values_of_continuous_states_changed,
                next_event_time: next,
            } = u;
            put(discrete_states_need_update, u8::from(new_discrete_states_needed), "discreteStatesNeedUpdate")?;
            put(terminate_simulation, u8::from(terminate), "terminateSimulation")?;
            put(nominals_changed, FMI3_FALSE, "nominalsOfContinuousStatesChanged")?;
            put(values_changed, u8::from(values_of_continuous_states_changed), "valuesOfContinuousStatesChanged")?;
            put(next_event_time_defined, u8::from(next.is_some()), "nextEventTimeDefined")?;
            put(next_event_time, next.unwrap_or(0.0), "nextEventTime")?;
            Ok(inst.flush_model_log())
        })
    }
}

/// fmi3EnterContinuousTimeMode.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn enter_continuous_time_mode<M: FmuModel>(c: Fmi3Instance) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance before use.
    unsafe {
        with_instance::<M>(c, Call::EnterContinuousTimeMode, |inst| {
            inst.state = LifeState::ContinuousTimeMode;
            Ok(Fmi3Status::Ok)
        })
    }
}

/// fmi3CompletedIntegratorStep: nothing to do (needsCompletedIntegratorStep="false"); both
/// out-parameters are written.
///
/// # Safety
/// See `with_instance`; the out-parameters writable.
pub unsafe fn completed_integrator_step<M: FmuModel>(
    c: Fmi3Instance,
    _no_set_prior: Fmi3Boolean,
    enter_event_mode: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance; the out-parameters by put.
    unsafe {
        with_instance::<M>(c, Call::CompletedIntegratorStep, |_| {
            put(enter_event_mode, FMI3_FALSE, "enterEventMode")?;
            put(terminate_simulation, FMI3_FALSE, "terminateSimulation")?;
            Ok(Fmi3Status::Ok)
        })
    }
}

/// fmi3SetTime.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn set_time<M: FmuModel>(c: Fmi3Instance, t: f64) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance before use.
    unsafe {
        with_instance::<M>(c, Call::SetTime, |inst| {
            if !t.is_finite() {
                return Err(format!("time {t} is not finite"));
            }
            inst.run.time = t;
            (M::capabilities().exchange()?.set_time)(&mut inst.run.model, t);
            Ok(Fmi3Status::Ok)
        })
    }
}

/// fmi3SetContinuousStates: a wrong count or a non-finite state is refused, nothing set.
///
/// # Safety
/// See `with_instance`; `x` holds `n` values.
pub unsafe fn set_continuous_states<M: FmuModel>(c: Fmi3Instance, x: *const f64, n: usize) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance; x by its count and input.
    unsafe {
        with_instance::<M>(c, Call::SetContinuousStates, |inst| {
            if n != nx::<M>() {
                return Err(format!("nContinuousStates = {n}, but {} has {}", M::info().identifier, nx::<M>()));
            }
            let x = input(x, n, "continuousStates")?;
            crate::fmu::access::check_states::<M>(x)?;
            (M::capabilities().exchange()?.set_continuous_states)(&mut inst.run.model, x);
            Ok(Fmi3Status::Ok)
        })
    }
}

/// Which of the model's Model Exchange array functions a getter calls.
type Selector<M> = fn(&Exchange<M>) -> fn(&M, &mut [f64]);

/// One of the array getters of Model Exchange: checks the count, fills the array.
///
/// # Safety
/// See `with_instance`; `out` holds `n` writable values.
unsafe fn get_array<M: FmuModel>(
    c: Fmi3Instance,
    call: Call,
    out: *mut f64,
    n: usize,
    want: fn() -> usize,
    fill: Selector<M>,
) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance; out by its count and output.
    unsafe {
        with_instance::<M>(c, call, |inst| {
            if n != want() {
                return Err(format!("n = {n}, but {} has {}", M::info().identifier, want()));
            }
            let out = output(out, n, "the array")?;
            fill(&M::capabilities().exchange()?)(&inst.run.model, out);
            if out.iter().all(|v| v.is_finite()) {
                Ok(Fmi3Status::Ok)
            } else {
                inst.logger.log(Fmi3Status::Discard, &format!("{}: a value is not finite: {out:?}", call.name()));
                Ok(Fmi3Status::Discard)
            }
        })
    }
}

/// fmi3GetContinuousStateDerivatives.
///
/// # Safety
/// See `with_instance`; `dx` holds `n` writable values.
pub unsafe fn get_derivatives<M: FmuModel>(c: Fmi3Instance, dx: *mut f64, n: usize) -> Fmi3Status {
    // SAFETY: forwarded contract.
    unsafe { get_array::<M>(c, Call::GetContinuousStateDerivatives, dx, n, nx::<M>, |e| e.get_derivatives) }
}

/// fmi3GetEventIndicators.
///
/// # Safety
/// See `with_instance`; `z` holds `n` writable values.
pub unsafe fn get_event_indicators<M: FmuModel>(c: Fmi3Instance, z: *mut f64, n: usize) -> Fmi3Status {
    // SAFETY: forwarded contract.
    unsafe { get_array::<M>(c, Call::GetEventIndicators, z, n, nz::<M>, |e| e.get_event_indicators) }
}

/// fmi3GetContinuousStates.
///
/// # Safety
/// See `with_instance`; `x` holds `n` writable values.
pub unsafe fn get_continuous_states<M: FmuModel>(c: Fmi3Instance, x: *mut f64, n: usize) -> Fmi3Status {
    // SAFETY: forwarded contract.
    unsafe { get_array::<M>(c, Call::GetContinuousStates, x, n, nx::<M>, |e| e.get_continuous_states) }
}

/// fmi3GetNominalsOfContinuousStates.
///
/// # Safety
/// See `with_instance`; `x` holds `n` writable values.
pub unsafe fn get_nominals<M: FmuModel>(c: Fmi3Instance, x: *mut f64, n: usize) -> Fmi3Status {
    // SAFETY: forwarded contract.
    unsafe { get_array::<M>(c, Call::GetNominalsOfContinuousStates, x, n, nx::<M>, |e| e.get_nominals) }
}

/// fmi3GetNumberOfContinuousStates and fmi3GetNumberOfEventIndicators.
///
/// # Safety
/// See `with_instance`; `n` writable.
pub unsafe fn get_number_of<M: FmuModel>(c: Fmi3Instance, call: Call, n: *mut usize) -> Fmi3Status {
    let count = if call == Call::GetNumberOfContinuousStates {
        nx::<M>()
    } else {
        M::capabilities().number_of_event_indicators()
    };
    // SAFETY: the handle is checked by with_instance; n by put.
    unsafe {
        with_instance::<M>(c, call, |_| {
            put(n, count, "the count")?;
            Ok(Fmi3Status::Ok)
        })
    }
}

/// fmi3GetDirectionalDerivative (sensitivity = J seed) and fmi3GetAdjointDerivative
/// (sensitivity = seed^T J), from the model's exact partials at the current time, states and
/// inputs (section 2.2.11). Every variable is a scalar: nSeed and nSensitivity are the
/// counts of knowns and unknowns (directional) or unknowns and knowns (adjoint).
///
/// # Safety
/// See `with_instance`; the arrays hold their counts.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_derivative<M: FmuModel>(
    c: Fmi3Instance,
    call: Call,
    unknowns: *const Fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const Fmi3ValueReference,
    n_knowns: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
) -> Fmi3Status {
    let adjoint = call == Call::GetAdjointDerivative;
    // SAFETY: the handle is checked by with_instance; the arrays by their counts.
    unsafe {
        with_instance::<M>(c, call, |inst| {
            if !M::capabilities().provides_directional_derivative() {
                return Err(format!("{} provides no partial derivatives", M::info().identifier));
            }
            let (want_seed, want_out) = if adjoint { (n_unknowns, n_knowns) } else { (n_knowns, n_unknowns) };
            if n_seed != want_seed || n_sensitivity != want_out {
                return Err(format!(
                    "nSeed = {n_seed} and nSensitivity = {n_sensitivity}, but the {n_unknowns} unknowns and \
                     {n_knowns} knowns are scalars: {want_seed} and {want_out}"
                ));
            }
            let u = input(unknowns, n_unknowns, "unknowns")?;
            let k = input(knowns, n_knowns, "knowns")?;
            let s = input(seed, n_seed, "seed")?;
            // Into a scratch first (the master may pass the seed's array as the sensitivity's).
            let mut scratch = crate::fmu::scratch::Scratch::new();
            let out = scratch.slice(n_sensitivity);
            if adjoint {
                adjoint_derivative(&inst.run.model, u, k, s, out)?;
            } else {
                directional_derivative(&inst.run.model, u, k, s, out)?;
            }
            output(sensitivity, n_sensitivity, "sensitivity")?.copy_from_slice(out);
            Ok(Fmi3Status::Ok)
        })
    }
}
