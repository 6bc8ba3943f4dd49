//! report.md: the reproduction stated honestly, row by row against Table 2. Every sentence
//! that depends on what ran (the plant, the readings, the controllers, the scenarios, the
//! gains) is generated from the run's record (`config::RunConfig`), so none can contradict it.

use std::fmt::Write;

use vtol_fmi::scenario::ScenarioId;

use super::config::RunConfig;
use super::output::{rows, Row};
use super::presets::{self, Controller, Preset, RviForm};
use super::RunResult;

/// Whether a simulated value is within 25 % of the article's.
fn close(sim: Option<f64>, paper: f64) -> bool {
    sim.is_some_and(|v| (v - paper).abs() <= 0.25 * paper.abs())
}

/// A measured cell: a value, "not settled", or "-" for a controller that did not run.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Cell {
    Value(f64),
    NotSettled,
    NotRun,
}

fn cell(ran: bool, v: Option<f64>) -> Cell {
    match (ran, v) {
        (false, _) => Cell::NotRun,
        (true, Some(v)) => Cell::Value(v),
        (true, None) => Cell::NotSettled,
    }
}

fn fmt(c: Cell) -> String {
    match c {
        Cell::Value(v) => format!("{v:.2}"),
        Cell::NotSettled => "not settled".into(),
        Cell::NotRun => "-".into(),
    }
}

