//! Statements: `let`, `for`, `if`, blocks, transform blocks, and dispatch of the rest.
//!
//! A statement that fails is reported and skipped; the next one runs. A `let` whose
//! value fails still binds its name, poisoned, so later uses stay silent. Loops size
//! their range before running it and charge the whole count to the iteration budget
//! up front, so a huge range fails at once.

use super::context::{Ctx, Stop, R};
use super::limits::range_count;
use super::scope::Binding;
use super::value::{fmt_number, Number, Value};
use crate::diag::{codes, Diagnostic};
use crate::geom::{Affine2, P2};
use crate::span::Spanned;
use crate::syntax::ast::{Block, Expr, ExprKind, Stmt, StmtKind, Transform};
use crate::units::Dim;

impl Ctx {
    /// Runs statements in order; only a limit ([`Stop::Abort`]) ends the run early.
    ///
    /// Each list counts one level of nesting; deeper than
    /// [`super::EvalLimits::max_nesting`] stops the run (`E0508`) before the
    /// evaluator's recursion can exhaust the stack.
    pub fn exec_stmts(&mut self, stmts: &[Stmt]) -> R<()> {
        let Some(first) = stmts.first() else {
            return Ok(());
        };
        if self.counts.nesting >= self.limits.max_nesting {
            let d = Diagnostic::error(
                codes::NESTING_TOO_DEEP,
                first.span,
                format!(
                    "blocks nest deeper than {} levels, counting those of every pattern call on the way",
                    self.limits.max_nesting
                ),
            )
            .with_primary_label("this statement is one level too deep")
            .with_help("nest fewer blocks inside a recursive pattern, or recurse less deeply");
            return Err(self.abort(d));
        }
        self.counts.nesting += 1;
        let r = super::limits::grow(|| {
            stmts.iter().try_for_each(|s| match self.exec(s) {
                Err(Stop::Abort) => Err(Stop::Abort),
                _ => Ok(()),
            })
        });
        self.counts.nesting -= 1;
        r
    }

    /// Runs a block in its own scope.
    pub fn exec_block(&mut self, b: &Block) -> R<()> {
        self.scopes.push();
        let r = self.exec_stmts(&b.stmts);
        self.scopes.pop();
        r
    }

    /// Runs one statement.
    pub fn exec(&mut self, s: &Stmt) -> R<()> {
        match &s.node {
            StmtKind::Units(_) | StmtKind::Skills(_) | StmtKind::Settings { .. } => {
                self.header_stmt(&s.node, s.span)
            }
            StmtKind::Use { .. } | StmtKind::Pattern { .. } => {
                // Hoisted when the file was loaded; here only misplaced ones are reported.
                if self.scopes.at_top() && self.chain.is_empty() {
                    return Ok(());
                }
                let what = if matches!(s.node, StmtKind::Use { .. }) {
                    "`use`"
                } else {
                    "a `pattern` definition"
                };
                let d = Diagnostic::error(
                    codes::HEADER_NOT_TOP_LEVEL,
                    s.span,
                    format!("{what} is allowed only at the top level of a file"),
                )
                .with_help("move it out of the block, to the top of the file");
                Err(self.report(d))
            }
            StmtKind::Let { name, value } => {
                if let ExprKind::Number { unit: None, .. } = &value.node {
                    self.unitless_lets.insert(name.node.clone(), value.span);
                } else {
                    self.unitless_lets.remove(&name.node);
                }
                let v = self.eval(value);
                if let Err(Stop::Abort) = v {
                    return Err(Stop::Abort);
                }
                self.bind(name, v.ok());
                Ok(())
            }
            StmtKind::For {
                var,
                start,
                end,
                inclusive,
                step,
                body,
            } => self.for_stmt(var, start, end, *inclusive, step.as_ref(), body),
            StmtKind::ForEach { var, list, body } => self.for_each(var, list, body),
            StmtKind::If {
                cond,
                then,
                otherwise,
            } => {
                if self.expect_bool(cond)? {
                    self.exec_block(then)
                } else if let Some(b) = otherwise {
                    self.exec_block(b)
                } else {
                    Ok(())
                }
            }
            StmtKind::Call { name, args, .. } => self.call_pattern(name, args, s.span),
            StmtKind::Transform { transform, body } => self.transform_stmt(transform, body),
            StmtKind::Cut {
                geometry,
                overrides,
            } => self.cut_stmt(geometry, overrides, s.span),
            StmtKind::Block(b) => self.exec_block(b),
            StmtKind::Error => {
                // The parser reported it. If it was a `let` or `for`, its name is still
                // bound (poisoned) so that its uses do not report again.
                if let Some(("let" | "for", name)) = self.error_stmt_head(s.span) {
                    let name = Spanned::new(name, s.span);
                    self.bind(&name, None);
                }
                Ok(())
            }
        }
    }

