//! Expressions: literals, names, points, lists, operators and component access.
//!
//! Dimensions are checked on every operation: `+ - %` and comparisons need equal
//! dimensions, `*` and `/` combine them. A mismatch is reported with both operands'
//! spans and dimensions. The one coercion is the overview's: a plain number becomes a
//! length in the program's `units` where a length is expected, which here means a
//! component of a point next to a length component, or a point added to a point with
//! lengths. Expected kinds (a length, an angle, a point...) are checked by the
//! `expect_*` functions in [`super::expect`].

use super::context::{Ctx, Stop, R};
use super::scope::Lookup;
use super::value::{fmt_value, Number, Value};
use crate::diag::{codes, did_you_mean, Diagnostic};
use crate::span::Span;
use crate::syntax::ast::{BinOp, Expr, ExprKind, UnOp};
use crate::units::Dim;

/// Names of constants every program sees.
pub const CONSTANTS: &[&str] = &["pi"];

impl Ctx {
    /// Evaluates an expression (on a grown stack when the thread's runs low, see
    /// [`super::limits::grow`]).
    pub fn eval(&mut self, e: &Expr) -> R<Value> {
        super::limits::grow(|| self.eval_here(e))
    }

    fn eval_here(&mut self, e: &Expr) -> R<Value> {
        match &e.node {
            ExprKind::Number { value, unit } => {
                let n = match unit {
                    Some(u) => Number::new(value * u.to_si(), u.dim()),
                    None => Number::plain(*value),
                };
                self.finite(n, e.span)
            }
            ExprKind::Bool(b) => Ok(Value::Bool(*b)),
            ExprKind::Str(s) => Ok(Value::Str(s.clone())),
            ExprKind::Var(name) => self.var(name, e.span),
            ExprKind::Tuple(items) => self.tuple(items, e.span),
            ExprKind::List(items) => {
                let mut out = Vec::with_capacity(items.len());
                let mut failed = false;
                for it in items {
                    match self.eval(it) {
                        Ok(v) => out.push(v),
                        Err(Stop::Abort) => return Err(Stop::Abort),
                        Err(Stop::Skip) => failed = true,
                    }
                }
                if failed {
                    Err(Stop::Skip)
                } else {
                    Ok(Value::List(out))
                }
            }
            ExprKind::Call { func, args } => self.call_builtin(func, args, e.span),
            ExprKind::Unary { op, operand } => {
                let v = self.eval(operand)?;
                self.unary(op.node, v, operand.span, e.span)
            }
            ExprKind::Binary { op, lhs, rhs } => self.binary(op.node, op.span, lhs, rhs, e.span),
            ExprKind::Field { base, field } => {
                let v = self.eval(base)?;
                let Value::Point(comps) = &v else {
                    let msg = format!(
                        "expected a point before `.{}`, found {}",
                        field.node,
                        v.kind()
                    );
                    return Err(self.error(codes::WRONG_TYPE, base.span, msg));
                };
                let idx = match field.node.as_str() {
                    "x" => 0,
                    "y" => 1,
                    "z" => 2,
                    _ => usize::MAX,
                };
                match comps.get(idx) {
                    Some(n) => Ok(Value::Number(*n)),
                    None => {
                        let d = Diagnostic::error(
                            codes::UNKNOWN_FIELD,
                            field.span,
                            format!("{} has no component `{}`", v.kind(), field.node),
                        )
                        .with_help(if comps.len() == 2 {
                            "a 2D point has `.x` and `.y`"
                        } else {
                            "a 3D point has `.x`, `.y` and `.z`"
                        });
                        Err(self.report(d))
                    }
                }
            }
            ExprKind::Index { base, index } => self.index(base, index),
            ExprKind::Error => Err(Stop::Skip),
        }
    }

