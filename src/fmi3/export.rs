//! `export_fmi3!`: the one line that turns a model into the 75 FMI 3.0 symbols (every
//! function of fmi3Functions.h), each a thin `extern "C"` shim over `api`. All are exported
//! for every FMU because fmpy loads every fmi3 function for any interface (FMI-ME-FMI3.md
//! 3.1, FMPy#804); the functions of an interface or feature the FMU does not declare refuse
//! with a logged reason (fmi3Error, or NULL for an instantiation). Generated once by a
//! script from the header's list; the shims carry no logic.

/// Exports the FMI 3.0 C API (Co-Simulation, and Model Exchange when the model has it) for
/// a model type implementing `FmuModel`.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        const _: () = {
            use std::ffi::c_char;
            use $crate::fmi3::api;
            use $crate::fmi3::ffi::*;
            use $crate::fmi3::lifecycle::Call;
            type M = $model;

            #[no_mangle]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                api::version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(c: Fmi3Instance, on: Fmi3Boolean, n: usize, categories: *const Fmi3String) -> Fmi3Status {
                unsafe { api::set_debug_logging::<M>(c, on, n, categories) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(name: Fmi3String, token: Fmi3String, resources: Fmi3String, visible: Fmi3Boolean, logging_on: Fmi3Boolean, env: Fmi3InstanceEnvironment, log: Fmi3LogMessageCallback) -> Fmi3Instance {
                unsafe { api::instantiate_model_exchange::<M>(name, token, resources, visible, logging_on, env, log) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(name: Fmi3String, token: Fmi3String, resources: Fmi3String, visible: Fmi3Boolean, logging_on: Fmi3Boolean, event_mode_used: Fmi3Boolean, early_return_allowed: Fmi3Boolean, required: *const Fmi3ValueReference, n_required: usize, env: Fmi3InstanceEnvironment, log: Fmi3LogMessageCallback, intermediate: Fmi3IntermediateUpdateCallback) -> Fmi3Instance {
                unsafe { api::instantiate_co_simulation::<M>(name, token, resources, visible, logging_on, event_mode_used, early_return_allowed, required, n_required, env, log, intermediate) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(name: Fmi3String, _token: Fmi3String, _resources: Fmi3String, _visible: Fmi3Boolean, logging_on: Fmi3Boolean, env: Fmi3InstanceEnvironment, log: Fmi3LogMessageCallback, _clock_update: Fmi3OpaqueCallback, _lock: Fmi3OpaqueCallback, _unlock: Fmi3OpaqueCallback) -> Fmi3Instance {
                unsafe { api::instantiate_scheduled_execution::<M>(name, logging_on, env, log) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(c: Fmi3Instance) {
                unsafe { api::free_instance::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(c: Fmi3Instance, tol_defined: Fmi3Boolean, tol: f64, start: f64, stop_defined: Fmi3Boolean, stop: f64) -> Fmi3Status {
                unsafe { api::enter_initialization_mode::<M>(c, tol_defined, tol, start, stop_defined, stop) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(c: Fmi3Instance) -> Fmi3Status {
                unsafe { api::exit_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterEventMode(c: Fmi3Instance) -> Fmi3Status {
                unsafe { api::enter_event_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Terminate(c: Fmi3Instance) -> Fmi3Status {
                unsafe { api::terminate::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Reset(c: Fmi3Instance) -> Fmi3Status {
                unsafe { api::reset::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(c: Fmi3Instance) -> Fmi3Status {
                unsafe { api::enter_continuous_time_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat64(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut f64, n_values: usize) -> Fmi3Status {
                unsafe { api::get_float64::<M>(c, vr, nvr, values, n_values) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat64(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const f64, n_values: usize) -> Fmi3Status {
                unsafe { api::set_float64::<M>(c, vr, nvr, values, n_values) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt32(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut i32, n_values: usize) -> Fmi3Status {
                unsafe { api::get_int32::<M>(c, vr, nvr, values, n_values) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt32(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const i32, n_values: usize) -> Fmi3Status {
                unsafe { api::set_int32::<M>(c, vr, nvr, values, n_values) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt64(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut i64, n_values: usize) -> Fmi3Status {
                unsafe { api::get_int64::<M>(c, vr, nvr, values, n_values) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt64(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const i64, n_values: usize) -> Fmi3Status {
                unsafe { api::set_int64::<M>(c, vr, nvr, values, n_values) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBoolean(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut Fmi3Boolean, n_values: usize) -> Fmi3Status {
                unsafe { api::get_boolean::<M>(c, vr, nvr, values, n_values) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBoolean(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const Fmi3Boolean, n_values: usize) -> Fmi3Status {
                unsafe { api::set_boolean::<M>(c, vr, nvr, values, n_values) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetString(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *mut Fmi3String, n_values: usize) -> Fmi3Status {
                unsafe { api::get_string::<M>(c, vr, nvr, values, n_values) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetString(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, values: *const Fmi3String, n_values: usize) -> Fmi3Status {
                unsafe { api::set_string::<M>(c, vr, nvr, values, n_values) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat32(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *mut f32, _n_values: usize) -> Fmi3Status {
                unsafe { api::none_of_type::<M>(c, Call::GetFloat32, vr, nvr) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat32(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *const f32, _n_values: usize) -> Fmi3Status {
                unsafe { api::none_of_type::<M>(c, Call::SetFloat32, vr, nvr) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt8(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *mut i8, _n_values: usize) -> Fmi3Status {
                unsafe { api::none_of_type::<M>(c, Call::GetInt8, vr, nvr) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt8(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *const i8, _n_values: usize) -> Fmi3Status {
                unsafe { api::none_of_type::<M>(c, Call::SetInt8, vr, nvr) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt8(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *mut u8, _n_values: usize) -> Fmi3Status {
                unsafe { api::none_of_type::<M>(c, Call::GetUInt8, vr, nvr) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt8(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *const u8, _n_values: usize) -> Fmi3Status {
                unsafe { api::none_of_type::<M>(c, Call::SetUInt8, vr, nvr) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt16(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *mut i16, _n_values: usize) -> Fmi3Status {
                unsafe { api::none_of_type::<M>(c, Call::GetInt16, vr, nvr) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt16(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *const i16, _n_values: usize) -> Fmi3Status {
                unsafe { api::none_of_type::<M>(c, Call::SetInt16, vr, nvr) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt16(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *mut u16, _n_values: usize) -> Fmi3Status {
                unsafe { api::none_of_type::<M>(c, Call::GetUInt16, vr, nvr) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt16(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *const u16, _n_values: usize) -> Fmi3Status {
                unsafe { api::none_of_type::<M>(c, Call::SetUInt16, vr, nvr) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt32(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *mut u32, _n_values: usize) -> Fmi3Status {
                unsafe { api::none_of_type::<M>(c, Call::GetUInt32, vr, nvr) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt32(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *const u32, _n_values: usize) -> Fmi3Status {
                unsafe { api::none_of_type::<M>(c, Call::SetUInt32, vr, nvr) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetUInt64(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *mut u64, _n_values: usize) -> Fmi3Status {
                unsafe { api::none_of_type::<M>(c, Call::GetUInt64, vr, nvr) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetUInt64(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *const u64, _n_values: usize) -> Fmi3Status {
                unsafe { api::none_of_type::<M>(c, Call::SetUInt64, vr, nvr) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _sizes: *mut usize, _values: *mut Fmi3Binary, _n_values: usize) -> Fmi3Status {
                unsafe { api::none_of_type::<M>(c, Call::GetBinary, vr, nvr) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _sizes: *const usize, _values: *const Fmi3Binary, _n_values: usize) -> Fmi3Status {
                unsafe { api::none_of_type::<M>(c, Call::SetBinary, vr, nvr) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetClock(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *mut Fmi3Clock) -> Fmi3Status {
                unsafe { api::none_of_type::<M>(c, Call::GetClock, vr, nvr) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetClock(c: Fmi3Instance, vr: *const Fmi3ValueReference, nvr: usize, _values: *const Fmi3Clock) -> Fmi3Status {
                unsafe { api::none_of_type::<M>(c, Call::SetClock, vr, nvr) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(c: Fmi3Instance, _vr: Fmi3ValueReference, _n: *mut usize) -> Fmi3Status {
                unsafe { api::unsupported::<M>(c, Call::GetNumberOfVariableDependencies, "providesPerElementDependencies=\"false\": every variable is a scalar, its dependencies are in modelDescription.xml") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(c: Fmi3Instance, _dependent: Fmi3ValueReference, _element: *mut usize, _independents: *mut Fmi3ValueReference, _element_ind: *mut usize, _kinds: *mut Fmi3DependencyKind, _n: usize) -> Fmi3Status {
                unsafe { api::unsupported::<M>(c, Call::GetVariableDependencies, "providesPerElementDependencies=\"false\": every variable is a scalar, its dependencies are in modelDescription.xml") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
                unsafe { api::get_fmu_state::<M>(c, state) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFMUState(c: Fmi3Instance, state: Fmi3FmuState) -> Fmi3Status {
                unsafe { api::set_fmu_state::<M>(c, state) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
                unsafe { api::free_fmu_state::<M>(c, state) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(c: Fmi3Instance, state: Fmi3FmuState, size: *mut usize) -> Fmi3Status {
                unsafe { api::serialized_fmu_state_size::<M>(c, state, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(c: Fmi3Instance, state: Fmi3FmuState, bytes: *mut Fmi3Byte, size: usize) -> Fmi3Status {
                unsafe { api::serialize_fmu_state::<M>(c, state, bytes, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(c: Fmi3Instance, bytes: *const Fmi3Byte, size: usize, state: *mut Fmi3FmuState) -> Fmi3Status {
                unsafe { api::deserialize_fmu_state::<M>(c, bytes, size, state) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(c: Fmi3Instance, unknowns: *const Fmi3ValueReference, n_unknowns: usize, knowns: *const Fmi3ValueReference, n_knowns: usize, seed: *const f64, n_seed: usize, sensitivity: *mut f64, n_sensitivity: usize) -> Fmi3Status {
                unsafe { api::get_derivative::<M>(c, Call::GetDirectionalDerivative, unknowns, n_unknowns, knowns, n_knowns, seed, n_seed, sensitivity, n_sensitivity) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(c: Fmi3Instance, unknowns: *const Fmi3ValueReference, n_unknowns: usize, knowns: *const Fmi3ValueReference, n_knowns: usize, seed: *const f64, n_seed: usize, sensitivity: *mut f64, n_sensitivity: usize) -> Fmi3Status {
                unsafe { api::get_derivative::<M>(c, Call::GetAdjointDerivative, unknowns, n_unknowns, knowns, n_knowns, seed, n_seed, sensitivity, n_sensitivity) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(c: Fmi3Instance) -> Fmi3Status {
                unsafe { api::unsupported::<M>(c, Call::EnterConfigurationMode, "this FMU has no structural parameters") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(c: Fmi3Instance) -> Fmi3Status {
                unsafe { api::unsupported::<M>(c, Call::ExitConfigurationMode, "this FMU has no structural parameters") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _intervals: *mut f64, _q: *mut Fmi3IntervalQualifier) -> Fmi3Status {
                unsafe { api::unsupported::<M>(c, Call::GetIntervalDecimal, "this FMU has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetIntervalFraction(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *mut u64, _res: *mut u64, _q: *mut Fmi3IntervalQualifier) -> Fmi3Status {
                unsafe { api::unsupported::<M>(c, Call::GetIntervalFraction, "this FMU has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _shifts: *mut f64) -> Fmi3Status {
                unsafe { api::unsupported::<M>(c, Call::GetShiftDecimal, "this FMU has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetShiftFraction(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *mut u64, _res: *mut u64) -> Fmi3Status {
                unsafe { api::unsupported::<M>(c, Call::GetShiftFraction, "this FMU has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalDecimal(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _intervals: *const f64) -> Fmi3Status {
                unsafe { api::unsupported::<M>(c, Call::SetIntervalDecimal, "this FMU has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetIntervalFraction(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *const u64, _res: *const u64) -> Fmi3Status {
                unsafe { api::unsupported::<M>(c, Call::SetIntervalFraction, "this FMU has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftDecimal(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _shifts: *const f64) -> Fmi3Status {
                unsafe { api::unsupported::<M>(c, Call::SetShiftDecimal, "this FMU has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetShiftFraction(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _counters: *const u64, _res: *const u64) -> Fmi3Status {
                unsafe { api::unsupported::<M>(c, Call::SetShiftFraction, "this FMU has no clocks") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(c: Fmi3Instance) -> Fmi3Status {
                unsafe { api::unsupported::<M>(c, Call::EvaluateDiscreteStates, "providesEvaluateDiscreteStates=\"false\"") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(c: Fmi3Instance, need: *mut Fmi3Boolean, terminate: *mut Fmi3Boolean, nominals: *mut Fmi3Boolean, values: *mut Fmi3Boolean, next_defined: *mut Fmi3Boolean, next: *mut f64) -> Fmi3Status {
                unsafe { api::update_discrete_states::<M>(c, need, terminate, nominals, values, next_defined, next) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(c: Fmi3Instance, no_set_prior: Fmi3Boolean, enter_event_mode: *mut Fmi3Boolean, terminate: *mut Fmi3Boolean) -> Fmi3Status {
                unsafe { api::completed_integrator_step::<M>(c, no_set_prior, enter_event_mode, terminate) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetTime(c: Fmi3Instance, t: f64) -> Fmi3Status {
                unsafe { api::set_time::<M>(c, t) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetContinuousStates(c: Fmi3Instance, x: *const f64, n: usize) -> Fmi3Status {
                unsafe { api::set_continuous_states::<M>(c, x, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(c: Fmi3Instance, x: *mut f64, n: usize) -> Fmi3Status {
                unsafe { api::get_derivatives::<M>(c, x, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetEventIndicators(c: Fmi3Instance, x: *mut f64, n: usize) -> Fmi3Status {
                unsafe { api::get_event_indicators::<M>(c, x, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStates(c: Fmi3Instance, x: *mut f64, n: usize) -> Fmi3Status {
                unsafe { api::get_continuous_states::<M>(c, x, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(c: Fmi3Instance, x: *mut f64, n: usize) -> Fmi3Status {
                unsafe { api::get_nominals::<M>(c, x, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(c: Fmi3Instance, n: *mut usize) -> Fmi3Status {
                unsafe { api::get_number_of::<M>(c, Call::GetNumberOfEventIndicators, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(c: Fmi3Instance, n: *mut usize) -> Fmi3Status {
                unsafe { api::get_number_of::<M>(c, Call::GetNumberOfContinuousStates, n) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterStepMode(c: Fmi3Instance) -> Fmi3Status {
                unsafe { api::unsupported::<M>(c, Call::EnterStepMode, "hasEventMode=\"false\": a Co-Simulation instance is in Step Mode after initialisation") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _nvr: usize, _orders: *const i32, _values: *mut f64, _n_values: usize) -> Fmi3Status {
                unsafe { api::unsupported::<M>(c, Call::GetOutputDerivatives, "maxOutputDerivativeOrder=\"0\"") }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(c: Fmi3Instance, t: f64, h: f64, no_set_prior: Fmi3Boolean, event: *mut Fmi3Boolean, terminate: *mut Fmi3Boolean, early: *mut Fmi3Boolean, last: *mut f64) -> Fmi3Status {
                unsafe { api::do_step::<M>(c, t, h, no_set_prior, event, terminate, early, last) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(c: Fmi3Instance, _clock: Fmi3ValueReference, _t: f64) -> Fmi3Status {
                unsafe { api::unsupported::<M>(c, Call::ActivateModelPartition, "this FMU offers no Scheduled Execution") }
            }
        };
    };
}
