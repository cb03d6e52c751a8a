//! Tracked blocks: choosing the posture a block (descent, cut, lift) starts in, and
//! following its TCP poses with continuation inverse kinematics.
//!
//! [`plan_block`] first continues the block from the posture the block before ends in;
//! if that does not carry it with a margin of [`KEEP_MARGIN`] to the joint limits, it
//! tries the start postures the arm offers for the block's first pose (for the FR3: the
//! ready posture turned toward the target with the wrist in each way its range allows,
//! then postures spread over the whole joint space). Each start is followed at
//! [`COARSE_STEP`] with each way of using the redundant arm's self-motion
//! ([`SelfMotion`]); of the ones that carry the whole block in one configuration, away
//! from singularities, the one nearest the arm's previous posture is kept with the
//! coarse path it takes ([`Planned`]). The sampler then follows the block at the output
//! period with a [`Tracker`] guided by that coarse path, so that the written joints stay
//! on the path the plan checked and do not depend on how the program is split into
//! blocks.

use super::moves::{JointMove, ToolBounds};
use super::{extrapolate, RobotConfig};
use crate::motion::Pose;
use crate::robot::arm::{Tolerance, Q};
use crate::robot::raw::{solve_spd6, Raw};
use crate::robot::trig::Trig;
use nalgebra::{Matrix6, SymmetricEigen};

/// Time step of the start-posture search along a block (s).
pub const COARSE_STEP: f64 = 0.04;
/// A block continued from the posture the block before ends in is kept if it stays this
/// far (rad) from every limit.
pub const KEEP_MARGIN: f64 = 0.1;
/// How close the output samples' postures put the tool to the sampled poses (0.1 µm,
/// 0.2″): a hundred times inside the 0.01 mm and 0.01° the written joints are checked to
/// within, and loose enough that most samples' solves need one forward kinematics
/// (see `Fr3::solve_near_within`). The planner's coarse paths are solved to the arm's
/// own tighter tolerance, so that a plan does not depend on how it is sampled.
pub const FOLLOW_TOLERANCE: Tolerance = Tolerance {
    pos: 1e-7,
    rot: 1e-6,
};
/// Smallest singular value of the Jacobian below which a pose is too close to a
/// singularity: there the joints must move fast for slow tool motion.
pub const MIN_SINGULAR_VALUE: f64 = 0.02;
/// A joint step between two coarse samples larger than this many times what the joint's
/// velocity limit allows is a change of configuration, not motion.
const JUMP_FACTOR: f64 = 1.5;
/// A joint step smaller than this (rad) is motion however fast, not a change of
/// configuration (one that fast is reported as a joint speed).
const JUMP_MIN: f64 = 0.5;
/// Fraction of a joint's velocity limit a block's coarse path may use: the output
/// samples between coarse ones follow the same path, a little faster where it bends.
pub const SPEED_FRACTION: f64 = 0.9;
/// Fraction of a joint's acceleration limit a block's coarse path may use: second
/// differences over the coarse step smooth out the peaks the output samples between
/// them reach (measured: 10.9 rad/s² written where the coarse path kept 9), so the margin
/// is wider than for speed. The written samples are checked against the full limit.
pub const ACCEL_FRACTION: f64 = 0.85;
/// Fraction of a joint's jerk limit a block's coarse path may use: third differences over
/// the coarse step, like the second, smooth out the written samples' peaks. Only arms
/// with low jerk limits meet it (the UR5e's and the KR 6's assumed ones; the FR3's
/// published ones are thousands of rad/s³).
pub const JERK_FRACTION: f64 = 0.5;

/// The joint plan of one block.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlockJoints {
    /// Posture at the block's start (the top of the descent).
    pub start: Q,
    /// Posture at the block's end (the top of the lift).
    pub end: Q,
    /// Smallest margin to a position limit along the block (rad).
    pub margin: f64,
    /// The joint (0-based) with that margin.
    pub margin_joint: usize,
    /// The self-motion the block is followed with.
    pub mode: SelfMotion,
}

