//! The one declaration of a model's variables. Value references (the position in the list),
//! the get/set dispatch and modelDescription.xml are all derived from it.

/// Causality (FMI 2.0 section 2.2.7, FMI 3.0 section 2.4.7.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// A value the user sets before initialisation.
    Parameter,
    /// A value the master sets every step.
    Input,
    /// A value the master reads every step.
    Output,
    /// A value the FMU computes from parameters during initialisation (designed gains).
    CalculatedParameter,
    /// An internal value exposed for diagnostics.
    Local,
}

impl Causality {
    /// The XML attribute value.
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Local => "local",
        }
    }
}

/// Variability (FMI 2.0 section 2.2.7, FMI 3.0 section 2.4.7.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Set before initialisation, then constant.
    Fixed,
    /// May also change between steps.
    Tunable,
    /// Changes only at communication points (integers, booleans, sampled values).
    Discrete,
    /// May change at any time.
    Continuous,
}

impl Variability {
    /// The XML attribute value.
    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// Typed accessors into the model struct.
pub enum Access<M> {
    /// fmi2Real.
    Real {
        /// Reads the value.
        get: fn(&M) -> f64,
        /// Writes the value (None for outputs and locals).
        set: Option<fn(&mut M, f64)>,
    },
    /// fmi2Integer.
    Integer {
        /// Reads the value.
        get: fn(&M) -> i32,
        /// Writes the value.
        set: Option<fn(&mut M, i32)>,
    },
    /// fmi2Boolean.
    Boolean {
        /// Reads the value.
        get: fn(&M) -> bool,
        /// Writes the value.
        set: Option<fn(&mut M, bool)>,
    },
    /// An Enumeration (accessed as fmi2Integer); items are numbered from 1.
    Enumeration {
        /// The declared type in TypeDefinitions.
        type_name: &'static str,
        /// Reads the item number.
        get: fn(&M) -> i32,
        /// Writes the item number (already checked to be a declared item).
        set: Option<fn(&mut M, i32)>,
    },
    /// fmi2String.
    Str {
        /// Reads the value.
        get: fn(&M) -> String,
        /// Writes the value.
        set: Option<fn(&mut M, &str)>,
    },
}

/// Where a Real variable is kept when it is a plain `f64` field of the model: the field's
/// byte offset in `M`. With it, the setters' per-step path (`fmu::real_slots`) copies the
/// value in as a C FMU does, instead of calling the setter through a function pointer (an
/// indirect call per value, whose target changes from one value to the next: 2 ns a cycle
/// for the plant's three inputs, 4 ns for the controller's five, docs/book/src/benchmarks.md).
/// Only `real_var!` makes one, from `offset_of!`.
pub struct F64Field<M> {
    offset: usize,
    model: std::marker::PhantomData<fn(&M)>,
}

impl<M> Clone for F64Field<M> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<M> Copy for F64Field<M> {}

impl<M> F64Field<M> {
    /// The field at `offset` bytes into `M`.
    ///
    /// # Safety
    /// `offset` must be the byte offset of an `f64` field of `M` (as `core::mem::offset_of!`
    /// gives it), the one the variable's accessors read and write.
    pub const unsafe fn at(offset: usize) -> Self {
        F64Field { offset, model: std::marker::PhantomData }
    }

    /// Reads the field.
    #[inline]
    pub fn read(self, model: &M) -> f64 {
        // SAFETY: an aligned f64 inside `*model` (the contract of `at`).
        unsafe { std::ptr::from_ref(model).cast::<u8>().add(self.offset).cast::<f64>().read() }
    }

