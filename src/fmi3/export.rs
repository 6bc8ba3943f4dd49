//! `export_fmi3!`: the one line that turns a model into the 75 FMI 3.0 symbols (every
//! function of fmi3Functions.h), each a thin `extern "C"` shim over `api`, generated from the
//! signature table of `fmi3::functions`.

/// Exports the FMI 3.0 C API (Co-Simulation, and Model Exchange when the model has it) for
/// a model type implementing `FmuModel`.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        const _: () = {
            #[allow(unused_imports)]
            use $crate::fmi3::api;
            #[allow(unused_imports)]
            use $crate::fmi3::ffi::*;
            #[allow(unused_imports)]
            use $crate::fmi3::lifecycle::Call;
            type M = $model;
            $crate::fmi3_functions!(export);
        };
    };
}
