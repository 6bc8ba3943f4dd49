//! The closed loop signals -> controller -> plant as one model, free of any FMI type: the three
//! models stepped in-process in the runner's Gauss-Seidel order (SPEC.md section 6), sample
//! instant by sample instant, with the metrics of SPEC.md section 5 accumulating as the
//! samples come (the recorder's rule: at t_k they cover t_0 .. t_(k-1), so at the stop time
//! they are the run's).
//!
//! One sample step, from the instant t to the next, t + T (the runner's Gauss-Seidel step):
//! the plant holds u(t) and the disturbances at t; signals and plant advance to t + T; the
//! controller's tick at t + T sees them there; u(t + T) is held from then on. The loop itself
//! only ever moves from instant to instant, so its samples do not depend on the master's
//! steps: a communication point between two instants shows a copy of the plant advanced
//! there from the last instant (with the sampled values held); under Model Exchange the
//! master integrates a copy between the instants, and each instant is a time event at which
//! that copy's state is set to the loop's (see `exchange_event`).

mod fmu;
mod preset;

use serde::{Deserialize, Serialize};

use crate::controller::params::GainSource;
use crate::controller::{ControllerInputs, LqRviController};
use crate::fmu::EventUpdate;
use crate::metrics::{Accumulator, Summary};
use crate::plant::{AeroPendulum, PlantInputs};
use crate::scenario::{ScenarioSignals, SignalValues};

pub use preset::{LoopScenario, Preset, CALIBRATION};

/// The inputs the loop samples in place of its signals when `scenario = external`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct ExternalInputs {
    /// Reference, rad.
    pub theta_ref: f64,
    /// Actuator disturbance, V.
    pub u_dist: f64,
    /// Disturbance torque, N m.
    pub tau_d: f64,
    /// Noise on the tracking error, rad.
    pub e_noise: f64,
}

/// The loop's own parameters: which scenario, which preset, and the values `custom` takes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LoopSettings {
    /// The experiment, or the inputs.
    pub scenario: LoopScenario,
    /// Plant strength and gains.
    pub preset: Preset,
    /// The plant's torque constant under `custom`, N m/A.
    pub kt: f64,
    /// The explicit gains under `custom`.
    pub gains: [f64; 4],
}

impl Default for LoopSettings {
    fn default() -> Self {
        let calibrated = Preset::Calibrated;
        LoopSettings {
            scenario: LoopScenario::A,
            preset: calibrated,
            kt: calibrated.kt().unwrap_or_default(),
            gains: calibrated.gains().unwrap_or_default(),
        }
    }
}

/// The closed loop of the article's experiments in one model.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct AeroPendulumLoop {
    /// Scenario, preset and the custom values.
    pub settings: LoopSettings,
    /// The inputs used when `scenario = external`.
    pub external: ExternalInputs,
    /// The signal source (its scenario settings are the loop's parameters).
    pub signals: ScenarioSignals,
    /// The LQI / LQ-RVI controller.
    pub controller: LqRviController,
    /// The plant at the last sample instant, stepped by the loop (exactly, as `fmu-build run`
    /// steps it).
    pub plant: AeroPendulum,
    /// The signals at the last sample instant: what the controller saw and the plant holds.
    sampled: SignalValues,
    /// The last sample instant, s.
    instant: f64,
    /// Co-Simulation at a communication point between two instants: the plant advanced there
    /// from the last instant.
    between: Option<AeroPendulum>,
    metrics: Accumulator,
    /// The last instant's (t, theta_ref, theta, u): a sample of the metrics once the next
    /// instant comes.
    pending: Option<[f64; 4]>,
    /// The metrics of every instant before the last.
    summary: Summary,
    initialized: bool,
    start_time: f64,
    /// Model Exchange: the plant as the master integrates it between the sample instants.
    shown: Option<AeroPendulum>,
    /// Model Exchange: the time the master set.
    exchange_time: f64,
}

impl Default for AeroPendulumLoop {
    fn default() -> Self {
        let mut controller = LqRviController::default();
        controller.params.gain_source = GainSource::Explicit;
        AeroPendulumLoop {
            settings: LoopSettings::default(),
            external: ExternalInputs::default(),
            signals: ScenarioSignals::default(),
            controller,
            plant: AeroPendulum::default(),
            sampled: SignalValues::default(),
            instant: 0.0,
            between: None,
            metrics: Accumulator::new(&[]),
            pending: None,
            summary: Summary::default(),
            initialized: false,
            start_time: 0.0,
            shown: None,
            exchange_time: 0.0,
        }
    }
}

