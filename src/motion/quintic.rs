//! Quintic spans: the curve every travel move is made of.
//!
//! A span is a degree-5 Bezier curve in R³ over its own time `[0, T]`, with its control
//! points set from the position, velocity and acceleration at both ends (quintic Hermite
//! interpolation): `P1 = P0 + v0 T/5` lies along the start tangent, `P2 = P0 + 2 v0 T/5 +
//! a0 T²/20`, and mirrored at the end. It therefore joins the neighbouring pieces with
//! equal position, velocity and acceleration. Between two points at rest on a straight
//! line it is exactly the minimum-jerk profile `10τ³ − 15τ⁴ + 6τ⁵`. The curve lies in the
//! convex hull of its six control points, which is how travel keeps above the board.
//!
//! The same span type times the rotation vectors of orientation blends.

use nalgebra::Vector3;

/// End conditions of a span: position, velocity, acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct End {
    /// Position (m, or rad for rotation vectors).
    pub p: Vector3<f64>,
    /// Velocity (per second).
    pub v: Vector3<f64>,
    /// Acceleration (per second²).
    pub a: Vector3<f64>,
}

impl End {
    /// At rest at `p`.
    pub fn rest(p: Vector3<f64>) -> Self {
        End {
            p,
            v: Vector3::zeros(),
            a: Vector3::zeros(),
        }
    }
}

/// One quintic span of duration `duration`, as power-basis coefficients in τ = t/T.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quintic {
    /// Duration (s).
    pub duration: f64,
    c: [Vector3<f64>; 6],
}

impl Quintic {
    /// The six Bezier control points of the span from `a` to `b` over `duration`.
    pub fn control_points(a: &End, b: &End, duration: f64) -> [Vector3<f64>; 6] {
        let t = duration;
        [
            a.p,
            a.p + a.v * (t / 5.0),
            a.p + a.v * (2.0 * t / 5.0) + a.a * (t * t / 20.0),
            b.p - b.v * (2.0 * t / 5.0) + b.a * (t * t / 20.0),
            b.p - b.v * (t / 5.0),
            b.p,
        ]
    }

    /// The span from `a` to `b` over `duration` (> 0).
    pub fn new(a: &End, b: &End, duration: f64) -> Self {
        let p = Self::control_points(a, b, duration);
        // Bernstein to power basis for degree 5.
        let c = [
            p[0],
            (p[1] - p[0]) * 5.0,
            (p[0] - p[1] * 2.0 + p[2]) * 10.0,
            (p[3] - p[0] + (p[1] - p[2]) * 3.0) * 10.0,
            (p[0] - p[1] * 4.0 + p[2] * 6.0 - p[3] * 4.0 + p[4]) * 5.0,
            p[5] - p[0] + (p[1] - p[4]) * 5.0 + (p[3] - p[2]) * 10.0,
        ];
        Quintic { duration, c }
    }

    /// Position at time `t` in `[0, duration]`.
    pub fn position(&self, t: f64) -> Vector3<f64> {
        let x = (t / self.duration).clamp(0.0, 1.0);
        let c = &self.c;
        ((((c[5] * x + c[4]) * x + c[3]) * x + c[2]) * x + c[1]) * x + c[0]
    }

    /// Velocity at time `t` (per second).
    pub fn velocity(&self, t: f64) -> Vector3<f64> {
        let x = (t / self.duration).clamp(0.0, 1.0);
        let c = &self.c;
        let d = (((c[5] * (5.0 * x) + c[4] * 4.0) * x + c[3] * 3.0) * x + c[2] * 2.0) * x + c[1];
        d / self.duration
    }

    /// Acceleration at time `t` (per second²).
    pub fn acceleration(&self, t: f64) -> Vector3<f64> {
        let x = (t / self.duration).clamp(0.0, 1.0);
        let c = &self.c;
        let d = ((c[5] * (20.0 * x) + c[4] * 12.0) * x + c[3] * 6.0) * x + c[2] * 2.0;
        d / (self.duration * self.duration)
    }

