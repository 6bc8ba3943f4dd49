//! fmi3GetXxx and fmi3SetXxx (FMI 3.0 section 2.2.7): Real variables are Float64, Integer
//! ones Int32, Enumerations go through Int64 (section 2.4.7.6), plus Boolean and String.
//! Every variable is a scalar, so nValues must equal nValueReferences.

use super::*;
use crate::fmi3::model_description::{event_indicator_vr, time_vr};
use crate::fmu::access::check_real_set;
use crate::fmu::access::{check_integer, check_settable, lookup, wrong_type, Refusal};
use crate::fmu::c_args::c_str;
use crate::fmu::logging::to_cstring;
use crate::fmu::variables::{Access, Variable};

/// Checks the counts and views the arrays.
///
/// # Safety
/// Non-null pointers hold their counts.
unsafe fn counted_input<'a, T>(
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
) -> Result<(&'a [Fmi3ValueReference], &'a [T]), String> {
    if n_values != nvr {
        return Err(format!("nValues = {n_values}, but {nvr} scalar variables were named"));
    }
    // SAFETY: the caller's contract.
    unsafe { Ok((input(vr, nvr, "valueReferences")?, input(values, nvr, "values")?)) }
}

/// The getter's output array, as `counted_input`.
///
/// # Safety
/// Non-null pointers hold their counts, the values writable.
unsafe fn counted_output<'a, T>(
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut T,
    n_values: usize,
) -> Result<(&'a [Fmi3ValueReference], &'a mut [T]), String> {
    if n_values != nvr {
        return Err(format!("nValues = {n_values}, but {nvr} scalar variables were named"));
    }
    // SAFETY: the caller's contract.
    unsafe { Ok((input(vr, nvr, "valueReferences")?, output(values, nvr, "values")?)) }
}

/// fmi3GetFloat64: the model's Real variables, `time`, and the event indicators.
///
/// # Safety
/// See `with_instance`; the arrays hold their counts.
pub unsafe fn get_float64<M: FmuModel>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut f64,
    n_values: usize,
) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance; the arrays by counted_output.
    unsafe {
        with_instance::<M>(c, Call::GetFloat64, |inst| {
            let (vrs, out) = counted_output(vr, nvr, values, n_values)?;
            // The per-step path: the model's Reals; time and the indicators below.
            if inst.run.reals.get_all(&inst.run.model, vrs, out) {
                return Ok(Fmi3Status::Ok);
            }
            let nz = M::capabilities().number_of_event_indicators();
            // The indicators, computed once if any is asked for, into a scratch.
            let mut scratch = crate::fmu::scratch::Scratch::new();
            let mut z: &mut [f64] = &mut [];
            for (slot, &r) in out.iter_mut().zip(vrs) {
                *slot = if r == time_vr::<M>() {
                    inst.run.time
                } else if nz > 0 && r >= event_indicator_vr::<M>(0) && r <= event_indicator_vr::<M>(nz - 1) {
                    if z.is_empty() {
                        z = scratch.slice(nz);
                        (M::capabilities().exchange()?.get_event_indicators)(&inst.run.model, z);
                    }
                    z[(r - event_indicator_vr::<M>(0)) as usize]
                } else {
                    let v = lookup::<M>(r)?;
                    match &v.access {
                        Access::Real { get, .. } => get(&inst.run.model),
                        _ => return Err(wrong_type(v, r, "Float64")),
                    }
                };
            }
            Ok(Fmi3Status::Ok)
        })
    }
}

macro_rules! getter {
    ($fn_name:ident, $call:expr, $t:ty, $what:literal, $pat:pat => $conv:expr) => {
        /// The fmi3GetXxx of this type.
        ///
        /// # Safety
        /// See `with_instance`; the arrays hold their counts.
        pub unsafe fn $fn_name<M: FmuModel>(
            c: Fmi3Instance,
            vr: *const Fmi3ValueReference,
            nvr: usize,
            values: *mut $t,
            n_values: usize,
        ) -> Fmi3Status {
            // SAFETY: the handle is checked by with_instance; the arrays by counted_output.
            unsafe {
                with_instance::<M>(c, $call, |inst| {
                    let (vrs, out) = counted_output(vr, nvr, values, n_values)?;
                    for (slot, &r) in out.iter_mut().zip(vrs) {
                        let v = lookup::<M>(r)?;
                        *slot = match &v.access {
                            $pat => $conv(&inst.run.model),
                            _ => return Err(wrong_type(v, r, $what)),
                        };
                    }
                    Ok(Fmi3Status::Ok)
                })
            }
        }
    };
}

