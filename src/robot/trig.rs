//! The sines and cosines of a posture's joint angles, carried from one solve to the next
//! along a densely sampled path: the output samples' continuation solves are most of a
//! compile's forward kinematics, and their `sin_cos` calls were a tenth of its work.
//!
//! A posture within [`NEAR`] rad of the last one on every joint gets its values by the
//! angle-sum formulas, `sin(a + d) = sin a cos d + cos a sin d`, with `sin d` and
//! `cos d` from their Taylor series (at `|d| <= 0.01` the first omitted terms are below
//! 10^-23, far under the rounding of the sum); farther, and every [`REFRESH`] updates so
//! that rounding cannot build up, they are computed afresh. The values differ from
//! `sin_cos` by a few units in the last place, which moves a solve's result by as
//! little: far inside its tolerance.

// Index loops read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

use super::arm::{MAX_DOF, Q};

/// Largest joint change (rad) the values are carried across.
pub const NEAR: f64 = 0.01;
/// Updates after which the values are computed afresh.
pub const REFRESH: u32 = 1024;

/// `sin d` and `cos d` for `|d| <= NEAR` by their Taylor series.
#[inline(always)]
fn small_sin_cos(d: f64) -> (f64, f64) {
    let d2 = d * d;
    let s = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0)));
    let c = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0)));
    (s, c)
}

/// The sines and cosines of the first `dof` angles of posture `q`, or none yet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trig {
    q: Q,
    sc: [(f64, f64); MAX_DOF],
    dof: usize,
    age: u32,
    carry: bool,
}

impl Trig {
    /// Values that are carried from posture to posture (a tracker's).
    pub fn carried() -> Self {
        Trig {
            q: [0.0; MAX_DOF],
            sc: [(0.0, 1.0); MAX_DOF],
            dof: 0,
            age: REFRESH,
            carry: true,
        }
    }

    /// Values that are always computed afresh (what a single solve uses): the same
    /// results as `sin_cos` bit for bit.
    pub fn fresh() -> Self {
        Trig {
            carry: false,
            ..Trig::carried()
        }
    }

    /// The sines and cosines of the first `DOF` angles of `q` (`DOF <= MAX_DOF`),
    /// remembered for the next call.
    #[inline]
    pub fn of<const DOF: usize>(&mut self, q: &Q) -> [(f64, f64); DOF] {
        let near = self.carry
            && self.dof == DOF
            && self.age < REFRESH
            && (0..DOF).all(|i| (q[i] - self.q[i]).abs() <= NEAR);
        if near {
            for i in 0..DOF {
                let (sd, cd) = small_sin_cos(q[i] - self.q[i]);
                let (s, c) = self.sc[i];
                self.sc[i] = (s * cd + c * sd, c * cd - s * sd);
            }
            self.age += 1;
        } else {
            for i in 0..DOF {
                self.sc[i] = q[i].sin_cos();
            }
            self.age = 0;
            self.dof = DOF;
        }
        self.q = *q;
        std::array::from_fn(|i| self.sc[i])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn carried_values_stay_within_a_few_ulps_along_a_long_path() {
        let mut trig = Trig::carried();
        let mut worst = 0.0f64;
        for k in 0..20_000 {
            let t = k as f64 * 0.001;
            let q: Q = std::array::from_fn(|i| (i as f64 + 1.0) * (t * 0.7 + i as f64).sin());
            let got = trig.of::<7>(&q);
            for i in 0..7 {
                let (s, c) = q[i].sin_cos();
                worst = worst.max((got[i].0 - s).abs()).max((got[i].1 - c).abs());
            }
        }
        assert!(worst < 1e-14, "{worst:e}");
    }

    #[test]
    fn fresh_values_are_sin_cos_exactly() {
        let mut trig = Trig::fresh();
        for k in 0..100 {
            let q: Q = std::array::from_fn(|i| 0.001 * k as f64 + i as f64);
            let got = trig.of::<7>(&q);
            for i in 0..7 {
                assert_eq!(got[i], q[i].sin_cos());
            }
        }
    }

    #[test]
    fn far_moves_are_computed_afresh() {
        let mut trig = Trig::carried();
        let a: Q = [0.1; MAX_DOF];
        trig.of::<7>(&a);
        let b: Q = [0.5; MAX_DOF];
        assert_eq!(trig.of::<7>(&b)[3], 0.5f64.sin_cos());
    }
}
