//! Franka Research 3 kinematics: the published modified (Craig) Denavit–Hartenberg
//! parameters, forward kinematics to the flange, the geometric Jacobian and the
//! conservative joint position limits.
//!
//! Source: Franka's "Robot and interface specifications" (FR3 kinematic table and the
//! conservative joint position limits). Each row `i` maps frame `i-1` to frame `i` as
//! `RotX(alpha) * TransX(a) * RotZ(theta_i) * TransZ(d)`, so joint `i` turns about the
//! z-axis of frame `i`, whose origin lies on that axis. The flange frame is frame 7
//! moved 0.107 m along its z-axis.

// Index loops read like the matrix formulas they implement.
#![allow(clippy::needless_range_loop)]

use super::arm::{jacobian, Axis};
use super::raw::Raw;
use nalgebra::Isometry3;
use std::f64::consts::FRAC_PI_2;

/// Number of joints of the arm.
pub const DOF: usize = 7;

/// A joint configuration (rad).
pub type Joints = [f64; DOF];

/// One row of the modified DH table: `(a, d, alpha)` in metres and radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhRow {
    /// Link length along the previous x-axis (m).
    pub a: f64,
    /// Link offset along the joint's z-axis (m).
    pub d: f64,
    /// Link twist about the previous x-axis (rad).
    pub alpha: f64,
}

/// The FR3's modified DH table, joints 1 to 7.
pub const DH: [DhRow; DOF] = [
    DhRow {
        a: 0.0,
        d: 0.333,
        alpha: 0.0,
    },
    DhRow {
        a: 0.0,
        d: 0.0,
        alpha: -FRAC_PI_2,
    },
    DhRow {
        a: 0.0,
        d: 0.316,
        alpha: FRAC_PI_2,
    },
    DhRow {
        a: 0.0825,
        d: 0.0,
        alpha: FRAC_PI_2,
    },
    DhRow {
        a: -0.0825,
        d: 0.384,
        alpha: -FRAC_PI_2,
    },
    DhRow {
        a: 0.0,
        d: 0.0,
        alpha: FRAC_PI_2,
    },
    DhRow {
        a: 0.088,
        d: 0.0,
        alpha: FRAC_PI_2,
    },
];

/// Distance from frame 7 to the flange along its z-axis (m).
pub const FLANGE_D: f64 = 0.107;

/// Height of the shoulder (joint 2's axis) above the base (m): the first row's `d`.
pub const SHOULDER_Z: f64 = 0.333;

/// Largest distance from the shoulder to the flange over the joint limits (m), rounded
/// up: sampling the kinematics within [`Q_MIN`]..[`Q_MAX`] finds 0.858 m (Franka's data
/// sheet gives a reach of 855 mm). A flange pose farther than this cannot be reached.
pub const FLANGE_REACH: f64 = 0.86;

/// Conservative lower joint position limits of the FR3 (rad).
pub const Q_MIN: Joints = [-2.3093, -1.5133, -2.4937, -2.7478, -2.4800, 0.8521, -2.6895];

/// Conservative upper joint position limits of the FR3 (rad).
pub const Q_MAX: Joints = [2.3093, 1.5133, 2.4937, -0.4461, 2.4800, 4.2094, 2.6895];

/// Franka's published lower joint position limits of the FR3 (rad): the range the arm
/// itself allows ("Limits for Franka Research 3"). The conservative box
/// [`Q_MIN`]..[`Q_MAX`] lies inside it; a program's `robot start` is checked against this.
pub const Q_LIMIT_MIN: Joints = [-2.7437, -1.7837, -2.9007, -3.0421, -2.8065, 0.5445, -3.0159];

/// Franka's published upper joint position limits of the FR3 (rad).
pub const Q_LIMIT_MAX: Joints = [2.7437, 1.7837, 2.9007, -0.1518, 2.8065, 4.5169, 3.0159];

/// Maximum joint velocities of the FR3 (rad/s), Franka's published `q̇_max`.
pub const QD_MAX: Joints = [2.62, 2.62, 2.62, 2.62, 5.26, 4.18, 5.26];

/// Franka's "ready" posture, used as the neutral posture the IK is biased toward.
pub const READY: Joints = [
    0.0,
    -std::f64::consts::FRAC_PI_4,
    0.0,
    -3.0 * std::f64::consts::FRAC_PI_4,
    0.0,
    FRAC_PI_2,
    std::f64::consts::FRAC_PI_4,
];

