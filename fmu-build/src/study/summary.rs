//! study.json's summaries of the replicated searches (issues 36.1-36.3): each contender's
//! tuned cost over its replicates (mean, spread, interval), the margin of each over the LQI and
//! of each LQ-RVI over the LQI-AW with its 95 % interval and a verdict that is a tie where the
//! interval holds 0, each ablation's effect with its interval beside the search's spread and
//! the terms' activity, every bound an optimum sits on with what lies beyond, and the margins
//! re-evaluated on other costs (J_net, IAE, ITAE, other input weights).

use std::collections::BTreeMap;

use serde_json::{json, Value};

use super::stats::{margin, mean_sd, t_interval};

/// The replicates of each contender (CONTENDERS order) of one case, from the results.
pub fn replicates(
    results: &BTreeMap<String, Value>,
    key: impl Fn(&str, u64) -> String,
    n: u64,
) -> Result<Vec<(&'static str, Vec<Value>)>, String> {
    super::search_job::CONTENDERS
        .iter()
        .map(|c| {
            let v = (0..n)
                .map(|r| results.get(&key(c, r)).cloned().ok_or_else(|| format!("no result for job {}", key(c, r))))
                .collect::<Result<Vec<_>, _>>()?;
            Ok((*c, v))
        })
        .collect()
}

fn costs(reps: &[Value]) -> Vec<f64> {
    reps.iter().map(|r| r["cost"].as_f64().unwrap_or(f64::NAN)).collect()
}

/// A measure of each replicate's optimum (`key` of its measures; "J_rho=x": J_err + x J_u).
fn measure(reps: &[Value], key: &str) -> Vec<f64> {
    reps.iter()
        .map(|r| {
            let m = &r["optimum"]["measures"];
            match key.strip_prefix("J_rho=") {
                Some(rho) => {
                    let rho: f64 = rho.parse().unwrap_or(f64::NAN);
                    m["J_err"].as_f64().unwrap_or(f64::NAN) + rho * m["J_u"].as_f64().unwrap_or(f64::NAN)
                }
                None => m[key].as_f64().unwrap_or(f64::NAN),
            }
        })
        .collect()
}

/// The spread of one contender's tuned costs.
fn spread(v: &[f64]) -> Value {
    let (mean, sd) = mean_sd(v);
    let (min, max) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    let best = v.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)).map(|(i, _)| i);
    let ci = t_interval(v);
    let f = |x: f64| if x.is_finite() { json!(x) } else { Value::Null };
    json!({
        "n": v.len(), "mean": f(mean), "sd": f(sd), "min": f(min), "max": f(max),
        "spread_pct": f(100.0 * sd / mean), "range_pct": f(100.0 * (max - min) / min),
        "ci95": [f(ci.lo), f(ci.hi)], "best_replicate": best,
    })
}

/// The effect of each ablation of a contender: per replicate 100 (J_off - J_opt) / J_opt
/// (> 0: switching the term off costs, the term helps), its mean with the t interval, the
/// contender's replicate spread beside it, and how much the term acted at the optimum.
fn effects(reps: &[Value]) -> Value {
    let names: Vec<String> =
        reps.first().and_then(|r| r["ablation"].as_object()).map(|o| o.keys().cloned().collect()).unwrap_or_default();
    let spread_pct = {
        let (m, s) = mean_sd(&costs(reps));
        100.0 * s / m
    };
    let mut out = serde_json::Map::new();
    for name in names {
        let e: Vec<f64> = reps
            .iter()
            .map(|r| {
                let (opt, off) =
                    (r["cost"].as_f64().unwrap_or(f64::NAN), r["ablation"][&name]["cost"].as_f64().unwrap_or(f64::NAN));
                100.0 * (off - opt) / opt
            })
            .collect();
        let i = t_interval(&e);
        // The extremes over the replicates: a term that acts on one sample can still move the
        // cost (m near 0 for one tick resets the recursive reading's integral), which a share
        // of samples hides.
        let over = |k: &str| reps.iter().filter_map(|r| r["optimum"]["measures"][k].as_f64()).collect::<Vec<f64>>();
        let least_of = |k: &str| over(k).into_iter().reduce(f64::min).map_or(Value::Null, |x| json!(x));
        let most_of = |k: &str| over(k).into_iter().reduce(f64::max).map_or(Value::Null, |x| json!(x));
        let mean_of = |k: &str| {
            let v: Vec<f64> = reps.iter().filter_map(|r| r["optimum"]["measures"][k].as_f64()).collect();
            if v.is_empty() {
                Value::Null
            } else {
                json!(v.iter().sum::<f64>() / v.len() as f64)
            }
        };
        out.insert(
            name,
            json!({
                "effects_pct": e,
                "mean_pct": i.json(),
                "spread_pct": if spread_pct.is_finite() { json!(spread_pct) } else { Value::Null },
                "beyond_spread": i.value.abs() > spread_pct,
                "activity": {"m_below_0_99_pct": mean_of("m_below_0_99_pct"), "m_below_0_99_s": mean_of("m_below_0_99_s"),
                             "brk_pct": mean_of("brk_pct"), "saturated_pct": mean_of("saturated_pct"),
                             "integral_held_pct": mean_of("integral_held_pct"), "m_min": least_of("m_min"),
                             "ka_brk_peak": most_of("ka_brk_peak")},
            }),
        );
    }
    Value::Object(out)
}

