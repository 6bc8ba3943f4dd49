//! Sentences computed from numbers (../shared/CLAIMS.md): a claim is written only when its
//! predicate holds on the record it describes, and carries the numbers it quotes, so a
//! reader, and a test that recomputes the predicate from the files on disk, can check it.

use std::collections::BTreeMap;

use serde_json::{json, Value};

/// One sentence and the numbers it rests on.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// Which predicate made it ("modulator_rise", "settle_tie:A"): what a test recomputes.
    pub id: String,
    /// The sentence.
    pub text: String,
    /// The numbers it quotes, by name, as computed (before rounding for the text).
    pub numbers: BTreeMap<String, f64>,
}

impl Claim {
    /// A claim with no numbers yet.
    pub fn new(id: impl Into<String>, text: impl Into<String>) -> Claim {
        Claim { id: id.into(), text: text.into(), numbers: BTreeMap::new() }
    }

    /// With the number `name` = `value`.
    pub fn with(mut self, name: &str, value: f64) -> Claim {
        self.numbers.insert(name.to_string(), value);
        self
    }
}

/// The claims as a JSON list (metrics.json's "claims").
pub fn json(claims: &[Claim]) -> Value {
    Value::Array(
        claims
            .iter()
            .map(|c| {
                let numbers: serde_json::Map<String, Value> = c
                    .numbers
                    .iter()
                    .map(|(k, v)| (k.clone(), if v.is_finite() { json!(v) } else { Value::Null }))
                    .collect();
                json!({"id": c.id, "text": c.text, "numbers": numbers})
            })
            .collect(),
    )
}

/// `x` to 4 significant digits as C's (and Python's) `%.4g` writes it: "0.03", "12.35",
/// "1.25e+05", "1e-05" (the form a test rebuilds with `f"{x:.4g}"`).
pub fn g4(x: f64) -> String {
    g(x, 4)
}

/// `x` to `p` significant digits as `%.{p}g`.
pub fn g(x: f64, p: usize) -> String {
    if !x.is_finite() {
        return if x.is_nan() {
            "nan".into()
        } else if x > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        };
    }
    if x == 0.0 {
        return if x.is_sign_negative() { "-0".into() } else { "0".into() };
    }
    let p = p.max(1);
    // The exponent after rounding to p digits, as %e would print it.
    let sci = format!("{:.*e}", p - 1, x);
    let (mantissa, exp) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let strip = |s: &str| -> String {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s.to_string()
        }
    };
    if exp < -4 || exp >= p as i32 {
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{}e{sign}{:02}", strip(mantissa), exp.abs())
    } else {
        let decimals = usize::try_from(p as i32 - 1 - exp).unwrap_or(0);
        strip(&format!("{x:.decimals$}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn g4_is_c_percent_g() {
        for (x, want) in [
            (0.03, "0.03"),
            (12.3456, "12.35"),
            (7.14, "7.14"),
            (125000.0, "1.25e+05"),
            (1e-5, "1e-05"),
            (0.0001234567, "0.0001235"),
            (-2.5, "-2.5"),
            (9999.6, "1e+04"),
            (0.20706, "0.2071"),
            (60.0, "60"),
            (1.0, "1"),
        ] {
            assert_eq!(g4(x), want, "{x}");
        }
    }

    #[test]
    fn claims_carry_their_numbers_into_json() {
        let c = Claim::new("x", "a sentence").with("m", 0.5).with("gone", f64::NAN);
        let j = json(&[c]);
        assert_eq!(j[0]["numbers"]["m"], 0.5);
        assert!(j[0]["numbers"]["gone"].is_null());
    }
}