    /// Writes the field.
    #[inline]
    pub fn write(self, model: &mut M, value: f64) {
        // SAFETY: as in `read`; the pointer comes from the exclusive borrow of the whole model.
        unsafe { std::ptr::from_mut(model).cast::<u8>().add(self.offset).cast::<f64>().write(value) }
    }
}

/// One ScalarVariable.
pub struct Variable<M> {
    /// Name, unique in the model.
    pub name: &'static str,
    /// One-line meaning, shown by tools.
    pub description: &'static str,
    /// Who sets or reads it.
    pub causality: Causality,
    /// When it may change.
    pub variability: Variability,
    /// Typed accessors.
    pub access: Access<M>,
    /// Unit name (Real only), defined in the model's unit list.
    pub unit: Option<&'static str>,
    /// Display unit (Real only).
    pub display_unit: Option<&'static str>,
    /// Lower bound; set values below it are rejected (and `min` itself when `min_exclusive`).
    pub min: Option<f64>,
    /// Whether the lower bound itself is refused (a value that must be > min, such as a mass
    /// or a resistance that is divided by). FMI has no exclusive bound: the XML writes `min`,
    /// the description and the reference say "> min".
    pub min_exclusive: bool,
    /// Upper bound, inclusive.
    pub max: Option<f64>,
    /// For outputs: the inputs it depends on directly at a communication point after
    /// initialisation (direct feedthrough; ModelStructure/Outputs).
    pub depends_on: &'static [&'static str],
    /// For outputs: the inputs it depends on in initialisation mode, when they differ from
    /// `depends_on` (ModelStructure/InitialUnknowns, which then also list every parameter);
    /// `None` writes no `dependencies`, which says "may depend on every known".
    pub initial_depends_on: Option<&'static [&'static str]>,
    /// For an output of a model with continuous states: the states it depends on (knowns of
    /// its row of the Jacobian besides the inputs in `depends_on`).
    pub state_depends_on: &'static [&'static str],
    /// For a state derivative: the continuous state it is the derivative of (the `derivative`
    /// attribute, FMI 2.0 section 2.2.7; ModelStructure/Derivatives).
    pub derivative_of: Option<&'static str>,
    /// For a state derivative: the states and inputs it depends on (its Derivatives entry).
    pub derivative_depends_on: &'static [&'static str],
    /// For a Real that is a plain field of the model: where (`real_var!` sets it).
    pub field: Option<F64Field<M>>,
}

impl<M> Variable<M> {
    const fn new(name: &'static str, access: Access<M>) -> Self {
        Variable {
            name,
            description: "",
            causality: Causality::Local,
            variability: Variability::Continuous,
            access,
            unit: None,
            display_unit: None,
            min: None,
            min_exclusive: false,
            max: None,
            depends_on: &[],
            initial_depends_on: None,
            state_depends_on: &[],
            derivative_of: None,
            derivative_depends_on: &[],
            field: None,
        }
    }

    /// A Real variable.
    pub const fn real(name: &'static str, get: fn(&M) -> f64, set: Option<fn(&mut M, f64)>) -> Self {
        Self::new(name, Access::Real { get, set })
    }

    /// An Integer variable.
    pub const fn integer(name: &'static str, get: fn(&M) -> i32, set: Option<fn(&mut M, i32)>) -> Self {
        Self::new(name, Access::Integer { get, set }).variability(Variability::Discrete)
    }

    /// A Boolean variable.
    pub const fn boolean(name: &'static str, get: fn(&M) -> bool, set: Option<fn(&mut M, bool)>) -> Self {
        Self::new(name, Access::Boolean { get, set }).variability(Variability::Discrete)
    }

    /// An Enumeration variable of a declared type.
    pub const fn enumeration(
        name: &'static str,
        type_name: &'static str,
        get: fn(&M) -> i32,
        set: Option<fn(&mut M, i32)>,
    ) -> Self {
        Self::new(name, Access::Enumeration { type_name, get, set }).variability(Variability::Discrete)
    }

    /// A String variable.
    pub const fn string(name: &'static str, get: fn(&M) -> String, set: Option<fn(&mut M, &str)>) -> Self {
        Self::new(name, Access::Str { get, set }).variability(Variability::Discrete)
    }

