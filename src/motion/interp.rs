//! Interpolation of a cut's own path between its samples.
//!
//! Position: piecewise cubic Hermite, with each sample's tangent the derivative of the
//! parabola through it and its neighbours (one-sided at the ends), so the path passes
//! through every sample and its velocity is continuous. Orientation: SLERP between
//! consecutive samples (shortest arc), so the body angular velocity is constant on each
//! interval. The derivatives at the two ends are what travel moves match.

use super::quintic::End;
use super::{rotation_vector, slerp, CutPath, Pose};
use nalgebra::{UnitQuaternion, Vector3};

/// A cut path ready to evaluate at any time of its own clock.
#[derive(Debug, Clone)]
pub struct CutInterp<'a> {
    path: &'a CutPath,
    tangents: Vec<Vector3<f64>>,
}

impl<'a> CutInterp<'a> {
    /// Precomputes the tangents of a validated path.
    pub fn new(path: &'a CutPath) -> Self {
        let t = &path.times;
        let p: Vec<Vector3<f64>> = path.poses.iter().map(|q| q.position).collect();
        let n = p.len();
        let mut tangents = Vec::with_capacity(n);
        for k in 0..n {
            let m = if n == 2 {
                (p[1] - p[0]) / (t[1] - t[0])
            } else if k == 0 {
                parabola_slope(t[0], t[1], t[2], &p[0], &p[1], &p[2], t[0])
            } else if k == n - 1 {
                parabola_slope(
                    t[n - 3],
                    t[n - 2],
                    t[n - 1],
                    &p[n - 3],
                    &p[n - 2],
                    &p[n - 1],
                    t[n - 1],
                )
            } else {
                parabola_slope(t[k - 1], t[k], t[k + 1], &p[k - 1], &p[k], &p[k + 1], t[k])
            };
            tangents.push(m);
        }
        CutInterp { path, tangents }
    }

    /// The interval `k` with `times[k] <= t <= times[k + 1]`.
    fn interval(&self, t: f64) -> usize {
        let times = &self.path.times;
        let k = times.partition_point(|&x| x <= t);
        k.saturating_sub(1).min(times.len() - 2)
    }

    /// The pose at time `t` of the cut's own clock (clamped to the path).
    pub fn pose(&self, t: f64) -> Pose {
        let k = self.interval(t);
        let (t0, t1) = (self.path.times[k], self.path.times[k + 1]);
        let h = t1 - t0;
        let s = ((t - t0) / h).clamp(0.0, 1.0);
        let (a, b) = (&self.path.poses[k], &self.path.poses[k + 1]);
        let (s2, s3) = (s * s, s * s * s);
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        let position = a.position * h00
            + self.tangents[k] * (h10 * h)
            + b.position * h01
            + self.tangents[k + 1] * (h11 * h);
        Pose::new(position, slerp(&a.orientation, &b.orientation, s))
    }

    /// Second derivative of the Hermite interval `k` at its start (`at_end = false`) or end.
    fn accel(&self, k: usize, at_end: bool) -> Vector3<f64> {
        let h = self.path.times[k + 1] - self.path.times[k];
        let (p0, p1) = (self.path.poses[k].position, self.path.poses[k + 1].position);
        let (m0, m1) = (self.tangents[k], self.tangents[k + 1]);
        if at_end {
            (p0 * 6.0 + m0 * (2.0 * h) - p1 * 6.0 + m1 * (4.0 * h)) / (h * h)
        } else {
            (p0 * -6.0 - m0 * (4.0 * h) + p1 * 6.0 - m1 * (2.0 * h)) / (h * h)
        }
    }

    /// Body-frame angular velocity on interval `k` (constant under SLERP, rad/s).
    fn body_rate(&self, k: usize) -> Vector3<f64> {
        let h = self.path.times[k + 1] - self.path.times[k];
        let (a, b) = (
            &self.path.poses[k].orientation,
            &self.path.poses[k + 1].orientation,
        );
        rotation_vector(&(a.inverse() * b)) / h
    }

    /// Position, velocity and acceleration at the start of the path.
    pub fn start(&self) -> End {
        End {
            p: self.path.poses[0].position,
            v: self.tangents[0],
            a: self.accel(0, false),
        }
    }

    /// Position, velocity and acceleration at the end of the path.
    pub fn end(&self) -> End {
        let n = self.path.poses.len();
        End {
            p: self.path.poses[n - 1].position,
            v: self.tangents[n - 1],
            a: self.accel(n - 2, true),
        }
    }

    /// Orientation and body angular velocity at the start.
    pub fn start_rotation(&self) -> (UnitQuaternion<f64>, Vector3<f64>) {
        (self.path.poses[0].orientation, self.body_rate(0))
    }

    /// Orientation and body angular velocity at the end.
    pub fn end_rotation(&self) -> (UnitQuaternion<f64>, Vector3<f64>) {
        let n = self.path.poses.len();
        (self.path.poses[n - 1].orientation, self.body_rate(n - 2))
    }
}

/// Slope at `t` of the parabola through three timed points.
fn parabola_slope(
    t0: f64,
    t1: f64,
    t2: f64,
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    p2: &Vector3<f64>,
    t: f64,
) -> Vector3<f64> {
    // Derivative of the Lagrange interpolant.
    let l0 = (2.0 * t - t1 - t2) / ((t0 - t1) * (t0 - t2));
    let l1 = (2.0 * t - t0 - t2) / ((t1 - t0) * (t1 - t2));
    let l2 = (2.0 * t - t0 - t1) / ((t2 - t0) * (t2 - t1));
    p0 * l0 + p1 * l1 + p2 * l2
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(f: impl Fn(f64) -> Vector3<f64>, times: &[f64]) -> CutPath {
        CutPath {
            index: 0,
            times: times.to_vec(),
            poses: times
                .iter()
                .map(|&t| Pose::new(f(t), UnitQuaternion::from_euler_angles(0.0, t, 0.0)))
                .collect(),
            cut_start: 0.0,
            cut_end: *times.last().unwrap(),
        }
    }

    #[test]
    fn reproduces_quadratics_exactly() {
        let f = |t: f64| Vector3::new(1.0 + 2.0 * t - 3.0 * t * t, t * t, -t);
        let p = path(f, &[0.0, 0.1, 0.25, 0.3, 0.5]);
        let c = CutInterp::new(&p);
        for i in 0..=50 {
            let t = 0.01 * f64::from(i);
            assert!((c.pose(t).position - f(t)).norm() < 1e-12, "t={t}");
        }
        assert!((c.start().v - Vector3::new(2.0, 0.0, -1.0)).norm() < 1e-12);
        assert!((c.end().v - Vector3::new(2.0 - 3.0, 1.0, -1.0)).norm() < 1e-12);
        assert!((c.end().a - Vector3::new(-6.0, 2.0, 0.0)).norm() < 1e-9);
        assert!((c.start().a - Vector3::new(-6.0, 2.0, 0.0)).norm() < 1e-9);
        // Orientation turns at 1 rad/s about y.
        let (_, w) = c.end_rotation();
        assert!((w - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-9);
    }
}
