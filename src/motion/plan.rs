//! Joining the cuts into one timed program, in Cartesian and in joint space.
//!
//! Each cut becomes a tracked block: the descent from rest above its start onto the cut
//! (the travel height: the safe height above the surface, or the cut's own start if
//! higher), the cut's adapted path, and the lift to rest above its end; see
//! [`super::travel`] for the Cartesian spans. Blocks are planned independently and in
//! parallel ([`super::joints::block::plan_block`]): each gets the start posture that
//! carries it with the largest joint margin. The arm then moves between blocks in joint
//! space ([`super::joints::moves`]), from the home posture to the first block, from
//! block to block, and back home. Where a joint move's tool would dip below the travel
//! height (turning the wrist swings the tool), the two blocks it joins start and end
//! higher, and are planned again (at most [`RAISE_ROUNDS`] times).
//!
//! Timing: each joint move is stretched so that the next cut starts on the output sample
//! grid, and the last so that the program ends on it.
//!
//! The home posture is the program's `robot start=` posture if it has one (the home pose
//! is then its forward kinematics); otherwise the best solution for the home pose: the
//! header's `home at=` position (or above the first cut's start) in the first cut's
//! first orientation.

use super::interp::CutInterp;
use super::joints::block::{move_time, plan_block, raw_pose, BlockFailure, Planned};
use super::joints::moves::{JointMove, ToolBounds};
use super::joints::RobotConfig;
use super::quintic::{fit, is_still, End, Quintic};
use super::sample::{sample, Body, Piece, Plan, Track, Turn};
use super::travel::{
    end_state, ramp_point, safe_quintic, start_state, validate_program, within_samples, MAX_SAMPLES,
};
use super::{CutPath, MotionConfig, MotionError, Pose, SegmentKind, Trajectory};
use crate::robot::arm::Q;
use nalgebra::Vector3;

/// How much longer than the travel bounds allow a failing block's descent and lift are
/// made, tried in turn (1: as planned first, with more seeds).
const SLOWER: [f64; 4] = [1.0, 2.0, 3.0, 5.0];

/// Most times the blocks next to a dipping joint move are raised and planned again.
pub const RAISE_ROUNDS: usize = 4;
/// Height a joint move's tool keeps above the clearance floor (m).
const DIP_ALLOWANCE: f64 = 0.003;

/// Where the arm could not carry the program.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointFailure {
    /// A cut's block (its descent, path and lift).
    Cut {
        /// Index of the cut.
        cut: usize,
        /// Time of the failure from the start of the cut's own path (s; negative in the
        /// descent onto it).
        t: f64,
        /// What failed.
        failure: BlockFailure,
    },
    /// The home pose has no posture within the limits, or the `robot start` posture is
    /// outside them.
    Home {
        /// The joint outside its limits, if a start posture was given.
        joint: Option<usize>,
    },
}

impl JointFailure {
    /// A lowercase description: what fails, where, the value against the limit.
    pub fn describe(&self) -> String {
        match *self {
            JointFailure::Cut { cut, t, failure } => {
                let at = if t < 0.0 {
                    format!(
                        "{:.2} s before cut {cut} starts (in the descent onto it)",
                        -t
                    )
                } else {
                    format!("{t:.2} s into cut {cut}")
                };
                match failure {
                    BlockFailure::Unreachable { .. } => {
                        format!("the arm cannot reach the tool pose {at} within its joint limits")
                    }
                    BlockFailure::JointLimit { joint, value, .. } => format!(
                        "joint {} would reach {value:.3} rad {at}, within the margin of its limit",
                        joint + 1
                    ),
                    BlockFailure::Reconfiguration { joint, step, .. } => format!(
                        "following the cut needs joint {} to jump {step:.2} rad {at}: no single arm configuration carries the whole cut",
                        joint + 1
                    ),
                    BlockFailure::JointSpeed { joint, speed, .. } => format!(
                        "joint {} would have to turn at {speed:.2} rad/s {at}, above {:.0}% of its limit",
                        joint + 1,
                        super::joints::block::SPEED_FRACTION * 100.0
                    ),
                    BlockFailure::JointAcceleration { joint, accel, .. } => format!(
                        "joint {} would have to accelerate at {accel:.1} rad/s² {at}, above {:.0}% of its limit",
                        joint + 1,
                        super::joints::block::SPEED_FRACTION * 100.0
                    ),
                    BlockFailure::Singular { sigma, .. } => format!(
                        "the arm passes close to a singularity {at} (smallest singular value {sigma:.3}, limit {:.3})",
                        super::joints::block::MIN_SINGULAR_VALUE
                    ),
                }
            }
            JointFailure::Home { joint: Some(j) } => format!(
                "the start posture has joint {} within the margin of its limit",
                j + 1
            ),
            JointFailure::Home { joint: None } => {
                "the arm cannot take the home pose within its joint limits".into()
            }
        }
    }
}