/// Whether every joint lies within the conservative limits.
pub fn within_limits(q: &Joints) -> bool {
    q.iter()
        .zip(Q_MIN.iter().zip(Q_MAX.iter()))
        .all(|(&v, (&lo, &hi))| v >= lo && v <= hi)
}

/// Each row's twist `alpha` as its sine and cosine, exactly: the FR3's twists are 0 and
/// ±90° (tested against [`DH`]).
const TWIST: [(f64, f64); DOF] = [
    (0.0, 1.0),
    (-1.0, 0.0),
    (1.0, 0.0),
    (1.0, 0.0),
    (-1.0, 0.0),
    (1.0, 0.0),
    (1.0, 0.0),
];

/// [`dh_step_sc`] of the angle `theta` (the tests' entry).
#[cfg(test)]
fn dh_step(t: &Raw, row: &DhRow, twist: (f64, f64), theta: f64) -> Raw {
    dh_step_sc(t, row, twist, theta.sin_cos())
}

/// `t * RotX(alpha) * TransX(a) * RotZ(theta) * TransZ(d)` for one DH row, the twist
/// `alpha` and the joint angle `theta` given by their sines and cosines, by columns
/// (forward kinematics runs millions of times per compile): with `c0, c1, c2` the
/// columns of `t`'s rotation and `u = ca c1 + sa c2`, `v = ca c2 - sa c1`, the new
/// columns are `ct c0 + st u`, `ct u - st c0` and `v`, and the origin moves by
/// `a c0 + d v`.
#[inline(always)]
fn dh_step_sc(t: &Raw, row: &DhRow, (sa, ca): (f64, f64), (st, ct): (f64, f64)) -> Raw {
    let col = |j: usize| [t.r[0][j], t.r[1][j], t.r[2][j]];
    let (c0, c1, c2) = (col(0), col(1), col(2));
    let neg = |c: [f64; 3]| c.map(|x| -x);
    // The FR3's twists are 0 and ±90°: their columns are the old ones, swapped and
    // negated (the same values the products give, without them).
    let (u, v): ([f64; 3], [f64; 3]) = match ((sa, ca), (-sa, ca)) {
        ((0.0, 1.0), _) => (c1, c2),
        ((1.0, 0.0), _) => (c2, neg(c1)),
        (_, (1.0, 0.0)) => (neg(c2), c1),
        _ => (
            std::array::from_fn(|i| ca * c1[i] + sa * c2[i]),
            std::array::from_fn(|i| ca * c2[i] - sa * c1[i]),
        ),
    };
    Raw {
        r: std::array::from_fn(|i| [ct * c0[i] + st * u[i], ct * u[i] - st * c0[i], v[i]]),
        p: std::array::from_fn(|i| t.p[i] + row.a * c0[i] + row.d * v[i]),
    }
}

/// The frames of joints 1..=7 (each joint turns about its frame's z-axis) and the
/// flange, all in the robot base frame.
pub fn frames_raw(q: &Joints) -> ([Raw; DOF], Raw) {
    frames_from_trig(&std::array::from_fn(|i| q[i].sin_cos()))
}

/// [`frames_raw`] from the joint angles' sines and cosines (see
/// [`crate::robot::trig::Trig`]).
pub fn frames_from_trig(sc: &[(f64, f64); DOF]) -> ([Raw; DOF], Raw) {
    let mut out = [Raw::IDENTITY; DOF];
    let mut t = Raw::IDENTITY;
    for (i, row) in DH.iter().enumerate() {
        t = dh_step_sc(&t, row, TWIST[i], sc[i]);
        out[i] = t;
    }
    // The flange sits FLANGE_D along the last frame's z axis.
    let flange = Raw {
        r: t.r,
        p: std::array::from_fn(|i| t.p[i] + t.r[i][2] * FLANGE_D),
    };
    (out, flange)
}

/// Length (m) of the chain from joint 1's origin through the other joints' origins to the
/// flange: no point of the arm up to the flange is farther than this from any joint axis
/// (each axis passes through its joint's origin, which lies on that chain).
pub fn chain_length() -> f64 {
    DH[1..].iter().map(|r| r.a.abs() + r.d.abs()).sum::<f64>() + FLANGE_D
}

/// Length (m) of the chain from joint `j`'s origin (0-based) through the later joints'
/// origins to the flange: no point of the arm that joint `j` moves, up to the flange, is
/// farther than this from its axis. `joint_chain_length(0)` is [`chain_length`].
pub fn joint_chain_length(j: usize) -> f64 {
    DH[(j + 1).min(DOF)..]
        .iter()
        .map(|r| r.a.abs() + r.d.abs())
        .sum::<f64>()
        + FLANGE_D
}

