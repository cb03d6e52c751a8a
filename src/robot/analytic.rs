//! What the six-axis arms with a closed-form inverse share: a table of parameters, the
//! [`Arm`] implementation on top of their kinematics ([`ClosedForm`]), and the choice
//! among the analytic solutions (every 2π-equivalent variant within the position
//! limits, or the one closest to a posture the path passes through).
//!
//! A closed form returns each solution with its angles in one turn; a joint whose
//! limits span more than a turn (the UR5e's ±2π) can hold the same pose at `q ± 2π`,
//! so the planner sees those variants as distinct postures and picks among them here.

// Index loops read like the matrix formulas they implement.
#![allow(clippy::needless_range_loop)]

use super::arm::{jacobian, Arm, Axis, Jac, JointLimits, Q};
use super::raw::{Raw, V3};
use std::f64::consts::TAU;

/// The published facts of an arm: what a program calls it, the maker's name, the
/// joint names of its ROS description, its limits and a neutral posture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table {
    /// The short name a program selects it by.
    pub name: &'static str,
    /// The maker's name of the model.
    pub title: &'static str,
    /// Joint names as the maker's ROS description spells them.
    pub joint_names: &'static [&'static str; 6],
    /// Joint limits.
    pub limits: JointLimits,
    /// A neutral posture.
    pub ready: Q,
    /// How many of the first [`ClosedForm::joint_points`] only joint 1 moves (on or next
    /// to its axis: the arm's base and shoulder). They turn with the base column the
    /// cell check models, so they are not link points ([`Arm::link_points`]); checked,
    /// every posture would be a collision with the column.
    pub base_points: usize,
}

/// The kinematics of a six-axis arm with a closed-form inverse; [`Arm`] follows from
/// them and its [`Table`].
pub trait ClosedForm: Send + Sync {
    /// The arm's published facts.
    fn table(&self) -> &'static Table;
    /// Forward kinematics: the flange in the base frame.
    fn forward(&self, q: &Q) -> Raw;
    /// The joint axes and the flange at `q`, in the base frame.
    fn axes(&self, q: &Q) -> ([Axis; 6], Raw);
    /// Joint origins, the wrist and the flange, from the shoulder out.
    fn joint_points(&self, q: &Q) -> Vec<V3>;
    /// Every closed-form solution putting the flange at `flange` (each joint within
    /// one turn, not yet checked against the limits); a singular wrist is resolved
    /// toward the wrist joints of `near`.
    fn solutions(&self, flange: &Raw, near: &Q) -> Vec<Q>;
}

impl<T: ClosedForm> Arm for T {
    fn name(&self) -> &'static str {
        self.table().name
    }

    fn title(&self) -> &'static str {
        self.table().title
    }

    fn dof(&self) -> usize {
        6
    }

    fn joint_names(&self) -> &'static [&'static str] {
        self.table().joint_names
    }

    fn limits(&self) -> &JointLimits {
        &self.table().limits
    }

    fn ready(&self) -> Q {
        self.table().ready
    }

    fn flange(&self, q: &Q) -> Raw {
        self.forward(q)
    }

    fn pose_and_jacobian(&self, q: &Q, tool: &Raw) -> (Raw, Jac) {
        let (axes, flange) = self.axes(q);
        let t = flange.mul(tool);
        (t, jacobian(&axes, &t.p))
    }

    fn link_points(&self, q: &Q) -> Vec<[f64; 3]> {
        let mut points = self.joint_points(q);
        points.drain(..self.table().base_points.min(points.len()));
        points
    }

    fn seeds(&self, target: &Raw, tool: &Raw) -> Vec<Q> {
        let sols = self.solutions(&flange_target(target, tool), &self.table().ready);
        variants_within(&sols, 6, &self.table().limits)
    }

    fn solve_near(&self, target: &Raw, tool: &Raw, near: &Q, _bias: &Q) -> Option<Q> {
        let sols = self.solutions(&flange_target(target, tool), near);
        nearest(&sols, 6, &self.table().limits, near)
    }

    /// The index, among the closed-form solutions of its own flange pose, of the one `q`
    /// is (joint by joint up to whole turns).
    fn configuration(&self, q: &Q) -> Option<usize> {
        let sols = self.solutions(&self.forward(q), q);
        let wrapped = |d: f64| {
            (d + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
        };
        sols.iter()
            .position(|s| (0..6).all(|i| wrapped(s[i] - q[i]).abs() < 1e-6))
    }
}

