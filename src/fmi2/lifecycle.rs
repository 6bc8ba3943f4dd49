//! The co-simulation instance state machine (FMI 2.0 section 4.2.4, figure 10) as one bit
//! mask per function, after the Modelica Reference-FMUs.

/// The state an instance is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LifeState {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated = 1 << 0,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode = 1 << 1,
    /// Ready for fmi2DoStep.
    StepComplete = 1 << 2,
    /// fmi2DoStep returned fmi2Discard.
    StepFailed = 1 << 3,
    /// fmi2CancelStep was called (never reached: doStep is synchronous).
    StepCanceled = 1 << 4,
    /// After fmi2Terminate.
    Terminated = 1 << 5,
    /// A call returned fmi2Error from inside the model: only reset, free and getters remain.
    Error = 1 << 6,
    /// A call returned fmi2Fatal: only fmi2FreeInstance remains.
    Fatal = 1 << 7,
}

impl LifeState {
    /// Every state, for table-driven tests.
    pub const ALL: [LifeState; 8] = [
        LifeState::Instantiated,
        LifeState::InitializationMode,
        LifeState::StepComplete,
        LifeState::StepFailed,
        LifeState::StepCanceled,
        LifeState::Terminated,
        LifeState::Error,
        LifeState::Fatal,
    ];

    /// This state's bit.
    pub const fn bit(self) -> u16 {
        self as u16
    }

    /// Stable code stored in a serialized FMU state.
    pub fn code(self) -> u8 {
        self.bit().trailing_zeros() as u8
    }

    /// Inverse of [`LifeState::code`].
    pub fn from_code(code: u8) -> Option<LifeState> {
        LifeState::ALL.into_iter().find(|s| s.code() == code)
    }
}

const INSTANTIATED: u16 = LifeState::Instantiated.bit();
const INIT: u16 = LifeState::InitializationMode.bit();
const STEP_COMPLETE: u16 = LifeState::StepComplete.bit();
const STEP_FAILED: u16 = LifeState::StepFailed.bit();
const STEP_CANCELED: u16 = LifeState::StepCanceled.bit();
const TERMINATED: u16 = LifeState::Terminated.bit();
const ERROR: u16 = LifeState::Error.bit();
const FATAL: u16 = LifeState::Fatal.bit();

/// Every function that takes an instance, named as in the standard.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Call {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Call {
    /// Every instance function, for table-driven tests.
    pub const ALL: [Call; 31] = [
        Call::SetDebugLogging,
        Call::FreeInstance,
        Call::SetupExperiment,
        Call::EnterInitializationMode,
        Call::ExitInitializationMode,
        Call::Terminate,
        Call::Reset,
        Call::GetReal,
        Call::GetInteger,
        Call::GetBoolean,
        Call::GetString,
        Call::SetReal,
        Call::SetInteger,
        Call::SetBoolean,
        Call::SetString,
        Call::GetFmuState,
        Call::SetFmuState,
        Call::FreeFmuState,
        Call::SerializedFmuStateSize,
        Call::SerializeFmuState,
        Call::DeSerializeFmuState,
        Call::GetDirectionalDerivative,
        Call::SetRealInputDerivatives,
        Call::GetRealOutputDerivatives,
        Call::DoStep,
        Call::CancelStep,
        Call::GetStatus,
        Call::GetRealStatus,
        Call::GetIntegerStatus,
        Call::GetBooleanStatus,
        Call::GetStringStatus,
    ];

    /// The C name of the function, used in log messages.
    pub fn name(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::FreeInstance => "fmi2FreeInstance",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::GetReal => "fmi2GetReal",
            Call::GetInteger => "fmi2GetInteger",
            Call::GetBoolean => "fmi2GetBoolean",
            Call::GetString => "fmi2GetString",
            Call::SetReal => "fmi2SetReal",
            Call::SetInteger => "fmi2SetInteger",
            Call::SetBoolean => "fmi2SetBoolean",
            Call::SetString => "fmi2SetString",
            Call::GetFmuState => "fmi2GetFMUstate",
            Call::SetFmuState => "fmi2SetFMUstate",
            Call::FreeFmuState => "fmi2FreeFMUstate",
            Call::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            Call::SerializeFmuState => "fmi2SerializeFMUstate",
            Call::DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::CancelStep => "fmi2CancelStep",
            Call::GetStatus => "fmi2GetStatus",
            Call::GetRealStatus => "fmi2GetRealStatus",
            Call::GetIntegerStatus => "fmi2GetIntegerStatus",
            Call::GetBooleanStatus => "fmi2GetBooleanStatus",
            Call::GetStringStatus => "fmi2GetStringStatus",
        }
    }

    /// The states in which the function may be called (FMI 2.0 section 4.2.4, the table
    /// below figure 10). Setters are further restricted per variable, see
    /// `variables::Variable::settable_in`.
    pub fn allowed_states(self) -> u16 {
        let any = INSTANTIATED | INIT | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR | FATAL;
        let getters = INIT | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR;
        let fmu_state = INSTANTIATED | INIT | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR;
        match self {
            Call::FreeInstance => any,
            Call::SetDebugLogging | Call::Reset => any & !FATAL,
            Call::SetupExperiment | Call::EnterInitializationMode => INSTANTIATED,
            Call::ExitInitializationMode => INIT,
            Call::Terminate => STEP_COMPLETE | STEP_FAILED | STEP_CANCELED,
            Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString => getters,
            Call::SetReal | Call::SetInteger | Call::SetBoolean | Call::SetString => {
                INSTANTIATED | INIT | STEP_COMPLETE
            }
            Call::GetFmuState
            | Call::SetFmuState
            | Call::FreeFmuState
            | Call::SerializedFmuStateSize
            | Call::SerializeFmuState
            | Call::DeSerializeFmuState => fmu_state,
            Call::GetDirectionalDerivative => getters,
            Call::SetRealInputDerivatives => INSTANTIATED | INIT | STEP_COMPLETE,
            Call::GetRealOutputDerivatives => STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR,
            Call::DoStep => STEP_COMPLETE,
            Call::CancelStep => 0,
            Call::GetStatus
            | Call::GetRealStatus
            | Call::GetIntegerStatus
            | Call::GetBooleanStatus
            | Call::GetStringStatus => STEP_COMPLETE | STEP_FAILED | TERMINATED,
        }
    }

    /// Whether the function may be called in `state`.
    pub fn allowed_in(self, state: LifeState) -> bool {
        self.allowed_states() & state.bit() != 0
    }
}
