//! Sampling: the continuous-time pieces of a program (travel spans and cut paths)
//! evaluated at `n * period`, with every quaternion kept in the hemisphere of the one
//! before it, and the list of segments for previews and reports.

use super::interp::CutInterp;
use super::quintic::Quintic;
use super::{slerp, CutPath, Pose, Sample, Segment, SegmentKind, Trajectory};
use nalgebra::UnitQuaternion;

/// How a move span turns the tool.
#[derive(Debug, Clone, Copy)]
pub(super) enum Turn {
    /// SLERP from `a` to `b` along the minimum-jerk progress of the span.
    Slerp(UnitQuaternion<f64>, UnitQuaternion<f64>),
    /// `base ⊗ exp(r(t))`.
    Blend(UnitQuaternion<f64>, Quintic),
}

/// What a piece is made of.
#[derive(Debug, Clone)]
pub(super) enum Body<'a> {
    /// A travel span: position and how the tool turns.
    Move(Box<(Quintic, Turn)>),
    /// A cut's own path.
    Cut(CutInterp<'a>, &'a CutPath),
}

/// One continuous-time piece of the program.
#[derive(Debug, Clone)]
pub(super) struct Piece<'a> {
    /// Start time in the program (s).
    pub start: f64,
    /// Duration (s).
    pub duration: f64,
    /// Segment kind of a travel span (a cut's samples take theirs from the cut's phases).
    pub kind: SegmentKind,
    /// Cut index, as [`Sample::cut`].
    pub cut: Option<usize>,
    /// The curve.
    pub body: Body<'a>,
}

fn min_jerk(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * x * (10.0 + x * (-15.0 + 6.0 * x))
}

impl Piece<'_> {
    fn end(&self) -> f64 {
        self.start + self.duration
    }

    fn eval(&self, t: f64) -> (Pose, SegmentKind) {
        let local = (t - self.start).clamp(0.0, self.duration);
        match &self.body {
            Body::Move(span) => {
                let (pos, turn) = &**span;
                let q = match turn {
                    Turn::Slerp(a, b) => slerp(a, b, min_jerk(local / self.duration)),
                    Turn::Blend(base, r) => {
                        base * UnitQuaternion::from_scaled_axis(r.position(local))
                    }
                };
                (Pose::new(pos.position(local), q), self.kind)
            }
            Body::Cut(interp, path) => (interp.pose(local), path.kind_at(local)),
        }
    }
}

/// A program joined but not yet sampled: its pieces, end time and period. Samples can be
/// taken in blocks ([`Plan::sample_block`]) so that a long program is checked and written
/// without holding all its samples ([`super::build`] takes them all at once).
#[derive(Debug, Clone)]
pub struct Plan<'a> {
    pub(super) pieces: Vec<Piece<'a>>,
    pub(super) end: f64,
    pub(super) period: f64,
    pub(super) home: Pose,
}

