//! From joint-planning failures to diagnostics.
//!
//! The joint planner ([`crate::motion::plan_joints`]) reports every cut whose block (the
//! descent onto it, its path and the lift off it) no posture of the arm carries within
//! its limits, and a home pose or start posture the arm cannot take. This module gives
//! each kind its own stable code (`E0740`–`E0746`) and writes the message at the cut's
//! `cut` statement (with its pattern call chain), or at the `home`/`robot start` setting:
//! the joint, its value against the limit, where in the cut, and what to change.

use super::program::chain_notes;
use crate::diag::{codes, Code, Diagnostic};
use crate::drawing::Drawing;
use crate::motion::joints::block::{
    BlockFailure, ACCEL_FRACTION, JERK_FRACTION, MIN_SINGULAR_VALUE, SPEED_FRACTION,
};
use crate::motion::joints::cell::PLAN_CLEARANCE;
use crate::motion::joints::RobotConfig;
use crate::motion::plan::JointFailure;
use crate::motion::MotionError;
use crate::span::Span;

/// The diagnostics of a motion error: one per failing cut for joint failures, one at the
/// last cut for the others.
pub fn diagnostics(e: &MotionError, drawing: &Drawing, robot: &RobotConfig) -> Vec<Diagnostic> {
    match e {
        MotionError::Joints(failures) => failures
            .iter()
            .map(|f| diagnostic(f, drawing, robot))
            .collect(),
        e => {
            let span = drawing.cuts.last().map_or(Span::default(), |c| c.span);
            vec![Diagnostic::error(codes::MOTION_FAILED, span, e.to_string())]
        }
    }
}

/// The stable code of a block failure.
pub fn code(f: &BlockFailure) -> Code {
    match f {
        BlockFailure::Unreachable { .. } => codes::JOINT_UNREACHABLE,
        BlockFailure::JointLimit { .. } => codes::JOINT_POSITION_LIMIT,
        BlockFailure::Reconfiguration { .. } => codes::JOINT_RECONFIGURATION,
        BlockFailure::JointSpeed { .. } => codes::JOINT_SPEED_LIMIT,
        BlockFailure::JointAcceleration { .. } => codes::JOINT_ACCELERATION_LIMIT,
        BlockFailure::JointJerk { .. } => codes::JOINT_JERK_LIMIT,
        BlockFailure::Singular { .. } => codes::NEAR_SINGULARITY,
        BlockFailure::Collision { .. } => codes::CELL_COLLISION,
    }
}

/// Where in its block a failure lies, for a label: "1.20 s into the cut", "0.40 s
/// before it starts (descending onto it)" or "after it ends (lifting off it)".
fn when(t: f64, cut_duration: f64) -> String {
    if t < 0.0 {
        format!("{:.2} s before the cut starts (descending onto it)", -t)
    } else if t > cut_duration {
        format!(
            "{:.2} s after the cut ends (lifting off it)",
            t - cut_duration
        )
    } else {
        format!("{t:.2} s into the cut")
    }
}

const PLACE_HELP: &str =
    "move the board (`workpiece origin=`) or turn it (`workpiece heading=`) so that the cut lies \
     in front of the arm, 0.35-0.6 m from its base; `carvec explain` shows each cut's joint margin";

