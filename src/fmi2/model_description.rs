//! modelDescription.xml (FMI 2.0 section 2.2), generated from the model's one declaration.
//!
//! Written with quick-xml rather than a schema crate: the schema crates drop
//! `dependencies=""`, `unit`, `min` and `max` on serialisation (FMI-EXPORT.md, pitfalls).

use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;

use crate::fmu::logging::LOG_CATEGORIES;
use crate::fmu::model::FmuModel;
use crate::fmu::variables::{Access, Causality, Variable};
use crate::fmu::xml::{initial_inputs, num, write_base_unit, GENERATION_TOOL};

/// The model's GUID, derived from its interface (a UUID v5 of the description written
/// without the GUID), so it changes exactly when the interface does.
pub fn guid<M: FmuModel>() -> String {
    let canonical = write::<M>("");
    let id = uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_OID, canonical.as_bytes());
    format!("{{{}}}", id.hyphenated())
}

/// The complete modelDescription.xml of `M`.
pub fn model_description<M: FmuModel>() -> String {
    write::<M>(&guid::<M>())
}

fn write<M: FmuModel>(guid: &str) -> String {
    let info = M::info();
    let vars = M::variables();
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    // Writing into a Vec<u8> cannot fail, so the io::Results below are ignored on purpose.
    let _ = w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
    let (start, stop, step) = info.default_experiment;
    let can_state = if info.can_get_and_set_state { "true" } else { "false" };
    let _ = w
        .create_element("fmiModelDescription")
        .with_attributes([
            ("fmiVersion", "2.0"),
            ("modelName", info.identifier),
            ("guid", guid),
            ("description", info.description),
            ("version", env!("CARGO_PKG_VERSION")),
            ("generationTool", GENERATION_TOOL),
            ("generationDateAndTime", info.interface_date),
            ("variableNamingConvention", "flat"),
            ("numberOfEventIndicators", M::number_of_event_indicators().to_string().as_str()),
        ])
        .write_inner_content(|w| {
            let directional = if M::provides_directional_derivative() { "true" } else { "false" };
            // XSD order: ModelExchange before CoSimulation (one binary, one modelIdentifier).
            if M::model_exchange() {
                w.create_element("ModelExchange")
                    .with_attributes([
                        ("modelIdentifier", info.identifier),
                        ("needsExecutionTool", "false"),
                        ("completedIntegratorStepNotNeeded", "true"),
                        ("canBeInstantiatedOnlyOncePerProcess", "false"),
                        ("canNotUseMemoryManagementFunctions", "true"),
                        ("canGetAndSetFMUstate", can_state),
                        ("canSerializeFMUstate", can_state),
                        ("providesDirectionalDerivative", directional),
                    ])
                    .write_empty()?;
            }
            w.create_element("CoSimulation")
                .with_attributes([
                    ("modelIdentifier", info.identifier),
                    ("needsExecutionTool", "false"),
                    ("canHandleVariableCommunicationStepSize", "true"),
                    ("canInterpolateInputs", "false"),
                    ("maxOutputDerivativeOrder", "0"),
                    ("canRunAsynchronuously", "false"),
                    ("canBeInstantiatedOnlyOncePerProcess", "false"),
                    ("canNotUseMemoryManagementFunctions", "true"),
                    ("canGetAndSetFMUstate", can_state),
                    ("canSerializeFMUstate", can_state),
                    ("providesDirectionalDerivative", directional),
                ])
                .write_empty()?;
            // Only the units some variable uses, so that validators see no dangling ones.
            let used: Vec<_> = info.units.iter().filter(|u| vars.iter().any(|v| v.unit == Some(u.name))).collect();
            if !used.is_empty() {
                w.create_element("UnitDefinitions").write_inner_content(|w| {
                    for unit in &used {
                        w.create_element("Unit").with_attribute(("name", unit.name)).write_inner_content(|w| {
                            write_base_unit(w, "BaseUnit", unit)?;
                            for (name, factor) in unit.display {
                                w.create_element("DisplayUnit")
                                    .with_attributes([("name", *name), ("factor", num(*factor).as_str())])
                                    .write_empty()?;
                            }
                            Ok(())
                        })?;
                    }
                    Ok(())
                })?;
            }
            if !info.enumerations.is_empty() {
                w.create_element("TypeDefinitions").write_inner_content(|w| {
                    for e in info.enumerations {
                        w.create_element("SimpleType").with_attribute(("name", e.name)).write_inner_content(|w| {
                            w.create_element("Enumeration").write_inner_content(|w| {
                                for (i, item) in e.items.iter().enumerate() {
                                    w.create_element("Item")
                                        .with_attributes([
                                            ("name", item.name),
                                            ("value", (i + 1).to_string().as_str()),
                                            ("description", item.description),
                                        ])
                                        .write_empty()?;
                                }
                                Ok(())
                            })?;
                            Ok(())
                        })?;
                    }
                    Ok(())
                })?;
            }
            w.create_element("LogCategories").write_inner_content(|w| {
                for c in &LOG_CATEGORIES {
                    w.create_element("Category")
                        .with_attributes([("name", c.name), ("description", c.description("fmi2").as_str())])
                        .write_empty()?;
                }
                Ok(())
            })?;
            w.create_element("DefaultExperiment")
                .with_attributes([
                    ("startTime", num(start).as_str()),
                    ("stopTime", num(stop).as_str()),
                    ("stepSize", num(step).as_str()),
                ])
                .write_empty()?;
            w.create_element("ModelVariables").write_inner_content(|w| {
                let template = M::new(&Default::default());
                for (vr, v) in vars.iter().enumerate() {
                    write_variable(w, vr, v, &template, vars)?;
                }
                Ok(())
            })?;
            w.create_element("ModelStructure")
                .write_inner_content(|w| write_structure(w, vars, M::continuous_states()))?;
            Ok(())
        });
    let mut xml = String::from_utf8_lossy(&w.into_inner()).into_owned();
    xml.push('\n');
    xml
}

