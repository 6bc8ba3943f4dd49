//! What an instance is besides its standard's handle, state machine and logger: the model,
//! the experiment's times and the model's queued messages, with the lifecycle steps both
//! standards take the same way (set up, initialise, step, terminate, reset, save and
//! restore). Each front end keeps its state machine and maps the results to its statuses.

use std::ffi::CString;

use super::experiment;
use super::model::{EventUpdate, FmuModel, ModelEnv, ModelError, ModelLog, Severity};
use super::real_slots::RealSlots;
use super::state_bytes::Snapshot;
use super::variables::Phase;

/// The model of one instance with its times.
pub struct Run<M: FmuModel> {
    /// The model with its parameters, inputs and state.
    pub model: M,
    /// Where it runs (what instantiation was told); reset makes the model again from it.
    pub env: ModelEnv,
    /// The current time (communication point, or the time Model Exchange was given).
    pub time: f64,
    /// The experiment's start time.
    pub start_time: f64,
    /// Its stop time, if defined.
    pub stop_time: Option<f64>,
    /// The end of the last successful step.
    pub last_successful_time: f64,
    /// A failed step asked the master to stop.
    pub terminate_requested: bool,
    /// Keeps the strings returned by GetString alive until the next call.
    pub strings: Vec<CString>,
    /// Reused message buffer for the model (no allocation when nothing is logged).
    pub log: ModelLog,
    /// The Real variables laid out for the per-step gets and sets.
    pub reals: RealSlots<M>,
}

impl<M: FmuModel> Run<M> {
    /// A model with every start value.
    pub fn new(env: ModelEnv) -> Self {
        Run {
            model: M::new(&env),
            env,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            last_successful_time: 0.0,
            terminate_requested: false,
            strings: Vec::new(),
            log: ModelLog::default(),
            reals: RealSlots::new(),
        }
    }

    /// The setters' per-step path of both standards: copies the C arrays' values in if every
    /// one is a plain field settable in `phase` and in range (true), else changes nothing
    /// (false: null arrays, no values, or anything `RealSlots::set_fields_if_accepted` does not
    /// take), and the caller takes the full path. It calls no model code, so nothing in it
    /// can panic (it runs outside `catch_unwind`, after `boundary::admitted`).
    ///
    /// # Safety
    /// Non-null `vr` and `values` point to `nvr` elements each.
    #[inline(always)]
    pub unsafe fn set_fields_from_c(&mut self, vr: *const u32, nvr: usize, values: *const f64, phase: Phase) -> bool {
        if nvr == 0 || vr.is_null() || values.is_null() {
            return false;
        }
        // SAFETY: non-null, with nvr elements each (this function's contract).
        let (vrs, vals) = unsafe { (std::slice::from_raw_parts(vr, nvr), std::slice::from_raw_parts(values, nvr)) };
        self.reals.set_fields_if_accepted(&mut self.model, vrs, vals, phase)
    }

    /// Back to every start value (fmi2Reset, fmi3Reset).
    pub fn reset(&mut self) {
        // The new model is made first and the old one dropped by the assignment, which
        // releases what it holds (a serial port); M::new opens nothing, so they never overlap.
        self.model = M::new(&self.env);
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.last_successful_time = 0.0;
        self.terminate_requested = false;
        self.strings.clear();
    }

    /// The experiment's times (fmi2SetupExperiment, fmi3EnterInitializationMode).
    pub fn set_experiment(&mut self, start: f64, stop_defined: bool, stop: f64) -> Result<(), String> {
        self.stop_time = experiment::stop_time(start, stop_defined, stop)?;
        self.start_time = start;
        self.time = start;
        self.model.set_start_time(start);
        Ok(())
    }

    /// ExitInitializationMode: the model checks its parameters and sets its initial state; a
    /// failure is at least an Error (the master cannot retry it). Model Exchange then starts
    /// at the start time.
    pub fn initialize(&mut self, model_exchange: bool) -> Result<(), ModelError> {
        let result = self.model.initialize(self.start_time, &mut self.log);
        if let Err(mut e) = result {
            if e.severity == Severity::Discard {
                e.severity = Severity::Error;
            }
            return Err(e);
        }
        if model_exchange {
            let ex = M::capabilities().exchange().map_err(ModelError::error)?;
            (ex.start)(&mut self.model);
            (ex.set_time)(&mut self.model, self.start_time);
        }
        self.time = self.start_time;
        self.last_successful_time = self.start_time;
        Ok(())
    }

    /// One communication step from `t` to `t + h`. Err: the arguments are refused and nothing
    /// ran; Ok(Err): the model failed and asks to terminate.
    #[inline]
    pub fn step(&mut self, t: f64, h: f64) -> Result<Result<(), ModelError>, String> {
        experiment::check_step(self.time, self.stop_time, t, h)?;
        Ok(match self.model.do_step(t, h, &mut self.log) {
            Ok(()) => {
                self.time = t + h;
                self.last_successful_time = self.time;
                Ok(())
            }
            Err(e) => {
                self.terminate_requested = true;
                Err(e)
            }
        })
    }

    /// An event iteration (fmi2NewDiscreteStates, fmi3UpdateDiscreteStates).
    pub fn event_update(&mut self) -> Result<EventUpdate, ModelError> {
        let ex = M::capabilities().exchange().map_err(ModelError::error)?;
        (ex.event_update)(&mut self.model, &mut self.log)
    }

    /// Terminate: the model releases what it holds.
    pub fn terminate(&mut self) {
        self.model.terminate(&mut self.log);
    }

    /// Hands the model's queued messages to `emit` (is_warning, message) and says whether one
    /// was a warning.
    #[inline]
    pub fn drain_log(&mut self, mut emit: impl FnMut(bool, &str)) -> bool {
        let mut warned = false;
        for (warning, msg) in self.log.messages.drain(..) {
            warned |= warning;
            emit(warning, &msg);
        }
        warned
    }

    /// The state bytes of this run, for the model `guid` in the front end's lifecycle `code`.
    pub fn save(&self, guid: &str, code: u8) -> Result<Vec<u8>, String> {
        Snapshot::new(
            guid,
            code,
            self.time,
            self.start_time,
            self.stop_time,
            self.last_successful_time,
            self.terminate_requested,
            (state_fns::<M>()?.save)(&self.model)?,
        )
        .encode()
    }

    /// Restores the model and times of a decoded snapshot; on error nothing changes.
    pub fn restore(&mut self, snap: &Snapshot) -> Result<(), String> {
        (state_fns::<M>()?.restore)(&mut self.model, &snap.model)?;
        self.time = snap.time;
        self.start_time = snap.start_time;
        self.stop_time = snap.stop_time;
        self.last_successful_time = snap.last_successful_time;
        self.terminate_requested = snap.terminate_requested;
        Ok(())
    }
}

/// The model's FMU-state functions, or the error a state call on a model without them gets.
fn state_fns<M: FmuModel>() -> Result<crate::fmu::model::StateFns<M>, String> {
    M::capabilities().state.ok_or_else(|| format!("{} cannot save or restore its state", M::info().identifier))
}
