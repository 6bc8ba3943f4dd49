//! Robustness (issues 25.3, 36.4): each plant's tuned contenders (the best replicate of each)
//! and the article's (the calibrated preset's gains: its LQI, the same with anti-windup, and
//! its LQ-RVI, which keeps the modulator on) over a seeded Monte Carlo of model error, and the
//! rig-like plant's over sweeps of encoder resolution, sensor delay and dead zone. The
//! controllers keep their nominal design (gains on the calibrated Kt and the Table 1 arm):
//! only the plant, or the sensor path, is wrong. A run is unsettled when |e| leaves the 5 deg
//! band in its last 10 s, unstable when it fails, is unsettled with an error that does not
//! shrink (its largest |e| in the last 10 s at least that of the 10 s before), or holds a limit
//! cycle through the voltage limit (u at its limit on 5 % of the last 10 s or more).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{json, Value};
use vtol_fmi::arm::MotorArm;
use vtol_fmi::scenario::ScenarioId;

use crate::run::presets::{Controller, RviForm};
use crate::run::{run_one, Archives, RunOptions, STEP};
use crate::tune::cost::{cost, TRIAL_SECONDS};

/// The Monte Carlo's seed: sample i is stream i of ChaCha8 from it, so a sample is the same
/// whichever job, batch or machine draws it.
pub const SEED: u64 = 20_250_003;

/// Samples per Monte Carlo job (the full study's 500 per plant are 10 jobs each).
pub const CHUNK: usize = 50;

/// What a sample draws from, as study.json states it.
pub fn ranges() -> Value {
    json!({
        "Kt": "nominal x U(0.8, 1.2) (nominal: the calibrated 0.20706 N m/A)",
        "J": "nominal x U(0.8, 1.2) (Table 1: 0.058 kg m^2)",
        "B": "nominal x U(0.8, 1.2) (Table 1: 0.041 N m s/rad)",
        "K": "nominal x U(0.8, 1.2) (Table 1: 0.320 N m/rad)",
        "m_p": "U(0, 0.2) kg at l_p = 0.10 m",
        "tau_s": "U(0, 0.1) N m, Coulomb tau_c = 0.6 tau_s",
        "sensor_delay": "0, 1 or 2 samples, equally likely, on top of the plant model's own (rig-like: one sample of transport, the Jacobi master)",
    })
}

/// One draw of model error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Its index (its stream of the seed).
    pub index: u64,
    /// Plant Kt, J, B, K, N m/A, kg m^2, N m s/rad, N m/rad.
    pub arm: [f64; 4],
    /// Added mass, kg.
    pub m_p: f64,
    /// Stiction, N m.
    pub tau_s: f64,
    /// Sensor delay, samples.
    pub delay: i32,
}

impl Sample {
    /// Sample `index` of the seed's Monte Carlo, around the plant with torque constant `kt`.
    pub fn draw(index: u64, kt: f64) -> Sample {
        let mut rng = ChaCha8Rng::seed_from_u64(SEED);
        rng.set_stream(index);
        let a = MotorArm::TABLE1;
        let mut scale = || rng.random_range(0.8..1.2);
        let arm = [kt * scale(), a.j * scale(), a.b * scale(), a.k * scale()];
        Sample {
            index,
            arm,
            m_p: rng.random_range(0.0..0.2),
            tau_s: rng.random_range(0.0..0.1),
            delay: rng.random_range(0..=2),
        }
    }

    /// The plant's start values of this sample.
    fn plant_extra(&self) -> Vec<(String, f64)> {
        let [kt, j, b, k] = self.arm;
        [
            ("Kt", kt),
            ("J", j),
            ("B", b),
            ("K", k),
            ("m_p", self.m_p),
            ("tau_s", self.tau_s),
            ("tau_c", 0.6 * self.tau_s),
        ]
        .into_iter()
        .map(|(n, v)| (n.to_string(), v))
        .collect()
    }

    fn to_json(self) -> Value {
        let [kt, j, b, k] = self.arm;
        json!({"index": self.index, "Kt": kt, "J": j, "B": b, "K": k, "m_p": self.m_p, "tau_s": self.tau_s,
               "sensor_delay": self.delay})
    }
}

/// One controller of the comparison: its key in study.json, its law and reading, and its
/// tuned parameters (None: the calibrated preset's gains and the article's Ka, alpha_max,
/// delta_max).
#[derive(Debug, Clone)]
pub struct Contender {
    /// "tuned/lqi", "tuned/lqi_aw", "tuned/recursive", ..., "article/lqi", ...
    pub key: String,
    law: Controller,
    form: RviForm,
    params: Option<[f64; 8]>,
}

