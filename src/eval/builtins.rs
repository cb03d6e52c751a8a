//! Built-in functions and their dimension rules.
//!
//! `sin cos tan` take angles and give plain numbers; `asin acos atan` the reverse;
//! `atan2(y, x)` takes two values of one dimension and gives an angle; `sqrt` halves
//! the exponents; `abs min max clamp hypot` keep the (common) dimension; `floor ceil
//! round` take plain numbers (divide by a unit first: `floor(x / 1mm)`); `pow(x, n)`
//! multiplies exponents by an integer `n`; `lerp(a, b, t)` mixes numbers or points;
//! `len` counts the items of a list or the components of a point.

use super::context::{Ctx, Stop, R};
use super::value::{fmt_number, with_article, Number, Value};
use crate::diag::{codes, did_you_mean, Diagnostic};
use crate::span::{Span, Spanned};
use crate::syntax::ast::Expr;
use crate::units::Dim;

/// Every built-in function with its arity (`None` = one or more).
pub const BUILTINS: &[(&str, Option<usize>)] = &[
    ("sin", Some(1)),
    ("cos", Some(1)),
    ("tan", Some(1)),
    ("asin", Some(1)),
    ("acos", Some(1)),
    ("atan", Some(1)),
    ("atan2", Some(2)),
    ("sqrt", Some(1)),
    ("abs", Some(1)),
    ("min", None),
    ("max", None),
    ("floor", Some(1)),
    ("ceil", Some(1)),
    ("round", Some(1)),
    ("pow", Some(2)),
    ("hypot", Some(2)),
    ("clamp", Some(3)),
    ("lerp", Some(3)),
    ("len", Some(1)),
];

/// True if `name` is a built-in function.
pub fn is_builtin(name: &str) -> bool {
    BUILTINS.iter().any(|(n, _)| *n == name)
}

type Arg = (Value, Span);

impl Ctx {
    /// Calls the built-in `func` with `args`.
    pub fn call_builtin(&mut self, func: &Spanned<String>, args: &[Expr], span: Span) -> R<Value> {
        let name = func.node.as_str();
        let Some(&(_, arity)) = BUILTINS.iter().find(|(n, _)| *n == name) else {
            let mut d = Diagnostic::error(
                codes::UNKNOWN_FUNCTION,
                func.span,
                format!("unknown function `{name}`"),
            );
            if let Some(best) = did_you_mean(name, BUILTINS.iter().map(|(n, _)| *n)) {
                d = d.with_help(format!("did you mean `{best}`?"));
            } else if self.pattern_visible(name) {
                d = d.with_help(format!(
                    "`{name}` is a pattern: call it on its own line, not inside an expression"
                ));
            } else {
                let all: Vec<&str> = BUILTINS.iter().map(|(n, _)| *n).collect();
                d = d.with_note(format!("the functions are: {}", all.join(", ")));
            }
            return Err(self.report(d));
        };
        let ok = match arity {
            Some(n) => args.len() == n,
            None => !args.is_empty(),
        };
        if !ok {
            let want = match arity {
                Some(1) => "1 argument".to_string(),
                Some(n) => format!("{n} arguments"),
                None => "at least 1 argument".to_string(),
            };
            let msg = format!("`{name}` takes {want}, found {}", args.len());
            return Err(self.error(codes::FUNCTION_ARITY, span, msg));
        }
        let mut vals = Vec::with_capacity(args.len());
        let mut failed = false;
        for a in args {
            match self.eval(a) {
                Ok(v) => vals.push((v, a.span)),
                Err(Stop::Abort) => return Err(Stop::Abort),
                Err(Stop::Skip) => failed = true,
            }
        }
        if failed {
            return Err(Stop::Skip);
        }
        let out = self.apply(name, &vals, span)?;
        match out {
            Value::Number(n) => self.finite(n, span),
            v => Ok(v),
        }
    }

    fn num(&mut self, name: &str, a: &Arg) -> R<Number> {
        match &a.0 {
            Value::Number(n) => Ok(*n),
            v => {
                let msg = format!("`{name}` expects a number, found {}", v.kind());
                Err(self.error(codes::WRONG_TYPE, a.1, msg))
            }
        }
    }

