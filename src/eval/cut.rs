//! `cut` statements: the curve, its checks, its transform and its overrides.
//!
//! The curve is built with the checked constructors of [`Curve`] in the coordinates of
//! the surrounding transform blocks, then mapped into workpiece coordinates. What a
//! gouge cannot follow (a zero-length line, an arc whose radius cannot span its chord,
//! a polyline with fewer than two points, a transform that collapses the drawing) is
//! reported at the part of the statement that causes it. The `with` overrides are
//! evaluated here and resolved against the program's `set` defaults at the end.

use super::context::{Ctx, PendingCut, Stop, R};
use super::value::{fmt_number, Number, Value};
use crate::diag::{codes, Diagnostic};
use crate::geom::{Curve, GeomError, P2};
use crate::span::{Span, Spanned};
use crate::syntax::ast::{Expr, ExprKind, Geometry, NamedArg};
use crate::units::Dim;

fn len(n: f64) -> Number {
    Number::new(n, Dim::LENGTH)
}

impl Ctx {
    /// Runs a `cut` statement.
    pub fn cut_stmt(
        &mut self,
        geometry: &Spanned<Geometry>,
        with: &[NamedArg],
        span: Span,
    ) -> R<()> {
        if self.cuts.len() >= self.limits.max_cuts {
            let d = Diagnostic::error(
                codes::TOO_MANY_CUTS,
                span,
                format!("the program draws more than {} cuts", self.limits.max_cuts),
            )
            .with_help("check the loop bounds and pattern recursion that lead here");
            return Err(self.abort(d));
        }
        let curve = self.curve(geometry);
        let given = self.overrides(with, "`with`");
        let (curve, given) = (curve?, given?);
        let t = self.xf.current();
        let curve = match curve.transformed(&t) {
            Ok(c) => c,
            Err(e) => {
                let d = match &e {
                    GeomError::ZeroLength { .. } => Diagnostic::error(
                        codes::ZERO_LENGTH,
                        geometry.span,
                        "this cut shrinks to nothing under its transform blocks",
                    ),
                    GeomError::DegenerateTransform => {
                        Diagnostic::error(codes::DEGENERATE_TRANSFORM, geometry.span, e.to_string())
                    }
                    other => Diagnostic::error(codes::NOT_FINITE, geometry.span, other.to_string()),
                };
                let d = match e.help() {
                    Some(h) => d.with_help(h),
                    None => d,
                };
                return Err(self.report(d));
            }
        };
        self.cuts.push(PendingCut {
            curve,
            given,
            span,
            chain: self.chain.clone(),
        });
        Ok(())
    }

    fn geom_error(
        &mut self,
        e: GeomError,
        g: &Spanned<Geometry>,
        radius: Option<&Expr>,
        ends: Option<Span>,
    ) -> Stop {
        let u = self.units;
        let radius_span = radius.map(|r| r.span).unwrap_or(g.span);
        let d = match &e {
            GeomError::RadiusTooSmall {
                radius,
                chord,
                min_radius,
            } => Diagnostic::error(
                codes::ARC_RADIUS_TOO_SMALL,
                radius_span,
                "the radius is too small for the distance between the end points",
            )
            .with_primary_label(format!("radius {}", fmt_number(len(*radius), u)))
            .with_label(
                ends.unwrap_or(g.span),
                format!("these points are {} apart", fmt_number(len(*chord), u)),
            )
            .with_help(format!(
                "the least radius for these end points is {} (half the chord)",
                fmt_number(len(*min_radius), u)
            )),
            GeomError::NonPositiveRadius { radius } => Diagnostic::error(
                codes::DEGENERATE_ARC,
                radius_span,
                "an arc needs a radius greater than zero",
            )
            .with_primary_label(format!("this is {}", fmt_number(len(*radius), u))),
            GeomError::CoincidentEnds => Diagnostic::error(
                codes::DEGENERATE_ARC,
                ends.unwrap_or(g.span),
                "this arc starts and ends at the same point",
            )
            .with_primary_label("the same point twice"),
            GeomError::ZeroLength { what } => Diagnostic::error(
                codes::ZERO_LENGTH,
                ends.unwrap_or(g.span),
                format!("this {what} has no length"),
            )
            .with_primary_label("start and end are the same point")
            .with_help("a cut needs two different points"),
            GeomError::TooFewPoints { found } => Diagnostic::error(
                codes::POLYLINE_TOO_SHORT,
                g.span,
                format!("a polyline needs at least 2 points, found {found}"),
            ),
            GeomError::NonFinite { what } => Diagnostic::error(
                codes::NOT_FINITE,
                g.span,
                format!("the {what} is not a finite number"),
            ),
            GeomError::DegenerateTransform | GeomError::TooFewSamples { .. } => {
                Diagnostic::error(codes::NOT_FINITE, g.span, e.to_string())
            }
        };
        let d = match (d.help.is_none(), e.help()) {
            (true, Some(h)) => d.with_help(h),
            _ => d,
        };
        self.report(d)
    }

    fn curve(&mut self, g: &Spanned<Geometry>) -> R<Curve> {
        match &g.node {
            Geometry::Line { from, to } => {
                let p = self.expect_point2(from);
                let q = self.expect_point2(to);
                let (p, q) = (p?, q?);
                Curve::line(P2::from(p), P2::from(q))
                    .map_err(|e| self.geom_error(e, g, None, Some(from.span.to(to.span))))
            }
            Geometry::ArcCenter {
                center,
                radius,
                start,
                end,
                dir,
            } => {
                let c = self.expect_point2(center);
                let r = self.expect_length(radius);
                let a0 = self.expect_angle(start);
                let a1 = self.expect_angle(end);
                let (c, r, a0, a1) = (c?, r?, a0?, a1?);
                Curve::arc_center(P2::from(c), r, a0, a1, dir.node)
                    .map_err(|e| self.geom_error(e, g, Some(radius), None))
            }
            Geometry::ArcPoints {
                from,
                to,
                radius,
                dir,
            } => {
                let p = self.expect_point2(from);
                let q = self.expect_point2(to);
                let r = self.expect_length(radius);
                let (p, q, r) = (p?, q?, r?);
                Curve::arc_points(P2::from(p), P2::from(q), r, dir.node)
                    .map_err(|e| self.geom_error(e, g, Some(radius), Some(from.span.to(to.span))))
            }
            Geometry::Polyline(list) => {
                let v = self.eval(list)?;
                let Value::List(items) = v else {
                    let msg = format!(
                        "a polyline takes a list of points `[p0, p1, ...]`, found {}",
                        v.kind()
                    );
                    return Err(self.error(codes::WRONG_TYPE, list.span, msg));
                };
                let mut pts = Vec::with_capacity(items.len());
                for (i, it) in items.into_iter().enumerate() {
                    let p = self.point_of(it, 2, item_span(list, i))?;
                    pts.push(P2::new(p[0], p[1]));
                }
                Curve::polyline(&pts).map_err(|e| self.geom_error(e, g, None, Some(list.span)))
            }
            Geometry::Error => Err(Stop::Skip),
        }
    }
}

/// The span of item `i` of a list literal, or the list's span.
fn item_span(list: &Expr, i: usize) -> Span {
    match &list.node {
        ExprKind::List(items) => items.get(i).map(|e| e.span).unwrap_or(list.span),
        _ => list.span,
    }
}
