//! Enumerations declared once: `fmi_enum!` writes the Rust enum, its FMI Enumeration type
//! (item names, descriptions and numbers for modelDescription.xml and the docs) and the
//! conversions both ways, from one list. An item's number is its position (1, 2, ...), so
//! reordering the declaration moves the Rust variant, its name and its number together.

/// Declares an enumeration shared by the Rust model and its FMU:
///
/// ```ignore
/// fmi_enum! {
///     /// Where the gains come from.
///     pub enum GainSource: "GainSource" {
///         /// K from the Riccati design.
///         #[default]
///         Riccati = "riccati": "K from the continuous ARE",
///         /// K given.
///         Explicit = "explicit": "K = [k_th, k_thd, k_thdd, k_eps]",
///     }
/// }
/// ```
///
/// gives `GainSource::TYPE` (the `EnumType` of TypeDefinitions), `item()` / `from_item()`
/// (the FMI number), `name()` / `from_name()` (the item name) and `ALL`. The caller's crate
/// needs `serde` (the enum derives Serialize and Deserialize, for FMU states).
#[macro_export]
macro_rules! fmi_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident : $type_name:literal {
            $( $(#[$vmeta:meta])* $variant:ident = $item:literal : $description:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default, serde::Serialize, serde::Deserialize)]
        $vis enum $name {
            $( $(#[$vmeta])* $variant ),+
        }

        impl $name {
            /// Every variant, in item order.
            pub const ALL: &'static [$name] = &[$( $name::$variant ),+];

            /// The Enumeration type written into TypeDefinitions.
            pub const TYPE: $crate::fmu::EnumType = $crate::fmu::EnumType {
                name: $type_name,
                items: &[$( $crate::fmu::EnumItem { name: $item, description: $description } ),+],
            };

            /// The FMI item number (1-based position in the declaration).
            pub const fn item(self) -> i32 {
                self as i32 + 1
            }

            /// The variant of an FMI item number.
            pub fn from_item(item: i32) -> Option<Self> {
                usize::try_from(item - 1).ok().and_then(|i| Self::ALL.get(i).copied())
            }

            /// The item name.
            pub const fn name(self) -> &'static str {
                Self::TYPE.items[self as usize].name
            }

            /// The variant of an item name.
            pub fn from_name(name: &str) -> Option<Self> {
                Self::ALL.iter().copied().find(|v| v.name() == name)
            }

            /// The item names, for help texts and error messages.
            pub fn names() -> Vec<&'static str> {
                Self::ALL.iter().map(|v| v.name()).collect()
            }
        }

        impl std::str::FromStr for $name {
            type Err = String;

            /// An item name, as the FMU declares it.
            fn from_str(s: &str) -> Result<Self, String> {
                Self::from_name(s).ok_or_else(|| {
                    format!("'{s}' is not an item of {} ({})", $type_name, Self::names().join(", "))
                })
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

/// An Enumeration variable backed by a field of a `fmi_enum!` type:
/// `enum_var!(C, "controller", ControllerKind, params.law.kind)`. The layer checks the item
/// number before the setter runs, so `from_item` cannot fail there.
#[macro_export]
macro_rules! enum_var {
    ($t:ty, $name:expr, $enum:ty, $($place:tt)+) => {
        $crate::fmu::Variable::enumeration(
            $name,
            <$enum>::TYPE.name,
            |m: &$t| m.$($place)+.item(),
            Some(|m: &mut $t, v: i32| {
                if let Some(x) = <$enum>::from_item(v) {
                    m.$($place)+ = x;
                }
            }),
        )
    };
}

use super::model::{FmuModel, ModelEnv};
use super::variables::Access;

/// Sets every item of every Enumeration variable of `M` through its declared setter and
/// reads it back through its getter: Err names the first variable whose type is not among
/// the model's enumerations or whose item does not come back. Returns how many variable and
/// item pairs were checked. (A test of each FMU calls it: the declaration behind the XML
/// and the conversions must agree item by item.)
pub fn check_round_trip<M: FmuModel>() -> Result<usize, String> {
    let mut model = M::new(&ModelEnv::default());
    let mut checked = 0;
    for v in M::variables() {
        let Access::Enumeration { type_name, get, set } = &v.access else { continue };
        let ty =
            M::info().enumeration(type_name).ok_or_else(|| format!("{}: type {type_name} is not declared", v.name))?;
        let set = set.ok_or_else(|| format!("{}: an enumeration parameter without a setter", v.name))?;
        // Items in reverse, so that a setter that ignores its value is caught too.
        for item in (1..=ty.items.len() as i32).rev() {
            set(&mut model, item);
            let got = get(&model);
            if got != item {
                return Err(format!(
                    "{}: set item {item} ({}) and read back {got}",
                    v.name,
                    ty.items[item as usize - 1].name
                ));
            }
            checked += 1;
        }
    }
    Ok(checked)
}

/// A start value given as text for the variable `name` of `M`: a number, or for an
/// Enumeration variable one of its item names (as the command line's NAME=VALUE takes them).
pub fn start_value<M: FmuModel>(name: &str, text: &str) -> Result<f64, String> {
    let v = M::variable(name).ok_or_else(|| format!("{} has no variable '{name}'", M::info().identifier))?;
    let text = text.trim();
    if let Access::Enumeration { type_name, .. } = &v.access {
        if let Some(ty) = M::info().enumeration(type_name) {
            if let Some(i) = ty.items.iter().position(|it| it.name == text) {
                return Ok(i as f64 + 1.0);
            }
            if text.parse::<f64>().is_err() {
                let names: Vec<&str> = ty.items.iter().map(|it| it.name).collect();
                return Err(format!("'{text}' is not an item of {name} ({})", names.join(", ")));
            }
        }
    }
    text.parse::<f64>().map_err(|e| format!("{name} = '{text}': {e}"))
}
