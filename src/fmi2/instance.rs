//! One FMU instance: the model, its lifecycle state, time, and logger.

use super::ffi::Fmi2Status;
use super::lifecycle::LifeState;
use super::logging::Logger;
use crate::fmu::model::{FmuModel, ModelEnv, ModelError, Severity};
use crate::fmu::run::Run;

/// Marks a live instance; cleared on free so a stale handle is refused, not trusted.
pub(crate) const INSTANCE_MAGIC: u64 = 0x5654_4f4c_2d46_4d55; // "VTOL-FMU"

/// Which interface an instance runs (one enumeration for both standards).
pub use crate::fmu::boundary::Interface;

/// Everything behind an fmi2Component.
pub struct Instance<M: FmuModel> {
    pub(crate) magic: u64,
    pub(crate) logger: Logger,
    /// The GUID of this binary's modelDescription, computed once at instantiation (FMU
    /// states carry it, and it is checked on every restore).
    pub(crate) guid: String,
    /// Lifecycle state.
    pub state: LifeState,
    /// The interface it was instantiated for.
    pub interface: Interface,
    /// The model with its times and queued messages.
    pub run: Run<M>,
}

impl<M: FmuModel> Instance<M> {
    /// A new instance with every start value.
    pub(crate) fn new(logger: Logger, env: ModelEnv, guid: String, interface: Interface) -> Self {
        Instance { magic: INSTANCE_MAGIC, logger, guid, state: LifeState::Instantiated, interface, run: Run::new(env) }
    }

    /// Reset: back to Instantiated with every start value.
    pub(crate) fn reset(&mut self) {
        self.run.reset();
        self.state = LifeState::Instantiated;
    }

    /// Sends the model's queued messages to the logger: Warning if one was a warning.
    #[inline]
    pub(crate) fn flush_model_log(&mut self) -> Fmi2Status {
        if self.run.log.messages.is_empty() {
            return Fmi2Status::Ok;
        }
        let logger = &self.logger;
        let warned = self
            .run
            .drain_log(|warning, msg| logger.log(if warning { Fmi2Status::Warning } else { Fmi2Status::Ok }, msg));
        if warned {
            Fmi2Status::Warning
        } else {
            Fmi2Status::Ok
        }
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
