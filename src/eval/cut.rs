//! `cut` statements: the curve, its checks, its transform and its overrides.
//!
//! A curve is built in the coordinates of the surrounding transform blocks, checked for
//! what a gouge cannot follow (a zero-length line, an arc whose radius cannot span its
//! chord, a polyline with fewer than two points or a repeated point), then mapped into
//! workpiece coordinates. Its `with` overrides are evaluated here and resolved against
//! the program's `set` defaults when the program ends.

use super::context::{Ctx, PendingCut, Stop, R};
use super::transform::apply_curve;
use super::value::{fmt_number, Number, Value};
use crate::diag::{codes, Diagnostic};
use crate::geom::Curve;
use crate::span::{Span, Spanned};
use crate::syntax::ast::{Direction, Geometry, NamedArg};
use crate::units::Dim;
use std::f64::consts::TAU;

/// Relative tolerance for "the same point" and "radius equals half the chord".
const EPS: f64 = 1e-9;

fn len(n: f64) -> Number {
    Number::new(n, Dim::LENGTH)
}

impl Ctx {
    /// Runs a `cut` statement.
    pub fn cut_stmt(&mut self, geometry: &Spanned<Geometry>, with: &[NamedArg], span: Span) -> R<()> {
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
        let Some(curve) = apply_curve(&t, &curve) else {
            let mut d = Diagnostic::error(
                codes::UNEVEN_ARC_SCALE,
                geometry.span,
                "this arc is inside an uneven `scale`",
            )
            .with_help("an arc scaled unevenly is an ellipse, which a cut cannot follow; use a uniform `scale k`, or draw it as a polyline");
            if let Some(s) = self.xf.uneven() {
                d = d.with_label(s, "this scales x and y differently");
            }
            return Err(self.report(d));
        };
        self.cuts.push(PendingCut {
            curve,
            given,
            span,
            chain: self.chain.clone(),
        });
        Ok(())
    }

    fn curve(&mut self, g: &Spanned<Geometry>) -> R<Curve> {
        let u = self.units;
        match &g.node {
            Geometry::Line { from, to } => {
                let p = self.expect_point2(from);
                let q = self.expect_point2(to);
                let (p, q) = (p?, q?);
                if same(p, q) {
                    let d = Diagnostic::error(codes::ZERO_LENGTH_LINE, g.span, "this line has no length")
                        .with_label(from.span, format!("starts at ({}, {})", fmt_number(len(p[0]), u), fmt_number(len(p[1]), u)))
                        .with_label(to.span, "and ends at the same point");
                    return Err(self.report(d));
                }
                Ok(Curve::Line { from: p, to: q })
            }
            Geometry::ArcCenter { center, radius, start, end, dir } => {
                let c = self.expect_point2(center);
                let r = self.expect_length(radius);
                let a0 = self.expect_angle(start);
                let a1 = self.expect_angle(end);
                let (c, r, a0, a1) = (c?, r?, a0?, a1?);
                if r <= 0.0 {
                    let d = Diagnostic::error(codes::DEGENERATE_ARC, radius.span, "an arc needs a positive radius")
                        .with_primary_label(format!("this is {}", fmt_number(len(r), u)));
                    return Err(self.report(d));
                }
                let sweep = sweep_of(a0, a1, dir.node);
                if sweep == 0.0 {
                    let d = Diagnostic::error(codes::DEGENERATE_ARC, start.span.to(end.span), "this arc has no sweep")
                        .with_primary_label("start and end angle are the same")
                        .with_help("for a full circle write the end one turn on, e.g. `from 0deg to 360deg`");
                    return Err(self.report(d));
                }
                Ok(Curve::Arc { center: c, radius: r, start: a0, sweep })
            }
            Geometry::ArcPoints { from, to, radius, dir } => {
                let p = self.expect_point2(from);
                let q = self.expect_point2(to);
                let r = self.expect_length(radius);
                let (p, q, r) = (p?, q?, r?);
                if same(p, q) {
                    let d = Diagnostic::error(codes::DEGENERATE_ARC, g.span, "this arc starts and ends at the same point")
                        .with_help("an arc through two points needs two different points; for a circle use `arc center ...`");
                    return Err(self.report(d));
                }
                let chord = ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt();
                let half = chord / 2.0;
                if r < half * (1.0 - EPS) {
                    let d = Diagnostic::error(
                        codes::ARC_RADIUS_TOO_SMALL,
                        radius.span,
                        "the radius is too small for the distance between the end points",
                    )
                    .with_primary_label(format!("radius {}", fmt_number(len(r), u)))
                    .with_label(from.span.to(to.span), format!("these points are {} apart", fmt_number(len(chord), u)))
                    .with_help(format!("the least radius for these end points is {} (half the chord)", fmt_number(len(half), u)));
                    return Err(self.report(d));
                }
                Ok(arc_through(p, q, r.max(half), dir.node))
            }
            Geometry::Polyline(list) => {
                let v = self.eval(list)?;
                let Value::List(items) = v else {
                    let msg = format!("a polyline takes a list of points `[p0, p1, ...]`, found {}", v.kind());
                    return Err(self.error(codes::WRONG_TYPE, list.span, msg));
                };
                if items.len() < 2 {
                    let d = Diagnostic::error(
                        codes::POLYLINE_TOO_SHORT,
                        list.span,
                        format!("a polyline needs at least 2 points, found {}", items.len()),
                    )
                    .with_help("for a single segment, `cut line from P to Q` reads better");
                    return Err(self.report(d));
                }
                let mut pts: Vec<[f64; 2]> = Vec::with_capacity(items.len());
                for (i, it) in items.into_iter().enumerate() {
                    let span = item_span(list, i);
                    let p = self.point_of(it, 2, span)?;
                    let p = [p[0], p[1]];
                    if let Some(prev) = pts.last() {
                        if same(*prev, p) {
                            let d = Diagnostic::error(
                                codes::ZERO_LENGTH_SEGMENT,
                                span,
                                format!("point {} repeats the point before it", i + 1),
                            )
                            .with_help("remove the repeated point: a segment of zero length has no direction to cut");
                            return Err(self.report(d));
                        }
                    }
                    pts.push(p);
                }
                Ok(Curve::Polyline { points: pts })
            }
            Geometry::Error => Err(Stop::Skip),
        }
    }
}