/// The inverse of a rigid transform.
pub fn inverse(t: &Raw) -> Raw {
    let r: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| t.r[j][i]));
    let p = std::array::from_fn(|i| -(r[i][0] * t.p[0] + r[i][1] * t.p[1] + r[i][2] * t.p[2]));
    Raw { r, p }
}

/// The flange pose that puts the tool `flange * tool` at `target`.
pub fn flange_target(target: &Raw, tool: &Raw) -> Raw {
    target.mul(&inverse(tool))
}

/// The angles `q + 2πk` within `[lo, hi]`, in increasing order (the first turn is
/// checked again: round-off in `k0` may leave it just below `lo`).
fn turns(q: f64, lo: f64, hi: f64) -> impl Iterator<Item = f64> {
    let k0 = ((lo - q) / TAU).ceil() as i64;
    (k0..)
        .map(move |k| q + k as f64 * TAU)
        .skip_while(move |&v| v < lo)
        .take_while(move |&v| v <= hi)
}

/// Every 2π-equivalent variant of the analytic `solutions` within the position limits
/// on the first `dof` joints.
pub fn variants_within(solutions: &[Q], dof: usize, limits: &JointLimits) -> Vec<Q> {
    let mut out = Vec::new();
    for q in solutions {
        let mut partial = vec![*q];
        for i in 0..dof {
            partial = partial
                .iter()
                .flat_map(|p| {
                    turns(q[i], limits.q_min[i], limits.q_max[i]).map(move |v| {
                        let mut n = *p;
                        n[i] = v;
                        n
                    })
                })
                .collect();
        }
        out.extend(partial);
    }
    out
}

/// The analytic solution closest to `near` (Euclidean joint distance) after moving
/// each joint by whole turns to the variant within its limits nearest `near`; `None`
/// if no solution has a variant within the limits.
pub fn nearest(solutions: &[Q], dof: usize, limits: &JointLimits, near: &Q) -> Option<Q> {
    let mut best: Option<(f64, Q)> = None;
    'solutions: for q in solutions {
        let mut v = *q;
        let mut dist = 0.0;
        for i in 0..dof {
            let closest = turns(q[i], limits.q_min[i], limits.q_max[i])
                .min_by(|a, b| (a - near[i]).abs().total_cmp(&(b - near[i]).abs()));
            let Some(c) = closest else {
                continue 'solutions;
            };
            v[i] = c;
            dist += (c - near[i]) * (c - near[i]);
        }
        if best.as_ref().is_none_or(|(d, _)| dist < *d) {
            best = Some((dist, v));
        }
    }
    best.map(|(_, q)| q)
}

/// Time (s) in which the assumed acceleration reaches the rated joint speed.
pub const ASSUMED_TIME_TO_SPEED: f64 = 1.0;

/// Time (s) in which the assumed jerk reaches the assumed acceleration.
pub const ASSUMED_TIME_TO_ACCELERATION: f64 = 0.1;

/// The joint limits of an arm whose maker publishes positions and speeds only: the
/// acceleration and jerk are the conservative assumption that the rated speed is
/// reached in [`ASSUMED_TIME_TO_SPEED`] and that acceleration in
/// [`ASSUMED_TIME_TO_ACCELERATION`].
pub const fn with_assumed_dynamics(q_min: Q, q_max: Q, qd_max: Q) -> JointLimits {
    let mut qdd_max = [0.0; 7];
    let mut qddd_max = [0.0; 7];
    let mut i = 0;
    while i < qd_max.len() {
        qdd_max[i] = qd_max[i] / ASSUMED_TIME_TO_SPEED;
        qddd_max[i] = qdd_max[i] / ASSUMED_TIME_TO_ACCELERATION;
        i += 1;
    }
    JointLimits {
        q_min,
        q_max,
        qd_max,
        qdd_max,
        qddd_max,
    }
}

/// Checks every arm with a closed-form inverse passes, shared by their unit tests.
#[cfg(test)]
pub mod checks {
    use super::super::arm::{Arm, Q};
    use super::super::raw::{rotation_error, Raw};
    use rand::{Rng, SeedableRng};

