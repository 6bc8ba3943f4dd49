//! The LQI and LQ-RVI trackers (SPEC.md sections 1, 3 and 6), free of any FMI type.

pub mod delay;
pub mod estimators;
mod fmu;
pub mod law;
pub mod params;
pub mod riccati;
pub mod sampling;

use serde::{Deserialize, Serialize};

use delay::DelayLine;
use estimators::{quantize, DoubleDerivative};
use law::{LawInputs, LawState, TickOutput};
use params::{ControllerParams, GainSource, MeasuredDerivative, ReferenceDerivative};
use riccati::design;
use sampling::SampleClock;

/// The controller's inputs at the current communication point.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct ControllerInputs {
    /// Reference angle, rad.
    pub theta_ref: f64,
    /// Measured angle, rad.
    pub theta: f64,
    /// Measured rate, rad/s (used when the measured-derivative source is `inputs`).
    pub thetadot: f64,
    /// Measured acceleration, rad/s^2 (idem).
    pub thetaddot: f64,
    /// Noise added to the error (scenario C), rad.
    pub e_noise: f64,
    /// Reference rate, rad/s (used when the reference-derivative source is `inputs`).
    pub theta_ref_dot: f64,
    /// Reference acceleration, rad/s^2 (idem).
    pub theta_ref_ddot: f64,
}

/// One tick's result together with the estimator samples it commits.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Pending {
    out: TickOutput,
    theta_m: f64,
    meas_d: (f64, f64),
    ref_d: (f64, f64),
}

/// The sampled LQI / LQ-RVI tracker (SPEC.md section 6): before [`LqRviController::initialize`]
/// its outputs show the tick at t0 computed from the current inputs (initialisation mode,
/// where a master resolves the initial loop); `initialize` commits that tick; afterwards a
/// step over (t, t + h] commits one tick per instant in it from the inputs held over the
/// step, and the outputs show the last committed tick, never revised.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct LqRviController {
    /// Parameters.
    pub params: ControllerParams,
    /// Inputs, held between ticks.
    pub inputs: ControllerInputs,
    gains: [f64; 4],
    riccati_residual: f64,
    law_state: LawState,
    measured: DoubleDerivative,
    reference: DoubleDerivative,
    /// Only its past since the last parameter change matters: state files from before the
    /// sensor delay existed read as no past.
    #[serde(default)]
    delayed: DelayLine,
    clock: SampleClock,
    held: TickOutput,
    initialized: bool,
    /// Model Exchange: the time the master last set (fmi2SetTime).
    pub exchange_time: f64,
}

impl LqRviController {
    /// A controller with the given parameters, not yet initialised.
    pub fn new(params: ControllerParams) -> Self {
        LqRviController { params, ..Default::default() }
    }

    /// The gains the law uses (designed or explicit), or the reason there are none.
    pub fn compute_gains(&self) -> Result<([f64; 4], f64), String> {
        match self.params.gain_source {
            GainSource::Explicit => Ok((self.params.explicit_k, 0.0)),
            GainSource::Riccati => {
                design(&self.params.design, &self.params.weights).map(|d| (d.k, d.relative_residual))
            }
        }
    }

    /// Checks the parameters, designs the gains, starts the sample clock at `start_time` and
    /// commits the tick at `start_time` from the inputs set so far.
    pub fn initialize(&mut self, start_time: f64) -> Result<(), String> {
        self.params.validate()?;
        let (gains, residual) = self.compute_gains()?;
        self.gains = gains;
        self.riccati_residual = residual;
        self.law_state = LawState::default();
        self.measured = DoubleDerivative::default();
        self.reference = DoubleDerivative::default();
        self.delayed.clear();
        self.clock = SampleClock::new(start_time, self.params.law.t);
        self.held = TickOutput::default();
        self.initialized = true;
        self.commit_tick();
        Ok(())
    }

    /// The gains in use ([NaN; 4] before initialisation if the design fails).
    pub fn gains(&self) -> [f64; 4] {
        if self.initialized {
            self.gains
        } else {
            self.compute_gains().map(|g| g.0).unwrap_or([f64::NAN; 4])
        }
    }

    /// Relative residual of the Riccati solution (0 for explicit gains).
    pub fn riccati_residual(&self) -> f64 {
        if self.initialized {
            self.riccati_residual
        } else {
            self.compute_gains().map(|g| g.1).unwrap_or(f64::NAN)
        }
    }

