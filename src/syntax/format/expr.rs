//! Expressions to documents: operators, literals, and the bracketed lists that wrap.
//!
//! Operators get a space on each side (`a + b`, `x >= 0`), unary ones none (`-x`).
//! Parentheses are kept where the source has them (a doubled pair becomes one) and
//! added where precedence needs them, never removed otherwise. A bracketed list (call
//! arguments, points, lists, parameters) is one group: on one line when it fits the
//! width, otherwise one item per line, indented, with a trailing comma.

use super::doc::{concat, group, if_break, line, nest, nil, softline, text, tight, Doc};
use super::print::Printer;
use super::INDENT;
use crate::eval::expr_errors::op_str;
use crate::span::Span;
use crate::syntax::ast::{BinOp, CallArg, Expr, ExprKind, NamedArg, UnOp};

/// How tightly an expression binds: operands looser than their operator need `( )`.
fn precedence(e: &ExprKind) -> u8 {
    match e {
        ExprKind::Binary { op, .. } => match op.node {
            BinOp::Or => 1,
            BinOp::And => 2,
            BinOp::Eq | BinOp::Ne | BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge => 3,
            BinOp::Add | BinOp::Sub => 4,
            BinOp::Mul | BinOp::Div | BinOp::Rem => 5,
        },
        ExprKind::Unary { .. } => 6,
        ExprKind::Field { .. } | ExprKind::Index { .. } => 7,
        _ => 8,
    }
}

