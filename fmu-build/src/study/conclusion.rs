//! The study's conclusion as claims (../shared/CLAIMS.md, issue 36.7): each a sentence
//! written from study.json's numbers, quoting each with its interval or replicate spread
//! (`claims::g4`), with a verdict word ("lower", "higher", "helps", ...) only where the interval
//! excludes 0 and the study is the full one; a tie is called a tie, and a quick study says it
//! cannot decide. The claim's numbers are the ones it quotes, so a test recomputes each
//! predicate from study.json.

use serde_json::Value;

use crate::claims::{g4, Claim};

pub(super) const FORMS: [&str; 3] = ["recursive", "output_modulation", "increment"];

/// A number of study.json (NaN when absent).
pub(super) fn num(doc: &Value, key: &str) -> f64 {
    doc.pointer(key).and_then(Value::as_f64).unwrap_or(f64::NAN)
}

/// How the report names a contender.
pub(super) fn label(c: &str) -> &str {
    match c {
        "lqi" => "the LQI",
        "lqi_aw" => "the LQI-AW",
        "recursive" => "the LQ-RVI (recursive)",
        "output_modulation" => "the LQ-RVI (output modulation)",
        "increment" => "the LQ-RVI (increment)",
        other => other,
    }
}

/// An interval of study.json (`{"value", "ci95": [lo, hi], "verdict"}`) at `key`.
pub(super) struct Iv {
    pub value: f64,
    pub lo: f64,
    pub hi: f64,
    pub verdict: String,
}

pub(super) fn iv(doc: &Value, key: &str) -> Iv {
    Iv {
        value: num(doc, &format!("{key}/value")),
        lo: num(doc, &format!("{key}/ci95/0")),
        hi: num(doc, &format!("{key}/ci95/1")),
        verdict: doc.pointer(&format!("{key}/verdict")).and_then(Value::as_str).unwrap_or("tie").to_string(),
    }
}

impl Iv {
    /// "x [lo, hi]" (an end study.json leaves null, with the estimate there, is unbounded).
    pub fn text(&self) -> String {
        format!("{} [{}, {}]", g4(self.value), g4(self.lo_or_inf()), g4(self.hi_or_inf()))
    }

    fn lo_or_inf(&self) -> f64 {
        if self.lo.is_nan() && !self.value.is_nan() {
            f64::NEG_INFINITY
        } else {
            self.lo
        }
    }

    fn hi_or_inf(&self) -> f64 {
        if self.hi.is_nan() && !self.value.is_nan() {
            f64::INFINITY
        } else {
            self.hi
        }
    }

    /// The interval's numbers into `c` under `name`.
    pub fn cite(&self, c: Claim, name: &str) -> Claim {
        c.with(name, self.value).with(&format!("{name}.lo"), self.lo).with(&format!("{name}.hi"), self.hi)
    }
}

/// A margin (> 0: cheaper) in words: "x % lower [lo, hi]", "x % higher [..]", "a tie (x %
/// [lo, hi])"; in a quick study no verdict word.
pub(super) fn margin_words(m: &Iv, quick: bool) -> String {
    if quick {
        return format!("{} % [{}, {}]", g4(m.value), g4(m.lo), g4(m.hi));
    }
    match m.verdict.as_str() {
        "better" => format!("{} % lower [{}, {}]", g4(m.value), g4(m.lo), g4(m.hi)),
        "worse" => format!("{} % higher [{}, {}]", g4(-m.value), g4(-m.hi), g4(-m.lo)),
        _ => format!("a tie ({} % [{}, {}] holds 0)", g4(m.value), g4(m.lo), g4(m.hi)),
    }
}