/// The contenders of a plant: its tuned ones (`tuned`: one parameter set per name of
/// `search_job::CONTENDERS`, in that order), then the article's.
pub fn contenders(tuned: &[[f64; 8]]) -> Vec<Contender> {
    let mut out = Vec::new();
    for (source, params) in [("tuned", true), ("article", false)] {
        for (i, name) in super::search_job::CONTENDERS.iter().enumerate() {
            let Ok((law, form)) = super::search_job::law(name) else { continue };
            let params = if params { tuned.get(i).copied() } else { None };
            out.push(Contender { key: format!("{source}/{name}"), law, form, params });
        }
    }
    out
}

/// The run options of `c` on `base` (experiment A, 40 s).
fn options(base: &RunOptions, c: &Contender) -> RunOptions {
    let mut o = base.clone();
    o.rvi_form = c.form;
    o.controllers = vec![c.law];
    o.duration = TRIAL_SECONDS;
    if let Some(p) = &c.params {
        let extra = if c.law == Controller::LqRvi { &mut o.lqrvi_extra } else { &mut o.lqi_extra };
        extra.extend(super::search_job::values(base.preset.kt(), c.law, p));
    }
    o
}

/// Sets the controllers' sensor delay (after any other start value, so it wins).
fn with_delay(mut o: RunOptions, delay: i32) -> RunOptions {
    for extra in [&mut o.lqi_extra, &mut o.lqrvi_extra] {
        extra.push(("sensor_delay".into(), f64::from(delay)));
    }
    o
}

/// The longest stretch at the output limit a run may have before it counts as saturated, s.
pub const SATURATED_FOR: f64 = 1.0;

/// The share of the last 10 s at the voltage limit that makes a limit cycle.
pub const LIMIT_CYCLE_SHARE: f64 = 0.05;

/// The window at the end of a run that judges it, s.
pub const LAST_SECONDS: f64 = 10.0;
/// The band |e| must stay in over that window for the run to count as settled, deg.
pub const BAND_DEG: f64 = 5.0;

/// What one run of one contender gave: J_e, E_ss, OS, t_s (null: never settles), whether it
/// was unsettled (|e| outside the 5 deg band in its last 10 s) or unstable (failed, not
/// finite, or unsettled with an error that does not shrink: the largest |e| of its last 10 s
/// at least that of the 10 s before, or u at its limit on 5 % of the last 10 s or more: a limit
/// cycle), and whether u sat at its limit for more than 1 s at a stretch.
fn outcome(archives: &Archives, o: &RunOptions, law: Controller) -> Value {
    let r = match run_one(archives, o, ScenarioId::A, law, |_| {}) {
        Ok(r) if matches!(r.end, crate::run::End::Complete) => r,
        Ok(r) => {
            return json!({"unstable": true, "unsettled": true, "saturated": false, "failed": format!("{:?}", r.end)})
        }
        Err(e) => return json!({"unstable": true, "unsettled": true, "saturated": false, "failed": e}),
    };
    let (th, re, u) = (r.trace.column("theta"), r.trace.column("theta_ref"), r.trace.column("u"));
    let n = th.len().min(re.len()).min(u.len());
    let last = ((LAST_SECONDS / STEP).round() as usize).min(n / 2);
    let err = |k: usize| (re[k] - th[k]).to_degrees().abs();
    let tail = (n - last..n).map(err).fold(0.0, f64::max);
    let before = (n - 2 * last..n - last).map(err).fold(0.0, f64::max);
    let u_max = vtol_fmi::controller::params::ControllerParams::default().law.u_max * (1.0 - 1e-9);
    let (mut run, mut longest) = (0usize, 0usize);
    for v in &u[..n] {
        run = if v.abs() >= u_max { run + 1 } else { 0 };
        longest = longest.max(run);
    }
    // A limit cycle the voltage limit holds: u at its limit on at least 5 % of the last 10 s,
    // where a settled arm needs its holding voltage (about 4.5-5 V at 60 deg). The loop is
    // unstable in the small (the best linear LQI, 0.28 ms of delay margin, under one or two
    // samples of sensor delay: 38 % and 48 % of those samples at the limit) while the arm's
    // inertia keeps |e| inside the band, so the band and the growth test alone call it stable.
    // A few spikes of a noisy sensor reach the limit too: they are no limit cycle.
    let at_limit = u[n - last..n].iter().filter(|v| v.abs() >= u_max).count();
    let chatters = at_limit as f64 >= LIMIT_CYCLE_SHARE * last as f64;
    let j = cost(&r.trace);
    // (NaN, a run that went non-finite, counts as outside the band.)
    let unsettled = tail.is_nan() || tail >= BAND_DEG;
    json!({
        "J_e": j,
        "E_ss": r.metrics.e_ss,
        "OS": r.metrics.os,
        "t_s": r.metrics.t_s,
        "tail_max_e": tail,
        "unsettled": unsettled || !j.is_finite() || chatters,
        "limit_cycle": chatters,
        "unstable": !j.is_finite() || (unsettled && tail >= before) || chatters,
        "saturated": longest as f64 * STEP > SATURATED_FOR,
    })
}