    /// Largest speed and acceleration magnitude, from 33 evenly spaced evaluations.
    pub fn peaks(&self) -> (f64, f64) {
        let mut v: f64 = 0.0;
        let mut a: f64 = 0.0;
        for i in 0..=32 {
            let t = self.duration * f64::from(i) / 32.0;
            v = v.max(self.velocity(t).norm());
            a = a.max(self.acceleration(t).norm());
        }
        (v, a)
    }
}

/// Bounds a span must keep: speed and acceleration magnitudes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Largest speed (per second).
    pub speed: f64,
    /// Largest acceleration (per second²).
    pub accel: f64,
}

/// Least duration of a rest-to-rest straight span of length `len`: the minimum-jerk
/// profile peaks at `1.875 len / T` in speed and `5.7735 len / T²` in acceleration.
pub fn rest_to_rest_duration(len: f64, bounds: Bounds) -> f64 {
    let by_speed = 1.875 * len / bounds.speed;
    let by_accel = (10.0 / 3.0_f64.sqrt() * len / bounds.accel).sqrt();
    by_speed.max(by_accel)
}

/// True when a span between `a` and `b` would not move at all.
pub fn is_still(a: &End, b: &End) -> bool {
    let tiny = 1e-12;
    (a.p - b.p).norm() < tiny
        && a.v.norm() < tiny
        && b.v.norm() < tiny
        && a.a.norm() < tiny
        && b.a.norm() < tiny
}

/// The least duration (geometric search in 10% steps from `max|v| / accel`, at most 80
/// steps; closed form for rest to rest) for which the
/// span from `a` to `b` keeps within `bounds`, each bound raised to the end conditions' own
/// magnitudes (so a cut that ends faster than travel may still be left smoothly); at least
/// `min`. `None` when no duration in the search works: matching a large end acceleration
/// can make every duration too fast (the acceleration term's speed grows with the
/// duration); the caller then drops the acceleration terms, which always succeeds.
pub fn least_duration(a: &End, b: &End, bounds: Bounds, min: f64) -> Option<f64> {
    let bounds = Bounds {
        speed: bounds.speed.max(a.v.norm()).max(b.v.norm()),
        accel: bounds.accel.max(a.a.norm()).max(b.a.norm()),
    };
    let len = (b.p - a.p).norm();
    let zero = Vector3::zeros();
    if a.v == zero && b.v == zero && a.a == zero && b.a == zero {
        return Some(rest_to_rest_duration(len, bounds).max(min));
    }
    // Changing speed by v takes at least v / a; search up from there.
    let mut t = (a.v.norm().max(b.v.norm()) / bounds.accel).max(min);
    for _ in 0..80 {
        let (v, acc) = Quintic::new(a, b, t).peaks();
        if v <= bounds.speed * (1.0 + 1e-9) && acc <= bounds.accel * (1.0 + 1e-9) {
            return Some(t);
        }
        t *= 1.1;
    }
    None
}

