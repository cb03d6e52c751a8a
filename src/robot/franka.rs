//! The Franka Research 3 as an [`Arm`]: its kinematics ([`super::fr3`]), Franka's
//! published joint limits, and a continuation inverse kinematics that uses the seventh,
//! redundant joint to stay away from the limits.
//!
//! Limits: Franka's FCI documentation, "Limits for Franka Research 3" (joint position,
//! velocity, acceleration and jerk limits; see `docs/robots.md`). The conservative box of
//! the same page ([`super::fr3::Q_MIN`], [`super::fr3::Q_MAX`]) is what the demonstration
//! synthesiser keeps to; the planner keeps a margin inside the full limits and is drawn
//! toward the middle of each range in the null space.

// Index loops read like the matrix formulas they implement.
#![allow(clippy::needless_range_loop)]

use super::arm::{Arm, Jac, JointLimits, Tolerance, MAX_DOF, Q};
use super::certify::step_converged;
use super::fr3::{self, DOF};
use super::ik::{norm3, pose_error};
use super::raw::{solve_spd6, Raw};
use super::trig::Trig;

/// Franka's published FR3 joint limits.
pub const FR3_LIMITS: JointLimits = JointLimits {
    q_min: fr3::Q_LIMIT_MIN,
    q_max: fr3::Q_LIMIT_MAX,
    qd_max: [2.62, 2.62, 2.62, 2.62, 5.26, 4.18, 5.26],
    qdd_max: [10.0; 7],
    qddd_max: [5000.0; 7],
};

/// The FR3's joint names in Franka's ROS 2 description (`franka_description`).
pub const FR3_JOINT_NAMES: [&str; 7] = [
    "fr3_joint1",
    "fr3_joint2",
    "fr3_joint3",
    "fr3_joint4",
    "fr3_joint5",
    "fr3_joint6",
    "fr3_joint7",
];

/// Position tolerance of a continuation solve (m).
pub const POS_TOL: f64 = 1e-8;
/// Orientation tolerance of a continuation solve (rad).
pub const ROT_TOL: f64 = 1e-7;
/// [`POS_TOL`] and [`ROT_TOL`] together.
const SOLVE_TOLERANCE: Tolerance = Tolerance {
    pos: POS_TOL,
    rot: ROT_TOL,
};
/// Newton iterations a continuation solve may take.
const MAX_ITERS: usize = 30;
/// Damping (squared) of the least-squares step.
const DAMPING2: f64 = 1e-8;
/// Distance to a position limit (rad) inside which the null space pushes away from it.
const LIMIT_ZONE: f64 = 0.5;
/// Distance of joint 6 from π (rad) inside which the null space pushes it away: at
/// `q6 = π` the axes of joints 5 and 7 line up (the wrist singularity), and small turns
/// of the tool need fast counter-rotations of joints 5 and 7.
const WRIST_ZONE: f64 = 0.7;
/// Within this distance (rad) of π the wrist push fades to zero, so that it is continuous.
const WRIST_RAMP: f64 = 0.1;
/// Rate (1/s) of the pushes away from the limits and the wrist singularity: per second,
/// the fraction of the way into a zone the self-motion pushes back.
const PUSH_RATE: f64 = 1.25;

/// Number of [`Arm::wide_seeds`] the FR3 tries.
const WIDE_SEEDS: usize = 48;
/// Iterations of each wide seed's solve.
const WIDE_ITERS: usize = 80;
/// How far (rad) the wide seeds turn joint 1 either side of the target's azimuth.
const WIDE_AZIMUTH: f64 = 1.0;
/// The first seven primes, one Halton base per joint.
const HALTON_BASES: [usize; DOF] = [2, 3, 5, 7, 11, 13, 17];

/// The `k`-th element of the van der Corput sequence in base `b`, in [0, 1).
fn halton(mut k: usize, b: usize) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while k > 0 {
        f /= b as f64;
        r += f * (k % b) as f64;
        k /= b;
    }
    r
}

/// The Franka Research 3.
#[derive(Debug, Clone, Copy, Default)]
pub struct Fr3;

/// The FR3 instance the planner uses.
pub static FR3: Fr3 = Fr3;

fn to7(q: &Q) -> fr3::Joints {
    std::array::from_fn(|i| q[i])
}

/// `J J^T + d I`.
fn jjt(j: &Jac, d: f64) -> [[f64; 6]; 6] {
    let mut a = [[0.0; 6]; 6];
    for r in 0..6 {
        for c in r..6 {
            let v: f64 = (0..DOF).map(|k| j[r][k] * j[c][k]).sum();
            a[r][c] = v;
            a[c][r] = v;
        }
        a[r][r] += d;
    }
    a
}

