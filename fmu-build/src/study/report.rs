//! study.md from study.json: what was compared and how often, the claims, per plant and case
//! the contenders' tuned costs with their spreads, the margins with their intervals, the
//! ablations' effects, the bounds, the margins of the designs, then the references, the friction
//! sweep and Table 2's rows.

use std::fmt::Write as _;

use serde_json::Value;

use super::conclusion::label;
use super::search_job::CONTENDERS;
use crate::claims::{g4, Claim};

fn f(v: &Value) -> String {
    v.as_f64().map_or("-".into(), g4)
}

/// "x [lo, hi] verdict".
fn iv(v: &Value) -> String {
    if v.is_null() {
        return "-".into();
    }
    format!("{} [{}, {}] {}", f(&v["value"]), f(&v["ci95"][0]), f(&v["ci95"][1]), v["verdict"].as_str().unwrap_or(""))
}

fn params(p: &Value, names: &[&str]) -> String {
    names.iter().map(|n| format!("{n} {}", f(&p[*n]))).collect::<Vec<_>>().join(", ")
}

fn case_section(s: &mut String, doc: &Value, plant: &str, case: &str) {
    let c = &doc["plants"][plant]["cases"][case];
    let _ = writeln!(s, "\n## {plant} plant, {case}: {}\n", doc["cases"][case].as_str().unwrap_or(""));
    let _ = writeln!(
        s,
        "| contender | tuned cost: mean | sd | min | max | spread % | vs the LQI % [95 %] | vs the LQI-AW % [95 %] | best replicate | its Q (and Ka, alpha_max, delta_max) | gain / phase / delay margin |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|");
    for x in CONTENDERS {
        let k = &c["contenders"][x];
        let b = &k["best"];
        let names: &[&str] = if ["lqi", "lqi_aw"].contains(&x) {
            &["q_th", "q_thd", "q_thdd", "q_eps"]
        } else {
            &["q_th", "q_thd", "q_thdd", "q_eps", "Ka", "alpha_max", "delta_max"]
        };
        let m = &b["margins"];
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} dB / {} deg / {} ms |",
            label(x),
            f(&k["cost"]["mean"]),
            f(&k["cost"]["sd"]),
            f(&k["cost"]["min"]),
            f(&k["cost"]["max"]),
            f(&k["cost"]["spread_pct"]),
            if x == "lqi" { "-".into() } else { iv(&c["vs_lqi_pct"][x]) },
            if ["lqi", "lqi_aw"].contains(&x) { "-".into() } else { iv(&c["vs_lqi_aw_pct"][x]) },
            b["replicate"],
            {
                // An LQ-RVI optimum with every RVI term at exactly 0 is an LQI: say so.
                let off = ["Ka", "alpha_max", "delta_max"].iter().all(|n| b["params"][*n].as_f64() == Some(0.0));
                let p = params(&b["params"], names);
                if names.len() > 4 && off {
                    format!("{p} (every RVI term off: an LQI)")
                } else {
                    p
                }
            },
            f(&m["gain_up_db"]),
            f(&m["phase_deg"]),
            f(&m["delay_ms"]),
        );
    }
    let _ = writeln!(
        s,
        "\nAblations at each replicate's optimum, at the same Q (effect: J off / J at the optimum - 1, > 0: the term helps):\n"
    );
    let _ = writeln!(s, "| contender | switched off | effect % [95 %] | replicate spread % | m < 0.99 % | m < 0.99 s | least m | Ka brk acting % | peak Ka brk rad | u saturated % |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
    for x in &CONTENDERS[1..] {
        let Some(e) = c["contenders"][*x]["effects"].as_object() else { continue };
        for (name, v) in e {
            let a = &v["activity"];
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                label(x),
                name.trim_end_matches("_off").replace('_', " "),
                iv(&v["mean_pct"]),
                f(&v["spread_pct"]),
                f(&a["m_below_0_99_pct"]),
                f(&a["m_below_0_99_s"]),
                f(&a["m_min"]),
                f(&a["brk_pct"]),
                f(&a["ka_brk_peak"]),
                f(&a["saturated_pct"]),
            );
        }
    }
    let hits = c["bounds_hit"].as_array().cloned().unwrap_or_default();
    let open: Vec<&Value> = hits.iter().filter(|h| h["reason"].is_null()).collect();
    let _ = writeln!(
        s,
        "\n{} optima sit within 1 % of an axis's end ({} where the end is no choice of ours: a state unweighted){}\n",
        hits.len(),
        hits.len() - open.len(),
        if open.is_empty() { "." } else { "; where it may bind, the cost one tenth of the axis beyond:" }
    );
    if !open.is_empty() {
        let _ = writeln!(s, "| contender | replicate | parameter | end | beyond: value | beyond: cost | lower than the optimum |\n|---|---|---|---|---|---|---|");
        for h in open {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} |",
                label(h["contender"].as_str().unwrap_or("")),
                h["replicate"],
                h["parameter"].as_str().unwrap_or(""),
                h["end"].as_str().unwrap_or(""),
                f(&h["beyond"]["value"]),
                f(&h["beyond"]["cost"]),
                h["beyond"]["lower_than_optimum"].as_bool().map_or("-", |b| if b { "yes" } else { "no" }),
            );
        }
    }
}

