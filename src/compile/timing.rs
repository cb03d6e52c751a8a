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
