//! Instantiation and the lifecycle calls (FMI 3.0 sections 2.3.1 to 2.3.4).

use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

use super::*;
use crate::fmi3::logging::Logger;
use crate::fmi3::model_description::instantiation_token;
use crate::fmu::c_args::c_str;
use crate::fmu::model::ModelEnv;

/// fmi3GetVersion.
pub fn version() -> *const c_char {
    c"3.0".as_ptr()
}

/// What both fmi3Instantiate* functions check and make (section 2.3.1): the token, the
/// name, the interface; the reason is logged before returning NULL.
///
/// # Safety
/// Pointer arguments must be null or valid for the FMI 3.0 contract.
#[allow(clippy::too_many_arguments)]
pub(super) unsafe fn instantiate<M: FmuModel>(
    call: &str,
    interface: Interface,
    instance_name: Fmi3String,
    token: Fmi3String,
    resource_path: Fmi3String,
    logging_on: Fmi3Boolean,
    environment: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
    refuse_reason: Option<String>,
) -> Fmi3Instance {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the master passes a NUL-terminated string or null (section 2.2.2).
        let name = unsafe { c_str(instance_name) }.unwrap_or("");
        let logger = Logger::new(log_message, environment, if name.is_empty() { "?" } else { name }, logging_on != 0);
        let refuse = |why: String| {
            logger.log(Fmi3Status::Error, &format!("{call}: {why}"));
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return refuse("instanceName is null or empty".into());
        }
        if let Some(why) = refuse_reason {
            return refuse(why);
        }
        if interface == Interface::ModelExchange && !M::capabilities().model_exchange() {
            return refuse(format!(
                "{} is a Co-Simulation FMU (no <ModelExchange> in its modelDescription)",
                M::info().identifier
            ));
        }
        let expected = instantiation_token::<M>();
        // SAFETY: as above.
        match unsafe { c_str(token) } {
            Some(t) if t == expected => {}
            Some(t) => {
                return refuse(format!(
                    "instantiationToken mismatch: the master passed {t}, this binary is {expected} \
                     (modelDescription.xml and binary are from different builds)"
                ))
            }
            None => return refuse("instantiationToken is null".into()),
        }
        // resourcePath is an absolute path with a trailing separator, or null (section 2.3.1).
        // SAFETY: as above.
        let resources = unsafe { c_str(resource_path) }.filter(|p| !p.is_empty()).map(PathBuf::from);
        let env = ModelEnv { resource_dir: resources.filter(|p| p.is_absolute()) };
        let c = Box::into_raw(Box::new(Instance::<M>::new(logger, env, expected, interface))) as Fmi3Instance;
        if !registry::register(c as usize, Kind::Instance) {
            // SAFETY: just made by Box::into_raw above and never handed out.
            let inst = unsafe { Box::from_raw(c as *mut Instance<M>) };
            inst.logger.log(
                Fmi3Status::Error,
                &format!("{call}: {} instances and FMU states are live already", registry::MAX_LIVE),
            );
            return std::ptr::null_mut();
        }
        c
    }));
    result.unwrap_or_else(|payload| {
        let _ = catch_unwind(AssertUnwindSafe(|| {
            // SAFETY: as above.
            let name = unsafe { c_str(instance_name) }.unwrap_or("?");
            Logger::new(log_message, environment, name, logging_on != 0).log(
                Fmi3Status::Error,
                &format!("{call}: internal error (contained panic: {})", panic_message(payload.as_ref())),
            );
        }));
        std::ptr::null_mut()
    })
}

/// fmi3InstantiateModelExchange.
///
/// # Safety
/// Pointer arguments must be null or valid for the FMI 3.0 contract.
pub unsafe fn instantiate_model_exchange<M: FmuModel>(
    instance_name: Fmi3String,
    token: Fmi3String,
    resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    environment: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
) -> Fmi3Instance {
    // SAFETY: forwarded contract.
    unsafe {
        instantiate::<M>(
            "fmi3InstantiateModelExchange",
            Interface::ModelExchange,
            instance_name,
            token,
            resource_path,
            logging_on,
            environment,
            log_message,
            None,
        )
    }
}

/// fmi3InstantiateCoSimulation: these FMUs have no Event Mode in Co-Simulation
/// (hasEventMode="false") and never return early, so eventModeUsed is refused and
/// earlyReturnAllowed changes nothing; the intermediate-update callback is never called.
///
/// # Safety
/// Pointer arguments must be null or valid for the FMI 3.0 contract.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: FmuModel>(
    instance_name: Fmi3String,
    token: Fmi3String,
    resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    event_mode_used: Fmi3Boolean,
    _early_return_allowed: Fmi3Boolean,
    _required_intermediate: *const Fmi3ValueReference,
    n_required_intermediate: usize,
    environment: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
    _intermediate_update: Fmi3IntermediateUpdateCallback,
) -> Fmi3Instance {
    let refuse = if event_mode_used != 0 {
        Some("eventModeUsed = true, but this FMU declares hasEventMode=\"false\"".to_string())
    } else if n_required_intermediate > 0 {
        Some("requiredIntermediateVariables given, but no variable has intermediateUpdate=\"true\"".to_string())
    } else {
        None
    };
    // SAFETY: forwarded contract.
    unsafe {
        instantiate::<M>(
            "fmi3InstantiateCoSimulation",
            Interface::CoSimulation,
            instance_name,
            token,
            resource_path,
            logging_on,
            environment,
            log_message,
            refuse,
        )
    }
}

