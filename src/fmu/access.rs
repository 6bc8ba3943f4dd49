//! The checks every setter and getter makes, whatever the standard: the value reference, the
//! type, whether the variable may be set now, its range and an enumeration's items; and the
//! directional derivative from the model's partials. Each front end maps a refusal to its
//! status and log.

use super::model::FmuModel;
use super::variables::{Access, Causality, Phase, Variable};

/// Why a value was refused: most reasons are errors; a value outside the variable's
/// [min, max] is a discard (FMI 2.0 section 2.2.7, FMI 3.0 section 2.4.7.5: the instance is
/// fine, only this value is not taken).
pub enum Refusal {
    /// Logged under logStatusError, Error status.
    Error(String),
    /// Logged under logStatusDiscard, Discard status.
    Discard(String),
}

impl From<String> for Refusal {
    fn from(reason: String) -> Self {
        Refusal::Error(reason)
    }
}

/// The variable behind a value reference (its position in the declaration).
#[inline]
pub fn lookup<M: FmuModel>(vr: u32) -> Result<&'static Variable<M>, String> {
    M::variables().get(vr as usize).ok_or_else(|| unknown_reference::<M>(vr))
}

/// The message for a value reference the model does not declare (the slow path).
#[cold]
#[inline(never)]
fn unknown_reference<M: FmuModel>(vr: u32) -> String {
    format!(
        "unknown value reference {vr} ({} declares 0..{})",
        M::info().identifier,
        M::variables().len().saturating_sub(1)
    )
}

/// The message for a value reference of another type than the call's.
pub fn wrong_type<M>(v: &Variable<M>, vr: u32, wanted: &str) -> String {
    format!("value reference {vr} is '{}', a {} variable, not {wanted}", v.name, v.type_tag())
}

/// Whether the variable may be set in `phase` (the state is named in the refusal).
#[inline]
pub fn check_settable<M>(v: &Variable<M>, vr: u32, phase: Phase, state: &dyn std::fmt::Debug) -> Result<(), String> {
    if v.settable_in(phase) {
        Ok(())
    } else {
        Err(not_settable(v, vr, state))
    }
}

/// Why a value cannot be set (the slow path, kept out of the per-step code).
#[cold]
fn not_settable<M>(v: &Variable<M>, vr: u32, state: &dyn std::fmt::Debug) -> String {
    let why = match v.causality {
        Causality::Output | Causality::Local | Causality::CalculatedParameter => {
            format!("is an {}, which the FMU computes", v.causality.as_str())
        }
        Causality::Parameter => {
            format!("is a {} parameter, settable only before fmi2ExitInitializationMode", v.variability.as_str())
        }
        Causality::Input => "is an input".to_string(),
    };
    format!("variable '{}' (vr {vr}) {why} and cannot be set in state {state:?}", v.name)
}

/// A finite value inside the variable's [min, max].
#[inline]
pub fn check_range<M>(v: &Variable<M>, vr: u32, x: f64) -> Result<(), Refusal> {
    if v.in_range(x) {
        Ok(())
    } else {
        Err(out_of_range(v, vr, x))
    }
}

/// Why a value is refused (the slow path, kept out of the per-step code).
#[cold]
fn out_of_range<M>(v: &Variable<M>, vr: u32, x: f64) -> Refusal {
    if !x.is_finite() {
        return Refusal::Error(format!("value {x} for '{}' (vr {vr}) rejected: not finite", v.name));
    }
    Refusal::Discard(format!("value {x} for '{}' (vr {vr}) is outside {} and was not set", v.name, v.range_text()))
}

/// A Real value for `v`: the variable is a Real, settable in `phase` and the value finite and
/// in range. A non-finite input means the master's loop is broken: the model makes its
/// hardware safe at once (RIG.md: NaN -> STOP + Error; a no-op for models).
#[inline]
pub fn check_real_set<M: FmuModel>(
    model: &mut M,
    v: &Variable<M>,
    vr: u32,
    x: f64,
    phase: Phase,
    state: &dyn std::fmt::Debug,
    wanted: &str,
) -> Result<(), Refusal> {
    // The test of every accepted value, inlined into the setters; the refusal (which rule, its
    // message, the emergency stop) is worked out apart.
    if v.in_range(x) && matches!(v.access, Access::Real { .. }) && v.settable_in(phase) {
        return Ok(());
    }
    real_set_refusal(model, v, vr, x, phase, state, wanted)
}

/// Why `check_real_set` refuses a value: the first rule it breaks, in the order type, settable,
/// range (the slow path).
#[cold]
#[inline(never)]
fn real_set_refusal<M: FmuModel>(
    model: &mut M,
    v: &Variable<M>,
    vr: u32,
    x: f64,
    phase: Phase,
    state: &dyn std::fmt::Debug,
    wanted: &str,
) -> Result<(), Refusal> {
    if !matches!(v.access, Access::Real { .. }) {
        return Err(wrong_type(v, vr, wanted).into());
    }
    check_settable(v, vr, phase, state)?;
    check_range(v, vr, x).inspect_err(|_| {
        if !x.is_finite() && v.causality == Causality::Input {
            model.emergency_stop();
        }
    })
}