    /// A fixed parameter.
    pub const fn parameter(mut self) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Fixed;
        self
    }

    /// An input.
    pub const fn input(mut self) -> Self {
        self.causality = Causality::Input;
        self
    }

    /// An output with the inputs it depends on directly.
    pub const fn output(mut self, depends_on: &'static [&'static str]) -> Self {
        self.causality = Causality::Output;
        self.depends_on = depends_on;
        self
    }

    /// The inputs an output depends on in initialisation mode (FMI 2.0 section 2.2.8:
    /// get after set is allowed there, so a master resolves the initial loop with them).
    pub const fn initial_dependencies(mut self, depends_on: &'static [&'static str]) -> Self {
        self.initial_depends_on = Some(depends_on);
        self
    }

    /// The continuous states an output depends on (Model Exchange's knowns besides inputs).
    pub const fn state_dependencies(mut self, states: &'static [&'static str]) -> Self {
        self.state_depends_on = states;
        self
    }

    /// The derivative of the continuous state `state`, depending on the states and inputs
    /// `depends_on` (the knowns of its row of the Jacobian).
    pub const fn derivative(mut self, state: &'static str, depends_on: &'static [&'static str]) -> Self {
        self.derivative_of = Some(state);
        self.derivative_depends_on = depends_on;
        self
    }

    /// A parameter the FMU calculates at initialisation.
    pub const fn calculated_parameter(mut self) -> Self {
        self.causality = Causality::CalculatedParameter;
        self.variability = Variability::Fixed;
        self
    }

    /// Overrides the variability.
    pub const fn variability(mut self, v: Variability) -> Self {
        self.variability = v;
        self
    }

    /// Sets the description.
    pub const fn describe(mut self, d: &'static str) -> Self {
        self.description = d;
        self
    }

    /// Sets the unit.
    pub const fn unit(mut self, u: &'static str) -> Self {
        self.unit = Some(u);
        self
    }

    /// Sets the unit and its display unit.
    pub const fn unit_display(mut self, u: &'static str, display: &'static str) -> Self {
        self.unit = Some(u);
        self.display_unit = Some(display);
        self
    }

    /// Sets an inclusive lower bound.
    pub const fn min(mut self, v: f64) -> Self {
        self.min = Some(v);
        self
    }

    /// Sets an exclusive lower bound: values must be > `v`.
    pub const fn greater_than(mut self, v: f64) -> Self {
        self.min = Some(v);
        self.min_exclusive = true;
        self
    }

    /// The smallest value accepted, if bounded below (the float after `min` when exclusive).
    #[inline]
    pub fn lowest(&self) -> Option<f64> {
        match self.min {
            Some(m) if self.min_exclusive => Some(next_up(m)),
            m => m,
        }
    }

    /// Whether `x` is finite and inside the declared range.
    #[inline]
    pub fn in_range(&self, x: f64) -> bool {
        x.is_finite() && self.lowest().is_none_or(|m| x >= m) && self.max.is_none_or(|m| x <= m)
    }

    /// The declared range as text: "[0, inf)", "(0, inf)", "[-1, 1]".
    pub fn range_text(&self) -> String {
        let lo = match self.min {
            Some(m) if self.min_exclusive => format!("({m}"),
            Some(m) => format!("[{m}"),
            None => "(-inf".into(),
        };
        let hi = self.max.map_or("inf)".into(), |m| format!("{m}]"));
        format!("{lo}, {hi}")
    }

    /// Sets an inclusive upper bound.
    pub const fn max(mut self, v: f64) -> Self {
        self.max = Some(v);
        self
    }

    /// Records the plain field the accessors read and write (`real_var!`).
    pub const fn stored_in(mut self, field: F64Field<M>) -> Self {
        self.field = Some(field);
        self
    }

    /// The XML element name of the type.
    pub fn type_tag(&self) -> &'static str {
        match self.access {
            Access::Real { .. } => "Real",
            Access::Integer { .. } => "Integer",
            Access::Boolean { .. } => "Boolean",
            Access::Enumeration { .. } => "Enumeration",
            Access::Str { .. } => "String",
        }
    }

    /// Whether a setter may write it in `phase` (FMI 2.0 sections 3.2.3 and 4.2.4, FMI 3.0
    /// section 2.3.1's tables: fixed parameters before initialisation ends, tunable
    /// parameters and inputs also in Event Mode and between steps, continuous inputs also in
    /// Continuous-Time Mode; outputs and locals never).
    #[inline]
    pub fn settable_in(&self, phase: Phase) -> bool {
        use Phase as P;
        let has_setter = match &self.access {
            Access::Real { set, .. } => set.is_some(),
            Access::Integer { set, .. } => set.is_some(),
            Access::Boolean { set, .. } => set.is_some(),
            Access::Enumeration { set, .. } => set.is_some(),
            Access::Str { set, .. } => set.is_some(),
        };
        if !has_setter {
            return false;
        }
        match (self.causality, self.variability) {
            (Causality::Input, Variability::Continuous) => !matches!(phase, P::Other),
            (Causality::Input, _) | (Causality::Parameter, Variability::Tunable) => {
                matches!(phase, P::Instantiated | P::Initialization | P::Step | P::Event)
            }
            (Causality::Parameter, _) => matches!(phase, P::Instantiated | P::Initialization),
            _ => false,
        }
    }
}

