//! Numerical inverse kinematics of the FR3 with a fixture: damped least squares with a
//! null-space bias toward a neutral posture, tried from several seeds, and a tracker
//! that follows a whole trajectory the way the arm would (each pose from the last one,
//! no jumps), to decide whether a demonstration could have been held by the arm.

use super::fr3::{self, Joints, DOF, Q_MAX, Q_MIN, READY};
use nalgebra::{Isometry3, SMatrix, SVector};

/// Tolerances and gains of the solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkOptions {
    /// Iterations per seed.
    pub max_iters: usize,
    /// Damping factor lambda of the least-squares step (m or rad).
    pub damping: f64,
    /// Gain of the null-space pull toward the neutral posture (per iteration).
    pub null_gain: f64,
    /// Position tolerance (m).
    pub pos_tol: f64,
    /// Orientation tolerance (rad).
    pub rot_tol: f64,
    /// Largest joint change between consecutive poses of a tracked trajectory (rad).
    pub max_joint_step: f64,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            max_iters: 200,
            damping: 0.02,
            null_gain: 0.05,
            pos_tol: 1e-5,
            rot_tol: 1e-4,
            max_joint_step: 0.25,
        }
    }
}

/// The pose error `target - current` as (linear, angular) in the base frame.
fn pose_error(target: &Isometry3<f64>, current: &Isometry3<f64>) -> SVector<f64, 6> {
    let dp = target.translation.vector - current.translation.vector;
    let dr = (target.rotation * current.rotation.inverse()).scaled_axis();
    SVector::<f64, 6>::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

fn clamp_limits(q: &mut Joints) {
    for i in 0..DOF {
        q[i] = q[i].clamp(Q_MIN[i], Q_MAX[i]);
    }
}

/// Solves for joints that put the tool (`O_T_F * f_t_ee`) at `target`, starting from
/// `seed` and pulled toward `neutral` in the null space. Returns `None` if it does not
/// converge within the limits.
pub fn solve_from(
    target: &Isometry3<f64>,
    f_t_ee: &Isometry3<f64>,
    seed: &Joints,
    neutral: &Joints,
    opts: &IkOptions,
) -> Option<Joints> {
    let mut q = *seed;
    clamp_limits(&mut q);
    let lambda2 = opts.damping * opts.damping;
    for _ in 0..opts.max_iters {
        let (pose, j) = fr3::pose_and_jacobian(&q, f_t_ee);
        let mut e = pose_error(target, &pose);
        let (ep, er) = (e.fixed_rows::<3>(0).norm(), e.fixed_rows::<3>(3).norm());
        if ep < opts.pos_tol && er < opts.rot_tol {
            return Some(q);
        }
        // Limit the step so the linearisation stays valid far from the target.
        let scale = (0.05 / ep.max(1e-12)).min(0.3 / er.max(1e-12)).min(1.0);
        e *= scale;
        let jt = j.transpose();
        let jjt: SMatrix<f64, 6, 6> = j * jt;
        let damped = jjt + SMatrix::<f64, 6, 6>::identity() * lambda2;
        let chol = damped.cholesky()?;
        let dq_task = jt * chol.solve(&e);
        // Null-space projector of the damped pseudo-inverse.
        let exact = (jjt + SMatrix::<f64, 6, 6>::identity() * 1e-9).cholesky()?;
        let jpinv = jt * exact.inverse();
        let n = SMatrix::<f64, DOF, DOF>::identity() - jpinv * j;
        let bias = SVector::<f64, DOF>::from_fn(|i, _| neutral[i] - q[i]) * opts.null_gain;
        let dq = dq_task + n * bias;
        for i in 0..DOF {
            q[i] += dq[i];
        }
        clamp_limits(&mut q);
    }
    None
}

/// Seeds for a fresh solve: the neutral posture turned toward the target, with the
/// wrist (joint 7) and the upper arm (joint 3) turned to a few alternatives.
pub fn seeds(target: &Isometry3<f64>) -> Vec<Joints> {
    let p = target.translation.vector;
    let q1 = p.y.atan2(p.x).clamp(Q_MIN[0], Q_MAX[0]);
    let mut out = Vec::new();
    for dq7 in [0.0, 1.6, -1.6, 2.4, -2.4] {
        for dq3 in [0.0, 0.8, -0.8] {
            let mut q = READY;
            q[0] = q1;
            q[2] += dq3;
            q[6] += dq7;
            clamp_limits(&mut q);
            out.push(q);
        }
    }
    out
}

/// The neutral posture for a target: the ready posture turned toward it.
pub fn neutral_for(target: &Isometry3<f64>) -> Joints {
    let p = target.translation.vector;
    let mut q = READY;
    q[0] = p.y.atan2(p.x).clamp(Q_MIN[0], Q_MAX[0]);
    q
}

/// Solves from every seed in turn; the first solution within the limits wins.
pub fn solve(target: &Isometry3<f64>, f_t_ee: &Isometry3<f64>, opts: &IkOptions) -> Option<Joints> {
    let neutral = neutral_for(target);
    seeds(target)
        .iter()
        .find_map(|s| solve_from(target, f_t_ee, s, &neutral, opts))
}

/// Follows a trajectory of tool poses: the first pose from fresh seeds, every later one
/// from the previous solution, each within `max_joint_step` of the last. Returns the
/// joints of every pose, or the index of the first pose the arm cannot hold that way.
pub fn track(
    poses: &[Isometry3<f64>],
    f_t_ee: &Isometry3<f64>,
    opts: &IkOptions,
) -> Result<Vec<Joints>, usize> {
    let mut out: Vec<Joints> = Vec::with_capacity(poses.len());
    for (i, target) in poses.iter().enumerate() {
        let q = match out.last() {
            None => solve(target, f_t_ee, opts),
            Some(prev) => solve_from(target, f_t_ee, prev, prev, opts).filter(|q| {
                q.iter()
                    .zip(prev.iter())
                    .all(|(a, b)| (a - b).abs() <= opts.max_joint_step)
            }),
        };
        match q {
            Some(q) => out.push(q),
            None => return Err(i),
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::GougeFixture;

    #[test]
    fn round_trip_from_known_joints() {
        let f = GougeFixture::default().f_t_ee();
        let opts = IkOptions::default();
        for q in [
            [0.1, 0.2, -0.1, -2.2, 0.05, 2.0, 0.3],
            [-0.6, 0.4, 0.3, -1.6, -0.2, 2.6, -1.0],
            [0.9, -0.2, 0.2, -2.4, 0.4, 1.5, 1.8],
        ] {
            assert!(fr3::within_limits(&q));
            let target = fr3::tool_pose(&q, &f);
            let sol = solve(&target, &f, &opts).expect("reachable by construction");
            assert!(fr3::within_limits(&sol));
            let back = fr3::tool_pose(&sol, &f);
            let e = pose_error(&target, &back);
            assert!(e.fixed_rows::<3>(0).norm() < 1e-5, "{e}");
            assert!(e.fixed_rows::<3>(3).norm() < 1e-4, "{e}");
        }
    }

    #[test]
    fn far_target_is_unreachable() {
        let f = GougeFixture::default().f_t_ee();
        let target = Isometry3::translation(1.5, 0.0, 0.2);
        assert!(solve(&target, &f, &IkOptions::default()).is_none());
    }

    #[test]
    fn tracking_follows_a_small_motion_without_jumps() {
        let f = GougeFixture::default().f_t_ee();
        let q0 = [0.0, 0.3, 0.0, -2.0, 0.0, 2.3, 0.8];
        let start = fr3::tool_pose(&q0, &f);
        let poses: Vec<_> = (0..20)
            .map(|k| nalgebra::Translation3::new(0.001 * k as f64, 0.0, 0.0) * start)
            .collect();
        let qs = track(&poses, &f, &IkOptions::default()).expect("small motion");
        assert_eq!(qs.len(), 20);
        for w in qs.windows(2) {
            for i in 0..DOF {
                assert!((w[0][i] - w[1][i]).abs() < 0.05);
            }
        }
    }
}
