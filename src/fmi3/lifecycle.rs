//! The FMI 3.0 state machines (section 2.3.1 with the tables of sections 3.2 and 4.2) as one
//! bit mask per function, after the Modelica Reference-FMUs' fmi3Functions.c. An instance runs
//! one interface; the states of the other are never reached.

/// The state an FMI 3.0 instance is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LifeState {
    /// After fmi3Instantiate* or fmi3Reset.
    Instantiated = 1 << 0,
    /// Between fmi3EnterInitializationMode and fmi3ExitInitializationMode.
    InitializationMode = 1 << 1,
    /// Model Exchange after fmi3ExitInitializationMode or fmi3EnterEventMode.
    EventMode = 1 << 2,
    /// Model Exchange after fmi3EnterContinuousTimeMode.
    ContinuousTimeMode = 1 << 3,
    /// Co-Simulation: ready for fmi3DoStep.
    StepMode = 1 << 4,
    /// Co-Simulation: fmi3DoStep returned fmi3Discard.
    StepDiscarded = 1 << 5,
    /// After fmi3Terminate.
    Terminated = 1 << 6,
    /// A call returned fmi3Error from inside the model: only reset, free, getters and FMU
    /// states remain (section 2.3.1).
    Error = 1 << 7,
    /// A call returned fmi3Fatal: only fmi3FreeInstance remains.
    Fatal = 1 << 8,
}

impl LifeState {
    /// Every state, for table-driven tests.
    pub const ALL: [LifeState; 9] = [
        LifeState::Instantiated,
        LifeState::InitializationMode,
        LifeState::EventMode,
        LifeState::ContinuousTimeMode,
        LifeState::StepMode,
        LifeState::StepDiscarded,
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

    /// Whether this is a state of the Model Exchange machine only.
    #[inline]
    pub fn is_model_exchange(self) -> bool {
        matches!(self, LifeState::EventMode | LifeState::ContinuousTimeMode)
    }

    /// Whether this is a state of the Co-Simulation machine only.
    pub fn is_co_simulation(self) -> bool {
        matches!(self, LifeState::StepMode | LifeState::StepDiscarded)
    }

    /// What may be set in this state (`Variable::settable_in`).
    #[inline]
    pub fn phase(self) -> crate::fmu::Phase {
        use crate::fmu::Phase;
        match self {
            LifeState::Instantiated => Phase::Instantiated,
            LifeState::InitializationMode => Phase::Initialization,
            LifeState::StepMode => Phase::Step,
            LifeState::EventMode => Phase::Event,
            LifeState::ContinuousTimeMode => Phase::ContinuousTime,
            _ => Phase::Other,
        }
    }
}

const INSTANTIATED: u16 = LifeState::Instantiated.bit();
const INIT: u16 = LifeState::InitializationMode.bit();
const EVENT: u16 = LifeState::EventMode.bit();
const CONT: u16 = LifeState::ContinuousTimeMode.bit();
const STEP: u16 = LifeState::StepMode.bit();
const DISCARDED: u16 = LifeState::StepDiscarded.bit();
const TERMINATED: u16 = LifeState::Terminated.bit();
const ERROR: u16 = LifeState::Error.bit();
const FATAL: u16 = LifeState::Fatal.bit();
const ANY: u16 = INSTANTIATED | INIT | EVENT | CONT | STEP | DISCARDED | TERMINATED | ERROR | FATAL;

/// Declares `Call` with one variant per instance function, `ALL`, and `name()` (the C name).
macro_rules! calls {
    ($($v:ident),+ $(,)?) => {
        /// Every FMI 3.0 function that takes an instance, named as in the standard.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        #[allow(missing_docs)]
        pub enum Call { $($v),+ }

        impl Call {
            /// Every instance function, for table-driven tests.
            pub const ALL: &'static [Call] = &[$(Call::$v),+];

            /// The C name of the function, used in log messages.
            pub fn name(self) -> &'static str {
                match self { $(Call::$v => concat!("fmi3", stringify!($v))),+ }
            }
        }
    };
}

