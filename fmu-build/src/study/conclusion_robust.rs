//! The conclusion's robustness and sensor claims (issues 25.5, 36.4): per plant, each
//! contender against its own source's LQI on the same samples of model error (the median of
//! J / J_lqi - 1 with its bootstrap interval, the sign test, the shares better and unstable,
//! CVaR of the worst 5 %), a verdict only where the interval and the test agree; and along the
//! sensor sweeps, where the article's LQ-RVI's J_e is not above the article's LQI's.

use serde_json::Value;

use super::conclusion::{iv, label, num};
use crate::claims::{g4, Claim};

/// One comparison in words.
fn paired_words(doc: &Value, key: &str, quick: bool) -> String {
    let m = iv(doc, &format!("{key}/ratio_median_pct"));
    let mean = iv(doc, &format!("{key}/ratio_mean_pct"));
    let (p, better, unstable, over) = (
        num(doc, &format!("{key}/sign_test_p")),
        num(doc, &format!("{key}/better_pct")),
        num(doc, &format!("{key}/only_this_unstable_pct")),
        num(doc, &format!("{key}/mean_over")),
    );
    let verdict = doc.pointer(&format!("{key}/verdict")).and_then(Value::as_str).unwrap_or("tie");
    let word = if quick {
        String::new()
    } else {
        match verdict {
            "lower" => ": lower".into(),
            "higher" => ": higher".into(),
            "mixed" if m.value < 0.0 => ": mixed (cheaper on most samples, dearer on average)".into(),
            "mixed" => ": mixed (dearer on most samples, cheaper on average)".into(),
            _ => ": a tie".into(),
        }
    };
    // CVaR's gain is > 0 where c's worst 5 % is cheaper; a negative one is said as "above".
    let cvar = num(doc, &format!("{key}/cvar5_gain_pct/value"));
    let cvar_text = if cvar.is_finite() {
        let c = iv(doc, &format!("{key}/cvar5_gain_pct"));
        if c.value >= 0.0 {
            format!(", its worst-5 % mean (CVaR) {} % below the LQI's", c.text())
        } else {
            format!(", its worst-5 % mean (CVaR) {} % above the LQI's [{}, {}]", g4(-c.value), g4(-c.hi), g4(-c.lo))
        }
    } else {
        ", CVaR undefined (an unstable run among the worst 5 %)".to_string()
    };
    let samples = if over == 1.0 { "sample" } else { "samples" };
    format!(
        "median J / J_lqi - 1 of {} %, mean {} % (over the {} {samples} both ran stably), better on {} % of the samples \
         (sign test p = {}), unstable alone on {} %{cvar_text}{word}",
        m.text(),
        mean.text(),
        g4(over),
        g4(better),
        g4(p),
        g4(unstable)
    )
}

/// Per plant: the tuned contenders, then the article's, against their LQI.
pub fn robustness(doc: &Value) -> Vec<Claim> {
    let quick = doc["quick"].as_bool() == Some(true);
    let plants: Vec<String> = doc
        .pointer("/robustness/plants")
        .and_then(Value::as_object)
        .map(|m| m.keys().cloned().collect())
        .unwrap_or_default();
    let mut out = Vec::new();
    for plant in &plants {
        let base = format!("/robustness/plants/{plant}/controllers");
        for source in ["tuned", "article"] {
            let mut c = Claim::new(format!("robust:{plant}:{source}"), String::new())
                .with("samples", num(doc, &format!("/robustness/plants/{plant}/samples")))
                .with("lqi.unstable_pct", num(doc, &format!("{base}/{source}/lqi/unstable_pct")))
                .with("lqi.unsettled_pct", num(doc, &format!("{base}/{source}/lqi/unsettled_pct")))
                .with("lqi.limit_cycle_pct", num(doc, &format!("{base}/{source}/lqi/limit_cycle_pct")));
            let parts: Vec<String> = ["lqi_aw", "recursive", "output_modulation", "increment"]
                .iter()
                .map(|x| {
                    let k = format!("{base}/{source}/{x}/vs_lqi");
                    c = iv(doc, &format!("{k}/ratio_median_pct")).cite(c.clone(), &format!("{x}.median"));
                    c = iv(doc, &format!("{k}/ratio_mean_pct")).cite(c.clone(), &format!("{x}.mean"));
                    c = c.clone().with(&format!("{x}.sign_p"), num(doc, &format!("{k}/sign_test_p")));
                    format!("{} {}", label(x), paired_words(doc, &k, quick))
                })
                .collect();
            c.text = format!(
                "Under model error ({} samples, experiment A) on the {plant} plant, the {} designs paired sample by sample \
                 with the {} LQI (unstable on {} % of the samples, among them in a limit cycle through the voltage \
                 limit on {} %; unsettled on {} %): {}.",
                g4(num(doc, &format!("/robustness/plants/{plant}/samples"))),
                if source == "tuned" { "best tuned" } else { "article's" },
                if source == "tuned" { "best tuned" } else { "article's" },
                g4(num(doc, &format!("{base}/{source}/lqi/unstable_pct"))),
                g4(num(doc, &format!("{base}/{source}/lqi/limit_cycle_pct"))),
                g4(num(doc, &format!("{base}/{source}/lqi/unsettled_pct"))),
                parts.join("; ")
            );
            out.push(c);
        }
    }
    out
}

