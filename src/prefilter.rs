//! The second-order reference prefilter, a leaf module the scenario signals and the
//! controller's estimators share (so neither model imports the other).

use serde::{Deserialize, Serialize};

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
