//! The experiments A-F of SPEC.md section 4 as signals of time, free of any FMI type.

mod fmu;

use serde::{Deserialize, Serialize};

use crate::arm::GRAVITY;
use crate::prefilter::Prefilter;

/// The scenario C noise (golden/noise_C.csv, copied verbatim so the FMU is self-contained;
/// a test checks the copy against the golden file): value i holds on [i, i + 1) s.
const NOISE_C_CSV: &str = include_str!("noise_C.csv");

/// Hold time of one noise value, s.
pub const NOISE_HOLD: f64 = 1.0;

/// Number of values in the noise file.
const NOISE_LEN: usize = 60;

/// The noise sequence (rad), parsed once into a fixed array: immutable data shared by all
/// instances, with no heap allocation that a dlclose could strand.
pub fn noise_c() -> &'static [f64] {
    static NOISE: std::sync::OnceLock<[f64; NOISE_LEN]> = std::sync::OnceLock::new();
    NOISE.get_or_init(|| {
        let mut out = [0.0; NOISE_LEN];
        let values = NOISE_C_CSV
            .lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with("i,"))
            .filter_map(|l| l.split(',').nth(2).and_then(|v| v.trim().parse().ok()));
        for (slot, v) in out.iter_mut().zip(values) {
            *slot = v;
        }
        out
    })
}

crate::fmi_enum! {
    /// Which experiment.
    pub enum ScenarioId: "Scenario" {
        /// +60 deg step.
        #[default]
        A = "A": "+60 deg step",
        /// A with 0.15 kg added at the arm (a plant parameter, see `added_mass`).
        B = "B": "A; set the plant's m_p = 0.15 kg (added mass)",
        /// A with held Gaussian noise on e.
        C = "C": "A with held Gaussian noise on e (golden noise_C)",
        /// A with +1 V / -1 V actuator pulses at 20 s and 40 s.
        D = "D": "A with +1 V at 20 s and -1 V at 40 s for 0.1 s on u_dist",
        /// A with the payload torque from 30 s.
        E = "E": "A with the payload torque -m_p g l_p sin(theta_ref) from 30 s",
        /// +60 deg, then +30 deg more at 30 s.
        F = "F": "+60 deg, then +30 deg more at 30 s",
    }
}

impl ScenarioId {
    /// The letter (the item name).
    pub fn letter(self) -> &'static str {
        self.name()
    }

    /// From a letter (case-insensitive).
    pub fn from_letter(s: &str) -> Option<ScenarioId> {
        ScenarioId::ALL.iter().copied().find(|id| id.letter().eq_ignore_ascii_case(s))
    }

    /// One line saying what the experiment is.
    pub fn what(self) -> &'static str {
        match self {
            ScenarioId::A => "+60 deg step",
            ScenarioId::B => "+60 deg step with 0.15 kg added at the arm",
            ScenarioId::C => "+60 deg step with held white noise on e (SNR 20 dB)",
            ScenarioId::D => "+60 deg step, +1 V at 20 s and -1 V at 40 s for 0.1 s",
            ScenarioId::E => "+60 deg step, payload torque from 30 s",
            ScenarioId::F => "+60 deg step, +30 deg more at 30 s",
        }
    }
}

/// What the metrics need to know of an event: a reference step or a disturbance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Event {
    /// The reference jumps at `t` from `from` to `to` (rad).
    Step {
        /// Time, s.
        t: f64,
        /// Reference before, rad.
        from: f64,
        /// Reference after, rad.
        to: f64,
    },
    /// A disturbance starts at `t`.
    Disturbance {
        /// Time, s.
        t: f64,
    },
}

impl Event {
    /// When it happens.
    pub fn time(&self) -> f64 {
        match *self {
            Event::Step { t, .. } | Event::Disturbance { t } => t,
        }
    }
}

