//! Interpolation of a cut's own path between its samples.
//!
//! Position: piecewise cubic Hermite with the tangents of a clamped cubic spline, so the
//! path passes through every sample and its velocity and acceleration are continuous (its
//! jerk, piecewise constant, is what the arm's joints are held to); the end tangents are
//! the slopes of the cubics through the first and last four samples.
//!
//! Orientation: the same Hermite interpolation in one chart of the rotation group. Every
//! sample's orientation is written as `q_ref Exp(r_i)` with `q_ref` the middle sample and
//! `r_i` a rotation vector (axis times angle); the `r_i` are interpolated like positions
//! and mapped back, so the orientation passes through every sample and its angular
//! velocity and acceleration are continuous (SLERP between samples would hold it constant per interval and
//! jump at every sample: an angular acceleration spike the arm would feel). A path that
//! turns further than [`CHART_LIMIT`] from its middle sample, where the chart bends
//! badly, falls back to SLERP. The derivatives at the two ends are what travel moves
//! match; the body angular velocity is `J_r(r) r'` with `J_r` the right Jacobian of the
//! rotation group.

use super::quintic::End;
use super::{rotation_vector, slerp, CutPath, Pose};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use std::sync::Arc;

/// Largest angle (rad) of any sample from the middle sample for which orientations are
/// interpolated in the chart (beyond it, SLERP).
pub const CHART_LIMIT: f64 = 2.5;

/// A cut path ready to evaluate at any time of its own clock.
#[derive(Debug, Clone)]
pub struct CutInterp<'a> {
    path: &'a CutPath,
    /// Shared by the clones a plan makes of it (a slowed copy differs only in `scale`).
    tangents: Arc<[Vector3<f64>]>,
    /// The chart's orientations and their tangents, if the path stays in the chart.
    chart: Option<Arc<Chart>>,
    /// How many times slower than the path's own clock it is followed (1: as adapted).
    scale: f64,
}

/// Orientations as rotation vectors relative to a reference orientation.
#[derive(Debug, Clone)]
struct Chart {
    reference: UnitQuaternion<f64>,
    values: Vec<Vector3<f64>>,
    tangents: Vec<Vector3<f64>>,
}

impl<'a> CutInterp<'a> {
    /// Precomputes the tangents of a validated path.
    pub fn new(path: &'a CutPath) -> Self {
        let p: Vec<Vector3<f64>> = path.poses.iter().map(|q| q.position).collect();
        let tangents = hermite_tangents(&path.times, &p);
        let reference = path.poses[path.poses.len() / 2].orientation;
        let inv = reference.inverse();
        let values: Vec<Vector3<f64>> = path
            .poses
            .iter()
            .map(|q| rotation_vector(&(inv * q.orientation)))
            .collect();
        let chart = values
            .iter()
            .all(|r| r.norm() <= CHART_LIMIT)
            .then(|| Chart {
                reference,
                tangents: hermite_tangents(&path.times, &values),
                values,
            });
        CutInterp {
            path,
            tangents: tangents.into(),
            chart: chart.map(Arc::new),
            scale: 1.0,
        }
    }

    /// The same path followed `factor` times slower (`factor` ≥ 1 in use: a cut slowed
    /// so that the arm's joints can follow it).
    pub fn slowed(&self, factor: f64) -> Self {
        CutInterp {
            scale: self.scale * factor,
            ..self.clone()
        }
    }

    /// How many times slower than the adapted path this one is followed.
    pub fn slowdown(&self) -> f64 {
        self.scale
    }

    /// Duration on this interpolation's clock (s).
    pub fn duration(&self) -> f64 {
        self.path.duration() * self.scale
    }

    /// The cutting segment's start and end on this interpolation's clock (s).
    pub fn cut_times(&self) -> (f64, f64) {
        (
            self.path.cut_start * self.scale,
            self.path.cut_end * self.scale,
        )
    }

    /// The interval `k` with `times[k] <= t <= times[k + 1]`.
    fn interval(&self, t: f64) -> usize {
        let times = &self.path.times;
        let k = times.partition_point(|&x| x <= t);
        k.saturating_sub(1).min(times.len() - 2)
    }

    /// The interval, its phase and Hermite weights at time `t` of the interpolation's
    /// clock (clamped to the path).
    fn locate(&self, t: f64) -> (usize, f64, HermiteWeights) {
        let t = t / self.scale;
        let k = self.interval(t);
        let (t0, t1) = (self.path.times[k], self.path.times[k + 1]);
        let h = t1 - t0;
        let s = ((t - t0) / h).clamp(0.0, 1.0);
        (k, s, HermiteWeights::at(s, h))
    }

