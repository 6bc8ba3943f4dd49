//! The robustness and sensor sections of study.md (issue 25.3): the Monte Carlo's spread per
//! plant and controller, and the rig-like plant's sensor sweeps.

use std::fmt::Write as _;

use serde_json::Value;

/// Every controller of the robustness runs: the source of its design and its law or reading
/// (the report's rows and the figure's boxes, in this order).
pub const CONTENDERS: [(&str, &str); 8] = [
    ("tuned", "lqi"),
    ("tuned", "recursive"),
    ("tuned", "output_modulation"),
    ("tuned", "increment"),
    ("article", "lqi"),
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
        form => format!("{who} LQ-RVI ({})", form.replace('_', " ")),
    }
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
        "Each plant's tuned pair (LQI and LQ-RVI tuned on its nominal model, J_e on the step, as above) and the article's \
         pair (the calibrated preset's gains; LQ-RVI with the article's Ka 8.18, alpha_max 36.8, delta_max 25.6, its \
         modulator on) run on {} samples of model error (seed {}), every controller on the same samples; the \
         controllers keep their nominal design. Each sample draws:\n",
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
        "\nUnstable: {}. Saturated: {}. Statistics {}. Beats its LQI: {}. Worst vs worst: {}.\n",
        d["unstable"].as_str().unwrap_or(""),
        d["saturated"].as_str().unwrap_or(""),
        d["statistics"].as_str().unwrap_or(""),
        d["beats_lqi_pct"].as_str().unwrap_or(""),
        d["worst_J_e_improvement_pct"].as_str().unwrap_or("")
    );
    let _ = writeln!(s, "![J_e over the Monte Carlo]({dir}robustness.png)\n");
    let plants: Vec<String> = r["plants"].as_object().map(|m| m.keys().cloned().collect()).unwrap_or_default();
    for plant in &plants {
        let p = &r["plants"][plant];
        let _ = writeln!(s, "{plant} plant, {} samples:\n", p["samples"]);
        let _ = writeln!(
            s,
            "| controller | J_e median | J_e p95 | J_e worst | E_ss median [deg] | E_ss p95 | OS median [deg] | OS p95 | \
             t_s median [s] | t_s p95 | unstable % | unsettled % | saturated % | beats its LQI % | worst J_e vs its LQI's % |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
        for (source, law) in CONTENDERS {
            let c = &p["controllers"][source][law];
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                label(source, law),
                f(&c["J_e"]["median"]),
                f(&c["J_e"]["p95"]),
                f(&c["J_e"]["worst"]),
                f(&c["E_ss"]["median"]),
                f(&c["E_ss"]["p95"]),
                f(&c["OS"]["median"]),
                f(&c["OS"]["p95"]),
                f(&c["t_s"]["median"]),
                f(&c["t_s"]["p95"]),
                pct(&c["unstable_pct"]),
                pct(&c["unsettled_pct"]),
                pct(&c["saturated_pct"]),
                pct(&c["beats_lqi_pct"]),
                pct(&c["worst_J_e_improvement_pct"]),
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
         modulator (and the tuned pairs by their Q and R, the modulator being off).\n",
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

/// The study's headline tables for the README (issue 25.6): tuned against tuned on the step,
/// the worst case under model error of both pairs, and the article's pair along the sensor
/// sweeps; each number a study.json value.
pub fn readme_tables(doc: &Value) -> String {
    let mut s = String::new();
    let plants: Vec<String> = doc["plants"].as_object().map(|m| m.keys().cloned().collect()).unwrap_or_default();
    let forms = ["recursive", "output_modulation", "increment"];
    let _ = writeln!(
        s,
        "Tuned against tuned (same search, budget and cost; experiment A, 40 s): the tuned LQ-RVI's J_e improvement \
         over the tuned LQI in % (> 0: better), and what the RVI terms alone, tuned on top of the tuned LQI, remove.\n"
    );
    let _ = writeln!(s, "| plant | reading | step: improvement % | step: RVI alone remove % | smooth: improvement % | A-F: improvement % |");
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    for plant in &plants {
        let p = &doc["plants"][plant];
        for f in forms {
            let _ = writeln!(
                s,
                "| {plant} | {} | {} | {} | {} | {} |",
                f.replace('_', " "),
                pct(&p["readings"][f]["improvement_eq40_pct"]),
                pct(&p["readings"][f]["rvi_only_removed_pct"]),
                pct(&p["trials"]["smooth"]["readings"][f]["improvement_pct"]),
                pct(&p["trials"]["suite"]["readings"][f]["improvement_pct"]),
            );
        }
    }
    let r = &doc["robustness"];
    let _ = writeln!(
        s,
        "\nUnder model error ({} samples per plant, experiment A): worst J_e, the share of samples unstable, and for each \
         LQ-RVI its worst J_e against its own pair's LQI's worst in % (> 0: better).\n",
        r["samples"]
    );
    let _ = writeln!(s, "| plant | controller | J_e median | J_e worst | unstable % | worst vs its LQI's % |");
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    let rplants: Vec<String> = r["plants"].as_object().map(|m| m.keys().cloned().collect()).unwrap_or_default();
    for plant in &rplants {
        for (source, law) in CONTENDERS {
            let c = &r["plants"][plant]["controllers"][source][law];
            let _ = writeln!(
                s,
                "| {plant} | {} | {} | {} | {} | {} |",
                label(source, law),
                f(&c["J_e"]["median"]),
                f(&c["J_e"]["worst"]),
                pct(&c["unstable_pct"]),
                pct(&c["worst_J_e_improvement_pct"]),
            );
        }
    }
    if let Some(sweeps) = doc.pointer("/sensors/sweeps").and_then(Value::as_object) {
        let _ = writeln!(
            s,
            "\nThe article's LQ-RVI against the article's LQI along the sensor sweeps ({} plant, experiment A; J_e \
             improvement in %, > 0: better; - : one of the two unstable):\n",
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
