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
    /// Settling and overshoot: J_so = t_s + OS / 6 deg (s; 6 deg of overshoot weighs as 1 s of
    /// settling), with t_s the 2 % settling time of the trial's step, or the trial's length
    /// plus the final error in degrees when it never settles.
    SettleOvershoot,
}

impl CostKind {
    /// The name reports use.
    pub fn name(self) -> &'static str {
        match self {
            CostKind::Eq40 => "J_e (Eq. 40)",
            CostKind::SettleOvershoot => "J_so (settling + overshoot)",
        }
    }

    /// The cost of a trial's result.
    pub fn of(self, r: &crate::run::RunResult) -> f64 {
        match self {
            CostKind::Eq40 => cost(&r.trace),
            CostKind::SettleOvershoot => {
                let os = r.metrics.os.unwrap_or(0.0);
                let ts = r.metrics.t_s.unwrap_or_else(|| {
                    let (th, re) = (r.trace.column("theta"), r.trace.column("theta_ref"));
                    let last = th.len().min(re.len()).saturating_sub(1);
                    let e = th.get(last).zip(re.get(last)).map_or(0.0, |(t, r)| (r - t).to_degrees().abs());
                    TRIAL_SECONDS + e
                });
                ts + os / 6.0
            }
        }
    }
}

/// What one trial runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Trial {
    /// Experiment A for 40 s (Section 4's trial), with the base options' reference (a step,
    /// or the signals' prefilter when the base sets prefilter_tau).
    A,
    /// A to F, each for the experiments' 60 s (D's last pulse is at 40 s), each on its own
    /// run; the cost is the mean of the six, so each weighs 1/6 (issue 25.1).
    Suite,
}

impl Trial {
    /// What a record says was run.
    pub fn label(self) -> String {
        match self {
            Trial::A => format!("experiment A, {TRIAL_SECONDS} s"),
            Trial::Suite => {
                format!("experiments A to F, {} s each, the cost the mean of the six", crate::run::DURATION)
            }
        }
    }

    /// The scenarios and length of each run.
    pub fn runs(self) -> (&'static [ScenarioId], f64) {
        match self {
            Trial::A => (&[ScenarioId::A], TRIAL_SECONDS),
            Trial::Suite => (ScenarioId::ALL, crate::run::DURATION),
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

/// The runs of a trial of `tuning`'s controller with parameters `p`.
fn trial_runs(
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
            let j = runs.iter().map(|r| tuning.cost.of(r)).sum::<f64>() / runs.len().max(1) as f64;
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

/// How often the RVI terms acted in a trial of `tuning` with `p`: the fractions of the
/// samples of all its runs with the braking term acting (|Ka brk| >= `BRAKING`, Ka = p[5])
/// and with the integral modulated (m < 0.99).
pub fn activity(archives: &Archives, base: &RunOptions, tuning: &Tuning, p: &[f64; 8]) -> Result<(f64, f64), String> {
    let runs = trial_runs(archives, base, tuning, p)?;
    let ka = p[5];
    let (mut n, mut braking, mut modulated) = (0usize, 0usize, 0usize);
    for r in &runs {
        let (brk, m) = (r.trace.column("brk"), r.trace.column("m"));
        n += brk.len();
        braking += brk.iter().filter(|b| (ka * **b).abs() >= BRAKING).count();
        modulated += m.iter().filter(|m| **m < 0.99).count();
    }
    let frac = |k: usize| if n == 0 { 0.0 } else { k as f64 / n as f64 };
    Ok((frac(braking), frac(modulated)))
}