/// A cut's block before it is placed in time: pieces on the block's own clock.
struct Block<'a> {
    pieces: Vec<Piece<'a>>,
    /// Duration of the descent before the cut's path (s).
    descent: f64,
    duration: f64,
    joints: Result<Planned, BlockFailure>,
}

/// Builds and plans the block of `cut`, starting `raise.0` and ending `raise.1` above
/// the travel height, its descent and lift `slow` times as long as the travel bounds
/// allow.
#[allow(clippy::too_many_arguments)]
fn block<'a>(
    config: &MotionConfig,
    cut: &'a CutPath,
    interp: &CutInterp<'a>,
    raise: (f64, f64),
    slow: f64,
    prev: Option<&Q>,
    seeds: &[Q],
) -> Block<'a> {
    let floor = config.surface_z + config.safe_z;
    let min = config.period;
    let (pos_b, rot_b) = (config.pos_bounds(), config.rot_bounds());
    let zero = End::rest(Vector3::zeros());
    let to = start_state(interp);
    let from = end_state(interp);
    let b = ramp_point(config, &to.pos, -1.0, floor.max(to.pos.p.z) + raise.0);
    let a = ramp_point(config, &from.pos, 1.0, floor.max(from.pos.p.z) + raise.1);
    let clear = config.surface_z + config.clearance;
    let mut pieces = Vec::with_capacity(3);
    let mut t = 0.0;
    let w_to = End { v: to.w, ..zero };
    if !(is_still(&End::rest(b), &to.pos) && to.w == Vector3::zeros()) {
        let (da, db, dp) = fit(&End::rest(b), &to.pos, pos_b, min);
        let (_, _, dr) = fit(&zero, &w_to, rot_b, min);
        let d = dp.max(dr) * slow;
        pieces.push(Piece {
            start: 0.0,
            duration: d,
            kind: SegmentKind::Travel,
            cut: Some(cut.index),
            body: Body::Move(Box::new((
                safe_quintic(&da, &db, d, clear),
                Turn::Blend(to.q, Quintic::new(&zero, &w_to, d)),
            ))),
            track: None,
        });
        t = d;
    }
    let descent = t;
    pieces.push(Piece {
        start: t,
        duration: cut.duration(),
        kind: SegmentKind::Cut,
        cut: Some(cut.index),
        body: Body::Cut(interp.clone(), contact(interp, cut, config.surface_z)),
        track: None,
    });
    t += cut.duration();
    let w_from = End { v: from.w, ..zero };
    if !(is_still(&from.pos, &End::rest(a)) && from.w == Vector3::zeros()) {
        let (la, lb, lp) = fit(&from.pos, &End::rest(a), pos_b, min);
        let (_, _, lr) = fit(&w_from, &zero, rot_b, min);
        let d = lp.max(lr) * slow;
        pieces.push(Piece {
            start: t,
            duration: d,
            kind: SegmentKind::Travel,
            cut: None,
            body: Body::Move(Box::new((
                safe_quintic(&la, &lb, d, clear),
                Turn::Blend(from.q, Quintic::new(&w_from, &zero, d)),
            ))),
            track: None,
        });
        t += d;
    }
    let pose = |time: f64| -> Pose {
        let k = pieces
            .partition_point(|p| p.end_time() <= time)
            .min(pieces.len() - 1);
        let p = &pieces[k];
        p.eval_pose((time - p.start).clamp(0.0, p.duration)).0
    };
    let joints = plan_block(&config.robot, t, &pose, prev, seeds);
    Block {
        pieces,
        descent,
        duration: t,
        joints,
    }
}