/// `J^T x`.
fn jt(j: &Jac, x: &[f64; 6]) -> Q {
    let mut out = [0.0; MAX_DOF];
    for k in 0..DOF {
        out[k] = (0..6).map(|r| j[r][k] * x[r]).sum();
    }
    out
}

/// The self-motion (rad/s) away from any limit closer than [`LIMIT_ZONE`] and from the
/// wrist singularity, growing linearly into each zone at [`PUSH_RATE`].
fn avoidance(q: &Q) -> Q {
    let l = &FR3_LIMITS;
    std::array::from_fn(|i| {
        if i >= DOF {
            return 0.0;
        }
        let mut b = 0.0;
        let lo = q[i] - l.q_min[i];
        let hi = l.q_max[i] - q[i];
        if lo < LIMIT_ZONE {
            b += PUSH_RATE * (LIMIT_ZONE - lo);
        }
        if hi < LIMIT_ZONE {
            b -= PUSH_RATE * (LIMIT_ZONE - hi);
        }
        if i == 5 {
            let off = q[5] - std::f64::consts::PI;
            if off.abs() < WRIST_ZONE {
                // Faded to zero within WRIST_RAMP of π: a push that flipped sign at π
                // would step the joints' velocity there (an acceleration spike).
                let fade = (off.abs() / WRIST_RAMP).min(1.0);
                b += PUSH_RATE * (WRIST_ZONE - off.abs()) * fade * off.signum();
            }
        }
        b
    })
}

