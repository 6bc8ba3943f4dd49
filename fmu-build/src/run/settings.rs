//! The user's start values (`--plant-set`, `--controller-set`, `--signals-set`), checked
//! against the FMU's own declaration before anything is loaded or written: the variable
//! exists, is a parameter (an input the loop connects would be overwritten at every step, an
//! output is computed), its value is an item, an integer or a finite number inside the
//! declared range, and no option of the command line owns it. Given twice, the last wins (a
//! script's defaults followed by a user's override), and the record lists the last only.

use vtol_fmi::fmu::variables::Access;
use vtol_fmi::fmu::{Causality, FmuModel};

use crate::closed_loop::{Role, CONNECTIONS};

/// One checked NAME=VALUE.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    /// The variable.
    pub name: String,
    /// Its value as the FMU takes it (an item's number for an enumeration).
    pub value: f64,
    /// The value as the records show it: an enumeration's item name, else the number as given.
    pub text: String,
}

/// A variable the command sets itself, and why it cannot be set too ("is chosen by ...").
pub type Owned = (&'static str, &'static str);

/// The controller's variables that `run` has options for.
pub const CONTROLLER_OWNED: &[Owned] = &[
    ("controller", "is chosen by --controller (lqi, lqrvi or both); use --controller instead"),
    ("rvi_form", "is chosen by --rvi-form; use --rvi-form instead"),
];
/// The signal source's.
pub const SIGNALS_OWNED: &[Owned] = &[("scenario", "is chosen by --scenario; use --scenario instead")];
/// The plant's (the rig adapter's port).
pub const PLANT_OWNED: &[Owned] = &[("port", "is chosen by --port; use --port instead")];
/// What `tune` sets in every trial besides the owned ones: the search's parameters, the
/// Riccati design and its model's Kt.
pub const TUNE_OWNED: &[Owned] = &[
    ("controller", "is the tuned law, the LQ-RVI"),
    ("rvi_form", "is chosen by --rvi-form; use --rvi-form instead"),
    ("gain_source", "is riccati in every trial (the search designs K from Q and R)"),
    ("Kt", "is the preset's in every trial's design model (choose it with --preset)"),
    ("q_th", "is searched: every trial sets it"),
    ("q_thd", "is searched: every trial sets it"),
    ("q_thdd", "is searched: every trial sets it"),
    ("q_eps", "is searched: every trial sets it"),
    ("R", "is searched: every trial sets it"),
    ("Ka", "is searched: every trial sets it"),
    ("alpha_max", "is searched: every trial sets it"),
    ("delta_max", "is searched: every trial sets it"),
];
/// What `sensitivity` varies in its runs.
pub const SENSITIVITY_OWNED: &[Owned] = &[
    ("controller", "is the law Table 3 varies, the LQ-RVI"),
    ("rvi_form", "is chosen by --rvi-form; use --rvi-form instead"),
    ("Ka", "is varied by the sensitivity runs (its nominal value: --ka)"),
    ("alpha_max", "is varied by the sensitivity runs (its nominal value: --alpha-max)"),
    ("delta_max", "is varied by the sensitivity runs (its nominal value: --delta-max)"),
];

