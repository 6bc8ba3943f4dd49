//! Every C signature of our tables (vtol_fmi::fmi2::functions, fmi3::functions), from which
//! the export shims and every importer's function types are generated, held to the
//! standard's own headers: fmi2Functions.h and fmi3Functions.h as bindgen reads them (the
//! `fmi-sys` crate, whose build runs bindgen on the official headers).
//!
//! The check is made by the compiler: `SameAbi<Theirs>` is implemented only where two types
//! are the same C type, so a parameter, a return type, a pointer's target, a callback's
//! signature or a struct field that differs from the header fails this file's build. The few
//! places where our Rust type differs from bindgen's by design are listed below with their
//! reason; nothing else is accepted. At run time the test also loads our binaries through
//! the header's binding and finds every function of the table exported under its name.
#![allow(clippy::undocumented_unsafe_blocks)]

mod common;

use std::ffi::{c_uint, c_void};
use std::mem::{align_of, offset_of, size_of};

use fmi_sys::fmi2 as h2;
use fmi_sys::fmi3 as h3;
use vtol_fmi::fmi2::ffi::{self as ours2, Fmi2CallbackFunctions, Fmi2EventInfo, Fmi2Status};
use vtol_fmi::fmi3::ffi::{self as ours3, Fmi3Status};

/// Ours and theirs are one C type.
trait SameAbi<Theirs> {}

macro_rules! identical {
    ($($t:ty),*) => { $(impl SameAbi<$t> for $t {})* };
}
identical!((), bool, i8, u8, i16, u16, i32, u32, i64, u64, usize, f32, f64, c_void);

// The deviations by design, each the same C type at the boundary:
// - a C `bool` (fmi3Boolean, fmi3Clock) that the master passes is read as a byte and compared
//   with 0, because a byte other than 0 or 1 in a Rust `bool` is undefined behaviour;
impl SameAbi<bool> for u8 {}
// - fmi2Status and fmi3Status, returned as `#[repr(C)]` enums of the header's values (the
//   values are checked below) where bindgen gives the enum's integer.
impl SameAbi<c_uint> for Fmi2Status {}
impl SameAbi<c_uint> for Fmi3Status {}

impl<A: SameAbi<B>, B> SameAbi<*const B> for *const A {}
impl<A: SameAbi<B>, B> SameAbi<*mut B> for *mut A {}
impl<A: SameAbi<B>, B> SameAbi<Option<B>> for Option<A> {}

macro_rules! same_fn {
    ($($a:ident $b:ident),*) => {
        impl<R1: SameAbi<R2>, R2, $($a: SameAbi<$b>, $b),*> SameAbi<unsafe extern "C" fn($($b),*) -> R2>
            for unsafe extern "C" fn($($a),*) -> R1
        {
        }
    };
}
same_fn!();
same_fn!(A1 B1);
same_fn!(A1 B1, A2 B2);
same_fn!(A1 B1, A2 B2, A3 B3);
same_fn!(A1 B1, A2 B2, A3 B3, A4 B4);
same_fn!(A1 B1, A2 B2, A3 B3, A4 B4, A5 B5);
same_fn!(A1 B1, A2 B2, A3 B3, A4 B4, A5 B5, A6 B6);
same_fn!(A1 B1, A2 B2, A3 B3, A4 B4, A5 B5, A6 B6, A7 B7);
same_fn!(A1 B1, A2 B2, A3 B3, A4 B4, A5 B5, A6 B6, A7 B7, A8 B8);
same_fn!(A1 B1, A2 B2, A3 B3, A4 B4, A5 B5, A6 B6, A7 B7, A8 B8, A9 B9);
same_fn!(A1 B1, A2 B2, A3 B3, A4 B4, A5 B5, A6 B6, A7 B7, A8 B8, A9 B9, A10 B10);
same_fn!(A1 B1, A2 B2, A3 B3, A4 B4, A5 B5, A6 B6, A7 B7, A8 B8, A9 B9, A10 B10, A11 B11);
same_fn!(A1 B1, A2 B2, A3 B3, A4 B4, A5 B5, A6 B6, A7 B7, A8 B8, A9 B9, A10 B10, A11 B11, A12 B12);

