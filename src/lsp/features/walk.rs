//! The walk behind [`super::index::Index::build`]: every statement and expression of a
//! file, recording definitions with the byte ranges where they are visible, name
//! occurrences with their roles, and the uses of variables to resolve once every
//! definition is known (a pattern body may read a top-level `let` written below it).
//!
//! It is a [`Visit`]or: the descent is the shared one, and the walker only keeps the
//! scope it is in (the innermost block's end, whether at top level, the pattern that
//! owns the definitions) and acts at the nodes that define or name something.

use super::index::{Def, DefKind, Index, Occurrence, Role, StmtSite, StmtSiteKind};
use crate::span::Span;
use crate::syntax::ast::{
    Block, Expr, ExprKind, Ident, NamedArg, Param, Section, SkillsSource, Stmt, StmtKind, UseItems,
};
use crate::syntax::visit::{
    walk_block, walk_expr, walk_named_arg, walk_param, walk_stmt_blocks, walk_stmt_head, ArgSite,
    Visit,
};
use std::ops::Range;

/// A use of a variable, resolved after the walk.
pub(super) struct PendingRef {
    pub(super) at: usize,
    pub(super) name: String,
    pub(super) pos: u32,
    pub(super) skill: bool,
}

/// The walk's state.
pub(super) struct Walker<'t> {
    pub(super) text: &'t str,
    pub(super) out: Index,
    pub(super) refs: Vec<PendingRef>,
    pub(super) owner: Option<usize>,
    /// The end of the innermost scope: the enclosing block, or the file.
    pub(super) scope_end: u32,
    /// True at the top level of the file.
    pub(super) top: bool,
    /// The end of the body of the pattern whose parameters are being walked.
    pub(super) params_end: u32,
}

impl Walker<'_> {
    /// The value of a setting; a bare name after `skill=` is a skill unless bound.
    fn value_of(&mut self, a: &NamedArg) {
        match &a.value.node {
            ExprKind::Var(n) if a.name.node == "skill" => {
                let at = self.occ(a.value.span, n, Role::SkillName);
                self.refs.push(PendingRef {
                    at,
                    name: n.clone(),
                    pos: a.value.span.start,
                    skill: true,
                });
            }
            _ => walk_named_arg(self, a),
        }
    }

    fn site(&mut self, s: &Stmt, kind: StmtSiteKind) {
        self.out.sites.push(StmtSite { span: s.span, kind });
    }

    fn occ(&mut self, span: Span, name: &str, role: Role) -> usize {
        self.out.occurrences.push(Occurrence {
            span,
            name: name.to_string(),
            role,
        });
        self.out.occurrences.len() - 1
    }

    fn def(&mut self, name: &Ident, kind: DefKind, visible: Range<u32>, global: bool) {
        let i = self.out.defs.len();
        self.out.defs.push(Def {
            name: name.node.clone(),
            span: name.span,
            kind,
            visible,
            global,
            owner: self.owner,
        });
        self.occ(name.span, &name.node, Role::Def(i));
    }

    /// A `let name = ...` whose value did not parse still binds `name` (as the evaluator
    /// does, poisoned), so its uses below resolve.
    fn half_typed_let(&mut self, s: &Stmt) {
        let (scope_end, top) = (self.scope_end, self.top);
        let Some(text) = self.text.get(s.span.range()) else {
            return;
        };
        let Some(rest) = text.strip_prefix("let") else {
            return;
        };
        let trimmed = rest.trim_start();
        let len = trimmed
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(trimmed.len());
        let name = &trimmed[..len];
        if !rest.starts_with([' ', '\t'])
            || !name.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
        {
            return;
        }
        let start = s.span.start as usize + 3 + (rest.len() - trimmed.len());
        let ident =
            crate::span::Spanned::new(name.to_string(), Span::new(s.span.file, start..start + len));
        if crate::syntax::lexer::KEYWORDS.contains(&name) {
            return;
        }
        // Visible from the next line: a cursor at the end of the statement is still in it.
        let end = s.span.end as usize;
        let next_line = self.text[end.min(self.text.len())..]
            .find('\n')
            .map_or(self.text.len(), |i| end + i + 1);
        let from = (next_line as u32).min(scope_end);
        let global = top && self.owner.is_none();
        self.def(&ident, DefKind::Let, from..scope_end, global);
    }
}

