//! LQ design of the four-state augmented system (SPEC.md sections 1-2, Eq. 14-18): the
//! continuous algebraic Riccati equation A^T P + P A - P B R^-1 B^T P + Q = 0, solved in
//! Rust with nalgebra.
//!
//! nalgebra has no ordered Schur form, so the stabilising solution comes from the matrix
//! sign function of the Hamiltonian (Roberts' method, with determinant scaling), then a few
//! Newton-Kleinman steps (each a Lyapunov equation solved through its Kronecker form) bring
//! the relative residual down to rounding level.

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// The augmented state matrices.
pub type Mat4 = SMatrix<f64, 4, 4>;
/// The augmented input vector.
pub type Vec4 = SVector<f64, 4>;

/// The model the design assumes: the motor-arm parameters the plant uses too.
pub type DesignModel = crate::arm::MotorArm;

impl DesignModel {
    /// (A, B) of x = [theta, thetadot, thetaddot, eps] (Eq. 14), or an error naming the
    /// parameter that makes them undefined.
    pub fn augmented(&self) -> Result<(Mat4, Vec4), String> {
        for (name, v) in [("J", self.j), ("Lm", self.lm)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("design parameter {name} = {v} must be > 0"));
            }
        }
        let a1 = self.b / self.j + self.rm / self.lm;
        let a2 = self.k / self.j + self.b * self.rm / (self.j * self.lm);
        let a3 = self.k * self.rm / (self.j * self.lm);
        let b = self.kt / (self.j * self.lm);
        #[rustfmt::skip]
        let a = Mat4::new(
            0.0, 1.0, 0.0, 0.0,
            0.0, 0.0, 1.0, 0.0,
            -a3, -a2, -a1, 0.0,
            -1.0, 0.0, 0.0, 0.0,
        );
        Ok((a, Vec4::new(0.0, 0.0, b, 0.0)))
    }
}

/// The LQ weights: Q = diag(q) and R.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Weights {
    /// Diagonal of Q: [q_th, q_thd, q_thdd, q_eps].
    pub q: [f64; 4],
    /// Input weight R.
    pub r: f64,
}

impl Weights {
    /// The published weights (Section 4): Q = diag(65.82, 8.66, 2.15, 50.74), R = 1.14.
    pub const PUBLISHED: Weights = Weights { q: [65.82, 8.66, 2.15, 50.74], r: 1.14 };
}

/// A designed gain with the quality of its Riccati solution.
#[derive(Debug, Clone, PartialEq)]
pub struct LqDesign {
    /// K = R^-1 B^T P, for u = -K x.
    pub k: [f64; 4],
    /// The stabilising solution P.
    pub p: Mat4,
    /// ||A^T P + P A - P B R^-1 B^T P + Q||_F divided by the sum of the terms' norms.
    pub relative_residual: f64,
    /// Largest real part of the closed-loop eigenvalues (negative: stable).
    pub max_closed_loop_real: f64,
}

const Q_NAMES: [&str; 4] = ["q_th", "q_thd", "q_thdd", "q_eps"];

/// Solves the LQ design, or says which parameter makes it impossible.
pub fn design(model: &DesignModel, w: &Weights) -> Result<LqDesign, String> {
    for (name, q) in Q_NAMES.iter().zip(w.q) {
        if !q.is_finite() || q < 0.0 {
            return Err(format!("{name} = {q}: Q must be positive semi-definite (every q >= 0)"));
        }
    }
    if !w.r.is_finite() || w.r <= 0.0 {
        return Err(format!("R = {}: the input weight must be > 0", w.r));
    }
    let (a, b) = model.augmented()?;
    if b[2] == 0.0 || !b[2].is_finite() {
        return Err(format!(
            "Kt = {}: the design model has no input (b = Kt/(J Lm) = {}), so it cannot be stabilised",
            model.kt, b[2]
        ));
    }
    if w.q[3] == 0.0 {
        return Err("q_eps = 0: the integral state is not penalised, so its marginal mode (s = 0) is \
             undetectable and the Riccati equation has no stabilising solution"
            .into());
    }
    let q = Mat4::from_diagonal(&Vec4::from(w.q));
    let g = b * b.transpose() / w.r;
    let mut p = sign_function_solution(&a, &g, &q)?;
    for _ in 0..4 {
        p = newton_kleinman_step(&a, &b, w.r, &q, &p)?;
    }
    let k_row = b.transpose() * p / w.r;
    let k = [k_row[0], k_row[1], k_row[2], k_row[3]];
    if !k.iter().chain(p.iter()).all(|x| x.is_finite()) {
        return Err(format!(
            "the Riccati solution is not finite for Q = diag({:?}), R = {}: the weights are too far apart",
            w.q, w.r
        ));
    }
    let acl = a - b * k_row;
    // A bounded Schur iteration: an unbounded one never returns on a matrix it cannot reduce.
    let schur = nalgebra::linalg::Schur::try_new(acl, f64::EPSILON, 10_000)
        .ok_or("the closed-loop eigenvalues did not converge (ill-conditioned weights)")?;
    let max_re = schur.complex_eigenvalues().iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    if max_re.is_nan() || max_re >= 0.0 {
        return Err(format!(
            "the design model (Kt, J, B, K, Rm, Lm) with these weights has no stabilising LQ gain \
             (closed-loop eigenvalue with real part {max_re:e})"
        ));
    }
    let res = a.transpose() * p + p * a - p * g * p + q;
    let scale = (a.transpose() * p).norm() + (p * a).norm() + (p * g * p).norm() + q.norm();
    Ok(LqDesign { k, p, relative_residual: res.norm() / scale, max_closed_loop_real: max_re })
}