/// An effect (> 0: switching the term off costs) in words, with the range over the replicates
/// (`range`: min, max).
fn effect_words(e: &Iv, range: Effects, spread_pct: f64, quick: bool) -> String {
    // The signs beside the t interval: per-replicate effects are skewed (most near 0, a few
    // large), so how many replicates agree says what the mean alone does not.
    let spread = format!(
        "per replicate {} % to {} %, > 0 in {} and < 0 in {} of {}",
        g4(range.0),
        g4(range.1),
        range.2,
        range.3,
        range.4
    );
    if quick {
        return format!("{} % ({spread})", e.text());
    }
    // An effect outside its interval's doubt but smaller than the searches' own spread is real
    // at that optimum and too small to choose a design by: say so.
    let small = if e.value.abs() < spread_pct {
        format!(", smaller than the replicate spread of {} %", g4(spread_pct))
    } else {
        String::new()
    };
    match e.verdict.as_str() {
        "better" => format!("costs {} % ({spread}){small}", e.text()),
        "worse" => format!(
            "saves {} % ({spread}){small}",
            Iv { value: -e.value, lo: -e.hi, hi: -e.lo, verdict: String::new() }.text()
        ),
        _ => format!("has no effect outside the replicates' doubt ({} % holds 0; {spread})", e.text()),
    }
}

/// Per-replicate effects at a key: smallest, largest, how many > 0, how many < 0, how many.
type Effects = (f64, f64, usize, usize, usize);

/// The per-replicate effects at `key` (its effects_pct), summarised.
fn effect_range(doc: &Value, key: &str) -> Effects {
    let v: Vec<f64> = doc
        .pointer(&format!("{key}/effects_pct"))
        .and_then(Value::as_array)
        .map(|a| a.iter().filter_map(Value::as_f64).collect())
        .unwrap_or_default();
    if v.is_empty() {
        return (f64::NAN, f64::NAN, 0, 0, 0);
    }
    let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(x, y), &e| (x.min(e), y.max(e)));
    (lo, hi, v.iter().filter(|e| **e > 0.0).count(), v.iter().filter(|e| **e < 0.0).count(), v.len())
}

fn case_name(case: &str) -> &str {
    match case {
        "step" => "on the step (J_e)",
        "step_net" => "on the step with J_net (J_e net of the holding voltage)",
        "smooth" => "on the smooth reference (J_e)",
        other => other,
    }
}

/// Per plant and case: each contender against the LQI, and each LQ-RVI against the LQI-AW.
fn margins(doc: &Value, plant: &str, case: &str, quick: bool) -> Vec<Claim> {
    let base = format!("/plants/{plant}/cases/{case}");
    let n = num(doc, "/budget/replicates");
    let k = num(doc, "/budget/main/k_max");
    let lqi_spread = num(doc, &format!("{base}/contenders/lqi/cost/spread_pct"));
    let mut c = Claim::new(format!("margins:{plant}:{case}"), String::new())
        .with("replicates", n)
        .with("k_max", k)
        .with("lqi.spread_pct", lqi_spread);
    let parts: Vec<String> = ["lqi_aw", "recursive", "output_modulation", "increment"]
        .iter()
        .map(|x| {
            let m = iv(doc, &format!("{base}/vs_lqi_pct/{x}"));
            c = m.cite(c.clone(), &format!("{x}.vs_lqi"));
            format!("{} {}", label(x), margin_words(&m, quick))
        })
        .collect();
    c.text = format!(
        "On the {plant} plant {}, each contender tuned by {} independent searches of {} trials each (the LQI's tuned \
         cost spreads by {} % between them), against the LQI: {}.",
        case_name(case),
        g4(n),
        g4(k),
        g4(lqi_spread),
        parts.join("; ")
    );
    let mut r = Claim::new(format!("rival:{plant}:{case}"), String::new())
        .with("lqi_aw.spread_pct", num(doc, &format!("{base}/contenders/lqi_aw/cost/spread_pct")));
    let parts: Vec<String> = FORMS
        .iter()
        .map(|x| {
            let m = iv(doc, &format!("{base}/vs_lqi_aw_pct/{x}"));
            r = m.cite(r.clone(), &format!("{x}.vs_lqi_aw"));
            format!("{} {}", label(x), margin_words(&m, quick))
        })
        .collect();
    r.text = format!(
        "Against the rival an engineer would pick, the LQI with anti-windup (clamping, tuned the same way; its cost \
         spreads by {} %), on the {plant} plant {}: {}.",
        g4(num(doc, &format!("{base}/contenders/lqi_aw/cost/spread_pct"))),
        case_name(case),
        parts.join("; ")
    );
    vec![c, r]
}

