//! The questions on trials that can answer them (issue 36.5): the braking term on references
//! that excite it (smooth moves through the signals' prefilter, of several time constants and
//! amplitudes, the controllers taking the reference's derivatives), and the modulator and the
//! anti-windup on steps small enough not to saturate the actuator. Each design runs with its
//! term and without it (the ablation at the same Q). A step excites no braking: with
//! backward differences its reference rate and acceleration never have opposite signs, so brk
//! is 0 on A to F (the step searches' measures record it). The signal source has steps and
//! its prefilter only: no ramps, no sinusoids.

use serde_json::{json, Value};
use vtol_fmi::scenario::ScenarioId;

use super::search_job::{ablations, law, values, CONTENDERS};
use crate::run::presets::{Controller, PlantModel, RviForm};
use crate::run::run_one;
use crate::tune::archives::shared;
use crate::tune::cost::TRIAL_SECONDS;
use crate::tune::measures::Measures;

/// One reference: a step of `deg` degrees at t = 0, through the prefilter of time constant
/// `tau` s when `tau > 0` (then the controllers take its derivatives as inputs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// Prefilter time constant, s (0: the raw step).
    pub tau: f64,
    /// Amplitude, deg.
    pub deg: f64,
}

impl Reference {
    /// "smooth" or "step".
    pub fn kind(self) -> &'static str {
        if self.tau > 0.0 {
            "smooth"
        } else {
            "step"
        }
    }
}

/// The full study's references (quick: one of each kind).
pub fn references(quick: bool) -> Vec<Reference> {
    if quick {
        return vec![Reference { tau: 0.5, deg: 60.0 }, Reference { tau: 0.0, deg: 10.0 }];
    }
    let mut v: Vec<Reference> =
        [0.25, 0.5, 1.0].iter().flat_map(|&tau| [30.0, 60.0].map(|deg| Reference { tau, deg })).collect();
    v.extend([5.0, 10.0, 20.0].map(|deg| Reference { tau: 0.0, deg }));
    v
}

/// Measures of `p` under `law` on reference `r` (40 s).
fn measure(
    dist: &std::path::Path,
    plant: PlantModel,
    form: RviForm,
    law: Controller,
    p: &[f64; 8],
    r: Reference,
) -> Result<Value, String> {
    let mut b = super::base(dist, plant, form, None);
    b.duration = TRIAL_SECONDS;
    b.signals_extra = vec![("step".into(), r.deg.to_radians()), ("prefilter_tau".into(), r.tau)];
    let extra = if law == Controller::LqRvi { &mut b.lqrvi_extra } else { &mut b.lqi_extra };
    extra.extend(values(b.preset.kt(), law, p));
    if r.tau > 0.0 {
        let inputs = f64::from(vtol_fmi::controller::params::ReferenceDerivative::Inputs.item());
        extra.push(("reference_derivative".into(), inputs));
    }
    let archives = shared(&b)?;
    let u_max = vtol_fmi::controller::params::ControllerParams::default().law.u_max;
    match run_one(&archives, &b, ScenarioId::A, law, |_| {}) {
        Ok(run) => {
            let ka = if law == Controller::LqRvi { p[5] } else { 0.0 };
            Ok(Measures::of(&run.trace, 0.0, ka, u_max).json(&run))
        }
        Err(e) => Ok(json!({"failed": e})),
    }
}

/// The references job of a plant: on each smooth reference the smooth-tuned LQ-RVIs with and
/// without braking; on each step the step-tuned contenders, and every ablation of each.
pub fn run(
    dist: &std::path::Path,
    plant: PlantModel,
    step: &[[f64; 8]],
    smooth: &[[f64; 8]],
    refs: &[Reference],
) -> Result<Value, String> {
    let mut out = Vec::new();
    for &r in refs {
        let designs = if r.tau > 0.0 { smooth } else { step };
        let mut per = serde_json::Map::new();
        for (name, p) in CONTENDERS.iter().zip(designs) {
            let (l, form) = law(name)?;
            if r.tau > 0.0 && l != Controller::LqRvi {
                continue;
            }
            let mut ab = serde_json::Map::new();
            for (a, al, q) in ablations(l, p) {
                if r.tau > 0.0 && a != "braking_off" {
                    continue;
                }
                ab.insert(a.to_string(), measure(dist, plant, form, al, &q, r)?);
            }
            per.insert(
                (*name).to_string(),
                json!({"params": p, "measures": measure(dist, plant, form, l, p, r)?, "ablation": ab}),
            );
        }
        out.push(json!({"kind": r.kind(), "tau_s": r.tau, "deg": r.deg, "designs": per}));
    }
    Ok(json!({"references": out}))
}
