//! The Real variables laid out for the per-step path (issue 24.7): for each value reference,
//! the range and the phases in which it may be set folded into two bounds and a bit mask, and
//! its accessors, so that a set/step/get cycle's values cost a few instructions each. It is
//! derived from the declaration when an instance is made and decides nothing of its own: a
//! call whose values it does not all accept runs the declaration's full checks
//! (`access::check_real_set`), which give the refusal and its message, so the two can differ
//! only in speed (the test below holds them equal for every model, variable, phase and value).

use super::model::FmuModel;
use super::variables::{Access, F64Field, Phase, Variable};

/// Every phase, in the order of the mask's bits.
const PHASES: [Phase; 6] =
    [Phase::Instantiated, Phase::Initialization, Phase::Step, Phase::Event, Phase::ContinuousTime, Phase::Other];

/// One value reference's entry.
struct RealSlot<M> {
    /// The lowest value accepted: min, at least -f64::MAX, so that the test also refuses -inf
    /// (and NaN, which no comparison accepts).
    lo: f64,
    /// The highest: max, at most f64::MAX.
    hi: f64,
    /// Bit `phase.bit()` set where the declaration lets a master set the value in that phase;
    /// 0 for a variable that is no settable Real.
    settable: u8,
    /// `settable` for a plain field, 0 for a value behind accessors: what
    /// `set_fields_if_accepted` takes.
    settable_field: u8,
    /// The plain field the value is, if it is one: the setters' per-step path copies it in.
    field: Option<F64Field<M>>,
    /// The Real's getter; None for a variable of another type.
    get: Option<fn(&M) -> f64>,
    /// The Real's setter.
    set: Option<fn(&mut M, f64)>,
}

/// The entries of one model, indexed by value reference.
pub struct RealSlots<M> {
    slots: Box<[RealSlot<M>]>,
}

impl<M: FmuModel> RealSlots<M> {
    /// The entries of `M`'s declaration (one allocation, when an instance is made).
    pub fn new() -> Self {
        RealSlots { slots: M::variables().iter().map(slot).collect() }
    }
}

impl<M: FmuModel> Default for RealSlots<M> {
    fn default() -> Self {
        Self::new()
    }
}

fn slot<M>(v: &Variable<M>) -> RealSlot<M> {
    let (get, set, field) = match &v.access {
        Access::Real { get, set } => (Some(*get), *set, v.field),
        _ => (None, None, None),
    };
    let settable =
        if get.is_some() { PHASES.iter().filter(|p| v.settable_in(**p)).fold(0, |mask, p| mask | p.bit()) } else { 0 };
    RealSlot {
        lo: v.lowest().unwrap_or(f64::MIN).max(f64::MIN),
        hi: v.max.unwrap_or(f64::MAX).min(f64::MAX),
        settable,
        settable_field: if field.is_some() { settable } else { 0 },
        field,
        get,
        set,
    }
}

impl<M> RealSlots<M> {
    /// Whether every value may be set in `phase` as the declaration says (a known Real,
    /// settable now, finite and in [min, max]); false sends the call to the full checks.
    #[inline]
    pub fn accept_all(&self, vrs: &[u32], values: &[f64], phase: Phase) -> bool {
        let bit = phase.bit();
        vrs.iter()
            .zip(values)
            .all(|(&r, &x)| self.slots.get(r as usize).is_some_and(|s| s.settable & bit != 0 && x >= s.lo && x <= s.hi))
    }

    /// As `set_if_accepted` for values that are all plain fields, copied in as a C FMU does;
    /// false (nothing changed) for anything else, which then takes the full path. It calls no
    /// model code, so nothing in it can panic: the setters' per-step path, run outside
    /// `catch_unwind` (`boundary::admitted`).
    #[inline]
    pub fn set_fields_if_accepted(&self, model: &mut M, vrs: &[u32], values: &[f64], phase: Phase) -> bool {
        let bit = phase.bit();
        let accepted = vrs.iter().zip(values).all(|(&r, &x)| {
            self.slots.get(r as usize).is_some_and(|s| s.settable_field & bit != 0 && x >= s.lo && x <= s.hi)
        });
        if accepted {
            for (&r, &x) in vrs.iter().zip(values) {
                if let Some(field) = self.slots.get(r as usize).and_then(|s| s.field) {
                    field.write(model, x);
                }
            }
        }
        accepted
    }

    /// Sets the values `accept_all` accepted.
    #[inline]
    pub fn set_all(&self, model: &mut M, vrs: &[u32], values: &[f64]) {
        for (&r, &x) in vrs.iter().zip(values) {
            if let Some(set) = self.slots.get(r as usize).and_then(|s| s.set) {
                set(model, x);
            }
        }
    }

