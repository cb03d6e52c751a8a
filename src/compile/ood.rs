//! Out of distribution (W0701): is a drawn cut unlike the demonstrations of the skill
//! that recognised it?
//!
//! Four tests, any of which flags the cut:
//!
//! - **Likelihood**: the cut's log-likelihood under its recognised skill is more than
//!   [`OOD_MARGIN_STD`] training standard deviations below the lowest log-likelihood a
//!   training demonstration got ([`ood_threshold`]).
//! - **Length**: the drawn length lies outside the recognised skill's demonstrated range
//!   (`cut_length` min to max in the library) by more than [`LENGTH_TOLERANCE`], as a
//!   ratio: shorter than `min / (1 + tol)` or longer than `max · (1 + tol)`.
//! - **Sweep** and **curvature**: how far the drawn curve turns, and that over its
//!   length, outside the skill's demonstrated `cut_sweep` / `cut_curvature` by more than
//!   [`SWEEP_TOLERANCE`] / [`CURVATURE_TOLERANCE`] plus [`LENGTH_TOLERANCE`] of the
//!   nearer bound ([`beyond`]); skipped for a library that does not record them.
//!
//! The likelihood alone is not monotone in how far a cut lies from the demonstrations:
//! recognition compares shapes at the phases of the skill's cutting segment, with a
//! covariance broad enough along the length-scaling direction that a 5 mm line scores
//! inside `arc_cw`'s training range while 40 mm lines do not, and a 19 mm line is given to
//! an arc skill. The other tests are: each distance grows with how far the cut is outside
//! the range, and once past the tolerance every cut farther out is flagged too.

use crate::library::format::Stats;
use crate::skills::SkillModel;

/// How far below its skill's training log-likelihoods a cut may score before it is
/// flagged as out of distribution, in training standard deviations below the minimum.
pub const OOD_MARGIN_STD: f64 = 3.0;

/// How far outside the recognised skill's demonstrated lengths a cut may be, as a
/// fraction of the nearer bound, before it is out of distribution: 0.2 accepts a cut up
/// to 20% longer than the longest demonstration, or as short as the shortest one
/// divided by 1.2. About the spread of the straight skills' lengths (8% and 10% of
/// their means), so a length between two skills' ranges is flagged under either.
pub const LENGTH_TOLERANCE: f64 = 0.2;

/// How far outside the recognised skill's demonstrated sweeps (`cut_sweep`) a cut's sweep
/// may be before it is out of distribution: this much (rad, 10°) plus
/// [`LENGTH_TOLERANCE`] of the nearer bound. The demonstrated straight cuts turn by up
/// to ±25° on their smoothed paths, the arcs by 37° to 143°.
pub const SWEEP_TOLERANCE: f64 = 10.0 * std::f64::consts::PI / 180.0;

/// How far outside the demonstrated mean curvatures (`cut_curvature`) a cut's may be:
/// this much (1/m, a radius of 500 mm) plus [`LENGTH_TOLERANCE`] of the nearer bound.
pub const CURVATURE_TOLERANCE: f64 = 2.0;

/// How far `x` lies outside `range` (min to max) beyond `absolute + relative · |bound|`
/// of the nearer bound: positive outside that band, growing with the distance; zero or
/// negative within it.
pub fn beyond(x: f64, range: &Stats, absolute: f64, relative: f64) -> f64 {
    let below = range.min - absolute - relative * range.min.abs() - x;
    let above = x - (range.max + absolute + relative * range.max.abs());
    below.max(above)
}

/// The log-likelihood below which a cut scored by component `k` is out of distribution.
pub fn ood_threshold(model: &SkillModel, k: usize) -> f64 {
    let s = &model.library.components[k].training_log_likelihood;
    s.min - OOD_MARGIN_STD * s.std.max(1.0)
}

/// How far `length` lies outside the demonstrated range `lengths` (min to max), as the
/// logarithm of the ratio to the nearer bound: 0 inside the range, growing without
/// bound as the cut gets shorter than the shortest or longer than the longest.
pub fn length_distance(length: f64, lengths: &Stats) -> f64 {
    if length < lengths.min {
        (lengths.min / length).ln()
    } else if length > lengths.max {
        (length / lengths.max).ln()
    } else {
        0.0
    }
}

/// Why a cut is out of distribution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Verdict {
    /// The recognised skill's log-likelihood is below [`ood_threshold`].
    pub unlikely: bool,
    /// The drawn length is outside the demonstrated range by more than the tolerance:
    /// `Some(true)` shorter, `Some(false)` longer.
    pub shorter: Option<bool>,
    /// The drawn sweep is outside the demonstrated sweeps by more than the tolerance
    /// (never for a library that does not record them).
    pub sweep: bool,
    /// The drawn mean curvature is outside the demonstrated ones likewise.
    pub curvature: bool,
}

impl Verdict {
    /// Flagged by either test.
    pub fn is_out(&self) -> bool {
        self.unlikely || self.shorter.is_some() || self.sweep || self.curvature
    }
}

/// The shape of a drawn cut the verdict compares with the demonstrations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shape {
    /// Length in the board plane (m).
    pub length: f64,
    /// How far it turns (rad, counter-clockwise positive).
    pub sweep: f64,
}

impl Shape {
    /// The shape of a drawn curve.
    pub fn of(curve: &crate::geom::Curve) -> Shape {
        Shape {
            length: curve.length(),
            sweep: curve.sweep(),
        }
    }

    /// Mean curvature: sweep over length (1/m).
    pub fn curvature(&self) -> f64 {
        self.sweep / self.length.max(1e-9)
    }
}

/// The verdict on a cut of `shape` that component `k` recognised with `log_likelihood`.
pub fn assess(model: &SkillModel, k: usize, log_likelihood: f64, shape: Shape) -> Verdict {
    let c = &model.library.components[k];
    let lengths = &c.cut_length;
    let far = length_distance(shape.length, lengths) > LENGTH_TOLERANCE.ln_1p();
    let outside = |range: &Option<Stats>, x: f64, absolute: f64| {
        range
            .as_ref()
            .is_some_and(|r| beyond(x, r, absolute, LENGTH_TOLERANCE) > 0.0)
    };
    Verdict {
        unlikely: log_likelihood < ood_threshold(model, k),
        shorter: far.then_some(shape.length < lengths.min),
        sweep: outside(&c.cut_sweep, shape.sweep, SWEEP_TOLERANCE),
        curvature: outside(&c.cut_curvature, shape.curvature(), CURVATURE_TOLERANCE),
    }
}