/// Most sample instants one communication step may run (more would stall the master).
pub const MAX_INSTANTS_PER_STEP: f64 = 1e6;

impl AeroPendulumLoop {
    /// Puts the preset and the scenario into the three models: the plant's Kt, m_p and l_p,
    /// the controller's explicit gains, the signals' experiment. A value given beside a preset
    /// that fixes it is refused (it would be silently unused), naming the parameter.
    fn apply_settings(&mut self) -> Result<(), String> {
        let s = self.settings.clone();
        let start = LoopSettings::default();
        let preset = s.preset.name();
        let kt = match s.preset.kt() {
            None => s.kt,
            Some(kt) => {
                if s.kt != start.kt && s.kt != kt {
                    return Err(format!(
                        "parameter Kt = {} is not used under preset = {preset}, which sets Kt = {kt}: set preset = \
                         custom to simulate your own",
                        s.kt
                    ));
                }
                kt
            }
        };
        let gains = match s.preset.gains() {
            None => s.gains,
            Some(k) => {
                let names = ["k_th", "k_thd", "k_thdd", "k_eps"];
                let explicit = self.controller.params.gain_source == GainSource::Explicit;
                for i in 0..4 {
                    if explicit && s.gains[i] != start.gains[i] && s.gains[i] != k[i] {
                        return Err(format!(
                            "parameter {} = {} is not used under preset = {preset}, which sets {} = {}: set preset \
                             = custom to use your own gains",
                            names[i], s.gains[i], names[i], k[i]
                        ));
                    }
                }
                k
            }
        };
        self.plant.params.arm.kt = kt;
        self.controller.params.explicit_k = gains;
        if let Some(id) = s.scenario.experiment() {
            self.signals.scenario.id = id;
        }
        let scenario = &self.signals.scenario;
        self.plant.params.m_p = if s.scenario.experiment().is_some() { scenario.added_mass() } else { 0.0 };
        self.plant.params.l_p = scenario.l_p;
        Ok(())
    }

    /// The signals at the current instant: the scenario's, or the external inputs.
    fn signal_values(&self) -> SignalValues {
        if self.settings.scenario.experiment().is_some() {
            self.signals.values()
        } else {
            let x = &self.external;
            SignalValues {
                theta_ref: x.theta_ref,
                u_dist: x.u_dist,
                tau_d: x.tau_d,
                e_noise: x.e_noise,
                ..SignalValues::default()
            }
        }
    }

    /// What the controller's tick sees: the signals sampled and the plant now.
    fn controller_inputs(&self) -> ControllerInputs {
        let s = &self.sampled;
        ControllerInputs {
            theta_ref: s.theta_ref,
            theta: self.plant.theta(),
            thetadot: self.plant.thetadot(),
            thetaddot: self.plant.thetaddot(),
            e_noise: s.e_noise,
            theta_ref_dot: s.theta_ref_dot,
            theta_ref_ddot: s.theta_ref_ddot,
        }
    }

    /// What the plant holds until the next instant: u of the last tick and the disturbances
    /// sampled with it.
    fn held_inputs(&self) -> PlantInputs {
        PlantInputs { u: self.u(), u_dist: self.sampled.u_dist, tau_d: self.sampled.tau_d }
    }

    /// The control output of the last tick, V.
    fn u(&self) -> f64 {
        self.controller.with_output(|o| o.u)
    }

    /// The controller's tick, refused when it is not finite.
    fn check_u(&self) -> Result<(), String> {
        if self.u().is_finite() {
            Ok(())
        } else {
            Err("the control output is not finite; check the gains and the inputs".into())
        }
    }

    /// The sample at the current instant into the metrics, which then cover every instant
    /// before it.
    fn record(&mut self, t: f64) {
        if let Some([t, r, theta, u]) = self.pending.take() {
            self.metrics.push(t, r, theta, u);
        }
        self.pending = Some([t, self.sampled.theta_ref, self.plant.theta(), self.u()]);
    }

