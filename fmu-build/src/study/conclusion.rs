//! The conclusion, generated from study.json: each sentence carries the JSON pointers of the
//! numbers it states, so a reader (and the test) can check every one.

use serde_json::Value;

/// One sentence of the conclusion and the study.json keys behind it.
#[derive(Debug, Clone)]
pub struct Sentence {
    /// The text.
    pub text: String,
    /// JSON pointers into study.json.
    pub keys: Vec<String>,
}

pub(super) const FORMS: [&str; 3] = ["recursive", "output_modulation", "increment"];

pub(super) fn num(doc: &Value, key: &str) -> f64 {
    doc.pointer(key).and_then(Value::as_f64).unwrap_or(f64::NAN)
}

/// "12.3 % lower" or "4.5 % higher".
pub(super) fn lower(x: f64) -> String {
    if x >= 0.0 {
        format!("{x:.1} % lower")
    } else {
        format!("{:.1} % higher", -x)
    }
}

pub(super) fn reading(f: &str) -> &str {
    match f {
        "output_modulation" => "output modulation",
        other => other,
    }
}

/// Per trial that excites every term (smooth reference, A-F suite): tuned against tuned, the
/// RVI terms alone, and how often the tuned LQ-RVI braked and modulated.
fn trial_sentences(doc: &Value, plant: &str) -> Vec<Sentence> {
    let mut out = Vec::new();
    for (trial, what) in [
        ("smooth", "On the smooth reference (A's move through the prefilter, its derivatives given)"),
        ("suite", "Over A to F, each weighted equally"),
    ] {
        let p = format!("/plants/{plant}/trials/{trial}/readings");
        if doc.pointer(&p).is_none() {
            continue;
        }
        let mut keys = Vec::new();
        let parts: Vec<String> = FORMS
            .iter()
            .map(|f| {
                let (imp, only) = (format!("{p}/{f}/improvement_pct"), format!("{p}/{f}/rvi_only_removed_pct"));
                let (brk, m) =
                    (format!("{p}/{f}/lqrvi/activity/brk_pct"), format!("{p}/{f}/lqrvi/activity/m_below_0_99_pct"));
                let text = format!(
                    "{} under {} (the RVI terms alone remove {:.1} %; the braking term acts (|Ka brk| >= 1e-4 rad) in {:.1} % of the tuned LQ-RVI's \
                     samples, the modulator in {:.1} %)",
                    lower(num(doc, &imp)),
                    reading(f),
                    num(doc, &only),
                    num(doc, &brk),
                    num(doc, &m)
                );
                keys.extend([imp, only, brk, m]);
                text
            })
            .collect();
        out.push(Sentence {
            text: format!(
                "{what}, on the {plant} plant, tuned against tuned (J_e): the tuned LQ-RVI's is {}.",
                parts.join("; ")
            ),
            keys,
        });
    }
    out
}

/// Does the braking term help on a smooth reference? The most the RVI terms alone remove on
/// that trial, over every plant and reading, with how often that optimum braked.
fn braking_sentence(doc: &Value, plants: &[String]) -> Option<Sentence> {
    let mut best: Option<(f64, String, &str)> = None;
    for plant in plants {
        for f in FORMS {
            let x = num(doc, &format!("/plants/{plant}/trials/smooth/readings/{f}/rvi_only_removed_pct"));
            if x.is_finite() && best.as_ref().is_none_or(|b| x > b.0) {
                best = Some((x, plant.clone(), f));
            }
        }
    }
    let (x, plant, f) = best?;
    let base = format!("/plants/{plant}/trials/smooth/readings/{f}");
    let (only, brk) = (format!("{base}/rvi_only_removed_pct"), format!("{base}/rvi_only/activity/brk_pct"));
    let answer = if x > 1.0 { "it helps there" } else { "it does not help there" };
    Some(Sentence {
        text: format!(
            "Does the braking term help on a smooth reference? The RVI terms alone, tuned on top of the LQI tuned on \
             that reference, remove at most {x:.1} % of its J_e (the {plant} plant under {}, their optimum braking in \
             {:.1} % of the samples): {answer}.",
            reading(f),
            num(doc, &brk)
        ),
        keys: vec![only, brk],
    })
}

