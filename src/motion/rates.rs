//! Finite-difference rates of sampled motion: how fast, how hard and how jerky the
//! samples of a file are, the way a controller that plays them one per cycle sees them.
//!
//! Over samples `n` at period `T`: the velocity `v_n = (p_{n+1} - p_n) / T`, the
//! acceleration `a_n = (v_{n+1} - v_n) / T` and the jerk `j_n = (a_{n+1} - a_n) / T`,
//! of the TCP position (m/s, m/s², m/s³), of its orientation (the angular velocity
//! `ω_n = log(q_{n+1} q_n⁻¹) / T` in the robot base frame, rad/s, rad/s², rad/s³; the
//! quaternions are normalised first, and either sign of a quaternion gives the same
//! rotation) and of each joint (rad/s, rad/s², rad/s³). These are the rates libfranka
//! checks a 1 kHz command stream against; [`FR3_LINEAR`] and [`FR3_ANGULAR`] are the
//! FR3's Cartesian limits, [`crate::robot::franka::FR3_LIMITS`] its joint limits. The
//! streaming test and `docs/formats.md` use this on files read back.

use super::{rotation_vector, Sample};
use crate::robot::arm::JointLimits;
use nalgebra::Vector3;

/// Limits of one kind of motion: speed, acceleration and jerk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Largest speed (per s).
    pub speed: f64,
    /// Largest acceleration (per s²).
    pub accel: f64,
    /// Largest jerk (per s³).
    pub jerk: f64,
}

impl Limits {
    /// The limit of the `order`-th difference (1 speed, 2 acceleration, 3 jerk).
    pub fn of_order(&self, order: usize) -> f64 {
        match order {
            1 => self.speed,
            2 => self.accel,
            _ => self.jerk,
        }
    }
}

/// The FR3's translational Cartesian limits (Franka's FCI documentation, "Limits for
/// Franka Research 3": 3.0 m/s, 9.0 m/s², 4,500 m/s³).
pub const FR3_LINEAR: Limits = Limits {
    speed: crate::eval::settings::FR3_MAX_SPEED,
    accel: crate::eval::settings::FR3_MAX_ACCEL,
    jerk: 4500.0,
};

/// The FR3's rotational Cartesian limits (same page: 2.5 rad/s, 17 rad/s², 8,500 rad/s³).
pub const FR3_ANGULAR: Limits = Limits {
    speed: crate::eval::settings::FR3_MAX_ANGULAR_SPEED,
    accel: crate::eval::settings::FR3_MAX_ANGULAR_ACCEL,
    jerk: 8500.0,
};

/// The largest value of one rate and where it is.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Peak {
    /// The largest magnitude (norm for the Cartesian rates).
    pub value: f64,
    /// The first sample of the difference that has it.
    pub sample: usize,
    /// The time of the difference: the middle of the samples it spans (s).
    pub t: f64,
}

impl Peak {
    fn take(&mut self, value: f64, sample: usize, t: f64) {
        // NaN counts as the worst value.
        if value > self.value || (value.is_nan() && !self.value.is_nan()) {
            *self = Peak { value, sample, t };
        }
    }
}

/// The peaks of velocity, acceleration and jerk of one quantity.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Rates {
    /// Peak speed.
    pub speed: Peak,
    /// Peak acceleration.
    pub accel: Peak,
    /// Peak jerk.
    pub jerk: Peak,
}

impl Rates {
    /// The peak of the `order`-th difference (1 speed, 2 acceleration, 3 jerk).
    pub fn of_order(&self, order: usize) -> &Peak {
        match order {
            1 => &self.speed,
            2 => &self.accel,
            _ => &self.jerk,
        }
    }

    /// The largest ratio of a peak to its limit, and the order (1, 2, 3) that has it.
    pub fn worst_ratio(&self, limits: &Limits) -> (f64, usize) {
        (1..=3)
            .map(|o| (self.of_order(o).value / limits.of_order(o), o))
            .fold(
                (0.0, 1),
                |a, b| if b.0 > a.0 || b.0.is_nan() { b } else { a },
            )
    }

    /// The peaks of a sequence of vectors sampled at `period`, the first at `t0`, given
    /// as their first differences `d_n = x_{n+1} - x_n`.
    fn of_steps<const N: usize>(steps: &[[f64; N]], period: f64, t0: f64) -> Rates {
        let mut r = Rates::default();
        let norm = |v: &[f64; N]| v.iter().map(|c| c * c).sum::<f64>().sqrt();
        let diff =
            |a: &[f64; N], b: &[f64; N]| -> [f64; N] { std::array::from_fn(|k| b[k] - a[k]) };
        let (t1, t2, t3) = (period, period * period, period * period * period);
        for (n, d) in steps.iter().enumerate() {
            let t = t0 + (n as f64 + 0.5) * period;
            r.speed.take(norm(d) / t1, n, t);
            if let Some(next) = steps.get(n + 1) {
                let a = diff(d, next);
                r.accel.take(norm(&a) / t2, n, t + 0.5 * period);
                if let Some(after) = steps.get(n + 2) {
                    let j = diff(&a, &diff(next, after));
                    r.jerk.take(norm(&j) / t3, n, t + period);
                }
            }
        }
        r
    }
}

/// The Cartesian rates of a TCP pose stream.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PoseRates {
    /// Of the position (m/s, m/s², m/s³).
    pub linear: Rates,
    /// Of the orientation (rad/s, rad/s², rad/s³).
    pub angular: Rates,
}

