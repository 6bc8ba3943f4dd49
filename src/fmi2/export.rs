//! `export_fmu!`: the one line that turns a model into the 34 FMI 2.0 co-simulation symbols
//! (FMI 2.0 sections 2.1 and 4.2), each a thin `extern "C"` shim over `api`;
//! `export_fmu_me!` adds the 10 Model Exchange symbols (section 3.2) for a model with
//! continuous states: one binary for both interfaces.

/// Exports the FMI 2.0 Co-Simulation C API for a model type implementing `FmuModel`.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        const _: () = {
            use std::ffi::{c_char, c_int};
            use $crate::fmi2::api;
            use $crate::fmi2::ffi::*;
            use $crate::fmi2::lifecycle::Call;
            type M = $model;

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                api::types_platform()
            }

            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                api::version()
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: Fmi2Component,
                logging_on: Fmi2Boolean,
                n: usize,
                categories: *const Fmi2String,
            ) -> Fmi2Status {
                unsafe { api::set_debug_logging::<M>(c, logging_on, n, categories) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                instance_name: Fmi2String,
                fmu_type: c_int,
                guid: Fmi2String,
                resource_location: Fmi2String,
                functions: *const Fmi2CallbackFunctions,
                visible: Fmi2Boolean,
                logging_on: Fmi2Boolean,
            ) -> Fmi2Component {
                unsafe {
                    api::instantiate::<M>(
                        instance_name,
                        fmu_type,
                        guid,
                        resource_location,
                        functions,
                        visible,
                        logging_on,
                    )
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
                unsafe { api::free_instance::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: Fmi2Component,
                tolerance_defined: Fmi2Boolean,
                tolerance: f64,
                start_time: f64,
                stop_time_defined: Fmi2Boolean,
                stop_time: f64,
            ) -> Fmi2Status {
                unsafe {
                    api::setup_experiment::<M>(
                        c,
                        tolerance_defined,
                        tolerance,
                        start_time,
                        stop_time_defined,
                        stop_time,
                    )
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { api::enter_initialization_mode::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { api::exit_initialization_mode::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
                unsafe { api::terminate::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
                unsafe { api::reset::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *mut f64,
            ) -> Fmi2Status {
                unsafe { api::get_real::<M>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *mut Fmi2Integer,
            ) -> Fmi2Status {
                unsafe { api::get_integer::<M>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { api::get_boolean::<M>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *mut Fmi2String,
            ) -> Fmi2Status {
                unsafe { api::get_string::<M>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *const f64,
            ) -> Fmi2Status {
                unsafe { api::set_real::<M>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *const Fmi2Integer,
            ) -> Fmi2Status {
                unsafe { api::set_integer::<M>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *const Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { api::set_boolean::<M>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                nvr: usize,
                value: *const Fmi2String,
            ) -> Fmi2Status {
                unsafe { api::set_string::<M>(c, vr, nvr, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
                unsafe { api::get_fmu_state::<M>(c, state) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
                unsafe { api::set_fmu_state::<M>(c, state) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
                unsafe { api::free_fmu_state::<M>(c, state) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: Fmi2Component,
                state: Fmi2FmuState,
                size: *mut usize,
            ) -> Fmi2Status {
                unsafe { api::serialized_fmu_state_size::<M>(c, state, size) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: Fmi2Component,
                state: Fmi2FmuState,
                bytes: *mut Fmi2Byte,
                size: usize,
            ) -> Fmi2Status {
                unsafe { api::serialize_fmu_state::<M>(c, state, bytes, size) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: Fmi2Component,
                bytes: *const Fmi2Byte,
                size: usize,
                state: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                unsafe { api::de_serialize_fmu_state::<M>(c, bytes, size, state) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: Fmi2Component,
                unknown: *const Fmi2ValueReference,
                n_unknown: usize,
                known: *const Fmi2ValueReference,
                n_known: usize,
                dv_known: *const f64,
                dv_unknown: *mut f64,
            ) -> Fmi2Status {
                if <M as $crate::fmu::FmuModel>::capabilities().provides_directional_derivative() {
                    unsafe {
                        api::get_directional_derivative::<M>(
                            c, unknown, n_unknown, known, n_known, dv_known, dv_unknown,
                        )
                    }
                } else {
                    unsafe {
                        api::unsupported::<M>(
                            c,
                            Call::GetDirectionalDerivative,
                            "providesDirectionalDerivative=\"false\"",
                        )
                    }
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: Fmi2Component,
                _vr: *const Fmi2ValueReference,
                _nvr: usize,
                _order: *const Fmi2Integer,
                _value: *const f64,
            ) -> Fmi2Status {
                unsafe {
                    api::unsupported::<M>(
                        c,
                        Call::SetRealInputDerivatives,
                        "canInterpolateInputs=\"false\": inputs are held over each step",
                    )
                }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: Fmi2Component,
                _vr: *const Fmi2ValueReference,
                _nvr: usize,
                _order: *const Fmi2Integer,
                _value: *mut f64,
            ) -> Fmi2Status {
                unsafe { api::unsupported::<M>(c, Call::GetRealOutputDerivatives, "maxOutputDerivativeOrder=\"0\"") }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: Fmi2Component,
                t: f64,
                h: f64,
                no_set_prior: Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { api::do_step::<M>(c, t, h, no_set_prior) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
                unsafe { api::unsupported::<M>(c, Call::CancelStep, "fmi2DoStep is synchronous") }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(c: Fmi2Component, kind: c_int, _value: *mut c_int) -> Fmi2Status {
                unsafe { api::status_unsupported::<M>(c, Call::GetStatus, kind) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(c: Fmi2Component, kind: c_int, value: *mut f64) -> Fmi2Status {
                unsafe { api::get_real_status::<M>(c, kind, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: Fmi2Component,
                kind: c_int,
                _value: *mut Fmi2Integer,
            ) -> Fmi2Status {
                unsafe { api::status_unsupported::<M>(c, Call::GetIntegerStatus, kind) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: Fmi2Component,
                kind: c_int,
                value: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { api::get_boolean_status::<M>(c, kind, value) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: Fmi2Component,
                kind: c_int,
                _value: *mut Fmi2String,
            ) -> Fmi2Status {
                unsafe { api::status_unsupported::<M>(c, Call::GetStringStatus, kind) }
            }
        };
    };
}

/// Exports the FMI 2.0 Co-Simulation and Model Exchange C APIs (44 symbols) for a model that
/// implements `ModelExchange` (a model that does not is a compile error here).
#[macro_export]
macro_rules! export_fmu_me {
    ($model:ty) => {
        $crate::export_fmu!($model);
        const _: () = {
            use $crate::fmi2::api;
            use $crate::fmi2::ffi::*;
            type M = $model;
            // The capability this macro exports, required of the model by the compiler.
            const fn requires_model_exchange<T: $crate::fmu::ModelExchange>() {}
            requires_model_exchange::<M>();

            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { api::enter_event_mode::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(
                c: Fmi2Component,
                info: *mut api::Fmi2EventInfo,
            ) -> Fmi2Status {
                unsafe { api::new_discrete_states::<M>(c, info) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: Fmi2Component) -> Fmi2Status {
                unsafe { api::enter_continuous_time_mode::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: Fmi2Component,
                no_set_prior: Fmi2Boolean,
                enter_event_mode: *mut Fmi2Boolean,
                terminate_simulation: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                unsafe { api::completed_integrator_step::<M>(c, no_set_prior, enter_event_mode, terminate_simulation) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetTime(c: Fmi2Component, t: f64) -> Fmi2Status {
                unsafe { api::set_time::<M>(c, t) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetContinuousStates(c: Fmi2Component, x: *const f64, n: usize) -> Fmi2Status {
                unsafe { api::set_continuous_states::<M>(c, x, n) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDerivatives(c: Fmi2Component, dx: *mut f64, n: usize) -> Fmi2Status {
                unsafe { api::get_derivatives::<M>(c, dx, n) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetEventIndicators(c: Fmi2Component, z: *mut f64, n: usize) -> Fmi2Status {
                unsafe { api::get_event_indicators::<M>(c, z, n) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetContinuousStates(c: Fmi2Component, x: *mut f64, n: usize) -> Fmi2Status {
                unsafe { api::get_continuous_states::<M>(c, x, n) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: Fmi2Component,
                x: *mut f64,
                n: usize,
            ) -> Fmi2Status {
                unsafe { api::get_nominals::<M>(c, x, n) }
            }
        };
    };
}