    /// Checks that a computed number is finite.
    pub fn finite(&mut self, n: Number, span: Span) -> R<Value> {
        if n.value.is_finite() {
            Ok(Value::Number(n))
        } else {
            let d = Diagnostic::error(codes::NOT_FINITE, span, "this value is not a finite number")
                .with_primary_label(format!("evaluates to {}", n.value))
                .with_help("check for overflow, or a function outside its domain");
            Err(self.report(d))
        }
    }

    fn var(&mut self, name: &str, span: Span) -> R<Value> {
        let globals = &self.modules.get(&self.file).map(|m| &m.globals);
        let empty = super::scope::Frame::new();
        let globals = globals.unwrap_or(&empty);
        match self.scopes.lookup(globals, name) {
            Lookup::Value(v) => return Ok(v.clone()),
            Lookup::Poisoned => return Err(Stop::Skip),
            Lookup::Missing => {}
        }
        if name == "pi" {
            return Ok(Value::Number(Number::plain(std::f64::consts::PI)));
        }
        let d = Diagnostic::error(
            codes::UNKNOWN_VARIABLE,
            span,
            format!("unknown variable `{name}`"),
        );
        if !self.may_suggest() {
            return Err(self.report(d));
        }
        let mut d = d;
        let candidates: Vec<String> = self
            .scopes
            .visible_names(globals)
            .chain(CONSTANTS.iter().copied())
            .map(String::from)
            .collect();
        if let Some(best) = did_you_mean(name, candidates.iter().map(String::as_str)) {
            d = d.with_help(format!("did you mean `{best}`?"));
        } else if super::builtins::is_builtin(name) {
            d = d.with_help(format!("`{name}` is a function: call it as `{name}(...)`"));
        } else if self.pattern_visible(name) {
            d = d.with_help(format!(
                "`{name}` is a pattern: call it on its own line as `{name}(...)`"
            ));
        }
        Err(self.report(d))
    }

    fn tuple(&mut self, items: &[Expr], span: Span) -> R<Value> {
        if !(2..=3).contains(&items.len()) {
            let msg = format!("a point has 2 or 3 components, found {}", items.len());
            return Err(self.error(codes::WRONG_TYPE, span, msg));
        }
        let mut comps = Vec::with_capacity(items.len());
        let mut failed = false;
        for it in items {
            match self.eval(it) {
                Ok(Value::Number(n)) => comps.push((n, it.span)),
                Ok(v) => {
                    let msg = format!("expected a number in a point, found {}", v.kind());
                    failed = true;
                    self.error(codes::WRONG_TYPE, it.span, msg);
                }
                Err(Stop::Abort) => return Err(Stop::Abort),
                Err(Stop::Skip) => failed = true,
            }
        }
        if failed {
            return Err(Stop::Skip);
        }
        if comps.iter().any(|(n, _)| n.dim == Dim::LENGTH) {
            for (n, s) in comps.iter_mut() {
                if n.dim.is_none() {
                    *n = Number::new(n.value * self.units.to_si(), Dim::LENGTH);
                    self.note_length(*s);
                }
            }
        }
        Ok(Value::Point(comps.into_iter().map(|(n, _)| n).collect()))
    }

    fn unary(&mut self, op: UnOp, v: Value, operand: Span, span: Span) -> R<Value> {
        match (op, v) {
            (UnOp::Neg, Value::Number(n)) => Ok(Value::Number(Number::new(-n.value, n.dim))),
            (UnOp::Neg, Value::Point(c)) => Ok(Value::Point(
                c.into_iter()
                    .map(|n| Number::new(-n.value, n.dim))
                    .collect(),
            )),
            (UnOp::Not, Value::Bool(b)) => Ok(Value::Bool(!b)),
            (op, v) => {
                let (sym, want) = match op {
                    UnOp::Neg => ("-", "a number or a point"),
                    UnOp::Not => ("!", "a boolean"),
                };
                let msg = format!("`{sym}` expects {want}, found {}", v.kind());
                let _ = span;
                Err(self.error(codes::WRONG_TYPE, operand, msg))
            }
        }
    }

