//! Paired statistics under model error (issue 36.4): on every Monte Carlo sample the same
//! plant runs both controllers of a comparison, so the comparison is per sample, J_c / J_lqi - 1,
//! with bootstrap intervals of its median and mean, an exact sign test, and CVaR of the worst
//! 5 % of each controller in place of its single worst case. An unstable run counts: its cost
//! is infinite (J_c / J_lqi - 1 = +inf when only c is unstable, -1 when only the LQI is);
//! samples on which both are unstable are a tie, counted apart.

use serde_json::{json, Value};

use super::stats::{bootstrap_by, cvar5, median, sign_test, Interval};

/// One sample's J_e of a run (infinite: unstable).
pub fn cost(run: &Value) -> f64 {
    if run["unstable"] == json!(true) {
        f64::INFINITY
    } else {
        run["J_e"].as_f64().unwrap_or(f64::INFINITY)
    }
}

/// The paired comparison of costs `c` against `l` (same samples, same order), bootstrap
/// streams from `stream`.
pub fn compare(c: &[f64], l: &[f64], stream: u64) -> Value {
    let n = c.len().min(l.len());
    let both = (0..n).filter(|&i| c[i].is_infinite() && l[i].is_infinite()).count();
    let pairs: Vec<(f64, f64)> =
        (0..n).filter(|&i| !(c[i].is_infinite() && l[i].is_infinite())).map(|i| (c[i], l[i])).collect();
    let ratio = |(a, b): (f64, f64)| {
        if a.is_infinite() {
            f64::INFINITY
        } else if b.is_infinite() {
            -1.0
        } else {
            a / b - 1.0
        }
    };
    let r: Vec<f64> = pairs.iter().map(|&p| ratio(p)).collect();
    let finite = |idx: &[usize]| -> Vec<f64> { idx.iter().map(|&i| r[i]).filter(|x| x.is_finite()).collect() };
    let med = bootstrap_by(r.len(), stream, |idx| 100.0 * median(&idx.iter().map(|&i| r[i]).collect::<Vec<_>>()));
    // The mean over the pairs where both ran stably (an infinite ratio has no mean).
    let stable: Vec<usize> = (0..r.len()).filter(|&i| pairs[i].0.is_finite() && pairs[i].1.is_finite()).collect();
    let mean = bootstrap_by(stable.len(), stream + 1, |idx| {
        let v = finite(&idx.iter().map(|&i| stable[i]).collect::<Vec<_>>());
        if v.is_empty() {
            f64::NAN
        } else {
            100.0 * v.iter().sum::<f64>() / v.len() as f64
        }
    });
    let (worse, better) = (r.iter().filter(|x| **x > 0.0).count(), r.iter().filter(|x| **x < 0.0).count());
    let p = sign_test(worse, better);
    // CVaR of each over every sample, and the paired difference of the two, bootstrapped
    // over the samples together (in % of the LQI's; > 0: c's worst 5 % cheaper).
    let cv = |v: &[f64], idx: &[usize]| cvar5(&idx.iter().map(|&i| v[i]).collect::<Vec<_>>());
    let cvar_gain = bootstrap_by(n, stream + 2, |idx| {
        let (a, b) = (cv(c, idx), cv(l, idx));
        if a.is_finite() && b.is_finite() {
            100.0 * (b - a) / b
        } else {
            f64::NAN
        }
    });
    let all: Vec<usize> = (0..n).collect();
    let share = |k: usize| if n == 0 { f64::NAN } else { 100.0 * k as f64 / n as f64 };
    let verdict = verdict(&med, &mean, p);
    let finite_or_null = |x: f64| if x.is_finite() { json!(x) } else { Value::Null };
    json!({
        "samples": n,
        "both_unstable_pct": share(both),
        "only_this_unstable_pct": share(pairs.iter().filter(|p| p.0.is_infinite()).count()),
        "only_lqi_unstable_pct": share(pairs.iter().filter(|p| p.1.is_infinite()).count()),
        "ratio_median_pct": med.bare_json(),
        "ratio_mean_pct": mean.bare_json(),
        "mean_over": stable.len(),
        "better_pct": share(better),
        "worse_pct": share(worse),
        "sign_test_p": p,
        "cvar5": finite_or_null(cv(c, &all)),
        "cvar5_lqi": finite_or_null(cv(l, &all)),
        "cvar5_gain_pct": cvar_gain.json(),
        "verdict": verdict,
    })
}

/// "lower" (the median ratio's interval below 0 and the sign test at p < 0.05: c cheaper),
/// "higher", "mixed" (so by the median, while the mean's interval lies wholly on the other
/// side of 0: cheaper on most samples and dearer on average, or the reverse), or "tie".
pub fn verdict(median: &Interval, mean: &Interval, p: f64) -> &'static str {
    if p < 0.05 && median.hi < 0.0 {
        if mean.lo > 0.0 {
            "mixed"
        } else {
            "lower"
        }
    } else if p < 0.05 && median.lo > 0.0 {
        if mean.hi < 0.0 {
            "mixed"
        } else {
            "higher"
        }
    } else {
        "tie"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unstable_runs_count_in_the_pairs() {
        // c cheaper by 10 % on 30 samples, unstable alone on 2, both unstable on 1.
        let mut c: Vec<f64> = (0..30).map(|i| 90.0 + f64::from(i)).collect();
        let mut l: Vec<f64> = (0..30).map(|i| 100.0 + f64::from(i)).collect();
        c.extend([f64::INFINITY, f64::INFINITY, f64::INFINITY]);
        l.extend([50.0, 60.0, f64::INFINITY]);
        let v = compare(&c, &l, 7);
        assert_eq!(v["samples"], 33);
        assert!((v["both_unstable_pct"].as_f64().unwrap() - 100.0 / 33.0).abs() < 1e-12);
        assert!((v["only_this_unstable_pct"].as_f64().unwrap() - 200.0 / 33.0).abs() < 1e-12);
        assert_eq!(v["mean_over"], 30);
        assert_eq!(v["verdict"], "lower");
        // An unstable sample is among each one's worst 5 %: both CVaRs are infinite (null);
        // without the sample both are unstable on, the LQI's is a number.
        assert!(v["cvar5"].is_null() && v["cvar5_lqi"].is_null());
        let w = compare(&c[..32], &l[..32], 7);
        assert!(w["cvar5"].is_null() && w["cvar5_lqi"].is_number());
        let m = v["ratio_median_pct"]["value"].as_f64().unwrap();
        assert!(m < 0.0 && m > -10.0, "{m}");
        // The same numbers the other way round: higher.
        assert_eq!(compare(&l[..30], &c[..30], 7)["verdict"], "higher");
        // Equal: a tie.
        assert_eq!(compare(&l, &l, 7)["verdict"], "tie");
        // Cheaper by 1 % on 40 samples, dearer by 50 % on 10: the median says lower, the mean
        // higher, and the verdict says both.
        let l2: Vec<f64> = (0..50).map(|i| 100.0 + f64::from(i)).collect();
        let c2: Vec<f64> = l2.iter().enumerate().map(|(i, x)| if i % 5 == 0 { 1.5 * x } else { 0.99 * x }).collect();
        let v2 = compare(&c2, &l2, 7);
        assert!(v2["ratio_median_pct"]["ci95"][1].as_f64().unwrap() < 0.0, "{v2}");
        assert!(v2["ratio_mean_pct"]["ci95"][0].as_f64().unwrap() > 0.0, "{v2}");
        assert_eq!(v2["verdict"], "mixed");
    }
}
