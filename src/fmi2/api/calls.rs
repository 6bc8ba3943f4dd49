//! Instantiation and the lifecycle calls (FMI 2.0 sections 2.1.5 and 4.2.4).

use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::slice;

use super::*;
use crate::fmi2::instance::{Instance, Interface};
use crate::fmi2::lifecycle::{Call, LifeState};
use crate::fmi2::logging::Logger;
use crate::fmi2::model_description::guid;
use crate::fmi2::uri::resource_path;
use crate::fmu::model::{FmuModel, ModelEnv};
use crate::fmu::registry::{self, Kind};

/// fmi2GetTypesPlatform.
pub fn types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// fmi2GetVersion.
pub fn version() -> *const c_char {
    c"2.0".as_ptr()
}

/// fmi2Instantiate (section 2.1.5): checks the GUID, the FMU type, the instance name and
/// the logger, and logs the reason before returning NULL.
///
/// # Safety
/// Pointer arguments must be null or valid for the FMI 2.0 contract.
pub unsafe fn instantiate<M: FmuModel>(
    instance_name: Fmi2String,
    fmu_type: Fmi2Type,
    fmu_guid: Fmi2String,
    resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-null, points to the master's callback struct.
        let callbacks = unsafe { *functions };
        if callbacks.logger.is_none() {
            return std::ptr::null_mut();
        }
        // SAFETY: the master passes a NUL-terminated string or null (FMI 2.0 section 2.1.2).
        let name = unsafe { c_str(instance_name) }.unwrap_or("");
        let logger = Logger::new(callbacks, if name.is_empty() { "?" } else { name }, logging_on != 0);
        let refuse = |why: String| {
            logger.log(Fmi2Status::Error, &format!("fmi2Instantiate: {why}"));
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return refuse("instanceName is null or empty".into());
        }
        let interface = match fmu_type {
            FMI2_CO_SIMULATION => Interface::CoSimulation,
            FMI2_MODEL_EXCHANGE if M::capabilities().model_exchange() => Interface::ModelExchange,
            FMI2_MODEL_EXCHANGE => {
                return refuse(format!(
                    "{} is a Co-Simulation FMU (no <ModelExchange> in its modelDescription); fmuType \
                     fmi2ModelExchange was requested",
                    M::info().identifier
                ))
            }
            other => {
                return refuse(format!("fmuType {other} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"))
            }
        };
        let expected = guid::<M>();
        // SAFETY: the master passes a NUL-terminated string or null (FMI 2.0 section 2.1.2).
        match unsafe { c_str(fmu_guid) } {
            Some(g) if g == expected => {}
            Some(g) => {
                return refuse(format!(
                    "GUID mismatch: the master passed {g}, this binary is {expected} \
                     (modelDescription.xml and binary are from different builds)"
                ))
            }
            None => return refuse("fmuGUID is null".into()),
        }
        // SAFETY: the master passes a NUL-terminated string or null (FMI 2.0 section 2.1.2).
        let location = unsafe { c_str(resource_location) };
        let env = ModelEnv { resource_dir: location.and_then(resource_path) };
        if env.resource_dir.is_none() && location.is_some_and(|l| !l.is_empty()) {
            logger.log(
                Fmi2Status::Warning,
                &format!("fmi2Instantiate: resource location {location:?} is not a local file URI"),
            );
        }
        let c = Box::into_raw(Box::new(Instance::<M>::new(logger, env, expected, interface))) as Fmi2Component;
        if !registry::register(c as usize, Kind::Instance) {
            // SAFETY: just made by Box::into_raw above and never handed out.
            let inst = unsafe { Box::from_raw(c as *mut Instance<M>) };
            inst.logger.log(
                Fmi2Status::Error,
                &format!("fmi2Instantiate: {} instances and FMU states are live already", registry::MAX_LIVE),
            );
            return std::ptr::null_mut();
        }
        c
    }));
    result.unwrap_or_else(|payload| {
        // A contained panic still says why instantiation failed (when the master's logger
        // and loggingOn allow it), then NULL.
        let _ = catch_unwind(AssertUnwindSafe(|| {
            if functions.is_null() {
                return;
            }
            // SAFETY: non-null, the master's callback struct (as above).
            let callbacks = unsafe { *functions };
            if callbacks.logger.is_some() {
                // SAFETY: the master passes a NUL-terminated string or null (FMI 2.0 section 2.1.2).
                let name = unsafe { c_str(instance_name) }.unwrap_or("?");
                Logger::new(callbacks, name, logging_on != 0).log(
                    Fmi2Status::Error,
                    &format!("fmi2Instantiate: internal error (contained panic: {})", panic_message(payload.as_ref())),
                );
            }
        }));
        std::ptr::null_mut()
    })
}

