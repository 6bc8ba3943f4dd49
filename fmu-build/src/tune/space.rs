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

/// The indices of Q and R (log scale) and of the RVI terms (linear) in NAMES.
pub const QR: [usize; 5] = [0, 1, 2, 3, 4];
/// See QR.
pub const RVI: [usize; 3] = [5, 6, 7];

/// What a search varies: some of the eight parameters, each over its range (q and R on a log
/// scale, the RVI terms linear), the others held at `fixed`. The optimiser sees the unit box
/// of the free ones.
#[derive(Debug, Clone, PartialEq)]
pub struct Space {
    /// The varied parameters (indices into NAMES), in the order of the unit box's axes.
    pub free: Vec<usize>,
    /// The values of the others (and the defaults of the free ones).
    pub fixed: [f64; 8],
    /// Upper ends of Ka, alpha_max, delta_max.
    pub rvi_hi: [f64; 3],
    /// Decades of q and R: 10^lo..10^hi (Section 4's 1e-3..100; the study's wider).
    pub log_range: (f64, f64),
}

/// The study's RVI ranges: Ka 0..20, alpha_max 0..50, delta_max 0..50, so that the article's
/// published 8.18, 36.8 and 25.6 (outside its own stated 0..10) are inside.
pub const STUDY_RVI_HI: [f64; 3] = [20.0, 50.0, 50.0];

/// The study's q range, 1e-7..1e5 with R held at Section 4's 0.1: the Riccati gains depend on
/// Q / R only (scaling both scales P and leaves K = R^-1 B^T P as it was), so R is no axis of
/// its own, and q / R spans 1e-6..1e6 where Section 4's box gave 1e-5..1e5 with a ridge of
/// equal optima along which every optimum met the box's corner.
pub const STUDY_LOG: (f64, f64) = (-7.0, 5.0);

/// The study's Q axes (R held at the start's value).
pub const Q: [usize; 4] = [0, 1, 2, 3];

impl Space {
    /// Section 4's search: all eight, RVI terms on 0..10, from the article's start.
    pub fn article() -> Space {
        Space { free: (0..8).collect(), fixed: START, rvi_hi: [RVI_HI; 3], log_range: (LOG_LO, LOG_HI) }
    }

    /// The free parameters `free` over the study's ranges, the others at `fixed`.
    pub fn study(free: &[usize], fixed: [f64; 8]) -> Space {
        Space { free: free.to_vec(), fixed, rvi_hi: STUDY_RVI_HI, log_range: STUDY_LOG }
    }

    fn hi(&self, i: usize) -> f64 {
        if i < 5 {
            LOG_HI
        } else {
            self.rvi_hi[i - 5]
        }
    }

    /// Parameters from a point of the free parameters' unit box (clamped into it).
    pub fn params(&self, x: &[f64]) -> [f64; 8] {
        let mut p = self.fixed;
        for (axis, &i) in self.free.iter().enumerate() {
            let u = x.get(axis).copied().unwrap_or(0.0).clamp(0.0, 1.0);
            let (lo, hi) = self.log_range;
            p[i] = if i < 5 { 10f64.powf(lo + u * (hi - lo)) } else { u * self.hi(i) };
        }
        p
    }

    /// The point of the free parameters' unit box for parameters.
    pub fn unit(&self, p: &[f64; 8]) -> Vec<f64> {
        self.free
            .iter()
            .map(|&i| {
                let v = p[i];
                let (lo, hi) = self.log_range;
                let u = if i < 5 { (v.max(1e-300).log10() - lo) / (hi - lo) } else { v / self.hi(i) };
                u.clamp(0.0, 1.0)
            })
            .collect()
    }

    /// The free parameters that sit within 1 % of the box's edge at `p` (an optimum there
    /// may lie outside the range).
    pub fn on_bound(&self, p: &[f64; 8]) -> Vec<&'static str> {
        self.bounds_hit(p).into_iter().map(|(name, _)| name).collect()
    }

    /// As `on_bound`, with which end: (name, true at the upper end).
    pub fn bounds_hit(&self, p: &[f64; 8]) -> Vec<(&'static str, bool)> {
        self.free
            .iter()
            .zip(self.unit(p))
            .filter(|(_, u)| *u <= 0.01 || *u >= 0.99)
            .map(|(&i, u)| (NAMES[i], u >= 0.99))
            .collect()
    }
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
        let (from_unit, to_unit) = (|x: &[f64]| Space::article().params(x), |p: &[f64; 8]| Space::article().unit(p));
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
    fn a_subspace_varies_only_its_parameters_and_reports_bounds() {
        let fixed = [2.0, 3.0, 4.0, 5.0, 0.5, 0.0, 0.0, 0.0];
        let s = Space::study(&RVI, fixed);
        let p = s.params(&[0.409, 0.736, 0.512]);
        assert_eq!(p[..5], fixed[..5]);
        assert!((p[5] - 8.18).abs() < 1e-12 && (p[6] - 36.8).abs() < 1e-12 && (p[7] - 25.6).abs() < 1e-12);
        let back = s.unit(&p);
        assert!((back[0] - 0.409).abs() < 1e-12 && (back[2] - 0.512).abs() < 1e-12);
        assert_eq!(s.on_bound(&s.params(&[0.0, 0.5, 1.0])), vec!["Ka", "delta_max"]);
        assert!(s.on_bound(&p).is_empty());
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
