//! The curves a cut can follow: lines, circular arcs and polylines.
//!
//! Curves are built through checked constructors ([`Curve::line`], [`Curve::arc_center`],
//! [`Curve::arc_points`], [`Curve::polyline`]) so that every curve in a drawing has a
//! positive length and finite coordinates; the sampler and the skills rely on that.
//! Angles are radians, counter-clockwise from the drawing's x-axis, seen from above
//! the board; lengths are metres. Arc-length queries are in `measure.rs`.

use super::error::GeomError;
use super::transform::Affine2;
use crate::syntax::ast::Direction;
use nalgebra::Vector2;
use serde::Serialize;
use std::f64::consts::{PI, TAU};

/// A 2D point or vector in metres.
pub type P2 = Vector2<f64>;

/// Curves shorter than this (m, one nanometre) count as zero length.
pub const MIN_LENGTH: f64 = 1e-9;

/// Largest distance (m) between an arc and the polyline that replaces it when a
/// non-uniform `scale` turns the arc into an ellipse: 0.01 mm, far below what a gouge
/// resolves and below the sub-millimetre following the skills aim for.
pub const ARC_CHORD_TOLERANCE: f64 = 1e-5;

/// Most segments an arc is split into under a non-uniform scale. Reached only for
/// radii above about 100 m, where the tolerance is then not met; no carving gets there.
pub const MAX_ARC_SEGMENTS: usize = 10_000;

/// Angles closer than this (rad) to a whole turn count as a whole turn.
const ANGLE_EPS: f64 = 1e-9;

/// A cut's curve in workpiece coordinates.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Curve {
    /// A straight segment.
    Line {
        /// Start.
        from: [f64; 2],
        /// End.
        to: [f64; 2],
    },
    /// A circular arc: `center + radius * (cos a, sin a)` for a from `start` to
    /// `start + sweep` (sweep > 0 counter-clockwise, < 0 clockwise, `0 < |sweep| <= 2π`).
    Arc {
        /// Centre.
        center: [f64; 2],
        /// Radius (> 0).
        radius: f64,
        /// Start angle (rad).
        start: f64,
        /// Signed sweep (rad).
        sweep: f64,
    },
    /// Straight segments through the points.
    Polyline {
        /// At least two points.
        points: Vec<[f64; 2]>,
    },
}

/// An axis-aligned bounding box (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Aabb {
    /// Smallest x and y.
    pub min: [f64; 2],
    /// Largest x and y.
    pub max: [f64; 2],
}

impl Aabb {
    /// The box around one point.
    pub fn point(p: P2) -> Self {
        Aabb {
            min: [p.x, p.y],
            max: [p.x, p.y],
        }
    }

    /// Grow to contain `p`.
    pub fn include(&mut self, p: P2) {
        self.min = [self.min[0].min(p.x), self.min[1].min(p.y)];
        self.max = [self.max[0].max(p.x), self.max[1].max(p.y)];
    }

    /// The box around both.
    pub fn union(&self, other: &Aabb) -> Aabb {
        let mut b = *self;
        b.include(P2::from(other.min));
        b.include(P2::from(other.max));
        b
    }
}

pub(crate) fn p2(a: [f64; 2]) -> P2 {
    P2::new(a[0], a[1])
}

fn arr(p: P2) -> [f64; 2] {
    [p.x, p.y]
}

fn finite(p: P2, what: &'static str) -> Result<(), GeomError> {
    if p.x.is_finite() && p.y.is_finite() {
        Ok(())
    } else {
        Err(GeomError::NonFinite { what })
    }
}

fn finite_f(x: f64, what: &'static str) -> Result<(), GeomError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(GeomError::NonFinite { what })
    }
}

/// The signed sweep from `start` to `end` turning in `dir`, wrapped into
/// `0 < |sweep| <= 2π`. Equal angles (modulo a whole turn) give a full circle.
pub fn wrap_sweep(start: f64, end: f64, dir: Direction) -> f64 {
    let raw = match dir {
        Direction::Ccw => end - start,
        Direction::Cw => start - end,
    };
    let mut m = raw.rem_euclid(TAU);
    if m < ANGLE_EPS || TAU - m < ANGLE_EPS {
        m = TAU;
    }
    match dir {
        Direction::Ccw => m,
        Direction::Cw => -m,
    }
}