    /// The keyword and name a statement that failed to parse begins with
    /// (`let x = ...`, `for i in ...`, `pattern p(...`), if any.
    pub fn error_stmt_head(&self, span: crate::span::Span) -> Option<(&'static str, String)> {
        let text = self.sources.get(span.file).text.get(span.range())?;
        let mut words = text
            .split(|c: char| !(c.is_alphanumeric() || c == '_'))
            .filter(|w| !w.is_empty());
        let kw = match words.next()? {
            "let" => "let",
            "for" => "for",
            "pattern" => "pattern",
            _ => return None,
        };
        let name = words.next()?;
        let ok = name
            .chars()
            .next()
            .is_some_and(|c| c.is_alphabetic() || c == '_');
        ok.then(|| (kw, name.to_string()))
    }

    /// Binds `name` in the innermost scope (the file's globals at top level).
    pub fn bind(&mut self, name: &Spanned<String>, value: Option<Value>) {
        if let Some(log) = self.record.as_mut() {
            log.note(name.span, value.as_ref());
        }
        let b = Binding {
            name: name.node.clone(),
            value,
        };
        let file = self.file;
        let globals = &mut self
            .modules
            .get_mut(&file)
            .expect("the running file is loaded")
            .globals;
        self.scopes.bind(globals, b);
    }

    fn for_stmt(
        &mut self,
        var: &Spanned<String>,
        start: &Expr,
        end: &Expr,
        inclusive: bool,
        step: Option<&Expr>,
        body: &Block,
    ) -> R<()> {
        let a = self.expect_number(start);
        let b = self.expect_number(end);
        let st = step.map(|e| self.expect_number(e));
        let (mut a, mut b) = (a?, b?);
        let mut st = match st {
            Some(r) => Some(r?),
            None => None,
        };
        // If a bound is a length, plain bounds and step are lengths in `units`.
        let lengthy = a.dim == Dim::LENGTH || b.dim == Dim::LENGTH;
        if lengthy {
            let u = self.units.to_si();
            for (n, sp) in [(&mut a, start.span), (&mut b, end.span)] {
                if n.dim.is_none() {
                    *n = Number::new(n.value * u, Dim::LENGTH);
                    self.note_length(sp);
                }
            }
            if let (Some(n), Some(e)) = (st.as_mut(), step) {
                if n.dim.is_none() {
                    *n = Number::new(n.value * u, Dim::LENGTH);
                    self.note_length(e.span);
                }
            }
        }
        if a.dim != b.dim {
            return Err(self.mismatch(crate::syntax::ast::BinOp::Lt, a, b, start.span, end.span));
        }
        let step_n = match (st, step) {
            (Some(n), Some(e)) => {
                if n.dim != a.dim {
                    return Err(self.wrong_dim(n, a.dim, e.span));
                }
                let towards = b.value - a.value;
                if n.value == 0.0 || (towards != 0.0 && towards.signum() != n.value.signum()) {
                    let why = if n.value == 0.0 {
                        "the step is zero"
                    } else {
                        "the step points away from the end"
                    };
                    let d = Diagnostic::error(
                        codes::BAD_STEP,
                        e.span,
                        format!("this loop never reaches its end: {why}"),
                    )
                    .with_primary_label(format!("step {}", fmt_number(n, self.units)))
                    .with_label(
                        start.span.to(end.span),
                        format!(
                            "the range runs from {} to {}",
                            fmt_number(a, self.units),
                            fmt_number(b, self.units)
                        ),
                    )
                    .with_help("use a step with the sign of `end - start`");
                    return Err(self.report(d));
                }
                n
            }
            _ => {
                if a.dim == Dim::LENGTH {
                    Number::new(self.units.to_si(), Dim::LENGTH)
                } else if a.dim.is_none() {
                    Number::plain(1.0)
                } else {
                    let d = Diagnostic::error(
                        codes::WRONG_DIMENSION,
                        start.span.to(end.span),
                        format!("a range of {}s needs a `step`", a.dim),
                    )
                    .with_help("add a step with a unit, e.g. `step 15deg`");
                    return Err(self.report(d));
                }
            }
        };
        let range_span = start.span.to(end.span);
        let count = range_count(a.value, b.value, step_n.value, inclusive);
        let left = self
            .limits
            .max_iterations
            .saturating_sub(self.counts.iterations);
        let count = match count {
            Some(n) if n <= left as f64 => n as u64,
            _ => {
                let d = Diagnostic::error(
                    codes::TOO_MANY_ITERATIONS,
                    range_span,
                    format!(
                        "this loop would run past the limit of {} loop iterations in total",
                        self.limits.max_iterations
                    ),
                )
                .with_primary_label(match count {
                    Some(n) => format!("{n} iterations"),
                    None => "too many iterations to count".to_string(),
                })
                .with_help("check the bounds and the step of the range");
                return Err(self.abort(d));
            }
        };
        self.counts.iterations += count;
        for i in 0..count {
            let v = Number::new(a.value + i as f64 * step_n.value, a.dim);
            self.scopes.push();
            self.bind(var, Some(Value::Number(v)));
            let r = self.exec_stmts(&body.stmts);
            self.scopes.pop();
            r?;
        }
        Ok(())
    }