/// Per plant and case: every ablation's effect with its interval, the replicate spread, and
/// how much the term acted.
fn effects(doc: &Value, plant: &str, case: &str, quick: bool) -> Claim {
    let base = format!("/plants/{plant}/cases/{case}/contenders");
    let mut c = Claim::new(format!("effects:{plant}:{case}"), String::new());
    let mut parts = Vec::new();
    for f in FORMS {
        let e = format!("{base}/{f}/effects");
        let (mk, bk) = (format!("{e}/modulator_off"), format!("{e}/braking_off"));
        let (m, b) = (iv(doc, &format!("{mk}/mean_pct")), iv(doc, &format!("{bk}/mean_pct")));
        let (mr, br) = (effect_range(doc, &mk), effect_range(doc, &bk));
        let (mp, ms) =
            (num(doc, &format!("{mk}/activity/m_below_0_99_pct")), num(doc, &format!("{mk}/activity/m_below_0_99_s")));
        let bp = num(doc, &format!("{bk}/activity/brk_pct"));
        let (m_least, brk_peak) =
            (num(doc, &format!("{mk}/activity/m_min")), num(doc, &format!("{bk}/activity/ka_brk_peak")));
        c = c.with(&format!("{f}.m_min"), m_least).with(&format!("{f}.ka_brk_peak"), brk_peak);
        let spread = num(doc, &format!("{base}/{f}/cost/spread_pct"));
        c = m.cite(c, &format!("{f}.modulator"));
        c = b.cite(c, &format!("{f}.braking"));
        c = c.with(&format!("{f}.modulator.min"), mr.0).with(&format!("{f}.modulator.max"), mr.1);
        c = c.with(&format!("{f}.braking.min"), br.0).with(&format!("{f}.braking.max"), br.1);
        c = c
            .with(&format!("{f}.modulator.positive"), mr.2 as f64)
            .with(&format!("{f}.modulator.negative"), mr.3 as f64);
        c = c.with(&format!("{f}.braking.positive"), br.2 as f64).with(&format!("{f}.braking.negative"), br.3 as f64);
        c = c.with(&format!("{f}.m_pct"), mp).with(&format!("{f}.m_s"), ms).with(&format!("{f}.brk_pct"), bp);
        c = c.with(&format!("{f}.spread_pct"), spread);
        parts.push(format!(
            "under {f}, switching the modulator off {} (m < 0.99 on {} % of the samples, {} s; m's least value over the \
             replicates {}) and the braking term off {} (|Ka brk| >= 1e-4 rad on {} % of the samples, its peak {} rad), beside \
             a replicate spread of {} %",
            effect_words(&m, mr, spread, quick),
            g4(mp),
            g4(ms),
            g4(m_least),
            effect_words(&b, br, spread, quick),
            g4(bp),
            g4(brk_peak),
            g4(spread)
        ));
    }
    let ak = format!("{base}/lqi_aw/effects/anti_windup_off");
    let a = iv(doc, &format!("{ak}/mean_pct"));
    let ar = effect_range(doc, &ak);
    c = a.cite(c, "lqi_aw.anti_windup");
    c = c.with("lqi_aw.anti_windup.min", ar.0).with("lqi_aw.anti_windup.max", ar.1);
    let held = num(doc, &format!("{ak}/activity/integral_held_pct"));
    let aw_spread = num(doc, &format!("{base}/lqi_aw/cost/spread_pct"));
    c = c.with("lqi_aw.held_pct", held).with("lqi_aw.spread_pct", aw_spread);
    c.text = format!(
        "Ablations at each optimum, at the same Q, on the {plant} plant {} (J off over J at the optimum - 1, mean over the \
         replicates): {}; for the LQI-AW, switching the anti-windup off {} (its integral held on {} % of the samples), \
         beside a replicate spread of {} %.",
        case_name(case),
        parts.join("; "),
        effect_words(&a, ar, aw_spread, quick),
        g4(held),
        g4(aw_spread)
    );
    c
}

