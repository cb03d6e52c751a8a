//! Newton steps certified without measuring: a bound on what one step of a continuation
//! solve leaves, from the step's size and the chain's reach, so that a solve that has
//! certainly converged skips the forward kinematics that would confirm it.

use super::arm::Tolerance;
use super::ik::norm3;

/// Whether a full (unscaled) Newton step of joint change `moved = sum |dq_i|` with
/// solution `x` of `(J J^T + d I) x = e - J b` (`d = damping2`) is certain to have left the pose within
/// `tol`, without the forward kinematics that would measure it (the output samples'
/// solves are most of a compile's work, and this halves them).
///
/// The step's linear prediction leaves `e - J dq = d x` exactly. What the linearisation
/// misses is bounded by the chain: turning the joints along `dq` at unit speed, the tool
/// point's acceleration is at most `1.5 reach (sum |dq_i|)^2` (each axis swings with
/// the joints before it, and `reach` bounds the distance from the tool point to every
/// axis), so the position is off by at most half that, and the tool's rotation by at
/// most `(sum |dq_i|)^2 / 4` (each axis turns with the joints before it). Composing
/// that with the remaining rotation error `er` changes it by a factor of at most
/// `1 + er + moved` for the small angles this applies to. The bounds are taken with a
/// margin (`reach (sum)^2` and `(sum)^2 / 2`, doubled for the rotation); the test
/// `the_bounds_hold_for_random_steps` measures them on the FR3.
pub(crate) fn step_converged(
    x: &[f64; 6],
    moved: f64,
    er: f64,
    reach: f64,
    damping2: f64,
    tol: Tolerance,
) -> bool {
    if moved > 0.01 || er > 0.01 {
        return false;
    }
    let second = moved * moved;
    let pos = damping2 * norm3(&x[0..3]) + reach * second;
    let rot = 2.0 * (damping2 * norm3(&x[3..6]) + 0.5 * second) * (1.0 + er + moved);
    pos < tol.pos && rot < tol.rot
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::arm::{Arm, Q};
    use crate::robot::fr3;
    use crate::robot::franka::{FR3, FR3_LIMITS};
    use crate::robot::raw::{rotation_error, Raw};
    use crate::robot::GougeFixture;

    /// Uniform numbers in [0, 1) from a fixed seed.
    fn lcg(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn the_bounds_hold_for_random_steps() {
        let tool = Raw::from_iso(&GougeFixture::default().f_t_ee());
        let reach = fr3::chain_length() + norm3(&tool.p);
        let l = &FR3_LIMITS;
        let mut s = 7u64;
        let mut worst = (0.0f64, 0.0f64);
        for _ in 0..20_000 {
            let q: Q = std::array::from_fn(|i| {
                if i < 7 {
                    l.q_min[i] + (l.q_max[i] - l.q_min[i]) * lcg(&mut s)
                } else {
                    0.0
                }
            });
            let size = 10f64.powf(-5.0 + 3.0 * lcg(&mut s));
            let d: Q = std::array::from_fn(|i| {
                if i < 7 {
                    (lcg(&mut s) - 0.5) * size
                } else {
                    0.0
                }
            });
            let moved: f64 = d.iter().map(|v| v.abs()).sum();
            let (p0, j) = FR3.pose_and_jacobian(&q, &tool);
            let q1: Q = std::array::from_fn(|i| q[i] + d[i]);
            let (p1, _) = FR3.pose_and_jacobian(&q1, &tool);
            let jd: [f64; 6] = std::array::from_fn(|r| (0..7).map(|k| j[r][k] * d[k]).sum());
            let pos: f64 = norm3(&std::array::from_fn::<f64, 3, _>(|i| {
                p1.p[i] - p0.p[i] - jd[i]
            }));
            let w = rotation_error(&p1.r, &p0.r);
            let rot = norm3(&std::array::from_fn::<f64, 3, _>(|i| w[i] - jd[3 + i]));
            let second = moved * moved;
            worst.0 = worst.0.max(pos / (reach * second));
            worst.1 = worst.1.max(rot / (0.5 * second));
        }
        // The bounds derived above (0.75 and 0.5 of the ones the certificate uses, plus
        // third-order terms): well inside the certificate's.
        assert!(worst.0 < 0.75 && worst.1 < 0.55, "{worst:?}");
    }

    #[test]
    fn certified_solves_are_within_the_tolerance() {
        let tool = Raw::from_iso(&GougeFixture::default().f_t_ee());
        let tol = Tolerance {
            pos: 1e-7,
            rot: 1e-6,
        };
        let mut s = 11u64;
        let q0: Q = [0.1, 0.2, -0.1, -2.2, 0.05, 2.0, 0.3];
        for _ in 0..2_000 {
            let size = 10f64.powf(-6.0 + 3.0 * lcg(&mut s));
            let target_q: Q = std::array::from_fn(|i| q0[i] + (lcg(&mut s) - 0.5) * 0.5);
            let near: Q = std::array::from_fn(|i| target_q[i] + (lcg(&mut s) - 0.5) * size);
            let (target, _) = FR3.pose_and_jacobian(&target_q, &tool);
            let q = FR3
                .solve_near_within(
                    &target,
                    &tool,
                    &near,
                    &near,
                    tol,
                    &mut crate::robot::trig::Trig::fresh(),
                )
                .expect("close by");
            let (back, _) = FR3.pose_and_jacobian(&q, &tool);
            let e = crate::robot::ik::pose_error(&target, &back);
            assert!(norm3(&e[0..3]) < tol.pos && norm3(&e[3..6]) < tol.rot);
        }
    }
}