/// A scenario with its settings (SPEC.md section 4 by default).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    /// Which experiment.
    pub id: ScenarioId,
    /// First step, rad (60 deg).
    pub step: f64,
    /// Second step of F, rad (30 deg more).
    pub step2: f64,
    /// Time of F's second step, s.
    pub t_step2: f64,
    /// D's pulse amplitude, V.
    pub pulse: f64,
    /// D's pulse width, s.
    pub pulse_width: f64,
    /// D's pulse times, s.
    pub t_pulses: [f64; 2],
    /// Added mass for B and the payload of E, kg.
    pub m_p: f64,
    /// Lever arm, m.
    pub l_p: f64,
    /// Start of E's payload torque, s.
    pub t_payload: f64,
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario::new(ScenarioId::A)
    }
}

/// "At or after" an event time, with the tolerance of accumulated time (crate::time).
fn at_or_after(t: f64, event: f64) -> bool {
    t >= event - crate::time::time_tolerance(event)
}

impl Scenario {
    /// The experiment `id` with the settings of SPEC.md section 4.
    pub fn new(id: ScenarioId) -> Self {
        Scenario {
            id,
            step: 60f64.to_radians(),
            step2: 30f64.to_radians(),
            t_step2: 30.0,
            pulse: 1.0,
            pulse_width: 0.1,
            t_pulses: [20.0, 40.0],
            m_p: 0.15,
            l_p: 0.10,
            t_payload: 30.0,
        }
    }

    /// Reference angle at `t` (0 before t = 0), rad.
    pub fn reference(&self, t: f64) -> f64 {
        if !at_or_after(t, 0.0) {
            0.0
        } else if self.id == ScenarioId::F && at_or_after(t, self.t_step2) {
            self.step + self.step2
        } else {
            self.step
        }
    }

    /// Actuator disturbance at `t` (D), V.
    pub fn u_dist(&self, t: f64) -> f64 {
        if self.id != ScenarioId::D {
            return 0.0;
        }
        let [t1, t2] = self.t_pulses;
        let within = |t0: f64| at_or_after(t, t0) && !at_or_after(t, t0 + self.pulse_width);
        if within(t1) {
            self.pulse
        } else if within(t2) {
            -self.pulse
        } else {
            0.0
        }
    }

    /// Payload torque at `t` (E): -m_p g l_p sin(theta_ref), N m.
    pub fn tau_d(&self, t: f64) -> f64 {
        if self.id == ScenarioId::E && at_or_after(t, self.t_payload) {
            -self.m_p * GRAVITY * self.l_p * self.reference(t).sin()
        } else {
            0.0
        }
    }

    /// Noise on e at `t` (C), rad, from the golden sequence (0 past its end).
    pub fn noise(&self, t: f64) -> f64 {
        if self.id != ScenarioId::C || !at_or_after(t, 0.0) {
            return 0.0;
        }
        let i = ((t + crate::time::time_tolerance(t)) / NOISE_HOLD).floor() as usize;
        noise_c().get(i).copied().unwrap_or(0.0)
    }

    /// Mass added at the arm for the whole run (B), kg.
    pub fn added_mass(&self) -> f64 {
        if self.id == ScenarioId::B {
            self.m_p
        } else {
            0.0
        }
    }

    /// Every instant at which an output changes, in time order (Model Exchange's time
    /// events): the step, F's second step, D's pulse edges, E's payload, C's noise updates.
    pub fn change_times(&self) -> Vec<f64> {
        let mut t = vec![0.0];
        match self.id {
            ScenarioId::F => t.push(self.t_step2),
            ScenarioId::D => {
                for p in self.t_pulses {
                    t.extend([p, p + self.pulse_width]);
                }
            }
            ScenarioId::E => t.push(self.t_payload),
            ScenarioId::C => t.extend((1..=noise_c().len()).map(|k| k as f64 * NOISE_HOLD)),
            _ => {}
        }
        t.sort_by(f64::total_cmp);
        t
    }

    /// The first change strictly after `t` (beyond the time tolerance), if any.
    pub fn next_change(&self, t: f64) -> Option<f64> {
        self.change_times().into_iter().find(|&c| !at_or_after(t, c))
    }

