//! Each FMI function's C signature, stated once. `fmi2::functions` and `fmi3::functions` hold
//! one table per standard (every function's parameters, return type and the call the export
//! shim makes); `fmi_c_functions!` turns a table into
//!
//! - `types`: one module per function with its C type (`Type`) and its typed symbol
//!   (`SYMBOL`), which every importer of this workspace (fmu-build's and the tests') loads by;
//! - `export`: the `#[no_mangle] extern "C"` shims of an FMU binary (`export_fmu!`, ...);
//! - `with callback [args]`: the table handed to another macro after `args;`, for the test that checks every signature
//!   against the bindgen bindings of the standard's own headers (tests/c_signatures.rs).
//!
//! A macro rather than a code generator, because the shims must be generic over the model of
//! the crate that exports them, and macro_rules is the one tool that expands the same list
//! into types, shims and checks without a build step.

use std::ffi::CStr;
use std::marker::PhantomData;

/// An exported C function's name with the type it has in the standard's header.
pub struct Symbol<F> {
    name: &'static [u8],
    function: PhantomData<F>,
}

impl<F> Symbol<F> {
    /// `name` must end in NUL (the tables give `concat!(name, "\0")`).
    #[doc(hidden)]
    pub const fn new(name: &'static str) -> Symbol<F> {
        Symbol { name: name.as_bytes(), function: PhantomData }
    }

    /// The NUL-terminated name, as dlsym takes it.
    pub const fn bytes(&self) -> &'static [u8] {
        self.name
    }

    /// The name without its NUL.
    pub fn name(&self) -> &'static str {
        CStr::from_bytes_with_nul(self.name).ok().and_then(|c| c.to_str().ok()).unwrap_or("?")
    }
}

impl<F> Clone for Symbol<F> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<F> Copy for Symbol<F> {}

/// Expands a table of FMI C functions (see the module documentation for the three modes).
#[doc(hidden)]
#[macro_export]
macro_rules! fmi_c_functions {
    (types $list:ident; $( fn $name:ident ( $($arg:ident : $ty:ty),* ) $(-> $ret:ty)? => $body:expr ; )*) => {
        $(
            #[allow(non_snake_case)]
            #[doc = concat!("`", stringify!($name), "`: its C type and its symbol.")]
            pub mod $name {
                #[allow(unused_imports)]
                use super::*;
                /// The function's C type, as the standard's header declares it.
                pub type Type = unsafe extern "C" fn($($ty),*) $(-> $ret)?;
                /// The symbol an FMU binary exports, with its type.
                pub const SYMBOL: $crate::fmu::c_functions::Symbol<Type> =
                    $crate::fmu::c_functions::Symbol::new(concat!(stringify!($name), "\0"));
            }
        )*
        /// The names of this table's functions, in the table's order.
        pub const $list: &[&str] = &[$(stringify!($name)),*];
    };
    (export; $( fn $name:ident ( $($arg:ident : $ty:ty),* ) $(-> $ret:ty)? => $body:expr ; )*) => {
        $(
            #[no_mangle]
            #[allow(unused_unsafe, clippy::unused_unit, clippy::too_many_arguments)]
            pub unsafe extern "C" fn $name($($arg: $ty),*) $(-> $ret)? {
                // SAFETY: the master's arguments meet the standard's contract for this
                // function, which is the contract of the `api` function called here.
                unsafe { $body }
            }
        )*
    };
    (with $callback:ident [$($arg:tt)*]; $($entries:tt)*) => {
        $callback! { $($arg)*; $($entries)* }
    };
}
