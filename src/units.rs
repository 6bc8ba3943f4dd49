//! The SI units of the project's variables, with degree display units (SPEC.md section 1).

use crate::fmu::UnitDef;

/// Degrees per radian, the display factor of every angle unit.
pub const DEG_PER_RAD: f64 = 57.29577951308232;

/// Every unit a variable of this project may use.
pub const UNITS: &[UnitDef] = &[
    UnitDef { name: "rad", base: &[("rad", 1)], factor: 1.0, display: &[("deg", DEG_PER_RAD)] },
    UnitDef { name: "rad/s", base: &[("s", -1), ("rad", 1)], factor: 1.0, display: &[("deg/s", DEG_PER_RAD)] },
    UnitDef { name: "rad/s2", base: &[("s", -2), ("rad", 1)], factor: 1.0, display: &[("deg/s2", DEG_PER_RAD)] },
    UnitDef { name: "rad.s", base: &[("s", 1), ("rad", 1)], factor: 1.0, display: &[("deg.s", DEG_PER_RAD)] },
    UnitDef { name: "s", base: &[("s", 1)], factor: 1.0, display: &[] },
    UnitDef { name: "V", base: &[("kg", 1), ("m", 2), ("s", -3), ("A", -1)], factor: 1.0, display: &[] },
    UnitDef { name: "A", base: &[("A", 1)], factor: 1.0, display: &[] },
    UnitDef { name: "A/s", base: &[("A", 1), ("s", -1)], factor: 1.0, display: &[] },
    UnitDef { name: "N.m", base: &[("kg", 1), ("m", 2), ("s", -2)], factor: 1.0, display: &[] },
    UnitDef { name: "N.m/A", base: &[("kg", 1), ("m", 2), ("s", -2), ("A", -1)], factor: 1.0, display: &[] },
    UnitDef { name: "N.m/rad", base: &[("kg", 1), ("m", 2), ("s", -2), ("rad", -1)], factor: 1.0, display: &[] },
    UnitDef { name: "N.m.s/rad", base: &[("kg", 1), ("m", 2), ("s", -1), ("rad", -1)], factor: 1.0, display: &[] },
    UnitDef { name: "kg.m2", base: &[("kg", 1), ("m", 2)], factor: 1.0, display: &[] },
    UnitDef { name: "Ohm", base: &[("kg", 1), ("m", 2), ("s", -3), ("A", -2)], factor: 1.0, display: &[] },
    UnitDef { name: "H", base: &[("kg", 1), ("m", 2), ("s", -2), ("A", -2)], factor: 1.0, display: &[] },
    UnitDef { name: "kg", base: &[("kg", 1)], factor: 1.0, display: &[] },
    UnitDef { name: "m", base: &[("m", 1)], factor: 1.0, display: &[] },
    UnitDef {
        name: "V/rad",
        base: &[("kg", 1), ("m", 2), ("s", -3), ("A", -1), ("rad", -1)],
        factor: 1.0,
        display: &[],
    },
    UnitDef {
        name: "V.s/rad",
        base: &[("kg", 1), ("m", 2), ("s", -2), ("A", -1), ("rad", -1)],
        factor: 1.0,
        display: &[],
    },
    UnitDef {
        name: "V.s2/rad",
        base: &[("kg", 1), ("m", 2), ("s", -1), ("A", -1), ("rad", -1)],
        factor: 1.0,
        display: &[],
    },
    UnitDef {
        name: "V/(rad.s)",
        base: &[("kg", 1), ("m", 2), ("s", -4), ("A", -1), ("rad", -1)],
        factor: 1.0,
        display: &[],
    },
    UnitDef { name: "s2", base: &[("s", 2)], factor: 1.0, display: &[] },
    // The article's units of Table 2, for the loop's metrics (E_ss, OS, M_p in degrees, U_ms in V^2).
    UnitDef { name: "deg", base: &[("rad", 1)], factor: std::f64::consts::PI / 180.0, display: &[] },
    UnitDef { name: "V2", base: &[("kg", 2), ("m", 4), ("s", -6), ("A", -2)], factor: 1.0, display: &[] },
];