    fn transform_stmt(&mut self, t: &Spanned<Transform>, body: &Block) -> R<()> {
        let map = self.transform_of(&t.node)?;
        self.xf.push(map);
        let r = self.exec_block(body);
        self.xf.pop();
        r
    }

    fn about(&mut self, about: &Option<Expr>) -> R<P2> {
        match about {
            Some(e) => self.expect_point2(e).map(P2::from),
            None => Ok(P2::zeros()),
        }
    }

    fn transform_of(&mut self, t: &Transform) -> R<Affine2> {
        Ok(match t {
            Transform::Translate(e) => {
                let d = self.expect_point2(e)?;
                Affine2::translate(P2::from(d))
            }
            Transform::Rotate { angle, about } => {
                let a = self.expect_angle(angle);
                let p = self.about(about);
                Affine2::rotate(a?, p?)
            }
            Transform::Mirror { angle, about } => {
                let a = self.expect_angle(angle);
                let p = self.about(about);
                Affine2::mirror(a?, p?)
            }
            Transform::Scale { factor, about } => {
                let f = self.eval(factor);
                let p = self.about(about);
                let (f, p) = (f?, p?);
                let (kx, ky) = match &f {
                    Value::Number(n) if n.dim.is_none() => (n.value, n.value),
                    Value::Point(c) if c.len() == 2 && c.iter().all(|n| n.dim.is_none()) => {
                        (c[0].value, c[1].value)
                    }
                    v => {
                        let msg = format!(
                            "`scale` takes a plain number or a pair `(kx, ky)`, found {}",
                            v.kind()
                        );
                        let d = Diagnostic::error(codes::WRONG_TYPE, factor.span, msg)
                            .with_help("a scale factor has no unit: `scale 2` or `scale (1, 0.5)`");
                        return Err(self.report(d));
                    }
                };
                if kx == 0.0 || ky == 0.0 {
                    let d = Diagnostic::error(
                        codes::DEGENERATE_TRANSFORM,
                        factor.span,
                        "a scale by zero collapses the drawing",
                    )
                    .with_help("use a factor other than 0 (negative factors mirror)");
                    return Err(self.report(d));
                }
                Affine2::scale(kx, ky, p)
            }
        })
    }
}