    /// Checks the parameters, starts the three models at `t0` in the runner's Gauss-Seidel
    /// order (signals and plant first, their values at t0 into the controller, whose tick at
    /// t0 sees them) and starts the metrics.
    pub fn initialize(&mut self, t0: f64) -> Result<(), String> {
        self.apply_settings()?;
        if self.settings.scenario.experiment().is_some() {
            self.signals.initialize(t0)?;
        }
        self.plant.initialize()?;
        self.sampled = self.signal_values();
        self.controller.inputs = self.controller_inputs();
        self.controller.initialize(t0)?;
        self.check_u()?;
        let events = match self.settings.scenario.experiment() {
            Some(_) => self.signals.scenario.events(),
            None => Vec::new(),
        };
        self.metrics = Accumulator::new(&events);
        self.pending = None;
        self.record(t0);
        self.summary = self.metrics.summary();
        self.instant = t0;
        self.between = None;
        self.start_time = t0;
        self.initialized = true;
        Ok(())
    }

    /// A copy initialised at the start time, for the outputs in initialisation mode (the
    /// values the loop starts from); None when the parameters are refused.
    fn at_start(&self) -> Option<AeroPendulumLoop> {
        let mut m = self.clone();
        m.initialize(self.start_time).ok()?;
        Some(m)
    }

    /// `f` of the loop as it stands, or, before initialisation, as it will start.
    fn view(&self, f: impl Fn(&AeroPendulumLoop) -> f64) -> f64 {
        if self.initialized {
            f(self)
        } else {
            self.at_start().map_or_else(|| f(self), |m| f(&m))
        }
    }

    /// The plant the outputs show: the master's under Model Exchange, else the loop's (between
    /// two instants, advanced to the communication point).
    fn plant_shown(&self) -> &AeroPendulum {
        self.shown.as_ref().or(self.between.as_ref()).unwrap_or(&self.plant)
    }

    /// The signals sampled at the last instant.
    pub fn sampled(&self) -> SignalValues {
        self.sampled
    }

    /// The metrics of every instant before the last (at the stop time: the run's).
    pub fn summary(&self) -> Summary {
        self.summary
    }

    /// One sample step from the last instant to the next, T later (the step the runner
    /// takes, so the same bits).
    fn sample_step(&mut self) -> Result<(), String> {
        let next = self.controller.next_instant();
        let period = self.controller.params.law.t;
        self.plant.inputs = self.held_inputs();
        if self.settings.scenario.experiment().is_some() {
            self.signals.step(self.instant, period);
        }
        self.plant.step(period)?;
        self.sampled = self.signal_values();
        self.controller.inputs = self.controller_inputs();
        self.controller.step(self.instant, period);
        self.check_u()?;
        self.record(next);
        self.instant = next;
        Ok(())
    }

    /// Runs every sample instant up to `end` (within the sample clock's tolerance); returns
    /// whether one ran.
    fn run_instants(&mut self, end: f64) -> Result<bool, String> {
        let mut ran = false;
        while self.controller.tick_due_by(end) {
            self.sample_step()?;
            ran = true;
        }
        Ok(ran)
    }

    /// Co-Simulation: advances the loop to `end`, every sample instant on the way; a point
    /// between two instants shows the plant advanced there from the last one.
    pub fn advance_to(&mut self, end: f64) -> Result<(), String> {
        if self.run_instants(end)? {
            self.summary = self.metrics.summary();
        }
        self.between = None;
        if end - self.instant > crate::time::time_tolerance(end) {
            let mut p = self.plant.clone();
            p.inputs = self.held_inputs();
            p.step(end - self.instant)?;
            self.between = Some(p);
        }
        Ok(())
    }

    /// Model Exchange starts: the master integrates a copy of the plant with the held inputs.
    pub fn start_exchange(&mut self) {
        let mut shown = self.plant.clone();
        shown.inputs = self.held_inputs();
        shown.start_exchange();
        self.shown = Some(shown);
    }

    /// Model Exchange: the time the master set.
    pub fn set_exchange_time(&mut self, t: f64) {
        self.exchange_time = t;
    }

    /// The plant the master integrates (Model Exchange's continuous states).
    pub fn exchange_plant(&mut self) -> Option<&mut AeroPendulum> {
        self.shown.as_mut()
    }

