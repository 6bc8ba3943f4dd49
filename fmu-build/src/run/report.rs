//! report.md: the reproduction stated honestly, row by row against Table 2.

use std::fmt::Write;

use vtol_fmi::scenario::ScenarioId;

use super::output::{rows, Row};
use super::RunResult;

/// How a simulated row compares with the article.
fn verdict(row: &Row) -> &'static str {
    match (row.sim_improvement(), row.paper_improvement()) {
        (Some(s), Some(p)) if s.signum() == p.signum() => {
            let close = |sim: Option<f64>, paper: f64| sim.is_some_and(|v| (v - paper).abs() <= 0.25 * paper.abs());
            if close(row.lqi, row.paper.0) && close(row.lqrvi, row.paper.1) {
                "reproduces (direction, and both values within 25 %)"
            } else {
                "direction reproduces, values differ"
            }
        }
        (Some(_), Some(_)) => "does not reproduce: LQ-RVI is not better here",
        _ => "not comparable: a simulated value is not settled",
    }
}

fn fmt(v: Option<f64>) -> String {
    v.map_or("not settled".into(), |v| format!("{v:.2}"))
}

/// The markdown report.
pub fn report(results: &[RunResult], header: &str, scenarios: &[ScenarioId], known_reasons: &str) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# Reproduction of Table 2 in simulation\n");
    let _ = writeln!(md, "Run: {header}. Every number comes from the packaged FMUs (ScenarioSignals, LqRviController,");
    let _ = writeln!(md, "the plant) stepped at 500 Hz for 60 s; the article's numbers are hardware measurements.\n");
    let (mut agree, mut total, mut close) = (0, 0, 0);
    for &id in scenarios {
        let _ = writeln!(md, "## Scenario {}: {}\n", id.letter(), id.what());
        let _ = writeln!(md, "| metric | LQI sim | LQ-RVI sim | improvement sim % | LQI paper | LQ-RVI paper | improvement paper % | verdict |");
        let _ = writeln!(md, "|---|---|---|---|---|---|---|---|");
        for row in rows(results, id) {
            let v = verdict(&row);
            total += 1;
            if v.starts_with("reproduces") || v.starts_with("direction") {
                agree += 1;
            }
            if v.starts_with("reproduces") {
                close += 1;
            }
            let _ = writeln!(
                md,
                "| {} [{}] | {} | {} | {} | {:.2} | {:.2} | {} | {} |",
                row.metric.key(),
                row.metric.unit(),
                fmt(row.lqi),
                fmt(row.lqrvi),
                row.sim_improvement().map_or("-".into(), |v| format!("{v:.1}")),
                row.paper.0,
                row.paper.1,
                row.paper_improvement().map_or("-".into(), |v| format!("{v:.1}")),
                v
            );
        }
        let _ = writeln!(md);
    }
    let _ = writeln!(md, "## Summary\n");
    let _ = writeln!(
        md,
        "Of {total} compared rows, LQ-RVI improves on LQI in the same direction as the article in {agree}; \
         in {close} of them both simulated values are also within 25 % of the article's.\n"
    );
    md.push_str(known_reasons);
    md
}
