//! Exact zero-order-hold discretisation of the linear plant (SPEC.md section 2).

use nalgebra::{SMatrix, SVector};

use super::dynamics::Coefficients;

/// z[k+1] = ad z[k] + bd [V, tau_d] over one step.
#[derive(Debug, Clone, PartialEq)]
pub struct Zoh {
    /// State transition.
    pub ad: SMatrix<f64, 3, 3>,
    /// Input matrix for [V, tau_d].
    pub bd: SMatrix<f64, 3, 2>,
}

impl Zoh {
    /// exp([[A, B], [0, 0]] h) of the linear model in physical coordinates.
    pub fn new(c: &Coefficients, h: f64) -> Self {
        let mut m = SMatrix::<f64, 5, 5>::zeros();
        // theta' = omega
        m[(0, 1)] = 1.0;
        // omega' = (Kt I - B omega - K theta + tau_d) / J
        m[(1, 0)] = -c.arm.k / c.arm.j;
        m[(1, 1)] = -c.arm.b / c.arm.j;
        m[(1, 2)] = c.arm.kt / c.arm.j;
        m[(1, 4)] = 1.0 / c.arm.j;
        // I' = (V - Rm I) / Lm
        m[(2, 2)] = -c.arm.rm / c.arm.lm;
        m[(2, 3)] = 1.0 / c.arm.lm;
        let e = (m * h).exp();
        Zoh { ad: e.fixed_view::<3, 3>(0, 0).into_owned(), bd: e.fixed_view::<3, 2>(0, 3).into_owned() }
    }

    /// Advances `z` by one step with `v` and `tau_d` held.
    pub fn step(&self, z: &mut [f64; 3], v: f64, tau_d: f64) {
        let x = self.ad * SVector::<f64, 3>::from(*z) + self.bd * SVector::<f64, 2>::new(v, tau_d);
        *z = [x[0], x[1], x[2]];
    }
}
