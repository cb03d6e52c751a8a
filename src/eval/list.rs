//! Lists: indexing (`pts[i]`) and loops over their items (`for p in pts { ... }`).
//!
//! Items are numbered from 0. An index is a plain whole number inside the list
//! (`E0213` otherwise); indexing or looping over something that is not a list is
//! `E0214`. A loop over a list charges its length to the iteration budget up front,
//! like a loop over a range.

use super::context::{Ctx, R};
use super::value::{fmt_value, Value};
use crate::diag::{codes, Diagnostic};
use crate::span::Spanned;
use crate::syntax::ast::{Block, Expr};

impl Ctx {
    /// `base[index]`.
    pub fn index(&mut self, base: &Expr, index: &Expr) -> R<Value> {
        let b = self.eval(base);
        let i = self.eval(index);
        let (b, i) = (b?, i?);
        let Value::List(items) = b else {
            let mut d = Diagnostic::error(
                codes::NOT_A_LIST,
                base.span,
                format!("only a list can be indexed, this is {}", b.kind()),
            )
            .with_primary_label(format!("this is {}", fmt_value(&b, self.units)));
            if matches!(b, Value::Point(_)) {
                d = d.with_help("a point's components are `.x`, `.y` and `.z`");
            }
            return Err(self.report(d));
        };
        let n = items.len();
        let k = match i {
            Value::Number(k) if k.dim.is_none() => k.value,
            other => {
                let d = Diagnostic::error(
                    codes::WRONG_TYPE,
                    index.span,
                    format!("an index is a plain whole number, found {}", other.kind()),
                )
                .with_primary_label(format!("this is {}", fmt_value(&other, self.units)));
                return Err(self.report(d));
            }
        };
        if k.fract() == 0.0 && k >= 0.0 && k < n as f64 {
            return Ok(items[k as usize].clone());
        }
        let range = match n {
            0 => "the list is empty".to_string(),
            1 => "the only item is `[0]`".to_string(),
            _ => format!("the items are `[0]` to `[{}]`", n - 1),
        };
        let what = if k.fract() != 0.0 {
            "is not a whole number"
        } else if k < 0.0 {
            "is negative"
        } else {
            "is past the end of the list"
        };
        let shown = super::value::fmt_float(k);
        let d = Diagnostic::error(
            codes::INDEX_OUT_OF_RANGE,
            index.span,
            format!("index {shown} {what}"),
        )
        .with_primary_label(format!("index {shown}"))
        .with_label(
            base.span,
            format!("a list of {n} item{}", if n == 1 { "" } else { "s" }),
        )
        .with_help(format!(
            "{range}; items are numbered from 0 (`len(list)` counts them)"
        ));
        Err(self.report(d))
    }

    /// `for var in list { body }`.
    pub fn for_each(&mut self, var: &Spanned<String>, list: &Expr, body: &Block) -> R<()> {
        let v = self.eval(list)?;
        let items = match v {
            Value::List(items) => items,
            other => {
                let mut d = Diagnostic::error(
                    codes::NOT_A_LIST,
                    list.span,
                    format!(
                        "a `for` loop runs over a list or a range, found {}",
                        other.kind()
                    ),
                )
                .with_primary_label(format!("this is {}", fmt_value(&other, self.units)));
                d = d.with_help(match other {
                    Value::Number(_) => "to count, loop over a range: `for i in 0..n`",
                    _ => "loop over a list `[a, b, c]` or a range `a..b`",
                });
                return Err(self.report(d));
            }
        };
        let left = self
            .limits
            .max_iterations
            .saturating_sub(self.counts.iterations);
        if items.len() as u64 > left {
            let d = Diagnostic::error(
                codes::TOO_MANY_ITERATIONS,
                list.span,
                format!(
                    "this loop would run past the limit of {} loop iterations in total",
                    self.limits.max_iterations
                ),
            )
            .with_primary_label(format!("{} items", items.len()));
            return Err(self.abort(d));
        }
        self.counts.iterations += items.len() as u64;
        for item in items {
            self.scopes.push();
            self.bind(var, Some(item));
            let r = self.exec_stmts(&body.stmts);
            self.scopes.pop();
            r?;
        }
        Ok(())
    }
}
