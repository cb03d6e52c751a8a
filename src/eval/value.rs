//! Values of the carve language and how they print in messages.
//!
//! Numbers are stored in SI base units (metres, radians, seconds) together with their
//! [`Dim`]. A plain number (dimension `number`) keeps the value as written; it becomes a
//! length in the program's `units` only where a length is expected (see
//! [`Number::as_length`] and `docs/language/units.md`).

use crate::units::{Dim, Unit};
use std::fmt::Write as _;

/// A number with its dimension; `value` is in SI base units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Number {
    /// The value in SI base units (plain numbers: as written).
    pub value: f64,
    /// Its dimension.
    pub dim: Dim,
}

impl Number {
    /// A plain (dimensionless) number.
    pub fn plain(value: f64) -> Self {
        Number {
            value,
            dim: Dim::NONE,
        }
    }

    /// A number with dimension `dim`, `value` in SI units.
    pub fn new(value: f64, dim: Dim) -> Self {
        Number { value, dim }
    }

    /// The value as a length in metres: lengths as they are, plain numbers taken in
    /// `units`; `None` for any other dimension.
    pub fn as_length(self, units: Unit) -> Option<f64> {
        if self.dim == Dim::LENGTH {
            Some(self.value)
        } else if self.dim.is_none() {
            Some(self.value * units.to_si())
        } else {
            None
        }
    }
}

/// A value of the language.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A number with a dimension.
    Number(Number),
    /// `true` / `false`.
    Bool(bool),
    /// A string.
    Str(String),
    /// A point or vector with 2 or 3 components.
    Point(Vec<Number>),
    /// A list of values.
    List(Vec<Value>),
}

impl Value {
    /// What kind of value this is, for messages ("a length", "a point", ...).
    pub fn kind(&self) -> String {
        match self {
            Value::Number(n) => with_article(&n.dim.to_string()),
            Value::Bool(_) => "a boolean".into(),
            Value::Str(_) => "a string".into(),
            Value::Point(c) => format!("a point with {} components", c.len()),
            Value::List(_) => "a list".into(),
        }
    }
}

/// `"length"` → `"a length"`, `"angle"` → `"an angle"`.
pub fn with_article(noun: &str) -> String {
    match noun.chars().next() {
        Some('a' | 'e' | 'i' | 'o' | 'u') => format!("an {noun}"),
        _ => format!("a {noun}"),
    }
}

/// Formats a number in the units a maker writes: lengths in the program's `units`,
/// angles in degrees, speeds in mm/s, durations in seconds; other dimensions in SI.
pub fn fmt_number(n: Number, units: Unit) -> String {
    let (v, suffix) = match n.dim {
        Dim::NONE => (n.value, String::new()),
        Dim::LENGTH => (n.value / units.to_si(), units.to_string()),
        Dim::ANGLE => (n.value.to_degrees(), "deg".to_string()),
        Dim::SPEED => (n.value * 1e3, "mm/s".to_string()),
        Dim::TIME => (n.value, "s".to_string()),
        d => (n.value, format!(" (SI {d})")),
    };
    let mut s = fmt_float(v);
    s.push_str(&suffix);
    s
}

/// A float printed with at most 4 decimals and without trailing zeros.
pub fn fmt_float(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    let mut s = String::new();
    let _ = write!(s, "{v:.4}");
    if s.contains('.') {
        while s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    if s == "-0" {
        s = "0".into();
    }
    s
}

/// Formats any value for messages.
pub fn fmt_value(v: &Value, units: Unit) -> String {
    match v {
        Value::Number(n) => fmt_number(*n, units),
        Value::Bool(b) => b.to_string(),
        Value::Str(s) => format!("{s:?}"),
        Value::Point(c) => {
            let parts: Vec<String> = c.iter().map(|n| fmt_number(*n, units)).collect();
            format!("({})", parts.join(", "))
        }
        Value::List(items) => {
            let parts: Vec<String> = items.iter().map(|x| fmt_value(x, units)).collect();
            format!("[{}]", parts.join(", "))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_in_user_units() {
        let l = Number::new(0.0125, Dim::LENGTH);
        assert_eq!(fmt_number(l, Unit::Mm), "12.5mm");
        assert_eq!(fmt_number(l, Unit::Cm), "1.25cm");
        let a = Number::new(std::f64::consts::FRAC_PI_2, Dim::ANGLE);
        assert_eq!(fmt_number(a, Unit::Mm), "90deg");
        assert_eq!(fmt_float(-0.00001), "0");
        assert_eq!(with_article("angle"), "an angle");
    }

    #[test]
    fn plain_numbers_become_lengths_in_units() {
        assert_eq!(Number::plain(12.0).as_length(Unit::Cm), Some(0.12));
        assert_eq!(Number::new(0.5, Dim::ANGLE).as_length(Unit::Mm), None);
    }
}