/// A planned block: its joint plan and the coarse path that carries it.
#[derive(Debug, Clone, PartialEq)]
pub struct Planned {
    /// The plan.
    pub joints: BlockJoints,
    /// The postures at block times `0, step, 2 step, ...` (the last at the block's end).
    pub path: Vec<Q>,
    /// Time between the path's postures (s).
    pub step: f64,
}

impl Planned {
    /// The coarse path at block time `t` (clamped to its ends): a Catmull-Rom spline
    /// through its postures, continuous in velocity, so that a path followed toward it
    /// at a finer period has no acceleration steps at the coarse knots. The end
    /// tangents are zero: a block starts and ends at rest.
    pub fn at(&self, t: f64) -> Q {
        let n = self.path.len();
        if n < 2 || self.step <= 0.0 {
            return self.path[0];
        }
        let x = (t / self.step).clamp(0.0, (n - 1) as f64);
        let k = (x.floor() as usize).min(n - 2);
        let u = x - k as f64;
        let (a, b) = (&self.path[k], &self.path[k + 1]);
        // Tangents (per knot interval), zero at the ends.
        let tangent = |j: usize, i: usize| -> f64 {
            if j == 0 || j + 1 >= n {
                0.0
            } else {
                0.5 * (self.path[j + 1][i] - self.path[j - 1][i])
            }
        };
        let (u2, u3) = (u * u, u * u * u);
        let (h00, h10) = (2.0 * u3 - 3.0 * u2 + 1.0, u3 - 2.0 * u2 + u);
        let (h01, h11) = (-2.0 * u3 + 3.0 * u2, u3 - u2);
        std::array::from_fn(|i| {
            h00 * a[i] + h10 * tangent(k, i) + h01 * b[i] + h11 * tangent(k + 1, i)
        })
    }
}

/// The posture a block is continued from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Continued {
    /// The posture (the end of the block before).
    pub q: Q,
    /// Whether a fresh start must be in the same configuration of the arm
    /// ([`crate::robot::arm::Arm::configuration`]).
    pub keep_configuration: bool,
}

impl Continued {
    /// Continued from `q`, keeping its configuration or not.
    pub fn new(q: &Q, keep_configuration: bool) -> Self {
        Continued {
            q: *q,
            keep_configuration,
        }
    }
}

/// Why no start posture carries a block.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BlockFailure {
    /// No posture reaches the pose at block time `t` within the limits.
    Unreachable {
        /// Block time (s).
        t: f64,
    },
    /// Following the block needs a change of configuration at block time `t`: `joint`
    /// would have to step by `step` rad at once.
    Reconfiguration {
        /// Block time (s).
        t: f64,
        /// The joint (0-based).
        joint: usize,
        /// The step (rad).
        step: f64,
    },
    /// Every posture that follows the block brings `joint` within the margin of its
    /// limit at block time `t` (its angle there is `value`).
    JointLimit {
        /// Block time (s).
        t: f64,
        /// The joint (0-based).
        joint: usize,
        /// Its angle (rad).
        value: f64,
    },
    /// Following the block needs `joint` to move at `speed` (rad/s) at block time `t`,
    /// above [`SPEED_FRACTION`] of its velocity limit.
    JointSpeed {
        /// Block time (s).
        t: f64,
        /// The joint (0-based).
        joint: usize,
        /// The speed (rad/s).
        speed: f64,
    },
    /// Following the block needs `joint` to accelerate at `accel` (rad/s²) at block time
    /// `t`, above [`ACCEL_FRACTION`] of its acceleration limit.
    JointAcceleration {
        /// Block time (s).
        t: f64,
        /// The joint (0-based).
        joint: usize,
        /// The acceleration (rad/s²).
        accel: f64,
    },
    /// Following the block needs `joint` to change its acceleration at `jerk` (rad/s³) at
    /// block time `t`, above [`JERK_FRACTION`] of its jerk limit.
    JointJerk {
        /// Block time (s).
        t: f64,
        /// The joint (0-based).
        joint: usize,
        /// The jerk (rad/s³).
        jerk: f64,
    },
    /// Every posture that follows the block brings the arm or its tool within the
    /// planner's clearance of the cell at block time `t`.
    Collision {
        /// Block time (s).
        t: f64,
        /// What it comes close to.
        obstacle: super::cell::Obstacle,
        /// How close (m; negative inside).
        distance: f64,
    },
    /// The best posture passes within `sigma` of a singularity at block time `t`.
    Singular {
        /// Block time (s).
        t: f64,
        /// Smallest singular value of the Jacobian there.
        sigma: f64,
    },
}