/// Per plant and case: the bounds optima sit on where the end may bind, and what lies beyond.
fn bounds(doc: &Value, plant: &str, case: &str) -> Option<Claim> {
    let hits = doc.pointer(&format!("/plants/{plant}/cases/{case}/bounds_hit")).and_then(Value::as_array)?;
    let open: Vec<&Value> = hits.iter().filter(|h| h["reason"].is_null()).collect();
    let lower = open.iter().filter(|h| h["beyond"]["lower_than_optimum"].as_bool() == Some(true)).count();
    let mut by: std::collections::BTreeMap<String, usize> = std::collections::BTreeMap::new();
    for h in &open {
        let k = format!(
            "{} {} at its {} end",
            label(h["contender"].as_str().unwrap_or("")),
            h["parameter"].as_str().unwrap_or(""),
            h["end"].as_str().unwrap_or("")
        );
        *by.entry(k).or_default() += 1;
    }
    let list: Vec<String> = by.iter().map(|(k, n)| format!("{k} ({n})")).collect();
    let closed = hits.len() - open.len();
    let c = Claim::new(format!("bounds:{plant}:{case}"), String::new())
        .with("open", open.len() as f64)
        .with("closed", closed as f64);
    Some(if open.is_empty() {
        let text = format!(
            "On the {plant} plant {} no optimum ({} of {}) sits on an end of an axis that may bind ({} on an end that is \
             no choice of ours: a state unweighted, or an RVI term all but off, beyond which lies its ablation).",
            case_name(case),
            open.len(),
            hits.len(),
            closed
        );
        Claim { text, ..c }
    } else {
        let text = format!(
            "On the {plant} plant {}, {} optima sit on an axis's end that may bind: {}; one tenth of the axis beyond, the \
             cost is lower in {} of them (the optimum lies beyond the range there); {} more sit on an end that is no \
             choice of ours.",
            case_name(case),
            open.len(),
            list.join(", "),
            lower,
            closed
        );
        Claim { text, ..c.with("beyond_lower", lower as f64) }
    })
}

/// Per plant: the margins of every contender's best step design.
fn stability_margins(doc: &Value, plant: &str) -> Claim {
    let mut c = Claim::new(format!("stability_margins:{plant}"), String::new());
    let parts: Vec<String> = ["lqi", "lqi_aw", "recursive", "output_modulation", "increment"]
        .iter()
        .map(|x| {
            let m = format!("/plants/{plant}/cases/step/contenders/{x}/best/margins");
            let (g, p, d) = (
                num(doc, &format!("{m}/gain_up_db")),
                num(doc, &format!("{m}/phase_deg")),
                num(doc, &format!("{m}/delay_ms")),
            );
            let rho = num(doc, &format!("{m}/spectral_radius"));
            if rho >= 1.0 {
                c = c.clone().with(&format!("{x}.spectral_radius"), rho);
                return format!("{} unstable in the linearisation (largest |eigenvalue| {})", label(x), g4(rho));
            }
            c = c.clone().with(&format!("{x}.phase_deg"), p).with(&format!("{x}.delay_ms"), d);
            let gain = if g.is_finite() {
                c = c.clone().with(&format!("{x}.gain_db"), g);
                format!("{} dB", g4(g))
            } else {
                "no gain crossing below Nyquist".to_string()
            };
            format!("{} {gain}, {} deg, {} ms", label(x), g4(p), g4(d))
        })
        .collect();
    // A delay margin under one sample: one more sample of delay (a slower master, a sensor's
    // latency) destabilises the design; the Monte Carlo's sensor delay of 1-2 samples tries it.
    let sample_ms = 1e3 * crate::run::STEP;
    let fragile: Vec<&str> = ["lqi", "lqi_aw", "recursive", "output_modulation", "increment"]
        .into_iter()
        .filter(|x| num(doc, &format!("/plants/{plant}/cases/step/contenders/{x}/best/margins/delay_ms")) < sample_ms)
        .collect();
    c = c.with("sample_ms", sample_ms).with("under_one_sample", fragile.len() as f64);
    let warning = if fragile.is_empty() {
        format!("; every delay margin exceeds one sample ({} ms)", g4(sample_ms))
    } else {
        format!(
            "; {} of them ({}) have less delay margin than one sample ({} ms): one more sample of delay destabilises them",
            fragile.len(),
            fragile.iter().map(|x| label(x)).collect::<Vec<_>>().join(", "),
            g4(sample_ms)
        )
    };
    c.text = format!(
        "Gain, phase and delay margins of the best step designs on the {plant} plant's linearisation at 60 deg (with its \
         sensor path and one sample of delay; the RVI terms vanish there): {}{warning}.",
        parts.join("; ")
    );
    c
}