    fn num_dim(&mut self, name: &str, a: &Arg, dim: Dim) -> R<f64> {
        let n = self.num(name, a)?;
        if n.dim == dim {
            Ok(n.value)
        } else {
            Err(self.wrong_dim(n, dim, a.1))
        }
    }

    /// All numbers of one dimension (the first argument's).
    fn same_dim(&mut self, name: &str, args: &[Arg]) -> R<Vec<Number>> {
        let mut out: Vec<Number> = Vec::with_capacity(args.len());
        for a in args {
            let n = self.num(name, a)?;
            if let Some(first) = out.first() {
                if first.dim != n.dim {
                    let d = Diagnostic::error(
                        codes::DIMENSION_MISMATCH,
                        args[0].1,
                        format!("`{name}` needs arguments of one dimension"),
                    )
                    .with_primary_label(format!(
                        "this is {} ({})",
                        with_article(&first.dim.to_string()),
                        fmt_number(*first, self.units)
                    ))
                    .with_label(
                        a.1,
                        format!(
                            "this is {} ({})",
                            with_article(&n.dim.to_string()),
                            fmt_number(n, self.units)
                        ),
                    );
                    return Err(self.report(d));
                }
            }
            out.push(n);
        }
        Ok(out)
    }

    fn domain(&mut self, span: Span, msg: String) -> Stop {
        let d = Diagnostic::error(codes::NOT_FINITE, span, msg)
            .with_help("the result would not be a finite number");
        self.report(d)
    }