    /// Replaces the inputs; they are used by the next tick.
    pub fn set_inputs(&mut self, inputs: ControllerInputs) {
        self.inputs = inputs;
    }

    /// Mutable access to the inputs.
    pub fn inputs_mut(&mut self) -> &mut ControllerInputs {
        &mut self.inputs
    }

    fn compute_pending(&self) -> Pending {
        let p = &self.params;
        let t = p.law.t;
        let [theta, thetadot, thetaddot] = self.delayed.peek(self.measurement(), p.delay());
        let cpr = u32::try_from(p.encoder_cpr).unwrap_or(0);
        let theta_m = quantize(theta, cpr);
        let meas_d = match p.measured_derivative {
            MeasuredDerivative::Inputs => (thetadot, thetaddot),
            MeasuredDerivative::Backward => self.measured.peek(theta_m, 0.0, t),
            MeasuredDerivative::Dirty => self.measured.peek(theta_m, p.tau, t),
        };
        let r = self.inputs.theta_ref;
        let ref_d = match p.reference_derivative {
            ReferenceDerivative::Backward => self.reference.peek(r, 0.0, t),
            ReferenceDerivative::Dirty => self.reference.peek(r, p.tau_r, t),
            ReferenceDerivative::Inputs => (self.inputs.theta_ref_dot, self.inputs.theta_ref_ddot),
        };
        let x = LawInputs {
            r,
            theta: theta_m,
            thetadot: meas_d.0,
            thetaddot: meas_d.1,
            noise: self.inputs.e_noise,
            r_dot: ref_d.0,
            r_ddot: ref_d.1,
        };
        let out = law::tick(&p.law, &self.gains(), &self.law_state, &x);
        Pending { out, theta_m, meas_d, ref_d }
    }

    /// This tick's measurement inputs (theta, thetadot, thetaddot), before the sensor delay.
    #[inline]
    fn measurement(&self) -> [f64; 3] {
        [self.inputs.theta, self.inputs.thetadot, self.inputs.thetaddot]
    }

    /// What the outputs show: before initialisation, the tick at t0 from the current inputs
    /// (nothing is cached, parameters may still change); after it, the last committed tick.
    pub fn output(&self) -> TickOutput {
        if self.initialized {
            self.held
        } else {
            self.compute_pending().out
        }
    }

    /// One value of what the outputs show, without copying the whole tick.
    #[inline]
    pub fn with_output(&self, f: impl Fn(&TickOutput) -> f64) -> f64 {
        if self.initialized {
            f(&self.held)
        } else {
            f(&self.compute_pending().out)
        }
    }

    /// Commits the tick at the next instant from the inputs held and moves the clock on.
    fn commit_tick(&mut self) {
        let p = self.compute_pending();
        self.law_state = p.out.state;
        self.measured.commit(p.theta_m, p.meas_d);
        self.reference.commit(self.inputs.theta_ref, p.ref_d);
        self.delayed.commit(self.measurement(), self.params.delay());
        self.held = p.out;
        self.clock.advance();
    }

    /// Advances from `t` to `t + h` with the inputs held: one tick per sample instant in
    /// (t, t + h], so any step size is handled exactly and u is held between instants.
    pub fn step(&mut self, t: f64, h: f64) {
        while self.clock.due_by(t + h) {
            self.commit_tick();
        }
    }

    /// Model Exchange's event update at time `t`: commits the tick of every instant due by `t`
    /// from the inputs set now (the master set them in Event Mode, so u answers them at once:
    /// the zero-delay sampled loop); returns the next instant, the next time event.
    pub fn event_at(&mut self, t: f64) -> f64 {
        while self.initialized && self.clock.due_by(t) {
            self.commit_tick();
        }
        self.clock.upcoming()
    }

    /// Whether the next sample instant lies in a step that ends at `end` (the sample clock's
    /// rule, so a model that steps the controller agrees with it about the instants).
    pub fn tick_due_by(&self, end: f64) -> bool {
        self.clock.due_by(end)
    }

    /// The next sample instant not yet committed (t0 + k T, computed from k).
    pub fn next_instant(&self) -> f64 {
        self.clock.upcoming()
    }

    /// Number of ticks committed so far.
    pub fn ticks(&self) -> u64 {
        self.clock.ticks()
    }
}
