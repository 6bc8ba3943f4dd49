//! The exact Jacobian's sparsity as the model computes it, against the declared one: a
//! master reads ModelStructure's dependencies to order evaluation, find algebraic loops and
//! colour its finite differences, so a partial derivative that is nonzero but undeclared is
//! a wrong answer, and a declared one that is always zero an invented dependency (issue 24.1).

use super::model::{FmuModel, ModelEnv, ModelLog};
use super::variables::{Access, Causality, Variable};

/// One unknown of the Jacobian: an output or a state derivative.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Unknown {
    /// The variable's name.
    pub name: &'static str,
    /// As what it is an unknown: "output" or "derivative" (a variable can be both).
    pub role: &'static str,
    /// The knowns (inputs, continuous states) it depends on, in declaration order.
    pub knowns: Vec<&'static str>,
}

/// The knowns of the Jacobian: the continuous states and the Real inputs, by value reference.
fn knowns<M: FmuModel>() -> Vec<usize> {
    let vars = M::variables();
    (0..vars.len())
        .filter(|&i| {
            let v = &vars[i];
            M::capabilities().continuous_states().contains(&v.name)
                || (v.causality == Causality::Input && matches!(v.access, Access::Real { .. }))
        })
        .collect()
}

/// Every unknown with the knowns the declaration says it depends on: an output's
/// `state_depends_on` and `depends_on`, a derivative's `derivative_depends_on`.
pub fn declared<M: FmuModel>() -> Vec<Unknown> {
    let vars = M::variables();
    let known = knowns::<M>();
    let pick = |names: &[&str]| -> Vec<&'static str> {
        known.iter().map(|&k| vars[k].name).filter(|n| names.contains(n)).collect()
    };
    let mut out = Vec::new();
    for v in vars {
        if v.causality == Causality::Output {
            let names: Vec<&str> = v.state_depends_on.iter().chain(v.depends_on).copied().collect();
            out.push(Unknown { name: v.name, role: "output", knowns: pick(&names) });
        }
        if v.derivative_of.is_some() {
            out.push(Unknown { name: v.name, role: "derivative", knowns: pick(v.derivative_depends_on) });
        }
    }
    out
}

/// A deterministic spread of operating points: known `j` at point `p` in [-1.5, 1.5], never 0
/// (where sign-dependent terms are flat) and different at every point.
fn operating_value(p: usize, j: usize) -> f64 {
    let k = (p * 7 + j * 5 + 3) % 13;
    (k as f64 - 6.0) / 4.0 + 0.011 * (j + 1) as f64
}

/// The unknowns with the knowns whose partial derivative (`FmuModel::partial_derivative`, what
/// fmi2GetDirectionalDerivative returns) is nonzero at one or more of `points` operating points,
/// after `configure` on a fresh model; the model is initialised, in Model Exchange, with each
/// point's states and inputs set and its event iteration run (the discrete mode follows them).
pub fn observed<M: FmuModel>(configure: &dyn Fn(&mut M), points: usize) -> Result<Vec<Unknown>, String> {
    let vars = M::variables();
    let known = knowns::<M>();
    let mut out = declared::<M>();
    for u in &mut out {
        u.knowns.clear();
    }
    for p in 0..points {
        let mut m = M::new(&ModelEnv::default());
        configure(&mut m);
        let mut log = ModelLog::default();
        m.initialize(0.0, &mut log).map_err(|e| format!("initialize: {e}"))?;
        let caps = M::capabilities();
        let ex = caps.exchange()?;
        let partial = caps.jacobian.ok_or("no exact Jacobian")?;
        (ex.start)(&mut m);
        let mut x = vec![0.0; M::capabilities().continuous_states().len()];
        for (j, &k) in known.iter().enumerate() {
            let value = operating_value(p, j);
            if let Some(s) = M::capabilities().continuous_states().iter().position(|s| *s == vars[k].name) {
                x[s] = value;
            } else if let Access::Real { set: Some(set), .. } = &vars[k].access {
                set(&mut m, value);
            }
        }
        (ex.set_continuous_states)(&mut m, &x);
        for _ in 0..10 {
            if !(ex.event_update)(&mut m, &mut log)
                .map_err(|e| format!("event update: {e}"))?
                .new_discrete_states_needed
            {
                break;
            }
        }
        for u in &mut out {
            let row = vars.iter().position(|v: &Variable<M>| v.name == u.name).unwrap_or(usize::MAX);
            for &k in &known {
                let d = partial(&m, row, k)
                    .ok_or_else(|| format!("no partial derivative d {} / d {}", u.name, vars[k].name))?;
                if d != 0.0 && !u.knowns.contains(&vars[k].name) {
                    u.knowns.push(vars[k].name);
                }
            }
        }
    }
    for u in &mut out {
        u.knowns.sort_by_key(|n| vars.iter().position(|v| v.name == *n));
    }
    Ok(out)
}

