//! C types of the FMI 3.0 API (fmi3PlatformTypes.h, fmi3FunctionTypes.h).
//!
//! fmi3Boolean is C `bool` (one byte), unlike fmi2Boolean (an int); a Boolean the master
//! passes in is read as a byte and compared with 0, never transmuted into a Rust `bool`,
//! because any byte other than 0 and 1 in a `bool` is undefined behaviour.

use std::ffi::{c_char, c_uint, c_void};

/// Opaque instance handle (fmi3Instance).
pub type Fmi3Instance = *mut c_void;
/// Opaque master pointer handed back to the callbacks (fmi3InstanceEnvironment).
pub type Fmi3InstanceEnvironment = *mut c_void;
/// Opaque FMU state handle (fmi3FMUState).
pub type Fmi3FmuState = *mut c_void;
/// Value reference (fmi3ValueReference).
pub type Fmi3ValueReference = u32;
/// fmi3Boolean as it crosses the boundary: a C `bool`, read as a byte.
pub type Fmi3Boolean = u8;
/// fmi3String: a NUL-terminated C string.
pub type Fmi3String = *const c_char;
/// fmi3Byte, used for serialized FMU state.
pub type Fmi3Byte = u8;
/// fmi3Binary: a pointer to bytes.
pub type Fmi3Binary = *const u8;
/// fmi3Clock (a C `bool`).
pub type Fmi3Clock = u8;

/// fmi3True.
pub const FMI3_TRUE: Fmi3Boolean = 1;
/// fmi3False.
pub const FMI3_FALSE: Fmi3Boolean = 0;

/// Return status of every FMI 3.0 function (fmi3Status, FMI 3.0 section 2.2.3).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Fmi3Status {
    /// fmi3OK.
    Ok = 0,
    /// fmi3Warning.
    Warning = 1,
    /// fmi3Discard.
    Discard = 2,
    /// fmi3Error.
    Error = 3,
    /// fmi3Fatal.
    Fatal = 4,
}

/// fmi3LogMessageCallback (FMI 3.0 section 2.3.1): the FMU formats the message itself. The
/// status crosses as the C enum's integer (`c_uint`), so that a master's callback never
/// holds an out-of-range Rust enum.
pub type Fmi3LogMessageCallback = Option<unsafe extern "C" fn(Fmi3InstanceEnvironment, c_uint, Fmi3String, Fmi3String)>;
/// fmi3IntermediateUpdateCallback; never called (providesIntermediateUpdate="false").
pub type Fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        Fmi3InstanceEnvironment,
        f64,
        Fmi3Boolean,
        Fmi3Boolean,
        Fmi3Boolean,
        Fmi3Boolean,
        *mut Fmi3Boolean,
        *mut f64,
    ),
>;
/// fmi3ClockUpdateCallback: Scheduled Execution only, which these FMUs do not offer.
pub type Fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(Fmi3InstanceEnvironment)>;
/// fmi3LockPreemptionCallback and fmi3UnlockPreemptionCallback: Scheduled Execution only.
pub type Fmi3PreemptionCallback = Option<unsafe extern "C" fn()>;
/// fmi3DependencyKind, written by fmi3GetVariableDependencies (never: refused).
pub type Fmi3DependencyKind = c_uint;
/// fmi3IntervalQualifier, written by the clock interval getters (never: refused).
pub type Fmi3IntervalQualifier = c_uint;

/// Unused pointer argument of a function these FMUs refuse.
pub type Opaque = *const c_void;
