//! The robustness and sensor sections of study.md (issue 25.3): the Monte Carlo's spread per
//! plant and controller, and the rig-like plant's sensor sweeps.

use std::fmt::Write as _;

use serde_json::Value;

/// Every controller of the robustness runs: the source of its design and its law or reading
/// (the report's rows and the figure's boxes, in this order).
pub const CONTENDERS: [(&str, &str); 10] = [
    ("tuned", "lqi"),
    ("tuned", "lqi_aw"),
    ("tuned", "recursive"),
    ("tuned", "output_modulation"),
    ("tuned", "increment"),
    ("article", "lqi"),
    ("article", "lqi_aw"),
    ("article", "recursive"),
    ("article", "output_modulation"),
    ("article", "increment"),
];

fn f(v: &Value) -> String {
    v.as_f64().map_or("-".into(), |x| {
        if x.abs() >= 100.0 || x.fract() == 0.0 {
            format!("{x:.0}")
        } else {
            format!("{x:.2}")
        }
    })
}

fn pct(v: &Value) -> String {
    v.as_f64().map_or("-".into(), |x| format!("{x:.1}"))
}

/// "tuned LQ-RVI (recursive)", "article's LQI".
pub fn label(source: &str, law: &str) -> String {
    let who = if source == "tuned" { "tuned" } else { "article's" };
    match law {
        "lqi" => format!("{who} LQI"),
        "lqi_aw" => format!("{who} LQI-AW"),
        form => format!("{who} LQ-RVI ({})", form.replace('_', " ")),
    }
}

/// "x [lo, hi]" of an interval.
fn iv(v: &Value) -> String {
    if v.is_null() || v["value"].is_null() {
        return "-".into();
    }
    let g = |x: &Value| x.as_f64().map_or("-".into(), crate::claims::g4);
    format!("{} [{}, {}]", g(&v["value"]), g(&v["ci95"][0]), g(&v["ci95"][1]))
}

/// Appends the robustness and sensor sections; `dir` is where the figures are ("" or
/// "study/").
pub fn section(s: &mut String, doc: &Value, dir: &str) {
    let r = &doc["robustness"];
    if r.is_null() {
        return;
    }
    let _ = writeln!(s, "\n## Robustness: the same controllers on a wrong plant (Monte Carlo, experiment A, 40 s)\n");
    let _ = writeln!(
        s,
        "Each plant's best tuned designs of the step (J_e) and the article's (the calibrated preset's gains: its LQI, the \
         same LQI with anti-windup, its LQ-RVI with Ka 8.18, alpha_max 36.8, delta_max 25.6) run on {} samples of model \
         error (seed {}), every controller on the same samples; the controllers keep their nominal design. Each sample \
         draws:\n",
        r["samples"],
        r["seed"]
    );
    if let Some(ranges) = r["ranges"].as_object() {
        for (k, v) in ranges {
            let _ = writeln!(s, "- {k}: {}", v.as_str().unwrap_or(""));
        }
    }
    let d = &r["definitions"];
    let _ = writeln!(
        s,
        "\nUnsettled: {}. Unstable: {}. Saturated: {}. Statistics: {}. Against its LQI: {}. Verdict: {}.\n",
        d["unsettled"].as_str().unwrap_or(""),
        d["unstable"].as_str().unwrap_or(""),
        d["saturated"].as_str().unwrap_or(""),
        d["statistics"].as_str().unwrap_or(""),
        d["vs_lqi"].as_str().unwrap_or(""),
        d["verdict"].as_str().unwrap_or("")
    );
    let _ = writeln!(s, "![J_e over the Monte Carlo]({dir}robustness.png)\n");
    let plants: Vec<String> = r["plants"].as_object().map(|m| m.keys().cloned().collect()).unwrap_or_default();
    for plant in &plants {
        let p = &r["plants"][plant];
        let _ = writeln!(s, "{plant} plant, {} samples:\n", p["samples"]);
        let _ = writeln!(
            s,
            "| controller | J_e median | J_e p95 | CVaR5 | E_ss median [deg] | OS median [deg] | t_s median [s] | unstable % | \
             limit cycle % | unsettled % | saturated % | J / J_lqi - 1 median % [95 %] | mean % [95 %] | better % | sign test p | only it unstable % | CVaR5 gain % [95 %] | verdict |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
        for (source, law) in CONTENDERS {
            let c = &p["controllers"][source][law];
            let v = &c["vs_lqi"];
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                label(source, law),
                f(&c["J_e"]["median"]),
                f(&c["J_e"]["p95"]),
                f(&v["cvar5"]),
                f(&c["E_ss"]["median"]),
                f(&c["OS"]["median"]),
                f(&c["t_s"]["median"]),
                pct(&c["unstable_pct"]),
                pct(&c["limit_cycle_pct"]),
                pct(&c["unsettled_pct"]),
                pct(&c["saturated_pct"]),
                iv(&v["ratio_median_pct"]),
                iv(&v["ratio_mean_pct"]),
                pct(&v["better_pct"]),
                v["sign_test_p"].as_f64().map_or("-".into(), crate::claims::g4),
                pct(&v["only_this_unstable_pct"]),
                iv(&v["cvar5_gain_pct"]),
                v["verdict"].as_str().unwrap_or("-"),
            );
        }
        let _ = writeln!(s);
    }
    sensors(s, doc, dir);
}

