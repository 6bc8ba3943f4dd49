//! `fmu-build tune` (Section 4's offline tuning, in simulation through the FMUs) and
//! `fmu-build sensitivity` (Table 3).

pub mod archives;
pub mod cost;
pub mod history;
pub mod measures;
pub mod search;
pub mod sensitivity;
pub mod space;

use std::fmt::Write as _;
use std::fs;
use std::path::Path;
use std::time::Instant;

use vtol_fmi::controller::LqRviController;
use vtol_fmi::scenario::ScenarioId;

use crate::run::presets::Controller;
use crate::run::RunOptions;
use search::{Limits, Outcome};
use space::{NAMES, START};

fn write(path: &Path, text: &str) -> Result<(), String> {
    fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

/// The report of a search, markdown.
fn summary(o: &Outcome, header: &str, seconds: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "Tuning LQ-RVI on experiment A (+60 deg, {} s) [{header}]\n", cost::TRIAL_SECONDS);
    let _ = writeln!(
        s,
        "{} trials in {seconds:.1} s; stopped: {}. J_e = integral of e^2 + u^2 dt, e in deg, u in V \
         (deg^2 s + V^2 s).\n",
        o.trials.len(),
        o.stopped
    );
    let _ = writeln!(s, "| | J_e | {} |", NAMES.join(" | "));
    let _ = writeln!(s, "|---|---|{}", "---|".repeat(NAMES.len()));
    let row = |label: &str, j: f64, p: &[f64; 8]| {
        let vals: Vec<String> = p.iter().map(|v| format!("{v:.4}")).collect();
        format!("| {label} | {j:.4e} | {} |\n", vals.join(" | "))
    };
    s.push_str(&row("start (Section 4)", o.j0, &START));
    if let Some(b) = o.best() {
        s.push_str(&row(&format!("best (trial {}, {})", b.index, b.phase), b.cost, &b.params));
        let _ = writeln!(
            s,
            "\nJ_e fell from {:.4e} to {:.4e} ({:.1} % lower); threshold {:.4e}. The article reports J_e,min^0 of \
             about 0.62e6 at the start and stops at 0.6e4 (0.01 J_e,min^0) or k_max = 25 trials on the rig.",
            o.j0,
            b.cost,
            100.0 * (1.0 - b.cost / o.j0),
            o.threshold
        );
    }
    s
}

/// The warning for an optimum that switched the modulator off: with alpha_max near 0, m = 1
/// and the "tuned LQ-RVI" is an LQI with other gains (Ka then only adds the braking term).
pub fn modulator_off_warning(p: &[f64; 8]) -> Option<String> {
    (p[6] < 0.01).then(|| {
        format!(
            "warning: the optimum switched the modulator off (alpha_max = {:.4}, so m = 1 for every error rate): \
             this tuned LQ-RVI is an LQI with retuned Q and R{}; compare it with a tuned LQI (--fair, or `fmu-build study`)",
            p[6],
            if p[5] < 0.01 { " and no braking term (Ka = 0)" } else { "" }
        )
    })
}

/// The start values of a tuned controller pair, for `run --controller-params`.
#[derive(Debug, Clone, Default)]
pub struct TunedValues {
    /// The LQ-RVI's (Q, R, Ka, alpha_max, delta_max and the Riccati design on the preset's Kt).
    pub lqrvi: Vec<(String, f64)>,
    /// The LQI's (Q and R with the Riccati design), when the file holds a tuned LQI too.
    pub lqi: Vec<(String, f64)>,
    /// The LQ-RVI parameters the search varied (the others it sets are fixed or designed).
    pub searched: Vec<String>,
    /// The LQI parameters its search varied.
    pub lqi_searched: Vec<String>,
}

impl TunedValues {
    /// The values as the run's record lists them: "(tuned)" only for what a search varied,
    /// an enumeration by its item name.
    pub fn overrides(&self, _from: &crate::run::config::TunedFrom) -> Vec<crate::run::overrides::Override> {
        use crate::run::overrides::{Origin, Override, Target};
        let each = |target: Target, values: &[(String, f64)], searched: &[String]| -> Vec<Override> {
            values
                .iter()
                .map(|(k, v)| Override {
                    target,
                    name: k.clone(),
                    text: if k == "gain_source" {
                        vtol_fmi::controller::params::GainSource::from_item(*v as i32)
                            .map_or_else(|| v.to_string(), |g| g.name().to_string())
                    } else {
                        v.to_string()
                    },
                    origin: if searched.contains(k) { Origin::Tuned } else { Origin::File },
                })
                .collect()
        };
        [each(Target::Lqi, &self.lqi, &self.lqi_searched), each(Target::LqRvi, &self.lqrvi, &self.searched)].concat()
    }
}

