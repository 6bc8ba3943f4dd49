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

/// The largest entry of [[A, B], [0, 0]] h whose exponential is taken. A physical arm is
/// below 1e4 at any step a master takes; far beyond, the result is meaningless in f64, and
/// from about 1e86 nalgebra's matrix exponential (0.35) never returns (found by the
/// fmi_value_access fuzz target with K = 6e250), so such a step is refused instead.
pub const MAX_ENTRY: f64 = 1e12;

impl Zoh {
    /// exp([[A, B], [0, 0]] h) of the linear model in physical coordinates; Err when a
    /// parameter puts an entry of the matrix beyond [`MAX_ENTRY`] (or makes one not finite).
    pub fn new(c: &Coefficients, h: f64) -> Result<Self, String> {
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
        let mh = m * h;
        let largest = mh.iter().fold(0.0f64, |a, x| if x.abs() > a || x.is_nan() { x.abs() } else { a });
        if largest.is_nan() || largest > MAX_ENTRY {
            return Err(format!(
                "the exact zero-order hold of a step of {h} s is out of reach: an entry of A h is {largest:e} \
                 (at most {MAX_ENTRY:e}); K, J, B, Kt, Rm or Lm is far outside any arm's range"
            ));
        }
        let e = mh.exp();
        Ok(Zoh { ad: e.fixed_view::<3, 3>(0, 0).into_owned(), bd: e.fixed_view::<3, 2>(0, 3).into_owned() })
    }

    /// Advances `z` by one step with `v` and `tau_d` held.
    pub fn step(&self, z: &mut [f64; 3], v: f64, tau_d: f64) {
        let x = self.ad * SVector::<f64, 3>::from(*z) + self.bd * SVector::<f64, 2>::new(v, tau_d);
        *z = [x[0], x[1], x[2]];
    }
}

#[cfg(test)]
mod tests {
    use crate::arm::MotorArm;
    use crate::plant::{AeroPendulum, PlantParams};

    #[test]
    fn a_far_out_parameter_is_refused_at_the_step_not_hung_on() {
        // K = 6e250 made nalgebra's exp run for minutes (the fuzz target's input).
        let mut p =
            AeroPendulum::new(PlantParams { arm: MotorArm { k: 6e250, ..MotorArm::TABLE1 }, ..Default::default() });
        p.initialize().expect("the parameters are each > 0 and finite");
        let e = p.step(1e-6).expect_err("refused");
        assert!(e.contains("out of reach") && e.contains("K, J, B"), "{e}");
        // A physical arm at the longest step a master might take is far inside the bound.
        let mut q = AeroPendulum::new(PlantParams { arm: MotorArm::TABLE1, ..Default::default() });
        q.initialize().expect("defaults");
        q.step(1.0).expect("a 1 s step of the Table 1 arm");
    }
}