impl BlockFailure {
    /// A stable snake_case name of the kind of failure (the preview's labels and the
    /// motion error's text; the joint kinds share the names of the written-sample checks,
    /// `joint_speed`, …).
    pub fn name(&self) -> &'static str {
        match self {
            BlockFailure::Unreachable { .. } => "unreachable",
            BlockFailure::Reconfiguration { .. } => "reconfiguration",
            BlockFailure::JointLimit { .. } => "joint_position",
            BlockFailure::JointSpeed { .. } => "joint_speed",
            BlockFailure::JointAcceleration { .. } => "joint_acceleration",
            BlockFailure::JointJerk { .. } => "joint_jerk",
            BlockFailure::Singular { .. } => "singular",
            BlockFailure::Collision { .. } => "collision",
        }
    }

    /// Block time of the failure (s).
    pub fn time(&self) -> f64 {
        match *self {
            BlockFailure::Unreachable { t }
            | BlockFailure::Reconfiguration { t, .. }
            | BlockFailure::JointLimit { t, .. }
            | BlockFailure::JointSpeed { t, .. }
            | BlockFailure::JointAcceleration { t, .. }
            | BlockFailure::JointJerk { t, .. }
            | BlockFailure::Singular { t, .. }
            | BlockFailure::Collision { t, .. } => t,
        }
    }
}

/// The pose as the kinematics' transform.
pub fn raw_pose(p: &Pose) -> Raw {
    let r = p.orientation.to_rotation_matrix().into_inner();
    Raw {
        r: [0, 1, 2].map(|i| [r[(i, 0)], r[(i, 1)], r[(i, 2)]]),
        p: [p.position.x, p.position.y, p.position.z],
    }
}

/// `J J^T` of the Jacobian at `q` for the robot's tool.
fn gram(robot: &RobotConfig, q: &Q) -> [[f64; 6]; 6] {
    let (_, j) = robot.arm.pose_and_jacobian(q, &robot.tool);
    let n = robot.dof();
    std::array::from_fn(|r| std::array::from_fn(|c| (0..n).map(|k| j[r][k] * j[c][k]).sum()))
}

/// Smallest singular value of the Jacobian at `q` for the robot's tool.
pub fn min_singular_value(robot: &RobotConfig, q: &Q) -> f64 {
    let m = gram(robot, q);
    let e = SymmetricEigen::new(Matrix6::from_fn(|r, c| m[r][c])).eigenvalues;
    e.iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
        .max(0.0)
        .sqrt()
}

/// Whether every singular value of the Jacobian at `q` is above `sigma`: whether
/// `J J^T - sigma² I` is positive definite, by a Cholesky factorisation (a tenth of the
/// cost of [`min_singular_value`]'s eigenvalues).
pub fn clear_of_singularity(robot: &RobotConfig, q: &Q, sigma: f64) -> bool {
    let mut m = gram(robot, q);
    for (i, row) in m.iter_mut().enumerate() {
        row[i] -= sigma * sigma;
    }
    solve_spd6(&m, &[0.0; 6]).is_some()
}