/// The times of a cut's own clock between which its edge is below the surface, found
/// every millisecond; the skill's cutting segment if it never is.
fn contact(interp: &CutInterp, cut: &CutPath, surface_z: f64) -> (f64, f64) {
    let d = cut.duration();
    let n = (d / 0.001).ceil().max(1.0) as usize;
    let below = |k: usize| interp.pose(d * k as f64 / n as f64).position.z < surface_z;
    let first = (0..=n).find(|&k| below(k));
    let last = (0..=n).rev().find(|&k| below(k));
    match (first, last) {
        (Some(f), Some(l)) => (d * f as f64 / n as f64, d * l as f64 / n as f64),
        _ => (cut.cut_start, cut.cut_end),
    }
}

/// The home posture and pose.
fn home(
    config: &MotionConfig,
    first: &Block,
    first_pose: &Pose,
) -> Result<(Q, Pose), JointFailure> {
    let robot = &config.robot;
    if let Some(q) = robot.start {
        let (m, j) = robot.margin_of(&q);
        if m < robot.margin {
            return Err(JointFailure::Home { joint: Some(j) });
        }
        let tcp = robot.tcp_iso(&q);
        return Ok((q, Pose::new(tcp.translation.vector, tcp.rotation)));
    }
    let above = match &first.pieces[0].body {
        Body::Move(span) => span.0.position(0.0),
        _ => first_pose.position,
    };
    let pos = config.home.unwrap_or(above);
    let pose = Pose::new(pos, first_pose.orientation);
    let target = raw_pose(&pose);
    let near = first.joints.as_ref().ok().map(|j| j.joints.start);
    let mut candidates = robot.solutions_from(&target, near.as_slice());
    if candidates.is_empty() {
        candidates = robot.wide_solutions(&target);
    }
    // The posture nearest the first block's start, so the first move is short.
    let q = match near {
        Some(n) => candidates
            .into_iter()
            .min_by(|a, b| move_time(robot, a, &n).total_cmp(&move_time(robot, b, &n))),
        None => candidates.into_iter().next(),
    }
    .ok_or(JointFailure::Home { joint: None })?;
    Ok((q, pose))
}

