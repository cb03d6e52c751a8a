//! Out of distribution (W0701): is a drawn cut unlike the demonstrations of the skill
//! that recognised it?
//!
//! Two tests, either of which flags the cut:
//!
//! - **Likelihood**: the cut's log-likelihood under its recognised skill is more than
//!   [`OOD_MARGIN_STD`] training standard deviations below the lowest log-likelihood a
//!   training demonstration got ([`ood_threshold`]).
//! - **Length**: the drawn length lies outside the recognised skill's demonstrated range
//!   (`cut_length` min to max in the library) by more than [`LENGTH_TOLERANCE`], as a
//!   ratio: shorter than `min / (1 + tol)` or longer than `max · (1 + tol)`.
//!
//! The likelihood alone is not monotone in how far a cut lies from the demonstrations:
//! recognition compares shapes at the phases of the skill's cutting segment, with a
//! covariance broad enough along the length-scaling direction that a 5 mm line scores
//! inside `arc_cw`'s training range while 40 mm lines do not. The length test is: the
//! distance [`length_distance`] grows with how far the length is outside the range, and
//! once past the tolerance every cut farther out is flagged too.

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
}

impl Verdict {
    /// Flagged by either test.
    pub fn is_out(&self) -> bool {
        self.unlikely || self.shorter.is_some()
    }
}

/// The verdict on a cut of `length` (m) that component `k` recognised with
/// `log_likelihood`.
pub fn assess(model: &SkillModel, k: usize, log_likelihood: f64, length: f64) -> Verdict {
    let lengths = &model.library.components[k].cut_length;
    let far = length_distance(length, lengths) > LENGTH_TOLERANCE.ln_1p();
    Verdict {
        unlikely: log_likelihood < ood_threshold(model, k),
        shorter: far.then_some(length < lengths.min),
    }
}
