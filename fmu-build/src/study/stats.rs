//! The study's statistics (issue 36.1, 36.2, 36.4): means with Student-t intervals over
//! replicates, percentile-bootstrap intervals over Monte Carlo samples, the exact sign test,
//! and CVaR. Every interval is a 95 % one; a bootstrap draws from one seeded ChaCha8 stream,
//! so the same numbers give the same interval wherever they are computed.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{json, Value};

/// Student's t quantile t_{0.975, df} (df = 1..30 from the tables; above, the normal's 1.96
/// with the first Cornish-Fisher term).
pub fn t975(df: usize) -> f64 {
    const T: [f64; 30] = [
        12.706204736174698,
        4.302652729749464,
        3.182446305284263,
        2.7764451051977987,
        2.5705818356363146,
        2.446911851144969,
        2.3646242515927844,
        2.306004135204166,
        2.2621571628540993,
        2.2281388519649385,
        2.200985160082949,
        2.1788128296634177,
        2.1603686564610127,
        2.1447866879169273,
        2.131449545559323,
        2.1199052992210112,
        2.1098155778331806,
        2.10092204024096,
        2.093024054408263,
        2.0859634472658364,
        2.079613844727662,
        2.0738730679040147,
        2.0686576104190406,
        2.0638985616280205,
        2.059538552753294,
        2.055529438642871,
        2.0518305164802833,
        2.048407141795244,
        2.045229642132703,
        2.0422724563012373,
    ];
    match df {
        0 => f64::NAN,
        1..=30 => T[df - 1],
        _ => 1.959963984540054 * (1.0 + (1.0 + 1.959963984540054f64.powi(2)) / (4.0 * df as f64)),
    }
}

/// Mean and sample standard deviation (NaN below two values for the latter).
pub fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, if v.len() < 2 { f64::NAN } else { var.sqrt() })
}

/// A value with its 95 % interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// The estimate.
    pub value: f64,
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
}

impl Interval {
    /// "better" (> 0 outside the interval's doubt), "worse", or "tie" (the interval holds 0;
    /// also when it is not finite).
    pub fn verdict(&self) -> &'static str {
        if self.lo > 0.0 {
            "better"
        } else if self.hi < 0.0 {
            "worse"
        } else {
            "tie"
        }
    }

    /// As study.json records it (a non-finite end as null: unbounded or undefined; no interval
    /// where the estimate itself is undefined).
    pub fn json(&self) -> Value {
        let mut v = self.bare_json();
        v["verdict"] = json!(self.verdict());
        v
    }

    /// As `json`, without the verdict (for a statistic where > 0 is not "better": a ratio - 1).
    pub fn bare_json(&self) -> Value {
        let f = |x: f64| if x.is_finite() { json!(x) } else { Value::Null };
        if self.value.is_nan() {
            return json!({"value": Value::Null, "ci95": [Value::Null, Value::Null]});
        }
        json!({"value": f(self.value), "ci95": [f(self.lo), f(self.hi)]})
    }
}

/// The mean of `v` with the Student-t interval mean +- t_{0.975, n-1} sd / sqrt(n).
pub fn t_interval(v: &[f64]) -> Interval {
    let (mean, sd) = mean_sd(v);
    let half = t975(v.len().saturating_sub(1)) * sd / (v.len() as f64).sqrt();
    Interval { value: mean, lo: mean - half, hi: mean + half }
}

/// The margin of `other` over `base` in % of base's mean cost, 100 (mean(base) - mean(other))
/// / mean(base), from their replicates' costs (lower is better), with the interval of the
/// difference of means (standard error sqrt(s_b^2 / n_b + s_o^2 / n_o), t with the conservative
/// min(n_b, n_o) - 1 degrees of freedom) scaled the same way. Unpaired: a replicate of one
/// contender is no draw of the other's, even where it started from it.
pub fn margin(base: &[f64], other: &[f64]) -> Interval {
    let ((mb, sb), (mo, so)) = (mean_sd(base), mean_sd(other));
    let se = (sb * sb / base.len() as f64 + so * so / other.len() as f64).sqrt();
    let half = t975(base.len().min(other.len()).saturating_sub(1)) * se;
    let d = mb - mo;
    Interval { value: 100.0 * d / mb, lo: 100.0 * (d - half) / mb, hi: 100.0 * (d + half) / mb }
}

/// The quantile `q` of sorted `v` by the nearest rank.
pub fn quantile(v: &[f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let rank = (q * v.len() as f64).ceil() as usize;
    v[rank.clamp(1, v.len()) - 1]
}

/// The median of `v` (the lower middle value for an even count: nearest rank), any order.
pub fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    quantile(&s, 0.5)
}

/// Bootstrap draws of the statistic.
pub const BOOTSTRAP: usize = 2000;

