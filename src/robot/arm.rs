//! The arm abstraction the joint planner works with: a serial arm of up to [`MAX_DOF`]
//! joints described by its kinematics and its published joint limits.
//!
//! Another arm is a table of parameters (limits, joint names, reference poses) plus its
//! kinematics: forward kinematics with the geometric Jacobian for the planner's
//! numerical steps, and, where the arm has one, an analytic inverse (six-axis arms with a
//! spherical wrist); the redundant FR3 is solved numerically. Joint vectors are fixed
//! arrays of [`MAX_DOF`] entries so the planner's inner loops stay allocation free; an arm
//! with fewer joints uses the first [`Arm::dof`] entries and leaves the rest at zero.

// Index loops read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

use super::raw::{Raw, V3};
use super::trig::Trig;

/// The most joints an arm may have.
pub const MAX_DOF: usize = 7;

/// A joint vector (rad, rad/s, ...): the first [`Arm::dof`] entries are used.
pub type Q = [f64; MAX_DOF];

/// The geometric Jacobian of the tool frame in the base frame, `j[row][joint]`: linear
/// velocity rows first (m/rad), then angular (rad/rad).
pub type Jac = [[f64; MAX_DOF]; 6];

/// Published joint limits of an arm, per joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Lower position limits (rad).
    pub q_min: Q,
    /// Upper position limits (rad).
    pub q_max: Q,
    /// Velocity limits (rad/s).
    pub qd_max: Q,
    /// Acceleration limits (rad/s²).
    pub qdd_max: Q,
    /// Jerk limits (rad/s³).
    pub qddd_max: Q,
}

/// How close a continuation solve brings the tool to its target: the distance (m) and the
/// rotation angle (rad) it may leave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Largest position error (m).
    pub pos: f64,
    /// Largest orientation error (rad).
    pub rot: f64,
}

/// A serial arm.
pub trait Arm: Send + Sync {
    /// The short name a program selects it by (`robot fr3`).
    fn name(&self) -> &'static str;
    /// The maker's name of the model, for output headers.
    fn title(&self) -> &'static str;
    /// Number of joints (at most [`MAX_DOF`]).
    fn dof(&self) -> usize;
    /// Joint names as the maker's ROS description (URDF) spells them.
    fn joint_names(&self) -> &'static [&'static str];
    /// Published joint limits (the planner keeps a margin inside the position limits).
    fn limits(&self) -> &JointLimits;
    /// A neutral posture: the maker's "ready" or "home" joints.
    fn ready(&self) -> Q;
    /// Forward kinematics: the flange in the base frame.
    fn flange(&self, q: &Q) -> Raw;
    /// The tool frame `flange * tool` and its geometric Jacobian, both in the base frame.
    fn pose_and_jacobian(&self, q: &Q, tool: &Raw) -> (Raw, Jac);
    /// Points on the arm's links in the base frame (joint origins, the wrist, the
    /// flange), from the shoulder outward, for the cell's collision checks.
    fn link_points(&self, q: &Q) -> Vec<[f64; 3]>;
    /// An upper bound (m) on the distance from any joint axis to any point of the arm up
    /// to the flange: turning the joints by `dq` moves no such point farther than this
    /// times `sum |dq_i|`. Infinite (no bound) unless an arm gives one.
    fn reach_radius(&self) -> f64 {
        f64::INFINITY
    }
    /// Per joint, an upper bound (m) on the distance from the joint's axis to any point
    /// of the arm it moves, up to the flange: turning the joints by `dq` moves no point
    /// of the arm farther than `sum r_i |dq_i|`. Each at most
    /// [`reach_radius`](Arm::reach_radius), which they all are unless an arm gives more.
    fn reach_radii(&self) -> Q {
        [self.reach_radius(); MAX_DOF]
    }
    /// [`Arm::link_points`] and [`Arm::flange`] together, for arms that get both from
    /// one forward kinematics.
    fn links_and_flange(&self, q: &Q) -> (Vec<[f64; 3]>, Raw) {
        (self.link_points(q), self.flange(q))
    }
    /// Joint vectors that put the tool at `target` (all analytic solutions, or starting
    /// points for a numerical solve), within the position limits. May be empty.
    fn seeds(&self, target: &Raw, tool: &Raw) -> Vec<Q>;
    /// Other postures near which the same tool pose is reached in another configuration
    /// of the arm (for the FR3: its wrist flipped about joint 6's singular angle), as
    /// starting points for a continuation solve. Arms whose [`seeds`](Arm::seeds) are
    /// already every solution return none.
    fn alternatives(&self, _q: &Q) -> Vec<Q> {
        Vec::new()
    }
    /// Which of the arm's configurations (branches of its closed-form inverse: shoulder,
    /// elbow, wrist) posture `q` is in, as an index; `None` for an arm without discrete
    /// configurations (the FR3, whose redundancy joins them). Moving between two
    /// configurations swings the arm through space; the planner prefers slowing a cut to
    /// that.
    fn configuration(&self, _q: &Q) -> Option<usize> {
        None
    }
    /// More starting points for a fresh solve, spread over the whole joint space, for the
    /// poses [`seeds`](Arm::seeds) finds no posture for (a redundant arm's postures far
    /// from its ready posture). Arms whose seeds are every solution return none.
    fn wide_seeds(&self, _target: &Raw, _tool: &Raw) -> Vec<Q> {
        Vec::new()
    }
    /// The self-motion (rad/s per joint) a redundant arm's continuation adds to keep
    /// `q` away from its limits and singular postures; zero for arms without
    /// redundancy.
    fn avoidance(&self, _q: &Q) -> Q {
        [0.0; MAX_DOF]
    }
    /// The joint vector that puts the tool at `target` and is closest to `near` (a
    /// continuation of a path through `near`), or `None` if there is none within the
    /// position limits. `bias` is the posture the redundant arm's self-motion moves to
    /// in this solve, as far as the null space allows (ignored by non-redundant arms);
    /// callers pass a posture a small step from `near` for a gradual pull.
    fn solve_near(&self, target: &Raw, tool: &Raw, near: &Q, bias: &Q) -> Option<Q>;
    /// The tolerance [`solve_near`](Arm::solve_near) solves to, where the arm's solve is
    /// numerical (closed-form solves are exact: zero).
    fn solve_tolerance(&self) -> Tolerance {
        Tolerance { pos: 0.0, rot: 0.0 }
    }
    /// [`solve_near`](Arm::solve_near) to within `tol` instead of the arm's own (tighter)
    /// tolerance, where the arm's solve is numerical, with the joint angles' sines and
    /// cosines carried in `trig` from the solve before; closed-form solves are exact and
    /// ignore both. The output samples are followed this way (see
    /// [`crate::motion::joints::block::FOLLOW_TOLERANCE`]).
    fn solve_near_within(
        &self,
        target: &Raw,
        tool: &Raw,
        near: &Q,
        bias: &Q,
        _tol: Tolerance,
        _trig: &mut Trig,
    ) -> Option<Q> {
        self.solve_near(target, tool, near, bias)
    }
}

