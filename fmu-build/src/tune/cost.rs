//! One tuning trial: experiment A's +60 deg step for 40 s, LQ-RVI with the trial's Q, R (gains
//! by the Riccati design, on the preset's Kt) and Ka, alpha_max, delta_max, co-simulated
//! through the packaged FMUs; its cost is Eq. 40.

use vtol_fmi::scenario::ScenarioId;

use super::space::NAMES;
use crate::run::cosim::Trace;
use crate::run::presets::Controller;
use crate::run::{run_one, Archives, RunOptions, STEP};

/// Length of a trial, s (Section 4: "maintaining its balance for 40 s").
pub const TRIAL_SECONDS: f64 = 40.0;

/// A cost for a trial whose co-simulation fails (no stabilising Riccati solution, say):
/// worse than any real trial, and finite so the simplex arithmetic stays defined.
pub const FAILED: f64 = 1e18;

/// The LQ-RVI start values of a parameter set: Riccati gains on the preset's Kt.
pub fn lqrvi_values(kt: f64, p: &[f64; 8]) -> Vec<(String, f64)> {
    let mut v = vec![("gain_source".to_string(), 1.0), ("Kt".to_string(), kt)];
    v.extend(NAMES.iter().zip(p).map(|(n, x)| (n.to_string(), *x)));
    v
}

/// What a trial costs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CostKind {
    /// Eq. 40, J_e (deg^2 s + V^2 s): the article's.
    Eq40,
    /// J_e net of the holding voltage: the integral of e^2 + (u - u_hold)^2 (deg^2 s + V^2 s),
    /// u_hold the voltage that holds the arm at the set point (`Tuning::hold`). About half of
    /// the step's J_e, and most of the smooth reference's, is u_hold^2 t, which no controller
    /// can change (issue 36.5).
    Net,
}

impl CostKind {
    /// The name reports use.
    pub fn name(self) -> &'static str {
        match self {
            CostKind::Eq40 => "J_e (Eq. 40)",
            CostKind::Net => "J_net (Eq. 40 with u - u_hold)",
        }
    }

    /// The cost of a trial's result (`hold`: the holding voltage, V, for Net).
    pub fn of(self, r: &crate::run::RunResult, hold: f64) -> f64 {
        match self {
            CostKind::Eq40 => cost(&r.trace),
            CostKind::Net => net_cost(&r.trace, hold),
        }
    }
}

/// What one trial runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Trial {
    /// Experiment A for 40 s (Section 4's trial), with the base options' reference (a step,
    /// or the signals' prefilter when the base sets prefilter_tau).
    A,
}

impl Trial {
    /// What a record says was run.
    pub fn label(self) -> String {
        match self {
            Trial::A => format!("experiment A, {TRIAL_SECONDS} s"),
        }
    }

    /// The scenarios and length of each run.
    pub fn runs(self) -> (&'static [ScenarioId], f64) {
        match self {
            Trial::A => (&[ScenarioId::A], TRIAL_SECONDS),
        }
    }
}

/// What one search tunes: which controller, which parameters over which ranges, which cost.
#[derive(Debug, Clone)]
pub struct Tuning {
    /// The law the trials run (the LQI ignores Ka, alpha_max, delta_max).
    pub controller: Controller,
    /// The searched parameters and the fixed ones.
    pub space: super::space::Space,
    /// The cost.
    pub cost: CostKind,
    /// The start point (evaluated first; the threshold is relative to its cost).
    pub start: [f64; 8],
    /// Points evaluated after the start, before the coarse sample (e.g. "no RVI").
    pub given: Vec<[f64; 8]>,
    /// What each trial runs.
    pub trial: Trial,
    /// The holding voltage at the trial's set point, V (for CostKind::Net).
    pub hold: f64,
}

impl Tuning {
    /// Section 4's: LQ-RVI, all eight parameters, J_e, from the article's start.
    pub fn article() -> Tuning {
        Tuning {
            controller: Controller::LqRvi,
            space: super::space::Space::article(),
            cost: CostKind::Eq40,
            start: super::space::START,
            given: vec![],
            trial: Trial::A,
            hold: 0.0,
        }
    }
}

/// The run options of a trial of `controller` with parameters `p`.
pub fn trial_options_for(base: &RunOptions, controller: Controller, p: &[f64; 8]) -> RunOptions {
    let mut o = base.clone();
    o.duration = TRIAL_SECONDS;
    // After the user's --controller-set values: the trial's own take precedence.
    let extra = if controller == Controller::LqRvi { &mut o.lqrvi_extra } else { &mut o.lqi_extra };
    extra.extend(lqrvi_values(base.preset.kt(), p));
    o
}

/// Eq. 40: J_e = integral of e^2 + u^2 over the trial, e in degrees, u in volts (the units
/// the article's J_e,min^0 of about 0.62e6 and its threshold 0.6e4 imply); the rectangle rule
/// at the 2 ms sample period, so J_e is in deg^2 s + V^2 s.
pub fn cost(trace: &Trace) -> f64 {
    let (r, th, u) = (trace.column("theta_ref"), trace.column("theta"), trace.column("u"));
    let n = r.len().min(th.len()).min(u.len()).saturating_sub(1);
    (0..n).map(|k| ((r[k] - th[k]).to_degrees().powi(2) + u[k].powi(2)) * STEP).sum()
}

/// J_e with u - `hold` for u (CostKind::Net).
pub fn net_cost(trace: &Trace, hold: f64) -> f64 {
    let (r, th, u) = (trace.column("theta_ref"), trace.column("theta"), trace.column("u"));
    let n = r.len().min(th.len()).min(u.len()).saturating_sub(1);
    (0..n).map(|k| ((r[k] - th[k]).to_degrees().powi(2) + (u[k] - hold).powi(2)) * STEP).sum()
}

/// The runs of a trial of `tuning`'s controller with parameters `p`.
pub fn trial_runs(
    archives: &Archives,
    base: &RunOptions,
    tuning: &Tuning,
    p: &[f64; 8],
) -> Result<Vec<crate::run::RunResult>, String> {
    let mut opts = trial_options_for(base, tuning.controller, p);
    let (scenarios, seconds) = tuning.trial.runs();
    opts.duration = seconds;
    scenarios.iter().map(|&id| run_one(archives, &opts, id, tuning.controller, |_| {})).collect()
}

/// The cost of a trial of `tuning`'s controller with parameters `p` (FAILED if the
/// co-simulation fails): the mean over the trial's runs.
pub fn trial_for(archives: &Archives, base: &RunOptions, tuning: &Tuning, p: &[f64; 8]) -> f64 {
    match trial_runs(archives, base, tuning, p) {
        Ok(runs) => {
            let j = runs.iter().map(|r| tuning.cost.of(r, tuning.hold)).sum::<f64>() / runs.len().max(1) as f64;
            if j.is_finite() {
                j
            } else {
                FAILED
            }
        }
        Err(_) => FAILED,
    }
}

/// The smallest braking term counted as braking, rad (about 0.006 deg): Eq. 37 adds Ka brk
/// to the error e, so what acts is Ka brk, not brk (with Ka = 0 nothing brakes, whatever brk
/// is); the prefilter's rate and acceleration decay without ever reaching 0, so brk stays
/// nonzero, if ever smaller, long after a move has ended.
pub const BRAKING: f64 = 1e-4;
