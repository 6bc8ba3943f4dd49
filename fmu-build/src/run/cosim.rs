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
    /// previous communication point: one sample of delay. The initial values are resolved in
    /// initialisation mode first, as OMSimulator and libcosim do (FMI 2.0 sections 3.2.3 and
    /// 4.2.4 allow a get after a set there): the controller's u at t0 already answers the
    /// reference and the plant at t0, and the first step carries it.
    Jacobi,
    /// Jacobi stepping with every connection at 0 until the first communication point, as
    /// fmpy's simulate_ssp does (its start-up, kept to compare with it): the loop runs two
    /// samples behind `jacobi`.
    JacobiZeroStart,
}

impl Master {
    /// Every master.
    pub const ALL: [Master; 3] = [Master::GaussSeidel, Master::Jacobi, Master::JacobiZeroStart];

    /// The master named `name` (the command line's word).
    pub fn from_name(name: &str) -> Option<Master> {
        Master::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The master's name as the command line spells it (clap's derived value name: a test
    /// holds the two equal).
    pub fn name(self) -> &'static str {
        match self {
            Master::GaussSeidel => "gauss-seidel",
            Master::Jacobi => "jacobi",
            Master::JacobiZeroStart => "jacobi-zero-start",
        }
    }

    /// What this ordering adds to the loop, in a sentence for the run's report; None for
    /// Gauss-Seidel, the reproduction's zero-delay loop.
    pub fn what_it_adds(self) -> Option<String> {
        let name = self.name();
        match self {
            Master::GaussSeidel => None,
            Master::Jacobi => Some(format!(
                "The master, {name}, steps every FMU from the values of t, which puts one sample of delay between \
                 theta and u (the initial values resolved in initialisation mode, as libcosim and OMSimulator \
                 do)."
            )),
            Master::JacobiZeroStart => Some(format!(
                "The master, {name}, steps every FMU from the values of t, which puts one sample of delay \
                 between theta and u, and starts every connection at 0, as fmpy's simulate_ssp does: the controller \
                 first sees the reference after the first step, two samples behind `--master {}`.",
                Master::Jacobi.name()
            )),
        }
    }
}

