//! Evaluating an expression where a particular kind of value is expected.
//!
//! This is where the coercion rule lives: where a length is expected, a plain number is
//! taken in the program's `units`. Nowhere else is a plain number converted; an angle
//! must be written with `deg` or `rad`. Mistakes say what was expected, what was found
//! and, where a unit is missing, how to write it.

use super::context::{Ctx, R};
use super::value::{fmt_float, fmt_value, with_article, Number, Value};
use crate::diag::{codes, Diagnostic};
use crate::span::Span;
use crate::syntax::ast::{Expr, ExprKind};
use crate::units::Dim;

/// An example unit for a dimension, for help texts.
pub fn example_unit(dim: Dim, units: crate::units::Unit) -> Option<String> {
    match dim {
        Dim::LENGTH => Some(units.to_string()),
        Dim::ANGLE => Some("deg".into()),
        Dim::SPEED => Some("mm/s".into()),
        Dim::TIME => Some("s".into()),
        _ => None,
    }
}

impl Ctx {
    /// Evaluates `e` and requires a number.
    pub fn expect_number(&mut self, e: &Expr) -> R<Number> {
        match self.eval(e)? {
            Value::Number(n) => Ok(n),
            v => {
                let msg = format!("expected a number, found {}", v.kind());
                Err(self.error(codes::WRONG_TYPE, e.span, msg))
            }
        }
    }

    /// Converts a number to a length in metres (plain numbers in `units`), or reports.
    pub fn length_of(&mut self, n: Number, span: Span) -> R<f64> {
        if n.dim.is_none() {
            self.note_length(span);
        }
        match n.as_length(self.units) {
            Some(v) => Ok(v),
            None => Err(self.wrong_dim(n, Dim::LENGTH, span)),
        }
    }

    /// Evaluates a length in metres.
    pub fn expect_length(&mut self, e: &Expr) -> R<f64> {
        let n = self.expect_number(e)?;
        self.length_of(n, e.span)
    }

    /// Evaluates a number of dimension `dim` (no coercion), in SI units.
    pub fn expect_dim(&mut self, e: &Expr, dim: Dim) -> R<f64> {
        if dim == Dim::LENGTH {
            return self.expect_length(e);
        }
        let n = self.expect_number(e)?;
        if n.dim == dim {
            return Ok(n.value);
        }
        // A name bound to a plain number: the unit belongs where it was bound.
        if let (ExprKind::Var(name), true) = (&e.node, n.dim.is_none()) {
            if let (Some(at), Some(u)) = (
                self.unitless_lets.get(name).copied(),
                example_unit(dim, self.units),
            ) {
                let d = Diagnostic::error(
                    codes::WRONG_DIMENSION,
                    e.span,
                    format!(
                        "expected {}, found a plain number",
                        with_article(&dim.to_string())
                    ),
                )
                .with_primary_label(format!(
                    "`{name}` is {}",
                    super::value::fmt_number(n, self.units)
                ))
                .with_label(at, format!("`{name}` is bound here without a unit"))
                .with_help(format!(
                    "write the unit where `{name}` is bound: `let {name} = {}{u}`",
                    fmt_float(n.value)
                ));
                return Err(self.report(d));
            }
        }
        Err(self.wrong_dim(n, dim, e.span))
    }

    /// Evaluates an angle in radians.
    pub fn expect_angle(&mut self, e: &Expr) -> R<f64> {
        self.expect_dim(e, Dim::ANGLE)
    }

    /// Reports a number of the wrong dimension where `want` is expected.
    pub fn wrong_dim(&mut self, n: Number, want: Dim, span: Span) -> super::context::Stop {
        let mut d = Diagnostic::error(
            codes::WRONG_DIMENSION,
            span,
            format!(
                "expected {}, found {}",
                with_article(&want.to_string()),
                with_article(&n.dim.to_string())
            ),
        )
        .with_primary_label(format!(
            "this is {}",
            super::value::fmt_number(n, self.units)
        ));
        if n.dim.is_none() {
            if let Some(u) = example_unit(want, self.units) {
                d = d.with_help(format!(
                    "write it with a unit, e.g. `{}{u}`",
                    fmt_float(n.value)
                ));
            }
        } else if let Some(u) = example_unit(want, self.units) {
            d = d.with_help(format!(
                "{} is written with a unit such as `{u}`",
                with_article(&want.to_string())
            ));
        }
        self.report(d)
    }

    /// Evaluates a point with `n` components as lengths in metres.
    pub fn expect_point(&mut self, e: &Expr, n: usize) -> R<Vec<f64>> {
        let v = self.eval(e)?;
        self.point_of(v, n, e.span)
    }

    /// Converts a value to a point of `n` lengths, or reports.
    pub fn point_of(&mut self, v: Value, n: usize, span: Span) -> R<Vec<f64>> {
        match v {
            Value::Point(c) if c.len() == n => {
                let mut out = Vec::with_capacity(n);
                for comp in c {
                    out.push(self.length_of(comp, span)?);
                }
                Ok(out)
            }
            v => {
                let msg = format!("expected a point with {n} components, found {}", v.kind());
                let d = Diagnostic::error(codes::WRONG_TYPE, span, msg)
                    .with_primary_label(format!("this is {}", fmt_value(&v, self.units)))
                    .with_help(if n == 2 {
                        "write a point as `(x, y)`"
                    } else {
                        "write a point as `(x, y, z)`"
                    });
                Err(self.report(d))
            }
        }
    }

    /// Evaluates a 2D point in metres.
    pub fn expect_point2(&mut self, e: &Expr) -> R<[f64; 2]> {
        let p = self.expect_point(e, 2)?;
        Ok([p[0], p[1]])
    }

    /// Evaluates a boolean.
    pub fn expect_bool(&mut self, e: &Expr) -> R<bool> {
        match self.eval(e)? {
            Value::Bool(b) => Ok(b),
            v => {
                let msg = format!("expected a boolean, found {}", v.kind());
                let d = Diagnostic::error(codes::WRONG_TYPE, e.span, msg)
                    .with_help("compare values to get a boolean, e.g. `i % 2 == 0`");
                Err(self.report(d))
            }
        }
    }
}