    fn apply(&mut self, name: &str, a: &[Arg], span: Span) -> R<Value> {
        let plain = |v: f64| Ok(Value::Number(Number::plain(v)));
        let angle = |v: f64| Ok(Value::Number(Number::new(v, Dim::ANGLE)));
        match name {
            "sin" | "cos" | "tan" => {
                let x = self.num_dim(name, &a[0], Dim::ANGLE)?;
                plain(match name {
                    "sin" => x.sin(),
                    "cos" => x.cos(),
                    _ => x.tan(),
                })
            }
            "asin" | "acos" => {
                let x = self.num_dim(name, &a[0], Dim::NONE)?;
                if !(-1.0..=1.0).contains(&x) {
                    return Err(self.domain(
                        a[0].1,
                        format!("`{name}` needs a value from -1 to 1, found {x}"),
                    ));
                }
                angle(if name == "asin" { x.asin() } else { x.acos() })
            }
            "atan" => {
                let x = self.num_dim(name, &a[0], Dim::NONE)?;
                angle(x.atan())
            }
            "atan2" | "hypot" => {
                let v = self.same_dim(name, a)?;
                if name == "atan2" {
                    angle(v[0].value.atan2(v[1].value))
                } else {
                    Ok(Value::Number(Number::new(
                        v[0].value.hypot(v[1].value),
                        v[0].dim,
                    )))
                }
            }
            "sqrt" => {
                let n = self.num(name, &a[0])?;
                let Some(dim) = n.dim.sqrt() else {
                    let msg = format!(
                        "cannot take the square root of {}",
                        with_article(&n.dim.to_string())
                    );
                    let d = Diagnostic::error(codes::WRONG_DIMENSION, a[0].1, msg)
                        .with_note("a square root halves the exponents, so they must be even (e.g. a length² gives a length)");
                    return Err(self.report(d));
                };
                if n.value < 0.0 {
                    return Err(self.domain(a[0].1, "square root of a negative number".into()));
                }
                Ok(Value::Number(Number::new(n.value.sqrt(), dim)))
            }
            "abs" => {
                let n = self.num(name, &a[0])?;
                Ok(Value::Number(Number::new(n.value.abs(), n.dim)))
            }
            "min" | "max" => {
                let v = self.same_dim(name, a)?;
                let pick = v.iter().copied().reduce(|x, y| {
                    if (name == "min") == (y.value < x.value) {
                        y
                    } else {
                        x
                    }
                });
                Ok(Value::Number(pick.expect("at least one argument")))
            }
            "clamp" => {
                let v = self.same_dim(name, a)?;
                let (x, lo, hi) = (v[0], v[1], v[2]);
                if lo.value > hi.value {
                    let d = Diagnostic::error(
                        codes::WRONG_TYPE,
                        a[1].1,
                        "`clamp` needs its lower bound at most its upper bound",
                    )
                    .with_label(a[2].1, "upper bound");
                    return Err(self.report(d));
                }
                Ok(Value::Number(Number::new(
                    x.value.clamp(lo.value, hi.value),
                    x.dim,
                )))
            }
            "floor" | "ceil" | "round" => {
                let n = self.num(name, &a[0])?;
                if !n.dim.is_none() {
                    let d = Diagnostic::error(
                        codes::WRONG_DIMENSION,
                        a[0].1,
                        format!(
                            "`{name}` expects a plain number, found {}",
                            with_article(&n.dim.to_string())
                        ),
                    )
                    .with_help(format!(
                        "divide by a unit first, e.g. `{name}(x / 1mm) * 1mm`"
                    ));
                    return Err(self.report(d));
                }
                plain(match name {
                    "floor" => n.value.floor(),
                    "ceil" => n.value.ceil(),
                    _ => n.value.round(),
                })
            }
            "pow" => {
                let x = self.num(name, &a[0])?;
                let e = self.num_dim(name, &a[1], Dim::NONE)?;
                let dim = if x.dim.is_none() {
                    Dim::NONE
                } else {
                    let ok = e.fract() == 0.0 && e.abs() <= 6.0;
                    if !ok {
                        let d = Diagnostic::error(
                            codes::WRONG_DIMENSION,
                            a[1].1,
                            "`pow` of a value with a unit needs a whole exponent from -6 to 6",
                        )
                        .with_label(
                            a[0].1,
                            format!("this is {}", with_article(&x.dim.to_string())),
                        );
                        return Err(self.report(d));
                    }
                    let k = e as i8;
                    Dim::new(x.dim.length * k, x.dim.angle * k, x.dim.time * k)
                };
                Ok(Value::Number(Number::new(x.value.powf(e), dim)))
            }
            "lerp" => {
                let t = self.num_dim(name, &a[2], Dim::NONE)?;
                match (&a[0].0, &a[1].0) {
                    (Value::Point(p), Value::Point(q)) if p.len() == q.len() => {
                        let mut out = Vec::with_capacity(p.len());
                        for (x, y) in p.iter().zip(q) {
                            let (x, y) = self.lerp_pair(*x, *y, a)?;
                            out.push(Number::new(x.value + (y.value - x.value) * t, x.dim));
                        }
                        Ok(Value::Point(out))
                    }
                    _ => {
                        let v = self.same_dim(name, &a[..2])?;
                        Ok(Value::Number(Number::new(
                            v[0].value + (v[1].value - v[0].value) * t,
                            v[0].dim,
                        )))
                    }
                }
            }
            "len" => match &a[0].0 {
                Value::List(items) => plain(items.len() as f64),
                Value::Point(c) => plain(c.len() as f64),
                v => {
                    let msg = format!("`len` expects a list or a point, found {}", v.kind());
                    Err(self.error(codes::WRONG_TYPE, a[0].1, msg))
                }
            },
            _ => {
                let _ = span;
                unreachable!("every name in BUILTINS is handled")
            }
        }
    }

    fn lerp_pair(&mut self, x: Number, y: Number, a: &[Arg]) -> R<(Number, Number)> {
        let u = self.units.to_si();
        let (x, y) = match (x.dim, y.dim) {
            (Dim::LENGTH, d) if d.is_none() => (x, Number::new(y.value * u, Dim::LENGTH)),
            (d, Dim::LENGTH) if d.is_none() => (Number::new(x.value * u, Dim::LENGTH), y),
            _ => (x, y),
        };
        if x.dim != y.dim {
            return Err(self.mismatch(crate::syntax::ast::BinOp::Sub, x, y, a[0].1, a[1].1));
        }
        Ok((x, y))
    }
}
