//! A cut's tracked block: the descent onto its path, the path, the lift off it, on the
//! block's own clock ([`block_pieces`]), planned on the arm's joints ([`block`]); and the
//! home posture the program starts from.

use super::schedule::{Layout, Span};
use super::{JointFailure, Pace, MIN_RAMP};
use crate::motion::interp::CutInterp;
use crate::motion::joints::block::{
    move_time, plan_block, raw_pose, BlockFailure, Continued, Planned,
};
use crate::motion::quintic::{fit, is_still, End, Quintic};
use crate::motion::sample::{Body, Piece, Turn};
use crate::motion::travel::{end_state, ramp_point, safe_quintic, start_state};
use crate::motion::{CutPath, MotionConfig, Pose, SegmentKind};
use crate::robot::arm::Q;
use nalgebra::Vector3;

/// A cut's block before it is placed in time: pieces on the block's own clock.
#[derive(Clone)]
pub(super) struct BlockPieces<'a> {
    /// The descent (if the cut does not start at rest above itself), the cut, the lift.
    pub pieces: Vec<Piece<'a>>,
    /// Their durations.
    pub layout: Layout,
    /// The times of the (slowed) cut's clock between which its edge is below the surface.
    pub contact: (f64, f64),
}

impl BlockPieces<'_> {
    /// The TCP pose at block time `time`.
    pub fn pose(&self, time: f64) -> Pose {
        let pieces = &self.pieces;
        let k = pieces
            .partition_point(|p| p.end_time() <= time)
            .min(pieces.len() - 1);
        let p = &pieces[k];
        p.eval_pose((time - p.start).clamp(0.0, p.duration)).0
    }
}

/// A block and its joint plan.
#[derive(Clone)]
pub(super) struct Block<'a> {
    pub built: BlockPieces<'a>,
    pub joints: Result<Planned, BlockFailure>,
}

/// Builds the pieces of the block of `cut`, starting `raise.0` and ending `raise.1`
/// above the travel height, at `pace`; `contact` if known (from an earlier build of the
/// same block), otherwise found.
pub(super) fn block_pieces<'a>(
    config: &MotionConfig,
    cut: &'a CutPath,
    interp: &CutInterp<'a>,
    raise: (f64, f64),
    pace: Pace,
    contact: Option<(f64, f64)>,
) -> BlockPieces<'a> {
    let slow = pace.travel;
    let interp = &interp.slowed(pace.cut);
    let floor = config.surface_z + config.safe_z;
    // A descent or lift that only brings the tool's turning to rest is still at least
    // MIN_RAMP long: a short stop from the cut's angular velocity and acceleration
    // makes the wrist joints jerk (joint 7 beyond its acceleration limit on naguri_arcs).
    let min = config.period.max(MIN_RAMP);
    let (pos_b, rot_b) = (config.pos_bounds(), config.rot_bounds());
    let zero = End::rest(Vector3::zeros());
    let to = start_state(interp);
    let from = end_state(interp);
    let b = ramp_point(config, &to.pos, -1.0, floor.max(to.pos.p.z) + raise.0);
    let a = ramp_point(config, &from.pos, 1.0, floor.max(from.pos.p.z) + raise.1);
    let clear = config.surface_z + config.clearance;
    // A span from `p0` to `p1`, its turning from `r0` to `r1` about `base`.
    let span = |p0: &End, p1: &End, r0: &End, r1: &End, base| -> (f64, Body<'a>) {
        let (pa, pb, dp) = fit(p0, p1, pos_b, min);
        let (_, _, dr) = fit(r0, r1, rot_b, min);
        let d = dp.max(dr) * slow;
        let body = Body::Move(Box::new((
            safe_quintic(&pa, &pb, d, clear),
            Turn::Blend(base, Quintic::new(r0, r1, d)),
        )));
        (d, body)
    };
    let (w_to, w_from) = (
        End {
            v: to.w,
            a: to.alpha,
            ..zero
        },
        End {
            v: from.w,
            a: from.alpha,
            ..zero
        },
    );
    let descent = (!(is_still(&End::rest(b), &to.pos)
        && to.w == Vector3::zeros()
        && to.alpha == Vector3::zeros()))
    .then(|| span(&End::rest(b), &to.pos, &zero, &w_to, to.q));
    let lift = (!(is_still(&from.pos, &End::rest(a))
        && from.w == Vector3::zeros()
        && from.alpha == Vector3::zeros()))
    .then(|| span(&from.pos, &End::rest(a), &w_from, &zero, from.q));
    let contact = contact.unwrap_or_else(|| contact_times(interp, config.surface_z));
    let layout = Layout {
        descent: descent.as_ref().map(|d| d.0),
        cut: interp.duration(),
        lift: lift.as_ref().map(|l| l.0),
    };
    let (mut descent, mut lift) = (descent.map(|d| d.1), lift.map(|l| l.1));
    let pieces = layout
        .spans()
        .0
        .into_iter()
        .map(|(span, start, duration)| {
            let (cut, body) = match span {
                Span::Descent => (Some(cut.index), descent.take()),
                Span::Cut => (Some(cut.index), Some(Body::Cut(interp.clone(), contact))),
                Span::Lift => (None, lift.take()),
            };
            Piece {
                start,
                duration,
                kind: match span {
                    Span::Cut => SegmentKind::Cut,
                    _ => SegmentKind::Travel,
                },
                cut,
                body: body.expect("a span of the layout has its body"),
                track: None,
            }
        })
        .collect();
    BlockPieces {
        pieces,
        layout,
        contact,
    }
}

