//! What the FMUs will run, read back from them once their start values are set: every
//! parameter of the signal source, the controller and the plant, through the FMI getters, in
//! initialisation mode (FMI 2.0 section 4.2.4 and FMI 3.0 section 2.3.1 allow a get there).
//! The run's labels (CSV names, legends, the header, metrics.json, the report) are built
//! from these values, not from the options that asked for them, so none can name something
//! other than what the FMUs did.

use std::collections::BTreeMap;

use serde_json::{json, Value};
use vtol_fmi::fmu::variables::Access;
use vtol_fmi::fmu::{Causality, FmuModel, ModelEnv};

use crate::master::Instance;

/// A parameter's value as the FMU reports it.
#[derive(Debug, Clone, PartialEq)]
pub enum Param {
    /// A Real (Float64).
    Real(f64),
    /// An Integer.
    Int(i64),
    /// An Enumeration, by its item name.
    Item(&'static str),
}

/// The parameters of one instance, by name.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Params(pub BTreeMap<&'static str, Param>);

impl Params {
    /// A Real or Integer parameter as a number (an item's number for an enumeration is not).
    pub fn num(&self, name: &str) -> Option<f64> {
        match self.0.get(name)? {
            Param::Real(v) => Some(*v),
            Param::Int(i) => Some(*i as f64),
            Param::Item(_) => None,
        }
    }

    /// An Enumeration parameter's item name.
    pub fn item(&self, name: &str) -> Option<&'static str> {
        match self.0.get(name)? {
            Param::Item(s) => Some(s),
            _ => None,
        }
    }

    /// As a JSON object (items by name, numbers in full precision).
    pub fn json(&self) -> Value {
        let map: serde_json::Map<String, Value> = self
            .0
            .iter()
            .map(|(k, v)| {
                let v = match v {
                    Param::Real(x) => json!(x),
                    Param::Int(i) => json!(i),
                    Param::Item(s) => json!(s),
                };
                ((*k).to_string(), v)
            })
            .collect();
        Value::Object(map)
    }

    /// As (name, value) start values of the model (items by number), e.g. to rebuild its events.
    pub fn values<M: FmuModel>(&self) -> Vec<(String, f64)> {
        self.0
            .iter()
            .filter_map(|(k, v)| {
                let x = match v {
                    Param::Real(x) => *x,
                    Param::Int(i) => *i as f64,
                    Param::Item(s) => vtol_fmi::fmu::enumeration::start_value::<M>(k, s).ok()?,
                };
                Some((k.to_string(), x))
            })
            .collect()
    }
}

/// The three instances' parameters after their start values were set.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReadBack {
    /// The signal source's.
    pub signals: Params,
    /// The controller's.
    pub controller: Params,
    /// The plant's (the model's, or the rig adapter's).
    pub plant: Params,
}

impl ReadBack {
    /// As metrics.json's "read_back".
    pub fn json(&self) -> Value {
        json!({"signals": self.signals.json(), "controller": self.controller.json(), "plant": self.plant.json()})
    }
}

/// Every parameter `M` declares (Real, Integer, Enumeration; calculated ones when
/// `calculated`), read from `inst`.
fn read<M: FmuModel>(inst: &Instance, calculated: bool) -> Result<Params, String> {
    let mut out = BTreeMap::new();
    for v in M::variables() {
        let wanted = match v.causality {
            Causality::Parameter => !calculated,
            Causality::CalculatedParameter => calculated,
            _ => false,
        };
        if !wanted {
            continue;
        }
        let p = match &v.access {
            Access::Real { .. } => {
                let mut x = [0.0];
                inst.get(&[inst.vr(v.name)?], &mut x)?;
                Param::Real(x[0])
            }
            Access::Integer { .. } => Param::Int(inst.get_integer(v.name)?),
            Access::Enumeration { type_name, .. } => {
                let i = inst.get_integer(v.name)?;
                let items = M::info().enumeration(type_name).map(|t| t.items).unwrap_or(&[]);
                let item = usize::try_from(i - 1).ok().and_then(|k| items.get(k)).ok_or_else(|| {
                    format!("{} reports {} = {i}, not an item of {type_name}", M::info().identifier, v.name)
                })?;
                Param::Item(item.name)
            }
            Access::Boolean { .. } | Access::Str { .. } => continue,
        };
        out.insert(v.name, p);
    }
    Ok(Params(out))
}

