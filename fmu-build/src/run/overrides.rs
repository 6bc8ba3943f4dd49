//! The start values a run adds to the presets, as its record lists them: who they go to,
//! the value as given (an enumeration by its item name) and where they came from (the user,
//! a tuning's search, or the rest of a tuned-parameters file).

/// Which instances a start value goes to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// The plant (`--plant-set`).
    Plant,
    /// Both controllers (`--controller-set`).
    Controller,
    /// The signal source (`--signals-set`).
    Signals,
    /// The LQI only (a tuned pair's LQI).
    Lqi,
    /// The LQ-RVI only (a tuned LQ-RVI).
    LqRvi,
}

impl Target {
    /// The prefix the records write.
    pub fn name(self) -> &'static str {
        match self {
            Target::Plant => "plant",
            Target::Controller => "controller",
            Target::Signals => "signals",
            Target::Lqi => "lqi",
            Target::LqRvi => "lqrvi",
        }
    }
}

/// Where a start value came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Origin {
    /// The command line.
    User,
    /// A tuning searched it (`--controller-params`).
    Tuned,
    /// A tuned-parameters file sets it without having searched it (the design model's Kt,
    /// the Riccati gain source).
    File,
}

/// One start value beyond the presets.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// Who takes it.
    pub target: Target,
    /// The variable.
    pub name: String,
    /// The value as given: an item name, or the number.
    pub text: String,
    /// Where it came from.
    pub origin: Origin,
}

impl Override {
    /// A user's `--*-set NAME=VALUE`.
    pub fn user(target: Target, name: &str, text: &str) -> Override {
        Override { target, name: name.to_string(), text: text.to_string(), origin: Origin::User }
    }

    /// The record's form, in full precision: `plant.Kt=0.25`, `lqrvi.q_th=12.5 (tuned)`.
    pub fn record(&self) -> String {
        format!("{}.{}={}{}", self.target.name(), self.name, self.text, self.suffix())
    }

    /// The form a header or a title shows: numbers to 4 significant digits.
    pub fn short(&self) -> String {
        let text = self.text.parse::<f64>().map_or_else(|_| self.text.clone(), crate::claims::g4);
        format!("{}.{}={text}{}", self.target.name(), self.name, self.suffix())
    }

    fn suffix(&self) -> &'static str {
        match self.origin {
            Origin::User => "",
            Origin::Tuned => " (tuned)",
            Origin::File => " (from the tuned file)",
        }
    }

    /// Whether it changes the plant.
    pub fn is_plant(&self) -> bool {
        self.target == Target::Plant
    }
}

/// The user's `--*-set` pairs as overrides of `target`.
pub fn users(target: Target, settings: &[super::settings::Setting]) -> Vec<Override> {
    settings.iter().map(|s| Override::user(target, &s.name, &s.text)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_keep_full_precision_and_headers_shorten() {
        let o =
            Override { target: Target::LqRvi, name: "q_th".into(), text: "12.3456789".into(), origin: Origin::Tuned };
        assert_eq!(o.record(), "lqrvi.q_th=12.3456789 (tuned)");
        assert_eq!(o.short(), "lqrvi.q_th=12.35 (tuned)");
        let e = Override::user(Target::Controller, "gain_source", "riccati");
        assert_eq!(e.short(), "controller.gain_source=riccati");
    }
}
