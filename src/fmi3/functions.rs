//! The FMI 3.0 C functions (fmi3FunctionTypes.h: all 75 of fmi3Functions.h), each stated
//! once: its parameters and return type, and the `api` call its export shim makes.
//! `fmi_c_functions!` (crate::fmu::c_functions) expands the table into the per-function C
//! types and symbols below, the shims of `export_fmi3!`, and the header check of
//! tests/c_signatures.rs. Every function is exported by every FMU because fmpy loads every
//! fmi3 function for any interface (FMI-ME-FMI3.md 3.1, FMPy#804); the functions of an
//! interface or feature the FMU does not declare refuse with a logged reason.

#[allow(unused_imports)]
use super::ffi::*;

/// The 75 FMI 3.0 functions (FMI 3.0 sections 2.3 to 2.3.8, 3, 4 and 5).
#[doc(hidden)]
#[macro_export]
macro_rules! fmi3_functions {
    ($($mode:tt)*) => {
        $crate::fmi_c_functions! { $($mode)*;
            fn fmi3GetVersion() -> Fmi3String => api::version();
            fn fmi3SetDebugLogging(c: Fmi3Instance, on: Fmi3Boolean, n: usize, categories: *const Fmi3String) -> Fmi3Status => api::set_debug_logging::<M>(c, on, n, categories);
            fn fmi3InstantiateModelExchange(name: Fmi3String, token: Fmi3String, resources: Fmi3String, visible: Fmi3Boolean, logging_on: Fmi3Boolean, env: Fmi3InstanceEnvironment, log: Fmi3LogMessageCallback) -> Fmi3Instance => api::instantiate_model_exchange::<M>(name, token, resources, visible, logging_on, env, log);
            fn fmi3InstantiateCoSimulation(name: Fmi3String, token: Fmi3String, resources: Fmi3String, visible: Fmi3Boolean, logging_on: Fmi3Boolean, event_mode_used: Fmi3Boolean, early_return_allowed: Fmi3Boolean, required: *const Fmi3ValueReference, n_required: usize, env: Fmi3InstanceEnvironment, log: Fmi3LogMessageCallback, intermediate: Fmi3IntermediateUpdateCallback) -> Fmi3Instance => api::instantiate_co_simulation::<M>(name, token, resources, visible, logging_on, event_mode_used, early_return_allowed, required, n_required, env, log, intermediate);
            fn fmi3InstantiateScheduledExecution(name: Fmi3String, _token: Fmi3String, _resources: Fmi3String, _visible: Fmi3Boolean, logging_on: Fmi3Boolean, env: Fmi3InstanceEnvironment, log: Fmi3LogMessageCallback, _clock_update: Fmi3ClockUpdateCallback, _lock: Fmi3PreemptionCallback, _unlock: Fmi3PreemptionCallback) -> Fmi3Instance => api::instantiate_scheduled_execution::<M>(name, logging_on, env, log);
            fn fmi3FreeInstance(c: Fmi3Instance) => api::free_instance::<M>(c);
            fn fmi3EnterInitializationMode(c: Fmi3Instance, tol_defined: Fmi3Boolean, tol: f64, start: f64, stop_defined: Fmi3Boolean, stop: f64) -> Fmi3Status => api::enter_initialization_mode::<M>(c, tol_defined, tol, start, stop_defined, stop);
            fn fmi3ExitInitializationMode(c: Fmi3Instance) -> Fmi3Status => api::exit_initialization_mode::<M>(c);
            fn fmi3EnterEventMode(c: Fmi3Instance) -> Fmi3Status => api::enter_event_mode::<M>(c);
            fn fmi3Terminate(c: Fmi3Instance) -> Fmi3Status => api::terminate::<M>(c);
            fn fmi3Reset(c: Fmi3Instance) -> Fmi3Status => api::reset::<M>(c);
            fn fmi3EnterContinuousTimeMode(c: Fmi3Instance) -> Fmi3Status => api::enter_continuous_time_mode::<M>(c);
            fn fmi3GetFloat64(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut f64, n_values: usize) -> Fmi3Status => api::get_float64::<M>(c, vr, nvr, values, n_values);
            fn fmi3SetFloat64(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const f64, n_values: usize) -> Fmi3Status => api::set_float64::<M>(c, vr, nvr, values, n_values);
            fn fmi3GetInt32(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut i32, n_values: usize) -> Fmi3Status => api::get_int32::<M>(c, vr, nvr, values, n_values);
            fn fmi3SetInt32(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const i32, n_values: usize) -> Fmi3Status => api::set_int32::<M>(c, vr, nvr, values, n_values);
            fn fmi3GetInt64(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut i64, n_values: usize) -> Fmi3Status => api::get_int64::<M>(c, vr, nvr, values, n_values);
            fn fmi3SetInt64(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const i64, n_values: usize) -> Fmi3Status => api::set_int64::<M>(c, vr, nvr, values, n_values);
            fn fmi3GetBoolean(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut Fmi3Boolean, n_values: usize) -> Fmi3Status => api::get_boolean::<M>(c, vr, nvr, values, n_values);
            fn fmi3SetBoolean(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const Fmi3Boolean, n_values: usize) -> Fmi3Status => api::set_boolean::<M>(c, vr, nvr, values, n_values);
            fn fmi3GetString(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut Fmi3String, n_values: usize) -> Fmi3Status => api::get_string::<M>(c, vr, nvr, values, n_values);
            fn fmi3SetString(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const Fmi3String, n_values: usize) -> Fmi3Status => api::set_string::<M>(c, vr, nvr, values, n_values);
            fn fmi3GetFloat32(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *mut f32, _n_values: usize) -> Fmi3Status => api::none_of_type::<M>(c, Call::GetFloat32, vr, nvr);
            fn fmi3SetFloat32(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *const f32, _n_values: usize) -> Fmi3Status => api::none_of_type::<M>(c, Call::SetFloat32, vr, nvr);
            fn fmi3GetInt8(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *mut i8, _n_values: usize) -> Fmi3Status => api::none_of_type::<M>(c, Call::GetInt8, vr, nvr);
            fn fmi3SetInt8(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *const i8, _n_values: usize) -> Fmi3Status => api::none_of_type::<M>(c, Call::SetInt8, vr, nvr);
            fn fmi3GetUInt8(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *mut u8, _n_values: usize) -> Fmi3Status => api::none_of_type::<M>(c, Call::GetUInt8, vr, nvr);
            fn fmi3SetUInt8(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *const u8, _n_values: usize) -> Fmi3Status => api::none_of_type::<M>(c, Call::SetUInt8, vr, nvr);
            fn fmi3GetInt16(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *mut i16, _n_values: usize) -> Fmi3Status => api::none_of_type::<M>(c, Call::GetInt16, vr, nvr);
            fn fmi3SetInt16(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *const i16, _n_values: usize) -> Fmi3Status => api::none_of_type::<M>(c, Call::SetInt16, vr, nvr);
            fn fmi3GetUInt16(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *mut u16, _n_values: usize) -> Fmi3Status => api::none_of_type::<M>(c, Call::GetUInt16, vr, nvr);
            fn fmi3SetUInt16(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *const u16, _n_values: usize) -> Fmi3Status => api::none_of_type::<M>(c, Call::SetUInt16, vr, nvr);
            fn fmi3GetUInt32(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *mut u32, _n_values: usize) -> Fmi3Status => api::none_of_type::<M>(c, Call::GetUInt32, vr, nvr);
            fn fmi3SetUInt32(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *const u32, _n_values: usize) -> Fmi3Status => api::none_of_type::<M>(c, Call::SetUInt32, vr, nvr);
            fn fmi3GetUInt64(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *mut u64, _n_values: usize) -> Fmi3Status => api::none_of_type::<M>(c, Call::GetUInt64, vr, nvr);
            fn fmi3SetUInt64(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *const u64, _n_values: usize) -> Fmi3Status => api::none_of_type::<M>(c, Call::SetUInt64, vr, nvr);
            fn fmi3GetBinary(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _sizes: *mut usize, _values: *mut Fmi3Binary, _n_values: usize) -> Fmi3Status => api::none_of_type::<M>(c, Call::GetBinary, vr, nvr);
            fn fmi3SetBinary(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _sizes: *const usize, _values: *const Fmi3Binary, _n_values: usize) -> Fmi3Status => api::none_of_type::<M>(c, Call::SetBinary, vr, nvr);
            fn fmi3GetClock(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *mut Fmi3Clock) -> Fmi3Status => api::none_of_type::<M>(c, Call::GetClock, vr, nvr);
            fn fmi3SetClock(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *const Fmi3Clock) -> Fmi3Status => api::none_of_type::<M>(c, Call::SetClock, vr, nvr);
            fn fmi3GetNumberOfVariableDependencies(c: Fmi3Instance, _vr: Fmi3ValueReference, _n: *mut usize) -> Fmi3Status => api::unsupported::<M>(c, Call::GetNumberOfVariableDependencies, "providesPerElementDependencies=\"false\": every variable is a scalar, its dependencies are in modelDescription.xml");
            fn fmi3GetVariableDependencies(c: Fmi3Instance, _dependent: Fmi3ValueReference, _element: *mut usize, _independents: *mut Fmi3ValueReference, _element_ind: *mut usize, _kinds: *mut Fmi3DependencyKind, _n: usize) -> Fmi3Status => api::unsupported::<M>(c, Call::GetVariableDependencies, "providesPerElementDependencies=\"false\": every variable is a scalar, its dependencies are in modelDescription.xml");
            fn fmi3GetFMUState(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status => api::get_fmu_state::<M>(c, state);
            fn fmi3SetFMUState(c: Fmi3Instance, state: Fmi3FmuState) -> Fmi3Status => api::set_fmu_state::<M>(c, state);
            fn fmi3FreeFMUState(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status => api::free_fmu_state::<M>(c, state);
            fn fmi3SerializedFMUStateSize(c: Fmi3Instance, state: Fmi3FmuState, size: *mut usize) -> Fmi3Status => api::serialized_fmu_state_size::<M>(c, state, size);
            fn fmi3SerializeFMUState(c: Fmi3Instance, state: Fmi3FmuState, bytes: *mut Fmi3Byte, size: usize) -> Fmi3Status => api::serialize_fmu_state::<M>(c, state, bytes, size);
            fn fmi3DeserializeFMUState(c: Fmi3Instance, bytes: *const Fmi3Byte, size: usize, state: *mut Fmi3FmuState) -> Fmi3Status => api::deserialize_fmu_state::<M>(c, bytes, size, state);
            fn fmi3GetDirectionalDerivative(c: Fmi3Instance, unknowns: *const Fmi3ValueReference, n_unknowns: usize, knowns: *const Fmi3ValueReference, n_knowns: usize, seed: *const f64, n_seed: usize, sensitivity: *mut f64, n_sensitivity: usize) -> Fmi3Status => api::get_derivative::<M>(c, Call::GetDirectionalDerivative, unknowns, n_unknowns, knowns, n_knowns, seed, n_seed, sensitivity, n_sensitivity);
            fn fmi3GetAdjointDerivative(c: Fmi3Instance, unknowns: *const Fmi3ValueReference, n_unknowns: usize, knowns: *const Fmi3ValueReference, n_knowns: usize, seed: *const f64, n_seed: usize, sensitivity: *mut f64, n_sensitivity: usize) -> Fmi3Status => api::get_derivative::<M>(c, Call::GetAdjointDerivative, unknowns, n_unknowns, knowns, n_knowns, seed, n_seed, sensitivity, n_sensitivity);
            fn fmi3EnterConfigurationMode(c: Fmi3Instance) -> Fmi3Status => api::unsupported::<M>(c, Call::EnterConfigurationMode, "this FMU has no structural parameters");
            fn fmi3ExitConfigurationMode(c: Fmi3Instance) -> Fmi3Status => api::unsupported::<M>(c, Call::ExitConfigurationMode, "this FMU has no structural parameters");
            fn fmi3GetIntervalDecimal(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _intervals: *mut f64, _q: *mut Fmi3IntervalQualifier) -> Fmi3Status => api::unsupported::<M>(c, Call::GetIntervalDecimal, "this FMU has no clocks");
            fn fmi3GetIntervalFraction(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *mut u64, _res: *mut u64, _q: *mut Fmi3IntervalQualifier) -> Fmi3Status => api::unsupported::<M>(c, Call::GetIntervalFraction, "this FMU has no clocks");
            fn fmi3GetShiftDecimal(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _shifts: *mut f64) -> Fmi3Status => api::unsupported::<M>(c, Call::GetShiftDecimal, "this FMU has no clocks");
            fn fmi3GetShiftFraction(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *mut u64, _res: *mut u64) -> Fmi3Status => api::unsupported::<M>(c, Call::GetShiftFraction, "this FMU has no clocks");
            fn fmi3SetIntervalDecimal(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _intervals: *const f64) -> Fmi3Status => api::unsupported::<M>(c, Call::SetIntervalDecimal, "this FMU has no clocks");
            fn fmi3SetIntervalFraction(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *const u64, _res: *const u64) -> Fmi3Status => api::unsupported::<M>(c, Call::SetIntervalFraction, "this FMU has no clocks");
            fn fmi3SetShiftDecimal(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _shifts: *const f64) -> Fmi3Status => api::unsupported::<M>(c, Call::SetShiftDecimal, "this FMU has no clocks");
            fn fmi3SetShiftFraction(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *const u64, _res: *const u64) -> Fmi3Status => api::unsupported::<M>(c, Call::SetShiftFraction, "this FMU has no clocks");
            fn fmi3EvaluateDiscreteStates(c: Fmi3Instance) -> Fmi3Status => api::unsupported::<M>(c, Call::EvaluateDiscreteStates, "providesEvaluateDiscreteStates=\"false\"");
            fn fmi3UpdateDiscreteStates(c: Fmi3Instance, need: *mut Fmi3Boolean, terminate: *mut Fmi3Boolean, nominals: *mut Fmi3Boolean, values: *mut Fmi3Boolean, next_defined: *mut Fmi3Boolean, next: *mut f64) -> Fmi3Status => api::update_discrete_states::<M>(c, need, terminate, nominals, values, next_defined, next);
            fn fmi3CompletedIntegratorStep(c: Fmi3Instance, no_set_prior: Fmi3Boolean, enter_event_mode: *mut Fmi3Boolean, terminate: *mut Fmi3Boolean) -> Fmi3Status => api::completed_integrator_step::<M>(c, no_set_prior, enter_event_mode, terminate);
            fn fmi3SetTime(c: Fmi3Instance, t: f64) -> Fmi3Status => api::set_time::<M>(c, t);
            fn fmi3SetContinuousStates(c: Fmi3Instance, x: *const f64, n: usize) -> Fmi3Status => api::set_continuous_states::<M>(c, x, n);
            fn fmi3GetContinuousStateDerivatives(c: Fmi3Instance, x: *mut f64, n: usize) -> Fmi3Status => api::get_derivatives::<M>(c, x, n);
            fn fmi3GetEventIndicators(c: Fmi3Instance, x: *mut f64, n: usize) -> Fmi3Status => api::get_event_indicators::<M>(c, x, n);
            fn fmi3GetContinuousStates(c: Fmi3Instance, x: *mut f64, n: usize) -> Fmi3Status => api::get_continuous_states::<M>(c, x, n);
            fn fmi3GetNominalsOfContinuousStates(c: Fmi3Instance, x: *mut f64, n: usize) -> Fmi3Status => api::get_nominals::<M>(c, x, n);
            fn fmi3GetNumberOfEventIndicators(c: Fmi3Instance, n: *mut usize) -> Fmi3Status => api::get_number_of::<M>(c, Call::GetNumberOfEventIndicators, n);
            fn fmi3GetNumberOfContinuousStates(c: Fmi3Instance, n: *mut usize) -> Fmi3Status => api::get_number_of::<M>(c, Call::GetNumberOfContinuousStates, n);
            fn fmi3EnterStepMode(c: Fmi3Instance) -> Fmi3Status => api::unsupported::<M>(c, Call::EnterStepMode, "hasEventMode=\"false\": a Co-Simulation instance is in Step Mode after initialisation");
            fn fmi3GetOutputDerivatives(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _orders: *const i32, _values: *mut f64, _n_values: usize) -> Fmi3Status => api::unsupported::<M>(c, Call::GetOutputDerivatives, "maxOutputDerivativeOrder=\"0\"");
            fn fmi3DoStep(c: Fmi3Instance, t: f64, h: f64, no_set_prior: Fmi3Boolean, event: *mut Fmi3Boolean, terminate: *mut Fmi3Boolean, early: *mut Fmi3Boolean, last: *mut f64) -> Fmi3Status => api::do_step::<M>(c, t, h, no_set_prior, event, terminate, early, last);
            fn fmi3ActivateModelPartition(c: Fmi3Instance, _clock: Fmi3ValueReference, _t: f64) -> Fmi3Status => api::unsupported::<M>(c, Call::ActivateModelPartition, "this FMU offers no Scheduled Execution");
        }
    };
}

crate::fmi3_functions!(types ALL);