impl Arm for Fr3 {
    fn name(&self) -> &'static str {
        "fr3"
    }

    fn title(&self) -> &'static str {
        "Franka Research 3"
    }

    fn dof(&self) -> usize {
        DOF
    }

    fn joint_names(&self) -> &'static [&'static str] {
        &FR3_JOINT_NAMES
    }

    fn limits(&self) -> &JointLimits {
        &FR3_LIMITS
    }

    fn ready(&self) -> Q {
        fr3::READY
    }

    fn flange(&self, q: &Q) -> Raw {
        fr3::frames_raw(&to7(q)).1
    }

    fn pose_and_jacobian(&self, q: &Q, tool: &Raw) -> (Raw, Jac) {
        fr3::pose_and_jacobian(&to7(q), tool)
    }

    fn link_points(&self, q: &Q) -> Vec<[f64; 3]> {
        self.links_and_flange(q).0
    }

    fn reach_radius(&self) -> f64 {
        fr3::chain_length()
    }

    fn reach_radii(&self) -> Q {
        std::array::from_fn(|j| {
            if j < DOF {
                fr3::joint_chain_length(j)
            } else {
                0.0
            }
        })
    }

    fn links_and_flange(&self, q: &Q) -> (Vec<[f64; 3]>, Raw) {
        let (frames, flange) = fr3::frames_raw(&to7(q));
        // Frames 3 (elbow), 4, 5 (forearm), 6 and 7 (wrist), then the flange; frames 1
        // and 2 sit on the base column's axis.
        let mut out: Vec<[f64; 3]> = frames[2..].iter().map(|f| f.p).collect();
        out.push(flange.p);
        (out, flange)
    }

    fn seeds(&self, target: &Raw, tool: &Raw) -> Vec<Q> {
        // The ready posture turned toward the target with the wrist in each way its range
        // allows, each solved from afar (the continuation solve below takes short steps
        // only), within the conservative box.
        let (iso, tool) = (target.to_iso(), tool.to_iso());
        let neutral = super::ik::neutral_for(&iso);
        let opts = super::ik::IkOptions::default();
        super::ik::seeds(&iso, &tool)
            .iter()
            .filter_map(|s| super::ik::solve_from(&iso, &tool, s, &neutral, &opts))
            .collect()
    }

    fn wide_seeds(&self, target: &Raw, tool: &Raw) -> Vec<Q> {
        // A Halton sequence over the conservative box, with joint 1 turned toward the
        // target: deterministic, and spread evenly whatever its length.
        let (iso, tool) = (target.to_iso(), tool.to_iso());
        let neutral = super::ik::neutral_for(&iso);
        let opts = super::ik::IkOptions {
            max_iters: WIDE_ITERS,
            ..Default::default()
        };
        (1..=WIDE_SEEDS)
            .filter_map(|k| {
                let mut q = [0.0; MAX_DOF];
                for i in 0..DOF {
                    let u = halton(k, HALTON_BASES[i]);
                    q[i] = fr3::Q_MIN[i] + u * (fr3::Q_MAX[i] - fr3::Q_MIN[i]);
                }
                q[0] = (neutral[0] + (q[0] / fr3::Q_MAX[0]) * WIDE_AZIMUTH)
                    .clamp(fr3::Q_MIN[0], fr3::Q_MAX[0]);
                super::ik::solve_from(&iso, &tool, &to7(&q), &to7(&q), &opts)
            })
            .map(|q| std::array::from_fn(|i| if i < DOF { q[i] } else { 0.0 }))
            .collect()
    }

    fn avoidance(&self, q: &Q) -> Q {
        avoidance(q)
    }

    fn alternatives(&self, q: &Q) -> Vec<Q> {
        // Joint 5 turned half a turn either way and joint 6 mirrored about π reach nearly
        // the same flange pose (exactly so without joint 7's 88 mm offset); joint 7 turns
        // half a turn back.
        let l = &FR3_LIMITS;
        let pi = std::f64::consts::PI;
        let mut out = Vec::new();
        for s5 in [pi, -pi] {
            for s7 in [pi, -pi] {
                let mut f = *q;
                f[4] += s5;
                f[5] = 2.0 * pi - q[5];
                f[6] += s7;
                if l.within(&f, DOF, 0.0) {
                    out.push(f);
                }
            }
        }
        out
    }

    fn solve_near(&self, target: &Raw, tool: &Raw, near: &Q, bias: &Q) -> Option<Q> {
        self.solve_near_within(
            target,
            tool,
            near,
            bias,
            SOLVE_TOLERANCE,
            &mut Trig::fresh(),
        )
    }

    fn solve_tolerance(&self) -> Tolerance {
        SOLVE_TOLERANCE
    }

    fn solve_near_within(
        &self,
        target: &Raw,
        tool: &Raw,
        near: &Q,
        bias: &Q,
        tol: Tolerance,
        trig: &mut Trig,
    ) -> Option<Q> {
        let l = &FR3_LIMITS;
        let mut q = *near;
        let reach = fr3::chain_length() + norm3(&tool.p);
        for iter in 0..=MAX_ITERS {
            let (frames, flange) = fr3::frames_from_trig(&trig.of::<DOF>(&q));
            let pose = flange.mul(tool);
            let mut e = pose_error(target, &pose);
            let (ep, er) = (norm3(&e[0..3]), norm3(&e[3..6]));
            if iter > 0 && ep < tol.pos && er < tol.rot {
                return l.within(&q, DOF, 0.0).then_some(q);
            }
            if iter == MAX_ITERS {
                break;
            }
            // The pose's Jacobian only where a step is taken: a converged solve needs
            // the pose alone.
            let j = fr3::jacobian_of(&frames, &pose.p);
            // Keep far steps within the linearisation's reach.
            let scale = (0.05 / ep.max(1e-12)).min(0.3 / er.max(1e-12)).min(1.0);
            e.iter_mut().for_each(|v| *v *= scale);
            // The first step also takes the self-motion toward `bias`, projected into the
            // null space: `dq = b + J^T (J J^T)^-1 (e - J b)`; the Newton steps after it
            // correct its second-order pose error.
            let b: Q = if iter == 0 {
                std::array::from_fn(|i| if i < DOF { bias[i] - q[i] } else { 0.0 })
            } else {
                [0.0; MAX_DOF]
            };
            let rhs: [f64; 6] =
                std::array::from_fn(|r| e[r] - (0..DOF).map(|k| j[r][k] * b[k]).sum::<f64>());
            let x = solve_spd6(&jjt(&j, DAMPING2), &rhs)?;
            let dq = jt(&j, &x);
            let mut moved = 0.0;
            for k in 0..DOF {
                let d = b[k] + dq[k];
                q[k] += d;
                moved += d.abs();
            }
            if scale == 1.0 && step_converged(&x, moved, er, reach, DAMPING2, tol) {
                return l.within(&q, DOF, 0.0).then_some(q);
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::GougeFixture;

    #[test]
    fn continuation_reproduces_poses_and_respects_limits() {
        let tool = Raw::from_iso(&GougeFixture::default().f_t_ee());
        let q0 = [0.1, 0.2, -0.1, -2.2, 0.05, 2.0, 0.3];
        let (target, _) = FR3.pose_and_jacobian(&q0, &tool);
        let near = [0.12, 0.18, -0.08, -2.21, 0.07, 2.02, 0.28];
        let q = FR3
            .solve_near(&target, &tool, &near, &q0)
            .expect("close by");
        let (back, _) = FR3.pose_and_jacobian(&q, &tool);
        let e = pose_error(&target, &back);
        assert!(norm3(&e[0..3]) < POS_TOL && norm3(&e[3..6]) < ROT_TOL);
        assert!(FR3_LIMITS.within(&q, DOF, 0.0));
    }

    #[test]
    fn published_limits_contain_the_conservative_box() {
        for i in 0..DOF {
            assert!(FR3_LIMITS.q_min[i] < fr3::Q_MIN[i] && fr3::Q_MAX[i] < FR3_LIMITS.q_max[i]);
        }
        assert!(FR3_LIMITS.within(&fr3::READY, DOF, 0.1));
    }
}