/// A JSON file, with the path in every error.
pub fn read_json(path: &Path) -> Result<serde_json::Value, String> {
    let text = fs::read_to_string(path).map_err(|e| format!("--controller-params {}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("--controller-params {}: {e}", path.display()))
}

/// The names a file lists under `searched` (`key`: "lqrvi" or "lqi" in a study's pair, the
/// list itself in a tune's best.json), else `default`.
fn searched_names(doc: &serde_json::Value, key: &str, default: &[&str]) -> Vec<String> {
    let list = match &doc["searched"] {
        serde_json::Value::Array(a) if key == "lqrvi" => Some(a),
        serde_json::Value::Object(o) => o.get(key).and_then(|v| v.as_array()),
        _ => None,
    };
    list.map_or_else(
        || default.iter().map(|s| s.to_string()).collect(),
        |a| a.iter().filter_map(|v| v.as_str().map(str::to_string)).collect(),
    )
}

/// The eight parameters of `key` in a tuned-parameters file, if it has that key.
fn parameters(doc: &serde_json::Value, key: &str, path: &Path) -> Result<Option<[f64; 8]>, String> {
    let Some(found) = doc.get(key) else { return Ok(None) };
    let obj = found
        .as_object()
        .ok_or_else(|| format!("--controller-params {}: \"{key}\" is not an object", path.display()))?;
    let mut p = [0.0; 8];
    for (i, name) in NAMES.iter().enumerate() {
        // An LQI's file leaves the RVI terms out (they do nothing there).
        p[i] = match obj.get(*name) {
            Some(v) => v
                .as_f64()
                .ok_or_else(|| format!("--controller-params {}: \"{key}\".{name} is not a number", path.display()))?,
            None if key == "lqi" && i >= 5 => 0.0,
            None => return Err(format!("--controller-params {}: \"{key}\" has no number {name}", path.display())),
        };
    }
    Ok(Some(p))
}

/// The start values of a best.json `tune` wrote ("best": the tuned LQ-RVI) or of a tuned
/// pair `study` wrote (also "lqi": the LQI tuned by the same search), on the preset's Kt.
pub fn tuned_values(path: &Path, kt: f64) -> Result<TunedValues, String> {
    let doc = read_json(path)?;
    let best = parameters(&doc, "best", path)?.ok_or_else(|| {
        format!(
            "--controller-params {}: no \"best\" parameters (is it a best.json of `fmu-build tune` or a \
             pair of `fmu-build study`?)",
            path.display()
        )
    })?;
    let lqi = parameters(&doc, "lqi", path)?;
    Ok(TunedValues {
        lqrvi: cost::lqrvi_values(kt, &best),
        lqi: lqi.map_or_else(Vec::new, |p| cost::lqrvi_values(kt, &p)[..7].to_vec()),
        searched: searched_names(&doc, "lqrvi", &NAMES),
        lqi_searched: searched_names(&doc, "lqi", &NAMES[..5]),
    })
}

/// The master a tuning's trials ran (the rig-like plant's delay is Jacobi's).
fn master_name(base: &RunOptions) -> &'static str {
    base.plant_model.master(base.master).name()
}

/// What a tuning ran on, for best.json and the study's records.
pub fn tuned_on(base: &RunOptions, trial: cost::Trial) -> serde_json::Value {
    serde_json::json!({
        "preset": base.preset.name(),
        "plant_model": base.plant_model.name(),
        "reading": base.rvi_form.name(),
        "master": master_name(base),
        "trial": trial.label(),
        "overrides": base.overrides.iter().map(crate::run::overrides::Override::record).collect::<Vec<_>>(),
        "fmi": base.fmi.label(),
    })
}

/// The gains `controller` designs from the tuned parameters (a trial's initialisation).
pub fn designed_gains(base: &RunOptions, controller: Controller, p: &[f64; 8]) -> Option<crate::run::config::Gains> {
    let opts = cost::trial_options_for(base, controller, p);
    let archives = crate::run::Archives::open(&opts).ok()?;
    crate::run::run_one(&archives, &opts, ScenarioId::A, controller, |_| {}).ok()?.gains
}

/// Designed gains as the records write them.
pub fn gains_json(g: Option<crate::run::config::Gains>) -> serde_json::Value {
    g.map_or(serde_json::Value::Null, |g| {
        serde_json::json!({"k_th": g.k[0], "k_thd": g.k[1], "k_thdd": g.k[2], "k_eps": g.k[3], "riccati_residual": g.residual})
    })
}

/// Runs the search, writes the history and the best parameters, then (if `compare`) runs
/// A-F with the tuned LQ-RVI against the preset's LQI, or (with `fair`) against an LQI tuned
/// by the same search with the same budget, in the Table 2 format, and says which.
pub fn tune(base: &RunOptions, limits: Limits, out: &Path, compare: bool, fair: bool) -> Result<(), String> {
    fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let header = format!("preset {}, {:?}", base.preset.name(), base.rvi_form);
    let started = Instant::now();
    let outcome = search::search(base, limits)?;
    let seconds = started.elapsed().as_secs_f64();
    history::write_csv(&out.join("history.csv"), &outcome.trials)?;
    history::plot(&out.join("history.png"), &outcome.trials, outcome.threshold)?;
    let mut text = summary(&outcome, &header, seconds);
    let best = outcome.best().ok_or("no trial ran")?;
    if let Some(w) = modulator_off_warning(&best.params) {
        eprintln!("{w}");
        let _ = writeln!(text, "\n**{w}**");
    }
    print!("{text}");
    write(&out.join("tune.md"), &text)?;
    let params: serde_json::Map<String, serde_json::Value> =
        NAMES.iter().zip(best.params).map(|(n, v)| ((*n).to_string(), serde_json::json!(v))).collect();
    // What the optimum is: the gains its Q and R design, which parameters sit on a range
    // bound (an optimum there may lie outside the range), and what it was tuned on.
    let on_bound = space::Space::article().on_bound(&best.params);
    let gains = designed_gains(base, Controller::LqRvi, &best.params);
    let json = serde_json::json!({
        "best": params, "J_e": best.cost, "J_e_start": outcome.j0, "threshold": outcome.threshold,
        "trials": outcome.trials.len(), "stopped": outcome.stopped,
        "controller": "lqrvi",
        "searched": NAMES,
        "tuned_on": tuned_on(base, cost::Trial::A),
        "designed_gains": gains_json(gains),
        "on_range_bound": on_bound,
        "units": "J_e in deg^2 s + V^2 s (e in deg, u in V, 40 s)",
        "use": "fmu-build run --controller-params best.json (the tuned LQ-RVI against the preset's LQI)",
    });
    write(&out.join("best.json"), &format!("{json:#}\n"))?;
    let mut record = format!(
        "\nTuned on: preset {}, plant model {}, reading {}, master {}, experiment A ({} s), overrides: {}.\n",
        base.preset.name(),
        base.plant_model.name(),
        base.rvi_form.name(),
        master_name(base),
        cost::TRIAL_SECONDS,
        if base.overrides.is_empty() {
            "none".to_string()
        } else {
            base.overrides.iter().map(crate::run::overrides::Override::short).collect::<Vec<_>>().join(" ")
        }
    );
    if let Some(g) = gains {
        let _ = writeln!(
            record,
            "Designed gains (Riccati, from the tuned Q and R): k_th {:.6}, k_thd {:.6}, k_thdd {:.6}, k_eps {:.6}.",
            g.k[0], g.k[1], g.k[2], g.k[3]
        );
    }
    let _ = writeln!(
        record,
        "On a range bound: {}.",
        if on_bound.is_empty() { "none".to_string() } else { on_bound.join(", ") }
    );
    let _ = writeln!(record, "Run it: `fmu-build run --controller-params {}`.", out.join("best.json").display());
    print!("{record}");
    let mut tune_md = fs::read_to_string(out.join("tune.md")).unwrap_or_default();
    tune_md.push_str(&record);
    write(&out.join("tune.md"), &tune_md)?;
    println!("wrote {}/{{history.csv, history.png, tune.md, best.json}}", out.display());
    if compare {
        let mut opts = base.clone();
        opts.scenarios = ScenarioId::ALL.to_vec();
        opts.controllers = vec![Controller::Lqi, Controller::LqRvi];
        opts.duration = crate::run::DURATION;
        let tuned = cost::lqrvi_values(base.preset.kt(), &best.params);
        let names: Vec<String> = NAMES.iter().map(|n| n.to_string()).collect();
        let qr: Vec<String> = NAMES[..5].iter().map(|n| n.to_string()).collect();
        let mut values = TunedValues { lqrvi: tuned.clone(), searched: names.clone(), ..TunedValues::default() };
        opts.lqrvi_extra.extend(tuned);
        let label = if fair {
            let lqi = cost::Tuning {
                controller: Controller::Lqi,
                space: space::Space { free: space::QR.to_vec(), ..space::Space::article() },
                ..cost::Tuning::article()
            };
            let o = search::search_with(base, limits, &lqi, None)?;
            let b = o.best().ok_or("no LQI trial ran")?;
            println!(
                "LQI tuned by the same search ({} trials): J_e {:.4e} (the tuned LQ-RVI: {:.4e}, {:.1} % lower)",
                o.trials.len(),
                b.cost,
                best.cost,
                100.0 * (1.0 - best.cost / b.cost)
            );
            let tuned = cost::lqrvi_values(base.preset.kt(), &b.params)[..7].to_vec();
            values.lqi = tuned.clone();
            values.lqi_searched = qr;
            opts.lqi_extra.extend(tuned);
            "LQI and LQ-RVI both tuned (same search, same budget, same cost)".to_string()
        } else {
            "the tuned LQ-RVI against the preset's LQI (not tuned: use --fair to tune it too)".to_string()
        };
        let from = crate::run::config::TunedFrom {
            path: out.join("best.json").display().to_string(),
            by: "tune",
            tuned_on: tuned_on(base, cost::Trial::A),
            lqi_tuned: fair,
            searched: names,
        };
        opts.overrides.extend(values.overrides(&from));
        opts.tuned = Some(from);
        println!("\nA-F (60 s each), the LQI column and the LQ-RVI column: {label}\n");
        write(&out.join("compare.md"), &format!("Columns: {label}.\n"))?;
        crate::run::suite::run_suite(&opts, &crate::run::suite::SuiteOptions::quiet(), &out.join("compare"))?
            .into_result()?;
    }
    Ok(())
}

/// The nominal Ka, alpha_max, delta_max: given, else the controller's defaults (SPEC.md's
/// tuned values 8.18, 36.8, 25.6).
pub fn nominal(given: [Option<f64>; 3]) -> [f64; 3] {
    let law = LqRviController::default().params.law;
    let d = [law.ka, law.alpha_max, law.delta_max];
    [0, 1, 2].map(|i| given[i].unwrap_or(d[i]))
}

/// Table 3: runs, prints and writes sensitivity.md and sensitivity.json under `out`.
pub fn sensitivity(base: &RunOptions, nominal: [f64; 3], out: &Path) -> Result<(), String> {
    fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let header = format!("preset {}, {:?}", base.preset.name(), base.rvi_form);
    let grid = sensitivity::run(base, nominal)?;
    let text = sensitivity::table(&grid, nominal, &header);
    print!("{text}");
    write(&out.join("sensitivity.md"), &text)?;
    write(&out.join("sensitivity.json"), &format!("{:#}\n", sensitivity::json(&grid, nominal)))?;
    println!("wrote {}/{{sensitivity.md, sensitivity.json}}", out.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_warning_names_a_switched_off_modulator_only() {
        let mut p = START;
        assert!(modulator_off_warning(&p).is_none());
        p[6] = 0.0;
        let w = modulator_off_warning(&p).expect("a warning");
        assert!(w.contains("switched the modulator off") && w.contains("alpha_max = 0.0000"), "{w}");
        p[5] = 0.0;
        assert!(modulator_off_warning(&p).is_some_and(|w| w.contains("Ka = 0")));
    }
}