getter!(get_int32, Call::GetInt32, i32, "Int32", Access::Integer { get, .. } => get);
getter!(get_int64, Call::GetInt64, i64, "Int64 (an Enumeration)",
    Access::Enumeration { get, .. } => |m| i64::from(get(m)));
getter!(get_boolean, Call::GetBoolean, Fmi3Boolean, "Boolean",
    Access::Boolean { get, .. } => |m| if get(m) { FMI3_TRUE } else { FMI3_FALSE });

/// A getter or setter of a type no variable of these FMUs has (Float32, the small and
/// unsigned integers, Binary, Clock): any value reference is the wrong type, none is OK.
///
/// # Safety
/// See `with_instance`; the value references hold `nvr` elements.
pub unsafe fn none_of_type<M: FmuModel>(
    c: Fmi3Instance,
    call: Call,
    vr: *const Fmi3ValueReference,
    nvr: usize,
) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance; the array by input.
    unsafe {
        with_instance::<M>(c, call, |_| {
            if let Some(&r) = input(vr, nvr, "valueReferences")?.first() {
                let what = &call.name()[7..];
                return Err(match lookup::<M>(r) {
                    Ok(v) => wrong_type(v, r, what),
                    Err(e) => e,
                });
            }
            Ok(Fmi3Status::Ok)
        })
    }
}

/// fmi3GetString: the strings stay valid until the next call on this instance.
///
/// # Safety
/// See `with_instance`; the arrays hold their counts.
pub unsafe fn get_string<M: FmuModel>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *mut Fmi3String,
    n_values: usize,
) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance; the arrays by counted_output.
    unsafe {
        with_instance::<M>(c, Call::GetString, |inst| {
            let (vrs, out) = counted_output(vr, nvr, values, n_values)?;
            inst.run.strings.clear();
            for &r in vrs {
                let v = lookup::<M>(r)?;
                let Access::Str { get, .. } = &v.access else {
                    return Err(wrong_type(v, r, "String"));
                };
                inst.run.strings.push(to_cstring(&get(&inst.run.model)));
            }
            for (slot, s) in out.iter_mut().zip(&inst.run.strings) {
                *slot = s.as_ptr();
            }
            Ok(Fmi3Status::Ok)
        })
    }
}

/// The variable of a value reference for a setter: `time` and the event indicators are the
/// FMU's own (section 2.4.7.4: the independent variable is never set).
fn settable_lookup<M: FmuModel>(r: Fmi3ValueReference) -> Result<&'static Variable<M>, String> {
    if r == time_vr::<M>() {
        return Err(format!("value reference {r} is 'time', the independent variable: set it with fmi3SetTime"));
    }
    if r > time_vr::<M>() && (r - time_vr::<M>()) as usize <= M::capabilities().number_of_event_indicators() {
        return Err(format!("value reference {r} is an event indicator, which the FMU computes"));
    }
    lookup::<M>(r)
}