/// Joins the whole program without sampling it: home posture, the cuts' blocks joined by
/// joint moves, return home. Cuts are taken in the order given; a program of
/// `max_samples` samples or more at `config.period` is an error, and so is one the arm
/// cannot carry ([`MotionError::Joints`], every failing cut).
pub fn plan_joints<'a>(
    cuts: &'a [CutPath],
    config: &MotionConfig,
    max_samples: usize,
) -> Result<Plan<'a>, MotionError> {
    use rayon::prelude::*;
    validate_program(cuts, config)?;
    let interps: Vec<CutInterp> = cuts.iter().map(CutInterp::new).collect();
    let mut raise = vec![(0.0, 0.0); cuts.len()];
    // In program order, each block continued from the posture the one before ends in.
    let mut blocks: Vec<Block> = Vec::with_capacity(cuts.len());
    for i in 0..cuts.len() {
        let from = blocks
            .last()
            .and_then(|b: &Block| b.joints.as_ref().ok())
            .map(|j| j.joints.end);
        blocks.push(block(
            config,
            &cuts[i],
            &interps[i],
            raise[i],
            1.0,
            from.as_ref(),
            &[],
        ));
    }
    // Blocks no posture carries: again, with the home posture and the posture the block
    // before ends in as further seeds, and then with the descent and lift slowed down
    // (where the joints would move too fast for them).
    let mut slow = vec![1.0; cuts.len()];
    if blocks.iter().any(|b| b.joints.is_err()) {
        let q_home = home(config, &blocks[0], &cuts[0].poses[0])
            .ok()
            .map(|h| h.0);
        for i in 0..blocks.len() {
            for s in SLOWER {
                if blocks[i].joints.is_ok() {
                    break;
                }
                let mut seeds: Vec<Q> = q_home.into_iter().collect();
                if let Some(Ok(p)) = i.checked_sub(1).map(|j| blocks[j].joints.as_ref()) {
                    seeds.push(p.joints.end);
                }
                let b = block(config, &cuts[i], &interps[i], raise[i], s, None, &seeds);
                slow[i] = s;
                blocks[i] = b;
            }
        }
    }
    let failures: Vec<JointFailure> = blocks
        .iter()
        .zip(cuts)
        .filter_map(|(b, c)| {
            b.joints.as_ref().err().map(|f| JointFailure::Cut {
                cut: c.index,
                t: f.time() - b.descent,
                failure: *f,
            })
        })
        .collect();
    if !failures.is_empty() {
        return Err(MotionError::Joints(failures));
    }
    let (q_home, home_pose) =
        home(config, &blocks[0], &cuts[0].poses[0]).map_err(|f| MotionError::Joints(vec![f]))?;
    let joints = |b: &Block| b.joints.as_ref().expect("planned").joints;
    let floor = config.surface_z + config.clearance + DIP_ALLOWANCE;
    let bounds = ToolBounds {
        speed: config.travel_speed,
        angular_speed: config.travel_angular_speed,
    };
    // Raise the blocks next to dipping joint moves.
    for _ in 0..RAISE_ROUNDS {
        let mut redo = vec![false; blocks.len()];
        for i in 0..=blocks.len() {
            let qa = if i == 0 {
                q_home
            } else {
                joints(&blocks[i - 1]).end
            };
            let qb = if i == blocks.len() {
                q_home
            } else {
                joints(&blocks[i]).start
            };
            let (_, sweep) = JointMove::new(&config.robot, qa, qb, bounds, 0.0);
            let dip = floor - sweep.lowest_tcp;
            if dip > 0.0 {
                let by = dip + 0.01;
                if i > 0 {
                    raise[i - 1].1 += by;
                    redo[i - 1] = true;
                }
                if i < blocks.len() {
                    raise[i].0 += by;
                    redo[i] = true;
                }
            }
        }
        if !redo.iter().any(|&r| r) {
            break;
        }
        let again: Vec<(usize, Block)> = (0..blocks.len())
            .into_par_iter()
            .filter(|&i| redo[i])
            .map(|i| {
                let start = joints(&blocks[i]).start;
                (
                    i,
                    block(
                        config,
                        &cuts[i],
                        &interps[i],
                        raise[i],
                        slow[i],
                        Some(&start),
                        &[],
                    ),
                )
            })
            .collect();
        for (i, b) in again {
            if b.joints.is_ok() {
                blocks[i] = b;
            }
        }
    }
    assemble(config, cuts, blocks, q_home, home_pose, bounds, max_samples)
}

/// Heights (m) a joint move that would dip is lifted to, tried in turn: its ends are
/// raised straight up by this much and the move made between the raised postures.
const VIA_LIFTS: [f64; 4] = [0.05, 0.1, 0.2, 0.3];

/// The joint moves from `qa` to `qb`: the direct move if its tool stays above `floor`;
/// otherwise up from `qa`, across, and down to `qb`, at the lowest of [`VIA_LIFTS`] at
/// which no part dips. The direct move if none clears (the checks then report it).
fn route(robot: &RobotConfig, qa: Q, qb: Q, floor: f64, bounds: ToolBounds) -> Vec<JointMove> {
    let (direct, sweep) = JointMove::new(robot, qa, qb, bounds, 0.0);
    if sweep.lowest_tcp >= floor {
        return vec![direct];
    }
    let lifted = |q: &Q, h: f64| -> Option<Q> {
        let mut tcp = robot.tcp(q);
        tcp.p[2] += h;
        robot.reach_from(&tcp, q)
    };
    for h in VIA_LIFTS {
        let (Some(ua), Some(ub)) = (lifted(&qa, h), lifted(&qb, h)) else {
            continue;
        };
        let legs =
            [(qa, ua), (ua, ub), (ub, qb)].map(|(a, b)| JointMove::new(robot, a, b, bounds, 0.0));
        if legs.iter().all(|(_, s)| s.lowest_tcp >= floor) {
            return legs.into_iter().map(|(m, _)| m).collect();
        }
    }
    vec![direct]
}