/// A Monte Carlo job: samples `first..first + count` of `plant`, every contender on each.
pub fn monte_carlo(base: &RunOptions, tuned: &[[f64; 8]], first: u64, count: u64) -> Result<Value, String> {
    let archives = Archives::open(base)?;
    let all = contenders(tuned);
    let samples: Vec<Value> = (first..first + count)
        .map(|i| {
            let s = Sample::draw(i, base.preset.kt());
            let mut o = base.clone();
            o.plant_extra = s.plant_extra();
            let runs: serde_json::Map<String, Value> = all
                .iter()
                .map(|c| (c.key.clone(), outcome(&archives, &with_delay(options(&o, c), s.delay), c.law)))
                .collect();
            json!({"sample": s.to_json(), "runs": runs})
        })
        .collect();
    Ok(json!({"samples": samples}))
}

/// The sensor sweeps of the rig-like plant (issue 25.3): name, unit, points (quick: the ends).
pub fn sweeps(quick: bool) -> Vec<(&'static str, &'static str, Vec<f64>)> {
    let pick = |v: Vec<f64>| if quick { vec![v[0], v[v.len() - 1]] } else { v };
    vec![
        ("encoder_cpr", "counts/rev", pick(vec![600.0, 1200.0, 2400.0, 5000.0, 10000.0])),
        ("sensor_delay", "samples", pick(vec![0.0, 1.0, 2.0, 3.0])),
        ("v_db", "V", pick(vec![0.0, 0.25, 0.5, 0.75, 1.0])),
    ]
}

/// A sweep job: every contender's J_e (null: unstable) at each point of sweep `what`.
pub fn sweep(base: &RunOptions, tuned: &[[f64; 8]], what: &str, points: &[f64]) -> Result<Value, String> {
    let archives = Archives::open(base)?;
    let mut out = serde_json::Map::new();
    for c in contenders(tuned) {
        let mut js = Vec::new();
        for &x in points {
            let mut o = options(base, &c);
            match what {
                "encoder_cpr" | "sensor_delay" => {
                    for extra in [&mut o.lqi_extra, &mut o.lqrvi_extra] {
                        extra.push((what.to_string(), x));
                    }
                }
                "v_db" => o.plant_extra.push(("v_db".into(), x)),
                other => return Err(format!("no sweep {other}")),
            }
            let r = outcome(&archives, &o, c.law);
            js.push(if r["unstable"] == json!(true) { Value::Null } else { r["J_e"].clone() });
        }
        out.insert(c.key.clone(), json!(js));
    }
    Ok(json!({"what": what, "points": points, "J_e": out}))
}

/// Median, quartiles, 5th and 95th percentiles, best and worst of `values` (NaN and nulls
/// left out).
fn spread(mut v: Vec<f64>) -> Value {
    v.retain(|x| x.is_finite());
    v.sort_by(f64::total_cmp);
    json!({
        "n": v.len(),
        "best": v.first(), "p5": quantile(&v, 0.05), "q1": quantile(&v, 0.25), "median": quantile(&v, 0.5),
        "q3": quantile(&v, 0.75), "p95": quantile(&v, 0.95), "worst": v.last(),
    })
}