fn sensors(s: &mut String, doc: &Value, dir: &str) {
    let x = &doc["sensors"];
    let Some(sweeps) = x["sweeps"].as_object() else { return };
    let _ = writeln!(
        s,
        "\n## Sensors: encoder resolution, sensor delay, dead zone ({} plant)\n",
        x["plant"].as_str().unwrap_or("")
    );
    let _ = writeln!(
        s,
        "{}. Each cell: the LQ-RVI's J_e improvement over its own pair's LQI in % (> 0: the LQ-RVI better; - : one of \
         the two unstable). On the step the braking term never acts, so the article's pair differs only by the \
         modulator (and the tuned designs by their Q as well). One run per point.\n",
        x["trial"].as_str().unwrap_or("")
    );
    let _ = writeln!(s, "![the sensor sweeps]({dir}sensors.png)\n");
    for (what, w) in sweeps {
        let points = w["points"].as_array().cloned().unwrap_or_default();
        let unit = w["unit"].as_str().unwrap_or("");
        let head: Vec<String> = points.iter().map(|p| format!("{} {unit}", f(p))).collect();
        let _ = writeln!(s, "{what}:\n");
        let _ = writeln!(s, "| pair | {} |", head.join(" | "));
        let _ = writeln!(s, "|---|{}", "---|".repeat(points.len()));
        for (source, law) in CONTENDERS.iter().filter(|c| c.1 != "lqi") {
            let v = &w["improvement_pct"][source][law];
            let cells: Vec<String> = (0..points.len()).map(|i| pct(&v[i])).collect();
            let _ = writeln!(s, "| {} | {} |", label(source, law), cells.join(" | "));
        }
        for source in ["tuned", "article"] {
            let v = &w["J_e"][source]["lqi"];
            let cells: Vec<String> = (0..points.len()).map(|i| f(&v[i])).collect();
            let _ = writeln!(s, "| {} J_e | {} |", label(source, "lqi"), cells.join(" | "));
        }
        let _ = writeln!(s);
    }
}