/// Rate (1/s) of the tracker's self-motion toward the middle of the joint ranges: the
/// fraction of the way it moves per second, as far as the null space allows.
pub const CENTRING_RATE: f64 = 0.5;

/// How a [`Tracker`] uses the redundant arm's self-motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SelfMotion {
    /// Drawn toward the middle of the joint ranges at [`CENTRING_RATE`].
    Middle,
    /// Drawn back toward the block's start posture at [`ANCHOR_RATE`].
    Anchor,
    /// None beyond the pushes away from the limits.
    Free,
}

impl SelfMotion {
    /// The modes a block is tried with, in order.
    pub const ALL: [SelfMotion; 3] = [SelfMotion::Middle, SelfMotion::Anchor, SelfMotion::Free];
}

/// Time (s) over which a block's self-motion fades in at its start and out at its end.
pub const SELF_MOTION_RAMP: f64 = 0.5;

/// A smooth step from 0 (at `x <= 0`) to 1 (at `x >= 1`), flat at both ends.
fn ramp(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// Rate (1/s) of [`SelfMotion::Anchor`]'s pull back to the start posture.
pub const ANCHOR_RATE: f64 = 2.0;

/// Follows a block's poses sample by sample from a start posture.
#[derive(Debug, Clone)]
pub struct Tracker<'r> {
    robot: &'r RobotConfig,
    gain: f64,
    dt: f64,
    mode: SelfMotion,
    guide: Option<&'r Planned>,
    trig: Trig,
    anchor: Q,
    prev: Q,
    before: Option<Q>,
    earlier: Option<Q>,
}

impl<'r> Tracker<'r> {
    /// A tracker at `start` for poses `dt` apart, whose self-motion follows `mode`.
    pub fn new(robot: &'r RobotConfig, start: Q, dt: f64, mode: SelfMotion) -> Self {
        let rate = match mode {
            SelfMotion::Middle => CENTRING_RATE,
            SelfMotion::Anchor => ANCHOR_RATE,
            SelfMotion::Free => 0.0,
        };
        Tracker {
            robot,
            gain: (rate * dt).min(0.5),
            dt,
            mode,
            guide: None,
            trig: Trig::carried(),
            anchor: start,
            prev: start,
            before: None,
            earlier: None,
        }
    }

    /// A tracker that follows a planned block at its own sample times, its self-motion
    /// drawn to the block's coarse path (so that it keeps to the posture the plan
    /// checked).
    pub fn guided(robot: &'r RobotConfig, planned: &'r Planned, dt: f64) -> Self {
        Tracker {
            guide: Some(planned),
            ..Tracker::new(robot, planned.joints.start, dt, planned.joints.mode)
        }
    }

    /// The posture for the pose at block time `t` of a [`guided`](Self::guided) tracker.
    pub fn next_at(&mut self, target: &Raw, t: f64) -> Option<Q> {
        let bias = self.guide.map_or(self.prev, |g| g.at(t));
        self.step(target, bias)
    }

    /// The posture for the next pose, or `None` if the arm cannot continue to it (the
    /// tracker then stays where it was).
    ///
    /// The self-motion is faded in over the first [`SELF_MOTION_RAMP`] s of the block
    /// (block time `t` of `duration`) and out over the last, so that the joints start
    /// and end the block at rest, as the joint moves on either side do.
    pub fn next(&mut self, target: &Raw, t: f64, duration: f64) -> Option<Q> {
        // The self-motion starts from the last posture, not from the extrapolated guess:
        // the extrapolation would carry the last step's self-motion on unchecked.
        let last = self.prev;
        let w = ramp(t / SELF_MOTION_RAMP) * ramp((duration - t) / SELF_MOTION_RAMP);
        let gain = self.gain * w;
        let pull: Q = match self.mode {
            SelfMotion::Anchor => {
                std::array::from_fn(|i| last[i] + gain * (self.anchor[i] - last[i]))
            }
            _ => self.robot.toward_middle(&last, gain),
        };
        let away = self.robot.arm.avoidance(&last);
        let bias = std::array::from_fn(|i| pull[i] + away[i] * self.dt * w);
        self.step(target, bias)
    }

