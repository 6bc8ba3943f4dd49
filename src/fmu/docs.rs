//! A model's documentation generated from the same declaration as the XML: the book's
//! markdown table of its variables (a test compares them, so the reference cannot drift from
//! the code) and the FMU's `documentation/index.html` (FMI 2.0 section 2.4).

use quick_xml::escape::escape;

use super::model::FmuModel;
use super::variables::{Access, Causality};

/// One variable as the documentation shows it.
pub struct VariableRow {
    /// Name.
    pub name: &'static str,
    /// causality attribute.
    pub causality: &'static str,
    /// Unit (display unit in parentheses) or the type, with an enumeration's items.
    pub kind: String,
    /// The declared range ("[0, inf)", "(0, inf)"), empty where none is declared.
    pub range: String,
    /// Start value, for parameters and inputs.
    pub start: String,
    /// Meaning.
    pub description: &'static str,
}

/// Every variable of `M`, in value-reference order.
pub fn variable_rows<M: FmuModel>() -> Vec<VariableRow> {
    let template = M::new(&Default::default());
    let items = |type_name: &str| M::info().enumeration(type_name).map(|e| e.items);
    M::variables()
        .iter()
        .map(|v| {
            let kind = match &v.access {
                Access::Enumeration { type_name, .. } => {
                    let names: Vec<String> =
                        items(type_name).unwrap_or(&[]).iter().map(|i| format!("`{}`", i.name)).collect();
                    format!("enum: {}", names.join(", "))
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
                        items(type_name)
                            .and_then(|it| usize::try_from(i - 1).ok().and_then(|k| it.get(k)))
                            .map(|it| format!("`{}`", it.name))
                            .unwrap_or_else(|| i.to_string())
                    }
                    Access::Boolean { get, .. } => get(&template).to_string(),
                    Access::Str { get, .. } => format!("`{}`", get(&template)),
                }
            } else {
                String::new()
            };
            let range = if v.min.is_some() || v.max.is_some() { v.range_text() } else { String::new() };
            VariableRow {
                name: v.name,
                causality: v.causality.as_str(),
                kind,
                range,
                start,
                description: v.description,
            }
        })
        .collect()
}

/// The reference table of `M`'s variables: name, causality, type or unit, start, meaning.
pub fn variable_table<M: FmuModel>() -> String {
    let mut out =
        String::from("| variable | causality | unit / type | range | start | meaning |\n|---|---|---|---|---|---|\n");
    for r in variable_rows::<M>() {
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {} |\n",
            r.name,
            r.causality,
            r.kind,
            r.range,
            r.start,
            r.description.replace('|', "\\|")
        ));
    }
    out
}

/// Markdown's `code` spans as HTML, the rest escaped.
fn inline(text: &str) -> String {
    let mut out = String::new();
    for (i, part) in text.split('`').enumerate() {
        if i % 2 == 1 {
            out.push_str(&format!("<code>{}</code>", escape(part)));
        } else {
            out.push_str(&escape(part));
        }
    }
    out
}

/// `documentation/index.html` of `M`'s FMU: what it is, the model's own documentation
/// fragment (equations, use in the loop, safety), its variables and log categories. XHTML
/// syntax with HTML 4 elements only, so both XML and HTML parsers read it without a warning.
pub fn html_page<M: FmuModel>() -> String {
    let info = M::info();
    let mut h = String::new();
    h.push_str("<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n");
    h.push_str("<meta http-equiv=\"Content-Type\" content=\"text/html; charset=utf-8\"/>\n");
    h.push_str(&format!("<title>{}</title>\n", escape(info.identifier)));
    h.push_str(
        "<style type=\"text/css\">body{font-family:sans-serif;max-width:60em;margin:auto}\
                table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:2px 6px;text-align:left}\
                pre{background:#f4f4f4;padding:6px}</style>\n</head>\n<body>\n",
    );
    h.push_str(&format!("<h1>{}</h1>\n<p>{}</p>\n", escape(info.identifier), inline(info.description)));
    let (start, stop, step) = info.default_experiment;
    h.push_str(&format!(
        "<p>FMI 2.0 Co-Simulation. Default experiment: {start} s to {stop} s, communication step {step} s. \
         Interface revision {}.</p>\n",
        escape(info.interface_date)
    ));
    h.push_str(info.documentation);
    h.push_str(
        "\n<h2>Variables</h2>\n<table id=\"variables\">\n<tr><th>variable</th><th>causality</th>\
                <th>unit / type</th><th>range</th><th>start</th><th>meaning</th></tr>\n",
    );
    for r in variable_rows::<M>() {
        h.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(r.name),
            r.causality,
            inline(&r.kind),
            escape(&r.range),
            inline(&r.start),
            inline(r.description)
        ));
    }
    h.push_str("</table>\n<h2>Log categories</h2>\n<ul>\n");
    for c in super::logging::LOG_CATEGORIES.iter() {
        h.push_str(&format!("<li><code>{}</code>: {}</li>\n", c.name, escape(c.description("fmi2"))));
    }
    h.push_str(
        "</ul>\n<p>The logger is called only for the categories enabled by <code>loggingOn</code> and \
                <code>fmi2SetDebugLogging</code> (FMI 2.0 section 2.1.5).</p>\n</body>\n</html>\n",
    );
    h
}
