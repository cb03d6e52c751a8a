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
use crate::syntax::ast::{Block, Expr, ExprKind, Program, Stmt, StmtKind};
use crate::syntax::visit::{walk_block, walk_expr, walk_stmt_blocks, Visit};
use std::collections::HashMap;

/// Where each name is mentioned, as sorted byte offsets.
#[derive(Default)]
struct Uses<'a>(HashMap<&'a str, Vec<u32>>);

impl Uses<'_> {
    fn any_in(&self, name: &str, from: u32, to: u32) -> bool {
        self.0.get(name).is_some_and(|v| {
            let i = v.partition_point(|&o| o < from);
            v.get(i).is_some_and(|&o| o < to)
        })
    }
}

impl<'a> Visit<'a> for Uses<'a> {
    fn visit_expr(&mut self, e: &'a Expr) {
        if let ExprKind::Var(n) = &e.node {
            self.0.entry(n.as_str()).or_default().push(e.span.start);
        }
        walk_expr(self, e);
    }
}

/// Names starting with `_` are exempt.
fn skip(name: &str) -> bool {
    name.starts_with('_')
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
    uses.visit_program(program);
    uses.0.values_mut().for_each(|v| v.sort_unstable());
    let patterns: Vec<(u32, u32)> = program
        .items
        .iter()
        .filter(|s| matches!(s.node, StmtKind::Pattern { .. }))
        .map(|s| (s.span.start, s.span.end))
        .collect();
    let mut out = Vec::new();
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
    // Parameters: used in the body or a later default.
    for s in &program.items {
        if let StmtKind::Pattern { params, .. } = &s.node {
            for p in params {
                if !skip(&p.name.node) && !uses.any_in(&p.name.node, p.name.span.end, s.span.end) {
                    out.push(unused(&p.name, "parameter", true));
                }
            }
        }
    }
    // Lets inside blocks (pattern bodies included): used later in the same block.
    let mut blocks = BlockLets {
        uses: &uses,
        out: &mut out,
    };
    for s in &program.items {
        walk_stmt_blocks(&mut blocks, s);
    }
    out
}

/// Checks the `let`s of every block against the uses later in that block.
struct BlockLets<'u, 'a> {
    uses: &'u Uses<'a>,
    out: &'u mut Vec<Diagnostic>,
}

impl<'ast> Visit<'ast> for BlockLets<'_, '_> {
    fn visit_block(&mut self, b: &'ast Block) {
        for s in &b.stmts {
            if let StmtKind::Let { name, .. } = &s.node {
                if !skip(&name.node) && !self.uses.any_in(&name.node, name.span.end, b.span.end) {
                    self.out.push(unused(name, "variable", false));
                }
            }
        }
        walk_block(self, b);
    }

    fn visit_stmt(&mut self, s: &'ast Stmt) {
        // A pattern inside a block is an error the evaluator reports (the lint runs
        // only on programs without errors); its body is not checked.
        if !matches!(s.node, StmtKind::Pattern { .. }) {
            walk_stmt_blocks(self, s);
        }
    }
}