    /// Sets every value if `accept_all` accepts them all (true); else changes nothing (false),
    /// and the caller runs the full checks. The setters' per-step path in both standards.
    #[inline]
    pub fn set_if_accepted(&self, model: &mut M, vrs: &[u32], values: &[f64], phase: Phase) -> bool {
        let accepted = self.accept_all(vrs, values, phase);
        if accepted {
            self.set_all(model, vrs, values);
        }
        accepted
    }

    /// Reads every value into `out`; false (with `out` partly written) when a reference is no
    /// Real of the declaration, which the full path then explains.
    #[inline]
    pub fn get_all(&self, model: &M, vrs: &[u32], out: &mut [f64]) -> bool {
        for (slot, &r) in out.iter_mut().zip(vrs) {
            match self.slots.get(r as usize).and_then(|s| s.get) {
                Some(get) => *slot = get(model),
                None => return false,
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmu::access::check_real_set;

    /// The fast test accepts exactly what the full checks accept.
    fn same_verdicts<M: FmuModel>() {
        let slots = RealSlots::<M>::new();
        let mut model = M::new(&crate::fmu::ModelEnv::default());
        for (vr, v) in M::variables().iter().enumerate() {
            let mut values = vec![0.0, 1.0, -1.0, 1e300, -1e300, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
            for b in [v.min, v.max].into_iter().flatten() {
                values.extend([b, b - 1e-9, b + 1e-9, b.next_up(), b.next_down()]);
            }
            for phase in PHASES {
                for &x in &values {
                    let full = check_real_set(&mut model, v, vr as u32, x, phase, &phase, "Real").is_ok();
                    let fast = slots.accept_all(&[vr as u32], &[x], phase);
                    assert_eq!(fast, full, "{} {} = {x} in {phase:?}", M::info().identifier, v.name);
                }
            }
        }
        let past = M::variables().len() as u32;
        assert!(!slots.accept_all(&[past], &[0.0], Phase::Step));
        assert!(!slots.get_all(&model, &[past], &mut [0.0]));
    }

    /// The fields-only path accepts a value exactly when the general one does and the value
    /// is a plain field, and both write what the accessors then read.
    fn fields_path_agrees<M: FmuModel>() -> usize {
        let slots = RealSlots::<M>::new();
        let mut fields = 0;
        for (vr, v) in M::variables().iter().enumerate() {
            let r = [vr as u32];
            for phase in PHASES {
                for x in [0.25, -3.5, f64::NAN, 1e300] {
                    let mut by_fields = M::new(&crate::fmu::ModelEnv::default());
                    let mut by_accessors = M::new(&crate::fmu::ModelEnv::default());
                    let fast = slots.set_fields_if_accepted(&mut by_fields, &r, &[x], phase);
                    let general = slots.set_if_accepted(&mut by_accessors, &r, &[x], phase);
                    assert_eq!(fast, general && v.field.is_some(), "{} {} in {phase:?}", M::info().identifier, v.name);
                    if fast {
                        let (mut a, mut b) = ([f64::NAN], [f64::NAN]);
                        assert!(slots.get_all(&by_fields, &r, &mut a) && slots.get_all(&by_accessors, &r, &mut b));
                        assert_eq!((a[0], b[0]), (x, x), "{} {}", M::info().identifier, v.name);
                    }
                }
            }
            fields += usize::from(v.field.is_some());
        }
        fields
    }

    /// A field's offset reads and writes what the variable's accessors read and write.
    fn fields_are_the_accessors_places<M: FmuModel>() {
        for v in M::variables() {
            let (Some(field), Access::Real { get, set: Some(set) }) = (v.field, &v.access) else { continue };
            let mut m = M::new(&crate::fmu::ModelEnv::default());
            set(&mut m, 0.125);
            assert_eq!(field.read(&m), 0.125, "{} {}", M::info().identifier, v.name);
            field.write(&mut m, -7.5);
            assert_eq!(get(&m), -7.5, "{} {}", M::info().identifier, v.name);
        }
    }

    struct SameVerdicts(usize);
    impl crate::models::EachModel for SameVerdicts {
        fn visit<M: FmuModel>(&mut self) {
            same_verdicts::<M>();
            fields_are_the_accessors_places::<M>();
            self.0 += fields_path_agrees::<M>();
        }
    }

    #[test]
    fn the_fast_test_accepts_what_the_declaration_accepts() {
        let mut each = SameVerdicts(0);
        crate::models::visit_all(&mut each);
        // The plant's three inputs and the controller's seven among them, at least.
        assert!(each.0 >= 10, "{} plain fields", each.0);
    }
}