/// The two passes of every fmi3SetXxx: `validate` checks each value (type, settable in this
/// state, range) and `apply` writes them only once all are accepted, so a refused call
/// changes nothing (fmi3Error, or fmi3Discard for a value outside [min, max]).
///
/// # Safety
/// See `with_instance`; the arrays hold their counts.
#[allow(clippy::too_many_arguments)]
// Inlined into each fmi3SetXxx, so that its `call` is a constant there (the state mask folds).
#[inline(always)]
unsafe fn set_values<M: FmuModel, T: Copy>(
    c: Fmi3Instance,
    call: Call,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
    fast: impl Fn(&mut Instance<M>, &[Fmi3ValueReference], &[T]) -> bool,
    validate: impl Fn(&mut Instance<M>, &'static Variable<M>, Fmi3ValueReference, T) -> Result<(), Refusal>,
    apply: impl Fn(&mut M, &'static Variable<M>, T),
) -> Fmi3Status {
    // SAFETY: the handle is checked by with_instance; the arrays by counted_input.
    unsafe {
        with_instance::<M>(c, call, |inst| {
            let (vrs, vals) = counted_input(vr, nvr, values, n_values)?;
            // The per-step path: all accepted and set, or nothing done and the full checks
            // below find the refusal.
            if fast(inst, vrs, vals) {
                return Ok(Fmi3Status::Ok);
            }
            for (&r, &x) in vrs.iter().zip(vals) {
                let v = settable_lookup::<M>(r)?;
                match validate(inst, v, r, x) {
                    Ok(()) => {}
                    Err(Refusal::Error(reason)) => return Err(reason),
                    Err(Refusal::Discard(reason)) => {
                        inst.logger.log(Fmi3Status::Discard, &format!("{}: {reason}", call.name()));
                        return Ok(Fmi3Status::Discard);
                    }
                }
            }
            for (&r, &x) in vrs.iter().zip(vals) {
                if let Ok(v) = lookup::<M>(r) {
                    apply(&mut inst.run.model, v, x);
                }
            }
            Ok(Fmi3Status::Ok)
        })
    }
}

fn settable<M>(inst: &Instance<M>, v: &Variable<M>, r: Fmi3ValueReference) -> Result<(), String>
where
    M: FmuModel,
{
    check_settable(v, r, inst.state.phase(), &inst.state)
}

/// fmi3SetFloat64: plain fields that the declaration lets a master set now are copied in on
/// the per-step path, which calls no model code (nothing in it can panic, so it runs outside
/// `catch_unwind`); anything else, and every refusal, takes the full path.
///
/// # Safety
/// See `with_instance`; the arrays hold their counts.
// Inlined into the C function (whose body is then this leaf, with no stack frame).
#[inline(always)]
pub unsafe fn set_float64<M: FmuModel>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const f64,
    n_values: usize,
) -> Fmi3Status {
    // SAFETY: the handle is checked by `admitted` before use; non-null arrays hold their
    // counts (this function's contract).
    unsafe {
        if let Some(inst) = crate::fmu::boundary::admitted::<Instance<M>>(c.cast(), Call::SetFloat64) {
            // Every variable is a scalar: one value per reference, else the full path explains.
            if n_values == nvr && inst.run.set_fields_from_c(vr, nvr, values, inst.state.phase()) {
                return Fmi3Status::Ok;
            }
        }
        set_float64_checked::<M>(c, vr, nvr, values, n_values)
    }
}

/// fmi3SetFloat64's full path: the boundary's checks, with their messages, and the accessors.
///
/// # Safety
/// As `set_float64`.
#[inline(never)]
unsafe fn set_float64_checked<M: FmuModel>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const f64,
    n_values: usize,
) -> Fmi3Status {
    let validate = |inst: &mut Instance<M>, v: &'static Variable<M>, r, x: f64| {
        let (phase, state) = (inst.state.phase(), inst.state);
        check_real_set(&mut inst.run.model, v, r, x, phase, &state, "Float64")
    };
    let apply = |m: &mut M, v: &'static Variable<M>, x| {
        if let Access::Real { set: Some(set), .. } = &v.access {
            set(m, x);
        }
    };
    let fast = |inst: &mut Instance<M>, vrs: &[Fmi3ValueReference], vals: &[f64]| {
        inst.run.reals.set_if_accepted(&mut inst.run.model, vrs, vals, inst.state.phase())
    };
    // SAFETY: the caller's contract is set_values'.
    unsafe { set_values(c, Call::SetFloat64, vr, nvr, values, n_values, fast, validate, apply) }
}