/// ModelStructure (FMI 2.0 section 2.2.8): every output with the inputs it depends on
/// directly at a communication point, then the initial unknowns (outputs and calculated
/// parameters) with the knowns they depend on in initialisation mode: the inputs the
/// declaration names (`initial_inputs`) and the parameters (all initial="exact"; listed
/// whole, a safe over-approximation), so a master sees no algebraic loop that is not there.
///
/// With continuous states (Model Exchange) the states are knowns too: an output lists the
/// states and inputs it depends on (`state_depends_on`, `depends_on`), the Derivatives list
/// each state's derivative with its knowns, and the derivatives that are not outputs join
/// the initial unknowns (FMI 2.0 section 2.2.8).
fn write_structure<M>(w: &mut Writer<Vec<u8>>, vars: &[Variable<M>], states: &[&str]) -> std::io::Result<()> {
    // Knowns in index order, without duplicates.
    let known_list = |names: &mut dyn Iterator<Item = &str>| {
        let mut idx: Vec<usize> = names.filter_map(|n| vars.iter().position(|x| x.name == n)).collect();
        idx.sort_unstable();
        idx.dedup();
        idx.iter().map(|i| (i + 1).to_string()).collect::<Vec<_>>().join(" ")
    };
    let outputs: Vec<usize> = (0..vars.len()).filter(|&i| vars[i].causality == Causality::Output).collect();
    if !outputs.is_empty() {
        w.create_element("Outputs").write_inner_content(|w| {
            for &i in &outputs {
                let deps = known_list(&mut vars[i].state_depends_on.iter().chain(vars[i].depends_on).copied());
                let deps: Vec<String> = if deps.is_empty() { vec![] } else { vec![deps] };
                w.create_element("Unknown")
                    .with_attributes([
                        ("index", (i + 1).to_string().as_str()),
                        ("dependencies", deps.join(" ").as_str()),
                    ])
                    .write_empty()?;
            }
            Ok(())
        })?;
    }
    if !states.is_empty() {
        w.create_element("Derivatives").write_inner_content(|w| {
            for s in states {
                if let Some(i) = vars.iter().position(|v| v.derivative_of == Some(*s)) {
                    let deps = known_list(&mut vars[i].derivative_depends_on.iter().copied());
                    w.create_element("Unknown")
                        .with_attributes([("index", (i + 1).to_string().as_str()), ("dependencies", deps.as_str())])
                        .write_empty()?;
                }
            }
            Ok(())
        })?;
    }
    let initial: Vec<usize> = (0..vars.len())
        .filter(|&i| {
            matches!(vars[i].causality, Causality::Output | Causality::CalculatedParameter)
                || (vars[i].derivative_of.is_some() && !states.is_empty())
        })
        .collect();
    if !initial.is_empty() {
        w.create_element("InitialUnknowns").write_inner_content(|w| {
            for &i in &initial {
                let index = (i + 1).to_string();
                // In initialisation mode the states are computed from parameters (theta_0, ..),
                // so they are not knowns there: parameters and inputs only.
                let deps: Vec<String> = (0..vars.len())
                    .filter(|&j| {
                        vars[j].causality == Causality::Parameter
                            || (vars[j].causality == Causality::Input
                                && initial_inputs(&vars[i]).contains(&vars[j].name))
                    })
                    .map(|j| (j + 1).to_string())
                    .collect();
                w.create_element("Unknown")
                    .with_attributes([("index", index.as_str()), ("dependencies", deps.join(" ").as_str())])
                    .write_empty()?;
            }
            Ok(())
        })?;
    }
    Ok(())
}

