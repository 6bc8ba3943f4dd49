//! The FMI 2.0 co-simulation state table, written out independently of the layer's masks.
#![allow(dead_code)]

use vtol_fmi::fmi2::Call;

/// The reachable states, with a short code for the expectation table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum St {
    I,
    N,
    C,
    F,
    T,
    E,
    X,
}

pub const STATES: [St; 7] = [St::I, St::N, St::C, St::F, St::T, St::E, St::X];

/// The states in which the standard allows each function (FMI 2.0.4 section 4.2.4, the
/// table below figure 10), written out independently of the layer's masks. StepCanceled
/// and StepInProgress cannot be reached (fmi2DoStep is synchronous).
pub fn expected(call: Call) -> &'static [St] {
    use St::*;
    match call {
        Call::FreeInstance => &[I, N, C, F, T, E, X],
        Call::SetDebugLogging | Call::Reset => &[I, N, C, F, T, E],
        Call::SetupExperiment | Call::EnterInitializationMode => &[I],
        Call::ExitInitializationMode => &[N],
        Call::Terminate => &[C, F],
        Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString => &[N, C, F, T, E],
        Call::SetReal | Call::SetInteger | Call::SetBoolean | Call::SetString => &[I, N, C],
        Call::GetFmuState
        | Call::SetFmuState
        | Call::FreeFmuState
        | Call::SerializedFmuStateSize
        | Call::SerializeFmuState
        | Call::DeSerializeFmuState => &[I, N, C, F, T, E],
        Call::GetDirectionalDerivative => &[N, C, F, T, E],
        Call::SetRealInputDerivatives => &[I, N, C],
        Call::GetRealOutputDerivatives => &[C, F, T, E],
        Call::DoStep => &[C],
        Call::CancelStep => &[],
        Call::GetStatus
        | Call::GetRealStatus
        | Call::GetIntegerStatus
        | Call::GetBooleanStatus
        | Call::GetStringStatus => &[C, F, T],
        // Model Exchange functions: never on a Co-Simulation instance.
        Call::EnterEventMode
        | Call::NewDiscreteStates
        | Call::EnterContinuousTimeMode
        | Call::CompletedIntegratorStep
        | Call::SetTime
        | Call::SetContinuousStates
        | Call::GetDerivatives
        | Call::GetEventIndicators
        | Call::GetContinuousStates
        | Call::GetNominalsOfContinuousStates => &[],
    }
}

/// The Model Exchange states: Instantiated, InitializationMode, EventMode (V),
/// ContinuousTimeMode (W), Terminated, Error, Fatal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Me {
    I,
    N,
    V,
    W,
    T,
    E,
    X,
}

pub const ME_STATES: [Me; 7] = [Me::I, Me::N, Me::V, Me::W, Me::T, Me::E, Me::X];

/// Where a Model Exchange instance allows each function (FMI 2.0.4 section 3.2.3, the table
/// below figure 6), written out independently of the layer's masks; the Co-Simulation-only
/// functions nowhere. Error allows the getters, Reset and FreeInstance (section 2.1.3).
pub fn expected_me(call: Call) -> &'static [Me] {
    use Me::*;
    match call {
        Call::FreeInstance => &[I, N, V, W, T, E, X],
        Call::SetDebugLogging | Call::Reset => &[I, N, V, W, T, E],
        Call::SetupExperiment | Call::EnterInitializationMode => &[I],
        Call::ExitInitializationMode => &[N],
        Call::Terminate => &[V, W],
        Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString => &[N, V, W, T, E],
        Call::SetReal | Call::SetInteger | Call::SetBoolean | Call::SetString => &[I, N, V, W],
        Call::GetFmuState
        | Call::SetFmuState
        | Call::FreeFmuState
        | Call::SerializedFmuStateSize
        | Call::SerializeFmuState
        | Call::DeSerializeFmuState => &[I, N, V, W, T, E],
        Call::GetDirectionalDerivative => &[N, V, W, T, E],
        Call::EnterEventMode => &[V, W],
        Call::NewDiscreteStates | Call::EnterContinuousTimeMode => &[V],
        Call::CompletedIntegratorStep | Call::SetContinuousStates => &[W],
        Call::SetTime => &[V, W],
        Call::GetDerivatives | Call::GetEventIndicators | Call::GetContinuousStates => &[N, V, W, T, E],
        Call::GetNominalsOfContinuousStates => &[I, N, V, W, T, E],
        Call::SetRealInputDerivatives
        | Call::GetRealOutputDerivatives
        | Call::DoStep
        | Call::CancelStep
        | Call::GetStatus
        | Call::GetRealStatus
        | Call::GetIntegerStatus
        | Call::GetBooleanStatus
        | Call::GetStringStatus => &[],
    }
}
