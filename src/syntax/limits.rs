//! Limits that keep hostile or generated input from exhausting the stack.
//!
//! The parser and every later stage walk expressions recursively, so the depth of an
//! expression must stay bounded. Two guards, both reported as `E0114`:
//!
//! - before parsing, a line (statement) with more than [`MAX_LINE_OPERATORS`] operator
//!   tokens is replaced by error tokens: no AST is built for it at all;
//! - after parsing, an expression nested deeper than [`MAX_EXPR_DEPTH`] (operators,
//!   brackets, field accesses) turns its statement into an `Error` statement.
//!
//! Real programs stay far below both (a long point list has many operators but little
//! depth, and the line limit counts only up to the next newline).

use super::ast::*;
use super::lexer::Token;
use crate::diag::{codes, Diagnostic};
use crate::span::{Span, Spanned};

/// Operator tokens allowed in one line before it is rejected unparsed.
pub const MAX_LINE_OPERATORS: usize = 5000;
/// Deepest expression nesting allowed.
pub const MAX_EXPR_DEPTH: usize = 256;

fn is_operator(t: &Token) -> bool {
    matches!(
        t,
        Token::Plus
            | Token::Minus
            | Token::Star
            | Token::Slash
            | Token::Percent
            | Token::Bang
            | Token::AndAnd
            | Token::OrOr
            | Token::EqEq
            | Token::NotEq
            | Token::Lt
            | Token::Le
            | Token::Gt
            | Token::Ge
            | Token::Dot
            | Token::LParen
            | Token::LBracket
    )
}

/// Replaces every line with too many operators by error tokens (braces kept, so the
/// stream stays balanced), reporting each such line once.
pub fn limit_lines(tokens: &mut Vec<(Token<'_>, Span)>, diagnostics: &mut Vec<Diagnostic>) {
    let mut start = 0;
    let mut i = 0;
    let mut bad = Vec::new();
    while i <= tokens.len() {
        let end_of_line = i == tokens.len() || matches!(tokens[i].0, Token::Newline | Token::Semi);
        if end_of_line {
            let ops = tokens[start..i]
                .iter()
                .filter(|(t, _)| is_operator(t))
                .count();
            if ops > MAX_LINE_OPERATORS {
                bad.push((start, i));
            }
            start = i + 1;
        }
        i += 1;
    }
    for &(start, end) in bad.iter().rev() {
        let span = tokens[start].1.to(tokens[end - 1].1);
        diagnostics.push(
            Diagnostic::error(
                codes::TOO_COMPLEX,
                span,
                format!("line too complex: more than {MAX_LINE_OPERATORS} operators"),
            )
            .with_primary_label("this line")
            .with_help("split the computation over several `let` statements"),
        );
        let mut replaced: Vec<(Token, Span)> = Vec::new();
        for (t, s) in tokens.drain(start..end) {
            match t {
                Token::LBrace | Token::RBrace => replaced.push((t, s)),
                _ => match replaced.last_mut() {
                    Some((Token::Error, last)) => *last = last.to(s),
                    _ => replaced.push((Token::Error, s)),
                },
            }
        }
        tokens.splice(start..start, replaced);
    }
}

/// Turns statements holding an over-deep expression into `Error` statements.
pub fn limit_depth(program: &mut Program, diagnostics: &mut Vec<Diagnostic>) {
    for s in &mut program.items {
        stmt(s, diagnostics);
    }
}

fn block(b: &mut Block, diagnostics: &mut Vec<Diagnostic>) {
    for s in &mut b.stmts {
        stmt(s, diagnostics);
    }
}

fn stmt(s: &mut Stmt, diagnostics: &mut Vec<Diagnostic>) {
    let mut exprs: Vec<&Expr> = Vec::new();
    let mut blocks: Vec<&mut Block> = Vec::new();
    match &mut s.node {
        StmtKind::Settings { args, .. } => exprs.extend(args.iter().map(|a| &a.value)),
        StmtKind::Let { value, .. } => exprs.push(value),
        StmtKind::For {
            start,
            end,
            step,
            body,
            ..
        } => {
            exprs.extend([&*start, &*end]);
            exprs.extend(step.as_ref());
            blocks.push(body);
        }
        StmtKind::If {
            cond,
            then,
            otherwise,
        } => {
            exprs.push(cond);
            blocks.push(then);
            blocks.extend(otherwise.as_mut());
        }
        StmtKind::Pattern { params, body, .. } => {
            exprs.extend(params.iter().filter_map(|p| p.default.as_ref()));
            blocks.push(body);
        }
        StmtKind::Call { args, .. } => exprs.extend(args.iter().map(|a| match a {
            CallArg::Positional(e) => e,
            CallArg::Named(n) => &n.value,
        })),
        StmtKind::Transform { transform, body } => {
            match &transform.node {
                Transform::Translate(d) => exprs.push(d),
                Transform::Rotate { angle, about } | Transform::Mirror { angle, about } => {
                    exprs.push(angle);
                    exprs.extend(about.as_ref());
                }
                Transform::Scale { factor, about } => {
                    exprs.push(factor);
                    exprs.extend(about.as_ref());
                }
            }
            blocks.push(body);
        }
        StmtKind::Cut {
            geometry,
            overrides,
        } => {
            match &geometry.node {
                Geometry::Line { from, to } => exprs.extend([from, to]),
                Geometry::ArcCenter {
                    center,
                    radius,
                    start,
                    end,
                    ..
                } => exprs.extend([center, radius, start, end]),
                Geometry::ArcPoints {
                    from, to, radius, ..
                } => exprs.extend([from, to, radius]),
                Geometry::Polyline(p) => exprs.push(p),
                Geometry::Error => {}
            }
            exprs.extend(overrides.iter().map(|a| &a.value));
        }
        StmtKind::Block(b) => blocks.push(b),
        StmtKind::Units(_) | StmtKind::Skills(_) | StmtKind::Use { .. } | StmtKind::Error => {}
    }
    let too_deep = exprs
        .iter()
        .find(|e| depth(e, 0) > MAX_EXPR_DEPTH)
        .map(|e| e.span);
    if let Some(span) = too_deep {
        diagnostics.push(
            Diagnostic::error(
                codes::TOO_COMPLEX,
                span,
                format!("expression nested too deeply: more than {MAX_EXPR_DEPTH} levels"),
            )
            .with_primary_label("this expression")
            .with_help("split it over several `let` statements"),
        );
        drop(blocks);
        *s = Spanned::new(StmtKind::Error, s.span);
        return;
    }
    for b in blocks {
        block(b, diagnostics);
    }
}

/// Depth of `e`, stopping early once past the limit (so the walk stays shallow).
fn depth(e: &Expr, at: usize) -> usize {
    if at > MAX_EXPR_DEPTH {
        return at;
    }
    let next = at + 1;
    match &e.node {
        ExprKind::Number { .. }
        | ExprKind::Bool(_)
        | ExprKind::Str(_)
        | ExprKind::Var(_)
        | ExprKind::Error => next,
        ExprKind::Tuple(items) | ExprKind::List(items) => {
            items.iter().map(|i| depth(i, next)).max().unwrap_or(next)
        }
        ExprKind::Call { args, .. } => args.iter().map(|i| depth(i, next)).max().unwrap_or(next),
        ExprKind::Unary { operand, .. } => depth(operand, next),
        ExprKind::Binary { lhs, rhs, .. } => depth(lhs, next).max(depth(rhs, next)),
        ExprKind::Field { base, .. } => depth(base, next),
    }
}