/// fmi3SetInt32 (Integer variables) and fmi3SetInt64 (Enumerations: a declared item).
///
/// # Safety
/// See `with_instance`; the arrays hold their counts.
unsafe fn set_integers<M: FmuModel, T: Copy + Into<i64>>(
    c: Fmi3Instance,
    call: Call,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
    enumeration: bool,
) -> Fmi3Status {
    let validate = |inst: &mut Instance<M>, v: &'static Variable<M>, r, x: T| {
        let is_enum = matches!(v.access, Access::Enumeration { .. });
        if is_enum != enumeration || !matches!(v.access, Access::Integer { .. } | Access::Enumeration { .. }) {
            return Err(wrong_type(v, r, &call.name()[7..]).into());
        }
        check_integer(v, r, x.into())?;
        Ok(settable(inst, v, r)?)
    };
    let apply = |m: &mut M, v: &'static Variable<M>, x: T| match &v.access {
        Access::Integer { set: Some(set), .. } | Access::Enumeration { set: Some(set), .. } => set(m, x.into() as i32),
        _ => {}
    };
    // SAFETY: the caller's contract is set_values'.
    unsafe { set_values(c, call, vr, nvr, values, n_values, |_, _, _| false, validate, apply) }
}

/// fmi3SetInt32.
///
/// # Safety
/// See `with_instance`; the arrays hold their counts.
pub unsafe fn set_int32<M: FmuModel>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const i32,
    n_values: usize,
) -> Fmi3Status {
    // SAFETY: forwarded contract.
    unsafe { set_integers::<M, i32>(c, Call::SetInt32, vr, nvr, values, n_values, false) }
}

/// fmi3SetInt64 (Enumerations).
///
/// # Safety
/// See `with_instance`; the arrays hold their counts.
pub unsafe fn set_int64<M: FmuModel>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const i64,
    n_values: usize,
) -> Fmi3Status {
    // SAFETY: forwarded contract.
    unsafe { set_integers::<M, i64>(c, Call::SetInt64, vr, nvr, values, n_values, true) }
}

/// fmi3SetBoolean: any nonzero byte is true.
///
/// # Safety
/// See `with_instance`; the arrays hold their counts.
pub unsafe fn set_boolean<M: FmuModel>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const Fmi3Boolean,
    n_values: usize,
) -> Fmi3Status {
    let validate = |inst: &mut Instance<M>, v: &'static Variable<M>, r, _: Fmi3Boolean| {
        if !matches!(v.access, Access::Boolean { .. }) {
            return Err(wrong_type(v, r, "Boolean").into());
        }
        Ok(settable(inst, v, r)?)
    };
    let apply = |m: &mut M, v: &'static Variable<M>, x: Fmi3Boolean| {
        if let Access::Boolean { set: Some(set), .. } = &v.access {
            set(m, x != 0);
        }
    };
    // SAFETY: the caller's contract is set_values'.
    unsafe { set_values(c, Call::SetBoolean, vr, nvr, values, n_values, |_, _, _| false, validate, apply) }
}

/// fmi3SetString: the strings are copied.
///
/// # Safety
/// See `with_instance`; the arrays hold their counts.
pub unsafe fn set_string<M: FmuModel>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    values: *const Fmi3String,
    n_values: usize,
) -> Fmi3Status {
    let validate = |inst: &mut Instance<M>, v: &'static Variable<M>, r, p: Fmi3String| {
        if !matches!(v.access, Access::Str { .. }) {
            return Err(wrong_type(v, r, "String").into());
        }
        settable(inst, v, r)?;
        // SAFETY: the master passes C strings (null is refused here).
        unsafe { c_str(p) }
            .map(|_| ())
            .ok_or_else(|| format!("value for '{}' (vr {r}) is null or not UTF-8", v.name).into())
    };
    let apply = |m: &mut M, v: &'static Variable<M>, p: Fmi3String| {
        // SAFETY: as validated above, in this same call.
        if let (Access::Str { set: Some(set), .. }, Some(s)) = (&v.access, unsafe { c_str(p) }) {
            set(m, s);
        }
    };
    // SAFETY: the caller's contract is set_values'.
    unsafe { set_values(c, Call::SetString, vr, nvr, values, n_values, |_, _, _| false, validate, apply) }
}
