//! fmi2GetXxx and fmi2SetXxx (FMI 2.0 section 2.1.7).

use super::*;
use crate::fmi2::lifecycle::Call;
use crate::fmu::access::check_real_set;
use crate::fmu::model::FmuModel;
use crate::fmu::variables::{Access, Phase, Variable};

macro_rules! getter {
    ($fn_name:ident, $call:expr, $t:ty, $what:literal, $pat:pat => $conv:expr, fast: $fast:expr) => {
        /// The fmi2GetXxx of this type.
        ///
        /// # Safety
        /// See `with_instance`; the arrays must hold `nvr` elements.
        pub unsafe fn $fn_name<M: FmuModel>(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: *mut $t,
        ) -> Fmi2Status {
            // SAFETY: `c` and the pointer arguments meet this function's # Safety contract, which is
            // with_instance's: the handle is checked there before use, the arrays hold nvr elements.
            unsafe {
                with_instance::<M>(c, $call, |inst| {
                    if nvr == 0 {
                        return Ok(Fmi2Status::Ok);
                    }
                    let (vrs, out) = arrays_mut(vr, value, nvr)?;
                    // The per-step path first; what it does not know, the declaration explains.
                    let fast: fn(&Instance<M>, &[Fmi2ValueReference], &mut [$t]) -> bool = $fast;
                    if fast(inst, vrs, out) {
                        return Ok(Fmi2Status::Ok);
                    }
                    // What the per-step path did not know, out of line.
                    #[cold]
                    #[inline(never)]
                    fn full<M: FmuModel>(inst: &Instance<M>, vrs: &[Fmi2ValueReference], out: &mut [$t]) -> CallResult {
                        for (slot, &r) in out.iter_mut().zip(vrs) {
                            let v = lookup::<M>(r)?;
                            *slot = match &v.access {
                                $pat => $conv(&inst.run.model),
                                _ => return Err(wrong_type(v, r, $what)),
                            };
                        }
                        Ok(Fmi2Status::Ok)
                    }
                    full(inst, vrs, out)
                })
            }
        }
    };
}

getter!(get_real, Call::GetReal, f64, "Real", Access::Real { get, .. } => get,
    fast: |inst, vrs, out| inst.run.reals.get_all(&inst.run.model, vrs, out));
getter!(get_integer, Call::GetInteger, Fmi2Integer, "Integer or Enumeration",
    Access::Integer { get, .. } | Access::Enumeration { get, .. } => get, fast: |_, _, _| false);
getter!(get_boolean, Call::GetBoolean, Fmi2Boolean, "Boolean",
    Access::Boolean { get, .. } => |m| if get(m) { FMI2_TRUE } else { FMI2_FALSE }, fast: |_, _, _| false);

/// fmi2GetString: the strings stay valid until the next call on this instance.
///
/// # Safety
/// See `with_instance`; the arrays must hold `nvr` elements.
pub unsafe fn get_string<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2String,
) -> Fmi2Status {
    // SAFETY: `c` and the pointer arguments meet this function's # Safety contract, which is
    // with_instance's: the handle is checked there before use, the arrays hold nvr elements.
    unsafe {
        with_instance::<M>(c, Call::GetString, |inst| {
            if nvr == 0 {
                return Ok(Fmi2Status::Ok);
            }
            let (vrs, out) = arrays_mut(vr, value, nvr)?;
            inst.run.strings.clear();
            for &r in vrs {
                let v = lookup::<M>(r)?;
                let Access::Str { get, .. } = &v.access else {
                    return Err(wrong_type(v, r, "String"));
                };
                inst.run.strings.push(crate::fmu::logging::to_cstring(&get(&inst.run.model)));
            }
            for (slot, s) in out.iter_mut().zip(&inst.run.strings) {
                *slot = s.as_ptr();
            }
            Ok(Fmi2Status::Ok)
        })
    }
}

