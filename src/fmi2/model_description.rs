//! modelDescription.xml (FMI 2.0 section 2.2), generated from the model's one declaration.
//!
//! Written with quick-xml rather than a schema crate: the schema crates drop
//! `dependencies=""`, `unit`, `min` and `max` on serialisation (FMI-EXPORT.md, pitfalls).

use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;

use crate::fmu::model::FmuModel;
use crate::fmu::variables::{Access, Causality, Variable};
use crate::fmu::xml::{
    initial_unknowns, num, positions, start_text, write_default_experiment, write_enum_items, write_log_categories,
    write_unit_definitions, GENERATION_TOOL,
};

/// The model's GUID, derived from its interface (a UUID v5 of the description written
/// without the GUID), so it changes exactly when the interface does.
pub fn guid<M: FmuModel>() -> String {
    crate::fmu::token::cached::<M>("fmi2", || {
        crate::fmu::token::of_description(&write::<M>("", Enumerations::Declared))
    })
}

/// How Enumeration variables are declared.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Enumerations {
    /// As FMI 2.0 Enumerations with their TypeDefinitions (the standard FMUs).
    Declared,
    /// As Integers from 1 to the number of items, the items in the description, for masters
    /// that ignore Enumeration variables (libcosim 0.11.2: issue 26.3). Value references,
    /// values and the C calls (fmi2SetInteger / fmi2GetInteger, FMI 2.0 section 2.1.7) are
    /// the same, so is the binary and so is the GUID (the standard description's).
    AsIntegers,
}

/// The complete modelDescription.xml of `M`.
pub fn model_description<M: FmuModel>() -> String {
    write::<M>(&guid::<M>(), Enumerations::Declared)
}

/// `M`'s modelDescription.xml with its enumerations declared as `enumerations` says.
pub fn model_description_with<M: FmuModel>(enumerations: Enumerations) -> String {
    write::<M>(&guid::<M>(), enumerations)
}

