//! The closed loop signals -> controller -> plant, written once: which output feeds which
//! input. The runner's master wires the instances from this table and the SSP writer
//! writes its connectors and connections from it, taking each connector's kind and unit
//! from the models' own variable declarations.

use vtol_fmi::controller::LqRviController;
use vtol_fmi::fmu::{Causality, FmuModel};
use vtol_fmi::plant::AeroPendulum;
use vtol_fmi::scenario::ScenarioSignals;

/// A component of the loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// ScenarioSignals.
    Signals,
    /// LqRviController.
    Controller,
    /// AeroPendulum, or RigAdapter in its place.
    Plant,
}

impl Role {
    /// The component's name in the SSD and in parameter names (`plant.Kt`).
    pub fn name(self) -> &'static str {
        match self {
            Role::Signals => "signals",
            Role::Controller => "controller",
            Role::Plant => "plant",
        }
    }
}

/// One connection: an output of one component into an input of another (same name).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Connection {
    /// Where the value comes from.
    pub from: Role,
    /// Where it goes.
    pub to: Role,
    /// The variable's name on both sides.
    pub name: &'static str,
}

const fn wire(from: Role, to: Role, name: &'static str) -> Connection {
    Connection { from, to, name }
}

/// Every connection of the loop.
pub const CONNECTIONS: [Connection; 10] = [
    wire(Role::Signals, Role::Controller, "theta_ref"),
    // The reference's rate and acceleration (0 unless the signals' prefilter runs), which the
    // controller uses when reference_derivative = inputs (issue 25.1: a smooth reference).
    wire(Role::Signals, Role::Controller, "theta_ref_dot"),
    wire(Role::Signals, Role::Controller, "theta_ref_ddot"),
    wire(Role::Signals, Role::Controller, "e_noise"),
    wire(Role::Signals, Role::Plant, "u_dist"),
    wire(Role::Signals, Role::Plant, "tau_d"),
    wire(Role::Plant, Role::Controller, "theta"),
    wire(Role::Plant, Role::Controller, "thetadot"),
    wire(Role::Plant, Role::Controller, "thetaddot"),
    wire(Role::Controller, Role::Plant, "u"),
];

/// Outputs an SSP master should record beside the connected ones (the integral, the
/// error and the modulator of the controller).
pub const RECORDED: [(Role, &str); 3] = [(Role::Controller, "e"), (Role::Controller, "eps"), (Role::Controller, "m")];

/// A connector as a master sees it: name, kind ("input"/"output") and unit ("" for none).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Connector {
    /// Variable name.
    pub name: &'static str,
    /// `input` or `output`.
    pub kind: &'static str,
    /// Unit name, "" when dimensionless.
    pub unit: &'static str,
}

/// The connectors of `role` when its model is `M`: the connected variables and the
/// recorded ones, with kind and unit from `M`'s declaration. Err names a variable the
/// table expects and `M` does not declare.
pub fn connectors<M: FmuModel>(role: Role) -> Result<Vec<Connector>, String> {
    let wanted = CONNECTIONS
        .iter()
        .filter(|c| c.from == role || c.to == role)
        .map(|c| c.name)
        .chain(RECORDED.iter().filter(|(r, _)| *r == role).map(|(_, n)| *n));
    let mut out: Vec<Connector> = Vec::new();
    for name in wanted {
        if out.iter().any(|c| c.name == name) {
            continue;
        }
        let v = M::variable(name)
            .ok_or_else(|| format!("{} declares no '{name}', which the loop connects", M::info().identifier))?;
        let kind = match v.causality {
            Causality::Input => "input",
            Causality::Output => "output",
            other => return Err(format!("{}.{name} is a {}, not a connector", M::info().identifier, other.as_str())),
        };
        out.push(Connector { name, kind, unit: v.unit.unwrap_or("") });
    }
    Ok(out)
}

/// The three models of the simulated loop, by role (the rig's loop swaps the plant).
pub fn model_connectors(role: Role) -> Result<Vec<Connector>, String> {
    match role {
        Role::Signals => connectors::<ScenarioSignals>(role),
        Role::Controller => connectors::<LqRviController>(role),
        Role::Plant => connectors::<AeroPendulum>(role),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rig_adapter::model::RigAdapter;

    #[test]
    fn every_connection_joins_an_output_to_an_input_of_the_same_unit() {
        for c in CONNECTIONS {
            let from = model_connectors(c.from).unwrap().into_iter().find(|x| x.name == c.name).unwrap();
            let to = model_connectors(c.to).unwrap().into_iter().find(|x| x.name == c.name).unwrap();
            assert_eq!((from.kind, to.kind), ("output", "input"), "{c:?}");
            assert_eq!(from.unit, to.unit, "{c:?}");
        }
    }

    /// The model/rig swap rests on this: RigAdapter's loop interface is AeroPendulum's.
    #[test]
    fn the_rig_has_the_plant_models_loop_interface() {
        let model = connectors::<AeroPendulum>(Role::Plant).unwrap();
        let rig = connectors::<RigAdapter>(Role::Plant).unwrap();
        assert_eq!(model, rig);
        assert_eq!(model.len(), 6);
        for c in &model {
            let (a, b) = (AeroPendulum::variable(c.name).unwrap(), RigAdapter::variable(c.name).unwrap());
            assert_eq!((a.causality, a.unit, a.display_unit), (b.causality, b.unit, b.display_unit), "{}", c.name);
        }
    }
}
