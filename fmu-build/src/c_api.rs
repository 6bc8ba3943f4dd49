//! The FMI 2.0 C function types the command line calls through dlopen (the benchmark's C host,
//! `linearize`), as fmi2FunctionTypes.h declares them, and the symbol lookup.

use std::ffi::{c_char, c_int, c_void};

use libloading::Library;
use vtol_fmi::fmi2::ffi::{Fmi2CallbackFunctions, Fmi2Component, Fmi2Status};

/// fmi2ValueReference.
pub type Vr = u32;
/// fmi2Instantiate.
pub type Instantiate = unsafe extern "C" fn(
    *const c_char,
    c_int,
    *const c_char,
    *const c_char,
    *const Fmi2CallbackFunctions,
    c_int,
    c_int,
) -> Fmi2Component;
/// A function of the instance alone (fmi2EnterInitializationMode, ...).
pub type Simple = unsafe extern "C" fn(Fmi2Component) -> Fmi2Status;
/// fmi2SetupExperiment.
pub type Setup = unsafe extern "C" fn(Fmi2Component, c_int, f64, f64, c_int, f64) -> Fmi2Status;
/// fmi2SetReal / fmi2GetReal.
pub type RealIo = unsafe extern "C" fn(Fmi2Component, *const Vr, usize, *mut f64) -> Fmi2Status;
/// The logger callback's C type (variadic).
pub type Logger = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

/// A symbol of `lib` as an opaque pointer, for a transmute to its FMI type.
pub fn symbol(lib: &Library, name: &[u8], who: &str) -> Result<*const c_void, String> {
    // SAFETY: the symbol is only read as a pointer here; the caller casts it to the type the
    // FMI 2.0 header gives it.
    unsafe { lib.get::<*const c_void>(name) }.map(|s| *s).map_err(|e| format!("{who}: {e}"))
}
