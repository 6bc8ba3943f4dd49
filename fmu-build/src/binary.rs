//! The command line's one C importer: an FMU binary opened with dlopen and its functions
//! looked up by the typed symbols of `vtol_fmi::fmi2::functions` and `fmi3::functions`, the
//! tables whose every signature tests/c_signatures.rs checks against the standard's own
//! headers. The runner's FMI 3.0 master, `linearize` and the benchmark's C host load through
//! it; the runner's FMI 2.0 master goes through fmi-rs, a third-party importer, on purpose.

use std::ffi::{c_char, c_uint, c_void, CStr};
use std::path::Path;

use libloading::Library;
use vtol_fmi::fmi2::ffi::Fmi2CallbackLogger;
use vtol_fmi::fmu::c_functions::Symbol;

/// A loaded FMU binary; the functions taken from it live as long as it does.
pub struct Binary {
    lib: Library,
    who: String,
}

impl Binary {
    /// dlopens `so` (`inside`: its path in the archive, for the message; `who`: the model
    /// identifier that prefixes every error).
    pub fn load(so: &Path, inside: &str, who: &str) -> Result<Binary, String> {
        // SAFETY: loading the FMU's binary runs its initialisers; it is the FMU the user asked
        // to run, as any master's dlopen does.
        let lib = unsafe { Library::new(so) }.map_err(|e| {
            let why = std::error::Error::source(&e).map_or_else(|| e.to_string(), |s| s.to_string());
            format!("{who}: its binary {inside} cannot be loaded: {why}")
        })?;
        Ok(Binary { lib, who: who.to_string() })
    }

    /// The function `symbol` names, with the type the signature table (and the standard's
    /// header) gives it. The pointer stays valid while `self` is alive: keep both together.
    pub fn get<F: Copy>(&self, symbol: Symbol<F>) -> Result<F, String> {
        // SAFETY: the symbol's type is its signature from the table, which the header check
        // holds to the standard's header; the FMU exports the function under that name.
        unsafe { self.lib.get::<F>(symbol.bytes()) }.map(|s| *s).map_err(|e| format!("{}: {e}", self.who))
    }
}

/// What a logger callback receives as a string: empty for NULL.
pub fn text(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: the FMU passes NUL-terminated strings that live for the call.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// An FMI 2.0 logger from a function of the layer's fixed arguments. Stable Rust cannot
/// define a C-variadic function: `f` takes the arguments the layer passes ("%s" and the
/// message) and is cast to the variadic type; on x86-64 System V a variadic call passes them
/// exactly as a fixed one does.
pub fn fmi2_logger(
    f: unsafe extern "C" fn(*mut c_void, *const c_char, c_uint, *const c_char, *const c_char, *const c_char),
) -> Fmi2CallbackLogger {
    // SAFETY: see above; both are C function pointers of the same size.
    Some(unsafe {
        std::mem::transmute::<
            unsafe extern "C" fn(*mut c_void, *const c_char, c_uint, *const c_char, *const c_char, *const c_char),
            unsafe extern "C" fn(*mut c_void, *const c_char, c_uint, *const c_char, *const c_char, ...),
        >(f)
    })
}