    /// The posture the path through the last two would reach next; a guided tracker
    /// (the output samples, 10 ms or less apart) extrapolates the last three by a
    /// parabola, which puts its first step within about 10^-4 rad of the solution, close
    /// enough for the solve to certify it without a second forward kinematics.
    fn guess(&self) -> Q {
        match (self.before, self.earlier) {
            (Some(b), Some(c)) if self.guide.is_some() => {
                let a = &self.prev;
                std::array::from_fn(|i| 3.0 * (a[i] - b[i]) + c[i])
            }
            (Some(b), _) => extrapolate(&self.prev, &b),
            _ => self.prev,
        }
    }

    /// One continuation solve toward `target` with self-motion toward `bias`.
    fn step(&mut self, target: &Raw, bias: Q) -> Option<Q> {
        let guess = self.guess();
        let arm = self.robot.arm;
        let tool = &self.robot.tool;
        let trig = &mut self.trig;
        // A guided tracker follows the output samples, to the follow tolerance; a plan's
        // coarse path is solved to the arm's own tolerance. Both carry the joint sines
        // from solve to solve.
        let tol = match self.guide {
            Some(_) => FOLLOW_TOLERANCE,
            None => arm.solve_tolerance(),
        };
        let mut solve =
            |near: &Q, bias: &Q| arm.solve_near_within(target, tool, near, bias, tol, trig);
        // Without the self-motion if the step with it does not converge.
        let q = solve(&guess, &bias)
            .or_else(|| solve(&bias, &bias))
            .or_else(|| solve(&self.prev, &bias))
            .or_else(|| solve(&guess, &guess))?;
        self.earlier = self.before;
        self.before = Some(self.prev);
        self.prev = q;
        Some(q)
    }
}

/// Plans a block of duration `duration` whose TCP pose at block time `t` is `pose(t)`.
///
/// `from` is the posture the arm comes from (the end of the block before), and whether
/// the block must keep its configuration (fresh starts in another are skipped). The block's
/// start reached from it is tried first, with each [`SelfMotion`] in turn, and taken if
/// it carries the block with a margin of [`KEEP_MARGIN`], so that consecutive blocks
/// need no joint move between them. Otherwise the arm's fresh solutions for the block's
/// start (with `extra_seeds`), then its wide seeds, are tried, each with every
/// self-motion until one carries it: of those that carry the block with that margin,
/// the one nearest `from` in time (each joint's distance over its velocity limit), or
/// without `from` the one with the largest margin; failing that, the one with the
/// largest margin at all.
pub fn plan_block(
    robot: &RobotConfig,
    duration: f64,
    pose: &dyn Fn(f64) -> Pose,
    from: Option<&Continued>,
    extra_seeds: &[Q],
    bounds: ToolBounds,
) -> Result<Planned, BlockFailure> {
    let (times, targets, dt) = coarse_targets(duration, pose);
    let mut failure: Option<BlockFailure> = None;
    let mut fallback: Option<Planned> = None;
    // The first self-motion that carries the block from `start` with the margin; any
    // that carries it with less is kept as the fallback.
    let carry = |start: &Q,
                 fallback: &mut Option<Planned>,
                 failure: &mut Option<BlockFailure>|
     -> Option<Planned> {
        for mode in SelfMotion::ALL {
            let r = follow(robot, start, &times, &targets, dt, mode)
                .and_then(|planned| singularity_checked(robot, planned, &times));
            match r {
                Ok(p) if p.joints.margin >= KEEP_MARGIN => return Some(p),
                Ok(p) => {
                    if fallback
                        .as_ref()
                        .is_none_or(|b| p.joints.margin > b.joints.margin)
                    {
                        *fallback = Some(p);
                    }
                }
                // Keep the failure that got farthest along the block.
                Err(f) => {
                    if failure.is_none_or(|g| f.time() > g.time()) {
                        *failure = Some(f);
                    }
                }
            }
        }
        None
    };
    // The configuration a fresh start must be in, if it must keep the one it comes from.
    let keep = from
        .filter(|f| f.keep_configuration)
        .and_then(|f| robot.arm.configuration(&f.q));
    let in_configuration = |q: &Q| keep.is_none() || robot.arm.configuration(q) == keep;
    let from = from.map(|f| &f.q);
    if let Some(q) = from.and_then(|f| robot.reach_from(&targets[0], f)) {
        if let Some(plan) = carry(&q, &mut fallback, &mut failure) {
            return Ok(plan);
        }
    }
    let cost = |p: &Planned| match from {
        Some(f) => move_time(robot, f, &p.joints.start, bounds),
        None => -p.joints.margin,
    };
    // The usual seeds first; the wide ones only if none of those carries the block.
    for wide in [false, true] {
        let starts = if wide {
            robot.wide_solutions(&targets[0])
        } else {
            robot.solutions_from(&targets[0], extra_seeds)
        };
        let mut best: Option<(f64, Planned)> = None;
        for start in starts.into_iter().filter(|q| in_configuration(q)) {
            if let Some(plan) = carry(&start, &mut fallback, &mut failure) {
                let c = cost(&plan);
                if best.as_ref().is_none_or(|(b, _)| c < *b) {
                    best = Some((c, plan));
                }
            }
        }
        if let Some((_, plan)) = best {
            return Ok(plan);
        }
        if fallback.is_some() {
            break;
        }
    }
    fallback.ok_or(failure.unwrap_or(BlockFailure::Unreachable { t: 0.0 }))
}

