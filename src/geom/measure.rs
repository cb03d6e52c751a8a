//! Arc-length queries on curves: length, point and tangent at a distance along it, and
//! how far a curve turns.
//!
//! Arc length `s` runs from 0 at [`Curve::start`] to [`Curve::length`] at
//! [`Curve::end`]; queries outside that range are clamped to it. Lines and arcs are
//! exact; polylines are parameterised by cumulative segment length.

use super::curve::{p2, Curve, P2};

/// How far a path through `points` turns (rad, counter-clockwise positive): the sum of
/// the signed angles between consecutive segments (zero-length segments skipped).
pub fn turning(points: &[[f64; 2]]) -> f64 {
    let dirs: Vec<P2> = points
        .windows(2)
        .map(|w| p2(w[1]) - p2(w[0]))
        .filter(|d| d.norm() > 0.0)
        .collect();
    dirs.windows(2)
        .map(|d| (d[0].x * d[1].y - d[0].y * d[1].x).atan2(d[0].dot(&d[1])))
        .sum()
}

impl Curve {
    /// How far the curve turns (rad, counter-clockwise positive): 0 for a line, an arc's
    /// signed sweep, the turning of a polyline's corners.
    pub fn sweep(&self) -> f64 {
        match self {
            Curve::Line { .. } => 0.0,
            Curve::Arc { sweep, .. } => *sweep,
            Curve::Polyline { points } => turning(points),
        }
    }

    /// Length of the curve (m).
    pub fn length(&self) -> f64 {
        match self {
            Curve::Line { from, to } => (p2(*to) - p2(*from)).norm(),
            Curve::Arc { radius, sweep, .. } => radius * sweep.abs(),
            Curve::Polyline { points } => points
                .windows(2)
                .map(|w| (p2(w[1]) - p2(w[0])).norm())
                .sum(),
        }
    }

    /// The point at arc length `s` (m) from the start.
    pub fn point_at(&self, s: f64) -> P2 {
        self.points_at(&[s])[0]
    }

    /// The unit tangent (direction of travel) at arc length `s` (m). On a polyline, at a
    /// vertex it is the direction of the segment that starts there.
    pub fn tangent_at(&self, s: f64) -> P2 {
        match self {
            Curve::Line { from, to } => (p2(*to) - p2(*from)).normalize(),
            Curve::Arc {
                radius,
                start,
                sweep,
                ..
            } => {
                let a = start + sweep.signum() * s.clamp(0.0, self.length()) / radius;
                sweep.signum() * P2::new(-a.sin(), a.cos())
            }
            Curve::Polyline { points } => {
                let s = s.clamp(0.0, self.length());
                let mut acc = 0.0;
                let mut last = None;
                for w in points.windows(2) {
                    let d = p2(w[1]) - p2(w[0]);
                    let l = d.norm();
                    if l > 0.0 {
                        last = Some(d / l);
                        if s < acc + l {
                            return d / l;
                        }
                    }
                    acc += l;
                }
                // `s` is the full length: the direction of the last non-empty segment
                // (constructors guarantee there is one).
                last.unwrap_or_else(|| P2::new(1.0, 0.0))
            }
        }
    }

    /// The points at arc lengths `s` (m), in one pass for polylines when `s` is sorted
    /// ascending (unsorted input is still correct, just slower).
    pub fn points_at(&self, s: &[f64]) -> Vec<P2> {
        let total = self.length();
        match self {
            Curve::Line { from, to } => {
                let (a, b) = (p2(*from), p2(*to));
                s.iter()
                    .map(|&si| a + (b - a) * (si.clamp(0.0, total) / total))
                    .collect()
            }
            Curve::Arc {
                center,
                radius,
                start,
                sweep,
            } => s
                .iter()
                .map(|&si| {
                    let a = start + sweep.signum() * si.clamp(0.0, total) / radius;
                    p2(*center) + *radius * P2::new(a.cos(), a.sin())
                })
                .collect(),
            Curve::Polyline { points } => {
                let cum: Vec<f64> = std::iter::once(0.0)
                    .chain(points.windows(2).scan(0.0, |acc, w| {
                        *acc += (p2(w[1]) - p2(w[0])).norm();
                        Some(*acc)
                    }))
                    .collect();
                let mut seg = 0;
                s.iter()
                    .map(|&si| {
                        let si = si.clamp(0.0, total);
                        if seg >= cum.len() - 1 || si < cum[seg] {
                            seg = 0;
                        }
                        while seg + 2 < cum.len() && si > cum[seg + 1] {
                            seg += 1;
                        }
                        let l = cum[seg + 1] - cum[seg];
                        let (a, b) = (p2(points[seg]), p2(points[seg + 1]));
                        if l > 0.0 {
                            a + (b - a) * ((si - cum[seg]) / l)
                        } else {
                            a
                        }
                    })
                    .collect()
            }
        }
    }
}