calls! {
    SetDebugLogging, FreeInstance, EnterInitializationMode, ExitInitializationMode, EnterEventMode, Terminate,
    Reset, GetFloat32, GetFloat64, GetInt8, GetUInt8, GetInt16, GetUInt16, GetInt32, GetUInt32, GetInt64,
    GetUInt64, GetBoolean, GetString, GetBinary, GetClock, SetFloat32, SetFloat64, SetInt8, SetUInt8, SetInt16,
    SetUInt16, SetInt32, SetUInt32, SetInt64, SetUInt64, SetBoolean, SetString, SetBinary, SetClock,
    GetNumberOfVariableDependencies, GetVariableDependencies, GetFMUState, SetFMUState, FreeFMUState,
    SerializedFMUStateSize, SerializeFMUState, DeserializeFMUState, GetDirectionalDerivative,
    GetAdjointDerivative, EnterConfigurationMode, ExitConfigurationMode, GetIntervalDecimal,
    GetIntervalFraction, GetShiftDecimal, GetShiftFraction, SetIntervalDecimal, SetIntervalFraction,
    SetShiftDecimal, SetShiftFraction, EvaluateDiscreteStates, UpdateDiscreteStates, EnterContinuousTimeMode,
    CompletedIntegratorStep, SetTime, SetContinuousStates, GetContinuousStateDerivatives, GetEventIndicators,
    GetContinuousStates, GetNominalsOfContinuousStates, GetNumberOfEventIndicators, GetNumberOfContinuousStates,
    EnterStepMode, GetOutputDerivatives, DoStep, ActivateModelPartition,
}

impl Call {
    /// The states in which the function may be called (FMI 2.0's rule kept: Error leaves
    /// getters, reset, free and FMU states; Fatal only free). Setters are further
    /// restricted per variable (`Variable::settable_in`).
    #[inline]
    pub fn allowed_states(self) -> u16 {
        use Call as C;
        let getters = INIT | EVENT | CONT | STEP | DISCARDED | TERMINATED | ERROR;
        match self {
            C::FreeInstance => ANY,
            C::EnterInitializationMode => INSTANTIATED,
            C::ExitInitializationMode => INIT,
            C::EnterEventMode => CONT | STEP,
            C::Terminate => EVENT | CONT | STEP | DISCARDED,
            C::GetFloat32
            | C::GetFloat64
            | C::GetInt8
            | C::GetUInt8
            | C::GetInt16
            | C::GetUInt16
            | C::GetInt32
            | C::GetUInt32
            | C::GetInt64
            | C::GetUInt64
            | C::GetBoolean
            | C::GetString
            | C::GetBinary
            | C::GetDirectionalDerivative
            | C::GetAdjointDerivative => getters,
            C::SetFloat32
            | C::SetFloat64
            | C::SetInt8
            | C::SetUInt8
            | C::SetInt16
            | C::SetUInt16
            | C::SetInt32
            | C::SetUInt32
            | C::SetInt64
            | C::SetUInt64
            | C::SetBoolean
            | C::SetString
            | C::SetBinary => INSTANTIATED | INIT | EVENT | CONT | STEP,
            C::EnterConfigurationMode => INSTANTIATED | EVENT | STEP,
            C::ExitConfigurationMode => 0,
            C::EvaluateDiscreteStates | C::UpdateDiscreteStates | C::EnterContinuousTimeMode => EVENT,
            C::CompletedIntegratorStep | C::SetContinuousStates => CONT,
            C::SetTime => EVENT | CONT,
            C::GetContinuousStateDerivatives | C::GetEventIndicators | C::GetContinuousStates => {
                INIT | EVENT | CONT | TERMINATED | ERROR
            }
            C::GetNominalsOfContinuousStates => INSTANTIATED | INIT | EVENT | CONT | TERMINATED | ERROR,
            C::EnterStepMode => EVENT,
            C::GetOutputDerivatives => STEP | DISCARDED | TERMINATED | ERROR,
            C::DoStep => STEP,
            // Everything else (logging, reset, FMU states, counts, and the functions these
            // FMUs refuse with a reason: clocks, dependencies, Scheduled Execution).
            _ => ANY & !FATAL,
        }
    }

    /// Whether this is a function of Model Exchange alone (section 3.2).
    #[inline]
    pub fn is_model_exchange(self) -> bool {
        use Call as C;
        matches!(
            self,
            C::EnterContinuousTimeMode
                | C::CompletedIntegratorStep
                | C::SetTime
                | C::SetContinuousStates
                | C::GetContinuousStateDerivatives
                | C::GetEventIndicators
                | C::GetContinuousStates
                | C::GetNominalsOfContinuousStates
                | C::GetNumberOfEventIndicators
                | C::GetNumberOfContinuousStates
        )
    }

    /// Whether this is a function of Co-Simulation alone (section 4.2).
    #[inline]
    pub fn is_co_simulation_only(self) -> bool {
        matches!(self, Call::EnterStepMode | Call::GetOutputDerivatives | Call::DoStep)
    }

    /// Whether the function may be called in `state`.
    #[inline]
    pub fn allowed_in(self, state: LifeState) -> bool {
        self.allowed_states() & state.bit() != 0
    }
}

crate::impl_call_kind!(Call);
