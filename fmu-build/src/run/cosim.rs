//! The closed loop signals -> controller -> plant through the packaged FMUs, stepped by a
//! Gauss-Seidel or a Jacobi master (SPEC.md section 6).

use crate::master::Instance;

/// How the master orders the exchange. Both obey FMI 2.0 section 4.2.4: after
/// initialisation an instance's outputs are read only after its fmi2DoStep, never after an
/// fmi2SetXXX without a step in between.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Master {
    /// Signals and plant step over (t, t + h] first, their outputs at t + h go into the
    /// controller, which then steps over the same interval: its tick at t + h sees the
    /// plant at t + h, so the loop has no delay (SPEC.md section 6).
    GaussSeidel,
    /// Every FMU steps from the values of t; every connection carries the value of the
    /// previous communication point (and 0 before the first one), as SSP masters such as
    /// fmpy's simulate_ssp do: one sample of delay.
    Jacobi,
}

/// The columns of a recorded run.
pub const COLUMNS: [&str; 18] = [
    "t",
    "theta_ref",
    "theta",
    "thetadot",
    "thetaddot",
    "I",
    "u",
    "u_dist",
    "tau_d",
    "e_noise",
    "e",
    "eps",
    "m",
    "alpha",
    "delta",
    "brk",
    "thref_dot",
    "thref_ddot",
];

/// Column index by name.
pub fn col(name: &str) -> usize {
    COLUMNS.iter().position(|c| *c == name).unwrap_or(usize::MAX)
}

/// One row per communication point t_k = k h, k = 0..n.
pub struct Trace {
    /// The rows.
    pub rows: Vec<[f64; COLUMNS.len()]>,
}

impl Trace {
    /// One column.
    pub fn column(&self, name: &str) -> Vec<f64> {
        let i = col(name);
        self.rows.iter().map(|r| r[i]).collect()
    }
}

const SIG_OUT: [&str; 4] = ["theta_ref", "u_dist", "tau_d", "e_noise"];
const CTRL_IN: [&str; 5] = ["theta_ref", "theta", "thetadot", "thetaddot", "e_noise"];
const CTRL_OUT: [&str; 9] = ["u", "e", "eps", "m", "alpha", "delta", "brk", "thref_dot", "thref_ddot"];

/// The three instances with their value references resolved.
pub struct Loop<'a> {
    signals: &'a Instance<'a>,
    controller: &'a Instance<'a>,
    plant: &'a Instance<'a>,
    sig_out: Vec<u32>,
    ctrl_in: Vec<u32>,
    ctrl_out: Vec<u32>,
    plant_u: u32,
    /// The plant's disturbance inputs, where it has them (the rig has only u).
    plant_dist: Vec<u32>,
    plant_dist_from: Vec<usize>,
    plant_out: Vec<u32>,
}

fn vrs(inst: &Instance, names: &[&str]) -> Result<Vec<u32>, String> {
    names.iter().map(|n| inst.vr(n)).collect()
}

impl<'a> Loop<'a> {
    /// Resolves every connection; a missing port is an error naming it.
    pub fn new(
        signals: &'a Instance<'a>,
        controller: &'a Instance<'a>,
        plant: &'a Instance<'a>,
    ) -> Result<Self, String> {
        let mut plant_out = vrs(plant, &["theta", "thetadot", "thetaddot"])?;
        if plant.has("I") {
            plant_out.push(plant.vr("I")?);
        }
        let (mut plant_dist, mut plant_dist_from) = (vec![], vec![]);
        for (i, name) in [(1, "u_dist"), (2, "tau_d")] {
            if plant.has(name) {
                plant_dist.push(plant.vr(name)?);
                plant_dist_from.push(i);
            }
        }
        Ok(Loop {
            signals,
            controller,
            plant,
            sig_out: vrs(signals, &SIG_OUT)?,
            ctrl_in: vrs(controller, &CTRL_IN)?,
            ctrl_out: vrs(controller, &CTRL_OUT)?,
            plant_u: plant.vr("u")?,
            plant_dist,
            plant_dist_from,
            plant_out,
        })
    }