// fmi2CallbackLogger: five fixed arguments and the printf-style rest.
impl<
        R1: SameAbi<R2>,
        R2,
        A1: SameAbi<B1>,
        B1,
        A2: SameAbi<B2>,
        B2,
        A3: SameAbi<B3>,
        B3,
        A4: SameAbi<B4>,
        B4,
        A5,
        B5,
    > SameAbi<unsafe extern "C" fn(B1, B2, B3, B4, B5, ...) -> R2>
    for unsafe extern "C" fn(A1, A2, A3, A4, A5, ...) -> R1
where
    A5: SameAbi<B5>,
{
}

fn field<A: SameAbi<B>, B>(_: &A, _: &B) {}

/// A struct the functions take: same size, alignment and offsets, each field the same C
/// type, and no field of either side left out (both are destructured without `..`).
macro_rules! same_struct {
    ($ours:ident => $theirs:path { $($a:ident => $b:ident),* $(,)? }) => {
        impl SameAbi<$theirs> for $ours {}
        const _: () = {
            assert!(size_of::<$ours>() == size_of::<$theirs>());
            assert!(align_of::<$ours>() == align_of::<$theirs>());
            $(assert!(offset_of!($ours, $a) == offset_of!($theirs, $b));)*
        };
        const _: fn(&$ours, &$theirs) = |o, t| {
            let $ours { $($a: _),* } = *o;
            let $theirs { $($b: _),* } = *t;
            $(field(&o.$a, &t.$b);)*
        };
    };
}

mod structs2 {
    use super::*;
    same_struct!(Fmi2CallbackFunctions => h2::fmi2CallbackFunctions {
        logger => logger,
        allocate_memory => allocateMemory,
        free_memory => freeMemory,
        step_finished => stepFinished,
        component_environment => componentEnvironment,
    });
    same_struct!(Fmi2EventInfo => h2::fmi2EventInfo {
        new_discrete_states_needed => newDiscreteStatesNeeded,
        terminate_simulation => terminateSimulation,
        nominals_of_continuous_states_changed => nominalsOfContinuousStatesChanged,
        values_of_continuous_states_changed => valuesOfContinuousStatesChanged,
        next_event_time_defined => nextEventTimeDefined,
        next_event_time => nextEventTime,
    });
}

/// Our function type beside the header's (a binding field: `Result<fn, libloading::Error>`);
/// compiles only if they are one C type. Returns whether the binary exports the function.
fn same<Ours, Theirs, E>(theirs: &Result<Theirs, E>) -> bool
where
    Option<Ours>: SameAbi<Option<Theirs>>,
{
    theirs.is_ok()
}

macro_rules! check_table {
    ($std:ident, $binding:ty; $( fn $name:ident ( $($arg:ident : $ty:ty),* ) $(-> $ret:ty)? => $body:expr ; )*) => {
        /// (function, exported by the binary) for every function of the table.
        pub fn check(b: &$binding) -> Vec<(&'static str, bool)> {
            vec![$((stringify!($name), same::<vtol_fmi::$std::functions::$name::Type, _, _>(&b.$name))),*]
        }
    };
}

mod fmi2_cs {
    use super::*;
    vtol_fmi::fmi2_co_simulation_functions!(with check_table [fmi2, h2::Fmi2Binding]);
}
mod fmi2_me {
    use super::*;
    vtol_fmi::fmi2_model_exchange_functions!(with check_table [fmi2, h2::Fmi2Binding]);
}
mod fmi3_all {
    use super::*;
    vtol_fmi::fmi3_functions!(with check_table [fmi3, h3::Fmi3Binding]);
}

