//! The tuned parameters of Section 4, their axes (range and scale), the article's start
//! point, and the map to the unit box the optimiser searches.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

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

/// The indices of Q and R in NAMES.
pub const QR: [usize; 5] = [0, 1, 2, 3, 4];
/// The indices of the RVI terms (Ka, alpha_max, delta_max).
pub const RVI: [usize; 3] = [5, 6, 7];
/// The study's Q axes (R held at the start's value).
pub const Q: [usize; 4] = [0, 1, 2, 3];

/// How one parameter maps to its axis of the unit box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Axis {
    /// 10^lo..10^hi, log scale.
    Log(f64, f64),
    /// 0..hi, linear.
    Linear(f64),
    /// Ka on a log scale of Ka |k_eps| (V s/rad: what the braking term adds to u per rad/s of
    /// brk integrated): 10^lo..10^hi. For the augmented model of Eq. 14 the Riccati design
    /// gives |k_eps| = sqrt(q_eps / R) exactly (SPEC.md section 2), so the map is closed-form.
    KaScaled(f64, f64),
}

/// Section 4's axes: q and R on 1e-3..1e2 (log), Ka, alpha_max, delta_max on 0..10.
pub const ARTICLE_AXES: [Axis; 8] = [
    Axis::Log(LOG_LO, LOG_HI),
    Axis::Log(LOG_LO, LOG_HI),
    Axis::Log(LOG_LO, LOG_HI),
    Axis::Log(LOG_LO, LOG_HI),
    Axis::Log(LOG_LO, LOG_HI),
    Axis::Linear(RVI_HI),
    Axis::Linear(RVI_HI),
    Axis::Linear(RVI_HI),
];

/// The study's axes (issue 36.3): q 1e-7..1e7 with R held at Section 4's 0.1 (the Riccati
/// gains depend on Q / R only, so R is no axis of its own; 1e5, the earlier upper end, bound
/// the smooth reference's optima even with one sample of delay); the RVI terms on log axes that
/// reach far below where they act and past the article's published values: Ka |k_eps|
/// 1e-3..1e3 V s/rad, alpha_max 1e-4..1e3, delta_max 1e-3..1e3. A term switched off (0) is
/// no point of a log axis: the ablations and the tuned LQI, evaluated at exact values, are.
pub const STUDY_AXES: [Axis; 8] = [
    Axis::Log(-7.0, 7.0),
    Axis::Log(-7.0, 7.0),
    Axis::Log(-7.0, 7.0),
    Axis::Log(-7.0, 7.0),
    Axis::Log(-7.0, 7.0),
    Axis::KaScaled(-3.0, 3.0),
    Axis::Log(-4.0, 3.0),
    Axis::Log(-3.0, 3.0),
];

/// |k_eps| of the Riccati design of q_eps and R: sqrt(q_eps / R) (SPEC.md section 2).
pub fn k_eps(p: &[f64; 8]) -> f64 {
    (p[3] / p[4]).sqrt()
}

impl Axis {
    /// The value at `u` of the axis (0..1 spans it), for parameters `p` (Ka's scale).
    pub fn value(self, u: f64, p: &[f64; 8]) -> f64 {
        match self {
            Axis::Log(lo, hi) => 10f64.powf(lo + u * (hi - lo)),
            Axis::Linear(hi) => u * hi,
            Axis::KaScaled(lo, hi) => 10f64.powf(lo + u * (hi - lo)) / k_eps(p),
        }
    }

    /// The point (unclamped) of value `v` on the axis, for parameters `p`.
    fn unit(self, v: f64, p: &[f64; 8]) -> f64 {
        match self {
            Axis::Log(lo, hi) => (v.max(1e-300).log10() - lo) / (hi - lo),
            Axis::Linear(hi) => v / hi,
            Axis::KaScaled(lo, hi) => ((v * k_eps(p)).max(1e-300).log10() - lo) / (hi - lo),
        }
    }

    /// A tenth of the axis's length past its end (`upper`), for `p`: what lies beyond a bound
    /// an optimum sits on (on the study's log axes 0.6 to 1.2 decades further).
    pub fn beyond(self, upper: bool, p: &[f64; 8]) -> f64 {
        self.value(if upper { 1.1 } else { -0.1 }, p)
    }

    /// As study.json states the axis.
    pub fn describe(self) -> String {
        match self {
            Axis::Log(lo, hi) => format!("log, 1e{lo}..1e{hi}"),
            Axis::Linear(hi) => format!("linear, 0..{hi}"),
            Axis::KaScaled(lo, hi) => format!("log of Ka |k_eps| = Ka sqrt(q_eps / R), 1e{lo}..1e{hi} V s/rad"),
        }
    }
}

/// What a search varies: some of the eight parameters, each on its axis, the others held at
/// `fixed`. The optimiser sees the unit box of the free ones.
#[derive(Debug, Clone, PartialEq)]
pub struct Space {
    /// The varied parameters (indices into NAMES), in the order of the unit box's axes.
    pub free: Vec<usize>,
    /// The values of the others (and the defaults of the free ones).
    pub fixed: [f64; 8],
    /// The axis of each parameter (NAMES order; only the free ones' are used).
    pub axes: [Axis; 8],
}

impl Space {
    /// Section 4's search: all eight, RVI terms on 0..10, from the article's start.
    pub fn article() -> Space {
        Space { free: (0..8).collect(), fixed: START, axes: ARTICLE_AXES }
    }