/// The check every model with an exact Jacobian passes (`declaration::check_declaration`): at a
/// spread of operating points of its default configuration, no partial derivative is nonzero
/// that the declaration does not list. Returns how many pairs were evaluated.
pub fn check_no_hidden_dependency<M: FmuModel>() -> Result<usize, String> {
    const POINTS: usize = 8;
    let observed = observed::<M>(&|_| {}, POINTS)?;
    for (seen, declared) in observed.iter().zip(declared::<M>()) {
        if let Some(k) = seen.knowns.iter().find(|k| !declared.knowns.contains(k)) {
            return Err(format!(
                "{} (as {}): its partial derivative in '{k}' is not zero, but the declaration does not list '{k}'",
                seen.name, seen.role
            ));
        }
    }
    Ok(POINTS * observed.len() * knowns::<M>().len())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmu::{Capabilities, ExactJacobian, ModelError, ModelExchange, ModelInfo};

    /// dx/dt = -x + u, y = 2 x + u: a toy whose declaration is given per test.
    #[derive(Default)]
    struct Toy {
        x: f64,
        u: f64,
    }

    static INFO: ModelInfo = ModelInfo {
        identifier: "Toy",
        description: "",
        interface_date: "",
        default_experiment: (0.0, 1.0, 0.1),
        units: &[],
        enumerations: &[],
        documentation: "",
    };

    /// The declaration with the derivative's dependencies missing `u`.
    static VARS: &[Variable<Toy>] = &[
        Variable::real("u", |m: &Toy| m.u, Some(|m: &mut Toy, v| m.u = v)).input(),
        Variable::real("x", |m: &Toy| m.x, None),
        Variable::real("der(x)", |m: &Toy| -m.x + m.u, None).derivative("x", &["x"]),
        Variable::real("y", |m: &Toy| 2.0 * m.x + m.u, None).output(&["u"]).state_dependencies(&["x"]),
    ];

    impl FmuModel for Toy {
        fn info() -> &'static ModelInfo {
            &INFO
        }
        fn variables() -> &'static [Variable<Self>] {
            VARS
        }
        fn new(_env: &ModelEnv) -> Self {
            Toy::default()
        }
        fn initialize(&mut self, _t: f64, _log: &mut ModelLog) -> Result<(), ModelError> {
            Ok(())
        }
        fn do_step(&mut self, _t: f64, _h: f64, _log: &mut ModelLog) -> Result<(), ModelError> {
            Ok(())
        }
        fn capabilities() -> Capabilities<Self> {
            Capabilities::co_simulation().with_jacobian()
        }
    }

    impl ModelExchange for Toy {
        fn continuous_states() -> &'static [&'static str] {
            &["x"]
        }
        fn number_of_event_indicators() -> usize {
            0
        }
        fn start_model_exchange(&mut self) {}
        fn set_time(&mut self, _t: f64) {}
        fn get_continuous_states(&self, x: &mut [f64]) {
            x[0] = self.x;
        }
        fn set_continuous_states(&mut self, x: &[f64]) {
            self.x = x[0];
        }
        fn get_derivatives(&self, dx: &mut [f64]) {
            dx[0] = -self.x + self.u;
        }
        fn get_event_indicators(&self, _z: &mut [f64]) {}
        fn get_nominals(&self, n: &mut [f64]) {
            n.fill(1.0);
        }
        fn event_update(&mut self, _log: &mut ModelLog) -> Result<crate::fmu::EventUpdate, ModelError> {
            Ok(crate::fmu::EventUpdate::default())
        }
    }

    impl ExactJacobian for Toy {
        fn partial_derivative(&self, unknown: usize, known: usize) -> Option<f64> {
            Some(match (unknown, known) {
                (2, 1) => -1.0,
                (2, 0) => 1.0,
                (3, 1) => 2.0,
                (3, 0) => 1.0,
                _ => 0.0,
            })
        }
    }

    #[test]
    fn an_undeclared_nonzero_partial_is_refused() {
        let err = check_no_hidden_dependency::<Toy>().expect_err("der(x) depends on u undeclared");
        assert!(err.contains("der(x)") && err.contains("'u'"), "{err}");
        let seen = observed::<Toy>(&|_| {}, 2).expect("observed");
        assert_eq!(seen[0], Unknown { name: "der(x)", role: "derivative", knowns: vec!["u", "x"] });
        assert_eq!(seen[1], Unknown { name: "y", role: "output", knowns: vec!["u", "x"] });
        assert_eq!(declared::<Toy>()[0].knowns, vec!["x"]);
    }
}
