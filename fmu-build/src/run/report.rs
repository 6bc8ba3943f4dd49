//! report.md: the reproduction stated honestly, row by row against Table 2.

use std::fmt::Write;

use vtol_fmi::scenario::ScenarioId;

use super::output::{rows, Row};
use super::RunResult;

/// Whether a simulated value is within 25 % of the article's.
fn close(sim: Option<f64>, paper: f64) -> bool {
    sim.is_some_and(|v| (v - paper).abs() <= 0.25 * paper.abs())
}

/// How a simulated row compares with the article: the comparison of the two controllers.
fn verdict(row: &Row) -> &'static str {
    match (row.lqi, row.lqrvi) {
        (None, _) | (_, None) => "not comparable: a controller does not settle within the run",
        (Some(a), Some(b)) if a == 0.0 && b == 0.0 => "does not reproduce: 0 for both in simulation",
        _ => match (row.sim_improvement(), row.paper_improvement()) {
            (Some(s), Some(p)) if s.signum() == p.signum() => {
                if close(row.lqi, row.paper.0) && close(row.lqrvi, row.paper.1) {
                    "reproduces (direction, and both values within 25 %)"
                } else {
                    "direction reproduces, values differ"
                }
            }
            (Some(_), Some(_)) => "does not reproduce: LQ-RVI is not better here",
            _ => "not comparable: LQI is 0 in simulation",
        },
    }
}

fn fmt(v: Option<f64>) -> String {
    v.map_or("not settled".into(), |v| format!("{v:.2}"))
}

/// The markdown report.
pub fn report(
    results: &[RunResult],
    header: &str,
    scenarios: &[ScenarioId],
    known_reasons: &str,
    source: &str,
) -> String {
    let mut md = String::new();
    let on = if source == "rig" { "on the rig (RigAdapter)" } else { "in simulation" };
    let _ = writeln!(md, "# Reproduction of Table 2 {on}\n");
    let _ = writeln!(md, "Run: {header}. Every number comes from the packaged FMUs (ScenarioSignals, LqRviController,");
    let _ = writeln!(md, "the plant) stepped at 500 Hz; the article's numbers are hardware measurements.\n");
    let (mut agree, mut total, mut both_close, mut lqi_close) = (0, 0, 0, 0);
    for &id in scenarios {
        let _ = writeln!(md, "## Scenario {}: {}\n", id.letter(), id.what());
        let _ = writeln!(
            md,
            "| metric | LQI {source} | LQ-RVI {source} | improvement {source} % | LQI paper | LQ-RVI paper | improvement paper % | LQI within 25 % | verdict |"
        );
        let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|");
        for row in rows(results, id) {
            let v = verdict(&row);
            total += 1;
            if v.starts_with("reproduces") || v.starts_with("direction") {
                agree += 1;
            }
            if v.starts_with("reproduces") {
                both_close += 1;
            }
            let lqi_ok = close(row.lqi, row.paper.0);
            lqi_close += usize::from(lqi_ok);
            let _ = writeln!(
                md,
                "| {} [{}] | {} | {} | {} | {:.2} | {:.2} | {} | {} | {} |",
                row.metric.key(),
                row.metric.unit(),
                fmt(row.lqi),
                fmt(row.lqrvi),
                row.sim_improvement().map_or("-".into(), |v| format!("{v:.1}")),
                row.paper.0,
                row.paper.1,
                row.paper_improvement().map_or("-".into(), |v| format!("{v:.1}")),
                if lqi_ok { "yes" } else { "no" },
                v
            );
        }
        let _ = writeln!(md);
        for r in results.iter().filter(|r| r.scenario == id) {
            let notes = super::output::notes(r);
            if !notes.is_empty() {
                let _ = writeln!(md, "{}", notes.lines().map(|l| format!("- {l}")).collect::<Vec<_>>().join("\n"));
                let _ = writeln!(md);
            }
        }
    }
    let _ = writeln!(md, "## Summary\n");
    let _ = writeln!(
        md,
        "Of {total} compared rows, the simulated LQI is within 25 % of the article's LQI in {lqi_close}. \
         LQ-RVI improves on LQI in the same direction as the article in {agree} rows; in {both_close} of \
         them both simulated values are also within 25 % of the article's. A lower U_ms is only an \
         improvement when the tracking is as good: read it together with E_ss and t_s.\n"
    );
    md.push_str(known_reasons);
    md
}
