//! `export_fmu!`: the one line that turns a model into the 34 FMI 2.0 co-simulation symbols
//! (FMI 2.0 sections 2.1 and 4.2), each a thin `extern "C"` shim over `api`;
//! `export_fmu_me!` adds the 10 Model Exchange symbols (section 3.2) for a model with
//! continuous states: one binary for both interfaces. The shims are generated from the
//! signature tables of `fmi2::functions`.

/// Exports the FMI 2.0 Co-Simulation C API for a model type implementing `FmuModel`.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        const _: () = {
            #[allow(unused_imports)]
            use $crate::fmi2::api;
            #[allow(unused_imports)]
            use $crate::fmi2::ffi::*;
            #[allow(unused_imports)]
            use $crate::fmi2::lifecycle::Call;
            type M = $model;
            $crate::fmi2_co_simulation_functions!(export);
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
            #[allow(unused_imports)]
            use $crate::fmi2::api;
            #[allow(unused_imports)]
            use $crate::fmi2::ffi::*;
            type M = $model;
            // The capability this macro exports, required of the model by the compiler.
            const fn requires_model_exchange<T: $crate::fmu::ModelExchange>() {}
            requires_model_exchange::<M>();
            $crate::fmi2_model_exchange_functions!(export);
        };
    };
}
