//! What a model provides to the export layer. Physics and control code stay behind this
//! trait and never see a C type.

use std::path::PathBuf;

use super::variables::{EnumType, UnitDef, Variable};

/// Static facts about a model, written into modelDescription.xml.
pub struct ModelInfo {
    /// modelIdentifier: the C identifier of the binary and of the model.
    pub identifier: &'static str,
    /// One-paragraph description.
    pub description: &'static str,
    /// Date the interface was last revised; written as generationDateAndTime so that the
    /// generated XML is reproducible (it is committed and checked for drift).
    pub interface_date: &'static str,
    /// DefaultExperiment: start, stop, step size (the sample time).
    pub default_experiment: (f64, f64, f64),
    /// Units used by the variables.
    pub units: &'static [UnitDef],
    /// Enumeration types used by the variables.
    pub enumerations: &'static [EnumType],
    /// canGetAndSetFMUstate and canSerializeFMUstate.
    pub can_get_and_set_state: bool,
    /// The model's part of `documentation/index.html`: an XHTML fragment (HTML 4 elements)
    /// with the equations it implements, its use in the loop and, for hardware, its safety.
    pub documentation: &'static str,
}

impl ModelInfo {
    /// The declared Enumeration type `name`.
    pub fn enumeration(&self, name: &str) -> Option<&'static EnumType> {
        self.enumerations.iter().find(|e| e.name == name)
    }
}

/// Where the instance runs: what instantiation was told (fmi2Instantiate, fmi3Instantiate*).
#[derive(Debug, Clone, Default)]
pub struct ModelEnv {
    /// The FMU's `resources/` folder, when the master gave a usable file URI.
    pub resource_dir: Option<PathBuf>,
}

/// How bad a model failure is; maps to the Discard, Error and Fatal statuses of either standard.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    /// The step could not be completed, the instance is still consistent.
    Discard,
    /// The instance cannot go on; reset or free it.
    Error,
    /// Nothing can go on (for example hardware in an unknown state).
    Fatal,
}

/// A model failure with a message for the log.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError {
    /// How bad.
    pub severity: Severity,
    /// What happened, naming the parameter or signal involved.
    pub message: String,
}

impl ModelError {
    /// An error that ends this instance's simulation.
    pub fn error(message: impl Into<String>) -> Self {
        ModelError { severity: Severity::Error, message: message.into() }
    }

    /// A step that could not be completed.
    pub fn discard(message: impl Into<String>) -> Self {
        ModelError { severity: Severity::Discard, message: message.into() }
    }

    /// A failure after which nothing can go on.
    pub fn fatal(message: impl Into<String>) -> Self {
        ModelError { severity: Severity::Fatal, message: message.into() }
    }
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ModelError {}

/// Messages a model wants logged (warnings and events); empty costs nothing.
#[derive(Debug, Default)]
pub struct ModelLog {
    /// (is_warning, message) pairs in order.
    pub messages: Vec<(bool, String)>,
}

impl ModelLog {
    /// Records a warning (logged under logStatusWarning).
    pub fn warning(&mut self, msg: impl Into<String>) {
        self.messages.push((true, msg.into()));
    }

    /// Records an event (logged under logEvents).
    pub fn event(&mut self, msg: impl Into<String>) {
        self.messages.push((false, msg.into()));
    }
}

/// What an event update (fmi2NewDiscreteStates) reports (FMI 2.0 section 3.2.2's
/// fmi2EventInfo, in plain Rust).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EventUpdate {
    /// Another event iteration is needed at this time instant.
    pub new_discrete_states_needed: bool,
    /// The model asks the master to stop.
    pub terminate_simulation: bool,
    /// The continuous states were re-initialised (the master reads them again).
    pub values_of_continuous_states_changed: bool,
    /// The next time event, absolute time; None: none scheduled.
    pub next_event_time: Option<f64>,
}