fn diagnostic(f: &JointFailure, drawing: &Drawing, robot: &RobotConfig) -> Diagnostic {
    let limits = robot.arm.limits();
    let arm = robot.arm.title();
    match *f {
        JointFailure::Cut {
            cut,
            t,
            duration,
            failure,
        } => {
            let c = &drawing.cuts[cut];
            let at = when(t, duration);
            let (message, label, help) = match failure {
                BlockFailure::Unreachable { .. } => (
                    format!("the {arm} cannot reach this cut's tool pose within its joint limits"),
                    format!("no posture reaches the tool {at}"),
                    PLACE_HELP.to_string(),
                ),
                BlockFailure::JointLimit { joint, value, .. } => {
                    let (lo, hi) = (limits.q_min[joint], limits.q_max[joint]);
                    let limit = if (value - lo).abs() < (value - hi).abs() { lo } else { hi };
                    (
                        format!(
                            "every posture that follows this cut brings joint {} within {:.2} rad of its limit",
                            joint + 1,
                            robot.margin
                        ),
                        format!(
                            "joint {} reaches {value:.3} rad {at} (limit {limit:.3} rad)",
                            joint + 1
                        ),
                        format!(
                            "the cut turns the wrist too far for one posture: split it into shorter cuts, \
                             or {PLACE_HELP}"
                        ),
                    )
                }
                BlockFailure::Reconfiguration { joint, step, .. } => (
                    "no single arm configuration carries this cut from start to end".to_string(),
                    format!(
                        "joint {} would have to jump {step:.2} rad {at}",
                        joint + 1
                    ),
                    format!(
                        "split the cut so that the arm can change its posture between the parts, \
                         or {PLACE_HELP}"
                    ),
                ),
                BlockFailure::JointSpeed { joint, speed, .. } => (
                    format!(
                        "following this cut needs joint {} to turn faster than the {arm} allows",
                        joint + 1
                    ),
                    format!(
                        "{speed:.2} rad/s {at}, above {:.0}% of its limit of {:.2} rad/s",
                        SPEED_FRACTION * 100.0,
                        limits.qd_max[joint]
                    ),
                    format!(
                        "slow the cut with a lower `speed=`, or {PLACE_HELP} (near a singularity \
                         the joints turn fast for a slow tool)"
                    ),
                ),
                BlockFailure::JointAcceleration { joint, accel, .. } => (
                    format!(
                        "following this cut needs joint {} to accelerate harder than the {arm} allows",
                        joint + 1
                    ),
                    format!(
                        "{accel:.1} rad/s² {at}, above {:.0}% of its limit of {:.1} rad/s²",
                        ACCEL_FRACTION * 100.0,
                        limits.qdd_max[joint]
                    ),
                    format!("slow the cut with a lower `speed=`, or {PLACE_HELP}"),
                ),
                BlockFailure::JointJerk { joint, jerk, .. } => (
                    format!(
                        "following this cut needs joint {} to change its acceleration faster than the {arm} allows",
                        joint + 1
                    ),
                    format!(
                        "{jerk:.0} rad/s³ {at}, above {:.0}% of its limit of {:.0} rad/s³",
                        JERK_FRACTION * 100.0,
                        limits.qddd_max[joint]
                    ),
                    format!("slow the cut with a lower `speed=`, or {PLACE_HELP}"),
                ),
                BlockFailure::Singular { sigma, .. } => (
                    format!("this cut takes the {arm} too close to a singular posture"),
                    format!(
                        "the Jacobian's smallest singular value is {sigma:.3} {at} (at least \
                         {MIN_SINGULAR_VALUE:.3})"
                    ),
                    format!(
                        "a stretched arm or an aligned wrist: change `tool_tilt`, or {PLACE_HELP}"
                    ),
                ),
                BlockFailure::Collision {
                    obstacle, distance, ..
                } => (
                    format!(
                        "every posture that follows this cut brings the arm or its tool close to {}",
                        obstacle.name()
                    ),
                    format!(
                        "{:.2} mm from it {at} (the planner keeps {:.0} mm)",
                        distance.max(0.0) * 1e3,
                        PLAN_CLEARANCE * 1e3
                    ),
                    "move the board away from the robot's base (`workpiece origin=`), or give \
                     its true `thickness` and `size`"
                        .to_string(),
                ),
            };
            chain_notes(
                Diagnostic::error(code(&failure), c.span, message)
                    .with_primary_label(format!("in cut {cut}: {label}"))
                    .with_help(help),
                c,
            )
        }
        JointFailure::Home { joint } => {
            let spans = &drawing.settings.spans;
            let first = drawing.cuts.first().map_or(Span::default(), |c| c.span);
            match joint {
                Some(j) => Diagnostic::error(
                    codes::HOME_UNREACHABLE,
                    if spans.start == Span::default() { first } else { spans.start },
                    format!(
                        "the start posture has joint {} within {:.2} rad of its limit",
                        j + 1,
                        robot.margin
                    ),
                )
                .with_primary_label(format!(
                    "joint {} must stay within {:.3}..{:.3} rad less the margin",
                    j + 1,
                    limits.q_min[j],
                    limits.q_max[j]
                ))
                .with_help("give a `robot start=` posture away from the joint limits, or leave it out and let carvec choose one"),
                None => {
                    let (span, label) = if spans.home == Span::default() {
                        (first, "the home pose above this cut's start")
                    } else {
                        (spans.home, "this home pose")
                    };
                    Diagnostic::error(
                        codes::HOME_UNREACHABLE,
                        span,
                        format!("the {arm} cannot take the home pose within its joint limits"),
                    )
                    .with_primary_label(format!("{label} is out of the arm's reach, in the first cut's orientation"))
                    .with_help("put `home at=(x, y, z)` lower and nearer the board (the home pose keeps the first cut's tool orientation), or give a `robot start=` posture")
                }
            }
        }
    }
}