#[test]
fn the_status_values_and_constants_are_the_headers() {
    for (ours, theirs) in [
        (Fmi2Status::Ok, h2::fmi2Status_fmi2OK),
        (Fmi2Status::Warning, h2::fmi2Status_fmi2Warning),
        (Fmi2Status::Discard, h2::fmi2Status_fmi2Discard),
        (Fmi2Status::Error, h2::fmi2Status_fmi2Error),
        (Fmi2Status::Fatal, h2::fmi2Status_fmi2Fatal),
        (Fmi2Status::Pending, h2::fmi2Status_fmi2Pending),
    ] {
        assert_eq!(ours as c_uint, theirs, "{ours:?}");
    }
    for (ours, theirs) in [
        (Fmi3Status::Ok, h3::fmi3Status_fmi3OK),
        (Fmi3Status::Warning, h3::fmi3Status_fmi3Warning),
        (Fmi3Status::Discard, h3::fmi3Status_fmi3Discard),
        (Fmi3Status::Error, h3::fmi3Status_fmi3Error),
        (Fmi3Status::Fatal, h3::fmi3Status_fmi3Fatal),
    ] {
        assert_eq!(ours as c_uint, theirs, "{ours:?}");
    }
    assert_eq!(size_of::<Fmi2Status>(), size_of::<h2::fmi2Status>());
    assert_eq!(size_of::<Fmi3Status>(), size_of::<h3::fmi3Status>());
    assert_eq!(ours2::FMI2_MODEL_EXCHANGE, h2::fmi2Type_fmi2ModelExchange);
    assert_eq!(ours2::FMI2_CO_SIMULATION, h2::fmi2Type_fmi2CoSimulation);
    use ours2::status_kind as k;
    assert_eq!(k::DO_STEP_STATUS, h2::fmi2StatusKind_fmi2DoStepStatus);
    assert_eq!(k::PENDING_STATUS, h2::fmi2StatusKind_fmi2PendingStatus);
    assert_eq!(k::LAST_SUCCESSFUL_TIME, h2::fmi2StatusKind_fmi2LastSuccessfulTime);
    assert_eq!(k::TERMINATED, h2::fmi2StatusKind_fmi2Terminated);
    assert_eq!((ours2::FMI2_TRUE as u32, ours2::FMI2_FALSE as u32), (h2::fmi2True, h2::fmi2False));
    assert_eq!((ours3::FMI3_TRUE, ours3::FMI3_FALSE), (u8::from(true), u8::from(false)));
    assert_eq!(size_of::<ours3::Fmi3Boolean>(), size_of::<h3::fmi3Boolean>());
}

fn unzip(fmu: &std::path::Path, inside: &str) -> (tempfile_dir::Dir, std::path::PathBuf) {
    let dir = tempfile_dir::Dir::new();
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).expect("a built FMU")).expect("zip");
    zip.extract(dir.path()).expect("unzip");
    let so = dir.path().join(inside);
    (dir, so)
}

/// A folder under target/ removed on drop (the tests take no tempfile crate).
mod tempfile_dir {
    pub struct Dir(std::path::PathBuf);
    impl Dir {
        pub fn new() -> Dir {
            static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
            let n = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
            Dir(root.join("target").join(format!("c-signatures-{}-{n}", std::process::id())))
        }
        pub fn path(&self) -> &std::path::Path {
            &self.0
        }
    }
    impl Drop for Dir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

#[test]
fn every_fmi2_function_of_the_tables_is_exported_with_the_headers_signature() {
    assert_eq!(vtol_fmi::fmi2::functions::CO_SIMULATION.len(), 34);
    assert_eq!(vtol_fmi::fmi2::functions::MODEL_EXCHANGE.len(), 10);
    for (name, model_exchange) in [("AeroPendulum", true), ("LqRviController", true), ("RigAdapter", false)] {
        let (_dir, so) = unzip(&common::dist_fmu(name), &format!("binaries/linux64/{name}.so"));
        let binding = unsafe { h2::Fmi2Binding::new(&so) }.expect("dlopen");
        let cs = fmi2_cs::check(&binding);
        assert_eq!(cs.len(), 34);
        assert!(cs.iter().all(|f| f.1), "{name} lacks {:?}", cs.iter().filter(|f| !f.1).collect::<Vec<_>>());
        let me = fmi2_me::check(&binding);
        assert_eq!(me.len(), 10);
        assert!(me.iter().all(|f| f.1 == model_exchange), "{name}: {me:?}");
    }
}

#[test]
fn every_fmi3_function_of_the_table_is_exported_with_the_headers_signature() {
    assert_eq!(vtol_fmi::fmi3::functions::ALL.len(), 75);
    for name in ["AeroPendulum", "LqRviController", "ScenarioSignals", "RigAdapter"] {
        let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
        let fmu = root.join("dist").join("fmi3").join(format!("{name}.fmu"));
        let (_dir, so) = unzip(&fmu, &format!("binaries/x86_64-linux/{name}.so"));
        let binding = unsafe { h3::Fmi3Binding::new(&so) }.expect("dlopen");
        let all = fmi3_all::check(&binding);
        assert_eq!(all.len(), 75);
        assert!(all.iter().all(|f| f.1), "{name} lacks {:?}", all.iter().filter(|f| !f.1).collect::<Vec<_>>());
    }
}