/// The coarse sample times of a block of `duration` ([`COARSE_STEP`] apart or a little
/// less, the last at the end), its TCP poses there, and the step between them.
fn coarse_targets(duration: f64, pose: &dyn Fn(f64) -> Pose) -> (Vec<f64>, Vec<Raw>, f64) {
    let steps = (duration / COARSE_STEP).ceil().max(1.0) as usize;
    let times: Vec<f64> = (0..=steps)
        .map(|k| (k as f64 * duration / steps as f64).min(duration))
        .collect();
    let targets: Vec<Raw> = times.iter().map(|&t| raw_pose(&pose(t))).collect();
    (times, targets, duration / steps as f64)
}

/// The coarse path of a block [`plan_block`] planned as `joints`, followed again from
/// its start posture with its self-motion: the same postures as the plan's, since
/// following is a function of the start, the mode and the poses (the streamed compile
/// keeps only `joints` of most blocks and retraces their paths when it samples them).
pub fn retrace(
    robot: &RobotConfig,
    duration: f64,
    pose: &dyn Fn(f64) -> Pose,
    joints: &BlockJoints,
) -> Planned {
    let (times, targets, dt) = coarse_targets(duration, pose);
    let mut tracker = Tracker::new(robot, joints.start, dt, joints.mode);
    // As `follow` calls the tracker.
    let end = times.last().copied().unwrap_or(0.0);
    let mut path = Vec::with_capacity(targets.len());
    path.push(joints.start);
    // A plan's postures all followed, so this stops only at the end of the block.
    for (k, target) in targets.iter().enumerate().skip(1) {
        match tracker.next(target, times[k], end) {
            Some(q) => path.push(q),
            None => break,
        }
    }
    Planned {
        joints: *joints,
        path,
        step: coarse_step(&times),
    }
}

/// Time between the postures of a coarse path at `times`.
fn coarse_step(times: &[f64]) -> f64 {
    times.get(1).map_or(0.0, |t| t - times[0])
}