/// The columns every recorded run has, in order; the plant's own recorded outputs
/// (`PLANT_RECORDED`) follow `thetaddot`.
pub const BASE_COLUMNS: [&str; 17] = [
    "t",
    "theta_ref",
    "theta",
    "thetadot",
    "thetaddot",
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

/// Outputs a plant may have beyond the loop's, recorded when it has them: the model's motor
/// current, and the rig adapter's diagnostics (so a rig run's CSV has no NaN column and
/// carries the link's health beside the angle). Real ones first, then Integer ones.
pub const PLANT_RECORDED: [(&str, bool); 10] = [
    ("I", false),
    ("rtt", false),
    ("sample_age", false),
    ("lateness", false),
    ("u_applied", false),
    ("late_steps", true),
    ("stale_steps", true),
    ("lost_telemetry", true),
    ("rig_rx_errors", true),
    ("crc_errors", true),
];

/// The models stepped beside a rig run, each with its theta's column: the linear model the
/// rig's settings describe, and SPEC.md section 3's rig-like one.
pub const MODEL_COLUMNS: [&str; 2] = ["theta_model", "theta_model_rig_like"];

/// Most columns a row has.
pub const MAX_COLUMNS: usize = BASE_COLUMNS.len() + PLANT_RECORDED.len() + MODEL_COLUMNS.len();

/// A recorded run, row after row of `columns` (what `tune` and `study` keep in memory; `run`
/// streams its rows to disk instead).
#[derive(Debug, Clone, Default)]
pub struct Trace {
    /// The column names.
    pub columns: Vec<&'static str>,
    /// The rows, one after the other.
    pub data: Vec<f64>,
}

impl Trace {
    /// An empty trace with these columns.
    pub fn new(columns: Vec<&'static str>) -> Trace {
        Trace { columns, data: Vec::new() }
    }

    /// Rows recorded.
    pub fn len(&self) -> usize {
        self.data.len().checked_div(self.columns.len()).unwrap_or(0)
    }

    /// Whether no row was recorded.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// One column (empty if the trace has no such column).
    pub fn column(&self, name: &str) -> Vec<f64> {
        let Some(i) = self.columns.iter().position(|c| *c == name) else { return Vec::new() };
        self.data.chunks_exact(self.columns.len()).map(|r| r[i]).collect()
    }

    /// The last row.
    pub fn last(&self) -> Option<&[f64]> {
        self.data.chunks_exact(self.columns.len()).next_back()
    }

    /// Appends a row (as many values as columns).
    pub fn push(&mut self, row: &[f64]) {
        self.data.extend_from_slice(row);
    }
}

/// The signals' outputs read at each point (the first four recorded; the reference's
/// derivatives only feed the controller, whose thref_dot and thref_ddot record what it used).
const SIG_OUT: [&str; 6] = ["theta_ref", "u_dist", "tau_d", "e_noise", "theta_ref_dot", "theta_ref_ddot"];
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
    /// The plant's recorded Real outputs beyond the loop's (read with the loop's outputs).
    plant_reals: usize,
    /// The plant's recorded Integer outputs, value references.
    plant_ints: Vec<u32>,
    ints: Cell<[i32; PLANT_RECORDED.len()]>,
    columns: Vec<&'static str>,
    /// After the experiment, the landing's reference (theta_ref, its rate and acceleration at
    /// the step's end) stands in for the signal source, which is no longer stepped: the
    /// scenario's disturbances and noise end with the experiment (`landing`).
    landing: Cell<Option<[f64; 3]>>,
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
        let present: Vec<(&'static str, bool)> =
            PLANT_RECORDED.iter().copied().filter(|(name, _)| plant.has(name)).collect();
        plant_names.extend(present.iter().filter(|(_, int)| !int).map(|(n, _)| *n));
        let plant_reals = plant_names.len() - 3;
        let plant_ints = present.iter().filter(|(_, int)| *int).map(|(n, _)| plant.vr(n)).collect::<Result<_, _>>()?;
        let mut columns: Vec<&'static str> = BASE_COLUMNS[..5].to_vec();
        columns.extend(present.iter().filter(|(n, _)| *n == "I").map(|(n, _)| *n));
        columns.extend(&BASE_COLUMNS[5..]);
        columns.extend(present.iter().filter(|(n, _)| *n != "I").map(|(n, _)| *n));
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
        let ints = Cell::new([0; PLANT_RECORDED.len()]);
        let landing = Cell::new(None);
        Ok(Loop { signals, controller, plant, wires, plant_reals, plant_ints, ints, columns, landing })
    }

    /// The columns of this loop's rows: the base columns with the plant's recorded outputs.
    pub fn columns(&self) -> &[&'static str] {
        &self.columns
    }

    fn side(&self, role: Role) -> &Side<'a> {
        match role {
            Role::Signals => &self.signals,
            Role::Controller => &self.controller,
            Role::Plant => &self.plant,
        }
    }

    /// Reads the recorded outputs of `role` (one call; the plant's Integer ones in another).
    fn read(&self, role: Role) -> Result<(), String> {
        let s = self.side(role);
        let mut out = s.out.get();
        s.inst.get(&s.out_vrs, &mut out[..s.out_vrs.len()])?;
        s.out.set(out);
        if role == Role::Plant && !self.plant_ints.is_empty() {
            let mut ints = self.ints.get();
            s.inst.get_integers(&self.plant_ints, &mut ints[..self.plant_ints.len()])?;
            self.ints.set(ints);
        }
        Ok(())
    }

    /// The plant's theta last read, rad.
    pub fn theta(&self) -> f64 {
        self.plant.out.get()[0]
    }

    /// The landing's reference for the next step's end (None: the signal source's own).
    pub fn land(&self, reference: Option<[f64; 3]>) {
        self.landing.set(reference);
    }

    /// Reads the outputs of `role` and puts its connected ones on their wires (the signal
    /// source's, while landing, from the landing's reference).
    fn fetch(&self, role: Role) -> Result<(), String> {
        match (role, self.landing.get()) {
            (Role::Signals, Some([r, r_dot, r_ddot])) => {
                let mut out = self.signals.out.get();
                // theta_ref, u_dist, tau_d, e_noise, theta_ref_dot, theta_ref_ddot (SIG_OUT).
                out[..SIG_OUT.len()].copy_from_slice(&[r, 0.0, 0.0, 0.0, r_dot, r_ddot]);
                self.signals.out.set(out);
            }
            _ => self.read(role)?,
        }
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

    /// The recorded row at `t`, from the outputs last read, into `row` (as many values as
    /// `columns()`); returns the row.
    pub fn row<'r>(&self, t: f64, row: &'r mut [f64; MAX_COLUMNS]) -> &'r [f64] {
        let (s, p, c) = (self.signals.out.get(), self.plant.out.get(), self.controller.out.get());
        let mut n = 0;
        let mut put = |v: f64| {
            row[n] = v;
            n += 1;
        };
        for v in [t, s[0], p[0], p[1], p[2]] {
            put(v);
        }
        // The motor current sits where the loop has always had it (the model's first extra).
        let has_current = self.columns.get(5) == Some(&"I");
        if has_current {
            put(p[3]);
        }
        for v in [c[0], s[1], s[2], s[3], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8]] {
            put(v);
        }
        for &v in &p[3 + usize::from(has_current)..3 + self.plant_reals] {
            put(v);
        }
        for &v in &self.ints.get()[..self.plant_ints.len()] {
            put(f64::from(v));
        }
        &row[..n]
    }

    /// Ends initialisation of the three instances (all in initialisation mode). Gauss-Seidel:
    /// signals and plant first, then their initial outputs go into the controller while it
    /// is still in initialisation mode, so its tick at t0 sees them. Jacobi: the initial
    /// values are resolved in initialisation mode as libcosim does (one pass per instance of
    /// reading every output, then setting every connected input: enough for the loop's
    /// longest chain, signals -> controller -> plant), then every instance leaves it and the
    /// outputs at t0 are read onto the connections. Jacobi from a zero start: the outputs
    /// at t0 are recorded and the connections stay at 0, as in fmpy's simulate_ssp.
    pub fn initialize(&self, master: Master) -> Result<(), String> {
        const ROLES: [Role; 3] = [Role::Signals, Role::Plant, Role::Controller];
        if master == Master::Jacobi {
            for _ in ROLES {
                ROLES.into_iter().try_for_each(|r| self.fetch(r))?;
                ROLES.into_iter().try_for_each(|r| self.deliver(r))?;
            }
        }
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
            Master::Jacobi => ROLES.into_iter().try_for_each(|r| self.fetch(r)),
            // The outputs at t0 are recorded; the connections stay at 0.
            Master::JacobiZeroStart => ROLES.into_iter().try_for_each(|r| self.read(r)),
        }
    }

    /// One communication step from t = k h to (k + 1) h (after `initialize`); the outputs at
    /// (k + 1) h are read, so `row` then gives the row of (k + 1) h.
    pub fn step(&self, master: Master, k: usize, h: f64) -> Result<(), String> {
        let t = k as f64 * h;
        match master {
            Master::GaussSeidel => {
                // The plant holds u(t) and the disturbances at t over (t, t + h]; the
                // controller's tick at t + h then sees the plant and signals at t + h.
                self.deliver(Role::Plant)?;
                self.step_signals(t, h)?;
                self.plant.inst.step(t, h)?;
                self.fetch(Role::Signals)?;
                self.fetch(Role::Plant)?;
                self.deliver(Role::Controller)?;
                self.controller.inst.step(t, h)?;
                self.fetch(Role::Controller)?;
            }
            Master::Jacobi | Master::JacobiZeroStart => {
                // Every instance steps with the values of t; then all are read.
                self.step_signals(t, h)?;
                self.deliver(Role::Controller)?;
                self.controller.inst.step(t, h)?;
                self.deliver(Role::Plant)?;
                self.plant.inst.step(t, h)?;
                for role in [Role::Signals, Role::Plant, Role::Controller] {
                    self.fetch(role)?;
                }
            }
        }
        Ok(())
    }

    /// Steps the signal source, unless the landing stands in for it (it ends at the
    /// experiment's stop time).
    fn step_signals(&self, t: f64, h: f64) -> Result<(), String> {
        match self.landing.get() {
            Some(_) => Ok(()),
            None => self.signals.inst.step(t, h),
        }
    }

    /// Terminates the three instances (RigAdapter stops the motors and verifies it).
    pub fn terminate(&self) {
        for inst in [self.plant.inst, self.controller.inst, self.signals.inst] {
            inst.terminate();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Master;
    use clap::ValueEnum;

    #[test]
    fn each_master_is_named_as_the_command_line_spells_it() {
        for m in Master::value_variants() {
            let clap_name = m.to_possible_value().map(|v| v.get_name().to_string());
            assert_eq!(clap_name.as_deref(), Some(m.name()), "{m:?}");
            let adds = m.what_it_adds();
            assert_eq!(adds.is_none(), *m == Master::GaussSeidel, "{m:?}");
            if let Some(what) = adds {
                assert!(what.contains(&format!("The master, {},", m.name())), "{what}");
            }
        }
    }
}