/// The finite-difference rates of the samples' TCP poses at `period` (s).
pub fn pose_rates(samples: &[Sample], period: f64) -> PoseRates {
    let t0 = samples.first().map_or(0.0, |s| s.t);
    let mut linear = Vec::with_capacity(samples.len());
    let mut angular = Vec::with_capacity(samples.len());
    for w in samples.windows(2) {
        let (a, b) = (&w[0].pose, &w[1].pose);
        linear.push((b.position - a.position).into());
        let qa = nalgebra::UnitQuaternion::new_normalize(*a.orientation.quaternion());
        let qb = nalgebra::UnitQuaternion::new_normalize(*b.orientation.quaternion());
        let r: Vector3<f64> = rotation_vector(&(qb * qa.inverse()));
        angular.push(r.into());
    }
    PoseRates {
        linear: Rates::of_steps::<3>(&linear, period, t0),
        angular: Rates::of_steps::<3>(&angular, period, t0),
    }
}

/// The finite-difference rates of each of the first `dof` joints at `period` (s).
pub fn joint_rates(samples: &[Sample], dof: usize, period: f64) -> Vec<Rates> {
    let t0 = samples.first().map_or(0.0, |s| s.t);
    (0..dof)
        .map(|k| {
            let steps: Vec<[f64; 1]> = samples
                .windows(2)
                .map(|w| [w[1].joints[k] - w[0].joints[k]])
                .collect();
            Rates::of_steps::<1>(&steps, period, t0)
        })
        .collect()
}

/// The `order`-th difference limits of joint `k` (1 velocity, 2 acceleration, 3 jerk).
pub fn joint_limits(limits: &JointLimits, k: usize) -> Limits {
    Limits {
        speed: limits.qd_max[k],
        accel: limits.qdd_max[k],
        jerk: limits.qddd_max[k],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::{Pose, SegmentKind};
    use nalgebra::UnitQuaternion;

    /// `n` samples at `period`, sample `i` at position `(x, 0, 0)` turned `angle` about z,
    /// with joints `(x, angle)`, for `(x, angle) = f(i, t)`.
    fn samples(period: f64, n: usize, f: impl Fn(usize, f64) -> (f64, f64)) -> Vec<Sample> {
        (0..n)
            .map(|i| {
                let t = i as f64 * period;
                let (x, angle) = f(i, t);
                Sample {
                    t,
                    pose: Pose::new(
                        Vector3::new(x, 0.0, 0.0),
                        UnitQuaternion::from_euler_angles(0.0, 0.0, angle),
                    ),
                    kind: SegmentKind::Travel,
                    cut: None,
                    joints: [x, angle, 0.0, 0.0, 0.0, 0.0, 0.0],
                }
            })
            .collect()
    }

    #[test]
    fn a_cubic_has_its_own_rates() {
        // x = t³ / 6 in metres and radians: jerk 1, acceleration t, speed t² / 2.
        let period = 0.001;
        let s = samples(period, 1001, |_, t| (t * t * t / 6.0, -t * t * t / 6.0));
        let r = pose_rates(&s, period);
        for rates in [r.linear, r.angular] {
            assert!((rates.jerk.value - 1.0).abs() < 1e-3, "{rates:?}");
            assert!((rates.accel.value - 1.0).abs() < 2e-3, "{rates:?}");
            assert!((rates.speed.value - 0.5).abs() < 2e-3, "{rates:?}");
            assert_eq!(rates.speed.sample, 999);
        }
        let j = joint_rates(&s, 2, period);
        assert!((j[0].jerk.value - 1.0).abs() < 1e-3);
        assert!((j[1].accel.value - 1.0).abs() < 2e-3);
    }

    #[test]
    fn a_step_in_acceleration_is_a_jerk_of_step_over_period() {
        let period = 0.01;
        // x_n = T² m (m + 1) from m = n - 50 >= 0 on: the second difference is 0 up to
        // sample 49 and 2 T² from sample 50 on, an acceleration step of 2 m/s².
        let s = samples(period, 100, |i, _| {
            let m = i as f64 - 50.0;
            (
                period * period * (m * (m + 1.0)).max(0.0) * f64::from(i >= 50),
                0.0,
            )
        });
        let r = pose_rates(&s, period);
        // 2 m/s² from one difference to the next: 200 m/s³ at 100 Hz.
        assert!((r.linear.jerk.value - 200.0).abs() < 1e-6, "{:?}", r.linear);
        assert!((r.linear.accel.value - 2.0).abs() < 1e-9, "{:?}", r.linear);
        assert_eq!(r.linear.jerk.sample, 48);
        assert!(
            (r.linear.jerk.t - 0.495).abs() < 1e-9,
            "{:?}",
            r.linear.jerk
        );
        assert_eq!(r.angular.speed.value, 0.0);
        let limits = Limits {
            speed: 100.0,
            accel: 100.0,
            jerk: 4500.0,
        };
        let (ratio, order) = r.linear.worst_ratio(&limits);
        assert_eq!(order, 3);
        assert!((ratio - 200.0 / 4500.0).abs() < 1e-9);
        // Against the FR3's limits the speed at the end (0.98 m/s) is the worst.
        assert_eq!(r.linear.worst_ratio(&FR3_LINEAR).1, 1);
    }

    #[test]
    fn either_quaternion_sign_is_the_same_rotation() {
        let period = 0.01;
        let mut s = samples(period, 10, |_, t| (0.0, 0.1 * t));
        for x in s.iter_mut().skip(5) {
            x.pose.orientation = UnitQuaternion::new_unchecked(-x.pose.orientation.into_inner());
        }
        let r = pose_rates(&s, period);
        assert!(
            (r.angular.speed.value - 0.1).abs() < 1e-9,
            "{:?}",
            r.angular
        );
        assert!(r.angular.jerk.value < 1e-6, "{:?}", r.angular);
    }
}