fn write<M: FmuModel>(guid: &str, enumerations: Enumerations) -> String {
    let info = M::info();
    let vars = M::variables();
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    // Writing into a Vec<u8> cannot fail, so the io::Results below are ignored on purpose.
    let _ = w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
    let can_state = if M::capabilities().can_get_and_set_state() { "true" } else { "false" };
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
            ("numberOfEventIndicators", M::capabilities().number_of_event_indicators().to_string().as_str()),
        ])
        .write_inner_content(|w| {
            let directional = if M::capabilities().provides_directional_derivative() { "true" } else { "false" };
            // What both interface elements declare, after their own attributes.
            let common = [
                ("canBeInstantiatedOnlyOncePerProcess", "false"),
                ("canNotUseMemoryManagementFunctions", "true"),
                ("canGetAndSetFMUstate", can_state),
                ("canSerializeFMUstate", can_state),
                ("providesDirectionalDerivative", directional),
            ];
            let element = |own: &[(&'static str, &'static str)]| {
                let mut a = vec![("modelIdentifier", info.identifier), ("needsExecutionTool", "false")];
                a.extend_from_slice(own);
                a.extend_from_slice(&common);
                a
            };
            // XSD order: ModelExchange before CoSimulation (one binary, one modelIdentifier).
            if M::capabilities().model_exchange() {
                w.create_element("ModelExchange")
                    .with_attributes(element(&[("completedIntegratorStepNotNeeded", "true")]))
                    .write_empty()?;
            }
            w.create_element("CoSimulation")
                .with_attributes(element(&[
                    ("canHandleVariableCommunicationStepSize", "true"),
                    ("canInterpolateInputs", "false"),
                    ("maxOutputDerivativeOrder", "0"),
                    ("canRunAsynchronuously", "false"),
                ]))
                .write_empty()?;
            write_unit_definitions(w, info.units, vars)?;
            if !info.enumerations.is_empty() && enumerations == Enumerations::Declared {
                w.create_element("TypeDefinitions").write_inner_content(|w| {
                    for e in info.enumerations {
                        w.create_element("SimpleType").with_attribute(("name", e.name)).write_inner_content(|w| {
                            w.create_element("Enumeration").write_inner_content(|w| write_enum_items(w, e))?;
                            Ok(())
                        })?;
                    }
                    Ok(())
                })?;
            }
            write_log_categories(w, "fmi2")?;
            write_default_experiment(w, info.default_experiment)?;
            w.create_element("ModelVariables").write_inner_content(|w| {
                let template = M::new(&Default::default());
                for (vr, v) in vars.iter().enumerate() {
                    write_variable(w, vr, v, &template, vars, enumerations, info.enumerations)?;
                }
                Ok(())
            })?;
            w.create_element("ModelStructure")
                .write_inner_content(|w| write_structure(w, vars, M::capabilities().continuous_states()))?;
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
    // FMI 2.0 names variables by their 1-based index in ModelVariables.
    let indices = |p: &[usize]| p.iter().map(|i| (i + 1).to_string()).collect::<Vec<_>>().join(" ");
    let unknown = |w: &mut Writer<Vec<u8>>, i: usize, deps: &str| {
        w.create_element("Unknown")
            .with_attributes([("index", (i + 1).to_string().as_str()), ("dependencies", deps)])
            .write_empty()
            .map(|_| ())
    };
    let outputs: Vec<usize> = (0..vars.len()).filter(|&i| vars[i].causality == Causality::Output).collect();
    if !outputs.is_empty() {
        w.create_element("Outputs").write_inner_content(|w| {
            for &i in &outputs {
                let v = &vars[i];
                unknown(
                    w,
                    i,
                    &indices(&positions(vars, &mut v.state_depends_on.iter().chain(v.depends_on).copied())?),
                )?;
            }
            Ok(())
        })?;
    }
    if !states.is_empty() {
        w.create_element("Derivatives").write_inner_content(|w| {
            for s in states {
                if let Some(i) = vars.iter().position(|v| v.derivative_of == Some(*s)) {
                    unknown(w, i, &indices(&positions(vars, &mut vars[i].derivative_depends_on.iter().copied())?))?;
                }
            }
            Ok(())
        })?;
    }
    let initial = initial_unknowns(vars, !states.is_empty());
    if !initial.is_empty() {
        w.create_element("InitialUnknowns").write_inner_content(|w| {
            for (i, deps) in &initial {
                unknown(w, *i, &indices(deps))?;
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
    enumerations: Enumerations,
    types: &[crate::fmu::variables::EnumType],
) -> std::io::Result<()> {
    let vars_index = |name: &str| vars.iter().position(|x| x.name == name);
    // An Enumeration written as an Integer: its type's items, for the bounds and description.
    let as_integer = match (&v.access, enumerations) {
        (Access::Enumeration { type_name, .. }, Enumerations::AsIntegers) => {
            types.iter().find(|t| t.name == *type_name)
        }
        _ => None,
    };
    let described = as_integer.map(|t| {
        let items: Vec<String> = t.items.iter().enumerate().map(|(i, it)| format!("{} = {}", i + 1, it.name)).collect();
        format!("{} ({})", v.description, items.join(", "))
    });
    let vr_text = vr.to_string();
    let mut attrs: Vec<(&str, &str)> = vec![("name", v.name), ("valueReference", &vr_text)];
    if let Some(d) = &described {
        attrs.push(("description", d.as_str()));
    } else if !v.description.is_empty() {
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
        let start = start_text(v, template);
        if let Some(t) = as_integer {
            inner.push(("min", "1".to_string()));
            inner.push(("max", t.items.len().to_string()));
        } else if let Access::Enumeration { type_name, .. } = &v.access {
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
        w.create_element(if as_integer.is_some() { "Integer" } else { v.type_tag() })
            .with_attributes(inner.iter().map(|(k, val)| (*k, val.as_str())))
            .write_empty()?;
        Ok(())
    })?;
    Ok(())
}