/// Per plant: the step designs' margins over the LQI re-measured on other costs.
fn reevaluated(doc: &Value, plant: &str, quick: bool) -> Claim {
    let base = format!("/plants/{plant}/cases/step/reevaluated_vs_lqi_pct");
    let mut c = Claim::new(format!("reevaluated:{plant}"), String::new());
    let mut parts = Vec::new();
    for x in ["lqi_aw", "recursive", "output_modulation", "increment"] {
        let per: Vec<String> = super::summary::REEVALUATED[1..]
            .iter()
            .map(|m| {
                let i = iv(doc, &format!("{base}/{x}/{m}"));
                c = i.cite(c.clone(), &format!("{x}.{m}"));
                format!("{m} {}", margin_words(&i, quick))
            })
            .collect();
        parts.push(format!("{}: {}", label(x), per.join(", ")));
    }
    let hold = num(doc, &format!("/plants/{plant}/hold_voltage"));
    let je = num(doc, &format!("/plants/{plant}/cases/step/contenders/lqi/best/measures/J_e"));
    let share = 100.0 * hold * hold * crate::tune::cost::TRIAL_SECONDS / je;
    c = c.with("hold_voltage", hold).with("hold_share_pct", share);
    c.text = format!(
        "Which cost a verdict holds for, on the {plant} plant: holding 60 deg takes {} V, whose square over the 40 s is {} % \
         of the best LQI's J_e, which no controller can change; the step designs measured on other costs (not retuned), \
         against the LQI's: {}.",
        g4(hold),
        g4(share),
        parts.join("; ")
    );
    c
}

/// Per plant and reading: Table 2's direction for the best designs (single runs, no interval).
fn table2(doc: &Value, plant: &str) -> Vec<Claim> {
    let rows = doc.pointer(&format!("/plants/{plant}/table2")).and_then(Value::as_array).cloned().unwrap_or_default();
    FORMS
        .iter()
        .map(|f| {
            let judged: Vec<&Value> = rows.iter().filter(|r| r[*f]["improvement_pct"].is_number() && r["paper_improvement_pct"].is_number()).collect();
            let agree = judged
                .iter()
                .filter(|r| {
                    let (s, p) = (r[*f]["improvement_pct"].as_f64().unwrap_or(0.0), r["paper_improvement_pct"].as_f64().unwrap_or(0.0));
                    s.abs() > 1e-9 && s.signum() == p.signum()
                })
                .count();
            Claim::new(
                format!("table2:{plant}:{f}"),
                format!(
                    "Table 2's direction (LQ-RVI better, as the article reports) holds in {agree} of {} rows for the best step \
                     designs on the {plant} plant under {f} (one run each: no interval).",
                    judged.len()
                ),
            )
            .with("agree", agree as f64)
            .with("judged", judged.len() as f64)
        })
        .collect()
}

