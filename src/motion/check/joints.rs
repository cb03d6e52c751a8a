//! Checks on the written joints: what the arm's controller will hold the file to.
//!
//! The joint planner keeps its coarse path inside the limits with margins
//! ([`crate::motion::joints::block`]); these checks look at the samples actually written
//! (the spline through that path, the joint moves, the self-motion ramps), at the output
//! period, by the same finite differences a controller sees:
//!
//! - position: every joint within its published limits;
//! - velocity `(q[n] - q[n-1]) / dt`, acceleration (the difference of consecutive
//!   velocities over the mean interval) and jerk (the difference of consecutive
//!   accelerations over the interval) within the arm's limits, joint by joint;
//! - the cell: the arm's link points and the tool (its edge and the middle of its shaft)
//!   at least [`CLEARANCE`] from the base column, the table and the board
//!   ([`crate::motion::joints::cell`]).
//!
//! A sample whose joints are not finite is reported as [`IssueKind::NonFinite`]. Differences
//! span block boundaries: the last three samples of a block are carried to the next.

use super::{par_ranges, Finding, IssueKind};
use crate::motion::joints::cell::{Obstacle, CLEARANCE};
use crate::motion::joints::moves::{moved_at_most, tool_points};
use crate::motion::joints::RobotConfig;
use crate::motion::Sample;
use crate::robot::arm::Q;

/// The joint checks' state between blocks.
pub(super) struct JointChecks<'a> {
    robot: &'a RobotConfig,
    /// The last samples fed (at most three): global index, time and joints.
    tail: Vec<(usize, f64, Q)>,
    /// The first sample whose acceleration is not yet checked.
    next_accel: usize,
    /// The first sample whose jerk is not yet checked.
    next_jerk: usize,
}

/// The [`super::Issue::part`] of a collision: the obstacle's index, times two, plus one
/// when the tool (not an arm link) comes close.
pub fn collision_part(o: Obstacle, tool: bool) -> usize {
    o.index() * 2 + usize::from(tool)
}

/// The obstacle and whether it was the tool, of a collision's part.
pub fn collision_of(part: usize) -> (Obstacle, bool) {
    (Obstacle::from_index(part / 2), part % 2 == 1)
}

fn finite(q: &Q) -> bool {
    q.iter().all(|v| v.is_finite())
}

impl<'a> JointChecks<'a> {
    pub(super) fn new(robot: &'a RobotConfig) -> Self {
        JointChecks {
            robot,
            tail: Vec::new(),
            next_accel: 1,
            next_jerk: 1,
        }
    }