impl Plan<'_> {
    /// The output sample period (s).
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Number of samples, `round(end / period) + 1`.
    pub fn len(&self) -> usize {
        (self.end / self.period).round() as usize + 1
    }

    /// Always false: a plan has at least its first sample.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Time of the last sample (s).
    pub fn duration(&self) -> f64 {
        (self.len() - 1) as f64 * self.period
    }

    /// The pieces the samples are taken from, in time order.
    pub fn segments(&self) -> Vec<Segment> {
        segments(&self.pieces)
    }

    /// Number of distinct cut indices among the samples.
    pub fn cut_count(&self) -> usize {
        // Piece `k` gets the samples `i` with `end(k-1) <= i * period < end(k)` (the last
        // piece also those after its end); count the cuts of pieces that get one.
        let n = self.len();
        let period = self.period;
        let mut cuts: Vec<usize> = Vec::new();
        let mut first = 0usize; // first sample index not yet assigned
        for (k, p) in self.pieces.iter().enumerate() {
            let next = if k + 1 == self.pieces.len() {
                n
            } else {
                let past = |i: usize| p.end() <= self.slack_time(i);
                let mut i = ((p.end() / period).ceil().max(0.0) as usize).clamp(first, n);
                while i > first && past(i - 1) {
                    i -= 1;
                }
                while i < n && !past(i) {
                    i += 1;
                }
                i
            };
            if next > first {
                if let Some(c) = p.cut {
                    cuts.push(c);
                }
            }
            first = next;
        }
        cuts.sort_unstable();
        cuts.dedup();
        cuts.len()
    }

    /// The time sample `i` is assigned to a piece by: its time plus a millionth of the
    /// period. Sample `i` belongs to the first piece that ends after that (the last piece
    /// takes the end). Travel is stretched so that each cut starts on the sample grid, so a
    /// cut's first sample lies on a piece boundary up to rounding; the slack gives it to the
    /// cut (whose first pose it is) whatever the rounding, instead of to the travel before
    /// it by the last bit of a sum of durations.
    fn slack_time(&self, i: usize) -> f64 {
        i as f64 * self.period + 1e-6 * self.period
    }

    /// Evaluates samples `range` (indices into `0..len()`) into `out` (cleared first), in
    /// parallel and in order. Quaternions are as evaluated: [`Hemisphere`] puts them on
    /// one side.
    pub fn sample_block(&self, range: std::ops::Range<usize>, out: &mut Vec<Sample>) {
        use rayon::prelude::*;
        let pieces = &self.pieces;
        let period = self.period;
        out.clear();
        out.par_extend(range.into_par_iter().with_min_len(4096).map(|i| {
            let t = i as f64 * period;
            let slack = self.slack_time(i);
            let k = pieces
                .partition_point(|p| p.end() <= slack)
                .min(pieces.len() - 1);
            let piece = &pieces[k];
            let (pose, kind) = piece.eval(t);
            Sample {
                t,
                pose,
                kind,
                cut: piece.cut,
            }
        }));
    }

    /// The home pose (position from the settings, orientation of the first cut's start);
    /// [`Hemisphere::home`] gives it the sign the written samples use.
    pub fn home(&self) -> Pose {
        self.home
    }
}

/// Keeps every quaternion of a sample stream in the hemisphere of the one before it (the
/// first with `w >= 0`), across blocks.
#[derive(Debug, Clone, Default)]
pub struct Hemisphere {
    prev: Option<UnitQuaternion<f64>>,
    first: Option<UnitQuaternion<f64>>,
}

impl Hemisphere {
    /// Flips the quaternions of the next block of samples where needed.
    pub fn fix(&mut self, samples: &mut [Sample]) {
        for s in samples {
            let c = s.pose.orientation.quaternion().coords;
            let flip = match self.prev {
                Some(p) => p.quaternion().coords.dot(&c) < 0.0,
                None => c.w < 0.0,
            };
            if flip {
                s.pose.orientation =
                    UnitQuaternion::new_unchecked(-s.pose.orientation.into_inner());
            }
            self.prev = Some(s.pose.orientation);
            self.first.get_or_insert(s.pose.orientation);
        }
    }

    /// `home` with the sign of the first sample's quaternion (the program starts there).
    pub fn home(&self, home: Pose) -> Pose {
        Pose::new(home.position, self.first.unwrap_or(home.orientation))
    }
}

/// Samples the whole plan at `n * period` for `n = 0 ..= round(end / period)`, every
/// quaternion in the hemisphere of the one before it (the first with `w >= 0`).
pub(super) fn sample(plan: &Plan) -> Trajectory {
    let mut samples = Vec::new();
    plan.sample_block(0..plan.len(), &mut samples);
    let mut hemisphere = Hemisphere::default();
    hemisphere.fix(&mut samples);
    Trajectory {
        period: plan.period,
        home: hemisphere.home(plan.home),
        samples,
        segments: plan.segments(),
    }
}

fn segments(pieces: &[Piece]) -> Vec<Segment> {
    let mut out = Vec::new();
    for p in pieces {
        match &p.body {
            Body::Move(..) => out.push(Segment {
                kind: p.kind,
                cut: p.cut,
                start: p.start,
                end: p.end(),
            }),
            Body::Cut(_, path) => {
                let bounds = [0.0, path.cut_start, path.cut_end, p.duration];
                let kinds = [
                    SegmentKind::Approach,
                    SegmentKind::Cut,
                    SegmentKind::Retract,
                ];
                for (j, kind) in kinds.into_iter().enumerate() {
                    if bounds[j + 1] > bounds[j] {
                        out.push(Segment {
                            kind,
                            cut: p.cut,
                            start: p.start + bounds[j],
                            end: p.start + bounds[j + 1],
                        });
                    }
                }
            }
        }
    }
    out
}
