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
    }
}
