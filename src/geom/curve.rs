//! The curves a cut can follow: lines, circular arcs and polylines.

use nalgebra::Vector2;
use serde::Serialize;

/// A 2D point or vector in metres.
pub type P2 = Vector2<f64>;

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
    /// `start + sweep` (sweep > 0 counter-clockwise, < 0 clockwise; |sweep| may exceed 2π
    /// only if written so).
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
