//! What the per-step benchmarks feed each FMU: the inputs it sees in the A-F loop itself (each
//! scenario run once with LQ-RVI, row by row), so every step takes the varying inputs a real
//! loop gives it. A constant input is cheaper than any loop (the controller's modulator and
//! estimators take their fast paths), and the C host, the importer and the direct call all
//! cycle through the same rows.

use vtol_fmi::scenario::ScenarioId;

use crate::run::presets::Controller;
use crate::run::{run_one, Archives, RunOptions};

/// The plant's inputs, in this order, as the loop wires them.
pub const PLANT: [&str; 3] = ["u", "u_dist", "tau_d"];
/// The controller's inputs, in this order.
pub const CONTROLLER: [&str; 5] = ["theta_ref", "theta", "thetadot", "thetaddot", "e_noise"];

/// Rows of inputs, `names.len()` values each, flattened.
pub struct Trajectory {
    /// The input names, in the order of each row.
    pub names: &'static [&'static str],
    /// Row k's values at `k * names.len()..`.
    pub values: Vec<f64>,
}

impl Trajectory {
    /// How many rows.
    pub fn rows(&self) -> usize {
        self.values.len() / self.names.len().max(1)
    }

    /// Row `k`, wrapping around.
    pub fn row(&self, k: usize) -> &[f64] {
        let n = self.names.len();
        let rows = self.rows().max(1);
        &self.values[(k % rows) * n..(k % rows) * n + n]
    }
}

/// The plant's and the controller's inputs over scenarios A-F (LQ-RVI, the runner's default
/// configuration), concatenated.
pub fn loop_inputs(archives: &Archives, opts: &RunOptions) -> Result<(Trajectory, Trajectory), String> {
    let mut plant = Trajectory { names: &PLANT, values: Vec::new() };
    let mut controller = Trajectory { names: &CONTROLLER, values: Vec::new() };
    for &id in ScenarioId::ALL {
        let run = run_one(archives, opts, id, Controller::LqRvi, |_| {})?;
        for t in [&mut plant, &mut controller] {
            let cols: Vec<Vec<f64>> = t.names.iter().map(|n| run.trace.column(n)).collect();
            if let Some(missing) = t.names.iter().zip(&cols).find(|(_, c)| c.is_empty()) {
                return Err(format!("the loop's trace has no column {}", missing.0));
            }
            for k in 0..cols[0].len() {
                t.values.extend(cols.iter().map(|c| c[k]));
            }
        }
    }
    if let Some(v) = plant.values.iter().chain(&controller.values).find(|v| !v.is_finite()) {
        return Err(format!("the loop's inputs hold {v}"));
    }
    Ok((plant, controller))
}
