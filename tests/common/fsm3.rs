//! The FMI 3.0 state tables of both interfaces, written out independently of the layer's masks.
#![allow(dead_code)]

use vtol_fmi::fmi3::Call;

/// The states reached here.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum St {
    /// Instantiated.
    I,
    /// Initialization Mode.
    N,
    /// Step Mode (Co-Simulation).
    S,
    /// Event Mode (Model Exchange).
    Ev,
    /// Continuous-Time Mode (Model Exchange).
    Ct,
    /// Terminated.
    T,
    /// Error (a rig without its rig).
    E,
}

/// The states in which FMI 3.0 allows each function, for an instance of one interface
/// (sections 2.3.1, 3.2 and 4.2; written out here, not taken from the layer). Functions of
/// the other interface are legal nowhere. Functions refused for a declared reason (clocks,
/// dependencies, configuration, Scheduled Execution) count as legal where the state machine
/// allows them: they must then fail with that reason, not with "Illegal call sequence".
pub fn expected(call: Call, me: bool) -> &'static [St] {
    use Call as C;
    use St::*;
    match (call, me) {
        (C::SetDebugLogging | C::Reset, false) => &[I, N, S, T, E],
        (C::SetDebugLogging | C::Reset, true) => &[I, N, Ev, Ct, T],
        (C::EnterInitializationMode, _) => &[I],
        (C::ExitInitializationMode, _) => &[N],
        (C::EnterEventMode, true) => &[Ct],
        (C::EnterEventMode, false) => &[], // no Event Mode without eventModeUsed
        (C::Terminate, false) => &[S],
        (C::Terminate, true) => &[Ev, Ct],
        (C::GetDirectionalDerivative | C::GetAdjointDerivative, false) => &[N, S, T, E],
        (C::GetDirectionalDerivative | C::GetAdjointDerivative, true) => &[N, Ev, Ct, T],
        (C::EnterConfigurationMode, false) => &[I, S],
        (C::EnterConfigurationMode, true) => &[I, Ev],
        (C::ExitConfigurationMode, _) => &[],
        (C::EvaluateDiscreteStates | C::UpdateDiscreteStates, true) => &[Ev],
        (C::EvaluateDiscreteStates | C::UpdateDiscreteStates, false) => &[],
        (C::EnterContinuousTimeMode, true) => &[Ev],
        (C::CompletedIntegratorStep | C::SetContinuousStates, true) => &[Ct],
        (C::SetTime, true) => &[Ev, Ct],
        (C::GetContinuousStateDerivatives | C::GetEventIndicators | C::GetContinuousStates, true) => &[N, Ev, Ct, T],
        (C::GetNominalsOfContinuousStates, true) => &[I, N, Ev, Ct, T],
        (C::GetNumberOfEventIndicators | C::GetNumberOfContinuousStates, true) => &[I, N, Ev, Ct, T],
        (
            C::EnterContinuousTimeMode
            | C::CompletedIntegratorStep
            | C::SetContinuousStates
            | C::SetTime
            | C::GetContinuousStateDerivatives
            | C::GetEventIndicators
            | C::GetContinuousStates
            | C::GetNominalsOfContinuousStates
            | C::GetNumberOfEventIndicators
            | C::GetNumberOfContinuousStates,
            false,
        ) => &[],
        (C::EnterStepMode, _) => &[], // Event Mode of Co-Simulation is never entered here
        (C::DoStep, false) => &[S],
        (C::GetOutputDerivatives, false) => &[S, T, E],
        (C::DoStep | C::GetOutputDerivatives, true) => &[],
        (c, me) if c.name().starts_with("fmi3Get") && !c.name().contains("FMUState") && !is_clock(c) => {
            if c == C::GetNumberOfVariableDependencies || c == C::GetVariableDependencies {
                if me {
                    &[I, N, Ev, Ct, T]
                } else {
                    &[I, N, S, T, E]
                }
            } else if me {
                &[N, Ev, Ct, T]
            } else {
                &[N, S, T, E]
            }
        }
        (c, me) if c.name().starts_with("fmi3Set") && !c.name().contains("FMUState") && !is_clock(c) => {
            if me {
                &[I, N, Ev, Ct]
            } else {
                &[I, N, S]
            }
        }
        // FMU states, clocks, Scheduled Execution: every state but Fatal.
        (_, false) => &[I, N, S, T, E],
        (_, true) => &[I, N, Ev, Ct, T],
    }
}

pub fn is_clock(c: Call) -> bool {
    let n = c.name();
    n.contains("Clock") || n.contains("Interval") || n.contains("Shift")
}
