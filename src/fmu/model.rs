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

/// A co-simulation model behind the export layer (FMI 2.0 and FMI 3.0); what more it can do
/// (Model Exchange, an exact Jacobian, FMU states) its `capabilities` say.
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

    /// What the model can do beyond Co-Simulation, stated once and without a default:
    /// `Capabilities::co_simulation()` and, each requiring its trait (so a model that claims
    /// Model Exchange without its derivatives does not compile), `.with_model_exchange()`,
    /// `.with_jacobian()`, `.with_state()`. modelDescription.xml's attributes, ModelInfo and
    /// the calls the front ends accept all follow from it.
    fn capabilities() -> Capabilities<Self>;
}

/// Model Exchange (FMI 2.0 section 3, FMI 3.0 section 3): every function a master calls, none
/// defaulted. A sampled model without continuous states says so with `no_continuous_states!()`.
pub trait ModelExchange: FmuModel {
    /// The continuous states' variable names, in the order of x (each has a variable declared
    /// `.derivative(state, ..)` for its derivative); empty for a sampled model.
    fn continuous_states() -> &'static [&'static str];

    /// The number of event indicators.
    fn number_of_event_indicators() -> usize;

    /// Called after `initialize` when the instance runs Model Exchange.
    fn start_model_exchange(&mut self);

    /// The independent variable's value (fmi2SetTime, fmi3SetTime).
    fn set_time(&mut self, t: f64);

    /// x, in the order of `continuous_states`.
    fn get_continuous_states(&self, x: &mut [f64]);

    /// Sets x.
    fn set_continuous_states(&mut self, x: &[f64]);

    /// dx/dt at the current time, states and inputs.
    fn get_derivatives(&self, dx: &mut [f64]);

    /// The event indicators (a sign change is a state event).
    fn get_event_indicators(&self, z: &mut [f64]);

    /// The nominal magnitudes of x.
    fn get_nominals(&self, nominals: &mut [f64]);

    /// An event iteration at the current time (fmi2NewDiscreteStates, fmi3UpdateDiscreteStates).
    fn event_update(&mut self, log: &mut ModelLog) -> Result<EventUpdate, ModelError>;
}

/// The exact Jacobian (providesDirectionalDerivative, FMI 2.0 section 2.1.9, FMI 3.0 section 2.2.11).
pub trait ExactJacobian: ModelExchange {
    /// The partial derivative d unknown / d known, both value references, at the current
    /// time, states and inputs; None: not a pair the model provides (the call then fails
    /// naming it).
    fn partial_derivative(&self, unknown: usize, known: usize) -> Option<f64>;
}

/// FMU states (canGetAndSetFMUstate, canSerializeFMUstate).
pub trait SavedState: FmuModel {
    /// The model's state as plain bytes, for fmi2GetFMUstate and fmi2SerializeFMUstate.
    fn save_state(&self) -> Result<Vec<u8>, String>;

    /// Restores a state written by `save_state`.
    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), String>;
}

/// A model's Model Exchange functions, for the code generic over every model (the front ends,
/// the run, the XML writers) that cannot name the trait.
pub struct Exchange<M> {
    /// `ModelExchange::continuous_states`.
    pub continuous_states: &'static [&'static str],
    /// `ModelExchange::number_of_event_indicators`.
    pub number_of_event_indicators: usize,
    /// `ModelExchange::start_model_exchange`.
    pub start: fn(&mut M),
    /// `ModelExchange::set_time`.
    pub set_time: fn(&mut M, f64),
    /// `ModelExchange::get_continuous_states`.
    pub get_continuous_states: fn(&M, &mut [f64]),
    /// `ModelExchange::set_continuous_states`.
    pub set_continuous_states: fn(&mut M, &[f64]),
    /// `ModelExchange::get_derivatives`.
    pub get_derivatives: fn(&M, &mut [f64]),
    /// `ModelExchange::get_event_indicators`.
    pub get_event_indicators: fn(&M, &mut [f64]),
    /// `ModelExchange::get_nominals`.
    pub get_nominals: fn(&M, &mut [f64]),
    /// `ModelExchange::event_update`.
    pub event_update: fn(&mut M, &mut ModelLog) -> Result<EventUpdate, ModelError>,
}