/// The study's headline tables for the book (issue 25.6): each plant and case, every
/// contender's margin over the LQI and each LQ-RVI's over the LQI-AW with their intervals; the
/// paired comparison under model error; the article's pair along the sensor sweeps. Each
/// number a study.json value.
pub fn readme_tables(doc: &Value) -> String {
    let mut s = String::new();
    let plants: Vec<String> = doc["plants"].as_object().map(|m| m.keys().cloned().collect()).unwrap_or_default();
    let forms = ["recursive", "output_modulation", "increment"];
    let _ = writeln!(
        s,
        "Tuned against tuned ({} replicated searches of {} trials per contender and case): the margin over the LQI in % of \
         its mean tuned cost, with its 95 % interval (> 0: cheaper; an interval holding 0 is a tie), and each LQ-RVI's \
         over the LQI with anti-windup.\n",
        doc["budget"]["replicates"],
        doc["budget"]["main"]["k_max"]
    );
    let _ = writeln!(s, "| plant | case | LQI-AW vs LQI | recursive vs LQI | output modulation vs LQI | increment vs LQI | recursive vs LQI-AW | output modulation vs LQI-AW | increment vs LQI-AW |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|");
    for plant in &plants {
        for (case, ..) in super::CASES {
            let c = &doc["plants"][plant]["cases"][case];
            let mut cells = vec![iv(&c["vs_lqi_pct"]["lqi_aw"])];
            cells.extend(forms.iter().map(|f| iv(&c["vs_lqi_pct"][*f])));
            cells.extend(forms.iter().map(|f| iv(&c["vs_lqi_aw_pct"][*f])));
            let _ = writeln!(s, "| {plant} | {case} | {} |", cells.join(" | "));
        }
    }
    let r = &doc["robustness"];
    let _ = writeln!(
        s,
        "\nUnder model error ({} samples per plant, experiment A), paired with its own source's LQI on each sample: the \
         median of J / J_lqi - 1 in % with its bootstrap interval (< 0: cheaper), the share of samples it is cheaper on, \
         and the share unstable.\n",
        r["samples"]
    );
    let _ = writeln!(
        s,
        "| plant | controller | J / J_lqi - 1 median % [95 %] | better % | sign test p | unstable % | verdict |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    let rplants: Vec<String> = r["plants"].as_object().map(|m| m.keys().cloned().collect()).unwrap_or_default();
    for plant in &rplants {
        for (source, law) in CONTENDERS.iter().filter(|c| c.1 != "lqi") {
            let c = &r["plants"][plant]["controllers"][source][law];
            let v = &c["vs_lqi"];
            let _ = writeln!(
                s,
                "| {plant} | {} | {} | {} | {} | {} | {} |",
                label(source, law),
                iv(&v["ratio_median_pct"]),
                pct(&v["better_pct"]),
                v["sign_test_p"].as_f64().map_or("-".into(), crate::claims::g4),
                pct(&c["unstable_pct"]),
                v["verdict"].as_str().unwrap_or("-"),
            );
        }
    }
    if let Some(sweeps) = doc.pointer("/sensors/sweeps").and_then(Value::as_object) {
        let _ = writeln!(
            s,
            "\nThe article's LQ-RVI against the article's LQI along the sensor sweeps ({} plant, experiment A, one run per \
             point; J_e improvement in %, > 0: better; - : one of the two unstable):\n",
            doc.pointer("/sensors/plant").and_then(Value::as_str).unwrap_or("")
        );
        for (what, w) in sweeps {
            let points = w["points"].as_array().cloned().unwrap_or_default();
            let unit = w["unit"].as_str().unwrap_or("");
            let head: Vec<String> = points.iter().map(|p| format!("{} {unit}", f(p))).collect();
            let _ = writeln!(s, "| {what} | {} |", head.join(" | "));
            let _ = writeln!(s, "|---|{}", "---|".repeat(points.len()));
            for form in forms {
                let v = &w["improvement_pct"]["article"][form];
                let cells: Vec<String> = (0..points.len()).map(|i| pct(&v[i])).collect();
                let _ = writeln!(s, "| {} | {} |", form.replace('_', " "), cells.join(" | "));
            }
            let _ = writeln!(s);
        }
    }
    s
}
