//! Units of measure: literal suffixes converted to SI when read, and their physical kinds.

use std::fmt;

/// The physical kind of a quantity, as far as the checker can tell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Dim {
    /// An angle (rad).
    Angle,
    /// A length (m).
    Length,
    /// A time (s).
    Time,
    /// A mass (kg).
    Mass,
}

impl Dim {
    /// "an angle", "a length", … for messages.
    pub fn phrase(self) -> &'static str {
        match self {
            Dim::Angle => "an angle",
            Dim::Length => "a length",
            Dim::Time => "a time",
            Dim::Mass => "a mass",
        }
    }

    /// The units that write this kind, for help texts.
    pub fn units(self) -> &'static str {
        match self {
            Dim::Angle => "`deg` or `rad`",
            Dim::Length => "`m`, `cm` or `mm`",
            Dim::Time => "`s` or `ms`",
            Dim::Mass => "`kg` or `g`",
        }
    }
}

impl fmt::Display for Dim {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Dim::Angle => "angle",
            Dim::Length => "length",
            Dim::Time => "time",
            Dim::Mass => "mass",
        })
    }
}

/// Every unit suffix with its factor to SI and its kind.
pub const UNITS: &[(&str, f64, Dim)] = &[
    ("deg", std::f64::consts::PI / 180.0, Dim::Angle),
    ("°", std::f64::consts::PI / 180.0, Dim::Angle),
    ("rad", 1.0, Dim::Angle),
    ("m", 1.0, Dim::Length),
    ("cm", 0.01, Dim::Length),
    ("mm", 0.001, Dim::Length),
    ("s", 1.0, Dim::Time),
    ("ms", 0.001, Dim::Time),
    ("kg", 1.0, Dim::Mass),
    ("g", 0.001, Dim::Mass),
];

/// Looks a unit suffix up.
pub fn lookup(unit: &str) -> Option<(f64, Dim)> {
    UNITS.iter().find(|(name, _, _)| *name == unit).map(|(_, f, d)| (*f, *d))
}