fn reevaluated_section(s: &mut String, doc: &Value, plant: &str) {
    let c = &doc["plants"][plant]["cases"]["step"]["reevaluated_vs_lqi_pct"];
    let _ =
        writeln!(s, "\n### {plant} plant: the step designs measured on other costs (not retuned), against the LQI %\n");
    let cols = super::summary::REEVALUATED;
    let _ = writeln!(s, "| contender | {} |", cols.join(" | "));
    let _ = writeln!(s, "|---|{}", "---|".repeat(cols.len()));
    for x in &CONTENDERS[1..] {
        let cells: Vec<String> = cols.iter().map(|m| iv(&c[*x][*m])).collect();
        let _ = writeln!(s, "| {} | {} |", label(x), cells.join(" | "));
    }
}

fn references_section(s: &mut String, doc: &Value, plant: &str) {
    let refs = doc["plants"][plant]["references"].as_array().cloned().unwrap_or_default();
    if refs.is_empty() {
        return;
    }
    let _ = writeln!(s, "\n### {plant} plant: references that can answer (one run of each best design)\n");
    let _ = writeln!(
        s,
        "| reference | design | J_e | switched off | J_e off | change % | brk acting % | m < 0.99 % | u saturated % |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|");
    for r in &refs {
        let what = if r["kind"] == "smooth" {
            format!("smooth, tau {} s, {} deg", f(&r["tau_s"]), f(&r["deg"]))
        } else {
            format!("step {} deg", f(&r["deg"]))
        };
        let Some(designs) = r["designs"].as_object() else { continue };
        for (name, d) in designs {
            let m = &d["measures"];
            let abl: Vec<(String, Value)> = d["ablation"]
                .as_object()
                .map(|o| o.iter().map(|(k, v)| (k.clone(), v.clone())).collect())
                .unwrap_or_default();
            let rows = if abl.is_empty() { vec![(String::from("-"), Value::Null)] } else { abl };
            for (a, off) in rows {
                let change = m["J_e"].as_f64().zip(off["J_e"].as_f64()).map(|(on, o)| 100.0 * (o - on) / on);
                let _ = writeln!(
                    s,
                    "| {what} | {} | {} | {} | {} | {} | {} | {} | {} |",
                    label(name),
                    f(&m["J_e"]),
                    a.trim_end_matches("_off").replace('_', " "),
                    f(&off["J_e"]),
                    change.map_or("-".into(), g4),
                    f(&m["brk_pct"]),
                    f(&m["m_below_0_99_pct"]),
                    f(&m["saturated_pct"]),
                );
            }
        }
    }
}

fn sweep_section(s: &mut String, doc: &Value, figure: &str) {
    let levels = doc["sweep"]["levels"].as_array().cloned().unwrap_or_default();
    let _ = writeln!(s, "\n## Against friction (rig-like plant, each contender tuned at each level, J_e)\n");
    let _ = writeln!(s, "![margins against friction]({figure})\n");
    let _ = writeln!(s, "Each cell: the margin over the LQI in % with its 95 % interval and verdict, over {} replicates; the tuned parameters of every replicate are in study.json (`sweep.levels[i].contenders`).\n", doc["budget"]["sweep_replicates"]);
    let _ = writeln!(
        s,
        "| tau_s [N m] | LQI J_e mean (spread %) | {} |",
        CONTENDERS[1..].iter().map(|c| label(c).to_string()).collect::<Vec<_>>().join(" | ")
    );
    let _ = writeln!(s, "|---|---|{}", "---|".repeat(CONTENDERS.len() - 1));
    for l in &levels {
        let cells: Vec<String> = CONTENDERS[1..].iter().map(|c| iv(&l["vs_lqi_pct"][*c])).collect();
        let _ = writeln!(
            s,
            "| {} | {} ({}) | {} |",
            f(&l["tau_s"]),
            f(&l["contenders"]["lqi"]["cost"]["mean"]),
            f(&l["contenders"]["lqi"]["cost"]["spread_pct"]),
            cells.join(" | ")
        );
    }
    let _ = writeln!(s, "\nThe modulator's effect at each level (switched off at each optimum, % [95 %]):\n");
    let _ = writeln!(s, "| tau_s [N m] | {} |", super::conclusion::FORMS.join(" | "));
    let _ = writeln!(s, "|---|---|---|---|");
    for l in &levels {
        let cells: Vec<String> = super::conclusion::FORMS
            .iter()
            .map(|c| iv(&l["contenders"][*c]["effects"]["modulator_off"]["mean_pct"]))
            .collect();
        let _ = writeln!(s, "| {} | {} |", f(&l["tau_s"]), cells.join(" | "));
    }
}

