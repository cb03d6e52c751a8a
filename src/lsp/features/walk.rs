//! The walk behind [`super::index::Index::build`]: every statement and expression of a
//! file, recording definitions with the byte ranges where they are visible, name
//! occurrences with their roles, and the uses of variables to resolve once every
//! definition is known (a pattern body may read a top-level `let` written below it).

use super::index::{Def, DefKind, Index, Occurrence, Role, StmtSite, StmtSiteKind};
use crate::span::Span;
use crate::syntax::ast::{
    Block, CallArg, Expr, ExprKind, Geometry, NamedArg, Section, SkillsSource, Stmt, StmtKind,
    Transform, UseItems,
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
}

impl Walker<'_> {
    fn occ(&mut self, span: Span, name: &str, role: Role) -> usize {
        self.out.occurrences.push(Occurrence {
            span,
            name: name.to_string(),
            role,
        });
        self.out.occurrences.len() - 1
    }

    fn def(
        &mut self,
        name: &crate::syntax::ast::Ident,
        kind: DefKind,
        visible: Range<u32>,
        global: bool,
    ) {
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

    pub(super) fn stmts(&mut self, stmts: &[Stmt], scope_end: u32, top: bool) {
        for s in stmts {
            self.stmt(s, scope_end, top);
        }
    }

    fn block(&mut self, b: &Block) {
        self.stmts(&b.stmts, b.span.end, false);
    }

    fn stmt(&mut self, s: &Stmt, scope_end: u32, top: bool) {
        match &s.node {
            StmtKind::Units(_) => {}
            StmtKind::Error => self.half_typed_let(s, scope_end, top),
            StmtKind::Skills(src) => {
                if let SkillsSource::File(p) = src {
                    self.out.sites.push(StmtSite {
                        span: s.span,
                        kind: StmtSiteKind::SkillsFile {
                            path: p.node.clone(),
                            path_span: p.span,
                        },
                    });
                }
            }
            StmtKind::Settings { section, args } => {
                for a in args {
                    let role = match section.node {
                        Section::Set => Role::Override,
                        other => Role::Setting(other),
                    };
                    self.occ(a.name.span, &a.name.node, role);
                    self.value_of(a);
                }
            }
            StmtKind::Use { items, path } => {
                if let UseItems::Names(names) = items {
                    for n in names {
                        self.occ(n.span, &n.node, Role::PatternRef);
                    }
                }
                self.out.sites.push(StmtSite {
                    span: s.span,
                    kind: StmtSiteKind::Use {
                        path: path.node.clone(),
                        path_span: path.span,
                    },
                });
            }
            StmtKind::Let { name, value } => {
                self.expr(value);
                self.def(
                    name,
                    DefKind::Let,
                    s.span.end..scope_end,
                    top && self.owner.is_none(),
                );
            }
            StmtKind::For {
                var,
                start,
                end,
                step,
                body,
                ..
            } => {
                self.expr(start);
                self.expr(end);
                if let Some(e) = step {
                    self.expr(e);
                }
                self.def(var, DefKind::LoopVar, body.span.start..body.span.end, false);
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
            StmtKind::Pattern {
                name, params, body, ..
            } => {
                let me = self.out.defs.len();
                self.def(name, DefKind::Pattern, s.span.start..s.span.end, false);
                self.out.bodies.push((s.span, me));
                let saved = self.owner.replace(me);
                for p in params {
                    let start = match &p.default {
                        Some(d) => {
                            self.expr(d);
                            d.span.end
                        }
                        None => p.name.span.end,
                    };
                    self.def(&p.name, DefKind::Param, start..body.span.end, false);
                }
                self.stmts(&body.stmts, body.span.end, false);
                self.owner = saved;
            }
            StmtKind::Call {
                name,
                args,
                args_span,
            } => {
                self.occ(name.span, &name.node, Role::PatternRef);
                self.out.sites.push(StmtSite {
                    span: s.span,
                    kind: StmtSiteKind::Call {
                        pattern: name.node.clone(),
                        args_span: *args_span,
                    },
                });
                for a in args {
                    match a {
                        CallArg::Positional(e) => self.expr(e),
                        CallArg::Named(na) => {
                            let role = Role::Argument {
                                pattern: name.node.clone(),
                            };
                            self.occ(na.name.span, &na.name.node, role);
                            self.expr(&na.value);
                        }
                    }
                }
            }
            StmtKind::Transform { transform, body } => {
                match &transform.node {
                    Transform::Translate(e) => self.expr(e),
                    Transform::Rotate { angle: a, about }
                    | Transform::Mirror { angle: a, about }
                    | Transform::Scale { factor: a, about } => {
                        self.expr(a);
                        if let Some(e) = about {
                            self.expr(e);
                        }
                    }
                }
                self.block(body);
            }
            StmtKind::Cut {
                geometry,
                overrides,
            } => {
                self.out.sites.push(StmtSite {
                    span: s.span,
                    kind: StmtSiteKind::Cut,
                });
                match &geometry.node {
                    Geometry::Line { from, to } => {
                        self.expr(from);
                        self.expr(to);
                    }
                    Geometry::ArcCenter {
                        center,
                        radius,
                        start,
                        end,
                        ..
                    } => {
                        for e in [center, radius, start, end] {
                            self.expr(e);
                        }
                    }
                    Geometry::ArcPoints {
                        from, to, radius, ..
                    } => {
                        for e in [from, to, radius] {
                            self.expr(e);
                        }
                    }
                    Geometry::Polyline(e) => self.expr(e),
                    Geometry::Error => {}
                }
                for o in overrides {
                    self.occ(o.name.span, &o.name.node, Role::Override);
                    self.value_of(o);
                }
            }
            StmtKind::Block(b) => self.block(b),
        }
    }

    /// A `let name = ...` whose value did not parse still binds `name` (as the evaluator
    /// does, poisoned), so its uses below resolve.
    fn half_typed_let(&mut self, s: &Stmt, scope_end: u32, top: bool) {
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
            _ => self.expr(&a.value),
        }
    }

    fn expr(&mut self, e: &Expr) {
        match &e.node {
            ExprKind::Number { .. } | ExprKind::Bool(_) | ExprKind::Str(_) | ExprKind::Error => {}
            ExprKind::Var(n) => {
                let at = self.occ(e.span, n, Role::Var(None));
                self.refs.push(PendingRef {
                    at,
                    name: n.clone(),
                    pos: e.span.start,
                    skill: false,
                });
            }
            ExprKind::Tuple(items) | ExprKind::List(items) => {
                for i in items {
                    self.expr(i);
                }
            }
            ExprKind::Call { func, args } => {
                self.occ(func.span, &func.node, Role::Function);
                for a in args {
                    self.expr(a);
                }
            }
            ExprKind::Unary { operand, .. } => self.expr(operand),
            ExprKind::Binary { lhs, rhs, .. } => {
                self.expr(lhs);
                self.expr(rhs);
            }
            ExprKind::Field { base, field } => {
                self.expr(base);
                self.occ(field.span, &field.node, Role::Field);
            }
        }
    }
}
