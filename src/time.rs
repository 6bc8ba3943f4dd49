//! When two times are the same instant: the one rule the FMI step layer and the controller's
//! sample clock share, so that they never disagree about a master's communication points.

/// Tolerance for comparing a master's communication points with instants computed exactly.
///
/// Masters accumulate time by repeated addition (`t += h`, as FMI 2.0's example master in
/// section 4.2.5 and fmpy's `simulate_ssp` do), so each step adds up to half an ulp of `t` of
/// drift, always in the same direction for a fixed h: about 1.1e-16 |t| per step. A tolerance
/// of 1e-9 |t| (1e-9 s near 0) covers about 9e6 accumulated steps at any magnitude of t
/// (from 86400 s: 88 us, against 7.3 us of drift after 1e6 steps of 2 ms), while staying far
/// below any step a master takes in practice.
#[inline]
pub fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}