/// fmi3FreeInstance: releases the instance; null and anything not live are ignored.
///
/// # Safety
/// `c` must be null or a handle of this binary.
pub unsafe fn free_instance<M: FmuModel>(c: Fmi3Instance) {
    if c.is_null() || !registry::unregister(c as usize, Kind::Instance) {
        return;
    }
    let ptr = c as *mut Instance<M>;
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: a live handle, now unregistered; the magic is cleared before the memory goes.
        unsafe {
            (*ptr).magic = 0;
            drop(Box::from_raw(ptr));
        }
    }));
}

/// fmi3SetDebugLogging.
///
/// # Safety
/// See `with_instance`; `categories` holds `n` strings.
pub unsafe fn set_debug_logging<M: FmuModel>(
    c: Fmi3Instance,
    logging_on: Fmi3Boolean,
    n: usize,
    categories: *const Fmi3String,
) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance; the array for null and its count.
    unsafe {
        with_instance::<M>(c, Call::SetDebugLogging, |inst| {
            let mut names = Vec::with_capacity(n);
            for &p in input(categories, n, "categories")? {
                names.push(c_str(p).ok_or("a category name is null or not UTF-8")?);
            }
            inst.logger.set_debug_logging(logging_on != 0, &names)?;
            Ok(Fmi3Status::Ok)
        })
    }
}

/// fmi3EnterInitializationMode: the experiment's times (FMI 2.0's fmi2SetupExperiment).
///
/// # Safety
/// See `with_instance`.
pub unsafe fn enter_initialization_mode<M: FmuModel>(
    c: Fmi3Instance,
    _tolerance_defined: Fmi3Boolean,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi3Boolean,
    stop_time: f64,
) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance before use.
    unsafe {
        with_instance::<M>(c, Call::EnterInitializationMode, |inst| {
            inst.run.set_experiment(start_time, stop_time_defined != 0, stop_time)?;
            inst.state = LifeState::InitializationMode;
            Ok(Fmi3Status::Ok)
        })
    }
}

/// fmi3ExitInitializationMode: the model checks its parameters and sets its initial state;
/// Model Exchange continues in Event Mode, Co-Simulation in Step Mode (section 2.3.3).
///
/// # Safety
/// See `with_instance`.
pub unsafe fn exit_initialization_mode<M: FmuModel>(c: Fmi3Instance) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance before use.
    unsafe {
        with_instance::<M>(c, Call::ExitInitializationMode, |inst| {
            let model_exchange = inst.interface == Interface::ModelExchange;
            match inst.run.initialize(model_exchange) {
                Ok(()) => {
                    // Model Exchange continues in Event Mode (FMI 2.0 section 3.2.3, FMI 3.0
                    // section 2.3.3).
                    inst.state = if model_exchange { LifeState::EventMode } else { LifeState::StepMode };
                    Ok(inst.flush_model_log())
                }
                Err(e) => Ok(inst.fail("fmi3ExitInitializationMode", e)),
            }
        })
    }
}

/// fmi3EnterEventMode (Model Exchange; a Co-Simulation instance has no Event Mode here).
///
/// # Safety
/// See `with_instance`.
pub unsafe fn enter_event_mode<M: FmuModel>(c: Fmi3Instance) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance before use.
    unsafe {
        with_instance::<M>(c, Call::EnterEventMode, |inst| {
            if inst.interface == Interface::CoSimulation {
                return Err(
                    "Illegal call sequence. (a Co-Simulation instance without Event Mode: hasEventMode=\"false\")"
                        .into(),
                );
            }
            inst.state = LifeState::EventMode;
            Ok(Fmi3Status::Ok)
        })
    }
}

/// fmi3Terminate.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn terminate<M: FmuModel>(c: Fmi3Instance) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance before use.
    unsafe {
        with_instance::<M>(c, Call::Terminate, |inst| {
            inst.run.terminate();
            inst.state = LifeState::Terminated;
            Ok(inst.flush_model_log())
        })
    }
}

/// fmi3Reset.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn reset<M: FmuModel>(c: Fmi3Instance) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance before use.
    unsafe {
        with_instance::<M>(c, Call::Reset, |inst| {
            inst.reset();
            Ok(Fmi3Status::Ok)
        })
    }
}

/// fmi3InstantiateScheduledExecution: these FMUs declare no ScheduledExecution interface,
/// so the call is logged (when a callback is given) and returns NULL.
///
/// # Safety
/// Pointer arguments must be null or valid for the FMI 3.0 contract.
pub unsafe fn instantiate_scheduled_execution<M: FmuModel>(
    instance_name: Fmi3String,
    logging_on: Fmi3Boolean,
    environment: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
) -> Fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the master passes a NUL-terminated string or null (section 2.2.2).
        let name = unsafe { c_str(instance_name) }.unwrap_or("?");
        Logger::new(log_message, environment, name, logging_on != 0).log(
            Fmi3Status::Error,
            &format!(
                "fmi3InstantiateScheduledExecution: {} declares no <ScheduledExecution> interface",
                M::info().identifier
            ),
        );
    }));
    std::ptr::null_mut()
}