impl Curve {
    /// A straight segment from `from` to `to`. Errors when the points coincide.
    pub fn line(from: P2, to: P2) -> Result<Curve, GeomError> {
        finite(from, "line start")?;
        finite(to, "line end")?;
        if (to - from).norm() < MIN_LENGTH {
            return Err(GeomError::ZeroLength { what: "line" });
        }
        Ok(Curve::Line {
            from: arr(from),
            to: arr(to),
        })
    }

    /// The arc of `radius` about `center` from angle `start` to angle `end` (rad),
    /// turning in `dir`. The sweep wraps so that `0 < |sweep| <= 2π`: `from 350deg to
    /// 20deg ccw` sweeps 30°, `from 20deg to 350deg ccw` sweeps 330°, and equal angles
    /// (`from 0deg to 360deg`, or `from 40deg to 40deg`) give a full circle.
    pub fn arc_center(
        center: P2,
        radius: f64,
        start: f64,
        end: f64,
        dir: Direction,
    ) -> Result<Curve, GeomError> {
        finite(center, "arc centre")?;
        finite_f(radius, "arc radius")?;
        finite_f(start, "arc start angle")?;
        finite_f(end, "arc end angle")?;
        if radius <= 0.0 {
            return Err(GeomError::NonPositiveRadius { radius });
        }
        if radius < MIN_LENGTH {
            return Err(GeomError::ZeroLength { what: "arc" });
        }
        Ok(Curve::Arc {
            center: arr(center),
            radius,
            start,
            sweep: wrap_sweep(start, end, dir),
        })
    }

    /// The shorter arc of `radius` from `from` to `to`, turning in `dir` (so the centre
    /// lies to the left of the chord for `ccw`, to the right for `cw`, and the sweep is
    /// at most 180°). Errors with [`GeomError::RadiusTooSmall`] when the radius is less
    /// than half the distance between the points.
    pub fn arc_points(from: P2, to: P2, radius: f64, dir: Direction) -> Result<Curve, GeomError> {
        finite(from, "arc start")?;
        finite(to, "arc end")?;
        finite_f(radius, "arc radius")?;
        if radius <= 0.0 {
            return Err(GeomError::NonPositiveRadius { radius });
        }
        let d = to - from;
        let chord = d.norm();
        if chord < MIN_LENGTH {
            return Err(GeomError::CoincidentEnds);
        }
        let half = 0.5 * chord;
        if radius < half * (1.0 - 1e-9) {
            return Err(GeomError::RadiusTooSmall {
                radius,
                chord,
                min_radius: half,
            });
        }
        let h = (radius * radius - half * half).max(0.0).sqrt();
        let left = P2::new(-d.y, d.x) / chord;
        let mid = from + 0.5 * d;
        let (center, sign) = match dir {
            Direction::Ccw => (mid + h * left, 1.0),
            Direction::Cw => (mid - h * left, -1.0),
        };
        let r0 = from - center;
        let half_angle = (half / radius).min(1.0).asin();
        Ok(Curve::Arc {
            center: arr(center),
            radius,
            start: r0.y.atan2(r0.x),
            sweep: sign * 2.0 * half_angle,
        })
    }

    /// Straight segments through `points` (at least two; repeated points are kept and
    /// contribute no length, but the total length must be positive).
    pub fn polyline(points: &[P2]) -> Result<Curve, GeomError> {
        if points.len() < 2 {
            return Err(GeomError::TooFewPoints {
                found: points.len(),
            });
        }
        for p in points {
            finite(*p, "polyline point")?;
        }
        let total: f64 = points.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
        if total < MIN_LENGTH {
            return Err(GeomError::ZeroLength { what: "polyline" });
        }
        Ok(Curve::Polyline {
            points: points.iter().map(|p| arr(*p)).collect(),
        })
    }

