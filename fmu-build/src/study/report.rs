//! study.md from study.json: what was compared, the tuned-against-tuned tables, the Table 2
//! rows, the sweep, the figure and the generated conclusion.

use std::fmt::Write as _;

use serde_json::Value;

use super::conclusion::Sentence;

const FORMS: [&str; 3] = ["recursive", "output_modulation", "increment"];

fn f(v: &Value) -> String {
    v.as_f64().map_or("-".into(), |x| {
        if x.abs() >= 1e4 || (x != 0.0 && x.abs() < 1e-2) {
            format!("{x:.3e}")
        } else {
            format!("{x:.3}")
        }
    })
}

fn pct(v: &Value) -> String {
    v.as_f64().map_or("-".into(), |x| format!("{x:.1}"))
}

fn params(v: &Value, names: &[&str]) -> String {
    names.iter().map(|n| format!("{n} {}", f(&v["params"][*n]))).collect::<Vec<_>>().join(", ")
}

fn bounds(v: &Value) -> String {
    let b: Vec<&str> =
        v["on_bound"].as_array().map(|a| a.iter().filter_map(Value::as_str).collect()).unwrap_or_default();
    if b.is_empty() {
        "none".into()
    } else {
        b.join(", ")
    }
}

/// The study's summary (what was compared, the conclusion, the tuned-against-tuned tables, the
/// friction sweep), with the figure at `figure`; the book's study chapter carries it.
pub fn summary(doc: &Value, conclusion: &[Sentence], figure: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Does the rate-varying integral help? Tuned LQI against tuned LQ-RVI\n");
    let _ = writeln!(
        s,
        "Every controller below is tuned by the same search (Halton coarse sample, then Nelder-Mead) with the same \
         budget ({} trials per search{}) and the same cost on the same trial ({}). LQI tunes Q; LQ-RVI tunes Q, Ka, \
         alpha_max and delta_max; R is held at 0.1, because the Riccati gains depend on Q / R only; ranges: q 1e-7..1e5 \
         (log), Ka 0..20, alpha_max 0..50, delta_max 0..50 (the article's published 8.18, 36.8, 25.6 inside). The tables use the article's cost, J_e of Eq. 40 (deg^2 s + V^2 s); \
         the J_so columns are the second cost (settling time plus overshoot / 6 deg, s), each controller tuned for it \
         separately. The linear plant is Eq. 10 with the calibrated Kt; the rig-like plant is SPEC.md section 3's (sin \
         gravity, tau_c 0.03 and tau_s 0.05 N m, dead zone 0.5 V, 2400-count encoder with a 20 ms dirty derivative, one \
         sample of delay). The section on trials that excite every term tunes every pair again, the same way, on a smooth \
         reference and on A to F.{}\n",
        doc.pointer("/budget/main/k_max").map_or("-".into(), |v| v.to_string()),
        if doc["quick"].as_bool() == Some(true) { ", the quick variant: far too few to conclude anything" } else { "" },
        doc.pointer("/budget/trial").and_then(Value::as_str).unwrap_or(""),
        doc["seconds"].as_f64().map_or(String::new(), |t| format!(" The study took {t:.0} s."))
    );
    let _ = writeln!(s, "## Conclusion (generated from study.json)\n");
    for c in conclusion {
        let _ = writeln!(s, "- {} <sub>[{}]</sub>", c.text, c.keys.join(", "));
    }
    let plants: Vec<String> = doc["plants"].as_object().map(|m| m.keys().cloned().collect()).unwrap_or_default();
    for plant in &plants {
        let p = &doc["plants"][plant];
        let _ = writeln!(s, "\n## {plant} plant: tuned LQI against tuned LQ-RVI (experiment A, 40 s)\n");
        let _ = writeln!(
            s,
            "Tuned LQI: J_e {} ({}; on a range bound: {}); J_so {}.\n",
            f(&p["lqi_eq40"]["cost"]),
            params(&p["lqi_eq40"], &["q_th", "q_thd", "q_thdd", "q_eps", "R"]),
            bounds(&p["lqi_eq40"]),
            f(&p["lqi_so"]["cost"])
        );
        let _ = writeln!(
            s,
            "| reading | J_e LQ-RVI | J_e improvement % | J_so LQ-RVI | J_so improvement % | RVI terms alone remove % | tuned Ka, alpha_max, delta_max | on a range bound | modulator off |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|");
        for form in FORMS {
            let r = &p["readings"][form];
            let _ = writeln!(
                s,
                "| {form} | {} | {} | {} | {} | {} | {} | {} | {} |",
                f(&r["lqrvi_eq40"]["cost"]),
                pct(&r["improvement_eq40_pct"]),
                f(&r["lqrvi_so"]["cost"]),
                pct(&r["improvement_so_pct"]),
                pct(&r["rvi_only_removed_pct"]),
                params(&r["lqrvi_eq40"], &["Ka", "alpha_max", "delta_max"]),
                bounds(&r["lqrvi_eq40"]),
                if r["lqrvi_eq40"]["modulator_off"].as_bool() == Some(true) { "yes" } else { "no" }
            );
        }
    }
    trials_section(&mut s, doc, &plants);
    bounds_section(&mut s, doc);
    let _ = writeln!(s, "\n## Against friction (rig-like plant, tuned against tuned, J_e)\n");
    let _ = writeln!(s, "![improvement against friction]({figure})\n");
    let _ = writeln!(
        s,
        "Improvement of J_e in %: tuned LQ-RVI over tuned LQI, and (RVI alone) what the RVI terms on the tuned LQI's \
         Q and R remove.\n"
    );
    let _ = writeln!(
        s,
        "| tau_s [N m] | tau_c [N m] | tuned LQI J_e | recursive % | output_modulation % | increment % | RVI alone: recursive % | output_modulation % | increment % |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|");
    let levels = doc.pointer("/sweep/tau_s").and_then(Value::as_array).cloned().unwrap_or_default();
    for (i, l) in levels.iter().enumerate() {
        let at = |k: &str| doc.pointer(&format!("{k}/{i}")).cloned().unwrap_or(Value::Null);
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            f(l),
            f(&at("/sweep/tau_c")),
            f(&at("/sweep/lqi_cost")),
            pct(&at("/sweep/improvement_eq40_pct/recursive")),
            pct(&at("/sweep/improvement_eq40_pct/output_modulation")),
            pct(&at("/sweep/improvement_eq40_pct/increment")),
            pct(&at("/sweep/rvi_only_removed_pct/recursive")),
            pct(&at("/sweep/rvi_only_removed_pct/output_modulation")),
            pct(&at("/sweep/rvi_only_removed_pct/increment")),
        );
    }
    let dir = figure.rsplit_once('/').map_or(String::new(), |(d, _)| format!("{d}/"));
    super::report_robust::section(&mut s, doc, &dir);
    s
}