/// A model's FMU-state functions (`SavedState`).
pub struct StateFns<M> {
    /// `SavedState::save_state`.
    pub save: fn(&M) -> Result<Vec<u8>, String>,
    /// `SavedState::restore_state`.
    pub restore: fn(&mut M, &[u8]) -> Result<(), String>,
}

// Tables of function pointers: copied whatever M is (a derive would ask M: Copy).
impl<M> Clone for Exchange<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for Exchange<M> {}
impl<M> Clone for StateFns<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for StateFns<M> {}

/// `ExactJacobian::partial_derivative` of a model: d unknown / d known by value references.
pub type Partial<M> = fn(&M, usize, usize) -> Option<f64>;

/// What a model can do beyond Co-Simulation (`FmuModel::capabilities`).
///
/// A model that claims Model Exchange without implementing it does not compile (E0277: the
/// trait bound `ModelExchange` is not satisfied):
///
/// ```compile_fail,E0277
/// use vtol_fmi::fmu::{Capabilities, FmuModel, ModelEnv, ModelError, ModelInfo, ModelLog, Variable};
///
/// struct Claims;
/// static INFO: ModelInfo = ModelInfo {
///     identifier: "Claims",
///     description: "",
///     interface_date: "",
///     default_experiment: (0.0, 1.0, 0.1),
///     units: &[],
///     enumerations: &[],
///     documentation: "",
/// };
/// impl FmuModel for Claims {
///     fn info() -> &'static ModelInfo { &INFO }
///     fn variables() -> &'static [Variable<Self>] { &[] }
///     fn new(_: &ModelEnv) -> Self { Claims }
///     fn initialize(&mut self, _: f64, _: &mut ModelLog) -> Result<(), ModelError> { Ok(()) }
///     fn do_step(&mut self, _: f64, _: f64, _: &mut ModelLog) -> Result<(), ModelError> { Ok(()) }
///     fn capabilities() -> Capabilities<Self> {
///         Capabilities::co_simulation().with_model_exchange()
///     }
/// }
/// ```
///
/// The same model claiming only Co-Simulation compiles:
///
/// ```
/// use vtol_fmi::fmu::{Capabilities, FmuModel, ModelEnv, ModelError, ModelInfo, ModelLog, Variable};
///
/// struct Claims;
/// static INFO: ModelInfo = ModelInfo {
///     identifier: "Claims",
///     description: "",
///     interface_date: "",
///     default_experiment: (0.0, 1.0, 0.1),
///     units: &[],
///     enumerations: &[],
///     documentation: "",
/// };
/// impl FmuModel for Claims {
///     fn info() -> &'static ModelInfo { &INFO }
///     fn variables() -> &'static [Variable<Self>] { &[] }
///     fn new(_: &ModelEnv) -> Self { Claims }
///     fn initialize(&mut self, _: f64, _: &mut ModelLog) -> Result<(), ModelError> { Ok(()) }
///     fn do_step(&mut self, _: f64, _: f64, _: &mut ModelLog) -> Result<(), ModelError> { Ok(()) }
///     fn capabilities() -> Capabilities<Self> {
///         Capabilities::co_simulation()
///     }
/// }
/// assert!(!Claims::capabilities().model_exchange());
/// ```
pub struct Capabilities<M> {
    /// Model Exchange, when the model implements it.
    pub exchange: Option<Exchange<M>>,
    /// The exact Jacobian's partials, when the model provides them.
    pub jacobian: Option<Partial<M>>,
    /// FMU states, when the model can save and restore them.
    pub state: Option<StateFns<M>>,
}

impl<M: FmuModel> Capabilities<M> {
    /// Co-Simulation only: no Model Exchange, no Jacobian, no FMU state.
    pub const fn co_simulation() -> Self {
        Capabilities { exchange: None, jacobian: None, state: None }
    }

