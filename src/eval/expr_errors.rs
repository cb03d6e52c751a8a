//! The messages of expression evaluation: operands of the wrong kind and operands
//! whose dimensions do not combine, each showing both operands' spans, kinds and
//! values, with a help that names the missing unit where a plain number is the cause.

use super::context::{Ctx, Stop};
use super::value::{fmt_number, with_article, Number, Value};
use crate::diag::{codes, Diagnostic};
use crate::span::Span;
use crate::syntax::ast::BinOp;
use crate::units::Dim;

impl Ctx {
    pub(super) fn expected_bool(&mut self, v: &Value, span: Span, op: BinOp) -> Stop {
        let sym = if op == BinOp::And { "&&" } else { "||" };
        let msg = format!("`{sym}` expects booleans, found {}", v.kind());
        self.error(codes::WRONG_TYPE, span, msg)
    }

    pub(super) fn bad_operands(
        &mut self,
        op: BinOp,
        l: &Value,
        r: &Value,
        ls: Span,
        rs: Span,
    ) -> Stop {
        let d = Diagnostic::error(
            codes::WRONG_TYPE,
            ls,
            format!(
                "`{}` cannot combine {} and {}",
                op_str(op),
                l.kind(),
                r.kind()
            ),
        )
        .with_primary_label(format!("this is {}", l.kind()))
        .with_label(rs, format!("this is {}", r.kind()));
        self.report(d)
    }

    /// The dimension-mismatch error: both operands with their dimensions.
    pub fn mismatch(&mut self, op: BinOp, a: Number, b: Number, ls: Span, rs: Span) -> Stop {
        let verb = match op {
            BinOp::Add => "add",
            BinOp::Sub => "subtract",
            BinOp::Rem => "take the remainder of",
            _ => "compare",
        };
        let (ka, kb) = (a.dim.to_string(), b.dim.to_string());
        let mut d = Diagnostic::error(
            codes::DIMENSION_MISMATCH,
            ls,
            format!(
                "cannot {verb} {} and {}",
                with_article(&ka),
                with_article(&kb)
            ),
        )
        .with_primary_label(format!(
            "this is {} ({})",
            with_article(&ka),
            fmt_number(a, self.units)
        ))
        .with_label(
            rs,
            format!(
                "this is {} ({})",
                with_article(&kb),
                fmt_number(b, self.units)
            ),
        );
        let plain = if a.dim.is_none() {
            Some((a, b))
        } else if b.dim.is_none() {
            Some((b, a))
        } else {
            None
        };
        if let Some((p, other)) = plain {
            let unit = match other.dim {
                Dim::LENGTH => Some(self.units.to_string()),
                Dim::ANGLE => Some("deg".to_string()),
                Dim::SPEED => Some("mm/s".to_string()),
                Dim::TIME => Some("s".to_string()),
                _ => None,
            };
            if let Some(u) = unit {
                d = d.with_help(format!(
                    "a plain number is not {}; give it a unit, e.g. `{}{u}`",
                    with_article(&other.dim.to_string()),
                    super::value::fmt_float(p.value)
                ));
            }
        }
        self.report(d)
    }
}

/// The operator as written.
pub fn op_str(op: BinOp) -> &'static str {
    match op {
        BinOp::Or => "||",
        BinOp::And => "&&",
        BinOp::Eq => "==",
        BinOp::Ne => "!=",
        BinOp::Lt => "<",
        BinOp::Le => "<=",
        BinOp::Gt => ">",
        BinOp::Ge => ">=",
        BinOp::Add => "+",
        BinOp::Sub => "-",
        BinOp::Mul => "*",
        BinOp::Div => "/",
        BinOp::Rem => "%",
    }
}