    /// Position (m) plus rotation (rad) distance between two poses.
    pub fn pose_distance(a: &Raw, b: &Raw) -> f64 {
        let dp = (0..3)
            .map(|k| (a.p[k] - b.p[k]).powi(2))
            .sum::<f64>()
            .sqrt();
        let e = rotation_error(&a.r, &b.r);
        dp + (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt()
    }

    /// Asserts the flange `f` is at `p` with rotation `r` to 1e-12.
    pub fn assert_pose(f: &Raw, p: [f64; 3], r: [[f64; 3]; 3]) {
        for i in 0..3 {
            assert!((f.p[i] - p[i]).abs() < 1e-12, "{:?}", f.p);
            for j in 0..3 {
                assert!((f.r[i][j] - r[i][j]).abs() < 1e-12, "{:?}", f.r);
            }
        }
    }

    /// A tool a few centimetres off the flange axis, turned, as a gouge holder is.
    pub fn some_tool() -> Raw {
        let (s, c) = 0.4_f64.sin_cos();
        Raw {
            r: [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
            p: [0.01, -0.02, 0.12],
        }
    }

    /// A random joint vector within the limits, `margin` (rad) inside them.
    pub fn random_q(arm: &dyn Arm, rng: &mut impl Rng, margin: f64) -> Q {
        let l = arm.limits();
        let mut q = [0.0; 7];
        for i in 0..arm.dof() {
            q[i] = rng.random_range(l.q_min[i] + margin..=l.q_max[i] - margin);
        }
        q
    }

    /// Over `n` random joint vectors: every seed reproduces the tool pose to 1e-9 and
    /// the original vector is among them. Returns the most seeds one pose had.
    pub fn round_trips(arm: &dyn Arm, n: usize, seed: u64) -> usize {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let tool = some_tool();
        let mut most = 0;
        for _ in 0..n {
            let q = random_q(arm, &mut rng, 1e-6);
            let target = arm.flange(&q).mul(&tool);
            let seeds = arm.seeds(&target, &tool);
            most = most.max(seeds.len());
            for s in &seeds {
                assert!(arm.limits().within(s, arm.dof(), 0.0), "{s:?}");
                let err = pose_distance(&arm.flange(s).mul(&tool), &target);
                assert!(err < 1e-9, "q {q:?}: seed {s:?} is off by {err}");
            }
            let gap = |s: &Q| {
                (0..arm.dof())
                    .map(|i| (s[i] - q[i]).abs())
                    .fold(0.0, f64::max)
            };
            let closest = seeds.iter().map(gap).fold(f64::INFINITY, f64::min);
            assert!(
                closest < 1e-7,
                "q {q:?} not among {} seeds: {closest}",
                seeds.len()
            );
        }
        most
    }

    /// The Jacobian at `q` matches finite differences of the tool pose.
    pub fn jacobian_matches_finite_differences(arm: &dyn Arm, q: &Q) {
        let tool = some_tool();
        let (t0, j) = arm.pose_and_jacobian(q, &tool);
        assert!(pose_distance(&t0, &arm.flange(q).mul(&tool)) < 1e-12);
        let h = 1e-7;
        for i in 0..arm.dof() {
            let mut qh = *q;
            qh[i] += h;
            let t1 = arm.flange(&qh).mul(&tool);
            let dr = rotation_error(&t1.r, &t0.r);
            for k in 0..3 {
                let dp = (t1.p[k] - t0.p[k]) / h;
                assert!((dp - j[k][i]).abs() < 1e-5, "lin {i} {k}: {dp} {}", j[k][i]);
                assert!((dr[k] / h - j[k + 3][i]).abs() < 1e-5, "ang {i} {k}");
            }
        }
    }

    /// Following a small motion from `q0` along `dq` in `steps`, `solve_near` from the
    /// previous answer returns the motion's own joints.
    pub fn solve_near_follows(arm: &dyn Arm, q0: &Q, dq: &Q, steps: usize) {
        let tool = some_tool();
        let mut prev = *q0;
        for s in 0..=steps {
            let t = s as f64 / steps as f64;
            let q: Q = std::array::from_fn(|i| q0[i] + t * dq[i]);
            let target = arm.flange(&q).mul(&tool);
            let got = arm
                .solve_near(&target, &tool, &prev, &arm.ready())
                .expect("reachable");
            for i in 0..arm.dof() {
                assert!(
                    (got[i] - q[i]).abs() < 1e-7,
                    "step {s} joint {i}: {got:?} {q:?}"
                );
            }
            prev = got;
        }
    }
}
