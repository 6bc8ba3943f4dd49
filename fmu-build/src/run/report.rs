//! report.md: the reproduction stated honestly, row by row against Table 2. What ran comes
//! from the run's record (`config::RunConfig`, the FMUs' read-back values); every sentence
//! that explains or judges a result is a claim (`why`) computed from this run's numbers; a
//! row is graded against the article only where the run is the article's.

use std::fmt::Write;

use vtol_fmi::scenario::ScenarioId;

use super::config::RunConfig;
use super::output::{rows, Cell, Row};
use super::presets::Controller;
use super::RunResult;
use crate::claims::Claim;

/// Whether a measured value is within 25 % of the article's.
fn close(sim: &Cell, paper: f64) -> bool {
    sim.value().is_some_and(|v| (v - paper).abs() <= 0.25 * paper.abs())
}

fn fmt(c: &Cell) -> String {
    match c {
        Cell::Value(v) => format!("{v:.2}"),
        Cell::NotSettled => "not settled".into(),
        Cell::Undefined(_) | Cell::NotRun => "-".into(),
    }
}

/// How a measured row compares with the article; `graded`: judged against its values too.
fn verdict(row: &Row, graded: bool) -> &'static str {
    match (&row.lqi, &row.lqrvi) {
        (Cell::NotRun, _) => "LQI not run",
        (_, Cell::NotRun) => "LQ-RVI not run",
        (Cell::Undefined(_), _) | (_, Cell::Undefined(_)) => "not defined by this run",
        (Cell::NotSettled, _) | (_, Cell::NotSettled) => "not comparable: a controller does not settle within the run",
        (Cell::Value(a), Cell::Value(b)) if *a == 0.0 && *b == 0.0 => "0 for both",
        _ => match (row.sim_improvement(), row.paper_improvement()) {
            (Some(s), Some(p)) if s.signum() == p.signum() => {
                if !graded {
                    "the article's direction (not graded)"
                } else if close(&row.lqi, row.paper.0) && close(&row.lqrvi, row.paper.1) {
                    "reproduces (direction, and both values within 25 %)"
                } else {
                    "direction reproduces, values differ"
                }
            }
            (Some(_), Some(_)) if !graded => "the opposite of the article's direction (not graded)",
            (Some(_), Some(_)) => "does not reproduce: LQ-RVI is not better here",
            _ => "not comparable: LQI is 0 here",
        },
    }
}

/// The metrics, defined (SPEC.md section 5).
pub const DEFINITIONS: &str = "## The metrics (SPEC.md section 5)\n\n\
- **E_ss** [deg]: the RMS of the tracking error e = theta_ref - theta over the whole run (all \
  samples t_k, k = 0..n-1), not a steady-state error: a slow rise counts in it.\n\
- **OS** [deg]: overshoot, the largest excursion past each reference step (the largest over the steps).\n\
- **t_s** [s]: 2 % settling time after each step (the last sample outside a band of 2 % of the \
  step's target, plus one sample); \"not settled\" when the run ends outside the band.\n\
- **M_p** [deg]: peak deviation from the reference after a disturbance (D, E).\n\
- **t_rec** [s]: 2 % recovery time after a disturbance.\n\
- **U_ms** [V^2]: mean of u^2 over the run (the controller's output; D's pulses are not in it).\n\
- \"-\": not run, or not defined by this run (its event came after the run's end).\n\
- Improvement % = (LQI - LQ-RVI) / LQI x 100: positive when LQ-RVI is lower (better).\n\
- Settling and recovery use a 2 % band on sampled data; the article does not define its band.\n";

/// The heading line of every table: what it compares.
pub fn compares(config: &RunConfig) -> String {
    let why = config.not_the_article();
    let measured = if config.rig { "Measured on the rig" } else { "Simulated" };
    if why.is_empty() {
        format!("{measured}, beside the article's Table 2 (hardware) and graded against it.")
    } else {
        format!("{measured}, beside the article's Table 2 (hardware) but not graded against it: {}.", why.join("; "))
    }
}

