//! One replicate of one contender's search (issue 36.1): the tuning (which parameters, from
//! which given points), the search on its budget, then what the optimum is: its measures on
//! its own trial, its ablations at the same Q (issue 36.2), what lies beyond each bound it sits
//! on (issue 36.3), its designed gains and its margins (issue 36.6).

use indicatif::ProgressBar;
use serde_json::{json, Value};
use vtol_fmi::arm::MotorArm;
use vtol_fmi::controller::riccati::{design, Weights};

use super::margins::{margins, Plant, SensorPath};
use crate::run::presets::{Controller, PlantModel, RviForm};
use crate::run::RunOptions;
use crate::tune::archives::shared;
use crate::tune::cost::{trial_runs, CostKind, Tuning, FAILED};
use crate::tune::measures::Measures;
use crate::tune::search::{search_with, Limits};
use crate::tune::space::{Space, NAMES, Q, RVI, START};

/// The contenders of every comparison, in the report's order: the LQI, the LQI with
/// anti-windup (clamping), and the LQ-RVI under each reading of Eq. 37.
pub const CONTENDERS: [&str; 5] = ["lqi", "lqi_aw", "recursive", "output_modulation", "increment"];

/// The law and reading of a contender.
pub fn law(contender: &str) -> Result<(Controller, RviForm), String> {
    match contender {
        "lqi" => Ok((Controller::Lqi, RviForm::Recursive)),
        "lqi_aw" => Ok((Controller::LqiAw, RviForm::Recursive)),
        f => RviForm::ALL
            .iter()
            .find(|r| r.name() == f)
            .map(|&r| (Controller::LqRvi, r))
            .ok_or_else(|| format!("no contender {f} (the study's: {})", CONTENDERS.join(", "))),
    }
}

/// The start values of a design of `law` with parameters `p`: the Riccati gains on the preset's
/// Kt, and the RVI terms for the LQ-RVI (the LQI-AW's guard is its default, clamping; the run
/// sets `controller` itself).
pub fn values(kt: f64, law: Controller, p: &[f64; 8]) -> Vec<(String, f64)> {
    let mut v = crate::tune::cost::lqrvi_values(kt, p);
    if law != Controller::LqRvi {
        v.truncate(7);
    }
    v
}

/// The search of `contender`: the LQI tunes Q (its RVI terms held at 0, which it ignores); the
/// LQI-AW tunes Q, starting also from the LQI replicate's optimum; the LQ-RVI tunes Q and its
/// three RVI terms on the study's log axes, also evaluating the LQI replicate's optimum with
/// every RVI term off (exactly that LQI, so the LQ-RVI's tuned cost is at most the LQI's) and
/// with each at the middle of its axis (Ka |k_eps| = 1 V s/rad, alpha_max = 10^-0.5,
/// delta_max = 1: the same Q with the terms acting), so that a local search starts there too.
pub fn tuning(contender: &str, cost: CostKind, lqi: Option<[f64; 8]>, hold: f64) -> Result<Tuning, String> {
    let (controller, _) = law(contender)?;
    let mut start = START;
    let free: Vec<usize> = match controller {
        Controller::LqRvi => [Q.as_slice(), RVI.as_slice()].concat(),
        _ => {
            start[5..].copy_from_slice(&[0.0; 3]);
            Q.to_vec()
        }
    };
    let space = Space::study(&free, start);
    let mut given = Vec::new();
    if let Some(mut p) = lqi {
        p[5..].copy_from_slice(&[0.0; 3]);
        given.push(p);
        if controller == Controller::LqRvi {
            let mut on = p;
            for i in RVI {
                on[i] = space.axes[i].value(0.5, &p);
            }
            given.push(on);
        }
    }
    Ok(Tuning { controller, space, cost, start, given, trial: crate::tune::cost::Trial::A, hold })
}

/// The holding voltage of `plant` at `theta` (rad): the voltage whose current's torque holds
/// the arm there at rest, K g(theta) Rm / Kt, plus the dead zone where the plant has one.
pub fn holding_voltage(plant: PlantModel, kt: f64, theta: f64) -> f64 {
    let a = MotorArm::TABLE1;
    match plant {
        PlantModel::Linear => a.k * theta * a.rm / kt,
        PlantModel::RigLike => a.k * theta.sin() * a.rm / kt + crate::run::presets::RIG_LIKE_V_DB,
    }
}