/// The measures margins are re-evaluated on (the designs as tuned, not retuned).
pub const REEVALUATED: [&str; 6] = ["J_e", "J_net", "IAE", "ITAE", "J_rho=0.1", "J_rho=10"];

/// One case's summary from its contenders' replicates.
pub fn case(reps: &[(&'static str, Vec<Value>)]) -> Value {
    let mut contenders = serde_json::Map::new();
    for (c, v) in reps {
        let best = spread(&costs(v))["best_replicate"].as_u64().unwrap_or(0) as usize;
        contenders.insert(
            (*c).to_string(),
            json!({
                "replicates": v,
                "cost": spread(&costs(v)),
                "best": v.get(best).map(|b| json!({"replicate": best, "params": b["params"], "cost": b["cost"],
                                                    "designed_gains": b["designed_gains"], "margins": b["margins"],
                                                    "measures": b["optimum"]["measures"]})),
                "effects": effects(v),
            }),
        );
    }
    let find = |name: &str| reps.iter().find(|(c, _)| *c == name).map(|(_, v)| v.as_slice()).unwrap_or(&[]);
    let lqi = costs(find("lqi"));
    let aw = costs(find("lqi_aw"));
    let mut vs_lqi = serde_json::Map::new();
    let mut vs_aw = serde_json::Map::new();
    let mut reeval = serde_json::Map::new();
    for (c, v) in reps.iter().filter(|(c, _)| *c != "lqi") {
        vs_lqi.insert((*c).to_string(), margin(&lqi, &costs(v)).json());
        if *c != "lqi_aw" {
            vs_aw.insert((*c).to_string(), margin(&aw, &costs(v)).json());
        }
        let mut per = serde_json::Map::new();
        for m in REEVALUATED {
            per.insert(m.to_string(), margin(&measure(find("lqi"), m), &measure(v, m)).json());
        }
        reeval.insert((*c).to_string(), Value::Object(per));
    }
    let mut bounds = Vec::new();
    for (c, v) in reps {
        for r in v {
            for h in r["bounds_hit"].as_array().into_iter().flatten() {
                let mut h = h.clone();
                h["contender"] = json!(c);
                h["replicate"] = r["replicate"].clone();
                bounds.push(h);
            }
        }
    }
    json!({
        "contenders": contenders,
        "vs_lqi_pct": vs_lqi,
        "vs_lqi_aw_pct": vs_aw,
        "reevaluated_vs_lqi_pct": reeval,
        "bounds_hit": bounds,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rep(c: &str, r: u64, cost: f64, off: f64) -> Value {
        json!({"contender": c, "replicate": r, "cost": cost, "params": {}, "bounds_hit": [],
               "optimum": {"measures": {"J_e": cost, "J_net": cost / 2.0, "IAE": 1.0, "ITAE": 1.0, "J_err": cost - 1.0, "J_u": 1.0,
                                        "m_below_0_99_pct": 10.0}},
               "ablation": if c == "lqi" { json!({}) } else { json!({"off": {"cost": off}}) }})
    }

    #[test]
    fn a_case_summary_states_spreads_margins_and_effects() {
        let reps: Vec<(&'static str, Vec<Value>)> = super::super::search_job::CONTENDERS
            .iter()
            .enumerate()
            .map(|(i, c)| (*c, (0..3).map(|r| rep(c, r, 100.0 - i as f64 * 10.0 + r as f64, 120.0)).collect()))
            .collect();
        let s = case(&reps);
        let lqi = &s["contenders"]["lqi"]["cost"];
        assert_eq!(
            (lqi["n"].as_u64(), lqi["mean"].as_f64(), lqi["best_replicate"].as_u64()),
            (Some(3), Some(101.0), Some(0))
        );
        // lqi_aw: mean 91, lqi 101: 100 (101 - 91) / 101, spread 1 each: outside the interval's doubt.
        let m = &s["vs_lqi_pct"]["lqi_aw"];
        assert!((m["value"].as_f64().unwrap() - 1000.0 / 101.0).abs() < 1e-9 && m["verdict"] == "better", "{m}");
        assert!(s["vs_lqi_aw_pct"]["recursive"]["value"].as_f64().unwrap() > 0.0);
        assert!(s["vs_lqi_aw_pct"].get("lqi_aw").is_none());
        let e = &s["contenders"]["increment"]["effects"]["off"];
        assert_eq!(e["effects_pct"].as_array().map(Vec::len), Some(3));
        assert_eq!(e["mean_pct"]["verdict"], "better");
        assert_eq!(e["activity"]["m_below_0_99_pct"], 10.0);
        assert!(s["reevaluated_vs_lqi_pct"]["lqi_aw"]["J_rho=10"]["value"].is_number());
    }
}