    /// The position of interval `k` with weights `w`.
    fn position_in(&self, k: usize, w: &HermiteWeights) -> Vector3<f64> {
        let (a, b) = (&self.path.poses[k], &self.path.poses[k + 1]);
        w.blend(
            &a.position,
            &self.tangents[k],
            &b.position,
            &self.tangents[k + 1],
        )
    }

    /// The position at time `t` of the interpolation's clock: [`CutInterp::pose`]'s,
    /// without the orientation.
    pub fn position(&self, t: f64) -> Vector3<f64> {
        let (k, _, w) = self.locate(t);
        self.position_in(k, &w)
    }

    /// The interval of the path the pose at time `t` of this clock lies in.
    pub fn interval_at(&self, t: f64) -> usize {
        self.interval(t / self.scale)
    }

    /// Number of intervals of the path.
    pub fn intervals(&self) -> usize {
        self.path.times.len() - 1
    }

    /// A lower bound of the height of interval `k`: the lowest of its cubic's Bezier
    /// control points (the curve stays within their convex hull).
    pub fn lowest_z_bound(&self, k: usize) -> f64 {
        let h = self.path.times[k + 1] - self.path.times[k];
        let (a, b) = (
            self.path.poses[k].position.z,
            self.path.poses[k + 1].position.z,
        );
        let (c1, c2) = (
            a + h * self.tangents[k].z / 3.0,
            b - h * self.tangents[k + 1].z / 3.0,
        );
        a.min(b).min(c1).min(c2)
    }

    /// The pose at time `t` of the interpolation's clock (clamped to the path).
    pub fn pose(&self, t: f64) -> Pose {
        let (k, s, w) = self.locate(t);
        let a = &self.path.poses[k];
        let b = &self.path.poses[k + 1];
        let position = self.position_in(k, &w);
        let orientation = match &self.chart {
            Some(c) => {
                let r = w.blend(
                    &c.values[k],
                    &c.tangents[k],
                    &c.values[k + 1],
                    &c.tangents[k + 1],
                );
                c.reference * UnitQuaternion::from_scaled_axis(r)
            }
            None => slerp(&a.orientation, &b.orientation, s),
        };
        Pose::new(position, orientation)
    }

    /// Second derivative of the Hermite interval `k` at its start (`at_end = false`) or end.
    fn accel(&self, k: usize, at_end: bool) -> Vector3<f64> {
        let p: [Vector3<f64>; 2] = [self.path.poses[k].position, self.path.poses[k + 1].position];
        self.second_derivative(&p, [&self.tangents[k], &self.tangents[k + 1]], k, at_end)
    }

    /// Second derivative at the start (`at_end = false`) or end of interval `k` of the
    /// Hermite cubic between values `p` with tangents `m`.
    fn second_derivative(
        &self,
        p: &[Vector3<f64>; 2],
        m: [&Vector3<f64>; 2],
        k: usize,
        at_end: bool,
    ) -> Vector3<f64> {
        let h = self.path.times[k + 1] - self.path.times[k];
        let ([p0, p1], [m0, m1]) = (p, m);
        if at_end {
            (p0 * 6.0 + m0 * (2.0 * h) - p1 * 6.0 + m1 * (4.0 * h)) / (h * h)
        } else {
            (p0 * -6.0 - m0 * (4.0 * h) + p1 * 6.0 - m1 * (2.0 * h)) / (h * h)
        }
    }

    /// Body-frame angular acceleration at the start (`at_end = false`) or end of the path
    /// (rad/s², on the path's own clock): `J_r(r) r'' + (d/dt J_r(r)) r'` in the chart,
    /// the second term by a central difference along `r'`; zero under SLERP (constant
    /// rate per interval).
    fn body_accel(&self, at_end: bool) -> Vector3<f64> {
        let Some(c) = &self.chart else {
            return Vector3::zeros();
        };
        let n = c.values.len();
        let (i, k) = if at_end { (n - 1, n - 2) } else { (0, 0) };
        let (r, dr) = (c.values[i], c.tangents[i]);
        let ddr = self.second_derivative(
            &[c.values[k], c.values[k + 1]],
            [&c.tangents[k], &c.tangents[k + 1]],
            k,
            at_end,
        );
        let e = 1e-6;
        let dj = (right_jacobian(&(r + dr * e)) - right_jacobian(&(r - dr * e))) / (2.0 * e);
        right_jacobian(&r) * ddr + dj * dr
    }

