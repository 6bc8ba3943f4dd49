//! modelDescription.xml for FMI 3.0 (section 2.4), from the same declaration as FMI 2.0's.
//!
//! FMI 3.0 adds what the declaration does not hold, in this front end: the independent
//! variable `time` (section 2.4.7.4: exactly one), and one Float64 local per event indicator,
//! because ModelStructure/EventIndicator names variables (section 2.4.8) where FMI 2.0 had a
//! count. Their value references follow the model's own (the position in the declaration).

use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;

use crate::fmu::model::FmuModel;
use crate::fmu::variables::{Access, Causality, Variable};
use crate::fmu::xml::{
    initial_unknowns, num, positions, start_text, write_default_experiment, write_enum_items, write_log_categories,
    write_unit_definitions, GENERATION_TOOL,
};

/// The value reference of the independent variable `time`.
pub fn time_vr<M: FmuModel>() -> u32 {
    M::variables().len() as u32
}

/// The value reference of event indicator `i` (0-based).
pub fn event_indicator_vr<M: FmuModel>(i: usize) -> u32 {
    time_vr::<M>() + 1 + i as u32
}

/// The name of event indicator `i` (0-based): `z[1]`, `z[2]`, ...
pub fn event_indicator_name(i: usize) -> String {
    format!("z[{}]", i + 1)
}

/// The instantiation token, derived from the interface (a UUID v5 of the description written
/// without it), so it changes exactly when the interface does.
pub fn instantiation_token<M: FmuModel>() -> String {
    crate::fmu::token::cached::<M>("fmi3", || crate::fmu::token::of_description(&write::<M>("")))
}

/// The complete FMI 3.0 modelDescription.xml of `M`.
pub fn model_description<M: FmuModel>() -> String {
    write::<M>(&instantiation_token::<M>())
}

fn flag(b: bool) -> &'static str {
    if b {
        "true"
    } else {
        "false"
    }
}

fn write<M: FmuModel>(token: &str) -> String {
    let info = M::info();
    let vars = M::variables();
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    // Writing into a Vec<u8> cannot fail, so the io::Results below are ignored on purpose.
    let _ = w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
    let can_state = flag(M::capabilities().can_get_and_set_state());
    let derivatives = flag(M::capabilities().provides_directional_derivative());
    let _ = w
        .create_element("fmiModelDescription")
        .with_attributes([
            ("fmiVersion", "3.0"),
            ("modelName", info.identifier),
            ("instantiationToken", token),
            ("description", info.description),
            ("version", env!("CARGO_PKG_VERSION")),
            ("generationTool", GENERATION_TOOL),
            ("generationDateAndTime", info.interface_date),
            ("variableNamingConvention", "structured"),
        ])
        .write_inner_content(|w| {
            // XSD order (fmi3ModelDescription.xsd): ModelExchange, CoSimulation, ...
            // What both interface elements declare, before their own attributes.
            let element = |own: &[(&'static str, &'static str)]| {
                let mut a = vec![
                    ("modelIdentifier", info.identifier),
                    ("needsExecutionTool", "false"),
                    ("canBeInstantiatedOnlyOncePerProcess", "false"),
                    ("canGetAndSetFMUState", can_state),
                    ("canSerializeFMUState", can_state),
                    ("providesDirectionalDerivatives", derivatives),
                    ("providesAdjointDerivatives", derivatives),
                    ("providesPerElementDependencies", "false"),
                ];
                a.extend_from_slice(own);
                a
            };
            if M::capabilities().model_exchange() {
                w.create_element("ModelExchange")
                    .with_attributes(element(&[
                        ("needsCompletedIntegratorStep", "false"),
                        ("providesEvaluateDiscreteStates", "false"),
                    ]))
                    .write_empty()?;
            }
            w.create_element("CoSimulation")
                .with_attributes(element(&[
                    ("canHandleVariableCommunicationStepSize", "true"),
                    ("maxOutputDerivativeOrder", "0"),
                    ("providesIntermediateUpdate", "false"),
                    ("mightReturnEarlyFromDoStep", "false"),
                    ("canReturnEarlyAfterIntermediateUpdate", "false"),
                    ("hasEventMode", "false"),
                    ("providesEvaluateDiscreteStates", "false"),
                ]))
                .write_empty()?;
            write_unit_definitions(w, info.units, vars)?;
            let unit_types = unit_types(vars);
            if !info.enumerations.is_empty() || !unit_types.is_empty() {
                w.create_element("TypeDefinitions").write_inner_content(|w| {
                    for (name, unit, display) in &unit_types {
                        let mut attrs = vec![("name", name.as_str()), ("unit", *unit)];
                        if let Some(d) = display {
                            attrs.push(("displayUnit", d));
                        }
                        w.create_element("Float64Type").with_attributes(attrs).write_empty()?;
                    }
                    for e in info.enumerations {
                        w.create_element("EnumerationType")
                            .with_attribute(("name", e.name))
                            .write_inner_content(|w| write_enum_items(w, e))?;
                    }
                    Ok(())
                })?;
            }
            write_log_categories(w, "fmi3")?;
            write_default_experiment(w, info.default_experiment)?;
            w.create_element("ModelVariables").write_inner_content(|w| {
                w.create_element("Float64")
                    .with_attributes([
                        ("name", "time"),
                        ("valueReference", time_vr::<M>().to_string().as_str()),
                        ("description", "Simulation time"),
                        ("causality", "independent"),
                        ("variability", "continuous"),
                    ])
                    .write_empty()?;
                let template = M::new(&Default::default());
                for (vr, v) in vars.iter().enumerate() {
                    write_variable(w, vr, v, &template, vars)?;
                }
                for i in 0..M::capabilities().number_of_event_indicators() {
                    w.create_element("Float64")
                        .with_attributes([
                            ("name", event_indicator_name(i).as_str()),
                            ("valueReference", event_indicator_vr::<M>(i).to_string().as_str()),
                            ("description", "Model Exchange event indicator: a change of sign is a state event"),
                            ("causality", "local"),
                            ("variability", "continuous"),
                        ])
                        .write_empty()?;
                }
                Ok(())
            })?;
            w.create_element("ModelStructure").write_inner_content(|w| write_structure::<M>(w, vars))?;
            Ok(())
        });
    let mut xml = String::from_utf8_lossy(&w.into_inner()).into_owned();
    xml.push('\n');
    xml
}

