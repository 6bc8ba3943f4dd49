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

/// The prefilter w^2 / (s + w)^2 with w = 1/tau, advanced by its exact zero-order hold: a
/// smooth reference (rf, rf', rf'') for a reference source that supplies derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Prefilter {
    w: f64,
    /// The step the matrices below are for.
    h: f64,
    /// exp([[0, 1], [-w^2, -2w]] h) and its input column, for x = [rf, rf'].
    ad: [[f64; 2]; 2],
    bd: [f64; 2],
    x: [f64; 2],
}

impl Prefilter {
    /// A prefilter with time constant `tau` for steps of `h`, at rest.
    pub fn new(tau: f64, h: f64) -> Self {
        let mut f = Prefilter { w: 1.0 / tau, h, ad: [[1.0, 0.0], [0.0, 1.0]], bd: [0.0, 0.0], x: [0.0, 0.0] };
        f.discretize(h);
        f
    }

    fn discretize(&mut self, h: f64) {
        let w = self.w;
        // Closed form of the exponential of a double pole at -w:
        // e^{-wh} [[1 + wh, h], [-w^2 h, 1 - wh]], and Bd = [1 - e^{-wh}(1 + wh), w^2 h e^{-wh}].
        let e = (-w * h).exp();
        self.ad = [[e * (1.0 + w * h), e * h], [-w * w * h * e, e * (1.0 - w * h)]];
        self.bd = [1.0 - e * (1.0 + w * h), w * w * h * e];
        self.h = h;
    }

    /// (rf, rf', rf'') at the current sample for input `r`.
    pub fn output(&self, r: f64) -> (f64, f64, f64) {
        let [rf, rfd] = self.x;
        (rf, rfd, self.w * self.w * (r - rf) - 2.0 * self.w * rfd)
    }

    /// Advances one step of the constructed length with `r` held.
    pub fn advance(&mut self, r: f64) {
        let [a, b] = self.ad;
        let x = self.x;
        self.x = [a[0] * x[0] + a[1] * x[1] + self.bd[0] * r, b[0] * x[0] + b[1] * x[1] + self.bd[1] * r];
    }

    /// Advances by `h` (any length) with `r` held.
    pub fn advance_by(&mut self, r: f64, h: f64) {
        if h.to_bits() != self.h.to_bits() {
            self.discretize(h);
        }
        self.advance(r);
    }
}