/// The least f64 greater than `x` (f64::next_up, which the MSRV lacks).
fn next_up(x: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        x
    } else if x == 0.0 {
        f64::from_bits(1)
    } else if x > 0.0 {
        f64::from_bits(x.to_bits() + 1)
    } else {
        f64::from_bits(x.to_bits() - 1)
    }
}

/// Where an instance is, as far as setting values goes: each standard's states map to one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Instantiated (before initialisation).
    Instantiated,
    /// Initialization Mode.
    Initialization,
    /// Co-Simulation between steps (FMI 2.0 StepComplete, FMI 3.0 Step Mode).
    Step,
    /// Model Exchange (and FMI 3.0 Co-Simulation) Event Mode.
    Event,
    /// Model Exchange Continuous-Time Mode.
    ContinuousTime,
    /// Any other state: nothing is settable.
    Other,
}

impl Phase {
    /// This phase's bit in a mask of phases (`real_slots`).
    #[inline]
    pub const fn bit(self) -> u8 {
        1 << self as u8
    }
}

/// A Real variable read from and written to a field path of the model struct:
/// `real_var!(Plant, "u", inputs.u)`, `real_var!(C, "q_th", params.weights.q[0])`. A path of
/// fields alone (no index) also records where the field is ([`F64Field`]), so that the
/// setters' per-step path writes it without calling the setter.
#[macro_export]
macro_rules! real_var {
    ($t:ty, $name:expr, $($field:ident).+) => {
        $crate::fmu::Variable::real(
            $name,
            |m: &$t| m.$($field).+,
            Some(|m: &mut $t, v: f64| m.$($field).+ = v),
        )
        // SAFETY: the offset of the very field the two accessors above read and write, which
        // their types (fn(&M) -> f64) make an f64.
        .stored_in(unsafe { $crate::fmu::F64Field::at(::core::mem::offset_of!($t, $($field).+)) })
    };
    ($t:ty, $name:expr, $($place:tt)+) => {
        $crate::fmu::Variable::real(
            $name,
            |m: &$t| m.$($place)+,
            Some(|m: &mut $t, v: f64| m.$($place)+ = v),
        )
    };
}

/// One item of an Enumeration type.
pub struct EnumItem {
    /// Item name.
    pub name: &'static str,
    /// Item meaning.
    pub description: &'static str,
}

/// An Enumeration type in TypeDefinitions; item values are 1, 2, ...
pub struct EnumType {
    /// Type name.
    pub name: &'static str,
    /// Items in value order.
    pub items: &'static [EnumItem],
}

/// A unit in UnitDefinitions.
pub struct UnitDef {
    /// Unit name as used by variables.
    pub name: &'static str,
    /// SI base-unit exponents, for example `[("rad", 1), ("s", -1)]`.
    pub base: &'static [(&'static str, i32)],
    /// The value in the base units is `factor` times the value in this unit (1 for SI units).
    pub factor: f64,
    /// Display units with their factor (display = factor * value).
    pub display: &'static [(&'static str, f64)],
}

/// The value reference (position) of the variable `name` in `vars`, evaluated at compile time
/// where a model needs a reference by name: `const THETA: usize = vr_of(VARS, "theta");` fails
/// the build when no variable has that name (a typed constant, not a string matched at run time).
pub const fn vr_of<M>(vars: &[Variable<M>], name: &str) -> usize {
    let mut i = 0;
    while i < vars.len() {
        if str_eq(vars[i].name, name) {
            return i;
        }
        i += 1;
    }
    panic!("vr_of: no variable of that name")
}

/// `a == b` in a const context (`PartialEq` is not const).
const fn str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}