/// Checks `pairs` (from `flag`, e.g. "--controller-set") against `M`'s declaration; `owned`
/// lists the variables an option sets instead, with the option's reason appended.
pub fn check<M: FmuModel>(flag: &str, pairs: &[(String, String)], owned: &[Owned]) -> Result<Vec<Setting>, String> {
    let id = M::info().identifier;
    let mut out: Vec<Setting> = Vec::new();
    for (name, text) in pairs {
        let given = format!("{flag} {name}={text}");
        if let Some((_, why)) = owned.iter().find(|(n, _)| n == name) {
            return Err(format!("{given}: {name} {why}"));
        }
        let v = M::variable(name).ok_or_else(|| {
            format!("{given}: {id} has no variable '{name}' (its variables: docs/book/src/reference/{id}.md)")
        })?;
        match v.causality {
            Causality::Parameter => {}
            Causality::Input => {
                let wire = CONNECTIONS.iter().find(|c| c.name == v.name);
                return Err(match wire {
                    Some(c) => format!(
                        "{given}: {name} is an input of {id} that the loop connects (from the {}'s {name}) and sets \
                         at every step, so a start value would be overwritten",
                        role_word(c.from)
                    ),
                    None => format!("{given}: {name} is an input of {id}; only parameters can be set"),
                });
            }
            other => {
                return Err(format!(
                    "{given}: {name} is {} {} of {id}, which the FMU computes; only parameters can be set",
                    if matches!(other, Causality::Output) { "an" } else { "a" },
                    match other {
                        Causality::CalculatedParameter => "calculated parameter",
                        c => c.as_str(),
                    }
                ))
            }
        }
        let value = vtol_fmi::fmu::enumeration::start_value::<M>(name, text).map_err(|e| format!("{given}: {e}"))?;
        let shown = match &v.access {
            Access::Enumeration { type_name, .. } => {
                let items = M::info().enumeration(type_name).map(|t| t.items).unwrap_or(&[]);
                let item = (value.fract() == 0.0 && value >= 1.0)
                    .then(|| items.get(value as usize - 1))
                    .flatten()
                    .ok_or_else(|| {
                        let names: Vec<&str> = items.iter().map(|i| i.name).collect();
                        format!("{given}: not an item of {name} ({})", names.join(", "))
                    })?;
                item.name.to_string()
            }
            Access::Integer { .. } => {
                if value.fract() != 0.0 || value.abs() > f64::from(i32::MAX) {
                    return Err(format!("{given}: {name} is an integer"));
                }
                text.trim().to_string()
            }
            Access::Boolean { .. } | Access::Str { .. } => {
                return Err(format!("{given}: {name} is a {} parameter, not settable from here", v.type_tag()))
            }
            Access::Real { .. } => text.trim().to_string(),
        };
        if !matches!(v.access, Access::Enumeration { .. }) && !v.in_range(value) {
            return Err(if value.is_finite() {
                format!("{given}: outside the declared range of {id}.{name}, {}", v.range_text())
            } else {
                format!("{given}: {name} must be a finite number")
            });
        }
        out.retain(|s| &s.name != name);
        out.push(Setting { name: name.clone(), value, text: shown });
    }
    Ok(out)
}

/// A role of the loop in words.
fn role_word(role: Role) -> &'static str {
    match role {
        Role::Signals => "signal source",
        Role::Controller => "controller",
        Role::Plant => "plant",
    }
}

/// (name, value) pairs, as the runner sets them.
pub fn values(settings: &[Setting]) -> Vec<(String, f64)> {
    settings.iter().map(|s| (s.name.clone(), s.value)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use vtol_fmi::controller::LqRviController;
    use vtol_fmi::plant::AeroPendulum;

    fn pairs(p: &[(&str, &str)]) -> Vec<(String, String)> {
        p.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect()
    }

    #[test]
    fn good_settings_pass_with_their_item_names() {
        let s = check::<LqRviController>(
            "--controller-set",
            &pairs(&[("gain_source", "riccati"), ("alpha_max", "5")]),
            CONTROLLER_OWNED,
        )
        .expect("valid");
        assert_eq!(s[0].text, "riccati");
        assert_eq!(s[1].value, 5.0);
    }

    #[test]
    fn the_last_of_two_settings_of_one_variable_wins() {
        let s = check::<LqRviController>("--controller-set", &pairs(&[("Ka", "1"), ("Ka", "2")]), CONTROLLER_OWNED)
            .expect("valid");
        assert_eq!(s.len(), 1);
        assert_eq!(s[0].value, 2.0);
    }

    #[test]
    fn each_bad_setting_is_refused_with_its_reason() {
        let refused = |p: &[(&str, &str)]| {
            check::<LqRviController>("--controller-set", &pairs(p), CONTROLLER_OWNED).expect_err("refused")
        };
        assert!(refused(&[("controller", "lqrvi")]).contains("use --controller instead"));
        assert!(refused(&[("rvi_form", "increment")]).contains("use --rvi-form instead"));
        assert!(refused(&[("u", "3")]).contains("which the FMU computes"));
        assert!(refused(&[("theta", "3")]).contains("sets at every step"));
        assert!(refused(&[("T", "0")]).contains("(0, inf)"));
        assert!(refused(&[("alpha_max", "nan")]).contains("finite"));
        assert!(refused(&[("alpha_max", "-1")]).contains("[0, inf)"));
        assert!(refused(&[("gain_source", "magic")]).contains("riccati"));
        assert!(refused(&[("nope", "1")]).contains("has no variable 'nope'"));
        let plant = check::<AeroPendulum>("--plant-set", &pairs(&[("u", "3")]), PLANT_OWNED).expect_err("refused");
        assert!(plant.contains("controller's u") && plant.contains("overwritten"), "{plant}");
        let kt = check::<AeroPendulum>("--plant-set", &pairs(&[("Kt", "0")]), PLANT_OWNED).expect_err("refused");
        assert!(kt.contains("(0, inf)"), "{kt}");
    }
}