/// Places the blocks in time, joined by joint moves on the sample grid.
fn assemble<'a>(
    config: &MotionConfig,
    cuts: &'a [CutPath],
    blocks: Vec<Block<'a>>,
    q_home: Q,
    home_pose: Pose,
    bounds: ToolBounds,
    max_samples: usize,
) -> Result<Plan<'a>, MotionError> {
    let period = config.period;
    let robot = &config.robot;
    let floor = config.surface_z + config.clearance + DIP_ALLOWANCE;
    let mut pieces: Vec<Piece<'a>> = Vec::new();
    let mut tracks = Vec::with_capacity(blocks.len());
    let mut t = 0.0;
    let mut q = q_home;
    let n = blocks.len();
    let on_grid = |end: f64| (end / period - 1e-9).ceil() * period - end;
    for (i, b) in blocks.into_iter().enumerate() {
        let planned = b.joints.expect("planned");
        let bj = planned.joints;
        let mut moves = route(robot, q, bj.start, floor, bounds);
        let total: f64 = moves.iter().map(|m| m.duration).sum();
        if let Some(last) = moves.last_mut() {
            last.duration += on_grid(t + total + b.descent).max(0.0);
        }
        let kind = if i == 0 {
            SegmentKind::Home
        } else {
            SegmentKind::Travel
        };
        for mv in moves.into_iter().filter(|m| m.duration > 0.0) {
            pieces.push(Piece {
                start: t,
                duration: mv.duration,
                kind,
                cut: Some(cuts[i].index),
                body: Body::Joint(mv),
                track: None,
            });
            t += mv.duration;
        }
        tracks.push(Track {
            first: pieces.len(),
            origin: t,
            planned,
        });
        let next = cuts.get(i + 1).map(|c| c.index);
        for mut p in b.pieces {
            p.start += t;
            p.track = Some(i);
            if matches!(p.body, Body::Move(_)) {
                if p.cut.is_some() {
                    // The descent onto this cut.
                    p.kind = kind;
                } else {
                    // The lift toward the next cut, or home.
                    p.cut = next;
                    p.kind = if i + 1 == n {
                        SegmentKind::Home
                    } else {
                        SegmentKind::Travel
                    };
                }
            }
            pieces.push(p);
        }
        t += b.duration;
        q = bj.end;
    }
    let mut moves = route(robot, q, q_home, floor, bounds);
    let total: f64 = moves.iter().map(|m| m.duration).sum();
    if let Some(last) = moves.last_mut() {
        last.duration += on_grid(t + total).max(0.0);
    }
    for mv in moves.into_iter().filter(|m| m.duration > 0.0) {
        pieces.push(Piece {
            start: t,
            duration: mv.duration,
            kind: SegmentKind::Home,
            cut: None,
            body: Body::Joint(mv),
            track: None,
        });
        t += mv.duration;
    }
    within_samples(t, period, max_samples)?;
    Ok(Plan {
        pieces,
        end: t,
        period,
        home: home_pose,
        home_joints: q_home,
        robot: robot.clone(),
        tracks,
        joints: true,
    })
}

/// Builds the whole program: home posture, cuts joined by joint moves, return home,
/// sampled at the output period with the joints. At most [`MAX_SAMPLES`] samples (they
/// are all held in memory).
pub fn build_joints(cuts: &[CutPath], config: &MotionConfig) -> Result<Trajectory, MotionError> {
    Ok(sample(&plan_joints(cuts, config, MAX_SAMPLES)?))
}