/// The Float64Type of a unit and display unit: the unit's name, or "rad in deg".
pub fn unit_type_name(unit: &str, display: Option<&str>) -> String {
    match display {
        Some(d) => format!("{unit} in {d}"),
        None => unit.to_string(),
    }
}

/// One Float64Type per (unit, display unit) the Real variables use, in first-use order.
/// The units go on types, which variables name with declaredType (section 2.4.4), rather
/// than on each variable: the schema allows both, and the one Rust FMI 3.0 importer
/// (jondo2010's `fmi` 0.8) reads only the first.
fn unit_types<M>(vars: &[Variable<M>]) -> Vec<(String, &'static str, Option<&'static str>)> {
    let mut types: Vec<(String, &'static str, Option<&'static str>)> = Vec::new();
    for v in vars {
        if let (Access::Real { .. }, Some(u)) = (&v.access, v.unit) {
            let name = unit_type_name(u, v.display_unit);
            if !types.iter().any(|t| t.0 == name) {
                types.push((name, u, v.display_unit));
            }
        }
    }
    types
}

/// ModelStructure (section 2.4.8): the same unknowns and knowns as FMI 2.0's, by value
/// reference, in the XSD's order: Output, ContinuousStateDerivative, InitialUnknown,
/// EventIndicator.
fn write_structure<M: FmuModel>(w: &mut Writer<Vec<u8>>, vars: &[Variable<M>]) -> std::io::Result<()> {
    let states = if M::capabilities().model_exchange() { M::capabilities().continuous_states() } else { &[] };
    let refs = |p: &[usize]| p.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" ");
    let unknown = |w: &mut Writer<Vec<u8>>, tag: &str, vr: usize, deps: &str| {
        w.create_element(tag)
            .with_attributes([("valueReference", vr.to_string().as_str()), ("dependencies", deps)])
            .write_empty()
            .map(|_| ())
    };
    for (i, v) in vars.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output) {
        unknown(w, "Output", i, &refs(&positions(vars, &mut v.state_depends_on.iter().chain(v.depends_on).copied())?))?;
    }
    for s in states {
        if let Some(i) = vars.iter().position(|v| v.derivative_of == Some(*s)) {
            let deps = positions(vars, &mut vars[i].derivative_depends_on.iter().copied())?;
            unknown(w, "ContinuousStateDerivative", i, &refs(&deps))?;
        }
    }
    for (i, deps) in initial_unknowns(vars, !states.is_empty()) {
        unknown(w, "InitialUnknown", i, &refs(&deps))?;
    }
    if M::capabilities().model_exchange() {
        for i in 0..M::capabilities().number_of_event_indicators() {
            w.create_element("EventIndicator")
                .with_attribute(("valueReference", event_indicator_vr::<M>(i).to_string().as_str()))
                .write_empty()?;
        }
    }
    Ok(())
}