/// How a measured row compares with the article: the comparison of the two controllers.
fn verdict(row: &Row, lqi: Cell, lqrvi: Cell) -> &'static str {
    match (lqi, lqrvi) {
        (Cell::NotRun, _) => "LQI not run",
        (_, Cell::NotRun) => "LQ-RVI not run",
        (Cell::NotSettled, _) | (_, Cell::NotSettled) => "not comparable: a controller does not settle within the run",
        (Cell::Value(a), Cell::Value(b)) if a == 0.0 && b == 0.0 => "does not reproduce: 0 for both",
        _ => match (row.sim_improvement(), row.paper_improvement()) {
            (Some(s), Some(p)) if s.signum() == p.signum() => {
                if close(row.lqi, row.paper.0) && close(row.lqrvi, row.paper.1) {
                    "reproduces (direction, and both values within 25 %)"
                } else {
                    "direction reproduces, values differ"
                }
            }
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
- Improvement % = (LQI - LQ-RVI) / LQI x 100: positive when LQ-RVI is lower (better).\n";

/// Why the measured rows differ from the article, for this run.
pub fn reasons(config: &RunConfig, scenarios: &[ScenarioId]) -> String {
    let mut md = String::from("## Why rows differ from the article\n\n");
    let mut bullet = |s: String| {
        let _ = writeln!(md, "- {s}");
    };
    let plant_overrides: Vec<&str> =
        config.overrides.iter().filter(|o| o.starts_with("plant.")).map(String::as_str).collect();
    let with = if plant_overrides.is_empty() {
        String::new()
    } else {
        format!(" (with the overrides {})", plant_overrides.join(", "))
    };
    let lqrvi = config.ran(Controller::LqRvi);
    let modulator_note = if lqrvi {
        " LQ-RVI's modulator was tuned on the rig, largely against stiction (Section 3): without it, much of its \
         advantage has nothing to act on."
    } else {
        ""
    };
    if config.rig {
        bullet(format!(
            "The plant here is the rig through {}{with}: the measured columns are measurements of that hardware \
             (or of the emulator or the firmware in simavr standing in for it), as the article's are of its rig, \
             not of the same rig: its friction, motors, encoder and timing are its own.",
            config.plant_fmu
        ));
    } else {
        match config.plant_model {
            presets::PlantModel::Linear => bullet(format!(
                "The article's numbers are hardware measurements; the plant here is the linear model of Eq. 10{with} \
                 with no stiction, Coulomb friction, dead zone, sensor noise, or propeller dynamics.{modulator_note}"
            )),
            presets::PlantModel::RigLike => bullet(format!(
                "The article's numbers are hardware measurements; the plant here is SPEC.md section 3's rig-like \
                 model{with}: sin gravity, Coulomb friction {} N m and Karnopp stiction {} N m, a {} V motor dead \
                 zone, the controller reading a {}-count encoder through a {} ms dirty derivative, and one sample \
                 of delay (the Jacobi master); round values of the right order, not the article's rig, which it \
                 does not characterise, and no propeller dynamics.",
                presets::RIG_LIKE_TAU_C,
                presets::RIG_LIKE_TAU_S,
                presets::RIG_LIKE_V_DB,
                presets::RIG_LIKE_CPR,
                presets::RIG_LIKE_TAU * 1e3
            )),
        }
    }
    if let Some(what) = config.master.what_it_adds() {
        // The rig-like model's delay is this master's (it cannot run Gauss-Seidel).
        let instead = if !config.rig && config.plant_model == presets::PlantModel::RigLike {
            ""
        } else {
            " The default Gauss-Seidel master has none."
        };
        bullet(format!("{what}{instead}"));
    }
    match config.preset {
        Preset::Calibrated => bullet(
            "Table 1 cannot hold 60 deg within 12 V (DC gain 0.0302 rad/V: 34.7 V needed). The `calibrated` preset \
             makes the actuator 7.14x stronger and divides the gains by 7.14, so theta(t) is that of Table 1 with \
             the published gains; the factor is fitted to one number (LQI U_ms in test A)."
                .into(),
        ),
        Preset::Table1 => bullet(
            "This run uses Table 1 as printed (preset `table1`): it cannot hold 60 deg within 12 V (DC gain 0.0302 \
             rad/V: 34.7 V needed), so the controllers saturate and the arm stays short of the reference."
                .into(),
        ),
    }
    let gains = config.gain_words();
    if gains.starts_with("the ") {
        bullet(
            "The published gains do not follow from the published Q and R (the ARE forces |k_eps| = 6.67, 11.24 is \
             printed), and their sign is reversed (SPEC.md section 1); this run uses them sign-corrected."
                .into(),
        );
    } else {
        bullet(format!(
            "The gains of this run are not the published ones ({gains}); the controllers reported: {}.",
            config.gain_lines().join("; ")
        ));
    }
    let modulator_overridden = config.overrides.iter().any(|o| o.contains("alpha_max="));
    if lqrvi && !modulator_overridden {
        bullet(
            "The LQ-RVI modulator m = sech(alpha edot^2) has alpha close to alpha_max = 36.8 once the reference is \
             constant, so it suppresses the integral whenever the arm moves (edot = -thetadot). The integral \
             carries the holding voltage, so the arm sags and creeps to the reference; disturbances (D, E) make it \
             drop further (SPEC.md section 3: the printed law behaves badly without the rig's friction)."
                .into(),
        );
    }
    if lqrvi {
        let others: Vec<String> = RviForm::ALL
            .iter()
            .filter(|f| **f != config.reading)
            .map(|f| format!("`--rvi-form {}`", f.name()))
            .collect();
        bullet(format!(
            "Eq. 37 is ambiguous; this run uses the {} reading ({}), the others are {}. thd_max and thdd_max are \
             not given (defaults 1 rad/s and 10 rad/s^2).",
            config.reading.name(),
            reading_words(config.reading),
            others.join(" and ")
        ));
    }
    if scenarios.contains(&ScenarioId::B) {
        bullet("Added mass (B): the lever arm is not given (0.10 m assumed).".into());
    }
    if scenarios.contains(&ScenarioId::E) {
        bullet("Payload (E): modelled as the static moment at the operating point from 30 s.".into());
    }
    if scenarios.contains(&ScenarioId::C) {
        bullet("Noise (C): one held Gaussian sequence, not the rig's noise.".into());
    }
    bullet(
        "Settling and recovery use a 2 % band on sampled data (SPEC.md section 5); the article does not define its \
         band. U_ms excludes the D pulses (they are added after the controller)."
            .into(),
    );
    md
}

fn reading_words(r: RviForm) -> &'static str {
    match r {
        RviForm::Recursive => "Eq. 37 as printed: the running integral is multiplied by m every sample",
        RviForm::OutputModulation => "the integral accumulates unmodulated and m scales what enters u",
        RviForm::Increment => "m scales each increment of the integral",
    }
}

/// The markdown report of `results` with the record `config`.
pub fn report(results: &[RunResult], config: &RunConfig, scenarios: &[ScenarioId]) -> String {
    let mut md = String::new();
    let source = if config.rig { "rig" } else { "sim" };
    let on = if config.rig { "on the rig (RigAdapter)" } else { "in simulation" };
    let _ = writeln!(md, "# Reproduction of Table 2 {on}\n");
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
    let (mut agree, mut total, mut both_close, mut lqi_close) = (0, 0, 0, 0);
    let ran = |c: Controller| config.ran(c);
    for &id in scenarios {
        let _ = writeln!(md, "## Scenario {}: {}\n", id.letter(), id.what());
        let _ = writeln!(
            md,
            "| metric | LQI {source} | LQ-RVI {source} | improvement {source} % | LQI paper | LQ-RVI paper | improvement paper % | LQI within 25 % | verdict |"
        );
        let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|");
        for row in rows(results, id) {
            let (lqi, lqrvi) = (cell(ran(Controller::Lqi), row.lqi), cell(ran(Controller::LqRvi), row.lqrvi));
            let v = verdict(&row, lqi, lqrvi);
            let compared = !matches!(lqi, Cell::NotRun) && !matches!(lqrvi, Cell::NotRun);
            total += usize::from(compared);
            if v.starts_with("reproduces") || v.starts_with("direction") {
                agree += 1;
            }
            if v.starts_with("reproduces") {
                both_close += 1;
            }
            let lqi_ok = close(row.lqi, row.paper.0);
            lqi_close += usize::from(lqi_ok && compared);
            let _ = writeln!(
                md,
                "| {} [{}] | {} | {} | {} | {:.2} | {:.2} | {} | {} | {} |",
                row.metric.key(),
                row.metric.unit(),
                fmt(lqi),
                fmt(lqrvi),
                if compared { row.sim_improvement().map_or("-".into(), |v| format!("{v:.1}")) } else { "-".into() },
                row.paper.0,
                row.paper.1,
                row.paper_improvement().map_or("-".into(), |v| format!("{v:.1}")),
                if matches!(lqi, Cell::NotRun) {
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
        for r in results.iter().filter(|r| r.scenario == id) {
            let notes = super::output::notes(r);
            if !notes.is_empty() {
                let _ = writeln!(md, "{}", notes.lines().map(|l| format!("- {l}")).collect::<Vec<_>>().join("\n"));
                let _ = writeln!(md);
            }
        }
    }
    let _ = writeln!(md, "## Summary\n");
    if total == 0 {
        let who = if ran(Controller::Lqi) { "LQI" } else { "LQ-RVI" };
        let _ = writeln!(md, "Only {who} ran: there is no comparison of the two controllers to summarise.\n");
    } else {
        let _ = writeln!(
            md,
            "Of {total} compared {}, the measured LQI is within 25 % of the article's LQI in {lqi_close}. LQ-RVI \
             improves on LQI in the same direction as the article in {agree}; in {both_close} of them both measured \
             values are also within 25 % of the article's. A lower U_ms is only an improvement when the tracking is \
             as good: read it together with E_ss and t_s.\n",
            if total == 1 { "row" } else { "rows" }
        );
    }
    md.push_str(DEFINITIONS);
    md.push('\n');
    md.push_str(&reasons(config, scenarios));
    md
}