    /// Model Exchange's event update. At a sample instant (a time event) the loop takes its
    /// sample step with the plant stepped exactly, as in Co-Simulation, and the master's plant
    /// is set to that state with the new inputs (valuesOfContinuousStatesChanged): the
    /// correction is the size of the master's integration error, and the samples are the
    /// same whatever the solver. Between instants (a friction state event) the master's
    /// plant changes its friction mode, as AeroPendulum's does. The next time event is the
    /// next instant.
    pub fn exchange_event(&mut self) -> Result<EventUpdate, String> {
        let mut update = EventUpdate::default();
        if self.run_instants(self.exchange_time)? {
            self.summary = self.metrics.summary();
            let (state, inputs) = (self.plant.state(), self.held_inputs());
            if let Some(shown) = self.shown.as_mut() {
                shown.set_state(state);
                shown.inputs = inputs;
                shown.start_exchange();
            }
            update.values_of_continuous_states_changed = true;
        } else if let Some(shown) = self.shown.as_mut() {
            let (changed, again) = shown.friction_event();
            update.values_of_continuous_states_changed = changed;
            update.new_discrete_states_needed = again;
        }
        update.next_event_time = Some(self.controller.next_instant());
        Ok(update)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn started(f: impl FnOnce(&mut AeroPendulumLoop)) -> AeroPendulumLoop {
        let mut m = AeroPendulumLoop::default();
        f(&mut m);
        m.initialize(0.0).expect("initialise");
        m
    }

    /// A master's step of 3 ms (off the 2 ms grid) gives the same samples, bit for bit, at
    /// the instants it shares with a 2 ms master: the loop moves on its own grid.
    #[test]
    fn any_communication_step_gives_the_same_samples() {
        let (mut a, mut b) = (started(|_| {}), started(|_| {}));
        for k in 1..=6000 {
            a.advance_to(k as f64 * 0.002).expect("a");
            if k % 3 == 0 {
                let t = (k / 3) as f64 * 0.006;
                b.advance_to(t - 0.003).expect("b between");
                assert!(b.between.is_some());
                b.advance_to(t).expect("b");
                assert!(b.between.is_none());
                assert_eq!(a.plant.state(), b.plant.state(), "{k}");
                assert_eq!((a.u(), a.summary()), (b.u(), b.summary()), "{k}");
            }
        }
        assert!(a.plant.theta() > 0.3, "the arm rose: {}", a.plant.theta());
    }

    /// The FMU state (canGetAndSetFMUstate) holds the whole loop: restored into a new
    /// instance inside D's first pulse, between two instants, it goes on as the original.
    #[test]
    fn a_saved_state_goes_on_as_the_run_it_was_saved_from() {
        use crate::fmu::SavedState;
        let mut a = started(|m| m.settings.scenario = LoopScenario::D);
        a.advance_to(20.051).expect("to the pulse");
        let mut b = AeroPendulumLoop::default();
        b.restore_state(&a.save_state().expect("saved")).expect("restored");
        for k in 1..=500 {
            let t = 20.051 + k as f64 * 0.002;
            a.advance_to(t).expect("a");
            b.advance_to(t).expect("b");
        }
        assert_eq!((a.plant_shown().state(), a.summary()), (b.plant_shown().state(), b.summary()));
        assert_eq!(a.sampled(), b.sampled());
    }

    #[test]
    fn a_value_a_preset_fixes_is_refused_by_name() {
        let mut m = AeroPendulumLoop::default();
        m.settings.kt = 0.1;
        let e = m.initialize(0.0).unwrap_err();
        assert!(e.contains("Kt = 0.1") && e.contains("preset = custom"), "{e}");
        let mut m = AeroPendulumLoop::default();
        m.settings.gains[1] = 0.3;
        let e = m.initialize(0.0).unwrap_err();
        assert!(e.contains("k_thd = 0.3"), "{e}");
        // Under table1 the start values stand for "the preset's", and custom takes them as given.
        let m = started(|m| m.settings.preset = Preset::Table1);
        assert_eq!(m.plant.params.arm.kt, 0.029);
        let m = started(|m| {
            m.settings.preset = Preset::Custom;
            m.settings.kt = 0.1;
        });
        assert_eq!(m.plant.params.arm.kt, 0.1);
    }

    #[test]
    fn external_signals_reach_the_plant_and_the_controller() {
        let mut m = started(|m| {
            m.settings.scenario = LoopScenario::External;
            m.external.theta_ref = 0.5;
        });
        assert_eq!(m.sampled().theta_ref, 0.5);
        m.external.u_dist = 1.0;
        m.advance_to(0.002).expect("step");
        assert_eq!(m.sampled().u_dist, 1.0);
        assert_eq!(m.plant.inputs.u_dist, 0.0, "held from t0 until the next step");
        m.advance_to(0.004).expect("step");
        assert_eq!(m.plant.inputs.u_dist, 1.0);
        assert!(m.summary().os.is_none() && m.summary().e_ss > 0.0);
    }
}