/// The two passes of every fmi2SetXxx: `validate` checks each value (type, settable in this
/// state, range) and `apply` writes them only once all are accepted, so a refused call loses
/// nothing and changes nothing (fmi2Error, or fmi2Discard for a value outside [min, max]);
/// no allocation on the per-step path.
///
/// # Safety
/// See `with_instance`; the arrays must hold `nvr` elements.
// Inlined into each fmi2SetXxx, so that its `call` is a constant there (the state mask folds).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
unsafe fn set_values<M: FmuModel, T: Copy>(
    c: Fmi2Component,
    call: Call,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const T,
    fast: impl Fn(&mut Instance<M>, &[Fmi2ValueReference], &[T]) -> bool,
    validate: impl Fn(&mut M, &'static Variable<M>, Fmi2ValueReference, T, LifeState, Phase) -> Result<(), Refusal>,
    apply: impl Fn(&mut M, &'static Variable<M>, T),
) -> Fmi2Status {
    // SAFETY: `c` and the pointer arguments meet this function's # Safety contract, which is
    // with_instance's: the handle is checked there before use, the arrays hold nvr elements.
    unsafe {
        with_instance::<M>(c, call, |inst| {
            if nvr == 0 {
                return Ok(Fmi2Status::Ok);
            }
            let (vrs, vals) = arrays(vr, value, nvr)?;
            // The per-step path: all accepted and set, or nothing done and the full checks
            // below find the refusal.
            if fast(inst, vrs, vals) {
                return Ok(Fmi2Status::Ok);
            }
            set_checked(inst, call, vrs, vals, validate, apply)
        })
    }
}

/// The full checks of a set that the per-step path did not accept, with the refusal's message
/// (out of line, so that the per-step path carries none of it).
#[cold]
#[inline(never)]
fn set_checked<M: FmuModel, T: Copy>(
    inst: &mut Instance<M>,
    call: Call,
    vrs: &[Fmi2ValueReference],
    vals: &[T],
    validate: impl Fn(&mut M, &'static Variable<M>, Fmi2ValueReference, T, LifeState, Phase) -> Result<(), Refusal>,
    apply: impl Fn(&mut M, &'static Variable<M>, T),
) -> CallResult {
    let (state, phase) = (inst.state, inst.state.phase());
    for (&r, &x) in vrs.iter().zip(vals) {
        let v = lookup::<M>(r)?;
        match validate(&mut inst.run.model, v, r, x, state, phase) {
            Ok(()) => {}
            Err(Refusal::Error(reason)) => return Err(reason),
            Err(Refusal::Discard(reason)) => {
                inst.logger.log(Fmi2Status::Discard, &format!("{}: {reason}", call.name()));
                return Ok(Fmi2Status::Discard);
            }
        }
    }
    // Every reference resolved in the first pass.
    for (&r, &x) in vrs.iter().zip(vals) {
        if let Some(v) = M::variables().get(r as usize) {
            apply(&mut inst.run.model, v, x);
        }
    }
    Ok(Fmi2Status::Ok)
}

/// fmi2SetReal: plain fields that the declaration lets a master set now are copied in on the
/// per-step path, which calls no model code (nothing in it can panic, so it runs outside
/// `catch_unwind`); anything else, and every refusal, takes the full path.
///
/// # Safety
/// See `with_instance`; the arrays must hold `nvr` elements.
// Inlined into the C function (whose body is then this leaf, with no stack frame).
#[inline(always)]
pub unsafe fn set_real<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const f64,
) -> Fmi2Status {
    // SAFETY: the handle is checked by `admitted` before use; non-null arrays hold nvr
    // elements (this function's contract).
    unsafe {
        if let Some(inst) = crate::fmu::boundary::admitted::<Instance<M>>(c.cast(), Call::SetReal) {
            if inst.run.set_fields_from_c(vr, nvr, value, inst.state.phase()) {
                return Fmi2Status::Ok;
            }
        }
        set_real_checked::<M>(c, vr, nvr, value)
    }
}

/// fmi2SetReal's full path: the boundary's checks, with their messages, and the accessors.
///
/// # Safety
/// As `set_real`.
#[inline(never)]
unsafe fn set_real_checked<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const f64,
) -> Fmi2Status {
    let validate = |m: &mut M, v: &'static Variable<M>, r, x: f64, state: LifeState, phase| {
        check_real_set(m, v, r, x, phase, &state, "Real")
    };
    let apply = |m: &mut M, v: &'static Variable<M>, x| {
        if let Access::Real { set: Some(set), .. } = &v.access {
            set(m, x);
        }
    };
    let fast = |inst: &mut Instance<M>, vrs: &[Fmi2ValueReference], vals: &[f64]| {
        inst.run.reals.set_if_accepted(&mut inst.run.model, vrs, vals, inst.state.phase())
    };
    // SAFETY: the caller's contract (see # Safety) is the one set_values requires.
    unsafe { set_values(c, Call::SetReal, vr, nvr, value, fast, validate, apply) }
}