/// The ends and least duration of a span from `a` to `b`: with the acceleration terms if
/// a duration keeps within `bounds`, else without them (velocity still matched). If even
/// that fails (it should not), the longest duration searched.
pub fn fit(a: &End, b: &End, bounds: Bounds, min: f64) -> (End, End, f64) {
    if let Some(t) = least_duration(a, b, bounds, min) {
        return (*a, *b, t);
    }
    let zero = Vector3::zeros();
    let (a2, b2) = (End { a: zero, ..*a }, End { a: zero, ..*b });
    let t = least_duration(&a2, &b2, bounds, min).unwrap_or_else(|| {
        let bounds = Bounds {
            speed: bounds.speed.max(a.v.norm()).max(b.v.norm()),
            accel: bounds.accel,
        };
        (a.v.norm().max(b.v.norm()) / bounds.accel).max(min) * 1.1f64.powi(80)
    });
    (a2, b2, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z)
    }

    #[test]
    fn matches_end_conditions() {
        let a = End {
            p: v(0.1, 0.2, 0.3),
            v: v(0.01, -0.02, 0.03),
            a: v(0.1, 0.0, -0.2),
        };
        let b = End {
            p: v(0.4, 0.1, 0.2),
            v: v(-0.03, 0.0, 0.01),
            a: v(0.0, 0.3, 0.1),
        };
        let q = Quintic::new(&a, &b, 1.7);
        for (x, y) in [
            (q.position(0.0), a.p),
            (q.velocity(0.0), a.v),
            (q.acceleration(0.0), a.a),
            (q.position(1.7), b.p),
            (q.velocity(1.7), b.v),
            (q.acceleration(1.7), b.a),
        ] {
            assert!((x - y).norm() < 1e-12, "{x:?} != {y:?}");
        }
    }

    #[test]
    fn rest_to_rest_is_minimum_jerk() {
        let a = End::rest(v(0.0, 0.0, 0.0));
        let b = End::rest(v(1.0, 0.0, 0.0));
        let q = Quintic::new(&a, &b, 2.0);
        for i in 0..=10 {
            let tau = f64::from(i) / 10.0;
            let s = 10.0 * tau.powi(3) - 15.0 * tau.powi(4) + 6.0 * tau.powi(5);
            assert!((q.position(2.0 * tau).x - s).abs() < 1e-12);
        }
        let d = rest_to_rest_duration(
            1.0,
            Bounds {
                speed: 0.5,
                accel: 100.0,
            },
        );
        let (peak_v, _) = Quintic::new(&a, &b, d).peaks();
        assert!((peak_v - 0.5).abs() < 1e-9, "{peak_v}");
    }

    #[test]
    fn least_duration_keeps_bounds() {
        let a = End {
            p: v(0.0, 0.0, 0.0),
            v: v(0.02, 0.0, 0.01),
            a: v(0.0, 0.0, 0.0),
        };
        let b = End::rest(v(0.0, 0.0, 0.012));
        let bounds = Bounds {
            speed: 0.06,
            accel: 0.5,
        };
        let t = least_duration(&a, &b, bounds, 0.0).unwrap();
        let (pv, pa) = Quintic::new(&a, &b, t).peaks();
        assert!(
            pv <= 0.06 * (1.0 + 1e-9) && pa <= 0.5 * (1.0 + 1e-9),
            "{pv} {pa}"
        );
        // The search steps from the rest-to-rest duration; when it stepped, one step
        // shorter breaks a bound.
        let fast = End {
            v: v(0.0, 0.0, -0.05),
            ..a
        };
        let t = least_duration(&fast, &b, bounds, 0.0).unwrap();
        assert!(t > 0.05 / 0.5 * 1.05);
        let (pv, pa) = Quintic::new(&fast, &b, t).peaks();
        assert!(
            pv <= 0.06 * (1.0 + 1e-9) && pa <= 0.5 * (1.0 + 1e-9),
            "{pv} {pa}"
        );
        let (pv, pa) = Quintic::new(&fast, &b, t / 1.1).peaks();
        assert!(pv > 0.06 || pa > 0.5, "{pv} {pa}");
    }

    #[test]
    fn large_end_acceleration_falls_back_to_velocity_only() {
        // A standing start into a cut that moves and accelerates: no duration keeps the
        // speed bound with the acceleration matched, so `fit` drops it.
        let a = End::rest(v(0.0, 0.0, 0.0));
        let b = End {
            p: v(0.0, 0.0, 0.0),
            v: v(0.015, 0.0, -0.138),
            a: v(0.0, 0.0, 0.514),
        };
        let bounds = Bounds {
            speed: 0.06,
            accel: 0.5,
        };
        assert_eq!(least_duration(&a, &b, bounds, 0.01), None);
        let (a2, b2, t) = fit(&a, &b, bounds, 0.01);
        assert_eq!(
            (a2.a, b2.a, b2.v),
            (Vector3::zeros(), Vector3::zeros(), b.v)
        );
        let (pv, pa) = Quintic::new(&a2, &b2, t).peaks();
        assert!(pv <= 0.138_82 && pa <= 0.514 * (1.0 + 1e-9), "{pv} {pa}");
    }
}
