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
        check_elf(so).map_err(|why| format!("{who}: its binary {inside} cannot be loaded: {why}"))?;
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

/// Checks that `so` is a whole ELF shared object before dlopen maps it: a file cut short (a
/// truncated download, a damaged archive whose CRC was recomputed) is mapped past its end by
/// the loader, and the first touch of the missing pages kills the process with SIGBUS, with
/// no message. Every program header's and section's bytes must lie inside the file.
pub fn check_elf(so: &Path) -> Result<(), String> {
    use object::elf::{FileHeader64, SHT_NOBITS};
    use object::read::elf::{FileHeader, ProgramHeader, SectionHeader};
    use object::Endianness;
    let data = std::fs::read(so).map_err(|e| format!("{}: {e}", so.display()))?;
    let len = data.len() as u64;
    let header = FileHeader64::<Endianness>::parse(&*data)
        .map_err(|e| format!("not a 64-bit ELF shared library ({e}; {len} bytes)"))?;
    let endian = header.endian().map_err(|e| format!("not a readable ELF file ({e})"))?;
    if header.e_type(endian) != object::elf::ET_DYN {
        return Err(format!("not an ELF shared library (e_type {})", header.e_type(endian)));
    }
    let segments = header.program_headers(endian, &*data).map_err(|e| {
        format!("its ELF program headers lie outside the file's {len} bytes ({e}): the file is truncated")
    })?;
    for (i, ph) in segments.iter().enumerate() {
        let end = ph.p_offset(endian).checked_add(ph.p_filesz(endian));
        if end.is_none_or(|end| end > len) {
            return Err(format!(
                "its segment {i} (bytes {} to {}) lies beyond the end of the file ({len} bytes): the file is \
                 truncated or damaged; rebuild the FMU (fmu-build build)",
                ph.p_offset(endian),
                end.map_or("overflow".into(), |e| e.to_string())
            ));
        }
    }
    let sections = header.sections(endian, &*data).map_err(|e| {
        format!("its ELF section headers lie outside the file's {len} bytes ({e}): the file is truncated")
    })?;
    for (i, sh) in sections.iter().enumerate() {
        let end = sh.sh_offset(endian).checked_add(sh.sh_size(endian));
        if sh.sh_type(endian) != SHT_NOBITS && end.is_none_or(|end| end > len) {
            return Err(format!(
                "its section {i} ends beyond the end of the file ({len} bytes): the file is truncated or damaged; \
                 rebuild the FMU (fmu-build build)"
            ));
        }
    }
    Ok(())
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
