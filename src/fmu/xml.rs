//! What both standards' XML writers share: the generator's name, numbers, units and the
//! inputs an initial unknown depends on.

use quick_xml::Writer;

use super::variables::{Causality, UnitDef, Variable};

/// Name and version of this generator, written as generationTool.
pub const GENERATION_TOOL: &str = concat!("vtol-fmi ", env!("CARGO_PKG_VERSION"));

/// Writes `<tag kg="1" m="2" .../>`, the SI exponents of `unit` and its factor when it is not 1
/// (the FMI `BaseUnit`; the SSP
/// `ssc:BaseUnit` has the same attributes).
pub fn write_base_unit<W: std::io::Write>(w: &mut Writer<W>, tag: &str, unit: &UnitDef) -> std::io::Result<()> {
    let mut exps: Vec<(&str, String)> = unit.base.iter().map(|(b, e)| (*b, e.to_string())).collect();
    if unit.factor != 1.0 {
        exps.push(("factor", num(unit.factor)));
    }
    w.create_element(tag).with_attributes(exps.iter().map(|(b, e)| (*b, e.as_str()))).write_empty()?;
    Ok(())
}

/// Formats a double so that it reads back to the same bits.
pub fn num(v: f64) -> String {
    format!("{v}")
}

/// The inputs an initial unknown depends on in initialisation mode: an output's declared
/// initial dependencies, or its dependencies after initialisation when it declares none;
/// a calculated parameter depends on no input.
pub fn initial_inputs<M>(v: &Variable<M>) -> &'static [&'static str] {
    match v.causality {
        Causality::Output => v.initial_depends_on.unwrap_or(v.depends_on),
        _ if v.derivative_of.is_some() => v.derivative_depends_on,
        _ => &[],
    }
}

/// UnitDefinitions (FMI 2.0 section 2.2.2, FMI 3.0 section 2.4.3, the same elements): only
/// the units some variable uses, so that validators see no dangling ones.
pub fn write_unit_definitions<M, W: std::io::Write>(
    w: &mut Writer<W>,
    units: &[UnitDef],
    vars: &[Variable<M>],
) -> std::io::Result<()> {
    let used: Vec<_> = units.iter().filter(|u| vars.iter().any(|v| v.unit == Some(u.name))).collect();
    if used.is_empty() {
        return Ok(());
    }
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
    Ok(())
}

/// LogCategories, the status named with the standard's `prefix` ("fmi2", "fmi3").
pub fn write_log_categories<W: std::io::Write>(w: &mut Writer<W>, prefix: &str) -> std::io::Result<()> {
    w.create_element("LogCategories").write_inner_content(|w| {
        for c in &super::logging::LOG_CATEGORIES {
            w.create_element("Category")
                .with_attributes([("name", c.name), ("description", c.description(prefix).as_str())])
                .write_empty()?;
        }
        Ok(())
    })?;
    Ok(())
}

/// DefaultExperiment: start, stop, step size.
pub fn write_default_experiment<W: std::io::Write>(
    w: &mut Writer<W>,
    (start, stop, step): (f64, f64, f64),
) -> std::io::Result<()> {
    w.create_element("DefaultExperiment")
        .with_attributes([
            ("startTime", num(start).as_str()),
            ("stopTime", num(stop).as_str()),
            ("stepSize", num(step).as_str()),
        ])
        .write_empty()?;
    Ok(())
}

/// A variable's start value as its XML attribute text, from a model with every start value.
pub fn start_text<M>(v: &Variable<M>, template: &M) -> String {
    use super::variables::Access;
    match &v.access {
        Access::Real { get, .. } => num(get(template)),
        Access::Integer { get, .. } | Access::Enumeration { get, .. } => get(template).to_string(),
        Access::Boolean { get, .. } => get(template).to_string(),
        Access::Str { get, .. } => get(template),
    }
}

/// The positions (value references) of the variables `names`, sorted, without duplicates:
/// the knowns of a ModelStructure entry. A name that is not a variable is an error (a
/// dependency silently dropped would tell masters an algebraic loop is not there);
/// `declaration::check_declaration` reports it with the variable that names it.
pub fn positions<M>(vars: &[Variable<M>], names: &mut dyn Iterator<Item = &str>) -> std::io::Result<Vec<usize>> {
    let mut idx = Vec::new();
    for n in names {
        let i = vars
            .iter()
            .position(|x| x.name == n)
            .ok_or_else(|| std::io::Error::other(format!("ModelStructure names '{n}', which is not a variable")))?;
        idx.push(i);
    }
    idx.sort_unstable();
    idx.dedup();
    Ok(idx)
}

/// The initial unknowns with the positions of the knowns they depend on in initialisation
/// mode (FMI 2.0 section 2.2.8, FMI 3.0 section 2.4.8): outputs, calculated parameters and,
/// with continuous states, the state derivatives. In initialisation mode the states are
/// computed from parameters (theta_0, ..), so they are not knowns there: the parameters (all
/// initial="exact"; listed whole, a safe over-approximation) and the inputs the declaration
/// names (`initial_inputs`), so a master sees no algebraic loop that is not there.
pub fn initial_unknowns<M>(vars: &[Variable<M>], has_states: bool) -> Vec<(usize, Vec<usize>)> {
    (0..vars.len())
        .filter(|&i| {
            matches!(vars[i].causality, Causality::Output | Causality::CalculatedParameter)
                || (vars[i].derivative_of.is_some() && has_states)
        })
        .map(|i| {
            let deps = (0..vars.len())
                .filter(|&j| {
                    vars[j].causality == Causality::Parameter
                        || (vars[j].causality == Causality::Input && initial_inputs(&vars[i]).contains(&vars[j].name))
                })
                .collect();
            (i, deps)
        })
        .collect()
}

/// The Items of an Enumeration type, numbered 1, 2, ... (the same element in both standards).
pub fn write_enum_items<W: std::io::Write>(w: &mut Writer<W>, e: &super::variables::EnumType) -> std::io::Result<()> {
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
}