    fn binary(&mut self, op: BinOp, op_span: Span, lhs: &Expr, rhs: &Expr, span: Span) -> R<Value> {
        if matches!(op, BinOp::And | BinOp::Or) {
            let l = self.eval(lhs)?;
            let Value::Bool(a) = l else {
                return Err(self.expected_bool(&l, lhs.span, op));
            };
            if (op == BinOp::And && !a) || (op == BinOp::Or && a) {
                return Ok(Value::Bool(a));
            }
            let r = self.eval(rhs)?;
            return match r {
                Value::Bool(b) => Ok(Value::Bool(b)),
                other => Err(self.expected_bool(&other, rhs.span, op)),
            };
        }
        let l = self.eval(lhs);
        let r = self.eval(rhs);
        let (l, r) = (l?, r?);
        let (ls, rs) = (lhs.span, rhs.span);
        match op {
            BinOp::Eq | BinOp::Ne => {
                let eq = self.equal(&l, &r, ls, rs, op_span)?;
                Ok(Value::Bool(eq == (op == BinOp::Eq)))
            }
            BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge => {
                let (a, b) = match (&l, &r) {
                    (Value::Number(a), Value::Number(b)) => (*a, *b),
                    _ => return Err(self.bad_operands(op, &l, &r, ls, rs)),
                };
                if a.dim != b.dim {
                    return Err(self.mismatch(op, a, b, ls, rs));
                }
                let res = match op {
                    BinOp::Lt => a.value < b.value,
                    BinOp::Le => a.value <= b.value,
                    BinOp::Gt => a.value > b.value,
                    _ => a.value >= b.value,
                };
                Ok(Value::Bool(res))
            }
            BinOp::Add | BinOp::Sub => {
                let sign = if op == BinOp::Add { 1.0 } else { -1.0 };
                match (&l, &r) {
                    (Value::Number(a), Value::Number(b)) => {
                        if a.dim != b.dim {
                            return Err(self.mismatch(op, *a, *b, ls, rs));
                        }
                        self.finite(Number::new(a.value + sign * b.value, a.dim), span)
                    }
                    (Value::Point(a), Value::Point(b)) if a.len() == b.len() => {
                        let mut out = Vec::with_capacity(a.len());
                        for (x, y) in a.iter().zip(b) {
                            let (x, y) = self.coerce_pair(*x, *y, ls, rs);
                            if x.dim != y.dim {
                                return Err(self.mismatch(op, x, y, ls, rs));
                            }
                            out.push(Number::new(x.value + sign * y.value, x.dim));
                        }
                        self.finite_point(out, span)
                    }
                    _ => Err(self.bad_operands(op, &l, &r, ls, rs)),
                }
            }
            BinOp::Mul => match (&l, &r) {
                (Value::Number(a), Value::Number(b)) => {
                    let dim = self.dim_op(a.dim, b.dim, true, span)?;
                    self.finite(Number::new(a.value * b.value, dim), span)
                }
                (Value::Number(k), Value::Point(p)) | (Value::Point(p), Value::Number(k)) => {
                    let mut out = Vec::with_capacity(p.len());
                    for c in p {
                        let dim = self.dim_op(c.dim, k.dim, true, span)?;
                        out.push(Number::new(c.value * k.value, dim));
                    }
                    self.finite_point(out, span)
                }
                _ => Err(self.bad_operands(op, &l, &r, ls, rs)),
            },
            BinOp::Div | BinOp::Rem => {
                let Value::Number(b) = r else {
                    return Err(self.bad_operands(op, &l, &r, ls, rs));
                };
                if b.value == 0.0 {
                    let d = Diagnostic::error(codes::DIVISION_BY_ZERO, rs, "division by zero")
                        .with_primary_label("this is zero")
                        .with_label(ls, format!("dividing this ({})", fmt_value(&l, self.units)));
                    return Err(self.report(d));
                }
                match (&l, op) {
                    (Value::Number(a), BinOp::Div) => {
                        let dim = self.dim_op(a.dim, b.dim, false, span)?;
                        self.finite(Number::new(a.value / b.value, dim), span)
                    }
                    (Value::Number(a), _) => {
                        if a.dim != b.dim {
                            return Err(self.mismatch(op, *a, b, ls, rs));
                        }
                        let v = a.value - b.value * (a.value / b.value).floor();
                        self.finite(Number::new(v, a.dim), span)
                    }
                    (Value::Point(p), BinOp::Div) => {
                        let mut out = Vec::with_capacity(p.len());
                        for c in p {
                            let dim = self.dim_op(c.dim, b.dim, false, span)?;
                            out.push(Number::new(c.value / b.value, dim));
                        }
                        self.finite_point(out, span)
                    }
                    _ => Err(self.bad_operands(op, &l, &r, ls, rs)),
                }
            }
            BinOp::And | BinOp::Or => unreachable!("handled above"),
        }
    }