/// Tuned against tuned on each trial, with how often the RVI terms acted in the tuned LQ-RVI's
/// runs (issue 25.1).
fn trials_section(s: &mut String, doc: &Value, plants: &[String]) {
    let _ = writeln!(s, "\n## Trials that excite every term (J_e, each controller tuned on the trial)\n");
    for trial in ["step", "smooth", "suite"] {
        let _ = writeln!(
            s,
            "- {trial}: {}",
            doc.pointer(&format!("/trials/{trial}")).and_then(Value::as_str).unwrap_or("")
        );
    }
    let _ = writeln!(
        s,
        "\nbrk and m columns: the share of the tuned LQ-RVI's samples on its own trial with the braking term acting \
         (|Ka brk| >= 1e-4 rad, Ka brk being what Eq. 37 adds to e) and with the integral modulated (m < 0.99).\n"
    );
    let _ = writeln!(
        s,
        "| plant | trial | reading | tuned LQI J_e | tuned LQ-RVI J_e | improvement % | RVI terms alone remove % | Ka brk % | m < 0.99 % | modulator off |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
    for plant in plants {
        let p = &doc["plants"][plant];
        for form in FORMS {
            let r = &p["readings"][form];
            let (imp, only) = (&r["improvement_eq40_pct"], &r["rvi_only_removed_pct"]);
            trial_row(s, [plant, "step", form], &p["lqi_eq40"], &r["lqrvi_eq40"], imp, only);
        }
        for trial in ["smooth", "suite"] {
            let t = &p["trials"][trial];
            for form in FORMS {
                let r = &t["readings"][form];
                trial_row(
                    s,
                    [plant, trial, form],
                    &t["lqi"],
                    &r["lqrvi"],
                    &r["improvement_pct"],
                    &r["rvi_only_removed_pct"],
                );
            }
        }
    }
}

/// One row of the trials table: plant, trial, reading, then the tuned pair's costs, the
/// improvement, what the RVI terms alone remove and how often the tuned LQ-RVI's terms acted.
fn trial_row(s: &mut String, what: [&str; 3], lqi: &Value, rvi: &Value, imp: &Value, only: &Value) {
    let _ = writeln!(
        s,
        "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
        what[0],
        what[1],
        what[2],
        f(&lqi["cost"]),
        f(&rvi["cost"]),
        pct(imp),
        pct(only),
        pct(&rvi["activity"]["brk_pct"]),
        pct(&rvi["activity"]["m_below_0_99_pct"]),
        if rvi["modulator_off"].as_bool() == Some(true) { "yes" } else { "no" }
    );
}

/// Every optimum on a range's end (study.json's bounds_hit), those with no reason first.
fn bounds_section(s: &mut String, doc: &Value) {
    let hits = doc["bounds_hit"].as_array().cloned().unwrap_or_default();
    let open: Vec<&Value> = hits.iter().filter(|h| h["reason"].is_null()).collect();
    let _ = writeln!(s, "\n## Optima on a range's end\n");
    let _ = writeln!(
        s,
        "{} of the searches' optima sit on a range's end (within 1 % of the box's edge); {} of them at an end that is \
         no choice of ours (a term switched off, a state unweighed), {} where the optimum may lie beyond the range{}\n",
        hits.len(),
        hits.len() - open.len(),
        open.len(),
        if open.is_empty() { "." } else { ":" }
    );
    if !open.is_empty() {
        let _ = writeln!(s, "| search | parameter | end |\n|---|---|---|");
        for h in open {
            let _ = writeln!(
                s,
                "| {} | {} | {} |",
                h["search"].as_str().unwrap_or(""),
                h["parameter"].as_str().unwrap_or(""),
                h["end"].as_str().unwrap_or("")
            );
        }
    }
}

/// The Table 2 rows of every plant and reading.
pub fn details(doc: &Value) -> String {
    let mut s = String::new();
    let plants: Vec<String> = doc["plants"].as_object().map(|m| m.keys().cloned().collect()).unwrap_or_default();
    for plant in &plants {
        let p = &doc["plants"][plant];
        for form in FORMS {
            let rows = p["readings"][form]["table2"].as_array().cloned().unwrap_or_default();
            let _ =
                writeln!(s, "\nTable 2 rows, {plant} plant, {form} reading (60 s runs; tuned LQI and tuned LQ-RVI):\n");
            let _ = writeln!(s, "| scenario | metric | tuned LQI | tuned LQ-RVI | improvement % | article's improvement % | same direction |");
            let _ = writeln!(s, "|---|---|---|---|---|---|---|");
            for r in rows {
                let _ = writeln!(
                    s,
                    "| {} | {} [{}] | {} | {} | {} | {} | {} |",
                    r["scenario"].as_str().unwrap_or(""),
                    r["metric"].as_str().unwrap_or(""),
                    r["unit"].as_str().unwrap_or(""),
                    f(&r["lqi"]),
                    f(&r["lqrvi"]),
                    pct(&r["improvement_pct"]),
                    pct(&r["paper_improvement_pct"]),
                    match r["same_direction"].as_bool() {
                        Some(true) => "yes",
                        Some(false) => "no",
                        None => "-",
                    }
                );
            }
        }
    }
    s
}

/// study.md: the summary, then the Table 2 rows.
pub fn markdown(doc: &Value, conclusion: &[Sentence]) -> String {
    format!("{}{}", summary(doc, conclusion, "study.png"), details(doc))
}