/// The parameters of an instance of the FMU `identifier` (one of ours), `calculated`: its
/// calculated parameters instead (after initialisation).
pub fn parameters(identifier: &str, inst: &Instance, calculated: bool) -> Result<Params, String> {
    match identifier {
        "ScenarioSignals" => read::<vtol_fmi::scenario::ScenarioSignals>(inst, calculated),
        "LqRviController" => read::<vtol_fmi::controller::LqRviController>(inst, calculated),
        "AeroPendulum" => read::<vtol_fmi::plant::AeroPendulum>(inst, calculated),
        "RigAdapter" => read::<rig_adapter::model::RigAdapter>(inst, calculated),
        other => Err(format!("{other} is not one of this project's FMUs: its parameters cannot be read back")),
    }
}

/// The parameters a record saved (`Params::json`) as `M` declares them.
fn from_json<M: FmuModel>(v: &Value) -> Result<Params, String> {
    let id = M::info().identifier;
    let obj = v.as_object().ok_or_else(|| format!("{id}'s saved parameters are not an object"))?;
    let mut out = BTreeMap::new();
    for (k, x) in obj {
        let var = M::variable(k).ok_or_else(|| format!("{id} has no variable '{k}' (a record of another version?)"))?;
        let p = match &var.access {
            Access::Real { .. } => Param::Real(x.as_f64().unwrap_or(f64::NAN)),
            Access::Integer { .. } => Param::Int(x.as_i64().ok_or_else(|| format!("{id}.{k} is not an integer"))?),
            Access::Enumeration { type_name, .. } => {
                let items = M::info().enumeration(type_name).map(|t| t.items).unwrap_or(&[]);
                let name = x.as_str().unwrap_or_default();
                let item =
                    items.iter().find(|i| i.name == name).ok_or_else(|| format!("{id}.{k} = {x}: no such item"))?;
                Param::Item(item.name)
            }
            Access::Boolean { .. } | Access::Str { .. } => continue,
        };
        out.insert(var.name, p);
    }
    Ok(Params(out))
}

/// The parameters of the FMU `identifier` a record saved.
pub fn params_from_json(identifier: &str, v: &Value) -> Result<Params, String> {
    match identifier {
        "ScenarioSignals" => from_json::<vtol_fmi::scenario::ScenarioSignals>(v),
        "LqRviController" => from_json::<vtol_fmi::controller::LqRviController>(v),
        "AeroPendulum" => from_json::<vtol_fmi::plant::AeroPendulum>(v),
        "RigAdapter" => from_json::<rig_adapter::model::RigAdapter>(v),
        other => Err(format!("{other} is not one of this project's FMUs")),
    }
}

impl ReadBack {
    /// The three instances' parameters a record saved (`ReadBack::json`); `plant`: the plant
    /// FMU's identifier.
    pub fn from_json(v: &Value, plant: &str) -> Result<ReadBack, String> {
        Ok(ReadBack {
            signals: params_from_json("ScenarioSignals", &v["signals"])?,
            controller: params_from_json("LqRviController", &v["controller"])?,
            plant: params_from_json(plant, &v["plant"])?,
        })
    }
}

/// `M` with the start values `values` set through its declared setters, in order (what the
/// FMU does with them before initialisation), e.g. a scenario whose events follow.
pub fn model_with<M: FmuModel>(values: &[(String, f64)]) -> M {
    let mut m = M::new(&ModelEnv::default());
    for (name, x) in values {
        let Some(v) = M::variable(name) else { continue };
        match &v.access {
            Access::Real { set: Some(set), .. } => set(&mut m, *x),
            Access::Integer { set: Some(set), .. } | Access::Enumeration { set: Some(set), .. } => {
                set(&mut m, *x as i32)
            }
            _ => {}
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use vtol_fmi::scenario::{ScenarioId, ScenarioSignals};

    #[test]
    fn a_model_with_start_values_has_their_events() {
        let s: ScenarioSignals =
            model_with(&[("scenario".into(), f64::from(ScenarioId::D.item())), ("t_pulse2".into(), 33.0)]);
        let times: Vec<f64> = s.scenario.events().iter().map(|e| e.time()).collect();
        assert_eq!(times, vec![0.0, 20.0, 33.0]);
    }
}
