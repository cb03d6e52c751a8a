//! What every name in a file means: one walk over the AST, shared by all features.
//!
//! The [`Index`] lists the file's definitions (`let` bindings, loop variables, pattern
//! parameters, patterns) and every occurrence of a name with its role: a use of a
//! variable resolved to its definition, a pattern call, a setting or override name, a
//! built-in function, a skill name. Resolution follows the evaluator's scoping rules
//! (`eval::scope`) statically:
//!
//! - a `let` is visible after its statement to the end of its block (so `let x = x + 1`
//!   reads the outer `x`); a loop variable in the loop body; a parameter in the
//!   defaults of the parameters after it and in the body;
//! - the innermost, latest binding wins (shadowing);
//! - a pattern body sees its own parameters and lets and the top-level lets of its file,
//!   never the caller's locals. Which top-level binding a body reads depends on where
//!   the pattern is called; the index takes the last one above the reference, else the
//!   first one below.
//!
//! Statements that failed to parse are skipped, so half-typed code still resolves
//! everything around the mistake.

use crate::span::Span;
use crate::syntax::ast::{
    Block, CallArg, Expr, ExprKind, Geometry, NamedArg, Program, Section, SkillsSource, Stmt,
    StmtKind, Transform, UseItems,
};
use std::ops::Range;

/// What kind of name a definition binds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DefKind {
    /// `let name = ...`
    Let,
    /// `for name in ...`
    LoopVar,
    /// A parameter of a pattern.
    Param,
    /// `pattern name(...)`
    Pattern,
}

impl DefKind {
    /// How the kind is named in hovers.
    pub fn describe(self) -> &'static str {
        match self {
            DefKind::Let => "let binding",
            DefKind::LoopVar => "loop variable",
            DefKind::Param => "parameter",
            DefKind::Pattern => "pattern",
        }
    }
}

/// One definition of a name in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Def {
    /// The name.
    pub name: String,
    /// The span of the name where it is defined.
    pub span: Span,
    /// What it binds.
    pub kind: DefKind,
    /// Byte range where the name is visible (for top-level lets: to the end of the file;
    /// pattern bodies see them anywhere).
    pub visible: Range<u32>,
    /// True for a top-level `let` (a global of the file).
    pub global: bool,
    /// The pattern whose parameter or local this is, by its index in `defs`.
    pub owner: Option<usize>,
}

/// The role of one name occurrence.
#[derive(Debug, Clone, PartialEq)]
pub enum Role {
    /// The defining occurrence of `defs[i]`.
    Def(usize),
    /// A use of a variable, resolved to `defs[i]` (`None`: not defined).
    Var(Option<usize>),
    /// The built-in constant `pi`.
    Constant,
    /// A call of the pattern of that name (a statement or a `use` item).
    PatternRef,
    /// `name=` in a pattern call: a parameter of `pattern`.
    Argument {
        /// The called pattern.
        pattern: String,
    },
    /// A setting of a header section (`set` settings are overrides).
    Setting(Section),
    /// An override after `with`.
    Override,
    /// A built-in function.
    Function,
    /// `.x`, `.y`, `.z`.
    Field,
    /// The bare name of a skill after `skill=`.
    SkillName,
}

/// A name occurrence.
#[derive(Debug, Clone, PartialEq)]
pub struct Occurrence {
    /// Where the name is written.
    pub span: Span,
    /// The name as written.
    pub name: String,
    /// What it is.
    pub role: Role,
}

/// A statement the hover and symbol features describe as a whole.
#[derive(Debug, Clone, PartialEq)]
pub struct StmtSite {
    /// The statement's span.
    pub span: Span,
    /// What it is.
    pub kind: StmtSiteKind,
}

/// The kinds of [`StmtSite`].
#[derive(Debug, Clone, PartialEq)]
pub enum StmtSiteKind {
    /// A `cut` statement.
    Cut,
    /// A pattern call, with the pattern's name and the span of its argument list.
    Call {
        /// The called pattern.
        pattern: String,
        /// `( ... )`.
        args_span: Span,
    },
    /// `use ... from "path"`, with the path as written and its span.
    Use {
        /// The module path.
        path: String,
        /// The span of the string.
        path_span: Span,
    },
    /// `skills "file.json"` with its span.
    SkillsFile {
        /// The path as written.
        path: String,
        /// The span of the string.
        path_span: Span,
    },
}