impl JointLimits {
    /// The middle of each position range.
    pub fn middle(&self) -> Q {
        std::array::from_fn(|i| 0.5 * (self.q_min[i] + self.q_max[i]))
    }

    /// Whether `q` lies within the position limits less `margin` (rad) on the first
    /// `dof` joints.
    pub fn within(&self, q: &Q, dof: usize, margin: f64) -> bool {
        (0..dof).all(|i| q[i] >= self.q_min[i] + margin && q[i] <= self.q_max[i] - margin)
    }

    /// The smallest distance (rad) of any of the first `dof` joints to its position
    /// limits, and that joint; negative outside.
    pub fn margin(&self, q: &Q, dof: usize) -> (f64, usize) {
        (0..dof)
            .map(|i| ((q[i] - self.q_min[i]).min(self.q_max[i] - q[i]), i))
            .fold(
                (f64::INFINITY, 0),
                |best, m| if m.0 < best.0 { m } else { best },
            )
    }
}

/// A joint axis in the base frame: a point on it and its unit direction (positive
/// joint motion turns right-handed about it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    /// A point on the axis (m).
    pub point: V3,
    /// The unit direction.
    pub dir: V3,
}

/// The geometric Jacobian at the point `p` of an arm turning about `axes` (one per
/// joint; the columns past them are zero): column `i` is `dir × (p - point)` above
/// `dir`.
pub fn jacobian(axes: &[Axis], p: &V3) -> Jac {
    let mut j = [[0.0; MAX_DOF]; 6];
    for (i, a) in axes.iter().enumerate() {
        let (z, o) = (a.dir, a.point);
        let d = [p[0] - o[0], p[1] - o[1], p[2] - o[2]];
        let lin = [
            z[1] * d[2] - z[2] * d[1],
            z[2] * d[0] - z[0] * d[2],
            z[0] * d[1] - z[1] * d[0],
        ];
        for k in 0..3 {
            j[k][i] = lin[k];
            j[k + 3][i] = z[k];
        }
    }
    j
}