fn write_variable<M>(
    w: &mut Writer<Vec<u8>>,
    vr: usize,
    v: &Variable<M>,
    template: &M,
    vars: &[Variable<M>],
) -> std::io::Result<()> {
    let vars_index = |name: &str| vars.iter().position(|x| x.name == name);
    let vr_text = vr.to_string();
    let mut attrs: Vec<(&str, &str)> = vec![("name", v.name), ("valueReference", &vr_text)];
    if !v.description.is_empty() {
        attrs.push(("description", v.description));
    }
    attrs.push(("causality", v.causality.as_str()));
    attrs.push(("variability", v.variability.as_str()));
    let has_start = matches!(v.causality, Causality::Parameter | Causality::Input);
    if v.causality == Causality::Parameter {
        attrs.push(("initial", "exact"));
    }
    w.create_element("ScalarVariable").with_attributes(attrs).write_inner_content(|w| {
        let mut inner: Vec<(&str, String)> = Vec::new();
        let start = match &v.access {
            Access::Real { get, .. } => num(get(template)),
            Access::Integer { get, .. } | Access::Enumeration { get, .. } => get(template).to_string(),
            Access::Boolean { get, .. } => get(template).to_string(),
            Access::Str { get, .. } => get(template),
        };
        if let Access::Enumeration { type_name, .. } = &v.access {
            inner.push(("declaredType", type_name.to_string()));
        }
        if let Some(u) = v.unit {
            inner.push(("unit", u.to_string()));
        }
        if let Some(d) = v.display_unit {
            inner.push(("displayUnit", d.to_string()));
        }
        if let Some(m) = v.min {
            inner.push(("min", num(m)));
        }
        if let Some(m) = v.max {
            inner.push(("max", num(m)));
        }
        if has_start {
            inner.push(("start", start));
        }
        if let Some(state) = v.derivative_of {
            if let Some(k) = vars_index(state) {
                inner.push(("derivative", (k + 1).to_string()));
            }
        }
        w.create_element(v.type_tag())
            .with_attributes(inner.iter().map(|(k, val)| (*k, val.as_str())))
            .write_empty()?;
        Ok(())
    })?;
    Ok(())
}
