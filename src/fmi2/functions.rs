//! The FMI 2.0 C functions (fmi2FunctionTypes.h, FMI 2.0 sections 2.1, 3.2 and 4.2), each
//! stated once: its parameters and return type, and the `api` call its export shim makes.
//! `fmi_c_functions!` (crate::fmu::c_functions) expands a table into the per-function C types
//! and symbols below, the shims of `export_fmu!` / `export_fmu_me!`, and the header check of
//! tests/c_signatures.rs.
//!
//! Enumerations that the master passes in (fmi2Type, fmi2StatusKind) are `c_uint`, the type
//! a C compiler gives these enums, and are range-checked before use (an out-of-range value in
//! a Rust enum would be undefined behaviour).

#[allow(unused_imports)]
use super::ffi::*;

/// The 34 functions every FMI 2.0 binary of this project exports: the common and the
/// Co-Simulation functions (FMI 2.0 sections 2.1 and 4.2).
#[doc(hidden)]
#[macro_export]
macro_rules! fmi2_co_simulation_functions {
    ($($mode:tt)*) => {
        $crate::fmi_c_functions! { $($mode)*;
            fn fmi2GetTypesPlatform() -> Fmi2String => api::types_platform();
            fn fmi2GetVersion() -> Fmi2String => api::version();
            fn fmi2SetDebugLogging(c: Fmi2Component, logging_on: Fmi2Boolean, n: usize, categories: *const Fmi2String) -> Fmi2Status => api::set_debug_logging::<M>(c, logging_on, n, categories);
            fn fmi2Instantiate(instance_name: Fmi2String, fmu_type: Fmi2Type, guid: Fmi2String, resource_location: Fmi2String, functions: *const Fmi2CallbackFunctions, visible: Fmi2Boolean, logging_on: Fmi2Boolean) -> Fmi2Component => api::instantiate::<M>(instance_name, fmu_type, guid, resource_location, functions, visible, logging_on);
            fn fmi2FreeInstance(c: Fmi2Component) => api::free_instance::<M>(c);
            fn fmi2SetupExperiment(c: Fmi2Component, tolerance_defined: Fmi2Boolean, tolerance: Fmi2Real, start_time: Fmi2Real, stop_time_defined: Fmi2Boolean, stop_time: Fmi2Real) -> Fmi2Status => api::setup_experiment::<M>(c, tolerance_defined, tolerance, start_time, stop_time_defined, stop_time);
            fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status => api::enter_initialization_mode::<M>(c);
            fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status => api::exit_initialization_mode::<M>(c);
            fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status => api::terminate::<M>(c);
            fn fmi2Reset(c: Fmi2Component) -> Fmi2Status => api::reset::<M>(c);
            fn fmi2GetReal(c: Fmi2Component, vr: *const Fmi2ValueReference, nvr: usize, value: *mut Fmi2Real) -> Fmi2Status => api::get_real::<M>(c, vr, nvr, value);
            fn fmi2GetInteger(c: Fmi2Component, vr: *const Fmi2ValueReference, nvr: usize, value: *mut Fmi2Integer) -> Fmi2Status => api::get_integer::<M>(c, vr, nvr, value);
            fn fmi2GetBoolean(c: Fmi2Component, vr: *const Fmi2ValueReference, nvr: usize, value: *mut Fmi2Boolean) -> Fmi2Status => api::get_boolean::<M>(c, vr, nvr, value);
            fn fmi2GetString(c: Fmi2Component, vr: *const Fmi2ValueReference, nvr: usize, value: *mut Fmi2String) -> Fmi2Status => api::get_string::<M>(c, vr, nvr, value);
            fn fmi2SetReal(c: Fmi2Component, vr: *const Fmi2ValueReference, nvr: usize, value: *const Fmi2Real) -> Fmi2Status => api::set_real::<M>(c, vr, nvr, value);
            fn fmi2SetInteger(c: Fmi2Component, vr: *const Fmi2ValueReference, nvr: usize, value: *const Fmi2Integer) -> Fmi2Status => api::set_integer::<M>(c, vr, nvr, value);
            fn fmi2SetBoolean(c: Fmi2Component, vr: *const Fmi2ValueReference, nvr: usize, value: *const Fmi2Boolean) -> Fmi2Status => api::set_boolean::<M>(c, vr, nvr, value);
            fn fmi2SetString(c: Fmi2Component, vr: *const Fmi2ValueReference, nvr: usize, value: *const Fmi2String) -> Fmi2Status => api::set_string::<M>(c, vr, nvr, value);
            fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status => api::get_fmu_state::<M>(c, state);
            fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status => api::set_fmu_state::<M>(c, state);
            fn fmi2FreeFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status => api::free_fmu_state::<M>(c, state);
            fn fmi2SerializedFMUstateSize(c: Fmi2Component, state: Fmi2FmuState, size: *mut usize) -> Fmi2Status => api::serialized_fmu_state_size::<M>(c, state, size);
            fn fmi2SerializeFMUstate(c: Fmi2Component, state: Fmi2FmuState, bytes: *mut Fmi2Byte, size: usize) -> Fmi2Status => api::serialize_fmu_state::<M>(c, state, bytes, size);
            fn fmi2DeSerializeFMUstate(c: Fmi2Component, bytes: *const Fmi2Byte, size: usize, state: *mut Fmi2FmuState) -> Fmi2Status => api::de_serialize_fmu_state::<M>(c, bytes, size, state);
            fn fmi2GetDirectionalDerivative(c: Fmi2Component, unknown: *const Fmi2ValueReference, n_unknown: usize, known: *const Fmi2ValueReference, n_known: usize, dv_known: *const Fmi2Real, dv_unknown: *mut Fmi2Real) -> Fmi2Status
                => if <M as $crate::fmu::FmuModel>::capabilities().provides_directional_derivative() {
                    api::get_directional_derivative::<M>(c, unknown, n_unknown, known, n_known, dv_known, dv_unknown)
                } else {
                    api::unsupported::<M>(c, Call::GetDirectionalDerivative, "providesDirectionalDerivative=\"false\"")
                };
            fn fmi2SetRealInputDerivatives(c: Fmi2Component, _vr: *const Fmi2ValueReference, _nvr: usize, _order: *const Fmi2Integer, _value: *const Fmi2Real) -> Fmi2Status => api::unsupported::<M>(c, Call::SetRealInputDerivatives, "canInterpolateInputs=\"false\": inputs are held over each step");
            fn fmi2GetRealOutputDerivatives(c: Fmi2Component, _vr: *const Fmi2ValueReference, _nvr: usize, _order: *const Fmi2Integer, _value: *mut Fmi2Real) -> Fmi2Status => api::unsupported::<M>(c, Call::GetRealOutputDerivatives, "maxOutputDerivativeOrder=\"0\"");
            fn fmi2DoStep(c: Fmi2Component, t: Fmi2Real, h: Fmi2Real, no_set_prior: Fmi2Boolean) -> Fmi2Status => api::do_step::<M>(c, t, h, no_set_prior);
            fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status => api::unsupported::<M>(c, Call::CancelStep, "fmi2DoStep is synchronous");
            fn fmi2GetStatus(c: Fmi2Component, kind: Fmi2StatusKind, _value: *mut Fmi2Status) -> Fmi2Status => api::status_unsupported::<M>(c, Call::GetStatus, kind);
            fn fmi2GetRealStatus(c: Fmi2Component, kind: Fmi2StatusKind, value: *mut Fmi2Real) -> Fmi2Status => api::get_real_status::<M>(c, kind, value);
            fn fmi2GetIntegerStatus(c: Fmi2Component, kind: Fmi2StatusKind, _value: *mut Fmi2Integer) -> Fmi2Status => api::status_unsupported::<M>(c, Call::GetIntegerStatus, kind);
            fn fmi2GetBooleanStatus(c: Fmi2Component, kind: Fmi2StatusKind, value: *mut Fmi2Boolean) -> Fmi2Status => api::get_boolean_status::<M>(c, kind, value);
            fn fmi2GetStringStatus(c: Fmi2Component, kind: Fmi2StatusKind, _value: *mut Fmi2String) -> Fmi2Status => api::status_unsupported::<M>(c, Call::GetStringStatus, kind);
        }
    };
}

