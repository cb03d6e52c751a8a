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

/// Samples the pieces at `n * period` for `n = 0 ..= round(end / period)`, keeping every
/// quaternion in the hemisphere of the one before it (the first with `w >= 0`).
pub(super) fn sample(pieces: &[Piece], end: f64, period: f64, home: Pose) -> Trajectory {
    use rayon::prelude::*;
    let n = (end / period).round() as usize;
    // Sample `i` belongs to the first piece that ends after `i * period` (the last piece
    // takes the end): evaluated in parallel, collected in order.
    let mut samples: Vec<Sample> = (0..n + 1)
        .into_par_iter()
        .with_min_len(4096)
        .map(|i| {
            let t = i as f64 * period;
            let k = pieces
                .partition_point(|p| p.end() <= t)
                .min(pieces.len() - 1);
            let piece = &pieces[k];
            let (pose, kind) = piece.eval(t);
            Sample {
                t,
                pose,
                kind,
                cut: piece.cut,
            }
        })
        .collect();
    let mut prev: Option<UnitQuaternion<f64>> = None;
    for s in &mut samples {
        let c = s.pose.orientation.quaternion().coords;
        let flip = match prev {
            Some(p) => p.quaternion().coords.dot(&c) < 0.0,
            None => c.w < 0.0,
        };
        if flip {
            s.pose.orientation = UnitQuaternion::new_unchecked(-s.pose.orientation.into_inner());
        }
        prev = Some(s.pose.orientation);
    }
    // The program starts at home: name home with the first sample's quaternion sign.
    let home = Pose::new(home.position, samples[0].pose.orientation);
    Trajectory {
        period,
        samples,
        home,
        segments: segments(pieces),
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
