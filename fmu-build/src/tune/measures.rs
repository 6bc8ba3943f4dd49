//! What one run of a design measures besides the cost it was tuned for (issue 36.5): J_e of
//! Eq. 40 split into its error and input parts (so that any input weight rho gives
//! J = J_err + rho J_u), J_e net of the holding voltage, IAE and ITAE, the saturation, and how
//! much the RVI terms acted (issue 36.2).

use serde_json::{json, Value};

use crate::run::cosim::Trace;
use crate::run::{RunResult, STEP};

/// The smallest |Ka brk| counted as braking, rad (see `cost::BRAKING`).
pub use super::cost::BRAKING;

/// The measures of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measures {
    /// Eq. 40's J_e = J_err + J_u, deg^2 s + V^2 s.
    pub j_e: f64,
    /// The integral of e^2, e in deg: deg^2 s.
    pub j_err: f64,
    /// The integral of u^2: V^2 s.
    pub j_u: f64,
    /// J_e with u - u_hold for u (u_hold the holding voltage at the set point): what a
    /// controller can change, deg^2 s + V^2 s.
    pub j_net: f64,
    /// The integral of |e|, deg s.
    pub iae: f64,
    /// The integral of t |e|, deg s^2.
    pub itae: f64,
    /// Largest |u|, V.
    pub u_peak: f64,
    /// Share of the samples at the output limit, %.
    pub saturated_pct: f64,
    /// Share of the samples with the integral modulated (m < 0.99), %.
    pub m_pct: f64,
    /// Time with m < 0.99, s.
    pub m_seconds: f64,
    /// Smallest m.
    pub m_min: f64,
    /// Share of the samples braking (|Ka brk| >= BRAKING), %.
    pub brk_pct: f64,
    /// Largest |Ka brk|, rad/s.
    pub ka_brk_peak: f64,
    /// Share of the samples on which the integral held still while the error was not 0 (the
    /// clamping anti-windup acting), %.
    pub held_pct: f64,
}

impl Measures {
    /// The measures of `trace` (every sample but the last, as Eq. 40's rectangle rule), with the
    /// holding voltage `hold` and the braking gain `ka`.
    pub fn of(trace: &Trace, hold: f64, ka: f64, u_max: f64) -> Measures {
        let col = |n: &str| trace.column(n);
        let (t, r, th, u) = (col("t"), col("theta_ref"), col("theta"), col("u"));
        let n = r.len().min(th.len()).min(u.len()).min(t.len()).saturating_sub(1);
        let (m, brk, eps, e_col) = (col("m"), col("brk"), col("eps"), col("e"));
        let mut x = Measures { m_min: 1.0, ..Default::default() };
        let (mut sat, mut modulated, mut braking, mut held) = (0usize, 0usize, 0usize, 0usize);
        for k in 0..n {
            let e = (r[k] - th[k]).to_degrees();
            x.j_err += e * e * STEP;
            x.j_u += u[k] * u[k] * STEP;
            x.j_net += (e * e + (u[k] - hold).powi(2)) * STEP;
            x.iae += e.abs() * STEP;
            x.itae += t[k] * e.abs() * STEP;
            x.u_peak = x.u_peak.max(u[k].abs());
            sat += usize::from(u[k].abs() >= u_max * (1.0 - 1e-9));
            if let Some(&mk) = m.get(k) {
                modulated += usize::from(mk < 0.99);
                x.m_min = x.m_min.min(mk);
            }
            if k > 0 && k < eps.len() && k < e_col.len() {
                held += usize::from(eps[k] == eps[k - 1] && e_col[k] != 0.0);
            }
            if let Some(&b) = brk.get(k) {
                braking += usize::from((ka * b).abs() >= BRAKING);
                x.ka_brk_peak = x.ka_brk_peak.max((ka * b).abs());
            }
        }
        x.j_e = x.j_err + x.j_u;
        let pct = |c: usize| if n == 0 { 0.0 } else { 100.0 * c as f64 / n as f64 };
        x.saturated_pct = pct(sat);
        x.m_pct = pct(modulated);
        x.m_seconds = modulated as f64 * STEP;
        x.brk_pct = pct(braking);
        x.held_pct = pct(held);
        x
    }

    /// The measures of a run, with its metrics beside them, as study.json records them.
    pub fn json(&self, r: &RunResult) -> Value {
        json!({
            "J_e": self.j_e, "J_err": self.j_err, "J_u": self.j_u, "J_net": self.j_net,
            "IAE": self.iae, "ITAE": self.itae,
            "E_ss": r.metrics.e_ss, "OS": r.metrics.os, "t_s": r.metrics.t_s, "U_ms": r.metrics.u_ms,
            "u_peak": self.u_peak, "saturated_pct": self.saturated_pct,
            "m_below_0_99_pct": self.m_pct, "m_below_0_99_s": self.m_seconds, "m_min": self.m_min,
            "brk_pct": self.brk_pct, "ka_brk_peak": self.ka_brk_peak, "integral_held_pct": self.held_pct,
        })
    }
}

impl Default for Measures {
    fn default() -> Self {
        Measures {
            j_e: 0.0,
            j_err: 0.0,
            j_u: 0.0,
            j_net: 0.0,
            iae: 0.0,
            itae: 0.0,
            u_peak: 0.0,
            saturated_pct: 0.0,
            m_pct: 0.0,
            m_seconds: 0.0,
            m_min: 1.0,
            brk_pct: 0.0,
            ka_brk_peak: 0.0,
            held_pct: 0.0,
        }
    }
}
