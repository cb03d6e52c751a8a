//! Warnings found by reading the program rather than running it: unused `let`
//! variables (`W0201`) and unused pattern parameters (`W0202`).
//!
//! Reading, not running, so that a name used only in a branch the program happens not
//! to take is still used. A name counts as used if it is mentioned anywhere it could be
//! seen: after a `let` in its block, anywhere in the file's patterns for a top-level
//! `let`, in the body or a later default for a parameter. Shadowing is ignored, so the
//! check may miss an unused name but never warns about a used one. Names starting
//! with `_` are exempt.

use crate::diag::{codes, Diagnostic};
use crate::syntax::ast::{
    Block, CallArg, Expr, ExprKind, Geometry, Program, Stmt, StmtKind, Transform,
};
use std::collections::HashMap;

/// Where each name is mentioned, as sorted byte offsets.
#[derive(Default)]
struct Uses<'a>(HashMap<&'a str, Vec<u32>>);

impl<'a> Uses<'a> {
    fn any_in(&self, name: &str, from: u32, to: u32) -> bool {
        self.0.get(name).is_some_and(|v| {
            let i = v.partition_point(|&o| o < from);
            v.get(i).is_some_and(|&o| o < to)
        })
    }

    fn expr(&mut self, e: &'a Expr) {
        match &e.node {
            ExprKind::Var(n) => self.0.entry(n.as_str()).or_default().push(e.span.start),
            ExprKind::Tuple(xs) | ExprKind::List(xs) => xs.iter().for_each(|x| self.expr(x)),
            ExprKind::Call { args, .. } => args.iter().for_each(|x| self.expr(x)),
            ExprKind::Unary { operand, .. } => self.expr(operand),
            ExprKind::Binary { lhs, rhs, .. } => {
                self.expr(lhs);
                self.expr(rhs);
            }
            ExprKind::Field { base, .. } => self.expr(base),
            ExprKind::Number { .. } | ExprKind::Bool(_) | ExprKind::Str(_) | ExprKind::Error => {}
        }
    }

    fn block(&mut self, b: &'a Block) {
        b.stmts.iter().for_each(|s| self.stmt(s));
    }

    fn stmt(&mut self, s: &'a Stmt) {
        match &s.node {
            StmtKind::Settings { args, .. } => args.iter().for_each(|a| self.expr(&a.value)),
            StmtKind::Let { value, .. } => self.expr(value),
            StmtKind::For {
                start,
                end,
                step,
                body,
                ..
            } => {
                self.expr(start);
                self.expr(end);
                if let Some(st) = step {
                    self.expr(st);
                }
                self.block(body);
            }
            StmtKind::If {
                cond,
                then,
                otherwise,
            } => {
                self.expr(cond);
                self.block(then);
                if let Some(b) = otherwise {
                    self.block(b);
                }
            }
            StmtKind::Pattern { params, body, .. } => {
                params
                    .iter()
                    .filter_map(|p| p.default.as_ref())
                    .for_each(|d| self.expr(d));
                self.block(body);
            }
            StmtKind::Call { args, .. } => args.iter().for_each(|a| match a {
                CallArg::Positional(e) => self.expr(e),
                CallArg::Named(n) => self.expr(&n.value),
            }),
            StmtKind::Transform { transform, body } => {
                match &transform.node {
                    Transform::Translate(e) => self.expr(e),
                    Transform::Rotate { angle: a, about }
                    | Transform::Mirror { angle: a, about } => {
                        self.expr(a);
                        about.iter().for_each(|e| self.expr(e));
                    }
                    Transform::Scale { factor, about } => {
                        self.expr(factor);
                        about.iter().for_each(|e| self.expr(e));
                    }
                }
                self.block(body);
            }
            StmtKind::Cut {
                geometry,
                overrides,
            } => {
                match &geometry.node {
                    Geometry::Line { from, to } => {
                        [from, to].into_iter().for_each(|e| self.expr(e))
                    }
                    Geometry::ArcCenter {
                        center,
                        radius,
                        start,
                        end,
                        ..
                    } => [center, radius, start, end]
                        .into_iter()
                        .for_each(|e| self.expr(e)),
                    Geometry::ArcPoints {
                        from, to, radius, ..
                    } => [from, to, radius].into_iter().for_each(|e| self.expr(e)),
                    Geometry::Polyline(e) => self.expr(e),
                    Geometry::Error => {}
                }
                overrides.iter().for_each(|a| self.expr(&a.value));
            }
            StmtKind::Block(b) => self.block(b),
            StmtKind::Units(_) | StmtKind::Skills(_) | StmtKind::Use { .. } | StmtKind::Error => {}
        }
    }
}

fn unused(name: &crate::span::Spanned<String>, what: &str, param: bool) -> Diagnostic {
    let code = if param {
        codes::UNUSED_PARAMETER
    } else {
        codes::UNUSED_VARIABLE
    };
    Diagnostic::warning(code, name.span, format!("unused {what} `{}`", name.node))
        .with_primary_label("never used")
        .with_help(format!("remove it, or name it `_{}` to keep it", name.node))
}

/// Warnings about unused variables and parameters of one file.
pub fn unused_names(program: &Program) -> Vec<Diagnostic> {
    let mut uses = Uses::default();
    program.items.iter().for_each(|s| uses.stmt(s));
    uses.0.values_mut().for_each(|v| v.sort_unstable());
    let patterns: Vec<(u32, u32)> = program
        .items
        .iter()
        .filter(|s| matches!(s.node, StmtKind::Pattern { .. }))
        .map(|s| (s.span.start, s.span.end))
        .collect();
    let mut out = Vec::new();
    let skip = |n: &str| n.starts_with('_');
    // Top level: used later in the file or anywhere in a pattern of the file.
    for s in &program.items {
        if let StmtKind::Let { name, .. } = &s.node {
            let later = uses.any_in(&name.node, name.span.end, u32::MAX);
            let in_pattern = patterns.iter().any(|&(a, b)| uses.any_in(&name.node, a, b));
            if !skip(&name.node) && !later && !in_pattern {
                out.push(unused(name, "variable", false));
            }
        }
    }
    let mut stack: Vec<&Block> = Vec::new();
    for s in &program.items {
        if let StmtKind::Pattern { params, body, .. } = &s.node {
            for p in params {
                if !skip(&p.name.node) && !uses.any_in(&p.name.node, p.name.span.end, s.span.end) {
                    out.push(unused(&p.name, "parameter", true));
                }
            }
            stack.push(body);
        }
        push_blocks(s, &mut stack);
    }
    // Lets inside blocks: used later in the same block.
    while let Some(b) = stack.pop() {
        for s in &b.stmts {
            if let StmtKind::Let { name, .. } = &s.node {
                if !skip(&name.node) && !uses.any_in(&name.node, name.span.end, b.span.end) {
                    out.push(unused(name, "variable", false));
                }
            }
            push_blocks(s, &mut stack);
        }
    }
    out
}

/// Pushes the blocks directly inside `s` (not a pattern's body at top level, which the
/// caller handles).
fn push_blocks<'a>(s: &'a Stmt, stack: &mut Vec<&'a Block>) {
    match &s.node {
        StmtKind::For { body, .. } | StmtKind::Transform { body, .. } | StmtKind::Block(body) => {
            stack.push(body)
        }
        StmtKind::If {
            then, otherwise, ..
        } => {
            stack.push(then);
            if let Some(b) = otherwise {
                stack.push(b);
            }
        }
        _ => {}
    }
}