/// The statistics of a plant's Monte Carlo from its jobs' results, per contender: each
/// metric's spread over the samples that did not go unstable (t_s: a run that never settles
/// counts as the trial's 40 s), the shares unstable, unsettled and saturated, and for every
/// contender but an LQI the paired comparison with its own source's LQI on the same samples
/// (`paired::compare`, unstable samples counted); `stream` separates the plants' bootstraps.
pub fn statistics(chunks: &[&Value], stream: u64) -> Value {
    let samples: Vec<&Value> = chunks.iter().flat_map(|c| c["samples"].as_array().into_iter().flatten()).collect();
    let n = samples.len();
    let mut out = serde_json::Map::new();
    for (ci, c) in contenders(&[]).iter().enumerate() {
        let runs: Vec<&Value> = samples.iter().map(|s| &s["runs"][&c.key]).collect();
        let ok: Vec<&&Value> = runs.iter().filter(|r| r["unstable"] != json!(true)).collect();
        let col = |m: &str| ok.iter().map(|r| r[m].as_f64().unwrap_or(f64::NAN)).collect::<Vec<_>>();
        let t_s = ok.iter().map(|r| r["t_s"].as_f64().unwrap_or(TRIAL_SECONDS)).collect();
        let share = |f: &dyn Fn(&Value) -> bool| 100.0 * runs.iter().filter(|r| f(r)).count() as f64 / n.max(1) as f64;
        let mut s = json!({
            "J_e": spread(col("J_e")), "E_ss": spread(col("E_ss")), "OS": spread(col("OS")), "t_s": spread(t_s),
            "unstable_pct": share(&|r| r["unstable"] == json!(true)),
            "saturated_pct": share(&|r| r["saturated"] == json!(true)),
            "unsettled_pct": share(&|r| r["unsettled"] == json!(true)),
            "limit_cycle_pct": share(&|r| r["limit_cycle"] == json!(true)),
        });
        let (source, law) = c.key.split_once('/').unwrap_or(("", ""));
        if law != "lqi" {
            let lqi = format!("{source}/lqi");
            let costs = |k: &str| samples.iter().map(|x| super::paired::cost(&x["runs"][k])).collect::<Vec<_>>();
            s["vs_lqi"] = super::paired::compare(&costs(&c.key), &costs(&lqi), stream + 10 * ci as u64);
        }
        out.insert(c.key.clone(), s);
    }
    json!({"samples": n, "controllers": nest(out)})
}

/// The quantile `q` of sorted `v` by the nearest rank (the smallest value with at least q of
/// the samples at or below it).
fn quantile(v: &[f64], q: f64) -> f64 {
    super::stats::quantile(v, q)
}

/// {"tuned/lqi": x, ...} as {"tuned": {"lqi": x, ...}, ...} (JSON pointers need no escapes).
pub fn nest(flat: serde_json::Map<String, Value>) -> Value {
    let mut out = serde_json::Map::new();
    for (k, v) in flat {
        let (a, b) = k.split_once('/').unwrap_or((k.as_str(), ""));
        let entry = out.entry(a.to_string()).or_insert_with(|| json!({}));
        entry[b] = v;
    }
    Value::Object(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sample is its index's: the same drawn alone or among others, inside the ranges, and
    /// different from its neighbour.
    #[test]
    fn samples_are_seeded_per_index_and_inside_the_ranges() {
        let kt = 0.20706;
        let all: Vec<Sample> = (0..500).map(|i| Sample::draw(i, kt)).collect();
        assert_eq!(Sample::draw(137, kt), all[137]);
        assert_ne!(all[0], all[1]);
        let a = MotorArm::TABLE1;
        for s in &all {
            for (x, nominal) in s.arm.iter().zip([kt, a.j, a.b, a.k]) {
                assert!((0.8 * nominal..1.2 * nominal).contains(x), "{s:?}");
            }
            assert!((0.0..0.2).contains(&s.m_p) && (0.0..0.1).contains(&s.tau_s) && (0..=2).contains(&s.delay));
        }
        // Each delay is drawn about a third of the time.
        for d in 0..=2 {
            let k = all.iter().filter(|s| s.delay == d).count();
            assert!((120..=215).contains(&k), "delay {d}: {k} of 500");
        }
    }

    #[test]
    fn quantiles_by_the_nearest_rank() {
        let v: Vec<f64> = (1..=20).map(f64::from).collect();
        assert_eq!(quantile(&v, 0.5), 10.0);
        assert_eq!(quantile(&v, 0.95), 19.0);
        assert_eq!(quantile(&v, 1.0), 20.0);
        assert_eq!(quantile(&v, 0.0), 1.0);
        let s = spread(vec![3.0, f64::NAN, 1.0, 2.0]);
        assert_eq!((s["n"].as_u64(), s["worst"].as_f64(), s["best"].as_f64()), (Some(3), Some(3.0), Some(1.0)));
    }
}