/// The gains the Riccati design gives parameters `p` on the preset's Kt (what the controller
/// computes at its initialisation), with the residual.
pub fn gains(kt: f64, p: &[f64; 8]) -> Option<([f64; 4], f64)> {
    let model = MotorArm { kt, ..MotorArm::TABLE1 };
    design(&model, &Weights { q: [p[0], p[1], p[2], p[3]], r: p[4] }).ok().map(|d| (d.k, d.relative_residual))
}

/// Designed gains as the records write them.
pub fn gains_json(g: Option<([f64; 4], f64)>) -> Value {
    g.map_or(
        Value::Null,
        |(k, res)| json!({"k_th": k[0], "k_thd": k[1], "k_thdd": k[2], "k_eps": k[3], "riccati_residual": res}),
    )
}

/// One run of a design on the tuning's trial: its cost (the tuning's), and its measures.
pub fn evaluate(base: &RunOptions, tuning: &Tuning, law: Controller, p: &[f64; 8]) -> Result<Value, String> {
    let archives = shared(base)?;
    let mut t = tuning.clone();
    t.controller = law;
    let runs = trial_runs(&archives, base, &t, p);
    let Ok(runs) = runs else {
        return Ok(json!({"cost": FAILED, "failed": runs.err()}));
    };
    let r = runs.first().ok_or("a trial without a run")?;
    let u_max = vtol_fmi::controller::params::ControllerParams::default().law.u_max;
    let m = Measures::of(&r.trace, tuning.hold, if law == Controller::LqRvi { p[5] } else { 0.0 }, u_max);
    let cost = tuning.cost.of(r, tuning.hold);
    Ok(json!({"cost": if cost.is_finite() { cost } else { FAILED }, "params": p, "measures": m.json(r)}))
}

/// The ablations of a contender's optimum `p`, at the same Q: name, law, parameters.
pub fn ablations(law: Controller, p: &[f64; 8]) -> Vec<(&'static str, Controller, [f64; 8])> {
    let with = |i: &[usize]| {
        let mut q = *p;
        for &k in i {
            q[k] = 0.0;
        }
        q
    };
    match law {
        Controller::LqRvi => vec![
            ("modulator_off", law, with(&[6])),
            ("braking_off", law, with(&[5])),
            ("rvi_off", law, with(&[5, 6, 7])),
        ],
        Controller::LqiAw => vec![("anti_windup_off", Controller::Lqi, *p)],
        Controller::Lqi => vec![],
    }
}

/// Why an optimum may sit on a range's end where the end is no choice of ours: a state left
/// unweighted (q at 1e-7, nothing to the gains), or an RVI term all but off (beyond the low end
/// of its log axis lies 0, which the ablation measures exactly); None: the optimum may lie
/// beyond the range. Every end but a q's low one has the cost beyond it measured.
fn bound_reason(name: &str, upper: bool) -> Option<&'static str> {
    match (name, upper) {
        (q, false) if q.starts_with("q_") => {
            Some("that state unweighted (a weight is >= 0; 1e-7 is 1e-6 of R's, nothing to the gains)")
        }
        ("Ka" | "alpha_max" | "delta_max", false) => {
            Some("the term all but off (beyond the low end lies 0: the ablation switches it off exactly)")
        }
        _ => None,
    }
}

/// What the replicate's search needs besides the base options.
pub struct Job<'a> {
    /// The contender.
    pub contender: &'a str,
    /// The replicate (its Halton shift).
    pub replicate: u64,
    /// The cost it is tuned for.
    pub cost: CostKind,
    /// The LQI replicate's optimum (for the LQI-AW and the LQ-RVI).
    pub lqi: Option<[f64; 8]>,
    /// The plant model (for the margins' sensor path and the holding voltage).
    pub plant: PlantModel,
    /// The linearisation of the plant at the set point.
    pub linear: &'a Plant,
}

/// The sensor path of the study's loops: one sample of delay from the measurement to the
/// voltage (the Jacobi master: the rig-like plant's transport, the linear plant's floor on
/// its gains), and the rig-like plant's dirty derivatives.
pub fn sensor_path(plant: PlantModel) -> SensorPath {
    SensorPath {
        t: 0.002,
        delay: 1,
        dirty: (plant == PlantModel::RigLike).then_some(crate::run::presets::RIG_LIKE_TAU),
    }
}