/// The 10 Model Exchange functions (FMI 2.0 section 3.2), exported by `export_fmu_me!`.
#[doc(hidden)]
#[macro_export]
macro_rules! fmi2_model_exchange_functions {
    ($($mode:tt)*) => {
        $crate::fmi_c_functions! { $($mode)*;
            fn fmi2EnterEventMode(c: Fmi2Component) -> Fmi2Status => api::enter_event_mode::<M>(c);
            fn fmi2NewDiscreteStates(c: Fmi2Component, info: *mut Fmi2EventInfo) -> Fmi2Status => api::new_discrete_states::<M>(c, info);
            fn fmi2EnterContinuousTimeMode(c: Fmi2Component) -> Fmi2Status => api::enter_continuous_time_mode::<M>(c);
            fn fmi2CompletedIntegratorStep(c: Fmi2Component, no_set_prior: Fmi2Boolean, enter_event_mode: *mut Fmi2Boolean, terminate_simulation: *mut Fmi2Boolean) -> Fmi2Status => api::completed_integrator_step::<M>(c, no_set_prior, enter_event_mode, terminate_simulation);
            fn fmi2SetTime(c: Fmi2Component, t: Fmi2Real) -> Fmi2Status => api::set_time::<M>(c, t);
            fn fmi2SetContinuousStates(c: Fmi2Component, x: *const Fmi2Real, n: usize) -> Fmi2Status => api::set_continuous_states::<M>(c, x, n);
            fn fmi2GetDerivatives(c: Fmi2Component, dx: *mut Fmi2Real, n: usize) -> Fmi2Status => api::get_derivatives::<M>(c, dx, n);
            fn fmi2GetEventIndicators(c: Fmi2Component, z: *mut Fmi2Real, n: usize) -> Fmi2Status => api::get_event_indicators::<M>(c, z, n);
            fn fmi2GetContinuousStates(c: Fmi2Component, x: *mut Fmi2Real, n: usize) -> Fmi2Status => api::get_continuous_states::<M>(c, x, n);
            fn fmi2GetNominalsOfContinuousStates(c: Fmi2Component, x: *mut Fmi2Real, n: usize) -> Fmi2Status => api::get_nominals::<M>(c, x, n);
        }
    };
}

crate::fmi2_co_simulation_functions!(types CO_SIMULATION);
crate::fmi2_model_exchange_functions!(types MODEL_EXCHANGE);
