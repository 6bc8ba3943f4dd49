//! The closed loop signals -> controller -> plant through the packaged FMUs, stepped by a
//! Gauss-Seidel or a Jacobi master (SPEC.md section 6).

use std::cell::Cell;

use crate::closed_loop::{Role, CONNECTIONS};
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
const CTRL_OUT: [&str; 9] = ["u", "e", "eps", "m", "alpha", "delta", "brk", "thref_dot", "thref_ddot"];

/// One connection of `closed_loop::CONNECTIONS` between two of the three instances, its
/// value references resolved, and the value it carries.
struct Wire {
    from: Role,
    to: Role,
    from_vr: u32,
    to_vr: u32,
    value: Cell<f64>,
}

/// The three instances with their connections resolved.
pub struct Loop<'a> {
    signals: &'a Instance<'a>,
    controller: &'a Instance<'a>,
    plant: &'a Instance<'a>,
    wires: Vec<Wire>,
    sig_out: Vec<u32>,
    ctrl_out: Vec<u32>,
    plant_out: Vec<u32>,
}

fn vrs(inst: &Instance, names: &[&str]) -> Result<Vec<u32>, String> {
    names.iter().map(|n| inst.vr(n)).collect()
}

impl<'a> Loop<'a> {
    /// Resolves every connection of the loop's table; a missing port is an error naming it.
    pub fn new(
        signals: &'a Instance<'a>,
        controller: &'a Instance<'a>,
        plant: &'a Instance<'a>,
    ) -> Result<Self, String> {
        let by_role = |r: Role| match r {
            Role::Signals => signals,
            Role::Controller => controller,
            Role::Plant => plant,
        };
        let wires = CONNECTIONS
            .iter()
            .map(|c| {
                Ok(Wire {
                    from: c.from,
                    to: c.to,
                    from_vr: by_role(c.from).vr(c.name)?,
                    to_vr: by_role(c.to).vr(c.name)?,
                    value: Cell::new(0.0),
                })
            })
            .collect::<Result<_, String>>()?;
        let mut plant_out = vrs(plant, &["theta", "thetadot", "thetaddot"])?;
        if plant.has("I") {
            plant_out.push(plant.vr("I")?);
        }
        Ok(Loop {
            signals,
            controller,
            plant,
            wires,
            sig_out: vrs(signals, &SIG_OUT)?,
            ctrl_out: vrs(controller, &CTRL_OUT)?,
            plant_out,
        })
    }

    fn instance(&self, role: Role) -> &Instance<'a> {
        match role {
            Role::Signals => self.signals,
            Role::Controller => self.controller,
            Role::Plant => self.plant,
        }
    }

    /// Reads the connected outputs of `role` into their wires.
    fn fetch(&self, role: Role) -> Result<(), String> {
        let mut v = [0.0];
        for w in self.wires.iter().filter(|w| w.from == role) {
            self.instance(role).get(&[w.from_vr], &mut v)?;
            w.value.set(v[0]);
        }
        Ok(())
    }

    /// Sets the connected inputs of `role` from their wires.
    fn deliver(&self, role: Role) -> Result<(), String> {
        for w in self.wires.iter().filter(|w| w.to == role) {
            self.instance(role).set(&[w.to_vr], &[w.value.get()])?;
        }
        Ok(())
    }

    fn row(&self, t: f64) -> Result<[f64; COLUMNS.len()], String> {
        let (mut s, mut p, mut c) = ([0.0; 4], [f64::NAN; 4], [0.0; 9]);
        self.signals.get(&self.sig_out, &mut s)?;
        self.plant.get(&self.plant_out, &mut p[..self.plant_out.len()])?;
        self.controller.get(&self.ctrl_out, &mut c)?;
        Ok([t, s[0], p[0], p[1], p[2], p[3], c[0], s[1], s[2], s[3], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8]])
    }

    /// Ends initialisation of the three instances (all in initialisation mode). Gauss-Seidel:
    /// signals and plant first, then their initial outputs go into the controller while it
    /// is still in initialisation mode, so its tick at t0 sees them. Jacobi: every
    /// connection starts at 0, as in fmpy's simulate_ssp.
    pub fn initialize(&self, master: Master) -> Result<(), String> {
        self.signals.exit_initialization()?;
        self.plant.exit_initialization()?;
        if master == Master::GaussSeidel {
            self.fetch(Role::Signals)?;
            self.fetch(Role::Plant)?;
            self.deliver(Role::Controller)?;
        }
        self.controller.exit_initialization()?;
        if master == Master::GaussSeidel {
            self.fetch(Role::Controller)?;
        }
        Ok(())
    }

    /// Runs `n` steps of `h` from t = 0 (after `initialize`) and records n + 1 rows; `on_step`
    /// sees each k.
    pub fn run(&self, master: Master, h: f64, n: usize, mut on_step: impl FnMut(usize)) -> Result<Trace, String> {
        let mut rows = Vec::with_capacity(n + 1);
        rows.push(self.row(0.0)?);
        for k in 0..n {
            let t = k as f64 * h;
            match master {
                Master::GaussSeidel => {
                    // The plant holds u(t) and the disturbances at t over (t, t + h]; the
                    // controller's tick at t + h then sees the plant and signals at t + h.
                    self.deliver(Role::Plant)?;
                    self.signals.step(t, h)?;
                    self.plant.step(t, h)?;
                    self.fetch(Role::Signals)?;
                    self.fetch(Role::Plant)?;
                    self.deliver(Role::Controller)?;
                    self.controller.step(t, h)?;
                    self.fetch(Role::Controller)?;
                }
                Master::Jacobi => {
                    // Every instance steps with the values of t; then all are read.
                    self.signals.step(t, h)?;
                    self.deliver(Role::Controller)?;
                    self.controller.step(t, h)?;
                    self.deliver(Role::Plant)?;
                    self.plant.step(t, h)?;
                    for role in [Role::Signals, Role::Plant, Role::Controller] {
                        self.fetch(role)?;
                    }
                }
            }
            rows.push(self.row((k + 1) as f64 * h)?);
            on_step(k);
        }
        Ok(Trace { rows })
    }
}
