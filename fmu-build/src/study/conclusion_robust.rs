//! The conclusion's robustness and sensor sentences (issue 25.5): does the RVI improve the
//! worst case under model error, and where along the sensor sweeps does the modulator stop
//! being harmful. A quick study states its numbers and answers nothing.

use serde_json::Value;

use super::conclusion::{lower, num, reading, Sentence, FORMS};

/// Per plant, the worst cases of both pairs; then the answer (the tuned pairs decide: like
/// with like).
pub fn robustness(doc: &Value) -> Vec<Sentence> {
    let mut out = Vec::new();
    let quick = doc["quick"].as_bool() == Some(true);
    let plants: Vec<String> = doc
        .pointer("/robustness/plants")
        .and_then(Value::as_object)
        .map(|m| m.keys().cloned().collect())
        .unwrap_or_default();
    let mut best: Option<(f64, String, &str)> = None;
    for plant in &plants {
        let base = format!("/robustness/plants/{plant}/controllers");
        let mut keys = vec![format!("/robustness/plants/{plant}/samples")];
        let mut pairs = Vec::new();
        for (source, who) in [("tuned", "the tuned LQ-RVI's"), ("article", "the article's LQ-RVI's")] {
            let parts: Vec<String> = FORMS
                .iter()
                .map(|f| {
                    let (w, b) = (
                        format!("{base}/{source}/{f}/worst_J_e_improvement_pct"),
                        format!("{base}/{source}/{f}/beats_lqi_pct"),
                    );
                    let (x, beats) = (num(doc, &w), num(doc, &b));
                    if source == "tuned" && x.is_finite() && best.as_ref().is_none_or(|m| x > m.0) {
                        best = Some((x, plant.clone(), f));
                    }
                    keys.extend([w, b]);
                    format!("{} under {} (better on {beats:.1} % of the samples)", lower(x), reading(f))
                })
                .collect();
            pairs.push(format!("{who} worst J_e is {} than its LQI's", parts.join(", ")));
        }
        let unstable: Vec<String> = [("tuned", "lqi"), ("article", "lqi")]
            .iter()
            .chain(FORMS.iter().map(|f| ("tuned", *f)).collect::<Vec<_>>().iter())
            .map(|(s, l)| format!("{base}/{s}/{l}/unstable_pct"))
            .collect();
        // The most unstable of them is the number stated.
        let (worst_unstable, most) = unstable
            .into_iter()
            .map(|k| (num(doc, &k), k))
            .fold((f64::NEG_INFINITY, String::new()), |a, b| if b.0 > a.0 { b } else { a });
        keys.push(most);
        out.push(Sentence {
            text: format!(
                "Under model error ({} samples) on the {plant} plant, experiment A: {}; at most {worst_unstable:.1} % of the \
                 samples went unstable for the tuned pair and the article's LQI.",
                num(doc, &format!("/robustness/plants/{plant}/samples")),
                pairs.join("; ")
            ),
            keys,
        });
    }
    if let Some((x, plant, f)) = best {
        let key = format!("/robustness/plants/{plant}/controllers/tuned/{f}/worst_J_e_improvement_pct");
        let answer = if quick {
            "no verdict (quick study)".to_string()
        } else if x > 1.0 {
            format!("yes, by {x:.1} % of the tuned LQI's worst J_e")
        } else {
            "no".to_string()
        };
        out.push(Sentence {
            text: format!(
                "Does the RVI improve the worst case under model error? Tuned against tuned, the best worst case is {} \
                 than the LQI's (the {plant} plant under {}): {answer}.",
                lower(x),
                reading(f)
            ),
            keys: vec![key],
        });
    }
    out
}

/// Per sweep (encoder resolution, sensor delay, dead zone): the points at which the article's
/// LQ-RVI is not worse than the article's LQI (on the step they differ only by the
/// modulator).
pub fn sensors(doc: &Value) -> Vec<Sentence> {
    let mut out = Vec::new();
    let quick = doc["quick"].as_bool() == Some(true);
    let Some(sweeps) = doc.pointer("/sensors/sweeps").and_then(Value::as_object) else { return out };
    let plant = doc.pointer("/sensors/plant").and_then(Value::as_str).unwrap_or("");
    for (what, w) in sweeps {
        let points: Vec<f64> =
            w["points"].as_array().map(|a| a.iter().filter_map(Value::as_f64).collect()).unwrap_or_default();
        let unit = w["unit"].as_str().unwrap_or("");
        let mut keys = Vec::new();
        let mut parts = Vec::new();
        let mut harmless_anywhere = false;
        for f in FORMS {
            let k = format!("/sensors/sweeps/{what}/improvement_pct/article/{f}");
            let v: Vec<f64> = (0..points.len()).map(|i| num(doc, &format!("{k}/{i}"))).collect();
            let ok: Vec<String> =
                points.iter().zip(&v).filter(|(_, y)| **y >= 0.0).map(|(x, _)| format!("{x}")).collect();
            let (lo, hi) = v
                .iter()
                .filter(|y| y.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &y| (a.min(y), b.max(y)));
            harmless_anywhere |= !ok.is_empty();
            let unstable = v.iter().filter(|y| !y.is_finite()).count();
            let also =
                if unstable > 0 { format!(", one of the pair unstable at {unstable} of them") } else { String::new() };
            parts.push(if unstable == v.len() {
                format!("{} unstable at every point (one of the pair)", reading(f))
            } else if ok.is_empty() {
                format!("{} harmful at every point ({:.1} % to {:.1} %{also})", reading(f), -hi, -lo)
            } else {
                format!("{} not harmful at {} {unit}{also}", reading(f), ok.join(", "))
            });
            keys.push(k);
        }
        let (first, last) = (points.first().copied().unwrap_or(f64::NAN), points.last().copied().unwrap_or(f64::NAN));
        let answer = if quick {
            " (quick study: no verdict)".to_string()
        } else if harmless_anywhere {
            String::new()
        } else {
            format!(": the modulator does not stop being harmful anywhere from {first} to {last} {unit}")
        };
        out.push(Sentence {
            text: format!(
                "Along {what} ({first} to {last} {unit}, the {plant} plant, experiment A), the article's LQ-RVI against \
                 the article's LQI (on the step only the modulator separates them; harmful: J_e higher by): {}{answer}.",
                parts.join("; ")
            ),
            keys,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn doc(worst: [f64; 3], quick: bool) -> Value {
        let c = |x: f64| json!({"worst_J_e_improvement_pct": x, "beats_lqi_pct": 50.0, "unstable_pct": 0.0});
        let pair = |w: [f64; 3]| json!({"lqi": {"unstable_pct": 0.0}, "recursive": c(w[0]), "output_modulation": c(w[1]), "increment": c(w[2])});
        json!({"quick": quick, "robustness": {"plants": {"linear": {"samples": 500,
               "controllers": {"tuned": pair(worst), "article": pair([-5.0, -5.0, -5.0])}}}}})
    }

    #[test]
    fn the_worst_case_answer_follows_the_tuned_pairs() {
        let answer = |d: &Value| robustness(d).last().map(|s| s.text.clone()).unwrap_or_default();
        let yes = answer(&doc([-2.0, 3.5, 0.5], false));
        assert!(yes.contains("yes, by 3.5 %") && yes.contains("output modulation"), "{yes}");
        let no = answer(&doc([-2.0, 0.5, 0.9], false));
        assert!(no.ends_with(": no."), "{no}");
        let quick = answer(&doc([-2.0, 3.5, 0.5], true));
        assert!(quick.contains("no verdict (quick study)"), "{quick}");
    }
}
