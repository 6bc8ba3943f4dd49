//! What both standards' XML writers share: the generator's name, numbers, units and the
//! inputs an initial unknown depends on.

use quick_xml::Writer;

use super::variables::{Causality, UnitDef, Variable};

/// Name and version of this generator, written as generationTool.
pub const GENERATION_TOOL: &str = concat!("vtol-fmi ", env!("CARGO_PKG_VERSION"));

/// Writes `<tag kg="1" m="2" .../>`, the SI exponents of `unit` (the FMI `BaseUnit`; the SSP
/// `ssc:BaseUnit` has the same attributes).
pub fn write_base_unit<W: std::io::Write>(w: &mut Writer<W>, tag: &str, unit: &UnitDef) -> std::io::Result<()> {
    let exps: Vec<(&str, String)> = unit.base.iter().map(|(b, e)| (*b, e.to_string())).collect();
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