/// Per sweep (encoder resolution, sensor delay, dead zone): the points at which the article's
/// LQ-RVI's J_e is not above the article's LQI's (on the step they differ only by the
/// modulator), from one run of each fixed design per point.
pub fn sensors(doc: &Value) -> Vec<Claim> {
    let mut out = Vec::new();
    let Some(sweeps) = doc.pointer("/sensors/sweeps").and_then(Value::as_object) else { return out };
    let plant = doc.pointer("/sensors/plant").and_then(Value::as_str).unwrap_or("");
    for (what, w) in sweeps {
        let points: Vec<f64> =
            w["points"].as_array().map(|a| a.iter().filter_map(Value::as_f64).collect()).unwrap_or_default();
        let unit = w["unit"].as_str().unwrap_or("");
        let mut c = Claim::new(format!("sensors:{what}"), String::new());
        let mut parts = Vec::new();
        for f in super::conclusion::FORMS {
            let k = format!("/sensors/sweeps/{what}/improvement_pct/article/{f}");
            let v: Vec<f64> = (0..points.len()).map(|i| num(doc, &format!("{k}/{i}"))).collect();
            let ok: Vec<f64> = points.iter().zip(&v).filter(|(_, y)| **y >= 0.0).map(|(x, _)| *x).collect();
            let unstable = v.iter().filter(|y| !y.is_finite()).count();
            let (lo, hi) = v
                .iter()
                .filter(|y| y.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &y| (a.min(y), b.max(y)));
            c = c
                .with(&format!("{f}.not_higher_at"), ok.len() as f64)
                .with(&format!("{f}.unstable_at"), unstable as f64);
            // "Every point" only where both ran stably at every point; unstable points are
            // named apart (their J_e has no ratio), never counted as higher or not.
            let unstable_at = || {
                points
                    .iter()
                    .zip(&v)
                    .filter(|(_, y)| !y.is_finite())
                    .map(|(x, _)| g4(*x))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            parts.push(if unstable == v.len() {
                format!("under {f} one of the pair unstable at all {unstable} points")
            } else if ok.is_empty() && unstable == 0 {
                c = c.clone().with(&format!("{f}.least_pct"), -hi).with(&format!("{f}.most_pct"), -lo);
                format!("under {f} J_e higher at every point (by {} % to {} %)", g4(-hi), g4(-lo))
            } else if ok.is_empty() {
                c = c.clone().with(&format!("{f}.least_pct"), -hi).with(&format!("{f}.most_pct"), -lo);
                format!(
                    "under {f} J_e higher at the {} points where both ran stably (by {} % to {} %), one of the pair \
                     unstable at the other {unstable} ({} {unit})",
                    v.len() - unstable,
                    g4(-hi),
                    g4(-lo),
                    unstable_at()
                )
            } else {
                let also = if unstable > 0 {
                    format!(", one of the pair unstable at {unstable} ({} {unit})", unstable_at())
                } else {
                    String::new()
                };
                format!(
                    "under {f} not higher at {} of the {} points ({} {unit}){also}",
                    ok.len(),
                    v.len(),
                    ok.iter().map(|x| g4(*x)).collect::<Vec<_>>().join(", ")
                )
            });
        }
        let (first, last) = (points.first().copied().unwrap_or(f64::NAN), points.last().copied().unwrap_or(f64::NAN));
        c.text = format!(
            "Along {what} ({} to {} {unit}, the {plant} plant, experiment A, one deterministic run per point: no \
             replicates, so no interval and no verdict), the article's LQ-RVI against the article's LQI (on the step only the modulator separates them): {}.",
            g4(first),
            g4(last),
            parts.join("; ")
        );
        out.push(c);
    }
    out
}
