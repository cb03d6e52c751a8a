//! How many decimals a file's samples are written with: enough that rounding adds no
//! more than 1% of a limit to any finite-difference rate at the file's period.
//!
//! A number rounded to `d` decimals is off by at most `Δ/2`, `Δ = 10^-d`. The `k`-th
//! difference of a sequence (`k` = 1, 2, 3 for velocity, acceleration, jerk; its
//! coefficients are a row of Pascal's triangle, summing to `2^k` in magnitude) then
//! carries at most `2^k Δ/2 = 2^(k-1) Δ` of rounding, `/ T^k` as a rate. A Cartesian
//! position rounds three coordinates, so the norm carries at most `√3` times that. A
//! quaternion whose four components are each off by `δ/2` is off by at most `δ` in norm,
//! which turns the rotation by at most `2δ`, so the angular rates carry at most `2^k · 2δ
//! / T^k`. Each count of decimals is the least that keeps all three rates of its quantity
//! under [`NOISE_SHARE`] of the limits ([`crate::motion::rates::FR3_LINEAR`],
//! [`crate::motion::rates::FR3_ANGULAR`], the arm's joint limits), and never fewer than
//! the 100 Hz defaults ([`super::DECIMALS_POSITION`] and the others), so 100 Hz files
//! keep their bytes. At 1 kHz the jerk decides: 9 decimals for positions (1 nm, at most
//! 7 m/s³ of noise against 4,500), quaternions and joints. `docs/formats.md` states the
//! rule.

use super::{DECIMALS_JOINT, DECIMALS_LINEAR, DECIMALS_POSITION, DECIMALS_QUAT};
use crate::motion::rates::{Limits, FR3_ANGULAR, FR3_LINEAR};
use crate::robot::arm::JointLimits;

/// The largest share of a limit that rounding may add to a rate.
pub const NOISE_SHARE: f64 = 0.01;

/// Most decimals written (beyond this the `f64` samples hold no more digits).
pub const MAX_DECIMALS: u32 = 15;

/// The decimals of each kind of sample number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Decimals {
    /// Of times (s).
    pub time: u32,
    /// Of positions (m).
    pub position: u32,
    /// Of quaternion components.
    pub quaternion: u32,
    /// Of joint angles (rad).
    pub joint: u32,
}

impl Default for Decimals {
    /// The 100 Hz decimals: 6 for times and positions, 9 for quaternions and joints.
    fn default() -> Self {
        Decimals {
            time: DECIMALS_LINEAR,
            position: DECIMALS_POSITION,
            quaternion: DECIMALS_QUAT,
            joint: DECIMALS_JOINT,
        }
    }
}

/// The least decimals `d` with `10^-d <= quantum`, at least `least`.
fn decimals_for(quantum: f64, least: u32) -> u32 {
    if !(quantum.is_finite() && quantum > 0.0) {
        return if quantum.is_infinite() {
            least
        } else {
            MAX_DECIMALS
        };
    }
    // The smallest d with 10^-d <= quantum, guarding against log10's last-bit errors.
    let mut d = (-quantum.log10()).ceil().max(0.0) as u32;
    while d > 0 && 10f64.powi(-(d as i32 - 1)) <= quantum {
        d -= 1;
    }
    d.clamp(least, MAX_DECIMALS.max(least))
}

/// The largest rounding quantum whose noise keeps every rate of `limits` under
/// [`NOISE_SHARE`] at `period`, when the `k`-th difference carries `gain · 2^k · Δ / T^k`.
fn quantum(limits: &Limits, period: f64, gain: f64) -> f64 {
    (1..=3)
        .map(|k| {
            NOISE_SHARE * limits.of_order(k) * period.powi(k as i32) / (gain * 2f64.powi(k as i32))
        })
        .fold(f64::INFINITY, f64::min)
}