/// Per plant: the braking term on the references that excite it, its absence on steps, and the
/// modulator and the anti-windup on steps that do not saturate.
fn references(doc: &Value, plant: &str, quick: bool) -> Vec<Claim> {
    let refs =
        doc.pointer(&format!("/plants/{plant}/references")).and_then(Value::as_array).cloned().unwrap_or_default();
    let effect = |r: &Value, c: &str, a: &str| {
        let (on, off) = (r["designs"][c]["measures"]["J_e"].as_f64(), r["designs"][c]["ablation"][a]["J_e"].as_f64());
        on.zip(off).map_or(f64::NAN, |(on, off)| 100.0 * (off - on) / on)
    };
    let mut out = Vec::new();
    let smooth: Vec<&Value> = refs.iter().filter(|r| r["kind"] == "smooth").collect();
    if !smooth.is_empty() {
        let mut c = Claim::new(format!("braking:{plant}"), String::new());
        let parts: Vec<String> = FORMS
            .iter()
            .map(|f| {
                let e: Vec<f64> = smooth.iter().map(|r| effect(r, f, "braking_off")).collect();
                let acts: Vec<f64> =
                    smooth.iter().filter_map(|r| r["designs"][*f]["measures"]["brk_pct"].as_f64()).collect();
                let (lo, hi) = e.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
                let amax = acts.iter().copied().fold(0.0, f64::max);
                c = c
                    .clone()
                    .with(&format!("{f}.min_pct"), lo)
                    .with(&format!("{f}.max_pct"), hi)
                    .with(&format!("{f}.brk_pct_max"), amax);
                format!("under {f} {} % to {} % (braking on up to {} % of the samples)", g4(lo), g4(hi), g4(amax))
            })
            .collect();
        let step_brk = ["step", "step_net"]
            .iter()
            .flat_map(|case| {
                FORMS.iter().flat_map(move |f| {
                    doc.pointer(&format!("/plants/{plant}/cases/{case}/contenders/{f}/replicates"))
                        .and_then(Value::as_array)
                        .into_iter()
                        .flatten()
                        .filter_map(|r| r["optimum"]["measures"]["brk_pct"].as_f64())
                })
            })
            .fold(0.0, f64::max);
        c = c.with("step_brk_pct_max", step_brk);
        c.text = format!(
            "On the {plant} plant the braking term is {} on the steps (|Ka brk| >= 1e-4 rad on at most {} % of any step \
             optimum's samples: a step's backward-difference rate and acceleration never have opposite signs, so A to F \
             cannot answer whether it helps); on {} smooth references ({}) the smooth designs' J_e with it switched off \
             changes by {}{}.",
            if step_brk == 0.0 { "never excited" } else { "excited" },
            g4(step_brk),
            smooth.len(),
            smooth
                .iter()
                .map(|r| format!("{} deg through a {} s prefilter", g4(num(r, "/deg")), g4(num(r, "/tau_s"))))
                .collect::<Vec<_>>()
                .join(", "),
            parts.join(", "),
            if quick { " (quick study: no verdict)" } else { " (one run each: a change within the smooth searches' spread is no effect)" }
        );
        out.push(c);
    }
    let steps: Vec<&Value> = refs.iter().filter(|r| r["kind"] == "step").collect();
    if !steps.is_empty() {
        let mut c = Claim::new(format!("small_steps:{plant}"), String::new());
        let parts: Vec<String> = steps
            .iter()
            .map(|r| {
                let deg = r["deg"].as_f64().unwrap_or(f64::NAN);
                let sat = r["designs"]["lqi"]["measures"]["saturated_pct"].as_f64().unwrap_or(f64::NAN);
                let aw = effect(r, "lqi_aw", "anti_windup_off");
                let mods: Vec<String> = FORMS
                    .iter()
                    .map(|f| {
                        let e = effect(r, f, "modulator_off");
                        c = c.clone().with(&format!("{deg}.{f}.modulator_pct"), e);
                        format!("{} % under {f}", g4(e))
                    })
                    .collect();
                c = c.clone().with(&format!("{deg}.lqi.saturated_pct"), sat).with(&format!("{deg}.anti_windup_pct"), aw);
                format!(
                    "{} deg (the LQI saturated on {} % of the samples): the modulator off changes J_e by {}, the anti-windup off by {} %",
                    g4(deg),
                    g4(sat),
                    mods.join(", "),
                    g4(aw)
                )
            })
            .collect();
        c.text = format!(
            "On steps that saturate the actuator less, the step designs on the {plant} plant (one run each): {}.",
            parts.join("; ")
        );
        out.push(c);
    }
    out
}

/// The friction sweep: at each level, each contender against the LQI.
fn sweep(doc: &Value, quick: bool) -> Vec<Claim> {
    let levels = doc.pointer("/sweep/levels").and_then(Value::as_array).cloned().unwrap_or_default();
    let n = num(doc, "/budget/sweep_replicates");
    levels
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let tau = l["tau_s"].as_f64().unwrap_or(f64::NAN);
            let mut c = Claim::new(format!("sweep:{i}"), String::new()).with("tau_s", tau).with("replicates", n);
            let parts: Vec<String> = ["lqi_aw", "recursive", "output_modulation", "increment"]
                .iter()
                .map(|x| {
                    let m = iv(doc, &format!("/sweep/levels/{i}/vs_lqi_pct/{x}"));
                    c = m.cite(c.clone(), &format!("{x}.vs_lqi"));
                    format!("{} {}", label(x), margin_words(&m, quick))
                })
                .collect();
            c.text = format!(
                "At stiction {} N m (Coulomb 0.6 of it) on the rig-like plant, each contender tuned by {} searches (their \
                 parameters in study.json), against the LQI: {}.",
                g4(tau),
                g4(n),
                parts.join("; ")
            );
            c
        })
        .collect()
}