/// Runs the replicate and records it.
pub fn run(base: &RunOptions, mut limits: Limits, job: &Job<'_>, bar: &ProgressBar) -> Result<Value, String> {
    let kt = base.preset.kt();
    let hold = holding_voltage(job.plant, kt, 60f64.to_radians());
    let tuning = tuning(job.contender, job.cost, job.lqi, hold)?;
    limits.replicate = Some(job.replicate);
    let o = search_with(base, limits, &tuning, Some(bar))?;
    let best = o.best().ok_or("a search ran no trial")?;
    let p = best.params;
    let law = tuning.controller;
    let params: serde_json::Map<String, Value> =
        NAMES.iter().zip(p).map(|(n, v)| ((*n).to_string(), json!(v))).collect();
    let optimum = evaluate(base, &tuning, law, &p)?;
    let mut ablation = serde_json::Map::new();
    for (name, l, q) in ablations(law, &p) {
        ablation.insert(name.to_string(), evaluate(base, &tuning, l, &q)?);
    }
    let mut hits = Vec::new();
    for (name, upper) in tuning.space.bounds_hit(&p) {
        let reason = bound_reason(name, upper);
        let beyond = if !name.starts_with("q_") || upper {
            let i = NAMES.iter().position(|n| *n == name).unwrap_or(0);
            let mut q = p;
            q[i] = tuning.space.axes[i].beyond(upper, &p);
            let e = evaluate(base, &tuning, law, &q)?;
            json!({"value": q[i], "cost": e["cost"], "lower_than_optimum": e["cost"].as_f64().is_some_and(|c| c < best.cost)})
        } else {
            Value::Null
        };
        hits.push(json!({"parameter": name, "end": if upper { "upper" } else { "lower" }, "reason": reason, "beyond": beyond}));
    }
    let g = gains(kt, &p);
    let m = g.map(|(k, _)| margins(job.linear, &sensor_path(job.plant), k).to_json());
    let given: Vec<Value> =
        o.trials.iter().filter(|t| t.phase == "given").map(|t| json!({"params": t.params, "cost": t.cost})).collect();
    Ok(json!({
        "contender": job.contender,
        "replicate": job.replicate,
        "cost": best.cost,
        "params": params,
        "vector": p,
        "start_cost": o.j0,
        "trials": o.trials.len(),
        "restarts": o.restarts,
        "given": given,
        "bounds_hit": hits,
        "tuned_on": crate::tune::tuned_on(base, tuning.trial),
        "designed_gains": gains_json(g),
        "margins": m,
        "optimum": optimum,
        "ablation": ablation,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ablations_switch_off_one_term_at_the_same_q() {
        let p = [1.0, 2.0, 3.0, 4.0, 0.1, 0.5, 0.2, 7.0];
        let a = ablations(Controller::LqRvi, &p);
        assert_eq!(a[0].2, [1.0, 2.0, 3.0, 4.0, 0.1, 0.5, 0.0, 7.0]);
        assert_eq!(a[1].2, [1.0, 2.0, 3.0, 4.0, 0.1, 0.0, 0.2, 7.0]);
        assert_eq!(a[2].2[5..], [0.0; 3]);
        assert_eq!(ablations(Controller::LqiAw, &p)[0].1, Controller::Lqi);
        assert!(ablations(Controller::Lqi, &p).is_empty());
    }

    #[test]
    fn the_tunings_start_from_the_lqi_replicate() {
        let lqi = [5.0, 6.0, 7.0, 8.0, 0.1, 0.0, 0.0, 0.0];
        let t = tuning("increment", CostKind::Eq40, Some(lqi), 4.0).expect("a tuning");
        assert_eq!(t.given[0], lqi);
        // |k_eps| = sqrt(8 / 0.1): Ka |k_eps| = 1 V s/rad at the axis's middle.
        assert!((t.given[1][5] * (8.0f64 / 0.1).sqrt() - 1.0).abs() < 1e-12 && t.given[1][..5] == lqi[..5]);
        assert_eq!(t.space.free, vec![0, 1, 2, 3, 5, 6, 7]);
        let aw = tuning("lqi_aw", CostKind::Net, Some(lqi), 4.0).expect("a tuning");
        assert_eq!((aw.controller, aw.space.free.len(), aw.hold), (Controller::LqiAw, 4, 4.0));
        assert!(tuning("pid", CostKind::Eq40, None, 0.0).is_err());
        // The linear plant holds 60 deg with K theta Rm / Kt = 4.855 V (SPEC.md: 34.67 V at Table 1's Kt).
        let v = holding_voltage(PlantModel::Linear, 0.029, 60f64.to_radians());
        assert!((v - 34.67).abs() < 0.01, "{v}");
    }
}