impl Decimals {
    /// The decimals for samples at `period` (s), with joints for an arm with `joints`
    /// limits on its first `dof` joints (`dof` 0: no joint columns).
    pub fn for_period(period: f64, joints: &JointLimits, dof: usize) -> Decimals {
        let least = Decimals::default();
        // Positions: three coordinates each off by Δ/2: the k-th difference of the norm
        // carries at most √3 · 2^k · Δ/2.
        let position = quantum(&FR3_LINEAR, period, 3f64.sqrt() / 2.0);
        // Quaternions: the rotation is off by at most 2δ.
        let quaternion = quantum(&FR3_ANGULAR, period, 2.0);
        let joint = (0..dof)
            .map(|k| quantum(&crate::motion::rates::joint_limits(joints, k), period, 0.5))
            .fold(f64::INFINITY, f64::min);
        Decimals {
            // Times resolve the period to a thousandth.
            time: decimals_for(period * 1e-3, least.time),
            position: decimals_for(position, least.position),
            quaternion: decimals_for(quaternion, least.quaternion),
            joint: decimals_for(joint, least.joint),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::franka::FR3_LIMITS;

    #[test]
    fn hundred_hertz_keeps_the_old_decimals() {
        assert_eq!(
            Decimals::for_period(0.01, &FR3_LIMITS, 7),
            Decimals::default()
        );
        assert_eq!(
            Decimals::for_period(0.1, &FR3_LIMITS, 0),
            Decimals::default()
        );
    }

    #[test]
    fn a_kilohertz_file_gets_nanometres() {
        let d = Decimals::for_period(0.001, &FR3_LIMITS, 7);
        assert_eq!(
            d,
            Decimals {
                time: 6,
                position: 9,
                quaternion: 9,
                joint: 9
            }
        );
        // 250 Hz: 0.1 µm.
        let d = Decimals::for_period(0.004, &FR3_LIMITS, 7);
        assert_eq!((d.time, d.position, d.quaternion, d.joint), (6, 7, 9, 9));
        // 2 kHz: one more decimal for positions and quaternions, and finer times.
        let d = Decimals::for_period(0.0005, &FR3_LIMITS, 7);
        assert_eq!((d.time, d.position, d.quaternion, d.joint), (7, 10, 10, 9));
    }

    #[test]
    fn the_rounding_noise_stays_under_the_share() {
        // The worst rounding pattern of the third difference, +Δ/2 -Δ/2 +Δ/2 -Δ/2 on
        // every coordinate, against 1% of the jerk limit.
        for period in [0.01, 0.004, 0.002, 0.001, 0.0005] {
            let d = Decimals::for_period(period, &FR3_LIMITS, 7);
            let dp = 10f64.powi(-(d.position as i32));
            let jerk = 3f64.sqrt() * 8.0 * dp / 2.0 / period.powi(3);
            assert!(jerk <= NOISE_SHARE * FR3_LINEAR.jerk, "{period}: {jerk}");
            let acc = 3f64.sqrt() * 4.0 * dp / 2.0 / period.powi(2);
            assert!(acc <= NOISE_SHARE * FR3_LINEAR.accel, "{period}: {acc}");
            let dq = 10f64.powi(-(d.quaternion as i32));
            assert!(16.0 * dq / period.powi(3) <= NOISE_SHARE * FR3_ANGULAR.jerk);
            let dj = 10f64.powi(-(d.joint as i32));
            assert!(4.0 * dj / period.powi(3) <= NOISE_SHARE * FR3_LIMITS.qddd_max[0]);
        }
    }

    #[test]
    fn decimals_for_is_the_least_that_resolves_the_quantum() {
        assert_eq!(decimals_for(1e-6, 0), 6);
        assert_eq!(decimals_for(6.5e-9, 0), 9);
        assert_eq!(decimals_for(1.0, 0), 0);
        assert_eq!(decimals_for(0.5, 3), 3);
        assert_eq!(decimals_for(1e-30, 0), MAX_DECIMALS);
        assert_eq!(decimals_for(f64::INFINITY, 4), 4);
        assert_eq!(decimals_for(f64::NAN, 4), MAX_DECIMALS);
    }
}