    /// The free parameters `free` over the study's axes, the others at `fixed`.
    pub fn study(free: &[usize], fixed: [f64; 8]) -> Space {
        Space { free: free.to_vec(), fixed, axes: STUDY_AXES }
    }

    /// The position of parameter `i` among the box's axes.
    fn axis_of(&self, i: usize) -> Option<usize> {
        self.free.iter().position(|&f| f == i)
    }

    /// Parameters from a point of the free parameters' unit box (clamped into it); Ka's scale
    /// reads q_eps and R after they are set.
    pub fn params(&self, x: &[f64]) -> [f64; 8] {
        let mut p = self.fixed;
        for ka_pass in [false, true] {
            for i in 0..8 {
                let Some(a) = self.axis_of(i) else { continue };
                if matches!(self.axes[i], Axis::KaScaled(..)) == ka_pass {
                    let u = x.get(a).copied().unwrap_or(0.0).clamp(0.0, 1.0);
                    p[i] = self.axes[i].value(u, &p);
                }
            }
        }
        p
    }

    /// The point of the free parameters' unit box for parameters (clamped into it).
    pub fn unit(&self, p: &[f64; 8]) -> Vec<f64> {
        self.free.iter().map(|&i| self.axes[i].unit(p[i], p).clamp(0.0, 1.0)).collect()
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

/// The seed of the replicated searches' shifts (stream r is replicate r's).
pub const SHIFT_SEED: u64 = 36_000_001;

/// Replicate `r`'s shift of the Halton points (a Cranley-Patterson rotation: each point
/// moved by the same vector, modulo 1, keeps the set's low discrepancy and makes the
/// replicates' coarse samples, and so their local starts, independent).
pub fn shift(r: u64) -> [f64; 8] {
    let mut rng = ChaCha8Rng::seed_from_u64(SHIFT_SEED);
    rng.set_stream(r);
    std::array::from_fn(|_| rng.random_range(0.0..1.0))
}

/// The `k`-th coarse point under `shift` (None: the plain Halton point).
pub fn coarse_point(k: usize, shift: Option<&[f64; 8]>) -> Vec<f64> {
    let h = halton(k);
    match shift {
        None => h,
        Some(s) => h.iter().zip(s).map(|(x, d)| (x + d).fract()).collect(),
    }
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

    /// The study's RVI axes: log, Ka scaled by |k_eps| = sqrt(q_eps / R); the article's
    /// published values are inside; bounds are reported by end.
    #[test]
    fn a_subspace_varies_only_its_parameters_and_scales_ka_by_k_eps() {
        let fixed = [2.0, 3.0, 4.0, 40.0, 0.1, 0.0, 0.0, 0.0];
        let s = Space::study(&RVI, fixed);
        let article = [2.0, 3.0, 4.0, 40.0, 0.1, 8.18, 36.8, 25.6];
        let x = s.unit(&article);
        assert!(x.iter().all(|u| *u > 0.01 && *u < 0.99), "{x:?}");
        let p = s.params(&x);
        assert_eq!(p[..5], fixed[..5]);
        for (a, b) in p[5..].iter().zip(&article[5..]) {
            assert!((a - b).abs() <= 1e-12 * b, "{a} vs {b}");
        }
        // Ka |k_eps| = 1 V s/rad at the axis's middle: |k_eps| = sqrt(40 / 0.1) = 20.
        assert!((s.params(&[0.5, 0.5, 0.5])[5] - 1.0 / 20.0).abs() < 1e-15);
        assert_eq!(s.on_bound(&s.params(&[0.0, 0.5, 1.0])), vec!["Ka", "delta_max"]);
        assert_eq!(s.bounds_hit(&s.params(&[0.0, 0.5, 1.0])), vec![("Ka", false), ("delta_max", true)]);
        // With q_eps free too, Ka follows the q_eps the same point gives.
        let both = Space::study(&[3, 5], fixed);
        let p = both.params(&[1.0, 0.5]);
        assert!((p[5] * k_eps(&p) - 1.0).abs() < 1e-12 && (p[3] - 1e7).abs() < 1e-4);
        assert!((STUDY_AXES[6].beyond(true, &p) - 10f64.powf(3.7)).abs() < 1e-9);
    }

    #[test]
    fn halton_points_fill_the_box_and_shifts_move_them_apart() {
        let pts: Vec<Vec<f64>> = (0..64).map(halton).collect();
        assert!(pts.iter().flatten().all(|v| (0.0..1.0).contains(v)));
        for d in 0..8 {
            let below = pts.iter().filter(|p| p[d] < 0.5).count();
            assert!((24..=40).contains(&below), "dimension {d}: {below} of 64 below 0.5");
        }
        let (a, b) = (shift(0), shift(1));
        assert_ne!(a, b);
        assert_eq!(shift(3), shift(3));
        let moved: Vec<Vec<f64>> = (0..64).map(|k| coarse_point(k, Some(&a))).collect();
        assert!(moved.iter().flatten().all(|v| (0.0..1.0).contains(v)));
        for d in 0..8 {
            let below = moved.iter().filter(|p| p[d] < 0.5).count();
            assert!((24..=40).contains(&below), "shifted, dimension {d}: {below} of 64 below 0.5");
        }
    }
}