impl<'s> Printer<'s> {
    /// The comments before `pos`, inside an expression: `/* */` ones followed by a
    /// space, `//` ones by a line break (inside brackets, where a newline is free).
    pub(super) fn inline_comments(&mut self, pos: u32) -> Doc<'s> {
        let mut parts = Vec::new();
        while let Some(c) = self.comment_before(pos) {
            let d = self.take(&c);
            let multiline = self.slice(c.start, c.end).contains('\n');
            parts.push(d);
            parts.push(if c.line || multiline {
                Doc::Hard
            } else {
                text(" ")
            });
        }
        concat(parts)
    }

    /// The literal token starting at or after `pos`, as written.
    pub(super) fn literal(&self, pos: u32) -> Doc<'s> {
        let lits = &self.trivia.literals;
        let i = lits.partition_point(|&(s, _)| s < pos);
        match lits.get(i) {
            Some(&(s, e)) => text(self.slice(s, e)),
            None => nil(),
        }
    }

    /// An expression, with the comments before it.
    pub(super) fn expr(&mut self, e: &'s Expr) -> Doc<'s> {
        self.expr_in(e, 0)
    }

    /// An expression in a place that needs binding power `min`.
    fn expr_in(&mut self, e: &'s Expr, min: u8) -> Doc<'s> {
        let lead = self.inline_comments(e.span.start);
        let inner = self.inner_start(e);
        let parens = precedence(&e.node) < min || inner.is_some_and(|s| s > e.span.start);
        if !parens {
            return concat(vec![lead, self.bare(e)]);
        }
        let open = inner.unwrap_or(e.span.start);
        let after_open = self.inline_comments(open);
        let body = self.bare(e);
        let before_close = self.inline_comments(e.span.end);
        concat(vec![
            lead,
            text("("),
            after_open,
            body,
            before_close,
            text(")"),
        ])
    }

    /// Where the expression proper starts: its span includes the parentheses written
    /// around it, so a span that starts before its first token means `( )` (None when
    /// that cannot be told, for points, which print their own).
    fn inner_start(&self, e: &'s Expr) -> Option<u32> {
        let first = match &e.node {
            ExprKind::Binary { lhs, .. } => lhs.span.start,
            ExprKind::Unary { op, .. } => op.span.start,
            ExprKind::Field { base, .. } | ExprKind::Index { base, .. } => base.span.start,
            ExprKind::Call { func, .. } => func.span.start,
            ExprKind::Tuple(_) | ExprKind::Error => return None,
            _ => {
                let b = self.src.as_bytes()[e.span.start as usize];
                if b != b'(' {
                    return Some(e.span.start);
                }
                // `(x)`: the token inside, after the parentheses and any comments.
                return self.first_token_after_parens(e.span);
            }
        };
        Some(first)
    }

    /// The position of the first token inside the leading `(`s of `span`.
    fn first_token_after_parens(&self, span: Span) -> Option<u32> {
        let comments = &self.trivia.comments;
        let bytes = self.src.as_bytes();
        let mut pos = span.start as usize;
        while pos < span.end as usize {
            match bytes[pos] {
                b'(' | b' ' | b'\t' | b'\r' | b'\n' => pos += 1,
                _ => match comments.binary_search_by_key(&(pos as u32), |c| c.start) {
                    Ok(k) => pos = comments[k].end as usize,
                    Err(_) => break,
                },
            }
        }
        Some(pos as u32)
    }

    /// The expression without its own parentheses.
    fn bare(&mut self, e: &'s Expr) -> Doc<'s> {
        match &e.node {
            ExprKind::Number { .. } | ExprKind::Str(_) => self.literal(e.span.start),
            ExprKind::Bool(b) => text(if *b { "true" } else { "false" }),
            ExprKind::Var(name) => text(name.as_str()),
            ExprKind::Tuple(items) => {
                let shape = Shape {
                    open: e.span.start,
                    close: e.span.end - 1,
                    comma: items.len() == 1,
                    point: true,
                };
                self.seq(("(", ")"), items, shape, |p, x| p.expr(x))
            }
            ExprKind::List(items) => {
                let shape = Shape::new(e.span.start, e.span.end - 1);
                self.seq(("[", "]"), items, shape, |p, x| p.expr(x))
            }
            ExprKind::Call { func, args } => {
                let shape = Shape::new(func.span.end, e.span.end - 1);
                concat(vec![
                    text(func.node.as_str()),
                    self.seq(("(", ")"), args, shape, |p, x| p.expr(x)),
                ])
            }
            ExprKind::Unary { op, operand } => {
                let sign = if op.node == UnOp::Neg { "-" } else { "!" };
                concat(vec![text(sign), self.expr_in(operand, 6)])
            }
            ExprKind::Binary { op, lhs, rhs } => {
                let p = precedence(&e.node);
                // Comparisons do not chain: both sides bind tighter.
                let left = if p == 3 { p + 1 } else { p };
                concat(vec![
                    self.expr_in(lhs, left),
                    text(" "),
                    text(op_str(op.node)),
                    text(" "),
                    self.expr_in(rhs, p + 1),
                ])
            }
            ExprKind::Field { base, field } => concat(vec![
                self.expr_in(base, 7),
                text("."),
                text(field.node.as_str()),
            ]),
            ExprKind::Index { base, index } => concat(vec![
                self.expr_in(base, 7),
                text("["),
                self.expr(index),
                text("]"),
            ]),
            ExprKind::Error => text(self.slice(e.span.start, e.span.end)),
        }
    }

    /// `name=value`.
    pub(super) fn named(&mut self, a: &'s NamedArg) -> Doc<'s> {
        concat(vec![
            self.inline_comments(a.name.span.start),
            text(a.name.node.as_str()),
            text("="),
            self.expr(&a.value),
        ])
    }

    /// A pattern call's arguments, positional and named.
    pub(super) fn call_args(&mut self, args: &'s [CallArg], open: u32, close: u32) -> Doc<'s> {
        self.seq(("(", ")"), args, Shape::new(open, close), |p, a| match a {
            CallArg::Positional(e) => p.expr(e),
            CallArg::Named(n) => p.named(n),
        })
    }

    /// A bracketed, comma-separated group that wraps one item per line: when it does
    /// not fit, when a comment needs it, or when the source breaks the line right after
    /// the opening bracket (the author's choice is kept, as prettier does for objects).
    pub(super) fn seq<T: Spanned>(
        &mut self,
        (open, close_text): (&'static str, &'static str),
        items: &'s [T],
        shape: Shape,
        mut print: impl FnMut(&mut Self, &'s T) -> Doc<'s>,
    ) -> Doc<'s> {
        let close = shape.close;
        if items.is_empty() {
            let inside = self.inline_comments(close);
            return group(concat(vec![text(open), inside, text(close_text)]));
        }
        let first = items[0].span_of().start;
        let kept_broken = shape.open < first && self.slice(shape.open, first).contains('\n');
        let mut inner = vec![softline()];
        if kept_broken {
            inner.push(Doc::BreakParent);
        }
        let mut prev_end = 0;
        for (i, it) in items.iter().enumerate() {
            let span = it.span_of();
            if i > 0 {
                inner.push(text(","));
                while let Some(c) = self.trailing_before(prev_end, span.start) {
                    inner.push(self.take_trailing(&c));
                }
                inner.push(line());
            }
            inner.push(print(self, it));
            prev_end = span.end;
        }
        inner.push(if shape.comma {
            text(",")
        } else {
            if_break(text(","), nil())
        });
        while let Some(c) = self.trailing_before(prev_end, close) {
            inner.push(self.take_trailing(&c));
        }
        while let Some(c) = self.comment_before(close) {
            inner.push(Doc::Hard);
            inner.push(self.take(&c));
            inner.push(Doc::BreakParent);
        }
        let d = concat(vec![
            text(open),
            nest(INDENT, concat(inner)),
            softline(),
            text(close_text),
        ]);
        // A point is short: breaking it to fit a long line helps nothing.
        if shape.point {
            tight(d)
        } else {
            group(d)
        }
    }
}

/// Where a bracketed list is and how it prints.
pub(super) struct Shape {
    /// Position of (or just before) the opening bracket.
    pub open: u32,
    /// Position of the closing bracket.
    pub close: u32,
    /// Always a trailing comma (a one-point tuple `(x,)` needs it).
    pub comma: bool,
    /// A point: never broken for the width.
    pub point: bool,
}

impl Shape {
    /// A list that wraps for the width, trailing comma only when broken.
    pub fn new(open: u32, close: u32) -> Self {
        Shape {
            open,
            close,
            comma: false,
            point: false,
        }
    }
}

/// The span of a list item.
pub(super) trait Spanned {
    /// From its first to its last token.
    fn span_of(&self) -> Span;
}

impl Spanned for Expr {
    fn span_of(&self) -> Span {
        self.span
    }
}

impl Spanned for CallArg {
    fn span_of(&self) -> Span {
        match self {
            CallArg::Positional(e) => e.span,
            CallArg::Named(n) => n.name.span.to(n.value.span),
        }
    }
}

impl Spanned for crate::syntax::ast::Param {
    fn span_of(&self) -> Span {
        match &self.default {
            Some(d) => self.name.span.to(d.span),
            None => self.name.span,
        }
    }
}