    /// Body-frame angular velocity at sample `i`, the first (`k = i`) or last (`k = i -
    /// 1`) sample of interval `k` (rad/s).
    fn body_rate(&self, i: usize, k: usize) -> Vector3<f64> {
        match &self.chart {
            Some(c) => right_jacobian(&c.values[i]) * c.tangents[i],
            None => {
                // Constant on the interval under SLERP.
                let h = self.path.times[k + 1] - self.path.times[k];
                let (a, b) = (
                    &self.path.poses[k].orientation,
                    &self.path.poses[k + 1].orientation,
                );
                rotation_vector(&(a.inverse() * b)) / h
            }
        }
    }

    /// Position, velocity and acceleration at the start of the path.
    pub fn start(&self) -> End {
        let s = self.scale;
        End {
            p: self.path.poses[0].position,
            v: self.tangents[0] / s,
            a: self.accel(0, false) / (s * s),
        }
    }

    /// Position, velocity and acceleration at the end of the path.
    pub fn end(&self) -> End {
        let n = self.path.poses.len();
        let s = self.scale;
        End {
            p: self.path.poses[n - 1].position,
            v: self.tangents[n - 1] / s,
            a: self.accel(n - 2, true) / (s * s),
        }
    }

    /// Orientation and body angular velocity at the start.
    pub fn start_rotation(&self) -> (UnitQuaternion<f64>, Vector3<f64>) {
        (
            self.path.poses[0].orientation,
            self.body_rate(0, 0) / self.scale,
        )
    }

    /// Body angular acceleration at the start (rad/s²).
    pub fn start_angular_accel(&self) -> Vector3<f64> {
        self.body_accel(false) / (self.scale * self.scale)
    }

    /// Body angular acceleration at the end (rad/s²).
    pub fn end_angular_accel(&self) -> Vector3<f64> {
        self.body_accel(true) / (self.scale * self.scale)
    }

    /// Orientation and body angular velocity at the end.
    pub fn end_rotation(&self) -> (UnitQuaternion<f64>, Vector3<f64>) {
        let n = self.path.poses.len();
        (
            self.path.poses[n - 1].orientation,
            self.body_rate(n - 1, n - 2) / self.scale,
        )
    }
}

/// The cubic Hermite basis at `s` in `[0, 1]` of an interval of length `h`.
struct HermiteWeights {
    h00: f64,
    h10: f64,
    h01: f64,
    h11: f64,
}

impl HermiteWeights {
    fn at(s: f64, h: f64) -> Self {
        let (s2, s3) = (s * s, s * s * s);
        HermiteWeights {
            h00: 2.0 * s3 - 3.0 * s2 + 1.0,
            h10: (s3 - 2.0 * s2 + s) * h,
            h01: -2.0 * s3 + 3.0 * s2,
            h11: (s3 - s2) * h,
        }
    }

    /// The interpolant between values `a`, `b` with tangents `ma`, `mb`.
    fn blend(
        &self,
        a: &Vector3<f64>,
        ma: &Vector3<f64>,
        b: &Vector3<f64>,
        mb: &Vector3<f64>,
    ) -> Vector3<f64> {
        a * self.h00 + ma * self.h10 + b * self.h01 + mb * self.h11
    }
}

/// Tangents of the Hermite interpolant through timed values that make it a clamped cubic
/// spline: continuous in acceleration at every inner sample, so that its jerk is
/// piecewise constant and bounded by the path's own (a tangent per sample taken locally,
/// say from the parabola through its neighbours, leaves the acceleration stepping at every
/// sample: for the arm a jerk spike each time, three times the path's own on a 30 ms
/// grid). The two end tangents are the slopes of the cubics through the first and the last
/// four values (a parabola for three, a line for two); the inner ones solve the tridiagonal system
/// of the continuity conditions (Thomas algorithm; the system is diagonally dominant).
fn hermite_tangents(t: &[f64], p: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    let n = p.len();
    if n == 2 {
        let m = (p[1] - p[0]) / (t[1] - t[0]);
        return vec![m, m];
    }
    // The first (last) four values, or three.
    let w = n.min(4);
    let end_slope = |k: usize| {
        let r = if k == 0 { 0..w } else { n - w..n };
        lagrange_slope(&t[r.clone()], &p[r], t[k])
    };
    let mut m = vec![Vector3::zeros(); n];
    m[0] = end_slope(0);
    m[n - 1] = end_slope(n - 1);
    // Row i (1..n-1): h[i] m[i-1] + 2 (h[i-1] + h[i]) m[i] + h[i-1] m[i+1]
    //   = 3 (h[i] d[i-1] + h[i-1] d[i]), with h[i] = t[i+1] - t[i] and d[i] the slope of
    // interval i. Forward sweep: `upper[i]` and `rhs[i]` of the reduced rows.
    let h = |i: usize| t[i + 1] - t[i];
    let d = |i: usize| (p[i + 1] - p[i]) / h(i);
    let mut upper = vec![0.0; n];
    let mut rhs = vec![Vector3::zeros(); n];
    for i in 1..n - 1 {
        let (a, c) = (h(i), h(i - 1));
        let mut b = 2.0 * (h(i - 1) + h(i));
        let mut r = (d(i - 1) * h(i) + d(i) * h(i - 1)) * 3.0;
        if i == 1 {
            r -= m[0] * a;
        } else {
            b -= a * upper[i - 1];
            r -= rhs[i - 1] * a;
        }
        if i == n - 2 {
            r -= m[n - 1] * c;
        }
        upper[i] = c / b;
        rhs[i] = r / b;
    }
    for i in (1..n - 1).rev() {
        m[i] = if i == n - 2 {
            rhs[i]
        } else {
            rhs[i] - m[i + 1] * upper[i]
        };
    }
    m
}

