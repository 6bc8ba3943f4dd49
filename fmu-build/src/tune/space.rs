//! The tuned parameters of Section 4, their ranges, the article's start point, and the map to
//! the unit box the optimiser searches.

/// Names of the tuned parameters, as LqRviController calls them.
pub const NAMES: [&str; 8] = ["q_th", "q_thd", "q_thdd", "q_eps", "R", "Ka", "alpha_max", "delta_max"];

/// Section 4's start: Q = diag(1, 1, 1, 1), R = 0.1, Ka = 1, alpha_max = 1, delta_max = 0.1.
pub const START: [f64; 8] = [1.0, 1.0, 1.0, 1.0, 0.1, 1.0, 1.0, 0.1];

/// Section 4's ranges: q and R in 0..100 (0 itself is excluded: q_eps = 0 or R = 0 has no
/// stabilising Riccati solution, so the lower end is 1e-3, searched on a log scale), and
/// Ka, alpha_max, delta_max in 0..10 (linear).
pub const LOG_LO: f64 = -3.0;
/// Upper end of the log range of q and R (10^2 = 100).
pub const LOG_HI: f64 = 2.0;
/// Upper end of Ka, alpha_max and delta_max.
pub const RVI_HI: f64 = 10.0;

/// Parameters from a point of the unit box (clamped into it).
pub fn from_unit(x: &[f64]) -> [f64; 8] {
    let mut p = [0.0; 8];
    for (i, v) in p.iter_mut().enumerate() {
        let u = x.get(i).copied().unwrap_or(0.0).clamp(0.0, 1.0);
        *v = if i < 5 { 10f64.powf(LOG_LO + u * (LOG_HI - LOG_LO)) } else { u * RVI_HI };
    }
    p
}

/// The point of the unit box for parameters.
pub fn to_unit(p: &[f64; 8]) -> Vec<f64> {
    p.iter()
        .enumerate()
        .map(|(i, &v)| {
            let u = if i < 5 { (v.max(1e-300).log10() - LOG_LO) / (LOG_HI - LOG_LO) } else { v / RVI_HI };
            u.clamp(0.0, 1.0)
        })
        .collect()
}

/// The `k`-th point of the 8-dimensional Halton sequence: a deterministic, evenly spread
/// coarse sample of the box (no random seed to record).
pub fn halton(k: usize) -> Vec<f64> {
    const PRIMES: [usize; 8] = [2, 3, 5, 7, 11, 13, 17, 19];
    PRIMES
        .iter()
        .map(|&b| {
            let (mut f, mut r, mut i) = (1.0, 0.0, k + 1);
            while i > 0 {
                f /= b as f64;
                r += f * (i % b) as f64;
                i /= b;
            }
            r
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_unit_map_round_trips_and_stays_in_range() {
        let back = from_unit(&to_unit(&START));
        for (a, b) in back.iter().zip(START) {
            assert!((a - b).abs() <= 1e-12 * b.max(1.0), "{a} vs {b}");
        }
        let lo = from_unit(&[0.0; 8]);
        let hi = from_unit(&[1.0; 8]);
        assert!((lo[0] - 1e-3).abs() < 1e-15 && (hi[4] - 100.0).abs() < 1e-9 && hi[7] == 10.0 && lo[5] == 0.0);
        assert!(from_unit(&[2.0; 8])[0] <= 100.0 + 1e-9);
    }

    #[test]
    fn halton_points_fill_the_box() {
        let pts: Vec<Vec<f64>> = (0..64).map(halton).collect();
        assert!(pts.iter().flatten().all(|v| (0.0..1.0).contains(v)));
        for d in 0..8 {
            let below = pts.iter().filter(|p| p[d] < 0.5).count();
            assert!((24..=40).contains(&below), "dimension {d}: {below} of 64 below 0.5");
        }
    }
}