/// The verdict (full study) or the reason there is none (quick).
fn verdict(doc: &Value, quick: bool) -> Claim {
    if quick {
        return Claim::new(
            "verdict",
            "No verdict: this is the quick study (two replicates of a few trials per search, for the test suite); only \
             the full study's intervals can say whether the rate-varying integral helps.",
        );
    }
    // Against the better of the two rivals: better only where the LQ-RVI is cheaper than both
    // the LQI and the LQI-AW outside the intervals, worse where it is dearer than either.
    let (mut better, mut worse, mut tie, mut own) = (0usize, 0usize, 0usize, 0usize);
    let plants: Vec<String> = doc["plants"].as_object().map(|m| m.keys().cloned().collect()).unwrap_or_default();
    for p in &plants {
        for (case, ..) in super::CASES {
            for f in FORMS {
                let base = format!("/plants/{p}/cases/{case}");
                let (l, a) = (
                    iv(doc, &format!("{base}/vs_lqi_pct/{f}")).verdict,
                    iv(doc, &format!("{base}/vs_lqi_aw_pct/{f}")).verdict,
                );
                if l == "worse" || a == "worse" {
                    worse += 1;
                } else if l == "better" && a == "better" {
                    better += 1;
                    if iv(doc, &format!("{base}/contenders/{f}/effects/modulator_off/mean_pct")).verdict == "better" {
                        own += 1;
                    }
                } else {
                    tie += 1;
                }
            }
        }
    }
    let total = better + worse + tie;
    let own_text = format!(
        "in {own} of those {better} the modulator's own effect (switched off at the same Q) is measurable, so the rest \
         of the margin is the LQ-RVI's Q, not its rate-varying integral"
    );
    let text = if better > 0 && worse == 0 {
        format!(
            "Verdict: against the better of the LQI and the LQI with anti-windup, each tuned the same way, the LQ-RVI is \
             cheaper outside the searches' error in {better} of {total} comparisons (plant, case, reading) and a tie in the \
             other {tie}; {own_text}."
        )
    } else if better == 0 && worse == 0 {
        format!(
            "Verdict: against the better of the LQI and the LQI with anti-windup, each tuned the same way, the LQ-RVI is a \
             tie in all {total} comparisons (plant, case, reading): within the searches' error the rate-varying integral \
             does not beat the rivals an engineer would pick."
        )
    } else {
        format!(
            "Verdict: against the better of the LQI and the LQI with anti-windup, each tuned the same way, the LQ-RVI is \
             cheaper in {better}, dearer in {worse} and a tie in {tie} of {total} comparisons (plant, case, reading, each \
             outside the searches' error or a tie); {own_text}."
        )
    };
    // The scope: which plants, costs and trials the verdict counts, and what it does not.
    let text = format!(
        "{text} Its scope: the nominal linear and rig-like plants, each with the tuning cost of its case (J_e on \
         experiment A's step, J_net on the same step, J_e on the smooth reference), {} replicated searches per \
         contender; under model error and along the sensor sweeps the claims above stand on their own.",
        g4(num(doc, "/budget/replicates"))
    );
    Claim::new("verdict", text)
        .with("better", better as f64)
        .with("worse", worse as f64)
        .with("tie", tie as f64)
        .with("modulator_measurable", own as f64)
}

