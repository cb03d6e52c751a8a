//! Timing of one adapted cut: when the robot passes each phase of the skill.
//!
//! A component's phase runs over approach `[0, z_s]`, cut `[z_s, z_e]` and retract
//! `[z_e, 1]`. Its demonstrations took `T` seconds on average for a cut of mean length
//! `L`; a drawn cut of length `l` keeps the approach and retract durations (`z_s T` and
//! `(1 - z_e) T`, they do not depend on the drawing) and scales the cutting time with the
//! length, `(z_e - z_s) T l / L`, or takes `l / speed` when the cut has a `speed`
//! override. Time is then a monotone C¹ function of phase through the four knots
//! `(0, 0)`, `(z_s, t_s)`, `(z_e, t_e)`, `(1, t_end)`: a piecewise cubic Hermite
//! interpolant with Fritsch–Butland slopes, so that the speed of the path changes
//! smoothly where the cut begins and ends instead of jumping. Time as a function of phase
//! (rather than phase of time) lets the path be evaluated at fixed phases, whose basis
//! rows are the same for every cut.
//!
//! A short cut keeps the skill's turns but gets less time for them: scaled with its
//! length alone, a 12 mm line would turn the tool faster than the arm can. So the cutting
//! time has a floor: while the cutting segment would use more than [`RATE_MARGIN`] of the
//! arm's speed or acceleration limits ([`rate_excess`]), it is stretched (at most a few
//! times; an explicit `speed` override is kept as written and left to the checks).

use crate::drawing::Limits;
use crate::motion::Pose;
use nalgebra::Vector3;

/// A monotone map from phase to time (s).
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseClock {
    knots_z: [f64; 4],
    knots_t: [f64; 4],
    /// `dt/dz` at the knots.
    slopes: [f64; 4],
}

impl PhaseClock {
    /// The clock of a cut with approach, cutting and retract durations (s) and a
    /// component with cut phases `z_s < z_e`.
    pub fn new(approach: f64, cutting: f64, retract: f64, z_s: f64, z_e: f64) -> PhaseClock {
        let t = [
            0.0,
            approach,
            approach + cutting,
            approach + cutting + retract,
        ];
        let z = [0.0, z_s, z_e, 1.0];
        let delta: Vec<f64> = (0..3)
            .map(|i| (t[i + 1] - t[i]) / (z[i + 1] - z[i]))
            .collect();
        let mut m = [delta[0], 0.0, 0.0, delta[2]];
        for i in 1..3 {
            let (a, b) = (delta[i - 1], delta[i]);
            // Weighted harmonic mean (Fritsch–Butland), monotone for positive secants.
            let (h0, h1) = (z[i] - z[i - 1], z[i + 1] - z[i]);
            let (w1, w2) = (2.0 * h1 + h0, h1 + 2.0 * h0);
            m[i] = (w1 + w2) / (w1 / a + w2 / b);
        }
        PhaseClock {
            knots_z: z,
            knots_t: t,
            slopes: m,
        }
    }

    /// Total duration (s).
    pub fn duration(&self) -> f64 {
        self.knots_t[3]
    }

    /// Time where the cutting segment begins (s).
    pub fn cut_start(&self) -> f64 {
        self.knots_t[1]
    }

    /// Time where the cutting segment ends (s).
    pub fn cut_end(&self) -> f64 {
        self.knots_t[2]
    }

    /// The time (s) at phase `z` (clamped to `[0, 1]`).
    pub fn time(&self, z: f64) -> f64 {
        let z = z.clamp(0.0, 1.0);
        let i = if z < self.knots_z[1] {
            0
        } else if z < self.knots_z[2] {
            1
        } else {
            2
        };
        let (z0, z1) = (self.knots_z[i], self.knots_z[i + 1]);
        let h = z1 - z0;
        let s = (z - z0) / h;
        let (t0, t1) = (self.knots_t[i], self.knots_t[i + 1]);
        let (m0, m1) = (self.slopes[i] * h, self.slopes[i + 1] * h);
        let s2 = s * s;
        let s3 = s2 * s;
        (2.0 * s3 - 3.0 * s2 + 1.0) * t0
            + (s3 - 2.0 * s2 + s) * m0
            + (-2.0 * s3 + 3.0 * s2) * t1
            + (s3 - s2) * m1
    }
}

/// Share of the arm's speed and acceleration limits a cut's own timing may use: a cut
/// that would go faster is slowed down (see [`rate_excess`]), leaving the rest as margin
/// for what the knots do not see.
pub const RATE_MARGIN: f64 = 0.8;

