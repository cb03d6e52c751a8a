//! Sampling a cut into observations at equal arc length, and its local frame.
//!
//! The skills are learned in a local frame per demonstration and conditioned on the
//! drawn curve expressed in the same kind of frame (DESIGN.md "Drawing side"). This
//! module does the drawing side: `m` points at equal arc length (phase `z_O = i/(m-1)`
//! from 0 to 1), and a frame built like the study's demonstration frame with its origin
//! at the first point.

use super::curve::{Curve, P2};
use super::error::GeomError;
use serde::Serialize;

/// Observation points per cut when the program does not say (`samples=`).
///
/// 50 points put one observation every 0.6 mm on a 30 mm cut and every 1.9 mm on a
/// 90° arc of 60 mm radius (94 mm long): dense enough that the conditioned path is
/// pinned to the drawing to well under a millimetre between observations for the
/// study's cuts (30–90 mm), while the observation vector (2 × 50 = 100 values) keeps
/// recognition and conditioning cheap (a 100 × 100 solve per component, and the gain
/// can be reused for equal phases).
pub const DEFAULT_SAMPLES: usize = 50;

/// A cut's local frame in workpiece coordinates: the origin is the cut's first point,
/// the y-axis points along the start of the cut, the x-axis is the y-axis turned
/// clockwise by 90° (`x = y × z` with z up), so the frame is right-handed with z up.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LocalFrame {
    /// Origin (m, workpiece coordinates).
    pub origin: P2,
    /// Unit x-axis.
    pub x_axis: P2,
    /// Unit y-axis.
    pub y_axis: P2,
}

impl LocalFrame {
    /// The frame with `origin` and unit y-axis `y` (x follows as `y × z`).
    pub fn from_y_axis(origin: P2, y: P2) -> LocalFrame {
        LocalFrame {
            origin,
            x_axis: P2::new(y.y, -y.x),
            y_axis: y,
        }
    }

    /// Coordinates of the workpiece point `p` in this frame.
    pub fn to_local(&self, p: P2) -> P2 {
        let d = p - self.origin;
        P2::new(d.dot(&self.x_axis), d.dot(&self.y_axis))
    }

    /// The workpiece point whose coordinates in this frame are `q`.
    pub fn to_world(&self, q: P2) -> P2 {
        self.origin + q.x * self.x_axis + q.y * self.y_axis
    }

    /// Heading of the frame's y-axis in the workpiece (rad, counter-clockwise from the
    /// workpiece x-axis).
    pub fn heading(&self) -> f64 {
        self.y_axis.y.atan2(self.y_axis.x)
    }

    /// Build the frame of equally spaced samples `points` (at arc lengths `s`): origin
    /// at the first point; the y-axis is the normalised mean of the unit vectors from
    /// the origin to every sample whose arc length from the origin is at most `window`
    /// (m). When no sample lies within the window (it is shorter than the sample
    /// spacing, or not positive) the second sample alone is used; if the mean vanishes
    /// (a curve that doubles back), `fallback` (the start tangent) is used.
    pub fn from_samples(points: &[P2], s: &[f64], window: f64, fallback: P2) -> LocalFrame {
        let origin = points[0];
        let mut sum = P2::zeros();
        let mut n = 0;
        for (p, &si) in points.iter().zip(s).skip(1) {
            if si > window {
                break;
            }
            let d = p - origin;
            let l = d.norm();
            if l > 0.0 {
                sum += d / l;
                n += 1;
            }
        }
        if n == 0 {
            if let Some(d) = points.get(1).map(|p| p - origin) {
                if d.norm() > 0.0 {
                    sum = d / d.norm();
                }
            }
        }
        let y = if sum.norm() > 1e-9 {
            sum.normalize()
        } else {
            fallback.normalize()
        };
        LocalFrame::from_y_axis(origin, y)
    }
}

/// A cut as the skills see it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Observations {
    /// Phase `z_O` of each sample, `i / (m - 1)`, from 0 to 1.
    pub phase: Vec<f64>,
    /// Sample points in workpiece coordinates (m).
    pub points: Vec<P2>,
    /// The same points in the local frame (m); the observed x and y.
    pub local: Vec<P2>,
    /// The cut's local frame.
    pub frame: LocalFrame,
}

/// Sample `curve` into `m` points at equal arc length (exact for lines and arcs, by
/// cumulative segment length for polylines), the first at its start and the last at
/// its end, and build its local frame with the averaging `window` (m of arc length;
/// the study's `w_avg` on the drawing side). Errors when `m < 2`.
pub fn sample(curve: &Curve, m: usize, window: f64) -> Result<Observations, GeomError> {
    if m < 2 {
        return Err(GeomError::TooFewSamples { found: m });
    }
    let total = curve.length();
    let last = (m - 1) as f64;
    let phase: Vec<f64> = (0..m).map(|i| i as f64 / last).collect();
    let s: Vec<f64> = phase.iter().map(|z| z * total).collect();
    let points = curve.points_at(&s);
    let frame = LocalFrame::from_samples(&points, &s, window, curve.tangent_at(0.0));
    let local = points.iter().map(|p| frame.to_local(*p)).collect();
    Ok(Observations {
        phase,
        points,
        local,
        frame,
    })
}
