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

/// The run options of a trial with parameters `p` (`trial` names the scenario and controller).
pub fn trial_options(base: &RunOptions, p: &[f64; 8]) -> RunOptions {
    let mut o = base.clone();
    o.duration = TRIAL_SECONDS;
    // After the user's --controller-set values: the trial's own take precedence.
    o.lqrvi_extra.extend(lqrvi_values(base.preset.kt(), p));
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

/// The cost of parameters `p` (FAILED if the co-simulation fails).
pub fn trial(archives: &Archives, base: &RunOptions, p: &[f64; 8]) -> f64 {
    match run_one(archives, &trial_options(base, p), ScenarioId::A, Controller::LqRvi, |_| {}) {
        Ok(r) => {
            let j = cost(&r.trace);
            if j.is_finite() {
                j
            } else {
                FAILED
            }
        }
        Err(_) => FAILED,
    }
}