/// How far the fastest part of a timed path goes beyond [`RATE_MARGIN`] of the limits,
/// over the knots whose intervals lie in `window` (s): the largest of `v / v_max`,
/// `omega / omega_max`, `sqrt(a / a_max)` and `sqrt(alpha / alpha_max)` divided by the
/// margin, from finite differences between consecutive knots (body angular velocity
/// `2 vec(q_i* q_i+1) / dt`, exact to a fraction of a per cent for the small turns
/// between knots). A uniform slow-down by this factor brings that part within; `<= 1`
/// means it already is.
pub fn rate_excess(times: &[f64], poses: &[Pose], limits: &Limits, window: (f64, f64)) -> f64 {
    let n = times.len().min(poses.len());
    let mut worst: f64 = 0.0;
    let mut prev: Option<(Vector3<f64>, Vector3<f64>, f64)> = None;
    for i in 0..n.saturating_sub(1) {
        let (t0, t1) = (times[i], times[i + 1]);
        let dt = t1 - t0;
        if dt <= 0.0 || t1 < window.0 || t0 > window.1 {
            prev = None;
            continue;
        }
        let (a, b) = (&poses[i], &poses[i + 1]);
        let v = (b.position - a.position) / dt;
        let d = (a.orientation.inverse() * b.orientation).into_inner();
        let sign = if d.w < 0.0 { -2.0 } else { 2.0 };
        let w = d.imag() * (sign / dt);
        worst = worst
            .max(v.norm() / limits.max_speed)
            .max(w.norm() / limits.max_angular_speed);
        if let Some((pv, pw, pdt)) = prev {
            let h = 0.5 * (dt + pdt);
            worst = worst
                .max(((v - pv).norm() / h / limits.max_accel).sqrt())
                .max(((w - pw).norm() / h / limits.max_angular_accel).sqrt());
        }
        prev = Some((v, w, dt));
    }
    worst / RATE_MARGIN
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_through_the_knots_and_is_monotone() {
        let c = PhaseClock::new(2.0, 1.0, 1.5, 0.4, 0.7);
        assert!((c.time(0.0)).abs() < 1e-12);
        assert!((c.time(0.4) - 2.0).abs() < 1e-12);
        assert!((c.time(0.7) - 3.0).abs() < 1e-12);
        assert!((c.time(1.0) - 4.5).abs() < 1e-12);
        let mut last = -1.0;
        for i in 0..=10_000 {
            let t = c.time(i as f64 * 1e-4);
            assert!(t > last, "not strictly increasing at {i}");
            last = t;
        }
    }

    #[test]
    fn rate_excess_scales_with_speed_and_the_square_root_of_acceleration() {
        use nalgebra::UnitQuaternion;
        let limits = Limits {
            max_depth: 0.01,
            max_tilt: 1.0,
            max_side_tilt: 1.0,
            max_speed: 1.0,
            max_accel: 100.0,
            max_angular_speed: 2.0,
            max_angular_accel: 1000.0,
        };
        // Turning at 1.6 rad/s about z, still: exactly the margin of 2 rad/s.
        let times: Vec<f64> = (0..50).map(|i| f64::from(i) * 0.01).collect();
        let poses: Vec<Pose> = times
            .iter()
            .map(|&t| {
                Pose::new(
                    Vector3::zeros(),
                    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 1.6 * t),
                )
            })
            .collect();
        let e = rate_excess(&times, &poses, &limits, (0.0, 1.0));
        assert!((e - 1.0).abs() < 1e-4, "{e}");
        // Twice as fast: twice the excess. Outside the window: nothing.
        let fast: Vec<f64> = times.iter().map(|t| t * 0.5).collect();
        let e2 = rate_excess(&fast, &poses, &limits, (0.0, 1.0));
        assert!((e2 - 2.0).abs() < 1e-3, "{e2}");
        assert_eq!(rate_excess(&times, &poses, &limits, (2.0, 3.0)), 0.0);
        // Speeding up along x at 40 m/s² (limit 100): sqrt(0.4) / 0.8.
        let moving: Vec<Pose> = times
            .iter()
            .map(|&t| {
                Pose::new(
                    Vector3::new(20.0 * t * t, 0.0, 0.0),
                    UnitQuaternion::identity(),
                )
            })
            .collect();
        let slow = Limits {
            max_speed: 1e3,
            ..limits
        };
        let e3 = rate_excess(&times, &moving, &slow, (0.0, 1.0));
        assert!((e3 - 0.4f64.sqrt() / RATE_MARGIN).abs() < 1e-6, "{e3}");
    }

    #[test]
    fn slope_is_continuous_at_the_knots() {
        // A long cut between short approach and retract: very different secants.
        let c = PhaseClock::new(2.0, 14.0, 1.5, 0.3, 0.8);
        for z in [0.3, 0.8] {
            let h = 1e-7;
            let left = (c.time(z) - c.time(z - h)) / h;
            let right = (c.time(z + h) - c.time(z)) / h;
            assert!(
                (left - right).abs() < 1e-4 * left.abs().max(1.0),
                "{left} vs {right} at {z}"
            );
        }
    }
}
