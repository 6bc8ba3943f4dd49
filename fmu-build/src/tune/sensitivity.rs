//! `fmu-build sensitivity`: Table 3. Ka, alpha_max and delta_max of the LQ-RVI controller each
//! at +10 %, nominal and -10 % (the others nominal), experiment A, the four metrics, beside the
//! article's numbers.

use std::fmt::Write as _;

use rayon::prelude::*;
use vtol_fmi::metrics::Metrics;
use vtol_fmi::scenario::ScenarioId;

use crate::run::presets::Controller;
use crate::run::{run_one, Archives, RunOptions};

/// The three parameters, as LqRviController names them.
pub const PARAMS: [&str; 3] = ["Ka", "alpha_max", "delta_max"];
/// The factors of the columns, in the article's order.
pub const FACTORS: [f64; 3] = [1.1, 1.0, 0.9];

/// Table 3 of the article: per parameter, per metric (E_ss deg, OS deg, t_s s, U_ms V^2),
/// the values at +10 %, nominal, -10 %.
pub const ARTICLE: [[[f64; 3]; 4]; 3] = [
    [[8.17, 8.85, 9.87], [10.27, 2.02, 1.01], [8.72, 5.96, 11.05], [22.05, 19.96, 18.84]],
    [[8.25, 8.85, 10.09], [15.47, 2.02, 1.39], [7.85, 5.96, 11.14], [21.92, 19.96, 18.92]],
    [[8.11, 8.85, 10.83], [9.01, 2.02, 1.87], [9.66, 5.96, 12.52], [22.38, 19.96, 19.13]],
];

const METRICS: [(&str, &str); 4] = [("E_ss", "deg"), ("OS", "deg"), ("t_s", "s"), ("U_ms", "V^2")];

fn metric(m: &Metrics, i: usize) -> Option<f64> {
    match i {
        0 => Some(m.e_ss),
        1 => m.os,
        2 => m.t_s,
        _ => Some(m.u_ms),
    }
}

/// The metrics of each parameter at each factor: `[param][factor]`.
pub type Grid = Vec<Vec<Metrics>>;

/// Runs the nine cases (in parallel) around `nominal` (Ka, alpha_max, delta_max).
pub fn run(base: &RunOptions, nominal: [f64; 3]) -> Result<Grid, String> {
    let cases: Vec<(usize, usize)> = (0..3).flat_map(|p| (0..3).map(move |f| (p, f))).collect();
    let results: Vec<Result<Metrics, String>> = cases
        .par_iter()
        .map_init(
            || Archives::open(base),
            |archives, &(p, f)| {
                let archives = archives.as_ref().map_err(Clone::clone)?;
                let mut o = base.clone();
                o.lqrvi_extra.extend(PARAMS.iter().enumerate().map(|(i, n)| {
                    let v = if i == p { nominal[i] * FACTORS[f] } else { nominal[i] };
                    (n.to_string(), v)
                }));
                Ok(run_one(archives, &o, ScenarioId::A, Controller::LqRvi, |_| {})?.metrics)
            },
        )
        .collect();
    let mut flat = results.into_iter().collect::<Result<Vec<_>, _>>()?.into_iter();
    Ok((0..3).map(|_| flat.by_ref().take(3).collect()).collect())
}

fn cell(v: Option<f64>) -> String {
    v.map_or("n.s.".into(), |v| format!("{v:.2}"))
}

/// Table 3 as markdown: simulated and article values side by side.
pub fn table(grid: &Grid, nominal: [f64; 3], header: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "Table 3, experiment A, LQ-RVI [{header}]\n");
    let _ = writeln!(
        s,
        "| parameter | metric | +10 % sim | nominal sim | -10 % sim | +10 % article | nominal article | -10 % article |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
    for (p, name) in PARAMS.iter().enumerate() {
        for (i, (m, unit)) in METRICS.iter().enumerate() {
            let label = if i == 0 { format!("{name} = {:.4}", nominal[p]) } else { String::new() };
            let sim: Vec<String> = grid[p].iter().map(|mt| cell(metric(mt, i))).collect();
            let art = ARTICLE[p][i];
            let _ = writeln!(
                s,
                "| {label} | {m} [{unit}] | {} | {} | {} | {:.2} | {:.2} | {:.2} |",
                sim[0], sim[1], sim[2], art[0], art[1], art[2]
            );
        }
    }
    s
}

/// The grid as JSON: {param: {"+10%"|"nominal"|"-10%": {metric: value|null}}}.
pub fn json(grid: &Grid, nominal: [f64; 3]) -> serde_json::Value {
    let mut root = serde_json::Map::new();
    for (p, name) in PARAMS.iter().enumerate() {
        let mut by = serde_json::Map::new();
        for (f, col) in ["+10%", "nominal", "-10%"].iter().enumerate() {
            let mut m = serde_json::Map::new();
            m.insert("value".into(), serde_json::json!(nominal[p] * FACTORS[f]));
            for (i, (key, _)) in METRICS.iter().enumerate() {
                m.insert((*key).into(), serde_json::json!(metric(&grid[p][f], i)));
            }
            by.insert((*col).into(), serde_json::Value::Object(m));
        }
        root.insert((*name).into(), serde_json::Value::Object(by));
    }
    serde_json::Value::Object(root)
}
