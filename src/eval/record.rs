//! An optional log of the values every name was bound to, for the language server.
//!
//! Hover on a name shows its value with units. Rather than evaluating again, the
//! evaluator can keep a [`Bindings`] log while it runs: every `let`, loop variable and
//! pattern parameter binding is noted at the span of its name, with the first few
//! distinct values it took and how often it was bound. The log is off unless asked for
//! ([`super::evaluate_file_recorded`]), so `carvec check` and the compile pay one
//! branch per binding and nothing else.

use super::value::{fmt_value, Value};
use crate::span::Span;
use crate::units::Unit;
use std::collections::HashMap;

/// How many distinct values of one binding site are kept.
pub const KEPT_VALUES: usize = 6;

/// The values one binding site took during the run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SiteValues {
    /// How many times the name was bound here (a loop variable: once per iteration).
    pub count: usize,
    /// Up to [`KEPT_VALUES`] distinct values, in the order first bound.
    pub values: Vec<Value>,
    /// True if more distinct values were bound than were kept.
    pub truncated: bool,
    /// How many of the bindings failed to evaluate (already reported).
    pub failed: usize,
}

/// The binding log of one evaluation.
#[derive(Debug, Clone)]
pub struct Bindings {
    /// The length unit of plain numbers, for printing values as the program writes them.
    pub units: Unit,
    /// Values by the span of the bound name (a `let` name, a loop variable, a parameter).
    pub sites: HashMap<Span, SiteValues>,
}

impl Default for Bindings {
    /// An empty log; `units` is the language's default until the run sets it.
    fn default() -> Self {
        Bindings {
            units: Unit::Mm,
            sites: HashMap::new(),
        }
    }
}

impl Bindings {
    /// Notes that the name written at `at` was bound to `value` (`None`: it failed).
    pub fn note(&mut self, at: Span, value: Option<&Value>) {
        let site = self.sites.entry(at).or_default();
        site.count += 1;
        match value {
            None => site.failed += 1,
            Some(v) if site.values.contains(v) => {}
            Some(_) if site.values.len() >= KEPT_VALUES => site.truncated = true,
            Some(v) => site.values.push(v.clone()),
        }
    }

    /// The values bound at `at`, if the name there was ever bound.
    pub fn at(&self, at: Span) -> Option<&SiteValues> {
        self.sites.get(&at)
    }

    /// A value as the program would write it (lengths in its `units`, angles in degrees).
    pub fn show(&self, v: &Value) -> String {
        fmt_value(v, self.units)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::value::Number;
    use crate::span::FileId;

    #[test]
    fn keeps_distinct_values_and_counts() {
        let mut b = Bindings::default();
        let at = Span::new(FileId(0), 4..5);
        for i in 0..10 {
            b.note(at, Some(&Value::Number(Number::plain((i % 8) as f64))));
        }
        b.note(at, None);
        let s = b.at(at).unwrap();
        assert_eq!(s.count, 11);
        assert_eq!(s.values.len(), KEPT_VALUES);
        assert!(s.truncated);
        assert_eq!(s.failed, 1);
        assert_eq!(b.show(&s.values[2]), "2");
    }
}
