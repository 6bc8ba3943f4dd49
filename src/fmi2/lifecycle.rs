//! The instance state machines of FMI 2.0 as one bit mask per function, after the Modelica
//! Reference-FMUs: Co-Simulation (section 4.2.4, figure 10) and Model Exchange (section 3.2.3,
//! figure 6). An instance runs one interface; the states of the other are never reached, so
//! one mask per function holds both tables.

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
    /// Model Exchange: after fmi2ExitInitializationMode or fmi2EnterEventMode.
    EventMode = 1 << 8,
    /// Model Exchange: after fmi2EnterContinuousTimeMode (the master integrates).
    ContinuousTimeMode = 1 << 9,
}

impl LifeState {
    /// Every state, for table-driven tests.
    pub const ALL: [LifeState; 10] = [
        LifeState::Instantiated,
        LifeState::InitializationMode,
        LifeState::StepComplete,
        LifeState::StepFailed,
        LifeState::StepCanceled,
        LifeState::Terminated,
        LifeState::Error,
        LifeState::Fatal,
        LifeState::EventMode,
        LifeState::ContinuousTimeMode,
    ];

    /// Whether this is a state of the Model Exchange machine only.
    #[inline]
    pub fn is_model_exchange(self) -> bool {
        matches!(self, LifeState::EventMode | LifeState::ContinuousTimeMode)
    }

    /// Whether this is a state of the Co-Simulation machine only.
    pub fn is_co_simulation(self) -> bool {
        matches!(self, LifeState::StepComplete | LifeState::StepFailed | LifeState::StepCanceled)
    }

    /// What may be set in this state (`Variable::settable_in`).
    #[inline]
    pub fn phase(self) -> crate::fmu::Phase {
        use crate::fmu::Phase;
        match self {
            LifeState::Instantiated => Phase::Instantiated,
            LifeState::InitializationMode => Phase::Initialization,
            LifeState::StepComplete => Phase::Step,
            LifeState::EventMode => Phase::Event,
            LifeState::ContinuousTimeMode => Phase::ContinuousTime,
            _ => Phase::Other,
        }
    }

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
const EVENT: u16 = LifeState::EventMode.bit();
const CONT: u16 = LifeState::ContinuousTimeMode.bit();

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
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
}

impl Call {
    /// The Model Exchange functions (FMI 2.0 section 3.2), for table-driven tests.
    pub const MODEL_EXCHANGE: [Call; 10] = [
        Call::EnterEventMode,
        Call::NewDiscreteStates,
        Call::EnterContinuousTimeMode,
        Call::CompletedIntegratorStep,
        Call::SetTime,
        Call::SetContinuousStates,
        Call::GetDerivatives,
        Call::GetEventIndicators,
        Call::GetContinuousStates,
        Call::GetNominalsOfContinuousStates,
    ];

    /// The functions of section 4 (Co-Simulation) that a Model Exchange instance refuses.
    pub const CO_SIMULATION_ONLY: [Call; 9] = [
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

    /// Every instance function of a Co-Simulation FMU (the common ones and section 4's),
    /// for table-driven tests.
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
            Call::EnterEventMode => "fmi2EnterEventMode",
            Call::NewDiscreteStates => "fmi2NewDiscreteStates",
            Call::EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            Call::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            Call::SetTime => "fmi2SetTime",
            Call::SetContinuousStates => "fmi2SetContinuousStates",
            Call::GetDerivatives => "fmi2GetDerivatives",
            Call::GetEventIndicators => "fmi2GetEventIndicators",
            Call::GetContinuousStates => "fmi2GetContinuousStates",
            Call::GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
        }
    }

    /// The states in which the function may be called (FMI 2.0 section 4.2.4, the table
    /// below figure 10, and section 3.2.3, the table below figure 6). Setters are further
    /// restricted per variable, see `variables::Variable::settable_in`.
    #[inline]
    pub fn allowed_states(self) -> u16 {
        let any = INSTANTIATED
            | INIT
            | STEP_COMPLETE
            | STEP_FAILED
            | STEP_CANCELED
            | TERMINATED
            | ERROR
            | FATAL
            | EVENT
            | CONT;
        let getters = INIT | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR | EVENT | CONT;
        let fmu_state = any & !FATAL;
        match self {
            Call::FreeInstance => any,
            Call::SetDebugLogging | Call::Reset => any & !FATAL,
            Call::SetupExperiment | Call::EnterInitializationMode => INSTANTIATED,
            Call::ExitInitializationMode => INIT,
            Call::Terminate => STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | EVENT | CONT,
            Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString => getters,
            Call::SetReal | Call::SetInteger | Call::SetBoolean | Call::SetString => {
                INSTANTIATED | INIT | STEP_COMPLETE | EVENT | CONT
            }
            Call::EnterEventMode => EVENT | CONT,
            Call::NewDiscreteStates | Call::EnterContinuousTimeMode => EVENT,
            Call::CompletedIntegratorStep | Call::SetContinuousStates => CONT,
            Call::SetTime => EVENT | CONT,
            Call::GetDerivatives | Call::GetEventIndicators | Call::GetContinuousStates => {
                INIT | EVENT | CONT | TERMINATED | ERROR
            }
            Call::GetNominalsOfContinuousStates => INSTANTIATED | INIT | EVENT | CONT | TERMINATED | ERROR,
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

    /// Whether this is a Model Exchange function (a match, not a search: it runs on every call).
    #[inline]
    pub fn is_model_exchange(self) -> bool {
        matches!(
            self,
            Call::EnterEventMode
                | Call::NewDiscreteStates
                | Call::EnterContinuousTimeMode
                | Call::CompletedIntegratorStep
                | Call::SetTime
                | Call::SetContinuousStates
                | Call::GetDerivatives
                | Call::GetEventIndicators
                | Call::GetContinuousStates
                | Call::GetNominalsOfContinuousStates
        )
    }

    /// Whether this is a function of section 4 that a Model Exchange instance refuses.
    #[inline]
    pub fn is_co_simulation_only(self) -> bool {
        matches!(
            self,
            Call::SetRealInputDerivatives
                | Call::GetRealOutputDerivatives
                | Call::DoStep
                | Call::CancelStep
                | Call::GetStatus
                | Call::GetRealStatus
                | Call::GetIntegerStatus
                | Call::GetBooleanStatus
                | Call::GetStringStatus
        )
    }

    /// Whether the function may be called in `state`.
    #[inline]
    pub fn allowed_in(self, state: LifeState) -> bool {
        self.allowed_states() & state.bit() != 0
    }
}

crate::impl_call_kind!(Call);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_interface_predicates_match_the_lists() {
        for c in Call::ALL.into_iter().chain(Call::MODEL_EXCHANGE) {
            assert_eq!(c.is_model_exchange(), Call::MODEL_EXCHANGE.contains(&c), "{c:?}");
            assert_eq!(c.is_co_simulation_only(), Call::CO_SIMULATION_ONLY.contains(&c), "{c:?}");
        }
    }
}
