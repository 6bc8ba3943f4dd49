//! Every Enumeration variable of every FMU round-trips each of its items through the
//! declaration's setter and getter, and every `fmi_enum!` maps numbers and names both ways.

use vtol_fmi::controller::law::{AntiWindup, ControllerKind, RviForm};
use vtol_fmi::controller::params::{GainSource, MeasuredDerivative, ReferenceDerivative};
use vtol_fmi::controller::LqRviController;
use vtol_fmi::fmu::enumeration::check_round_trip;
use vtol_fmi::fmu::variables::Access;
use vtol_fmi::fmu::FmuModel;
use vtol_fmi::models::{visit_all, EachModel};
use vtol_fmi::plant::params::{GravityModel, Integrator};
use vtol_fmi::scenario::ScenarioId;

/// Round-trips every model's enumerations; the count to expect is every item of every
/// Enumeration variable the declaration has (so a variable skipped is a failure).
struct RoundTrip(Vec<&'static str>);

impl EachModel for RoundTrip {
    fn visit<M: FmuModel>(&mut self) {
        let expected: usize = M::variables()
            .iter()
            .filter_map(|v| match &v.access {
                Access::Enumeration { type_name, .. } => M::info().enumeration(type_name).map(|t| t.items.len()),
                _ => None,
            })
            .sum();
        // Every model of this crate has enumeration parameters (gravity, controller, scenario).
        assert!(expected > 0, "{}: no enumeration found", M::info().identifier);
        assert_eq!(check_round_trip::<M>(), Ok(expected), "{}", M::info().identifier);
        self.0.push(M::info().identifier);
    }
}

#[test]
fn every_enumeration_variable_round_trips_every_item() {
    let mut all = RoundTrip(Vec::new());
    visit_all(&mut all);
    assert_eq!(all.0.len(), 4, "every model visited: {:?}", all.0);
}

macro_rules! both_ways {
    ($($t:ty),+) => {$(
        for (i, v) in <$t>::ALL.iter().enumerate() {
            assert_eq!(v.item(), i as i32 + 1);
            assert_eq!(<$t>::from_item(v.item()), Some(*v));
            assert_eq!(<$t>::from_name(v.name()), Some(*v));
            assert_eq!(v.name(), <$t>::TYPE.items[i].name);
            assert_eq!(v.name().parse::<$t>(), Ok(*v));
        }
        assert_eq!(<$t>::from_item(0), None);
        assert_eq!(<$t>::from_item(<$t>::ALL.len() as i32 + 1), None);
        assert!("no such item".parse::<$t>().unwrap_err().contains(<$t>::TYPE.name));
    )+};
}

#[test]
fn numbers_and_names_map_both_ways() {
    both_ways!(
        ControllerKind,
        RviForm,
        AntiWindup,
        GainSource,
        MeasuredDerivative,
        ReferenceDerivative,
        GravityModel,
        Integrator,
        ScenarioId
    );
}

#[test]
fn the_items_the_presets_name_are_the_declared_numbers() {
    // What modelDescription.xml declares (TypeDefinitions) for the items the runner sets.
    let xml = vtol_fmi::fmi2::model_description::model_description::<LqRviController>();
    for (name, v) in [
        ("lqi", ControllerKind::Lqi.item()),
        ("lqrvi", ControllerKind::LqRvi.item()),
        ("lqi_aw", ControllerKind::LqiAw.item()),
        ("clamping", AntiWindup::Clamping.item()),
        ("back_calculation", AntiWindup::BackCalculation.item()),
    ] {
        assert!(xml.contains(&format!("<Item name=\"{name}\" value=\"{v}\"")), "{name}");
    }
    assert!(xml.contains(&format!("<Item name=\"explicit\" value=\"{}\"", GainSource::Explicit.item())));
}