impl<'ast> Visit<'ast> for Walker<'_> {
    fn visit_block(&mut self, b: &'ast Block) {
        let saved = (self.scope_end, self.top);
        (self.scope_end, self.top) = (b.span.end, false);
        walk_block(self, b);
        (self.scope_end, self.top) = saved;
    }

    fn visit_stmt(&mut self, s: &'ast Stmt) {
        let saved_owner = self.owner;
        match &s.node {
            StmtKind::Error => self.half_typed_let(s),
            StmtKind::Skills(SkillsSource::File(p)) => self.site(
                s,
                StmtSiteKind::SkillsFile {
                    path: p.node.clone(),
                    path_span: p.span,
                },
            ),
            StmtKind::Use { items, path } => {
                if let UseItems::Names(names) = items {
                    for n in names {
                        self.occ(n.span, &n.node, Role::PatternRef);
                    }
                }
                self.site(
                    s,
                    StmtSiteKind::Use {
                        path: path.node.clone(),
                        path_span: path.span,
                    },
                );
            }
            StmtKind::Pattern { name, body, .. } => {
                let me = self.out.defs.len();
                self.def(name, DefKind::Pattern, s.span.start..s.span.end, false);
                self.out.bodies.push((s.span, me));
                self.owner = Some(me);
                self.params_end = body.span.end;
            }
            StmtKind::Call {
                name, args_span, ..
            } => {
                self.occ(name.span, &name.node, Role::PatternRef);
                self.site(
                    s,
                    StmtSiteKind::Call {
                        pattern: name.node.clone(),
                        args_span: *args_span,
                    },
                );
            }
            StmtKind::Cut { .. } => self.site(s, StmtSiteKind::Cut),
            _ => {}
        }
        walk_stmt_head(self, s);
        match &s.node {
            StmtKind::Let { name, .. } => {
                let global = self.top && self.owner.is_none();
                self.def(name, DefKind::Let, s.span.end..self.scope_end, global);
            }
            StmtKind::For { var, body, .. } | StmtKind::ForEach { var, body, .. } => {
                self.def(var, DefKind::LoopVar, body.span.start..body.span.end, false)
            }
            _ => {}
        }
        walk_stmt_blocks(self, s);
        self.owner = saved_owner;
    }

    fn visit_param(&mut self, p: &'ast Param) {
        walk_param(self, p);
        let start = p.default.as_ref().map_or(p.name.span.end, |d| d.span.end);
        self.def(&p.name, DefKind::Param, start..self.params_end, false);
    }

    fn visit_named_arg(&mut self, a: &'ast NamedArg, site: ArgSite<'ast>) {
        let role = match site {
            ArgSite::Setting(Section::Set) | ArgSite::Override => Role::Override,
            ArgSite::Setting(other) => Role::Setting(other),
            ArgSite::Call(pattern) => Role::Argument {
                pattern: pattern.node.clone(),
            },
        };
        self.occ(a.name.span, &a.name.node, role);
        match site {
            ArgSite::Call(_) => walk_named_arg(self, a),
            _ => self.value_of(a),
        }
    }

    fn visit_expr(&mut self, e: &'ast Expr) {
        match &e.node {
            ExprKind::Var(n) => {
                let at = self.occ(e.span, n, Role::Var(None));
                self.refs.push(PendingRef {
                    at,
                    name: n.clone(),
                    pos: e.span.start,
                    skill: false,
                });
            }
            ExprKind::Call { func, .. } => {
                self.occ(func.span, &func.node, Role::Function);
                walk_expr(self, e);
            }
            ExprKind::Field { field, .. } => {
                walk_expr(self, e);
                self.occ(field.span, &field.node, Role::Field);
            }
            _ => walk_expr(self, e),
        }
    }
}