/// Everything the features need to know about the names of one file.
#[derive(Debug, Clone, Default)]
pub struct Index {
    /// Definitions in source order.
    pub defs: Vec<Def>,
    /// Every name occurrence, in the order walked (sorted by start at the end).
    pub occurrences: Vec<Occurrence>,
    /// Cuts, calls and `use`s.
    pub sites: Vec<StmtSite>,
    /// The bodies of the file's patterns, with the pattern's index in `defs`.
    pub bodies: Vec<(Span, usize)>,
}

struct PendingRef {
    at: usize,
    name: String,
    pos: u32,
    skill: bool,
}

struct Walker<'t> {
    text: &'t str,
    out: Index,
    refs: Vec<PendingRef>,
    owner: Option<usize>,
}

impl Index {
    /// Walks `program` (parsed from `text`) and resolves every name in it.
    pub fn build(program: &Program, text: &str) -> Index {
        let mut w = Walker {
            text,
            out: Index::default(),
            refs: Vec::new(),
            owner: None,
        };
        w.stmts(&program.items, program.span.end, true);
        let refs = std::mem::take(&mut w.refs);
        for r in refs {
            let def = w.out.resolve(&r.name, r.pos);
            let role = match def {
                Some(d) => Role::Var(Some(d)),
                None if r.skill => Role::SkillName,
                None if crate::eval::CONSTANTS.contains(&r.name.as_str()) => Role::Constant,
                None => Role::Var(None),
            };
            w.out.occurrences[r.at].role = role;
        }
        w.out
            .occurrences
            .sort_by_key(|o| (o.span.start, o.span.end));
        w.out
    }

    /// The pattern (index into `defs`) whose body contains `pos`, if any.
    pub fn pattern_at(&self, pos: u32) -> Option<usize> {
        self.bodies
            .iter()
            .find(|(b, _)| b.start <= pos && pos < b.end)
            .map(|(_, d)| *d)
    }

    /// The definition a use of `name` at byte `pos` reads, by the evaluator's rules.
    pub fn resolve(&self, name: &str, pos: u32) -> Option<usize> {
        let body = self.pattern_at(pos);
        let local = self
            .defs
            .iter()
            .enumerate()
            .filter(|(_, d)| d.kind != DefKind::Pattern && d.name == name && !d.global)
            .filter(|(_, d)| d.visible.start <= pos && pos < d.visible.end)
            .max_by_key(|(_, d)| d.span.start)
            .map(|(i, _)| i);
        if local.is_some() {
            return local;
        }
        let mut globals = self
            .defs
            .iter()
            .enumerate()
            .filter(|(_, d)| d.global && d.name == name);
        match body {
            None => globals
                .filter(|(_, d)| d.visible.start <= pos)
                .max_by_key(|(_, d)| d.span.start)
                .map(|(i, _)| i),
            Some(_) => {
                let all: Vec<usize> = globals.by_ref().map(|(i, _)| i).collect();
                all.iter()
                    .rev()
                    .find(|&&i| self.defs[i].span.start < pos)
                    .or(all.first())
                    .copied()
            }
        }
    }

    /// Every variable visible at `pos` (one definition per name: the one a use there
    /// would read), sorted by name.
    pub fn visible_at(&self, pos: u32) -> Vec<usize> {
        let mut names: Vec<&str> = self
            .defs
            .iter()
            .filter(|d| d.kind != DefKind::Pattern)
            .map(|d| d.name.as_str())
            .collect();
        names.sort_unstable();
        names.dedup();
        names
            .into_iter()
            .filter_map(|n| self.resolve(n, pos))
            .filter(|&i| {
                let d = &self.defs[i];
                // A global read from top-level code only below its `let`.
                !(d.global && self.pattern_at(pos).is_none() && pos < d.visible.start)
            })
            .collect()
    }

    /// The occurrence whose span contains `pos` (or ends at it, so a cursor just after a
    /// name still finds it).
    pub fn occurrence_at(&self, pos: u32) -> Option<&Occurrence> {
        let i = self.occurrences.partition_point(|o| o.span.end < pos);
        self.occurrences[i..]
            .iter()
            .take_while(|o| o.span.start <= pos)
            .find(|o| o.span.start <= pos && pos <= o.span.end)
    }

    /// Every occurrence that refers to `defs[def]` (its definition included).
    pub fn references(&self, def: usize) -> impl Iterator<Item = &Occurrence> {
        self.occurrences
            .iter()
            .filter(move |o| matches!(o.role, Role::Def(d) | Role::Var(Some(d)) if d == def))
    }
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

    fn stmts(&mut self, stmts: &[Stmt], scope_end: u32, top: bool) {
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