    fn row(t: f64, s: &[f64; 4], p: &[f64; 4], c: &[f64; 9], has_current: bool) -> [f64; COLUMNS.len()] {
        let current = if has_current { p[3] } else { f64::NAN };
        [t, s[0], p[0], p[1], p[2], current, c[0], s[1], s[2], s[3], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8]]
    }

    fn set_plant_disturbances(&self, s: &[f64; 4]) -> Result<(), String> {
        let values: Vec<f64> = self.plant_dist_from.iter().map(|&i| s[i]).collect();
        self.plant.set(&self.plant_dist, &values)
    }

    fn read(&self, s: &mut [f64; 4], p: &mut [f64; 4], c: &mut [f64; 9]) -> Result<(), String> {
        self.signals.get(&self.sig_out, s)?;
        self.plant.get(&self.plant_out, &mut p[..self.plant_out.len()])?;
        self.controller.get(&self.ctrl_out, c)
    }

    /// Ends initialisation of the three instances (all in initialisation mode). Gauss-Seidel:
    /// signals and plant first, then their initial outputs go into the controller while it
    /// is still in initialisation mode, so its tick at t0 sees them. Jacobi: every
    /// connection starts at 0, as in fmpy's simulate_ssp.
    pub fn initialize(&self, master: Master) -> Result<(), String> {
        self.signals.exit_initialization()?;
        self.plant.exit_initialization()?;
        if master == Master::GaussSeidel {
            let (mut s, mut p) = ([0.0; 4], [0.0; 4]);
            self.signals.get(&self.sig_out, &mut s)?;
            self.plant.get(&self.plant_out, &mut p[..self.plant_out.len()])?;
            self.controller.set(&self.ctrl_in, &[s[0], p[0], p[1], p[2], s[3]])?;
        }
        self.controller.exit_initialization()
    }

    /// Runs `n` steps of `h` from t = 0 (after `initialize`) and records n + 1 rows; `on_step`
    /// sees each k.
    pub fn run(&self, master: Master, h: f64, n: usize, mut on_step: impl FnMut(usize)) -> Result<Trace, String> {
        let has_current = self.plant_out.len() == 4;
        let mut rows = Vec::with_capacity(n + 1);
        let (mut s, mut p, mut c) = ([0.0; 4], [0.0; 4], [0.0; 9]);
        self.read(&mut s, &mut p, &mut c)?;
        rows.push(Self::row(0.0, &s, &p, &c, has_current));
        match master {
            Master::GaussSeidel => {
                for k in 0..n {
                    let t = k as f64 * h;
                    // The plant holds u(t) and the disturbances at t over (t, t + h].
                    self.plant.set(&[self.plant_u], &[c[0]])?;
                    self.set_plant_disturbances(&s)?;
                    self.signals.step(t, h)?;
                    self.plant.step(t, h)?;
                    self.signals.get(&self.sig_out, &mut s)?;
                    self.plant.get(&self.plant_out, &mut p[..self.plant_out.len()])?;
                    // The controller's tick at t + h from the plant and signals at t + h.
                    self.controller.set(&self.ctrl_in, &[s[0], p[0], p[1], p[2], s[3]])?;
                    self.controller.step(t, h)?;
                    self.controller.get(&self.ctrl_out, &mut c)?;
                    rows.push(Self::row((k + 1) as f64 * h, &s, &p, &c, has_current));
                    on_step(k);
                }
            }
            Master::Jacobi => {
                // Every connection starts at 0 and then carries the previous point's value.
                let (mut cs, mut cp, mut cc) = ([0.0; 4], [0.0; 4], [0.0; 9]);
                for k in 0..n {
                    let t = k as f64 * h;
                    self.signals.step(t, h)?;
                    self.controller.set(&self.ctrl_in, &[cs[0], cp[0], cp[1], cp[2], cs[3]])?;
                    self.controller.step(t, h)?;
                    self.plant.set(&[self.plant_u], &[cc[0]])?;
                    self.set_plant_disturbances(&cs)?;
                    self.plant.step(t, h)?;
                    self.read(&mut s, &mut p, &mut c)?;
                    (cs, cp, cc) = (s, p, c);
                    rows.push(Self::row((k + 1) as f64 * h, &s, &p, &c, has_current));
                    on_step(k);
                }
            }
        }
        Ok(Trace { rows })
    }
}