/// The span of item `i` of a list literal, or the list's span.
fn item_span(list: &crate::syntax::ast::Expr, i: usize) -> Span {
    match &list.node {
        crate::syntax::ast::ExprKind::List(items) => items.get(i).map(|e| e.span).unwrap_or(list.span),
        _ => list.span,
    }
}

fn same(p: [f64; 2], q: [f64; 2]) -> bool {
    let scale = p[0].abs().max(p[1].abs()).max(q[0].abs()).max(q[1].abs()).max(1e-3);
    (p[0] - q[0]).abs() <= EPS * scale && (p[1] - q[1]).abs() <= EPS * scale
}

/// The signed sweep from `a0` to `a1` in direction `dir`: as written if the angles
/// already run that way (so more than a turn is possible), else wrapped by whole turns.
pub fn sweep_of(a0: f64, a1: f64, dir: Direction) -> f64 {
    let d = a1 - a0;
    match dir {
        Direction::Ccw if d >= 0.0 => d,
        Direction::Ccw => d.rem_euclid(TAU),
        Direction::Cw if d <= 0.0 => d,
        Direction::Cw => -(-d).rem_euclid(TAU),
    }
}

/// The shorter arc of radius `r` from `p` to `q` turning `dir` (`r` ≥ half the chord).
pub fn arc_through(p: [f64; 2], q: [f64; 2], r: f64, dir: Direction) -> Curve {
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    let chord = (dx * dx + dy * dy).sqrt();
    let h = (r * r - chord * chord / 4.0).max(0.0).sqrt();
    // Left normal of p→q; the centre of a short counter-clockwise arc lies to the left.
    let (nx, ny) = (-dy / chord, dx / chord);
    let side = if dir == Direction::Ccw { 1.0 } else { -1.0 };
    let c = [(p[0] + q[0]) / 2.0 + side * h * nx, (p[1] + q[1]) / 2.0 + side * h * ny];
    let a0 = (p[1] - c[1]).atan2(p[0] - c[0]);
    let a1 = (q[1] - c[1]).atan2(q[0] - c[0]);
    let sweep = match dir {
        Direction::Ccw => (a1 - a0).rem_euclid(TAU),
        Direction::Cw => -(a0 - a1).rem_euclid(TAU),
    };
    Curve::Arc { center: c, radius: r, start: a0, sweep }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn sweeps_wrap_in_both_directions() {
        let d = PI / 180.0;
        assert!((sweep_of(90.0 * d, 30.0 * d, Direction::Cw) + 60.0 * d).abs() < 1e-12);
        assert!((sweep_of(270.0 * d, 210.0 * d, Direction::Ccw) - 300.0 * d).abs() < 1e-12);
        assert!((sweep_of(350.0 * d, 10.0 * d, Direction::Ccw) - 20.0 * d).abs() < 1e-12);
        assert!((sweep_of(10.0 * d, 350.0 * d, Direction::Cw) + 20.0 * d).abs() < 1e-12);
        assert!((sweep_of(0.0, 720.0 * d, Direction::Ccw) - 4.0 * PI).abs() < 1e-12);
    }

    #[test]
    fn arcs_through_points_take_the_short_way() {
        let Curve::Arc { center, radius, start, sweep } = arc_through([1.0, 0.0], [0.0, 1.0], 1.0, Direction::Ccw) else {
            panic!()
        };
        assert!(center[0].abs() < 1e-12 && center[1].abs() < 1e-12 && radius == 1.0);
        assert!(start.abs() < 1e-12 && (sweep - FRAC_PI_2).abs() < 1e-12);
        let Curve::Arc { center, sweep, .. } = arc_through([1.0, 0.0], [0.0, 1.0], 1.0, Direction::Cw) else {
            panic!()
        };
        assert!((center[0] - 1.0).abs() < 1e-12 && (center[1] - 1.0).abs() < 1e-12);
        assert!((sweep + FRAC_PI_2).abs() < 1e-12);
        // Radius of half the chord: a half circle.
        let Curve::Arc { sweep, .. } = arc_through([0.0, 0.0], [2.0, 0.0], 1.0, Direction::Cw) else {
            panic!()
        };
        assert!((sweep + PI).abs() < 1e-9);
    }
}