    /// Whether the model also runs under Model Exchange.
    pub fn model_exchange(&self) -> bool {
        self.exchange.is_some()
    }

    /// The continuous states (none without Model Exchange).
    pub fn continuous_states(&self) -> &'static [&'static str] {
        self.exchange.as_ref().map_or(&[], |e| e.continuous_states)
    }

    /// The number of event indicators (0 without Model Exchange).
    pub fn number_of_event_indicators(&self) -> usize {
        self.exchange.as_ref().map_or(0, |e| e.number_of_event_indicators)
    }

    /// The Model Exchange functions, or the error a call on a Co-Simulation-only model gets.
    pub fn exchange(&self) -> Result<Exchange<M>, String> {
        self.exchange.ok_or_else(|| format!("{} does not run as Model Exchange", M::info().identifier))
    }

    /// Whether the exact Jacobian is provided (providesDirectionalDerivative).
    pub fn provides_directional_derivative(&self) -> bool {
        self.jacobian.is_some()
    }

    /// Whether FMU states can be got, set and serialised.
    pub fn can_get_and_set_state(&self) -> bool {
        self.state.is_some()
    }
}

impl<M: ModelExchange> Capabilities<M> {
    /// Adds Model Exchange (the model implements every function of it).
    pub fn with_model_exchange(self) -> Self {
        Capabilities {
            exchange: Some(Exchange {
                continuous_states: <M as ModelExchange>::continuous_states(),
                number_of_event_indicators: <M as ModelExchange>::number_of_event_indicators(),
                start: M::start_model_exchange,
                set_time: M::set_time,
                get_continuous_states: M::get_continuous_states,
                set_continuous_states: M::set_continuous_states,
                get_derivatives: M::get_derivatives,
                get_event_indicators: M::get_event_indicators,
                get_nominals: M::get_nominals,
                event_update: M::event_update,
            }),
            ..self
        }
    }
}

impl<M: ExactJacobian> Capabilities<M> {
    /// Adds the exact Jacobian (implies Model Exchange, whose unknowns and knowns it relates).
    pub fn with_jacobian(self) -> Self {
        Capabilities { jacobian: Some(M::partial_derivative), ..self.with_model_exchange() }
    }
}

impl<M: SavedState> Capabilities<M> {
    /// Adds FMU states.
    pub fn with_state(self) -> Self {
        Capabilities { state: Some(StateFns { save: M::save_state, restore: M::restore_state }), ..self }
    }
}

/// The Model Exchange functions of a model without continuous states and without event
/// indicators (a sampled model whose ticks are time events), stated explicitly inside its
/// `impl ModelExchange`.
#[macro_export]
macro_rules! no_continuous_states {
    () => {
        fn continuous_states() -> &'static [&'static str] {
            &[]
        }
        fn number_of_event_indicators() -> usize {
            0
        }
        fn get_continuous_states(&self, _x: &mut [f64]) {}
        fn set_continuous_states(&mut self, _x: &[f64]) {}
        fn get_derivatives(&self, _dx: &mut [f64]) {}
        fn get_event_indicators(&self, _z: &mut [f64]) {}
        fn get_nominals(&self, _nominals: &mut [f64]) {}
    };
}

/// Implements `SavedState` with postcard for a serde model (plain values only: every f64 is
/// written as its 8 IEEE bytes, so a round trip is bit-identical).
#[macro_export]
macro_rules! serde_fmu_state {
    ($model:ty) => {
        impl $crate::fmu::SavedState for $model {
            fn save_state(&self) -> Result<Vec<u8>, String> {
                $crate::postcard::to_stdvec(self).map_err(|e| e.to_string())
            }

            fn restore_state(&mut self, bytes: &[u8]) -> Result<(), String> {
                *self = $crate::postcard::from_bytes(bytes).map_err(|e| e.to_string())?;
                Ok(())
            }
        }
    };
}