/// The searched axes from study.json's "axes" (every one but R, which is held).
fn axes_text(doc: &Value) -> String {
    doc["axes"]
        .as_object()
        .map(|m| {
            m.iter()
                .filter(|(n, _)| n.as_str() != "R")
                .map(|(n, a)| format!("{n} {}", a.as_str().unwrap_or("?")))
                .collect::<Vec<_>>()
                .join("; ")
        })
        .unwrap_or_else(|| "-".into())
}

/// The study's summary (what was compared, the claims, the per-case tables, the sweep and the
/// robustness), with the figure at `figure`; the book's study chapter carries it.
pub fn summary(doc: &Value, claims: &[Claim], figure: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Does the rate-varying integral help? LQI, LQI with anti-windup and LQ-RVI, each tuned by replicated searches\n");
    let b = &doc["budget"];
    let _ = writeln!(
        s,
        "Every contender (the LQI; the LQI with anti-windup by clamping, the rival an engineer would pick; the LQ-RVI \
         under each reading of Eq. 37) is tuned by {} independent searches per case, each spending exactly {} trials ({} \
         shifted Halton points, then Nelder-Mead restarted until the budget is spent){}; the LQI-AW and the LQ-RVI \
         searches also start from their LQI replicate's optimum (the LQ-RVI's with every RVI term off: that LQI exactly). \
         Axes, as study.json records them: {} (R held at 0.1: the gains depend on Q / R only). Both plants run with one sample of delay from the measurement \
         to the voltage (the Jacobi master): the rig-like plant's transport, and on the linear plant the floor that keeps \
         its optimum from infinite gain. A margin is 100 (mean J_lqi - mean J) / mean J_lqi over the replicates with its \
         95 % interval (unpaired, Student's t, n - 1 degrees of freedom); a margin whose interval holds 0 is a tie.{}\n",
        b["replicates"],
        b["main"]["k_max"],
        b["main"]["coarse"],
        axes_text(doc),
        if doc["quick"].as_bool() == Some(true) { " (the quick variant: far too few to conclude anything)" } else { "" },
        doc["seconds"].as_f64().map_or(String::new(), |t| format!(" The study took {t:.0} s."))
    );
    let _ = writeln!(s, "## Conclusion (claims over study.json)\n");
    for c in claims {
        let _ = writeln!(s, "- {} <sub>[{}]</sub>", c.text, c.id);
    }
    let plants: Vec<String> = doc["plants"].as_object().map(|m| m.keys().cloned().collect()).unwrap_or_default();
    for plant in &plants {
        for (case, ..) in super::CASES {
            case_section(&mut s, doc, plant, case);
        }
        reevaluated_section(&mut s, doc, plant);
        references_section(&mut s, doc, plant);
    }
    sweep_section(&mut s, doc, figure);
    let dir = figure.rsplit_once('/').map_or(String::new(), |(d, _)| format!("{d}/"));
    super::report_robust::section(&mut s, doc, &dir);
    // The book's study chapter carries this under its own title: every heading one level down,
    // so the chapter has one H1.
    s.lines().map(|l| if l.starts_with('#') { format!("#{l}\n") } else { format!("{l}\n") }).collect()
}

/// The Table 2 rows of every plant's best step designs.
pub fn details(doc: &Value) -> String {
    let mut s = String::new();
    let plants: Vec<String> = doc["plants"].as_object().map(|m| m.keys().cloned().collect()).unwrap_or_default();
    for plant in &plants {
        let rows = doc["plants"][plant]["table2"].as_array().cloned().unwrap_or_default();
        let _ = writeln!(
            s,
            "\nTable 2 rows, {plant} plant (60 s runs of the best step designs; improvement over the LQI in %):\n"
        );
        let head: Vec<String> = CONTENDERS[1..].iter().map(|c| label(c).to_string()).collect();
        let _ = writeln!(s, "| scenario | metric | the LQI | {} | article's LQ-RVI improvement % |", head.join(" | "));
        let _ = writeln!(s, "|---|---|---|{}---|", "---|".repeat(head.len()));
        for r in rows {
            let cells: Vec<String> = CONTENDERS[1..]
                .iter()
                .map(|c| format!("{} ({})", f(&r[*c]["value"]), f(&r[*c]["improvement_pct"])))
                .collect();
            let _ = writeln!(
                s,
                "| {} | {} [{}] | {} | {} | {} |",
                r["scenario"].as_str().unwrap_or(""),
                r["metric"].as_str().unwrap_or(""),
                r["unit"].as_str().unwrap_or(""),
                f(&r["lqi"]),
                cells.join(" | "),
                f(&r["paper_improvement_pct"]),
            );
        }
    }
    s
}

/// study.md: the summary, then the Table 2 rows.
pub fn markdown(doc: &Value, claims: &[Claim]) -> String {
    format!("{}{}", summary(doc, claims, "study.png"), details(doc))
}
