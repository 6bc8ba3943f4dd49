//! Value references held stable: every variable a committed modelDescription.xml declares
//! keeps its valueReference in the generated one, unless `xml --write --renumber` accepts the
//! change (issue 24.1). A value reference is the variable's position in the declaration, so an
//! insertion or a reordering would otherwise renumber every variable after it without a word.

use quick_xml::events::Event;
use quick_xml::Reader;

/// (name, valueReference) of every variable of an FMI 2.0 or 3.0 modelDescription.xml: the
/// elements that carry both attributes (ScalarVariable in 2.0, Float64, Int32, ... in 3.0).
pub fn value_references(xml: &str) -> Result<Vec<(String, String)>, String> {
    let mut reader = Reader::from_str(xml);
    let mut out = Vec::new();
    loop {
        let ev = reader.read_event().map_err(|e| format!("modelDescription.xml: {e}"))?;
        let e = match &ev {
            Event::Start(e) | Event::Empty(e) => e,
            Event::Eof => break,
            _ => continue,
        };
        let attr = |name: &str| {
            e.attributes()
                .flatten()
                .find(|a| a.key.0 == name)
                .and_then(|a| quick_xml::escape::unescape(&a.value).ok().map(|v| v.into_owned()))
        };
        if let (Some(name), Some(vr)) = (attr("name"), attr("valueReference")) {
            out.push((name, vr));
        }
    }
    Ok(out)
}

/// The variables of `committed` that `generated` gives another value reference or drops, as
/// "name (3 -> 4)" / "name (3 -> removed)".
pub fn renumbered(committed: &str, generated: &str) -> Result<Vec<String>, String> {
    let new = value_references(generated)?;
    Ok(value_references(committed)?
        .into_iter()
        .filter_map(|(name, vr)| match new.iter().find(|(n, _)| *n == name) {
            Some((_, v)) if *v == vr => None,
            Some((_, v)) => Some(format!("{name} ({vr} -> {v})")),
            None => Some(format!("{name} ({vr} -> removed)")),
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn committed(name: &str) -> String {
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription").join(name);
        std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
    }

    #[test]
    fn both_standards_descriptions_give_every_variable_its_reference() {
        let two = value_references(&committed("AeroPendulum.xml")).expect("FMI 2.0");
        let three = value_references(&committed("fmi3/AeroPendulum.xml")).expect("FMI 3.0");
        assert!(two.len() > 20, "{}", two.len());
        // The same names and references in both (FMI 3.0 adds `time` and the indicators).
        for (name, vr) in &two {
            assert!(three.contains(&(name.clone(), vr.clone())), "{name} {vr}");
        }
    }

    #[test]
    fn appending_passes_and_a_reorder_or_removal_is_named() {
        let a = r#"<m><ScalarVariable name="u" valueReference="0"/><ScalarVariable name="y" valueReference="1"/></m>"#;
        let appended = r#"<m><ScalarVariable name="u" valueReference="0"/><ScalarVariable name="y" valueReference="1"/><ScalarVariable name="z" valueReference="2"/></m>"#;
        let swapped =
            r#"<m><ScalarVariable name="y" valueReference="0"/><ScalarVariable name="u" valueReference="1"/></m>"#;
        let dropped = r#"<m><ScalarVariable name="u" valueReference="0"/></m>"#;
        assert_eq!(renumbered(a, appended), Ok(vec![]));
        assert_eq!(renumbered(a, swapped), Ok(vec!["u (0 -> 1)".to_string(), "y (1 -> 0)".to_string()]));
        assert_eq!(renumbered(a, dropped), Ok(vec!["y (1 -> removed)".to_string()]));
    }
}