/// How long (s) the joint move from `a` to `b` takes within the travel bounds: the
/// joints' share of their limits and the tool's travel speed along the move's sweep (a
/// start a few joint-radians away may swing the tool far, and the tool's speed, not the
/// joints', then sets the time).
pub fn move_time(robot: &RobotConfig, a: &Q, b: &Q, bounds: ToolBounds) -> f64 {
    JointMove::new(robot, *a, *b, bounds, 0.0).0.duration
}

/// The plan, its Jacobian checked every few coarse samples of its path; a failure if it
/// passes too close to a singularity.
fn singularity_checked(
    robot: &RobotConfig,
    (plan, path): (BlockJoints, Vec<Q>),
    times: &[f64],
) -> Result<Planned, BlockFailure> {
    for (k, q) in path.iter().enumerate() {
        if (k % 3 == 0 || k + 1 == path.len())
            && !clear_of_singularity(robot, q, MIN_SINGULAR_VALUE)
        {
            let s = min_singular_value(robot, q);
            if s < MIN_SINGULAR_VALUE {
                return Err(BlockFailure::Singular {
                    t: times[k],
                    sigma: s,
                });
            }
        }
    }
    Ok(Planned {
        joints: plan,
        path,
        step: coarse_step(times),
    })
}

/// Follows the coarse targets from `start`.
fn follow(
    robot: &RobotConfig,
    start: &Q,
    times: &[f64],
    targets: &[Raw],
    dt: f64,
    mode: SelfMotion,
) -> Result<(BlockJoints, Vec<Q>), BlockFailure> {
    let limits = robot.arm.limits();
    let n = robot.dof();
    let mut tracker = Tracker::new(robot, *start, dt, mode);
    let mut watch = super::moves::CellWatch::new(robot);
    let duration = times.last().copied().unwrap_or(0.0);
    let (mut margin, mut margin_joint) = robot.margin_of(start);
    let mut prev = *start;
    let mut path = Vec::with_capacity(targets.len());
    path.push(*start);
    for (k, target) in targets.iter().enumerate().skip(1) {
        let t = times[k];
        let q = tracker
            .next(target, t, duration)
            .ok_or(BlockFailure::Unreachable { t })?;
        for i in 0..n {
            let step = (q[i] - prev[i]).abs();
            if step > (JUMP_FACTOR * limits.qd_max[i] * dt).max(JUMP_MIN) {
                return Err(BlockFailure::Reconfiguration { t, joint: i, step });
            }
            if let Some(b) = path.len().checked_sub(2).map(|j| path[j]) {
                let accel = (q[i] - 2.0 * prev[i] + b[i]).abs() / (dt * dt);
                if accel > ACCEL_FRACTION * limits.qdd_max[i] {
                    return Err(BlockFailure::JointAcceleration { t, joint: i, accel });
                }
            }
            if let Some([c, b]) = path.len().checked_sub(3).map(|j| [path[j], path[j + 1]]) {
                let jerk = (q[i] - 3.0 * prev[i] + 3.0 * b[i] - c[i]).abs() / (dt * dt * dt);
                if jerk > JERK_FRACTION * limits.qddd_max[i] {
                    return Err(BlockFailure::JointJerk { t, joint: i, jerk });
                }
            }
            if step > SPEED_FRACTION * limits.qd_max[i] * dt {
                return Err(BlockFailure::JointSpeed {
                    t,
                    joint: i,
                    speed: step / dt,
                });
            }
        }
        let (m, j) = robot.margin_of(&q);
        if m < robot.margin {
            return Err(BlockFailure::JointLimit {
                t,
                joint: j,
                value: q[j],
            });
        }
        if m < margin {
            (margin, margin_joint) = (m, j);
        }
        if let Some((distance, obstacle, _)) = watch.approach(&q) {
            return Err(BlockFailure::Collision {
                t,
                obstacle,
                distance,
            });
        }
        prev = q;
        path.push(q);
    }
    let plan = BlockJoints {
        start: *start,
        end: prev,
        margin,
        margin_joint,
        mode,
    };
    Ok((plan, path))
}