    /// The findings of the block of samples starting at global index `base`.
    pub(super) fn feed(&mut self, block: &[Sample], base: usize) -> Vec<Finding> {
        let robot = self.robot;
        let dof = robot.dof();
        let limits = robot.arm.limits();
        let finding = |kind, sample, t, value, limit, part| Finding {
            kind,
            sample,
            t,
            value,
            limit,
            part,
        };
        // Per sample: finite, within the position limits, clear of the cell. The cell is
        // measured again only once the bodies may have moved as far as they were from
        // coming too close at the last measurement: a point of the arm moves at most
        // `sum r_i |dq_i|` (the arm's reach radii), the tool's points at most that plus
        // the TCP's own motion.
        let radii = robot.arm.reach_radii();
        let mut out = par_ranges(block.len(), |r| {
            let mut out = Vec::new();
            // Motion left before a body may come too close, and the last sample's joints
            // and TCP.
            let mut slack = f64::NEG_INFINITY;
            let mut last: Option<(Q, [f64; 3])> = None;
            for i in r {
                let s = &block[i];
                let (n, t) = (base + i, s.t);
                if !finite(&s.joints) {
                    out.push(finding(IssueKind::NonFinite, n, t, f64::NAN, 0.0, 0));
                    continue;
                }
                for j in 0..dof {
                    let q = s.joints[j];
                    if q < limits.q_min[j] {
                        let l = limits.q_min[j];
                        out.push(finding(IssueKind::JointPosition, n, t, q, l, j));
                    } else if q > limits.q_max[j] {
                        let l = limits.q_max[j];
                        out.push(finding(IssueKind::JointPosition, n, t, q, l, j));
                    }
                }
                let tcp = [s.pose.position.x, s.pose.position.y, s.pose.position.z];
                if let Some((q0, p0)) = last {
                    let turned = moved_at_most(&radii, &s.joints, &q0, dof);
                    let shifted = (0..3).map(|k| (tcp[k] - p0[k]).powi(2)).sum::<f64>();
                    let moved = turned + shifted.sqrt();
                    // Without a bound (an infinite radius) every sample is measured.
                    slack = if moved.is_finite() {
                        slack - moved
                    } else {
                        f64::NEG_INFINITY
                    };
                }
                last = Some((s.joints, tcp));
                if slack > 0.0 {
                    continue;
                }
                let links = robot.arm.link_points(&s.joints);
                let tool = tool_points(&links, tcp);
                if let Some((d, o, body)) = robot.cell.approach(&links, &tool) {
                    let part = collision_part(o, body >= links.len());
                    out.push(finding(IssueKind::Collision, n, t, d, CLEARANCE, part));
                }
                slack = robot.cell.free_distance(&links, &tool);
            }
            out
        });
        // Finite differences over the carried samples and the block.
        let seq: Vec<(usize, f64, Q)> = self
            .tail
            .iter()
            .copied()
            .chain(
                block
                    .iter()
                    .enumerate()
                    .map(|(i, s)| (base + i, s.t, s.joints)),
            )
            .collect();
        let sound = |k: usize| finite(&seq[k].2) && seq[k].1.is_finite();
        let diff = |a: &Q, b: &Q, h: f64| -> Q { std::array::from_fn(|j| (b[j] - a[j]) / h) };
        // Velocity of the pair ending at `seq[k]` (none for the first), with its interval.
        let vel: Vec<Option<(Q, f64)>> = (0..seq.len())
            .map(|k| {
                let dt = seq[k].1 - seq[k.checked_sub(1)?].1;
                (sound(k) && sound(k - 1) && dt > 0.0)
                    .then(|| (diff(&seq[k - 1].2, &seq[k].2, dt), dt))
            })
            .collect();
        // Acceleration at `seq[k]`, from the pairs on either side, with the later interval.
        let acc: Vec<Option<(Q, f64)>> = (0..seq.len())
            .map(|k| {
                let ((v0, d0), (v1, d1)) = (vel[k]?, (*vel.get(k + 1)?)?);
                Some((diff(&v0, &v1, 0.5 * (d0 + d1)), d1))
            })
            .collect();
        // Joint `j` of `x` against `limit`, as findings of `kind` at `seq[k]`.
        let over = |out: &mut Vec<Finding>, kind, k: usize, x: &Q, limit: &Q| {
            for (j, (v, l)) in x.iter().zip(limit).take(dof).enumerate() {
                if v.abs() > *l {
                    out.push(finding(kind, seq[k].0, seq[k].1, v.abs(), *l, j));
                }
            }
        };
        let rates = par_ranges(seq.len(), |r| {
            let mut out = Vec::new();
            for k in r {
                let n = seq[k].0;
                if let (true, Some((v, _))) = (n >= base, vel[k]) {
                    over(&mut out, IssueKind::JointSpeed, k, &v, &limits.qd_max);
                }
                if let (true, Some((a, _))) = (n >= self.next_accel, acc[k]) {
                    over(
                        &mut out,
                        IssueKind::JointAcceleration,
                        k,
                        &a,
                        &limits.qdd_max,
                    );
                }
                let next = acc.get(k + 1).copied().flatten();
                if let (true, Some((a0, _)), Some((a1, d))) = (n >= self.next_jerk, acc[k], next) {
                    over(
                        &mut out,
                        IssueKind::JointJerk,
                        k,
                        &diff(&a0, &a1, d),
                        &limits.qddd_max,
                    );
                }
            }
            out
        });
        out.extend(rates);
        let end = base + block.len();
        self.next_accel = self.next_accel.max(end.saturating_sub(1));
        self.next_jerk = self.next_jerk.max(end.saturating_sub(2));
        let keep = seq.len().saturating_sub(3);
        self.tail = seq[keep..].to_vec();
        out
    }
}