/// The markdown report of `results` with the record `config` and the claims `why`;
/// `failure`: what ended the command early, if anything did ("STOPPED" or "FAILED", and why).
pub fn report(
    results: &[RunResult],
    config: &RunConfig,
    scenarios: &[(ScenarioId, String)],
    why: &[Claim],
    failure: Option<(&str, &str)>,
) -> String {
    let mut md = String::new();
    let source = if config.rig { "rig" } else { "sim" };
    let on = if config.rig { "on the rig (RigAdapter)" } else { "in simulation" };
    let _ = writeln!(md, "# Reproduction of Table 2 {on}\n");
    if let Some((status, f)) = failure {
        let kept: Vec<String> = results
            .iter()
            .map(|r| {
                let name = format!("{}/{}.csv", r.scenario.letter(), r.controller.name());
                match &r.end {
                    super::End::Complete => format!("{name} (complete)"),
                    super::End::Stopped { t, .. } => format!("{name} (partial: t = 0 to {t:.3} s)"),
                }
            })
            .collect();
        let _ = writeln!(md, "**{status}: {f}.** Kept: {}.\n", kept.join(", "));
    }
    let _ = writeln!(md, "Run: {}.\n", config.header());
    for w in &config.ignored {
        let _ = writeln!(md, "**Warning:** {w}.\n");
    }
    let _ = writeln!(md, "Gains in use, as the controllers reported them after initialisation:\n");
    for g in config.gain_lines() {
        let _ = writeln!(md, "- {g}");
    }
    let fmus: Vec<String> = config.fmus.iter().map(|(id, guid)| format!("{id} {guid}")).collect();
    let _ = writeln!(
        md,
        "\nFMUs: {} (vtol-fmi {}). Every number comes from these packaged FMUs stepped at 500 Hz; the article's \
         numbers are hardware measurements.\n",
        fmus.join(", "),
        super::config::VERSION
    );
    let graded = config.not_the_article().is_empty();
    let _ = writeln!(md, "{}\n", compares(config));
    // A run on a degraded rig link has its cells marked: its numbers measure the link too.
    let mark = |id: ScenarioId, c: Controller, cell: &Cell| {
        if super::output::degraded(results, id, c) {
            format!("{}*", fmt(cell))
        } else {
            fmt(cell)
        }
    };
    let (mut agree, mut total, mut both_close, mut lqi_close) = (0, 0, 0, 0);
    for (id, what) in scenarios {
        let _ = writeln!(md, "## Scenario {}: {what}\n", id.letter());
        let _ = writeln!(
            md,
            "| metric | LQI {source} | LQ-RVI {source} | improvement {source} % | LQI paper | LQ-RVI paper | improvement paper % | LQI within 25 % | verdict |"
        );
        let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|");
        let table = rows(results, *id);
        for row in &table {
            let v = verdict(row, graded);
            let compared = !matches!(row.lqi, Cell::NotRun | Cell::Undefined(_))
                && !matches!(row.lqrvi, Cell::NotRun | Cell::Undefined(_));
            total += usize::from(compared);
            if v.starts_with("reproduces") || v.starts_with("direction") || v.starts_with("the article's direction") {
                agree += 1;
            }
            if v.starts_with("reproduces") {
                both_close += 1;
            }
            let lqi_ok = graded && close(&row.lqi, row.paper.0);
            lqi_close += usize::from(lqi_ok && compared);
            let _ = writeln!(
                md,
                "| {} [{}] | {} | {} | {} | {:.2} | {:.2} | {} | {} | {} |",
                row.metric.key(),
                row.metric.unit(),
                mark(*id, Controller::Lqi, &row.lqi),
                mark(*id, Controller::LqRvi, &row.lqrvi),
                if compared { row.sim_improvement().map_or("-".into(), |v| format!("{v:.1}")) } else { "-".into() },
                row.paper.0,
                row.paper.1,
                row.paper_improvement().map_or("-".into(), |v| format!("{v:.1}")),
                if !graded || matches!(row.lqi, Cell::NotRun | Cell::Undefined(_)) {
                    "-"
                } else if lqi_ok {
                    "yes"
                } else {
                    "no"
                },
                v
            );
        }
        let _ = writeln!(md);
        for line in super::output::undefined_lines(&table) {
            let _ = writeln!(md, "- {line}");
        }
        for r in results.iter().filter(|r| r.scenario == *id) {
            let notes = super::output::notes(r);
            if !notes.is_empty() {
                let _ = writeln!(md, "{}", notes.lines().map(|l| format!("- {l}")).collect::<Vec<_>>().join("\n"));
            }
        }
        let _ = writeln!(md);
    }
    let _ = writeln!(md, "## Summary\n");
    if total == 0 {
        let ran: Vec<&str> = [Controller::Lqi, Controller::LqRvi]
            .into_iter()
            .filter(|c| config.ran(*c))
            .map(super::plot::label)
            .collect();
        let _ = writeln!(
            md,
            "{}: there is no comparison of the two controllers to summarise.\n",
            match ran.as_slice() {
                [] => "No controller ran to the end of its initialisation".to_string(),
                [one] => format!("Only {one} ran"),
                _ => "No row has a value for both controllers".to_string(),
            }
        );
    } else if graded {
        let _ = writeln!(
            md,
            "Of {total} compared {}, the measured LQI is within 25 % of the article's LQI in {lqi_close}. LQ-RVI \
             improves on LQI in the same direction as the article in {agree}; in {both_close} of them both measured \
             values are also within 25 % of the article's. A lower U_ms is only an improvement when the tracking is \
             as good: read it together with E_ss and t_s.\n",
            if total == 1 { "row" } else { "rows" }
        );
    } else {
        let _ = writeln!(
            md,
            "Of {total} compared {}, LQ-RVI differs from LQI in the article's direction in {agree}; the values are \
             not graded against the article's (see above). A lower U_ms is only an improvement when the tracking is \
             as good: read it together with E_ss and t_s.\n",
            if total == 1 { "row" } else { "rows" }
        );
    }
    md.push_str(DEFINITIONS);
    md.push('\n');
    let _ = writeln!(md, "## Why rows differ from the article\n");
    for c in why {
        let _ = writeln!(md, "- {}", c.text);
    }
    md
}