/// fmi2FreeInstance: releases the instance; null is ignored.
///
/// # Safety
/// `c` must be null or a live handle of `instantiate::<M>`.
pub unsafe fn free_instance<M: FmuModel>(c: Fmi2Component) {
    if c.is_null() {
        return;
    }
    // Only a live handle is freed, once: a repeated or foreign free is ignored.
    if !registry::unregister(c as usize, Kind::Instance) {
        return;
    }
    let ptr = c as *mut Instance<M>;
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: live handle; the magic is cleared before the memory is released.
        unsafe {
            (*ptr).magic = 0;
            drop(Box::from_raw(ptr));
        }
    }));
}

/// fmi2SetDebugLogging.
///
/// # Safety
/// See `with_instance`; `categories` must hold `n` strings.
pub unsafe fn set_debug_logging<M: FmuModel>(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    // SAFETY: `c` and the pointer arguments meet this function's # Safety contract, which is
    // with_instance's: the handle is checked there before use, the arrays hold nvr elements.
    unsafe {
        with_instance::<M>(c, Call::SetDebugLogging, |inst| {
            let mut names = Vec::with_capacity(n);
            if n > 0 {
                if categories.is_null() {
                    return Err(format!("categories is null with nCategories = {n}"));
                }
                for &p in slice::from_raw_parts(categories, n) {
                    names.push(c_str(p).ok_or("a category name is null or not UTF-8")?);
                }
            }
            inst.logger.set_debug_logging(logging_on != 0, &names)?;
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2SetupExperiment.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn setup_experiment<M: FmuModel>(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi2Boolean,
    stop_time: f64,
) -> Fmi2Status {
    // SAFETY: `c` and the pointer arguments meet this function's # Safety contract, which is
    // with_instance's: the handle is checked there before use, the arrays hold nvr elements.
    unsafe {
        with_instance::<M>(c, Call::SetupExperiment, |inst| {
            inst.run.set_experiment(start_time, stop_time_defined != 0, stop_time)?;
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2EnterInitializationMode.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn enter_initialization_mode<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` and the pointer arguments meet this function's # Safety contract, which is
    // with_instance's: the handle is checked there before use, the arrays hold nvr elements.
    unsafe {
        with_instance::<M>(c, Call::EnterInitializationMode, |inst| {
            inst.run.model.set_start_time(inst.run.start_time);
            inst.state = LifeState::InitializationMode;
            Ok(Fmi2Status::Ok)
        })
    }
}

/// fmi2ExitInitializationMode: the model checks its parameters and sets its initial state.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn exit_initialization_mode<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` and the pointer arguments meet this function's # Safety contract, which is
    // with_instance's: the handle is checked there before use, the arrays hold nvr elements.
    unsafe {
        with_instance::<M>(c, Call::ExitInitializationMode, |inst| {
            let model_exchange = inst.interface == Interface::ModelExchange;
            match inst.run.initialize(model_exchange) {
                Ok(()) => {
                    // Model Exchange continues in Event Mode (FMI 2.0 section 3.2.3, FMI 3.0
                    // section 2.3.3).
                    inst.state = if model_exchange { LifeState::EventMode } else { LifeState::StepComplete };
                    Ok(inst.flush_model_log())
                }
                Err(e) => Ok(inst.fail("fmi2ExitInitializationMode", e)),
            }
        })
    }
}

/// fmi2Terminate.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn terminate<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` and the pointer arguments meet this function's # Safety contract, which is
    // with_instance's: the handle is checked there before use, the arrays hold nvr elements.
    unsafe {
        with_instance::<M>(c, Call::Terminate, |inst| {
            inst.run.terminate();
            inst.state = LifeState::Terminated;
            Ok(inst.flush_model_log())
        })
    }
}

/// fmi2Reset.
///
/// # Safety
/// See `with_instance`.
pub unsafe fn reset<M: FmuModel>(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` and the pointer arguments meet this function's # Safety contract, which is
    // with_instance's: the handle is checked there before use, the arrays hold nvr elements.
    unsafe {
        with_instance::<M>(c, Call::Reset, |inst| {
            inst.reset();
            Ok(Fmi2Status::Ok)
        })
    }
}
