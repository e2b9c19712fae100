//! Units of metric values and rule limits.
//!
//! Metrics compute in SI; reports show engineers' units. The scale between them lives here, the
//! number formatting in [`crate::report::fmt`].

use serde::Serialize;

/// Physical dimension of a metric value or a rule limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Unit {
    /// Length; SI m, reported in mm.
    Length,
    /// Force; SI N, reported in kN.
    Force,
    /// Acceleration; SI and reported m/s².
    Acceleration,
    /// Dimensionless ratio, reported as a plain number.
    Ratio,
    /// Level in decibels (the reference is stated by the metric).
    Decibel,
}

impl Unit {
    /// The unit reports use.
    pub fn display_symbol(self) -> &'static str {
        match self {
            Unit::Length => "mm",
            Unit::Force => "kN",
            Unit::Acceleration => "m/s²",
            Unit::Ratio => "",
            Unit::Decibel => "dB",
        }
    }

    /// The SI unit the metric is computed in.
    pub fn si_symbol(self) -> &'static str {
        match self {
            Unit::Length => "m",
            Unit::Force => "N",
            Unit::Acceleration => "m/s²",
            Unit::Ratio => "1",
            Unit::Decibel => "dB",
        }
    }

    /// What the dimension is called, for diagnostics.
    pub fn dimension_name(self) -> &'static str {
        match self {
            Unit::Length => "a length",
            Unit::Force => "a force",
            Unit::Acceleration => "an acceleration",
            Unit::Ratio => "a dimensionless ratio",
            Unit::Decibel => "a level in dB",
        }
    }

    /// Converts an SI value to the report unit.
    pub fn to_display(self, si: f64) -> f64 {
        match self {
            Unit::Length => si * 1e3,
            Unit::Force => si * 1e-3,
            _ => si,
        }
    }

    /// Whether a ratio of two values (a utilisation, a relative reduction) means something:
    /// false for levels in dB, whose zero is arbitrary.
    pub fn is_ratio_scale(self) -> bool {
        self != Unit::Decibel
    }

    /// Every unit symbol a rule file may write for this dimension, with its SI factor.
    pub fn accepted_symbols(self) -> &'static [(&'static str, f64)] {
        match self {
            Unit::Length => &[("mm", 1e-3), ("m", 1.0), ("cm", 1e-2), ("um", 1e-6), ("µm", 1e-6)],
            Unit::Force => &[("kN", 1e3), ("N", 1.0), ("MN", 1e6)],
            Unit::Acceleration => &[("m/s^2", 1.0), ("m/s²", 1.0), ("m/s2", 1.0), ("g", crate::model::GRAVITY)],
            Unit::Ratio => &[("", 1.0), ("%", 0.01)],
            Unit::Decibel => &[("dB", 1.0)],
        }
    }

    /// Looks a unit symbol up among all dimensions: `(dimension, SI factor)`.
    pub fn parse_symbol(symbol: &str) -> Option<(Unit, f64)> {
        ALL_UNITS.iter().find_map(|&u| {
            u.accepted_symbols()
                .iter()
                .find(|(s, _)| *s == symbol)
                .map(|&(_, f)| (u, f))
        })
    }
}

/// Every dimension, in a fixed order.
pub const ALL_UNITS: [Unit; 5] = [
    Unit::Length,
    Unit::Force,
    Unit::Acceleration,
    Unit::Ratio,
    Unit::Decibel,
];

#[cfg(test)]
mod tests {
    use super::*;

    /// A symbol belongs to exactly one dimension, so a limit's dimension is unambiguous.
    #[test]
    fn symbols_are_unambiguous() {
        let mut seen = std::collections::HashSet::new();
        for u in ALL_UNITS {
            for (s, _) in u.accepted_symbols() {
                assert!(seen.insert(*s), "symbol `{s}` listed twice");
            }
        }
    }

    /// 4 mm is 0.004 m and 4 mm shown in a report is 4 mm again.
    #[test]
    fn round_trip_scale() {
        let (u, f) = Unit::parse_symbol("mm").unwrap();
        assert_eq!(u, Unit::Length);
        assert!((u.to_display(4.0 * f) - 4.0).abs() < 1e-12);
        let (u, f) = Unit::parse_symbol("kN").unwrap();
        assert!((u.to_display(18.0 * f) - 18.0).abs() < 1e-12);
    }
}
