//! One FMU instance: the model, its lifecycle state, time, and logger.

use std::ffi::CString;

use super::ffi::Fmi2Status;
use super::lifecycle::LifeState;
use super::logging::Logger;
use crate::fmu::model::{FmuModel, ModelEnv, ModelError, ModelLog, Severity};

/// Marks a live instance; cleared on free so a stale handle is refused, not trusted.
pub(crate) const INSTANCE_MAGIC: u64 = 0x5654_4f4c_2d46_4d55; // "VTOL-FMU"

/// Which interface an instance runs (fmi2Instantiate's fmuType).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    /// Co-Simulation: the FMU integrates itself (fmi2DoStep).
    CoSimulation,
    /// Model Exchange: the master integrates the continuous states.
    ModelExchange,
}

/// Everything behind an fmi2Component.
pub struct Instance<M: FmuModel> {
    pub(crate) magic: u64,
    pub(crate) logger: Logger,
    /// The GUID of this binary's modelDescription, computed once at instantiation (FMU
    /// states carry it, and it is checked on every restore).
    pub(crate) guid: String,
    pub(crate) env: ModelEnv,
    /// Lifecycle state.
    pub state: LifeState,
    /// The interface fmi2Instantiate asked for.
    pub interface: Interface,
    /// The model with its parameters, inputs and state.
    pub model: M,
    /// The current communication point.
    pub time: f64,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) last_successful_time: f64,
    pub(crate) terminate_requested: bool,
    /// Keeps the strings returned by fmi2GetString alive until the next call.
    pub(crate) strings: Vec<CString>,
    /// Reused message buffer for the model (no allocation when nothing is logged).
    pub(crate) log: ModelLog,
}

impl<M: FmuModel> Instance<M> {
    /// A new instance with every start value.
    pub(crate) fn new(logger: Logger, env: ModelEnv, guid: String, interface: Interface) -> Self {
        let model = M::new(&env);
        Instance {
            magic: INSTANCE_MAGIC,
            logger,
            guid,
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

    /// fmi2Reset: back to Instantiated with every start value (FMI 2.0 section 2.1.6).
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
    pub(crate) fn flush_model_log(&mut self) -> Fmi2Status {
        if self.log.messages.is_empty() {
            return Fmi2Status::Ok;
        }
        self.flush_messages()
    }

    #[cold]
    fn flush_messages(&mut self) -> Fmi2Status {
        let mut status = Fmi2Status::Ok;
        for (warning, msg) in self.log.messages.drain(..) {
            if warning {
                status = Fmi2Status::Warning;
                self.logger.log(Fmi2Status::Warning, &msg);
            } else {
                self.logger.log(Fmi2Status::Ok, &msg);
            }
        }
        status
    }

    /// Logs a model failure, moves to the state its severity implies, returns the status.
    pub(crate) fn fail(&mut self, call: &str, err: ModelError) -> Fmi2Status {
        self.flush_model_log();
        let (status, state) = match err.severity {
            Severity::Discard => (Fmi2Status::Discard, LifeState::StepFailed),
            Severity::Error => (Fmi2Status::Error, LifeState::Error),
            Severity::Fatal => (Fmi2Status::Fatal, LifeState::Fatal),
        };
        self.state = state;
        self.logger.log(status, &format!("{call}: {}", err.message));
        status
    }
}