    /// The curve mapped by `t`. Lines and polylines map point by point. An arc under a
    /// similarity stays an arc (its radius scales by the map's factor; a reflection
    /// reverses the sign of the sweep, turning `ccw` into `cw`). Under a non-uniform
    /// scale an arc becomes an ellipse, returned as a polyline whose vertices lie on it
    /// and whose chords stay within [`ARC_CHORD_TOLERANCE`] of it. Errors when `t` is
    /// singular or the result has zero length.
    pub fn transformed(&self, t: &Affine2) -> Result<Curve, GeomError> {
        if !t.is_invertible() {
            return Err(GeomError::DegenerateTransform);
        }
        match self {
            Curve::Line { from, to } => Curve::line(t.apply(p2(*from)), t.apply(p2(*to))),
            Curve::Polyline { points } => {
                let pts: Vec<P2> = points.iter().map(|p| t.apply(p2(*p))).collect();
                Curve::polyline(&pts)
            }
            Curve::Arc {
                center,
                radius,
                start,
                sweep,
            } => {
                let c = p2(*center);
                if t.is_similarity() {
                    let k = t.determinant().abs().sqrt();
                    let u = t.apply_vector(P2::new(start.cos(), start.sin()));
                    let sign = if t.flips_orientation() { -1.0 } else { 1.0 };
                    let r = radius * k;
                    finite_f(r, "arc radius")?;
                    if r < MIN_LENGTH {
                        return Err(GeomError::ZeroLength { what: "arc" });
                    }
                    Ok(Curve::Arc {
                        center: arr(t.apply(c)),
                        radius: r,
                        start: u.y.atan2(u.x),
                        sweep: sign * sweep,
                    })
                } else {
                    let n = arc_segments(*radius * t.max_stretch(), sweep.abs());
                    let pts: Vec<P2> = (0..=n)
                        .map(|i| {
                            let a = start + sweep * (i as f64 / n as f64);
                            t.apply(c + *radius * P2::new(a.cos(), a.sin()))
                        })
                        .collect();
                    Curve::polyline(&pts)
                }
            }
        }
    }

    /// The first point of the curve.
    pub fn start(&self) -> P2 {
        match self {
            Curve::Line { from, .. } => p2(*from),
            Curve::Arc {
                center,
                radius,
                start,
                ..
            } => p2(*center) + *radius * P2::new(start.cos(), start.sin()),
            Curve::Polyline { points } => p2(points[0]),
        }
    }

    /// The last point of the curve.
    pub fn end(&self) -> P2 {
        match self {
            Curve::Line { to, .. } => p2(*to),
            Curve::Arc {
                center,
                radius,
                start,
                sweep,
            } => {
                let a = start + sweep;
                p2(*center) + *radius * P2::new(a.cos(), a.sin())
            }
            Curve::Polyline { points } => p2(points[points.len() - 1]),
        }
    }

    /// The smallest axis-aligned box containing the whole curve (for arcs, including
    /// the extreme points where the arc crosses an axis direction).
    pub fn bounding_box(&self) -> Aabb {
        let mut b = Aabb::point(self.start());
        b.include(self.end());
        match self {
            Curve::Line { .. } => {}
            Curve::Polyline { points } => points.iter().for_each(|p| b.include(p2(*p))),
            Curve::Arc {
                center,
                radius,
                start,
                sweep,
            } => {
                for k in 0..4 {
                    let a = k as f64 * PI / 2.0;
                    let along = ((a - start) * sweep.signum()).rem_euclid(TAU);
                    if along <= sweep.abs() {
                        b.include(p2(*center) + *radius * P2::new(a.cos(), a.sin()));
                    }
                }
            }
        }
        b
    }
}

/// Segments needed so that chords of an arc of `radius` (after stretching) stay within
/// [`ARC_CHORD_TOLERANCE`] over `sweep` radians: a chord over angle `θ` deviates from
/// the circle by `r (1 - cos(θ/2))`, and a linear map stretches that deviation by at
/// most its largest singular value.
fn arc_segments(stretched_radius: f64, sweep: f64) -> usize {
    let ratio = ARC_CHORD_TOLERANCE / stretched_radius;
    let max_step = if ratio >= 1.0 {
        PI
    } else {
        2.0 * (1.0 - ratio).acos()
    };
    let n = (sweep / max_step).ceil();
    (n.max(8.0) as usize).min(MAX_ARC_SEGMENTS)
}
