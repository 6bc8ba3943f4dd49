//! One FMI 3.0 instance: the model, its lifecycle state, time and logger.

use std::ffi::CString;

use super::ffi::Fmi3Status;
use super::lifecycle::LifeState;
use super::logging::Logger;
use crate::fmu::model::{FmuModel, ModelEnv, ModelError, ModelLog, Severity};

/// Marks a live instance; cleared on free so a stale handle is refused, not trusted.
pub(crate) const INSTANCE_MAGIC: u64 = 0x5654_4f4c_2d46_4d33; // "VTOL-FM3"

/// Which interface an instance runs (which fmi3Instantiate* made it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    /// fmi3InstantiateCoSimulation.
    CoSimulation,
    /// fmi3InstantiateModelExchange.
    ModelExchange,
}

/// Everything behind an fmi3Instance.
pub struct Instance<M: FmuModel> {
    pub(crate) magic: u64,
    pub(crate) logger: Logger,
    /// The instantiation token of this binary's modelDescription (FMU states carry it).
    pub(crate) token: String,
    pub(crate) env: ModelEnv,
    /// Lifecycle state.
    pub state: LifeState,
    /// The interface it was instantiated for.
    pub interface: Interface,
    /// The model with its parameters, inputs and state.
    pub model: M,
    /// The current time.
    pub time: f64,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) last_successful_time: f64,
    pub(crate) terminate_requested: bool,
    /// Keeps the strings returned by fmi3GetString alive until the next call.
    pub(crate) strings: Vec<CString>,
    /// Reused message buffer for the model (no allocation when nothing is logged).
    pub(crate) log: ModelLog,
}

impl<M: FmuModel> Instance<M> {
    /// A new instance with every start value.
    pub(crate) fn new(logger: Logger, env: ModelEnv, token: String, interface: Interface) -> Self {
        let model = M::new(&env);
        Instance {
            magic: INSTANCE_MAGIC,
            logger,
            token,
            env,
            state: LifeState::Instantiated,
            interface,
            model,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            last_successful_time: 0.0,
            terminate_requested: false,
            strings: Vec::new(),
            log: ModelLog::default(),
        }
    }

    /// fmi3Reset: back to Instantiated with every start value (section 2.3.1).
    pub(crate) fn reset(&mut self) {
        // The new model is made first and the old one dropped by the assignment, which
        // releases what it holds (a serial port); M::new opens nothing, so they never overlap.
        self.model = M::new(&self.env);
        self.state = LifeState::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.last_successful_time = 0.0;
        self.terminate_requested = false;
        self.strings.clear();
    }

    /// Sends the model's queued messages to the logger.
    #[inline]
    pub(crate) fn flush_model_log(&mut self) -> Fmi3Status {
        if self.log.messages.is_empty() {
            return Fmi3Status::Ok;
        }
        let mut status = Fmi3Status::Ok;
        for (warning, msg) in self.log.messages.drain(..) {
            let s = if warning { Fmi3Status::Warning } else { Fmi3Status::Ok };
            status = status.max(s);
            self.logger.log(s, &msg);
        }
        status
    }

    /// Logs a model failure, moves to the state its severity implies, returns the status.
    pub(crate) fn fail(&mut self, call: &str, err: ModelError) -> Fmi3Status {
        self.flush_model_log();
        let (status, state) = match err.severity {
            Severity::Discard => (Fmi3Status::Discard, LifeState::StepDiscarded),
            Severity::Error => (Fmi3Status::Error, LifeState::Error),
            Severity::Fatal => (Fmi3Status::Fatal, LifeState::Fatal),
        };
        self.state = state;
        self.logger.log(status, &format!("{call}: {}", err.message));
        status
    }
}