/// The FMI 3.0 element name of a variable's type: Real is Float64, Integer is Int32.
pub fn type_tag<M>(v: &Variable<M>) -> &'static str {
    match v.access {
        Access::Real { .. } => "Float64",
        Access::Integer { .. } => "Int32",
        Access::Boolean { .. } => "Boolean",
        Access::Enumeration { .. } => "Enumeration",
        Access::Str { .. } => "String",
    }
}

fn write_variable<M>(
    w: &mut Writer<Vec<u8>>,
    vr: usize,
    v: &Variable<M>,
    template: &M,
    vars: &[Variable<M>],
) -> std::io::Result<()> {
    let mut attrs: Vec<(&str, String)> = vec![("name", v.name.into()), ("valueReference", vr.to_string())];
    if !v.description.is_empty() {
        attrs.push(("description", v.description.into()));
    }
    attrs.push(("causality", v.causality.as_str().into()));
    attrs.push(("variability", v.variability.as_str().into()));
    if v.causality == Causality::Parameter {
        attrs.push(("initial", "exact".into()));
    }
    match (&v.access, v.unit) {
        (Access::Enumeration { type_name, .. }, _) => attrs.push(("declaredType", type_name.to_string())),
        (Access::Real { .. }, Some(u)) => attrs.push(("declaredType", unit_type_name(u, v.display_unit))),
        _ => {}
    }
    if let Some(m) = v.min {
        attrs.push(("min", num(m)));
    }
    if let Some(m) = v.max {
        attrs.push(("max", num(m)));
    }
    let has_start = matches!(v.causality, Causality::Parameter | Causality::Input);
    let start = start_text(v, template);
    let is_string = matches!(v.access, Access::Str { .. });
    if has_start && !is_string {
        attrs.push(("start", start.clone()));
    }
    if let Some(state) = v.derivative_of {
        if let Some(k) = vars.iter().position(|x| x.name == state) {
            attrs.push(("derivative", k.to_string()));
        }
    }
    let el = w.create_element(type_tag(v)).with_attributes(attrs.iter().map(|(k, val)| (*k, val.as_str())));
    if has_start && is_string {
        // A String's start is a child element (fmi3Variable.xsd).
        el.write_inner_content(|w| {
            w.create_element("Start").with_attribute(("value", start.as_str())).write_empty().map(|_| ())
        })?;
    } else {
        el.write_empty()?;
    }
    Ok(())
}

/// terminalsAndIcons/terminalsAndIcons.xml (section 2.4.9): the closed loop's bus (`loop`:
/// the plant's inputs u, u_dist, tau_d and outputs theta, thetadot, thetaddot) as one
/// terminal, for a model that has all six with those causalities (the loop FMU has the
/// names, all as outputs: it is the whole loop, not its plant side); None otherwise.
pub fn terminals_and_icons<M: FmuModel>() -> Option<String> {
    const BUS: [&str; 6] = ["u", "u_dist", "tau_d", "theta", "thetadot", "thetaddot"];
    let causality = |i: usize| if i < 3 { Causality::Input } else { Causality::Output };
    if !BUS.iter().enumerate().all(|(i, n)| M::variable(n).is_some_and(|v| v.causality == causality(i))) {
        return None;
    }
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let _ = w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
    let _ = w.create_element("fmiTerminalsAndIcons").with_attribute(("fmiVersion", "3.0")).write_inner_content(|w| {
        w.create_element("Terminals").write_inner_content(|w| {
            w.create_element("Terminal")
                .with_attributes([
                    ("name", "loop"),
                    ("matchingRule", "bus"),
                    ("terminalKind", "vtol-fmi:aero-pendulum-loop"),
                    (
                        "description",
                        "The plant side of the closed loop: voltage, disturbance voltage and torque in; angle, rate \
                         and acceleration out (the same on AeroPendulum and RigAdapter)",
                    ),
                ])
                .write_inner_content(|w| {
                    for name in BUS {
                        w.create_element("TerminalMemberVariable")
                            .with_attributes([("variableName", name), ("memberName", name), ("variableKind", "signal")])
                            .write_empty()?;
                    }
                    Ok(())
                })?;
            Ok(())
        })?;
        Ok(())
    });
    let mut xml = String::from_utf8_lossy(&w.into_inner()).into_owned();
    xml.push('\n');
    Some(xml)
}