/// Builds and plans the block of `cut`, starting `raise.0` and ending `raise.1` above
/// the travel height, at `pace`.
#[allow(clippy::too_many_arguments)]
pub(super) fn block<'a>(
    config: &MotionConfig,
    cut: &'a CutPath,
    interp: &CutInterp<'a>,
    raise: (f64, f64),
    pace: Pace,
    prev: Option<&Continued>,
    seeds: &[Q],
) -> Block<'a> {
    let built = block_pieces(config, cut, interp, raise, pace, None);
    let joints = plan_block(
        &config.robot,
        built.layout.duration(),
        &|t| built.pose(t),
        prev,
        seeds,
        config.tool_bounds(),
    );
    Block { built, joints }
}

/// Height (m) above the surface by which an interval's bound must clear it for the
/// interval to be skipped: far above the rounding of a Hermite evaluation.
const HULL_MARGIN: f64 = 1e-9;

/// The times of a cut's own clock between which its edge is below the surface, found
/// every millisecond; the skill's cutting segment if it never is. Times in an interval
/// of the path whose cubic stays above the surface (its control points do) are not
/// evaluated.
fn contact_times(interp: &CutInterp, surface_z: f64) -> (f64, f64) {
    let d = interp.duration();
    let n = (d / 0.001).ceil().max(1.0) as usize;
    let above: Vec<bool> = (0..interp.intervals())
        .map(|k| interp.lowest_z_bound(k) > surface_z + HULL_MARGIN)
        .collect();
    let below = |k: usize| {
        let t = d * k as f64 / n as f64;
        !above[interp.interval_at(t)] && interp.position(t).z < surface_z
    };
    let first = (0..=n).find(|&k| below(k));
    let last = (0..=n).rev().find(|&k| below(k));
    match (first, last) {
        (Some(f), Some(l)) => (d * f as f64 / n as f64, d * l as f64 / n as f64),
        _ => interp.cut_times(),
    }
}

/// What the home posture is found from: the top of the first block's descent (the first
/// cut's first pose if it has none), that pose, and the posture the first block starts
/// in, if it was planned.
#[derive(Debug, Clone, Copy)]
pub(super) struct HomeFrom {
    pub above: Vector3<f64>,
    pub first_pose: Pose,
    pub near: Option<Q>,
}

impl HomeFrom {
    /// From the first block of a program whose first cut starts at `first_pose`.
    pub fn of(first: &Block, first_pose: &Pose) -> Self {
        let above = match &first.built.pieces[0].body {
            Body::Move(span) => span.0.position(0.0),
            _ => first_pose.position,
        };
        HomeFrom {
            above,
            first_pose: *first_pose,
            near: first.joints.as_ref().ok().map(|j| j.joints.start),
        }
    }
}

/// The home posture and pose.
pub(super) fn home(config: &MotionConfig, from: &HomeFrom) -> Result<(Q, Pose), JointFailure> {
    let robot = &config.robot;
    if let Some(q) = robot.start {
        let (m, j) = robot.margin_of(&q);
        if m < robot.margin {
            return Err(JointFailure::Home { joint: Some(j) });
        }
        let tcp = robot.tcp_iso(&q);
        return Ok((q, Pose::new(tcp.translation.vector, tcp.rotation)));
    }
    let pos = config.home.unwrap_or(from.above);
    let pose = Pose::new(pos, from.first_pose.orientation);
    let target = raw_pose(&pose);
    let near = from.near;
    let mut candidates = robot.solutions_from(&target, near.as_slice());
    if candidates.is_empty() {
        candidates = robot.wide_solutions(&target);
    }
    if candidates.is_empty() {
        // Continued from the arm's postures above the first cut, each walked to the home
        // pose: the home is often reached only from the side the first block did not take.
        let above = raw_pose(&Pose::new(from.above, from.first_pose.orientation));
        candidates = robot
            .wide_solutions(&above)
            .iter()
            .filter_map(|q| robot.reach_from(&target, q))
            .collect();
    }
    // The posture nearest the first block's start, so the first move is short.
    let q = match near {
        Some(n) => candidates
            .into_iter()
            .map(|q| (move_time(robot, &q, &n, config.tool_bounds()), q))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, q)| q),
        None => candidates.into_iter().next(),
    }
    .ok_or(JointFailure::Home { joint: None })?;
    Ok((q, pose))
}