/// The stabilising solution from sign(H), H = [[A, -G], [-Q, -A^T]].
fn sign_function_solution(a: &Mat4, g: &Mat4, q: &Mat4) -> Result<Mat4, String> {
    let mut z = SMatrix::<f64, 8, 8>::zeros();
    z.fixed_view_mut::<4, 4>(0, 0).copy_from(a);
    z.fixed_view_mut::<4, 4>(0, 4).copy_from(&(-g));
    z.fixed_view_mut::<4, 4>(4, 0).copy_from(&(-q));
    z.fixed_view_mut::<4, 4>(4, 4).copy_from(&(-a.transpose()));
    for _ in 0..100 {
        let inv = z.try_inverse().ok_or(
            "the Hamiltonian has an eigenvalue on the imaginary axis: no stabilising solution \
             (check that the design model is stabilisable and Q detects its unstable modes)",
        )?;
        let c = z.determinant().abs().powf(1.0 / 8.0);
        let next = (z / c + inv * c) * 0.5;
        if !next.iter().all(|x| x.is_finite()) {
            return Err("the Riccati iteration overflowed: the weights or the model are too far apart".into());
        }
        let change = (next - z).norm() / next.norm();
        z = next;
        if change < 1e-14 {
            break;
        }
    }
    // [I; P] spans the stable subspace, the null space of sign(H) + I:
    // [W12; W22 + I] P = -[W11 + I; W21], solved in the least-squares sense.
    let i4 = Mat4::identity();
    let mut lhs = SMatrix::<f64, 8, 4>::zeros();
    lhs.fixed_view_mut::<4, 4>(0, 0).copy_from(&z.fixed_view::<4, 4>(0, 4));
    lhs.fixed_view_mut::<4, 4>(4, 0).copy_from(&(z.fixed_view::<4, 4>(4, 4) + i4));
    let mut rhs = SMatrix::<f64, 8, 4>::zeros();
    rhs.fixed_view_mut::<4, 4>(0, 0).copy_from(&(-(z.fixed_view::<4, 4>(0, 0) + i4)));
    rhs.fixed_view_mut::<4, 4>(4, 0).copy_from(&(-z.fixed_view::<4, 4>(4, 0)));
    // Bounded iterations: nalgebra's unbounded SVD never returns on a matrix it cannot reduce.
    let svd = lhs.try_svd(true, true, f64::EPSILON, 10_000).ok_or("the Riccati solve did not converge")?;
    let p = svd.solve(&rhs, 1e-14).map_err(|e| format!("Riccati solve failed: {e}"))?;
    Ok((p + p.transpose()) * 0.5)
}

/// One Newton-Kleinman step: solve (A - B K)^T X + X (A - B K) + Q + K^T R K = 0.
fn newton_kleinman_step(a: &Mat4, b: &Vec4, r: f64, q: &Mat4, p: &Mat4) -> Result<Mat4, String> {
    let k = b.transpose() * p / r;
    let acl = a - b * k;
    let rhs = -(q + k.transpose() * k * r);
    let x = solve_lyapunov(&acl, &rhs).ok_or("singular Lyapunov equation in the Riccati refinement")?;
    Ok((x + x.transpose()) * 0.5)
}