/// fmi2SetInteger (also Enumerations, whose value must be a declared item).
///
/// # Safety
/// See `with_instance`; the arrays must hold `nvr` elements.
pub unsafe fn set_integer<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Integer,
) -> Fmi2Status {
    let validate = |_: &mut M, v: &'static Variable<M>, r, x: Fmi2Integer, state, _| {
        crate::fmu::access::check_integer(v, r, i64::from(x))?;
        Ok(check_settable(v, r, state)?)
    };
    let apply = |m: &mut M, v: &'static Variable<M>, x| match &v.access {
        Access::Integer { set: Some(set), .. } | Access::Enumeration { set: Some(set), .. } => set(m, x),
        _ => {}
    };
    // SAFETY: the caller's contract (see # Safety) is the one set_values requires.
    unsafe { set_values(c, Call::SetInteger, vr, nvr, value, |_, _, _| false, validate, apply) }
}

/// fmi2SetBoolean.
///
/// # Safety
/// See `with_instance`; the arrays must hold `nvr` elements.
pub unsafe fn set_boolean<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    let validate = |_: &mut M, v: &'static Variable<M>, r, _: Fmi2Boolean, state, _| {
        if !matches!(v.access, Access::Boolean { .. }) {
            return Err(wrong_type(v, r, "Boolean").into());
        }
        Ok(check_settable(v, r, state)?)
    };
    let apply = |m: &mut M, v: &'static Variable<M>, x: Fmi2Boolean| {
        if let Access::Boolean { set: Some(set), .. } = &v.access {
            set(m, x != 0);
        }
    };
    // SAFETY: the caller's contract (see # Safety) is the one set_values requires.
    unsafe { set_values(c, Call::SetBoolean, vr, nvr, value, |_, _, _| false, validate, apply) }
}

/// fmi2SetString.
///
/// # Safety
/// See `with_instance`; the arrays must hold `nvr` elements.
pub unsafe fn set_string<M: FmuModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    let validate = |_: &mut M, v: &'static Variable<M>, r, p: Fmi2String, state, _| {
        if !matches!(v.access, Access::Str { .. }) {
            return Err(wrong_type(v, r, "String").into());
        }
        check_settable(v, r, state)?;
        // SAFETY: the master passes C strings (null is refused here).
        unsafe { c_str(p) }
            .map(|_| ())
            .ok_or_else(|| format!("value for '{}' (vr {r}) is null or not UTF-8", v.name).into())
    };
    let apply = |m: &mut M, v: &'static Variable<M>, p: Fmi2String| {
        // SAFETY: as validated above, in this same call.
        if let (Access::Str { set: Some(set), .. }, Some(s)) = (&v.access, unsafe { c_str(p) }) {
            set(m, s);
        }
    };
    // SAFETY: the caller's contract (see # Safety) is the one set_values requires.
    unsafe { set_values(c, Call::SetString, vr, nvr, value, |_, _, _| false, validate, apply) }
}
