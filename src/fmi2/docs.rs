//! A markdown table of a model's variables, generated from the same declaration as the
//! XML, so the README cannot drift from the code (a test compares them).

use super::model::FmuModel;
use super::variables::{Access, Causality};

/// The README table of `M`'s variables: name, causality, type or unit, start, meaning.
pub fn variable_table<M: FmuModel>() -> String {
    let template = M::new(&Default::default());
    let mut out = String::from("| variable | causality | unit / type | start | meaning |\n|---|---|---|---|---|\n");
    for v in M::variables() {
        let kind = match &v.access {
            Access::Enumeration { type_name, .. } => {
                let items = M::info()
                    .enumerations
                    .iter()
                    .find(|e| e.name == *type_name)
                    .map(|e| e.items.iter().map(|i| format!("`{}`", i.name)).collect::<Vec<_>>().join(", "))
                    .unwrap_or_default();
                format!("enum: {items}")
            }
            Access::Integer { .. } => "integer".into(),
            Access::Boolean { .. } => "boolean".into(),
            Access::Str { .. } => "string".into(),
            Access::Real { .. } => match (v.unit, v.display_unit) {
                (Some(u), Some(d)) => format!("{u} ({d})"),
                (Some(u), None) => u.to_string(),
                _ => "1".into(),
            },
        };
        let start = if matches!(v.causality, Causality::Parameter | Causality::Input) {
            match &v.access {
                Access::Real { get, .. } => format!("{}", get(&template)),
                Access::Integer { get, .. } => get(&template).to_string(),
                Access::Enumeration { type_name, get, .. } => {
                    let i = get(&template);
                    M::info()
                        .enumerations
                        .iter()
                        .find(|e| e.name == *type_name)
                        .and_then(|e| usize::try_from(i - 1).ok().and_then(|k| e.items.get(k)))
                        .map(|it| format!("`{}`", it.name))
                        .unwrap_or_else(|| i.to_string())
                }
                Access::Boolean { get, .. } => get(&template).to_string(),
                Access::Str { get, .. } => format!("`{}`", get(&template)),
            }
        } else {
            String::new()
        };
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} |\n",
            v.name,
            v.causality.as_str(),
            kind,
            start,
            v.description.replace('|', "\\|")
        ));
    }
    out
}