/// Solves M^T X + X M = C through (I (x) M^T + M^T (x) I) vec(X) = vec(C).
fn solve_lyapunov(m: &Mat4, c: &Mat4) -> Option<Mat4> {
    let mt = m.transpose();
    let mut big = SMatrix::<f64, 16, 16>::zeros();
    // vec is column-major: X[(i, j)] at index i + 4 j.
    for i in 0..4 {
        for j in 0..4 {
            let row = i + 4 * j;
            for l in 0..4 {
                // (M^T X)[(i, j)] = sum_l M^T[(i, l)] X[(l, j)]
                big[(row, l + 4 * j)] += mt[(i, l)];
                // (X M)[(i, j)] = sum_l X[(i, l)] M[(l, j)]
                big[(row, i + 4 * l)] += m[(l, j)];
            }
        }
    }
    let rhs = SVector::<f64, 16>::from_column_slice(c.as_slice());
    let v = big.lu().solve(&rhs)?;
    Some(Mat4::from_column_slice(v.as_slice()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn published_weights_with_table1_give_the_spec_gains() {
        let d = design(&DesignModel::TABLE1, &Weights::PUBLISHED).unwrap();
        let want = [2.54521808, 3.88411585, 0.22732573, -6.67148948];
        for (g, w) in d.k.iter().zip(want) {
            assert!((g - w).abs() <= 1e-7, "{:?} vs {want:?}", d.k);
        }
        assert!(d.relative_residual <= 1e-10, "residual {:e}", d.relative_residual);
        // The ARE forces |k_eps| = sqrt(q_eps / R) for this structure (SPEC.md section 2).
        assert!((d.k[3].abs() - (50.74f64 / 1.14).sqrt()).abs() < 1e-9);
        assert!(d.max_closed_loop_real < 0.0);
    }

    #[test]
    fn residual_is_small_for_other_models_and_weights() {
        let cal = DesignModel { kt: 0.20706, ..DesignModel::TABLE1 };
        for w in [
            Weights::PUBLISHED,
            Weights { q: [1.0, 1.0, 1.0, 1.0], r: 0.1 },
            Weights { q: [1e3, 0.0, 0.0, 1e2], r: 1e-2 },
        ] {
            let d = design(&cal, &w).unwrap();
            assert!(d.relative_residual <= 1e-10, "{w:?}: {:e}", d.relative_residual);
        }
    }

    #[test]
    fn impossible_designs_name_the_parameter() {
        let m = DesignModel::TABLE1;
        let err = |w: Weights, m: DesignModel| design(&m, &w).unwrap_err();
        assert!(err(Weights { q: [-1.0, 1.0, 1.0, 1.0], r: 1.0 }, m).contains("q_th"));
        assert!(err(Weights { q: [1.0, 1.0, 1.0, 1.0], r: 0.0 }, m).starts_with("R = 0"));
        assert!(err(Weights { q: [1.0, 1.0, 1.0, 1.0], r: -2.0 }, m).starts_with("R = -2"));
        assert!(err(Weights::PUBLISHED, DesignModel { kt: 0.0, ..m }).starts_with("Kt = 0"));
        assert!(err(Weights { q: [1.0, 1.0, 1.0, 0.0], r: 1.0 }, m).starts_with("q_eps = 0"));
        assert!(err(Weights::PUBLISHED, DesignModel { j: 0.0, ..m }).contains("J = 0"));
    }

    #[test]
    fn absurd_weights_fail_fast_instead_of_hanging() {
        // Found by fuzzing: q_thd = 1e270 used to send the eigenvalue iteration into a loop.
        let w = Weights { q: [65.82, 1.0565890622713307e270, 2.15, 50.74], r: 1.14 };
        let start = std::time::Instant::now();
        let r = design(&DesignModel::TABLE1, &w);
        assert!(start.elapsed() < std::time::Duration::from_secs(2));
        if let Ok(d) = r {
            assert!(d.k.iter().all(|k| k.is_finite()));
        }
    }

    #[test]
    fn lyapunov_solver_solves() {
        let m = Mat4::new(-1.0, 2.0, 0.0, 0.0, 0.0, -3.0, 1.0, 0.0, 0.5, 0.0, -2.0, 1.0, 0.0, 0.0, 0.0, -4.0);
        let c = Mat4::from_fn(|i, j| (i + 2 * j) as f64);
        let x = solve_lyapunov(&m, &c).unwrap();
        assert!((m.transpose() * x + x * m - c).norm() < 1e-12);
    }
}