/// The right Jacobian of the rotation group at rotation vector `r`: the body angular
/// velocity of `Exp(r(t))` is `J_r(r) r'`.
fn right_jacobian(r: &Vector3<f64>) -> Matrix3<f64> {
    let theta = r.norm();
    let k = r.cross_matrix();
    let (a, b) = if theta < 1e-6 {
        (0.5, 1.0 / 6.0)
    } else {
        let t2 = theta * theta;
        (
            (1.0 - theta.cos()) / t2,
            (theta - theta.sin()) / (t2 * theta),
        )
    };
    Matrix3::identity() - k * a + k * k * b
}

/// Slope at `t` of the polynomial through the timed points (the derivative of their
/// Lagrange interpolant).
fn lagrange_slope(t: &[f64], p: &[Vector3<f64>], at: f64) -> Vector3<f64> {
    let mut slope = Vector3::zeros();
    for (j, pj) in p.iter().enumerate() {
        let denom: f64 = (0..t.len())
            .filter(|&m| m != j)
            .map(|m| t[j] - t[m])
            .product();
        // d/dt of prod_{m != j} (t - t_m): sum over the factor left out.
        let numer: f64 = (0..t.len())
            .filter(|&l| l != j)
            .map(|l| {
                (0..t.len())
                    .filter(|&m| m != j && m != l)
                    .map(|m| at - t[m])
                    .product::<f64>()
            })
            .sum();
        slope += pj * (numer / denom);
    }
    slope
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

    /// Second derivative of the position by central differences.
    fn position_accel(c: &CutInterp, t: f64) -> Vector3<f64> {
        let h = 1e-5;
        (c.position(t + h) - c.position(t) * 2.0 + c.position(t - h)) / (h * h)
    }

    #[test]
    fn acceleration_is_continuous_and_jerk_bounded_by_the_paths() {
        // An uneven grid through a smooth path whose jerk is at most 8 (per axis).
        let times: Vec<f64> = (0..40)
            .map(|i| 0.03 * f64::from(i) + 0.004 * f64::from(i % 3))
            .collect();
        let f = |t: f64| Vector3::new((2.0 * t).sin(), t * t * t / 3.0, (t * 2.0).cos() - t);
        let p = path(f, &times);
        let c = CutInterp::new(&p);
        for &t in &times[1..times.len() - 1] {
            let (l, r) = (position_accel(&c, t - 1e-3), position_accel(&c, t + 1e-3));
            // Continuous: what changes over 2 ms is the jerk's share, not a step.
            assert!((l - r).norm() < 0.05, "step {} at {t}", (l - r).norm());
        }
        // The jerk of the written samples, at 10 ms, stays near the path's own.
        let dt = 0.01;
        let end = times[times.len() - 1];
        let mut worst: f64 = 0.0;
        let mut t = 3.0 * dt;
        while t <= end {
            let j = (c.position(t) - c.position(t - dt) * 3.0 + c.position(t - 2.0 * dt) * 3.0
                - c.position(t - 3.0 * dt))
                / dt.powi(3);
            worst = worst.max(j.amax());
            t += dt;
        }
        assert!(worst < 8.0 * 1.3, "jerk {worst}");
    }

    /// A path through `pose(t)` at `times`, all of it the cutting segment.
    fn timed(times: &[f64], pose: impl Fn(f64) -> Pose) -> CutPath {
        CutPath {
            index: 0,
            times: times.to_vec(),
            poses: times.iter().map(|&t| pose(t)).collect(),
            cut_start: 0.0,
            cut_end: *times.last().unwrap(),
        }
    }

    fn assert_passes_through_samples(c: &CutInterp, p: &CutPath) {
        for (i, &t) in p.times.iter().enumerate() {
            assert!(c.pose(t).orientation.angle_to(&p.poses[i].orientation) < 1e-12);
        }
    }

    /// Body angular velocity of `q(t)` by central differences.
    fn rate(c: &CutInterp, t: f64) -> Vector3<f64> {
        let h = 1e-6;
        let (a, b) = (c.pose(t - h).orientation, c.pose(t + h).orientation);
        rotation_vector(&(a.inverse() * b)) / (2.0 * h)
    }

    #[test]
    fn orientation_passes_through_samples_with_continuous_rate() {
        // A tool turning about a wandering axis, sampled unevenly.
        let times = [0.0, 0.05, 0.12, 0.2, 0.26, 0.35, 0.41, 0.5];
        let q = |t: f64| UnitQuaternion::from_euler_angles(0.3 * t.sin(), 1.2 * t, -0.8 * t * t);
        let p = timed(&times, |t| Pose::new(Vector3::new(t, 0.0, 0.0), q(t)));
        let c = CutInterp::new(&p);
        assert!(c.chart.is_some());
        assert_passes_through_samples(&c, &p);
        // Close to the true orientation between samples.
        for i in 0..=100 {
            let t = 0.005 * f64::from(i);
            assert!(c.pose(t).orientation.angle_to(&q(t)) < 1e-3, "t={t}");
        }
        // The angular velocity does not jump at interior samples.
        for &t in &times[1..times.len() - 1] {
            let (l, r) = (rate(&c, t - 1e-4), rate(&c, t + 1e-4));
            assert!((l - r).norm() < 0.05, "jump {} at {t}", (l - r).norm());
        }
        // The rates handed to travel are the interpolant's own.
        let (_, w0) = c.start_rotation();
        let (_, w1) = c.end_rotation();
        assert!(
            (w0 - rate(&c, 1e-5)).norm() < 1e-3,
            "{w0} vs {}",
            rate(&c, 1e-5)
        );
        assert!((w1 - rate(&c, 0.5 - 1e-5)).norm() < 1e-3);
        // And so are the angular accelerations (by differences of the rate).
        let h = 1e-3;
        let a0 = (rate(&c, 1e-5 + h) - rate(&c, 1e-5)) / h;
        let a1 = (rate(&c, 0.5 - 1e-5) - rate(&c, 0.5 - 1e-5 - h)) / h;
        let (e0, e1) = (c.start_angular_accel(), c.end_angular_accel());
        assert!((e0 - a0).norm() < 0.05 * (1.0 + a0.norm()), "{e0} vs {a0}");
        assert!((e1 - a1).norm() < 0.05 * (1.0 + a1.norm()), "{e1} vs {a1}");
        assert!(e0.norm() > 0.1 && e1.norm() > 0.1);
    }

    #[test]
    fn right_jacobian_maps_rotation_vector_rates_to_body_rates() {
        let r = Vector3::new(0.4, -1.1, 0.7);
        let dr = Vector3::new(-0.3, 0.2, 0.9);
        let h = 1e-6;
        let a = UnitQuaternion::from_scaled_axis(r - dr * h);
        let b = UnitQuaternion::from_scaled_axis(r + dr * h);
        let numeric = rotation_vector(&(a.inverse() * b)) / (2.0 * h);
        assert!((right_jacobian(&r) * dr - numeric).norm() < 1e-8);
        let small = Vector3::new(1e-8, 0.0, -2e-8);
        assert!((right_jacobian(&small) - Matrix3::identity()).amax() < 1e-7);
    }

    #[test]
    fn a_path_turning_past_the_chart_falls_back_to_slerp() {
        // Five and a half radians about z, one radian per sample.
        let times: Vec<f64> = (0..7).map(|i| f64::from(i) * 0.1).collect();
        let p = timed(&times, |t| {
            let q = UnitQuaternion::from_euler_angles(0.0, 0.0, 9.0 * t);
            Pose::new(Vector3::zeros(), q)
        });
        let c = CutInterp::new(&p);
        assert!(c.chart.is_none());
        assert_passes_through_samples(&c, &p);
        let (_, w) = c.end_rotation();
        assert!((w - Vector3::new(0.0, 0.0, 9.0)).norm() < 1e-9);
    }
}
