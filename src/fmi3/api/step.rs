//! fmi3DoStep and the Co-Simulation calls (FMI 3.0 section 4.2).

use super::*;

/// fmi3DoStep (section 4.2.1): rejects a non-finite or non-positive step, a communication
/// point that is not the end of the previous step, and a step past the stop time. All four
/// out-parameters are written on every call that reaches the model.
///
/// # Safety
/// See `with_instance`; the out-parameters writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: FmuModel>(
    c: Fmi3Instance,
    t: f64,
    h: f64,
    _no_set_prior: Fmi3Boolean,
    event_handling_needed: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    early_return: *mut Fmi3Boolean,
    last_successful_time: *mut f64,
) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance; every out-parameter by put.
    unsafe {
        with_instance::<M>(c, Call::DoStep, |inst| {
            if event_handling_needed.is_null()
                || terminate_simulation.is_null()
                || early_return.is_null()
                || last_successful_time.is_null()
            {
                return Err("a null out-parameter (eventHandlingNeeded, terminateSimulation, earlyReturn or \
                            lastSuccessfulTime)"
                    .into());
            }
            let status = match inst.run.step(t, h)? {
                Ok(()) => inst.flush_model_log(),
                Err(e) => inst.fail("fmi3DoStep", e),
            };
            put(event_handling_needed, FMI3_FALSE, "eventHandlingNeeded")?;
            put(terminate_simulation, u8::from(inst.run.terminate_requested), "terminateSimulation")?;
            put(early_return, FMI3_FALSE, "earlyReturn")?;
            put(last_successful_time, inst.run.last_successful_time, "lastSuccessfulTime")?;
            Ok(status)
        })
    }
}