/// Forward kinematics: the flange pose `O_T_F` in the base frame.
pub fn flange_pose(q: &Joints) -> Isometry3<f64> {
    frames_raw(q).1.to_iso()
}

/// Forward kinematics of a frame rigidly attached to the flange: the pose
/// `O_T_F * f_t_ee` (e.g. the tool centre point, `O_T_EE`).
pub fn tool_pose(q: &Joints, f_t_ee: &Isometry3<f64>) -> Isometry3<f64> {
    frames_raw(q).1.mul(&Raw::from_iso(f_t_ee)).to_iso()
}

/// The 6x7 geometric Jacobian, `j[row][joint]`, linear rows first, then angular.
pub type Jacobian = [[f64; DOF]; 6];

/// The tool pose `O_T_F * f_t_ee` and its geometric Jacobian, both in the base frame.
pub fn pose_and_jacobian(q: &Joints, f_t_ee: &Raw) -> (Raw, Jacobian) {
    let (fr, flange) = frames_raw(q);
    let tool = flange.mul(f_t_ee);
    (tool, jacobian_of(&fr, &tool.p))
}

/// The geometric Jacobian at point `p` from the joint frames of [`frames_raw`].
pub fn jacobian_of(frames: &[Raw; DOF], p: &[f64; 3]) -> Jacobian {
    // Joint i turns about the z-axis of frame i, through its origin.
    let axes = frames.map(|f| Axis {
        point: f.p,
        dir: [f.r[0][2], f.r[1][2], f.r[2][2]],
    });
    jacobian(&axes, p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Translation3, UnitQuaternion, Vector3};

    #[test]
    fn the_twists_are_the_dh_tables() {
        for (row, (sa, ca)) in DH.iter().zip(TWIST) {
            let (s, c) = row.alpha.sin_cos();
            assert!((s - sa).abs() < 1e-15 && (c - ca).abs() < 1e-15, "{row:?}");
        }
    }

    #[test]
    fn one_dh_step_is_the_row_transform_composed() {
        // The step against the matrices it stands for, at a few angles and frames.
        let row_matrix = |row: &DhRow, theta: f64| {
            let (sa, ca) = row.alpha.sin_cos();
            let (st, ct) = theta.sin_cos();
            Raw {
                r: [
                    [ct, -st, 0.0],
                    [ca * st, ca * ct, -sa],
                    [sa * st, sa * ct, ca],
                ],
                p: [row.a, -sa * row.d, ca * row.d],
            }
        };
        let mut t = Raw::IDENTITY;
        for (i, row) in DH.iter().enumerate() {
            let theta = 0.3 + 0.7 * i as f64;
            let want = t.mul(&row_matrix(row, theta));
            let got = dh_step(&t, row, TWIST[i], theta);
            for k in 0..3 {
                assert!((want.p[k] - got.p[k]).abs() < 1e-14);
                for j in 0..3 {
                    assert!((want.r[k][j] - got.r[k][j]).abs() < 1e-14);
                }
            }
            t = want;
        }
        // A twist other than the FR3's (the general products).
        let row = DhRow {
            a: 0.05,
            d: 0.2,
            alpha: 0.4,
        };
        let want = t.mul(&row_matrix(&row, 1.1));
        let got = dh_step(&t, &row, row.alpha.sin_cos(), 1.1);
        for k in 0..3 {
            assert!((want.p[k] - got.p[k]).abs() < 1e-14);
            for j in 0..3 {
                assert!((want.r[k][j] - got.r[k][j]).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn the_chain_is_as_long_as_robots_md_says() {
        // docs/robots.md quotes 1.06 m (the cell check's motion bound).
        assert!((chain_length() - 1.06).abs() < 1e-12, "{}", chain_length());
    }

    #[test]
    fn turning_a_joint_moves_no_point_farther_than_its_chain_length_allows() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let points = |q: &Joints| -> Vec<[f64; 3]> {
            let (frames, flange) = frames_raw(q);
            frames.iter().map(|f| f.p).chain([flange.p]).collect()
        };
        let mut worst: f64 = 0.0;
        for _ in 0..2000 {
            let q: Joints = std::array::from_fn(|i| rng.random_range(Q_MIN[i]..Q_MAX[i]));
            let dq: Joints = std::array::from_fn(|_| rng.random_range(-0.3..0.3));
            let q2: Joints = std::array::from_fn(|i| q[i] + dq[i]);
            let bound: f64 = (0..DOF).map(|j| joint_chain_length(j) * dq[j].abs()).sum();
            for (a, b) in points(&q).iter().zip(points(&q2)) {
                let d = (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt();
                assert!(d <= bound + 1e-12, "{d} > {bound} at {q:?} + {dq:?}");
                worst = worst.max(d / bound);
            }
        }
        // The bound is not loose by orders of magnitude.
        assert!(worst > 0.5, "{worst}");
        assert_eq!(joint_chain_length(0), chain_length());
        assert_eq!(joint_chain_length(DOF - 1), FLANGE_D);
    }

    #[test]
    fn zero_pose_flange_is_straight_up() {
        let f = flange_pose(&[0.0; DOF]);
        let p = f.translation.vector;
        // 0.333 + 0.316 + 0.384 - 0.107 = 0.926 m up, 0.088 m forward.
        assert!((p - Vector3::new(0.088, 0.0, 0.926)).norm() < 1e-9, "{p}");
        // The flange points straight down.
        let z = f.rotation * Vector3::z();
        assert!((z - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-9, "{z}");
    }

    #[test]
    fn published_limits_contain_the_conservative_box_and_ready() {
        for i in 0..DOF {
            assert!(
                Q_LIMIT_MIN[i] < Q_MIN[i] && Q_MAX[i] < Q_LIMIT_MAX[i],
                "joint {i}"
            );
        }
        assert!(within_limits(&READY));
    }

    #[test]
    fn ready_pose_with_franka_hand_matches_libfranka() {
        // Franka's hand: F_T_EE = RotZ(-pi/4), 0.1034 m along the flange axis. In the
        // ready posture libfranka reports O_T_EE = diag(1, -1, -1) at (0.3069, 0, 0.4869).
        let hand = Isometry3::from_parts(
            Translation3::new(0.0, 0.0, 0.1034),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -std::f64::consts::FRAC_PI_4),
        );
        let t = tool_pose(&READY, &hand);
        let p = t.translation.vector;
        assert!(
            (p - Vector3::new(0.30689, 0.0, 0.48688)).norm() < 2e-5,
            "{p}"
        );
        let r: Matrix3<f64> = t.rotation.to_rotation_matrix().into_inner();
        let expect = Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0);
        assert!((r - expect).norm() < 1e-9, "{r}");
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let f_t_ee = Isometry3::translation(0.01, 0.02, 0.15);
        let q = [0.3, -0.5, 0.2, -2.0, 0.1, 1.8, 0.4];
        let (t0, j) = pose_and_jacobian(&q, &Raw::from_iso(&f_t_ee));
        let t0 = t0.to_iso();
        let h = 1e-7;
        for i in 0..DOF {
            let mut qh = q;
            qh[i] += h;
            let t1 = tool_pose(&qh, &f_t_ee);
            let dp = (t1.translation.vector - t0.translation.vector) / h;
            let dr = (t1.rotation * t0.rotation.inverse()).scaled_axis() / h;
            for k in 0..3 {
                assert!((dp[k] - j[k][i]).abs() < 1e-5, "lin {i} {k}");
                assert!((dr[k] - j[k + 3][i]).abs() < 1e-5, "ang {i} {k}");
            }
        }
    }

    #[test]
    fn limits_hold_ready_and_reject_outside() {
        assert!(within_limits(&READY));
        let mut q = READY;
        q[3] = -0.2;
        assert!(!within_limits(&q));
    }

    #[test]
    fn flange_reach_bounds_the_kinematics_tightly() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let shoulder = Vector3::new(0.0, 0.0, SHOULDER_Z);
        let reach = |q: &Joints| (flange_pose(q).translation.vector - shoulder).norm();
        let mut best = 0.0_f64;
        for _ in 0..20_000 {
            let q: Joints = std::array::from_fn(|i| rng.random_range(Q_MIN[i]..=Q_MAX[i]));
            best = best.max(reach(&q));
        }
        // The farthest posture the sampling of the doc comment found.
        let far = [-0.6841, 0.4418, 1.7909, -0.4668, -0.0017, 2.6641, 2.3620];
        assert!(within_limits(&far));
        best = best.max(reach(&far));
        assert!(best <= FLANGE_REACH, "reach {best}");
        assert!(best > FLANGE_REACH - 0.005, "the bound is loose: {best}");
    }
}