/// The seed of every bootstrap (stream `stream` of it for one statistic).
pub const BOOTSTRAP_SEED: u64 = 36_000_004;

/// The percentile-bootstrap interval of `stat` over `n` items given by their indices (so that
/// paired values are resampled together), from stream `stream` of the bootstrap seed; the
/// estimate is `stat` of every index. Draws whose statistic is NaN are left out.
pub fn bootstrap_by(n: usize, stream: u64, stat: impl Fn(&[usize]) -> f64) -> Interval {
    let all: Vec<usize> = (0..n).collect();
    let value = stat(&all);
    if n == 0 {
        return Interval { value, lo: f64::NAN, hi: f64::NAN };
    }
    let mut rng = ChaCha8Rng::seed_from_u64(BOOTSTRAP_SEED);
    rng.set_stream(stream);
    let mut idx = vec![0usize; n];
    let mut draws: Vec<f64> = (0..BOOTSTRAP)
        .filter_map(|_| {
            for i in idx.iter_mut() {
                *i = rng.random_range(0..n);
            }
            let s = stat(&idx);
            (!s.is_nan()).then_some(s)
        })
        .collect();
    draws.sort_by(f64::total_cmp);
    Interval { value, lo: quantile(&draws, 0.025), hi: quantile(&draws, 0.975) }
}

/// The two-sided exact sign test's p-value for `plus` positive and `minus` negative
/// differences (ties left out): 2 P(X <= min) for X ~ Binomial(plus + minus, 1/2), at most 1.
pub fn sign_test(plus: usize, minus: usize) -> f64 {
    let n = plus + minus;
    if n == 0 {
        return 1.0;
    }
    let k = plus.min(minus);
    // log C(n, i) by sums of logs; n is at most a few thousand.
    let ln_fact = |m: usize| (1..=m).map(|i| (i as f64).ln()).sum::<f64>();
    let ln_n = ln_fact(n);
    let tail: f64 = (0..=k).map(|i| (ln_n - ln_fact(i) - ln_fact(n - i) - n as f64 * 2f64.ln()).exp()).sum();
    (2.0 * tail).min(1.0)
}

/// CVaR at 5 %: the mean of the worst ceil(5 % n) values (the largest); infinite if any of
/// them is (an unstable sample among the worst).
pub fn cvar5(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(|a, b| b.total_cmp(a));
    let k = ((0.05 * s.len() as f64).ceil() as usize).max(1).min(s.len());
    if k == 0 {
        return f64::NAN;
    }
    s[..k].iter().sum::<f64>() / k as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_intervals_and_margins_by_hand() {
        let i = t_interval(&[1.0, 2.0, 3.0, 4.0, 5.0]);
        // mean 3, sd sqrt(2.5), t_{0.975,4} = 2.7764.
        let half = 2.7764451051977987 * 2.5f64.sqrt() / 5f64.sqrt();
        assert!((i.value - 3.0).abs() < 1e-15 && (i.hi - 3.0 - half).abs() < 1e-12);
        assert_eq!(i.verdict(), "better");
        let m = margin(&[100.0, 102.0, 98.0], &[99.0, 101.0, 97.0]);
        assert!((m.value - 1.0).abs() < 1e-12, "{m:?}");
        assert_eq!(m.verdict(), "tie");
        let m = margin(&[100.0, 100.5, 99.5], &[90.0, 90.5, 89.5]);
        assert_eq!(m.verdict(), "better");
        assert!(margin(&[1.0], &[2.0]).lo.is_nan() && margin(&[1.0], &[2.0]).verdict() == "tie");
    }

    #[test]
    fn sign_test_and_cvar_by_hand() {
        // 9 of 10 one way: 2 (1 + 10) / 1024.
        assert!((sign_test(9, 1) - 22.0 / 1024.0).abs() < 1e-12);
        assert_eq!(sign_test(5, 5), 1.0);
        assert_eq!(sign_test(0, 0), 1.0);
        let v: Vec<f64> = (1..=40).map(f64::from).collect();
        assert_eq!(cvar5(&v), 39.5);
        assert!(cvar5(&[1.0, f64::INFINITY]).is_infinite());
    }

    #[test]
    fn the_bootstrap_is_seeded_and_brackets_the_median() {
        let v: Vec<f64> = (0..200).map(|i| f64::from(i % 17) - 8.0).collect();
        let med = |idx: &[usize]| median(&idx.iter().map(|&i| v[i]).collect::<Vec<_>>());
        let a = bootstrap_by(v.len(), 3, med);
        assert_eq!(a, bootstrap_by(v.len(), 3, med));
        assert!(a.lo <= a.value && a.value <= a.hi, "{a:?}");
        assert_ne!(bootstrap_by(v.len(), 4, |idx| idx.iter().map(|&i| v[i]).sum::<f64>() / v.len() as f64).lo, a.lo);
    }
}
