//! The study's quaternion logarithm and exponential, and sign continuity along a
//! trajectory.
//!
//! For a unit quaternion `q = s + v`, first flipped into the hemisphere `s >= 0`:
//! `log q = v / |v| * arccos(s)`, and `exp r = cos|r| + r / |r| * sin|r|`.
//!
//! **Half angle.** A rotation by angle `theta` about the unit axis `u` is the quaternion
//! `cos(theta/2) + u sin(theta/2)`, so this `log` returns `u * theta / 2`: half the usual
//! rotation vector (`UnitQuaternion::scaled_axis`). That is harmless because `exp` is its
//! exact inverse, and it is what the study's state vectors (and so our libraries) hold.
//!
//! `arccos(s)` is computed as `atan2(|v|, s)`, equal for unit quaternions and accurate near
//! `|v| = 0` and `s = 0`; as `|v| → 0` the factor `arccos(s) / |v| → 1`, so `log` tends to `v`
//! and `exp` to `1 + r` (then normalised), with no division by zero.
//!
//! **Hemisphere.** `q` and `-q` are the same rotation. Flipping each sample into `s >= 0`
//! (the study's rule) makes `log` jump by a half-turn wherever a trajectory crosses
//! `s = 0` (rotations near 180 degrees, which a downward-pointing tool can be). For
//! trajectories, [`log_continuous`] instead keeps every sample in the hemisphere of a
//! reference rotation and of its predecessor; this equals the study's rule whenever the
//! reference has `s >= 0` and the data stay within 90 degrees (on the sphere) of it, and
//! stays continuous when they cross `s = 0`. `log` on the far side (`s < 0`) is the same
//! formula, with `|log q|` up to `pi`.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// Below this norm of the vector part, `log` and `exp` use their first-order forms.
const TINY: f64 = 1e-12;

/// The study's quaternion logarithm: `q` flipped into `s >= 0`, then `v / |v| * arccos(s)`.
pub fn log(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let q = q.quaternion();
    if q.w < 0.0 {
        log_raw(&(-*q))
    } else {
        log_raw(q)
    }
}

/// The logarithm without any flip: `v / |v| * arccos(s)` for the given sign of `q`
/// (`|result| <= pi`).
pub fn log_raw(q: &Quaternion<f64>) -> Vector3<f64> {
    let v = q.imag();
    let n = v.norm();
    if n < TINY {
        return v;
    }
    v * (n.atan2(q.w) / n)
}

/// The study's quaternion exponential `cos|r| + r / |r| * sin|r|`.
pub fn exp(r: &Vector3<f64>) -> UnitQuaternion<f64> {
    let a = r.norm();
    if a < TINY {
        return UnitQuaternion::from_quaternion(Quaternion::new(1.0, r.x, r.y, r.z));
    }
    let s = a.sin() / a;
    UnitQuaternion::new_unchecked(Quaternion::new(a.cos(), r.x * s, r.y * s, r.z * s))
}

/// `q` or `-q`, whichever lies in the hemisphere of `reference` (non-negative dot product).
pub fn same_hemisphere(q: &UnitQuaternion<f64>, reference: &Quaternion<f64>) -> Quaternion<f64> {
    let q = *q.quaternion();
    if q.dot(reference) < 0.0 {
        -q
    } else {
        q
    }
}

/// The logarithms of a trajectory of rotations with sign continuity: the first sample is
/// put in the hemisphere of `reference` (flipped into `s >= 0` first), every further
/// sample in the hemisphere of its predecessor, then [`log_raw`] is applied.
pub fn log_continuous(
    qs: &[UnitQuaternion<f64>],
    reference: &UnitQuaternion<f64>,
) -> Vec<Vector3<f64>> {
    let mut r = *reference.quaternion();
    if r.w < 0.0 {
        r = -r;
    }
    let mut out = Vec::with_capacity(qs.len());
    let mut prev = r;
    for q in qs {
        let q = same_hemisphere(q, &prev);
        out.push(log_raw(&q));
        prev = q;
    }
    out
}

/// A sign-consistent mean rotation: every quaternion put in the hemisphere of the first,
/// summed and normalised, then flipped into `s >= 0`. Identity for an empty slice.
pub fn mean_rotation(qs: &[UnitQuaternion<f64>]) -> UnitQuaternion<f64> {
    let Some(first) = qs.first() else {
        return UnitQuaternion::identity();
    };
    let f = *first.quaternion();
    let mut sum = Quaternion::new(0.0, 0.0, 0.0, 0.0);
    for q in qs {
        sum += same_hemisphere(q, &f);
    }
    if sum.w < 0.0 {
        sum = -sum;
    }
    UnitQuaternion::from_quaternion(sum)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> bool {
        a.angle_to(b) < 1e-12
    }

    #[test]
    fn round_trip_and_half_angle() {
        for (axis, angle) in [
            (Vector3::x(), 0.3),
            (Vector3::new(1.0, -2.0, 0.5), 2.9),
            (Vector3::z(), 3.1),
            (Vector3::y(), 1e-14),
        ] {
            let q = UnitQuaternion::from_scaled_axis(axis.normalize() * angle);
            let r = log(&q);
            assert!((r.norm() - angle / 2.0).abs() < 1e-12, "half angle");
            assert!(close(&exp(&r), &q));
            // the negated quaternion gives the same log (flipped into s >= 0)
            let neg = UnitQuaternion::new_unchecked(-*q.quaternion());
            assert!((log(&neg) - r).norm() < 1e-12);
        }
        assert_eq!(log(&UnitQuaternion::identity()), Vector3::zeros());
        assert_eq!(exp(&Vector3::zeros()), UnitQuaternion::identity());
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(128))]
        #[test]
        fn exp_inverts_log_for_any_rotation(
            w in -1.0f64..1.0, x in -1.0f64..1.0, y in -1.0f64..1.0, z in -1.0f64..1.0,
        ) {
            let q = Quaternion::new(w, x, y, z);
            proptest::prop_assume!(q.norm() > 1e-3);
            let q = UnitQuaternion::from_quaternion(q);
            let r = log(&q);
            proptest::prop_assert!(r.norm() <= std::f64::consts::FRAC_PI_2 + 1e-12);
            proptest::prop_assert!(exp(&r).angle_to(&q) < 1e-9);
            // the unflipped log of the far hemisphere inverts too
            let far = log_raw(&-*q.quaternion());
            proptest::prop_assert!(exp(&far).angle_to(&q) < 1e-9);
        }
    }

    #[test]
    fn continuity_across_s_zero() {
        // rotation about x sweeping through 180 degrees: the study's rule jumps there
        let qs: Vec<_> = (0..=40)
            .map(|i| UnitQuaternion::from_scaled_axis(Vector3::x() * (2.8 + 0.02 * i as f64)))
            .collect();
        let flipped: Vec<_> = qs.iter().map(log).collect();
        let big_jump = flipped.windows(2).any(|w| (w[1] - w[0]).norm() > 1.0);
        assert!(big_jump, "the per-sample flip jumps at s = 0");
        let cont = log_continuous(&qs, &qs[0]);
        for w in cont.windows(2) {
            assert!((w[1] - w[0]).norm() < 0.011 + 1e-12);
        }
        for (r, q) in cont.iter().zip(&qs) {
            assert!(close(&exp(r), q));
        }
        // starting in s >= 0, the continuous log equals the study's until s crosses zero
        assert!((cont[0] - flipped[0]).norm() < 1e-12);
    }
}
