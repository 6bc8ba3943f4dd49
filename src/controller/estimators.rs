//! Measurement-side signal processing (SPEC.md section 3): encoder quantisation, backward
//! and dirty derivatives, and the second-order reference prefilter.

use serde::{Deserialize, Serialize};

/// The angle an encoder with `cpr` counts per revolution reports: q round(x / q) with
/// q = 2 pi / cpr, rounding half to even; `cpr = 0` is an ideal sensor.
pub fn quantize(x: f64, cpr: u32) -> f64 {
    if cpr == 0 {
        return x;
    }
    let q = std::f64::consts::TAU / f64::from(cpr);
    q * (x / q).round_ties_even()
}

/// Backward-Euler discretisation of s / (tau s + 1):
/// y[k] = (tau y[k-1] + x[k] - x[k-1]) / (tau + T), with x[-1] = y[-1] = 0.
/// `tau = 0` is the plain backward difference.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct DirtyDerivative {
    x_prev: f64,
    y_prev: f64,
}

impl DirtyDerivative {
    /// The output for sample `x` without committing it.
    pub fn peek(&self, x: f64, tau: f64, t: f64) -> f64 {
        (tau * self.y_prev + x - self.x_prev) / (tau + t)
    }

    /// Commits sample `x` whose output was `y`.
    pub fn commit(&mut self, x: f64, y: f64) {
        self.x_prev = x;
        self.y_prev = y;
    }
}

/// Two derivative stages in series: (x', x'') from x.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct DoubleDerivative {
    first: DirtyDerivative,
    second: DirtyDerivative,
}

impl DoubleDerivative {
    /// (x', x'') for sample `x` without committing it.
    pub fn peek(&self, x: f64, tau: f64, t: f64) -> (f64, f64) {
        let d = self.first.peek(x, tau, t);
        (d, self.second.peek(d, tau, t))
    }

    /// Commits sample `x` with the outputs `peek` gave.
    pub fn commit(&mut self, x: f64, d: (f64, f64)) {
        self.first.commit(x, d.0);
        self.second.commit(d.0, d.1);
    }
}

/// The reference prefilter (a shared leaf module: the scenario signals use it too).
pub use crate::prefilter::Prefilter;
