//! Errors from building or transforming geometry.
//!
//! Messages follow the project's diagnostic style (lowercase, no full stop) and print
//! lengths in millimetres, the unit makers think in; the evaluator wraps them into
//! diagnostics with a stable code and the span of the offending `cut`.

use std::fmt;

/// Why a curve could not be built, transformed or sampled.
#[derive(Debug, Clone, PartialEq)]
pub enum GeomError {
    /// A line, polyline or transformed curve is shorter than [`super::curve::MIN_LENGTH`].
    ZeroLength {
        /// What has no length: "line", "polyline", "arc".
        what: &'static str,
    },
    /// An arc radius is zero or negative (m).
    NonPositiveRadius {
        /// The radius given (m).
        radius: f64,
    },
    /// `arc from P to Q radius r`: the radius is shorter than half the chord.
    RadiusTooSmall {
        /// The radius given (m).
        radius: f64,
        /// Distance from P to Q (m).
        chord: f64,
        /// The smallest radius that reaches: half the chord (m).
        min_radius: f64,
    },
    /// `arc from P to Q`: the two end points are the same point.
    CoincidentEnds,
    /// A polyline with fewer than two points.
    TooFewPoints {
        /// How many points were given.
        found: usize,
    },
    /// A Bezier path whose control points are not `3k + 1` (k ≥ 1).
    BezierPoints {
        /// How many points were given.
        found: usize,
    },
    /// A coordinate, radius or angle is NaN or infinite.
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// The transform collapses the plane onto a line or a point (determinant 0).
    DegenerateTransform,
    /// Sampling asked for fewer than two observation points.
    TooFewSamples {
        /// The count asked for.
        found: usize,
    },
}

/// A length in metres printed in millimetres with at most four decimals.
pub(crate) fn mm(x: f64) -> String {
    let v = (x * 1e3 * 1e4).round() / 1e4;
    format!("{}", if v == 0.0 { 0.0 } else { v })
}

impl GeomError {
    /// A suggested fix, for the diagnostic's `help:` line.
    pub fn help(&self) -> Option<String> {
        match self {
            GeomError::RadiusTooSmall { min_radius, .. } => Some(format!(
                "the radius must be at least half the chord: {} mm",
                mm(*min_radius)
            )),
            GeomError::NonPositiveRadius { .. } => {
                Some("give a radius greater than 0, e.g. `radius 20mm`".into())
            }
            GeomError::CoincidentEnds => Some(
                "for a full circle use `arc center C radius r from a to a` (same angle)".into(),
            ),
            GeomError::TooFewPoints { .. } => Some("list at least two points: `[p0, p1]`".into()),
            GeomError::BezierPoints { found } => Some(bezier_help(*found)),
            GeomError::DegenerateTransform => {
                Some("a `scale` factor of 0 flattens everything inside the block".into())
            }
            GeomError::TooFewSamples { .. } => Some("use `samples=2` or more".into()),
            _ => None,
        }
    }
}

/// The help for a Bezier of `found` points: the nearest valid counts.
fn bezier_help(found: usize) -> String {
    let below = found.saturating_sub(1) / 3 * 3 + 1;
    let above = below + 3;
    if found < 4 {
        "a segment is `[start, control, control, end]`: 4 points".into()
    } else {
        format!(
            "drop {} point(s) for {below}, or add {} for {above}: each segment after the first adds two control points and an end",
            found - below,
            above - found
        )
    }
}

impl fmt::Display for GeomError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GeomError::ZeroLength { what } => write!(f, "{what} has zero length"),
            GeomError::NonPositiveRadius { radius } => {
                write!(f, "arc radius must be positive, found {} mm", mm(*radius))
            }
            GeomError::RadiusTooSmall { radius, chord, .. } => write!(
                f,
                "arc radius {} mm is too small for end points {} mm apart",
                mm(*radius),
                mm(*chord)
            ),
            GeomError::CoincidentEnds => write!(f, "arc start and end points coincide"),
            GeomError::TooFewPoints { found } => {
                write!(f, "a polyline needs at least 2 points, found {found}")
            }
            GeomError::BezierPoints { found } => write!(
                f,
                "a bezier path needs 4, 7, 10, ... points (a start, then two control points and an end per segment), found {found}"
            ),
            GeomError::NonFinite { what } => write!(f, "{what} is not a finite number"),
            GeomError::DegenerateTransform => {
                write!(
                    f,
                    "the transform collapses the drawing onto a line or a point"
                )
            }
            GeomError::TooFewSamples { found } => {
                write!(f, "a cut needs at least 2 samples, found {found}")
            }
        }
    }
}

impl std::error::Error for GeomError {}