/// The claims, in reading order.
pub fn claims(doc: &Value) -> Vec<Claim> {
    let quick = doc["quick"].as_bool() == Some(true);
    let plants: Vec<String> = doc["plants"].as_object().map(|m| m.keys().cloned().collect()).unwrap_or_default();
    let mut out = Vec::new();
    for p in &plants {
        for (case, ..) in super::CASES {
            out.extend(margins(doc, p, case, quick));
            out.push(effects(doc, p, case, quick));
            out.extend(bounds(doc, p, case));
        }
        out.push(stability_margins(doc, p));
        out.push(reevaluated(doc, p, quick));
        out.extend(table2(doc, p));
        out.extend(references(doc, p, quick));
    }
    out.extend(sweep(doc, quick));
    out.extend(super::conclusion_robust::robustness(doc));
    out.extend(super::conclusion_robust::sensors(doc));
    out.push(verdict(doc, quick));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn margin(v: f64, lo: f64, hi: f64) -> Value {
        let verdict = if lo > 0.0 {
            "better"
        } else if hi < 0.0 {
            "worse"
        } else {
            "tie"
        };
        json!({"value": v, "ci95": [lo, hi], "verdict": verdict})
    }

    fn doc(rival: [(f64, f64, f64); 3], quick: bool) -> Value {
        let vs = |m: Value| json!({"lqi_aw": m.clone(), "recursive": m.clone(), "output_modulation": m.clone(), "increment": m});
        let aw = json!({"recursive": margin(rival[0].0, rival[0].1, rival[0].2), "output_modulation": margin(rival[1].0, rival[1].1, rival[1].2),
                        "increment": margin(rival[2].0, rival[2].1, rival[2].2)});
        let case =
            json!({"vs_lqi_pct": vs(margin(1.0, -0.5, 2.5)), "vs_lqi_aw_pct": aw, "contenders": {}, "bounds_hit": []});
        json!({"quick": quick, "budget": {"replicates": 5, "main": {"k_max": 300}},
               "plants": {"linear": {"cases": {"step": case.clone(), "step_net": case.clone(), "smooth": case}}}})
    }

    #[test]
    fn verdicts_follow_the_intervals_and_ties_are_ties() {
        let d = doc([(2.0, 0.5, 3.5), (0.1, -1.0, 1.2), (-3.0, -4.0, -2.0)], false);
        let c = claims(&d);
        let rival = c.iter().find(|c| c.id == "rival:linear:step").expect("rival claim");
        assert!(rival.text.contains("recursive) 2 % lower [0.5, 3.5]"), "{}", rival.text);
        assert!(rival.text.contains("output modulation) a tie (0.1 % [-1, 1.2] holds 0)"), "{}", rival.text);
        assert!(rival.text.contains("increment) 3 % higher [2, 4]"), "{}", rival.text);
        assert_eq!(rival.numbers["recursive.vs_lqi_aw.lo"], 0.5);
        // Against the better of the two: against the LQI every reading is a tie here.
        let v = c.last().expect("verdict");
        assert!(
            v.text.starts_with("Verdict") && v.text.contains("cheaper in 0, dearer in 3 and a tie in 6"),
            "{}",
            v.text
        );
        let margins = c.iter().find(|c| c.id == "margins:linear:step").expect("margins claim");
        assert!(margins.text.contains("the LQI-AW a tie (1 % [-0.5, 2.5] holds 0)"), "{}", margins.text);
        let all_ties = claims(&doc([(0.1, -1.0, 1.0); 3], false));
        assert!(all_ties.last().expect("verdict").text.contains("a tie in all 9 comparisons"));
        let mut d = doc([(2.0, 0.5, 3.5), (0.1, -1.0, 1.2), (0.1, -1.0, 1.2)], false);
        for case in ["step", "step_net", "smooth"] {
            d["plants"]["linear"]["cases"][case]["vs_lqi_pct"]["recursive"] = margin(2.0, 0.5, 3.5);
        }
        let helps = claims(&d);
        let v = helps.last().expect("verdict");
        assert!(
            v.text.contains("cheaper outside the searches' error in 3 of 9") && v.text.contains("in 0 of those 3"),
            "{}",
            v.text
        );
        // A quick study: no verdict word anywhere, and the last claim says why.
        let q = claims(&doc([(2.0, 0.5, 3.5), (0.1, -1.0, 1.2), (-3.0, -4.0, -2.0)], true));
        assert!(q.last().expect("verdict").text.starts_with("No verdict"));
        for c in &q {
            for word in ["lower [", "higher [", "a tie", "Verdict", "off costs ", "off saves "] {
                assert!(!c.text.contains(word), "{}: {}", c.id, c.text);
            }
        }
    }
}
