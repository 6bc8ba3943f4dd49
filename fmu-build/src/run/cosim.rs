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
/// Most outputs one instance records (the controller's nine).
const MAX_OUT: usize = 9;

/// One connection of `closed_loop::CONNECTIONS`: where its value is among the source's
/// recorded outputs, and the value it carries (kept apart from the recorded outputs, since a
/// Jacobi master's connections start at 0 while the outputs are read at t0).
struct Wire {
    from: Role,
    from_slot: usize,
    value: Cell<f64>,
}

/// One instance of the loop: the outputs it records (read once per communication point,
/// which also feeds its connections) and the inputs it is given.
struct Side<'a> {
    inst: &'a Instance<'a>,
    out_vrs: Vec<u32>,
    out: Cell<[f64; MAX_OUT]>,
    in_vrs: Vec<u32>,
    /// The wire behind each of `in_vrs`.
    in_wires: Vec<usize>,
}

/// The three instances with their connections resolved.
pub struct Loop<'a> {
    signals: Side<'a>,
    controller: Side<'a>,
    plant: Side<'a>,
    wires: Vec<Wire>,
    has_current: bool,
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
        let mut plant_names = vec!["theta", "thetadot", "thetaddot"];
        let has_current = plant.has("I");
        if has_current {
            plant_names.push("I");
        }
        let side = |inst: &'a Instance<'a>, names: &[&str]| -> Result<Side<'a>, String> {
            Ok(Side {
                inst,
                out_vrs: vrs(inst, names)?,
                out: Cell::new([0.0; MAX_OUT]),
                in_vrs: vec![],
                in_wires: vec![],
            })
        };
        let mut sides = [side(signals, &SIG_OUT)?, side(controller, &CTRL_OUT)?, side(plant, &plant_names)?];
        let index = |r: Role| match r {
            Role::Signals => 0,
            Role::Controller => 1,
            Role::Plant => 2,
        };
        let recorded = [&SIG_OUT[..], &CTRL_OUT[..], &plant_names[..]];
        let mut wires = Vec::with_capacity(CONNECTIONS.len());
        for c in &CONNECTIONS {
            let from_slot = recorded[index(c.from)]
                .iter()
                .position(|n| *n == c.name)
                .ok_or_else(|| format!("the connected output {}.{} is not recorded", c.from.name(), c.name))?;
            let to = &mut sides[index(c.to)];
            to.in_vrs.push(to.inst.vr(c.name)?);
            to.in_wires.push(wires.len());
            wires.push(Wire { from: c.from, from_slot, value: Cell::new(0.0) });
        }
        let [signals, controller, plant] = sides;
        Ok(Loop { signals, controller, plant, wires, has_current })
    }

    fn side(&self, role: Role) -> &Side<'a> {
        match role {
            Role::Signals => &self.signals,
            Role::Controller => &self.controller,
            Role::Plant => &self.plant,
        }
    }

    /// Reads the recorded outputs of `role` (one call).
    fn read(&self, role: Role) -> Result<(), String> {
        let s = self.side(role);
        let mut out = s.out.get();
        s.inst.get(&s.out_vrs, &mut out[..s.out_vrs.len()])?;
        s.out.set(out);
        Ok(())
    }

    /// Reads the outputs of `role` and puts its connected ones on their wires.
    fn fetch(&self, role: Role) -> Result<(), String> {
        self.read(role)?;
        let out = self.side(role).out.get();
        for w in self.wires.iter().filter(|w| w.from == role) {
            w.value.set(out[w.from_slot]);
        }
        Ok(())
    }

    /// Sets the connected inputs of `role` from their wires (one call).
    fn deliver(&self, role: Role) -> Result<(), String> {
        let s = self.side(role);
        let mut values = [0.0; CONNECTIONS.len()];
        for (v, &w) in values.iter_mut().zip(&s.in_wires) {
            *v = self.wires[w].value.get();
        }
        s.inst.set(&s.in_vrs, &values[..s.in_vrs.len()])
    }

    /// The recorded row at `t`, from the outputs last read.
    fn row(&self, t: f64) -> [f64; COLUMNS.len()] {
        let (s, p, c) = (self.signals.out.get(), self.plant.out.get(), self.controller.out.get());
        let current = if self.has_current { p[3] } else { f64::NAN };
        [t, s[0], p[0], p[1], p[2], current, c[0], s[1], s[2], s[3], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8]]
    }

    /// Ends initialisation of the three instances (all in initialisation mode). Gauss-Seidel:
    /// signals and plant first, then their initial outputs go into the controller while it
    /// is still in initialisation mode, so its tick at t0 sees them. Jacobi: every
    /// connection starts at 0, as in fmpy's simulate_ssp.
    pub fn initialize(&self, master: Master) -> Result<(), String> {
        self.signals.inst.exit_initialization()?;
        self.plant.inst.exit_initialization()?;
        if master == Master::GaussSeidel {
            self.fetch(Role::Signals)?;
            self.fetch(Role::Plant)?;
            self.deliver(Role::Controller)?;
        }
        self.controller.inst.exit_initialization()?;
        match master {
            Master::GaussSeidel => self.fetch(Role::Controller),
            // The outputs at t0 are recorded; the connections stay at 0.
            Master::Jacobi => [Role::Signals, Role::Plant, Role::Controller].into_iter().try_for_each(|r| self.read(r)),
        }
    }

    /// Runs `n` steps of `h` from t = 0 (after `initialize`) and records n + 1 rows; `on_step`
    /// sees each k.
    pub fn run(&self, master: Master, h: f64, n: usize, mut on_step: impl FnMut(usize)) -> Result<Trace, String> {
        let mut rows = Vec::with_capacity(n + 1);
        rows.push(self.row(0.0));
        for k in 0..n {
            let t = k as f64 * h;
            match master {
                Master::GaussSeidel => {
                    // The plant holds u(t) and the disturbances at t over (t, t + h]; the
                    // controller's tick at t + h then sees the plant and signals at t + h.
                    self.deliver(Role::Plant)?;
                    self.signals.inst.step(t, h)?;
                    self.plant.inst.step(t, h)?;
                    self.fetch(Role::Signals)?;
                    self.fetch(Role::Plant)?;
                    self.deliver(Role::Controller)?;
                    self.controller.inst.step(t, h)?;
                    self.fetch(Role::Controller)?;
                }
                Master::Jacobi => {
                    // Every instance steps with the values of t; then all are read.
                    self.signals.inst.step(t, h)?;
                    self.deliver(Role::Controller)?;
                    self.controller.inst.step(t, h)?;
                    self.deliver(Role::Plant)?;
                    self.plant.inst.step(t, h)?;
                    for role in [Role::Signals, Role::Plant, Role::Controller] {
                        self.fetch(role)?;
                    }
                }
            }
            rows.push(self.row((k + 1) as f64 * h));
            on_step(k);
        }
        Ok(Trace { rows })
    }
}