/// A co-simulation model behind the export layer (FMI 2.0 and FMI 3.0); a model with
/// continuous states (`continuous_states` not empty) also runs under Model Exchange.
pub trait FmuModel: Sized + Send + 'static {
    /// Static facts for modelDescription.xml.
    fn info() -> &'static ModelInfo;

    /// The variables; a variable's value reference is its position in this list.
    fn variables() -> &'static [Variable<Self>];

    /// The declared variable `name`.
    fn variable(name: &str) -> Option<&'static Variable<Self>> {
        Self::variables().iter().find(|v| v.name == name)
    }

    /// A model with every start value (also what fmi2Reset / fmi3Reset return to).
    fn new(env: &ModelEnv) -> Self;

    /// fmi2SetupExperiment / fmi3EnterInitializationMode: the start time, so that the
    /// initial unknowns read in initialisation mode have their values at startTime (FMI 2.0
    /// section 4.2.4), not at t = 0.
    fn set_start_time(&mut self, _start_time: f64) {}

    /// ExitInitializationMode: check parameters, set up the initial state.
    fn initialize(&mut self, start_time: f64, log: &mut ModelLog) -> Result<(), ModelError>;

    /// Advances from `t` to `t + h` with the inputs held. Messages go to `log`.
    fn do_step(&mut self, t: f64, h: f64, log: &mut ModelLog) -> Result<(), ModelError>;

    /// Terminate: release what the model holds (ports, motors).
    fn terminate(&mut self, _log: &mut ModelLog) {}

    /// After a contained panic: make hardware safe without taking locks (motors off).
    fn emergency_stop(&mut self) {}

    /// Model Exchange: the continuous states' variable names, in the order of x (each has a
    /// variable declared `.derivative(state, ..)` for its derivative). Empty: Co-Simulation only.
    fn continuous_states() -> &'static [&'static str] {
        &[]
    }

    /// Whether the model also runs under Model Exchange: a model with continuous states, or a
    /// sampled one whose ticks are time events (override to say so).
    fn model_exchange() -> bool {
        !Self::continuous_states().is_empty()
    }

    /// Model Exchange: the number of event indicators.
    fn number_of_event_indicators() -> usize {
        0
    }

    /// Whether `partial_derivative` gives the exact Jacobian (providesDirectionalDerivative).
    fn provides_directional_derivative() -> bool {
        false
    }

    /// Model Exchange: called after `initialize` when the instance runs Model Exchange.
    fn start_model_exchange(&mut self) {}

    /// Model Exchange: the independent variable's value (fmi2SetTime).
    fn set_time(&mut self, _t: f64) {}

    /// Model Exchange: x, in the order of `continuous_states`.
    fn get_continuous_states(&self, _x: &mut [f64]) {}

    /// Model Exchange: sets x.
    fn set_continuous_states(&mut self, _x: &[f64]) {}

    /// Model Exchange: dx/dt at the current time, states and inputs.
    fn get_derivatives(&self, _dx: &mut [f64]) {}

    /// Model Exchange: the event indicators (a sign change is a state event).
    fn get_event_indicators(&self, _z: &mut [f64]) {}

    /// Model Exchange: the nominal magnitudes of x (1 where unknown).
    fn get_nominals(&self, nominals: &mut [f64]) {
        nominals.fill(1.0);
    }

    /// Model Exchange: an event iteration at the current time (fmi2NewDiscreteStates).
    fn event_update(&mut self, _log: &mut ModelLog) -> Result<EventUpdate, ModelError> {
        Ok(EventUpdate::default())
    }

    /// The partial derivative d unknown / d known, both value references, at the current
    /// time, states and inputs (fmi2GetDirectionalDerivative); None: not a pair the model
    /// provides (the call then fails naming it).
    fn partial_derivative(&self, _unknown: usize, _known: usize) -> Option<f64> {
        None
    }

    /// The model's state as plain bytes, for fmi2GetFMUstate and fmi2SerializeFMUstate.
    /// Only called when `info().can_get_and_set_state`.
    fn save_state(&self) -> Result<Vec<u8>, String> {
        Err("this model cannot save its state".into())
    }

    /// Restores a state written by `save_state`.
    fn restore_state(&mut self, _bytes: &[u8]) -> Result<(), String> {
        Err("this model cannot restore a state".into())
    }
}

/// Implements `save_state`/`restore_state` with postcard for a serde model (plain values
/// only: every f64 is written as its 8 IEEE bytes, so a round trip is bit-identical).
#[macro_export]
macro_rules! serde_fmu_state {
    () => {
        fn save_state(&self) -> Result<Vec<u8>, String> {
            $crate::postcard::to_stdvec(self).map_err(|e| e.to_string())
        }

        fn restore_state(&mut self, bytes: &[u8]) -> Result<(), String> {
            *self = $crate::postcard::from_bytes(bytes).map_err(|e| e.to_string())?;
            Ok(())
        }
    };
}