    /// The events that segment the metrics, in time order.
    pub fn events(&self) -> Vec<Event> {
        let mut ev = vec![Event::Step { t: 0.0, from: 0.0, to: self.step }];
        match self.id {
            ScenarioId::D => {
                ev.extend(self.t_pulses.iter().map(|&t| Event::Disturbance { t }));
            }
            ScenarioId::E => ev.push(Event::Disturbance { t: self.t_payload }),
            ScenarioId::F => ev.push(Event::Step { t: self.t_step2, from: self.step, to: self.step + self.step2 }),
            _ => {}
        }
        ev
    }
}

/// The scenario as a co-simulation signal source, with an optional reference prefilter
/// (w^2/(s+w)^2, w = 1/prefilter_tau) that smooths the steps and supplies their derivatives.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct ScenarioSignals {
    /// The experiment.
    pub scenario: Scenario,
    /// Prefilter time constant, s (0 = raw steps with zero derivatives).
    pub prefilter_tau: f64,
    time: f64,
    filter: Option<Prefilter>,
    /// Model Exchange: the outputs frozen at the last event (they change only in Event Mode).
    frozen: Option<SignalValues>,
}

/// The outputs at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct SignalValues {
    /// Reference, rad.
    pub theta_ref: f64,
    /// Reference rate, rad/s.
    pub theta_ref_dot: f64,
    /// Reference acceleration, rad/s^2.
    pub theta_ref_ddot: f64,
    /// Actuator disturbance, V.
    pub u_dist: f64,
    /// Disturbance torque, N m.
    pub tau_d: f64,
    /// Noise on e, rad.
    pub e_noise: f64,
}

impl ScenarioSignals {
    /// Starts at `t0` with the prefilter at rest.
    pub fn initialize(&mut self, t0: f64) -> Result<(), String> {
        if self.prefilter_tau.is_nan() || self.prefilter_tau < 0.0 {
            return Err(format!("parameter prefilter_tau = {} must be >= 0", self.prefilter_tau));
        }
        self.time = t0;
        self.filter = (self.prefilter_tau > 0.0).then(|| Prefilter::new(self.prefilter_tau, 0.0));
        Ok(())
    }

    /// The signals at the current time (under Model Exchange: as of the last event).
    pub fn values(&self) -> SignalValues {
        if let Some(v) = self.frozen {
            return v;
        }
        let t = self.time;
        let s = &self.scenario;
        let r = s.reference(t);
        let at_rest = (self.prefilter_tau > 0.0).then(|| Prefilter::new(self.prefilter_tau, 0.0));
        let (theta_ref, theta_ref_dot, theta_ref_ddot) = match self.filter.or(at_rest) {
            Some(f) => f.output(r),
            None => (r, 0.0, 0.0),
        };
        SignalValues {
            theta_ref,
            theta_ref_dot,
            theta_ref_ddot,
            u_dist: s.u_dist(t),
            tau_d: s.tau_d(t),
            e_noise: s.noise(t),
        }
    }

    /// Model Exchange: the time the master set (the outputs stay frozen until an event).
    pub fn set_exchange_time(&mut self, t: f64) {
        self.time = t;
    }

    /// Model Exchange's event update at the current time: the outputs there, and the next
    /// change. The prefilter would need continuous states, which a fixed-size Model Exchange
    /// interface cannot add by parameter: it is refused there.
    pub fn exchange_event(&mut self) -> Result<Option<f64>, String> {
        if self.prefilter_tau > 0.0 {
            return Err(format!(
                "prefilter_tau = {} needs continuous states, which ScenarioSignals does not have under Model \
                 Exchange: use prefilter_tau = 0 (raw steps) or Co-Simulation",
                self.prefilter_tau
            ));
        }
        self.frozen = None;
        self.frozen = Some(self.values());
        Ok(self.scenario.next_change(self.time))
    }

    /// Advances to `t + h`; the prefilter holds the reference at `t` over the step.
    pub fn step(&mut self, t: f64, h: f64) {
        if let Some(f) = &mut self.filter {
            f.advance_by(self.scenario.reference(t), h);
        }
        self.time = t + h;
    }
}
