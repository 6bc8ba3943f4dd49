//! The cross-references inside a model's declaration, checked: the names an output, a state
//! derivative or a dependency list refers to are strings, and ModelStructure (what masters use
//! to order evaluation and detect algebraic loops) is written from them, so a misspelt name
//! must be an error, not a silently missing dependency (issue 24.1).

use super::model::FmuModel;
use super::variables::{Access, Causality, UnitDef, Variable};

/// The variable of `vars` named `name`, or an error naming the variable that refers to it.
fn lookup<'v, M>(vars: &'v [Variable<M>], owner: &str, role: &str, name: &str) -> Result<&'v Variable<M>, String> {
    vars.iter()
        .find(|v| v.name == name)
        .ok_or_else(|| format!("{owner}: {role} names '{name}', which is not a variable"))
}

/// Checks every name a declaration refers to: each is a variable of the right causality
/// (dependencies of outputs and derivatives are inputs or continuous states, `derivative_of`
/// names a continuous Real state), each state has exactly one derivative, names and units are
/// declared once; with an exact Jacobian, no nonzero partial derivative is undeclared
/// (`sparsity::check_no_hidden_dependency`). Returns how many references were checked.
pub fn check_declaration<M: FmuModel>() -> Result<usize, String> {
    let vars = M::variables();
    let mut checked = check_variables(vars, M::info().units)?;
    // The states Model Exchange exposes, in their order: each with its derivative.
    if M::capabilities().model_exchange() {
        for s in M::capabilities().continuous_states() {
            if !vars.iter().any(|v| v.derivative_of == Some(*s)) {
                return Err(format!("continuous state '{s}' has no derivative variable"));
            }
            checked += 1;
        }
    }
    if M::capabilities().provides_directional_derivative() {
        checked += super::sparsity::check_no_hidden_dependency::<M>()?;
    }
    Ok(checked)
}

/// [`check_declaration`] of a variable list with its model's units.
pub fn check_variables<M>(vars: &[Variable<M>], units: &[UnitDef]) -> Result<usize, String> {
    let mut checked = 0;
    for (i, v) in vars.iter().enumerate() {
        if vars[..i].iter().any(|w| w.name == v.name) {
            return Err(format!("{}: declared twice", v.name));
        }
        if let Some(unit) = v.unit {
            if !units.iter().any(|u| u.name == unit) {
                return Err(format!("{}: unit '{unit}' is not in the model's unit list", v.name));
            }
            checked += 1;
        }
    }
    // The continuous states: the variables some derivative names, each exactly once.
    let mut states: Vec<&str> = Vec::new();
    for v in vars {
        let Some(state) = v.derivative_of else { continue };
        let s = lookup(vars, v.name, "derivative_of", state)?;
        if !matches!(s.access, Access::Real { .. }) || matches!(s.causality, Causality::Parameter | Causality::Input) {
            return Err(format!("{}: derivative_of names '{state}', which is not a continuous Real state", v.name));
        }
        if states.contains(&state) {
            return Err(format!("{state}: a continuous state with two derivatives"));
        }
        states.push(state);
        checked += 1;
    }
    let input_or_state = |owner: &str, role: &str, name: &str| -> Result<(), String> {
        let target = lookup(vars, owner, role, name)?;
        if target.causality == Causality::Input || states.contains(&name) {
            Ok(())
        } else {
            Err(format!("{owner}: {role} names '{name}', which is neither an input nor a continuous state"))
        }
    };
    for v in vars {
        let is_output = v.causality == Causality::Output;
        for (role, names) in [("depends_on", v.depends_on), ("initial_depends_on", v.initial_depends_on.unwrap_or(&[]))]
        {
            if !names.is_empty() && !is_output {
                return Err(format!("{}: {role} on a variable that is not an output", v.name));
            }
            for name in names {
                if lookup(vars, v.name, role, name)?.causality != Causality::Input {
                    return Err(format!("{}: {role} names '{name}', which is not an input", v.name));
                }
                checked += 1;
            }
        }
        for name in v.state_depends_on {
            if !states.contains(name) {
                lookup(vars, v.name, "state_depends_on", name)?;
                return Err(format!("{}: state_depends_on names '{name}', which is not a continuous state", v.name));
            }
            checked += 1;
        }
        if !v.derivative_depends_on.is_empty() && v.derivative_of.is_none() {
            return Err(format!("{}: derivative_depends_on on a variable that is not a state derivative", v.name));
        }
        for name in v.derivative_depends_on {
            input_or_state(v.name, "derivative_depends_on", name)?;
            checked += 1;
        }
    }
    Ok(checked)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn zero(_: &()) -> f64 {
        0.0
    }

    /// A toy declaration: an input, a state with its derivative, an output.
    fn toy(out_dep: &'static [&'static str], der_dep: &'static [&'static str]) -> Vec<Variable<()>> {
        vec![
            Variable::real("u", zero, None).input(),
            Variable::real("x", zero, None),
            Variable::real("der(x)", zero, None).derivative("x", der_dep),
            Variable::real("y", zero, None).output(out_dep).state_dependencies(&["x"]),
        ]
    }

    #[test]
    fn a_consistent_declaration_passes_and_counts_its_references() {
        assert_eq!(check_variables(&toy(&["u"], &["x", "u"]), &[]), Ok(5));
    }

    #[test]
    fn every_misspelt_or_miscast_name_is_an_error_naming_both_ends() {
        let e = check_variables(&toy(&["uu"], &["x"]), &[]).unwrap_err();
        assert!(e.contains("y: depends_on names 'uu'"), "{e}");
        let e = check_variables(&toy(&["x"], &["x"]), &[]).unwrap_err();
        assert!(e.contains("'x', which is not an input"), "{e}");
        let e = check_variables(&toy(&[], &["y"]), &[]).unwrap_err();
        assert!(e.contains("neither an input nor a continuous state"), "{e}");
        let mut v = toy(&[], &[]);
        v.push(Variable::real("der2(x)", zero, None).derivative("x", &[]));
        assert!(check_variables(&v, &[]).unwrap_err().contains("two derivatives"));
        let v = vec![Variable::real("u", zero, None).input(), Variable::real("u", zero, None)];
        assert!(check_variables(&v, &[]).unwrap_err().contains("declared twice"));
        let v = vec![Variable::real("u", zero, None).input().unit("V")];
        assert!(check_variables(&v, &[]).unwrap_err().contains("unit 'V'"));
        let v = vec![Variable::real("p", zero, None).parameter(), Variable::real("d", zero, None).derivative("p", &[])];
        assert!(check_variables(&v, &[]).unwrap_err().contains("not a continuous Real state"));
    }
}