    fn finite_point(&mut self, p: Vec<Number>, span: Span) -> R<Value> {
        for n in &p {
            self.finite(*n, span)?;
        }
        Ok(Value::Point(p))
    }

    /// In point arithmetic a plain component next to a length is a length.
    fn coerce_pair(&mut self, a: Number, b: Number, ls: Span, rs: Span) -> (Number, Number) {
        let to_len =
            |n: Number, u: crate::units::Unit| Number::new(n.value * u.to_si(), Dim::LENGTH);
        match (a.dim, b.dim) {
            (Dim::LENGTH, d) if d.is_none() => {
                self.note_length(rs);
                (a, to_len(b, self.units))
            }
            (d, Dim::LENGTH) if d.is_none() => {
                self.note_length(ls);
                (to_len(a, self.units), b)
            }
            _ => (a, b),
        }
    }

    fn dim_op(&mut self, a: Dim, b: Dim, times: bool, span: Span) -> R<Dim> {
        let f = |x: i8, y: i8| {
            if times {
                x.checked_add(y)
            } else {
                x.checked_sub(y)
            }
        };
        match (
            f(a.length, b.length),
            f(a.angle, b.angle),
            f(a.time, b.time),
        ) {
            (Some(l), Some(an), Some(t)) if l.abs() <= 12 && an.abs() <= 12 && t.abs() <= 12 => {
                Ok(Dim::new(l, an, t))
            }
            _ => {
                let msg = "the dimension of this product is out of range";
                let d = Diagnostic::error(codes::WRONG_DIMENSION, span, msg)
                    .with_note("exponents of length, angle and time are limited to ±12");
                Err(self.report(d))
            }
        }
    }

    fn equal(&mut self, l: &Value, r: &Value, ls: Span, rs: Span, op: Span) -> R<bool> {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-9);
        match (l, r) {
            (Value::Number(a), Value::Number(b)) => {
                if a.dim != b.dim {
                    return Err(self.mismatch(BinOp::Eq, *a, *b, ls, rs));
                }
                Ok(close(a.value, b.value))
            }
            (Value::Bool(a), Value::Bool(b)) => Ok(a == b),
            (Value::Str(a), Value::Str(b)) => Ok(a == b),
            (Value::Point(a), Value::Point(b)) if a.len() == b.len() => {
                let mut all = true;
                for (x, y) in a.iter().zip(b) {
                    let (x, y) = self.coerce_pair(*x, *y, ls, rs);
                    if x.dim != y.dim {
                        return Err(self.mismatch(BinOp::Eq, x, y, ls, rs));
                    }
                    all &= close(x.value, y.value);
                }
                Ok(all)
            }
            _ => {
                let _ = op;
                Err(self.bad_operands(BinOp::Eq, l, r, ls, rs))
            }
        }
    }
}