/// Continuous states a master sets: all finite, else the first one that is not is named and
/// none is set (fmiXSetContinuousStates).
pub fn check_states<M: FmuModel>(x: &[f64]) -> Result<(), String> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(i) => {
            Err(format!("state {} = {} is not finite; nothing set", M::capabilities().continuous_states()[i], x[i]))
        }
        None => Ok(()),
    }
}

/// An integer for an Integer variable (in range) or an Enumeration (a declared item).
pub fn check_integer<M: FmuModel>(v: &Variable<M>, vr: u32, x: i64) -> Result<(), Refusal> {
    match &v.access {
        Access::Integer { .. } => {
            if i32::try_from(x).is_err() {
                return Err(format!("value {x} for '{}' (vr {vr}) does not fit an Int32", v.name).into());
            }
            check_range(v, vr, x as f64)
        }
        Access::Enumeration { type_name, .. } => {
            let ty = M::info().enumeration(type_name);
            let n = ty.map_or(0, |t| t.items.len()) as i64;
            if (1..=n).contains(&x) {
                return Ok(());
            }
            let names: Vec<String> = ty
                .map(|t| t.items.iter().enumerate().map(|(i, it)| format!("{}={}", i + 1, it.name)).collect())
                .unwrap_or_default();
            Err(format!("value {x} for '{}' (vr {vr}) is not an item of {type_name} ({})", v.name, names.join(", "))
                .into())
        }
        _ => Err(wrong_type(v, vr, "Integer or Enumeration").into()),
    }
}

/// dvUnknown = (d unknown / d known) dvKnown at the model's current time, states and inputs,
/// from its exact partials (FMI 2.0 section 2.1.9, FMI 3.0 section 2.2.11); a pair the model
/// does not provide is an error naming it. No side effects, and no allocation (it is a get).
/// Each partial is evaluated once; on an error `out` may be half written, so the callers
/// compute into a scratch buffer and copy it to the master's only on success.
pub fn directional_derivative<M: FmuModel>(
    model: &M,
    unknowns: &[u32],
    knowns: &[u32],
    seed: &[f64],
    out: &mut [f64],
) -> Result<(), String> {
    let partial = partials(seed)?;
    for (slot, &ui) in out.iter_mut().zip(unknowns) {
        let uv = lookup::<M>(ui)?;
        let mut sum = ZERO_SUM;
        for (&ki, s) in knowns.iter().zip(seed) {
            sum += provided(model, partial, (ui, uv), ki)? * s;
        }
        *slot = sum;
    }
    Ok(())
}

/// The adjoint product: sensitivity = seed^T (d unknown / d known), one value per known
/// (FMI 3.0 section 2.2.11, fmi3GetAdjointDerivative); as `directional_derivative`, each
/// partial evaluated once, unknown by unknown (so the first pair refused is the same one).
pub fn adjoint_derivative<M: FmuModel>(
    model: &M,
    unknowns: &[u32],
    knowns: &[u32],
    seed: &[f64],
    out: &mut [f64],
) -> Result<(), String> {
    let partial = partials(seed)?;
    out.fill(ZERO_SUM);
    for (&ui, s) in unknowns.iter().zip(seed) {
        let uv = lookup::<M>(ui)?;
        for (slot, &ki) in out.iter_mut().zip(knowns) {
            *slot += s * provided(model, partial, (ui, uv), ki)?;
        }
    }
    Ok(())
}

/// What an empty `Iterator::sum` of f64 gives (-0.0): each product is summed onto it in the
/// order `sum()` would add them, so the results are the bits a `sum()` gives.
const ZERO_SUM: f64 = -0.0;

/// The model's partial-derivative function, once every seed is finite.
fn partials<M: FmuModel>(seed: &[f64]) -> Result<crate::fmu::model::Partial<M>, String> {
    let partial = M::capabilities()
        .jacobian
        .ok_or_else(|| format!("{} provides no partial derivatives", M::info().identifier))?;
    if let Some(s) = seed.iter().find(|v| !v.is_finite()) {
        return Err(format!("a seed = {s} is not finite"));
    }
    Ok(partial)
}

/// d unknown / d known, or the error naming a pair the model does not provide (the known's
/// value reference looked up first, as the unknown's was, so an unknown one is named as such).
fn provided<M: FmuModel>(
    model: &M,
    partial: crate::fmu::model::Partial<M>,
    (ui, uv): (u32, &Variable<M>),
    ki: u32,
) -> Result<f64, String> {
    let kv = lookup::<M>(ki)?;
    partial(model, ui as usize, ki as usize).ok_or_else(|| {
        format!(
            "d {} / d {} is not provided (unknowns: outputs and state derivatives; knowns: inputs and continuous \
             states)",
            uv.name, kv.name
        )
    })
}
