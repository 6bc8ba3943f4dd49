//! C types of the FMI 2.0 API (fmi2TypesPlatform.h, fmi2FunctionTypes.h).
//!
//! Enumerations that the master passes in (fmi2Type, fmi2StatusKind) are received as plain
//! `c_uint` (the type a C compiler gives these enums) and converted with a range check,
//! because an out-of-range value in a Rust enum is undefined behaviour.

use std::ffi::{c_char, c_int, c_uint, c_void};

/// Opaque instance handle (fmi2Component).
pub type Fmi2Component = *mut c_void;
/// Opaque master pointer handed back to the callbacks (fmi2ComponentEnvironment).
pub type Fmi2ComponentEnvironment = *mut c_void;
/// Opaque FMU state handle (fmi2FMUstate).
pub type Fmi2FmuState = *mut c_void;
/// Value reference (fmi2ValueReference).
pub type Fmi2ValueReference = c_uint;
/// fmi2Real.
pub type Fmi2Real = f64;
/// fmi2Integer.
pub type Fmi2Integer = c_int;
/// fmi2Boolean (0 = false, anything else = true).
pub type Fmi2Boolean = c_int;
/// fmi2String: a NUL-terminated C string.
pub type Fmi2String = *const c_char;
/// fmi2Byte, used for serialized FMU state.
pub type Fmi2Byte = c_char;

/// fmi2True.
pub const FMI2_TRUE: Fmi2Boolean = 1;
/// fmi2False.
pub const FMI2_FALSE: Fmi2Boolean = 0;

/// Return status of every FMI function (fmi2Status, FMI 2.0 section 2.1.3).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Fmi2Status {
    /// fmi2OK.
    Ok = 0,
    /// fmi2Warning.
    Warning = 1,
    /// fmi2Discard.
    Discard = 2,
    /// fmi2Error.
    Error = 3,
    /// fmi2Fatal.
    Fatal = 4,
    /// fmi2Pending (asynchronous doStep only; never returned here).
    Pending = 5,
}

/// fmi2Type, received as its integer (see the module documentation).
pub type Fmi2Type = c_uint;
/// fmi2ModelExchange as passed to fmi2Instantiate.
pub const FMI2_MODEL_EXCHANGE: Fmi2Type = 0;
/// fmi2CoSimulation as passed to fmi2Instantiate.
pub const FMI2_CO_SIMULATION: Fmi2Type = 1;

/// fmi2StatusKind, received as its integer (see the module documentation).
pub type Fmi2StatusKind = c_uint;

/// fmi2StatusKind values (FMI 2.0 section 4.2.3).
pub mod status_kind {
    use super::Fmi2StatusKind;
    /// fmi2DoStepStatus.
    pub const DO_STEP_STATUS: Fmi2StatusKind = 0;
    /// fmi2PendingStatus.
    pub const PENDING_STATUS: Fmi2StatusKind = 1;
    /// fmi2LastSuccessfulTime.
    pub const LAST_SUCCESSFUL_TIME: Fmi2StatusKind = 2;
    /// fmi2Terminated.
    pub const TERMINATED: Fmi2StatusKind = 3;
}

/// fmi2CallbackLogger: variadic, printf-style. The status crosses as the C enum's integer
/// (`c_uint`), so that a master's callback never holds an out-of-range Rust enum.
pub type Fmi2CallbackLogger =
    Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, c_uint, Fmi2String, Fmi2String, ...)>;
/// fmi2CallbackAllocateMemory.
pub type Fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
/// fmi2CallbackFreeMemory.
pub type Fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
/// fmi2StepFinished.
pub type Fmi2StepFinished = Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, c_uint)>;

/// fmi2CallbackFunctions (FMI 2.0 section 2.1.5).
#[repr(C)]
#[derive(Clone, Copy)]
pub struct Fmi2CallbackFunctions {
    /// Message sink; must not be null.
    pub logger: Fmi2CallbackLogger,
    /// Not used: this FMU allocates with Rust's allocator (canNotUseMemoryManagementFunctions).
    pub allocate_memory: Fmi2CallbackAllocateMemory,
    /// Not used, see `allocate_memory`.
    pub free_memory: Fmi2CallbackFreeMemory,
    /// Only for asynchronous doStep, which this FMU does not offer.
    pub step_finished: Fmi2StepFinished,
    /// Passed back as the first argument of `logger`.
    pub component_environment: Fmi2ComponentEnvironment,
}

/// fmi2EventInfo (FMI 2.0 section 3.2.2), as the C header lays it out.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct Fmi2EventInfo {
    /// Another iteration is needed.
    pub new_discrete_states_needed: Fmi2Boolean,
    /// The model asks to stop.
    pub terminate_simulation: Fmi2Boolean,
    /// The nominals changed.
    pub nominals_of_continuous_states_changed: Fmi2Boolean,
    /// x was re-initialised.
    pub values_of_continuous_states_changed: Fmi2Boolean,
    /// Whether next_event_time holds a time event.
    pub next_event_time_defined: Fmi2Boolean,
    /// The next time event, absolute.
    pub next_event_time: f64,
}