/// The sentences, in reading order.
pub fn sentences(doc: &Value) -> Vec<Sentence> {
    let mut out = Vec::new();
    let trials = doc.pointer("/budget/main/k_max").and_then(Value::as_u64).unwrap_or(0);
    let mut best: Option<(f64, String, String)> = None;
    let plants: Vec<String> = doc["plants"].as_object().map(|m| m.keys().cloned().collect()).unwrap_or_default();
    for plant in &plants {
        let p = format!("/plants/{plant}/readings");
        let keys: Vec<String> = FORMS.iter().map(|f| format!("{p}/{f}/improvement_eq40_pct")).collect();
        let parts: Vec<String> = FORMS
            .iter()
            .zip(&keys)
            .map(|(f, k)| format!("{} under the {} reading", lower(num(doc, k)), reading(f)))
            .collect();
        out.push(Sentence {
            text: format!(
                "On the {plant} plant, tuned against tuned (J_e of Eq. 40, {trials} trials each, the same search): \
                 the tuned LQ-RVI's J_e is {}, than the tuned LQI's.",
                parts.join(", ")
            ),
            keys: keys.clone(),
        });
        let only: Vec<String> = FORMS.iter().map(|f| format!("{p}/{f}/rvi_only_removed_pct")).collect();
        let parts: Vec<String> =
            FORMS.iter().zip(&only).map(|(f, k)| format!("{:.1} % under {}", num(doc, k), reading(f))).collect();
        out.push(Sentence {
            text: format!(
                "With the tuned LQI's Q and R fixed, the RVI terms alone (Ka, alpha_max, delta_max) remove {} of its \
                 J_e on the {plant} plant (0 % means the best RVI is no RVI).",
                parts.join(", ")
            ),
            keys: only.clone(),
        });
        let off: Vec<&str> = FORMS
            .iter()
            .copied()
            .filter(|f| {
                doc.pointer(&format!("{p}/{f}/lqrvi_eq40/modulator_off")).and_then(Value::as_bool) == Some(true)
            })
            .collect();
        if !off.is_empty() {
            out.push(Sentence {
                text: format!(
                    "On the {plant} plant the tuned LQ-RVI switched its modulator off (alpha_max at 0, m = 1) under {}: \
                     whatever separates it from the tuned LQI there comes from its Q and R (and the braking term, which \
                     experiment A's step never excites with backward-difference reference derivatives), not from a \
                     rate-varying integral.",
                    off.iter().map(|f| reading(f)).collect::<Vec<_>>().join(" and ")
                ),
                keys: off.iter().map(|f| format!("{p}/{f}/lqrvi_eq40/modulator_off")).collect(),
            });
        }
        let mut so: Vec<String> = FORMS.iter().map(|f| format!("{p}/{f}/improvement_so_pct")).collect();
        let parts: Vec<String> =
            FORMS.iter().zip(&so).map(|(f, k)| format!("{} under {}", lower(num(doc, k)), reading(f))).collect();
        let off_so: Vec<&str> = FORMS
            .iter()
            .copied()
            .filter(|f| doc.pointer(&format!("{p}/{f}/lqrvi_so/modulator_off")).and_then(Value::as_bool) == Some(true))
            .collect();
        let note = if off_so.is_empty() {
            String::new()
        } else {
            so.extend(off_so.iter().map(|f| format!("{p}/{f}/lqrvi_so/modulator_off")));
            format!(
                " (its modulator switched off under {})",
                off_so.iter().map(|f| reading(f)).collect::<Vec<_>>().join(" and ")
            )
        };
        out.push(Sentence {
            text: format!(
                "With the second cost (settling time plus overshoot, each controller tuned for it), LQ-RVI's is {} on the \
                 {plant} plant{note}.",
                parts.join(", ")
            ),
            keys: so,
        });
        out.extend(trial_sentences(doc, plant));
        for (f, k) in FORMS.iter().zip(&keys) {
            let x = num(doc, k);
            let modulated = !off.contains(f);
            if modulated && best.as_ref().is_none_or(|b| x > b.0) {
                best = Some((x, plant.clone(), (*f).to_string()));
            }
            let rows = doc.pointer(&format!("{p}/{f}/table2")).and_then(Value::as_array).cloned().unwrap_or_default();
            let agree = rows.iter().filter(|r| r["same_direction"].as_bool() == Some(true)).count();
            let judged = rows.iter().filter(|r| r["same_direction"].is_boolean()).count();
            out.push(Sentence {
                text: format!(
                    "Table 2's direction (LQ-RVI better, as the article reports) holds in {agree} of {judged} rows for \
                     the tuned pair on the {plant} plant under {}.",
                    reading(f)
                ),
                keys: vec![format!("{p}/{f}/table2")],
            });
        }
    }
    if let Some(levels) = doc.pointer("/sweep/tau_s").and_then(Value::as_array) {
        let n = levels.len();
        if n >= 2 {
            let top = levels.last().and_then(Value::as_f64).unwrap_or(f64::NAN);
            for f in FORMS {
                let k = format!("/sweep/improvement_eq40_pct/{f}");
                let v: Vec<f64> = doc
                    .pointer(&k)
                    .and_then(Value::as_array)
                    .map(|a| a.iter().map(|x| x.as_f64().unwrap_or(f64::NAN)).collect())
                    .unwrap_or_default();
                let rk = format!("/sweep/rvi_only_removed_pct/{f}");
                let removed: Vec<f64> = doc
                    .pointer(&rk)
                    .and_then(Value::as_array)
                    .map(|a| a.iter().map(|x| x.as_f64().unwrap_or(f64::NAN)).collect())
                    .unwrap_or_default();
                if removed.len() == n {
                    let m = removed.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                    out.push(Sentence {
                        text: format!(
                            "On top of the tuned LQI at each friction level, the RVI terms alone remove at most {m:.1} % \
                             of J_e under {} ({:.1} % at no friction, {:.1} % at {top} N m).",
                            reading(f),
                            removed[0],
                            removed[n - 1]
                        ),
                        keys: vec![rk],
                    });
                }
                if v.len() == n {
                    let (i, m) = v
                        .iter()
                        .enumerate()
                        .fold((0, f64::NEG_INFINITY), |a, (i, &x)| if x > a.1 { (i, x) } else { a });
                    let at = levels[i].as_f64().unwrap_or(f64::NAN);
                    out.push(Sentence {
                        text: format!(
                            "Against friction on the rig-like plant (stiction 0 to {top} N m, Coulomb 0.6 of it), tuned \
                             against tuned under {}: the improvement in J_e goes from {:.1} % to {:.1} % (largest {m:.1} % \
                             at {at} N m).",
                            reading(f),
                            v[0],
                            v[n - 1]
                        ),
                        keys: vec![k],
                    });
                }
            }
        }
    }
    out.extend(braking_sentence(doc, &plants));
    out.extend(super::conclusion_robust::robustness(doc));
    out.extend(super::conclusion_robust::sensors(doc));
    if doc["quick"].as_bool() == Some(true) {
        out.push(Sentence {
            text: "No verdict: this is the quick study (a few trials per search, for the test suite); only the full \
                   study's numbers can answer whether the rate-varying integral helps."
                .into(),
            keys: vec!["/quick".into()],
        });
    } else if let Some((x, plant, f)) = best {
        let key = format!("/plants/{plant}/readings/{f}/improvement_eq40_pct");
        let only = format!("/plants/{plant}/readings/{f}/rvi_only_removed_pct");
        let text = if x > 5.0 && num(doc, &only) > 1.0 {
            format!(
                "Verdict: the rate-varying integral helps where it is tuned as carefully as the LQI: under the {} reading \
                 on the {plant} plant the tuned LQ-RVI lowers J_e by {x:.1} %, and the RVI terms alone remove {:.1} %.",
                reading(&f),
                num(doc, &only)
            )
        } else {
            format!(
                "Verdict: tuned against tuned, no reading on either plant lets LQ-RVI (with its modulator on) beat the \
                 LQI by more than 5 % in J_e (the best: {} under the {} reading on the {plant} plant, the RVI terms alone \
                 removing {:.1} %); the article's large improvements do not reproduce in a fair comparison.",
                lower(x),
                reading(&f),
                num(doc, &only)
            )
        };
        out.push(Sentence { text, keys: vec![key, only] });
    } else if !plants.is_empty() {
        out.push(Sentence {
            text: "Verdict: in every case the tuned LQ-RVI switched its modulator off: the best rate-varying integral \
                   found is none, and the article's improvements do not reproduce in a fair comparison."
                .into(),
            keys: plants
                .iter()
                .flat_map(|p| FORMS.iter().map(move |f| format!("/plants/{p}/readings/{f}/lqrvi_eq40/modulator_off")))
                .collect(),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn doc(imp: [f64; 3], removed: f64, off: bool) -> Value {
        let r = |i: usize| {
            json!({"improvement_eq40_pct": imp[i], "improvement_so_pct": 1.0, "rvi_only_removed_pct": removed,
                   "lqrvi_eq40": {"modulator_off": off}, "table2": [{"same_direction": true}, {"same_direction": false}]})
        };
        json!({"budget": {"main": {"k_max": 7}},
               "plants": {"linear": {"readings": {"recursive": r(0), "output_modulation": r(1), "increment": r(2)}}}})
    }

    #[test]
    fn the_verdict_follows_the_numbers() {
        let helps = sentences(&doc([-3.0, 12.5, 2.0], 8.0, false));
        let v = &helps.last().expect("verdict").text;
        assert!(v.contains("helps") && v.contains("output modulation") && v.contains("12.5 %"), "{v}");
        let fails = sentences(&doc([-3.0, 4.0, 2.0], 8.0, false));
        assert!(fails.last().expect("verdict").text.contains("do not reproduce"));
        // A gain with the modulator off is not the RVI's: no verdict counts it.
        let off = sentences(&doc([20.0, 20.0, 20.0], 8.0, true));
        assert!(off.iter().any(|s| s.text.contains("switched its modulator off")));
        let v = &off.last().expect("verdict").text;
        assert!(v.starts_with("Verdict") && v.contains("switched its modulator off"), "{v}");
        let rows = &helps.iter().find(|s| s.text.contains("Table 2")).expect("table 2 sentence").text;
        assert!(rows.contains("1 of 2 rows"), "{rows}");
    }
}
