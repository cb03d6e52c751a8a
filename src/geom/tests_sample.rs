//! Unit tests of equal-arc-length sampling and local frames.

use super::*;
use crate::syntax::ast::Direction::{Ccw, Cw};
use std::f64::consts::FRAC_PI_2;

fn close(a: P2, b: P2, tol: f64) -> bool {
    (a - b).norm() < tol
}

/// Consecutive distances between samples, checked equal to 1e-9 relative.
fn assert_equal_spacing(points: &[P2]) {
    let d: Vec<f64> = points.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    let mean = d.iter().sum::<f64>() / d.len() as f64;
    for (i, di) in d.iter().enumerate() {
        assert!(
            ((di - mean) / mean).abs() < 1e-9,
            "segment {i}: {di} vs mean {mean}"
        );
    }
}

#[test]
fn lines_sample_at_equal_spacing() {
    let l = Curve::line(P2::new(0.1, 0.2), P2::new(0.13, 0.25)).unwrap();
    let o = sample(&l, DEFAULT_SAMPLES, 0.005).unwrap();
    assert_eq!(o.points.len(), DEFAULT_SAMPLES);
    assert_eq!(o.phase[0], 0.0);
    assert_eq!(*o.phase.last().unwrap(), 1.0);
    assert!(close(o.points[0], l.start(), 1e-15));
    assert!(close(*o.points.last().unwrap(), l.end(), 1e-15));
    assert_equal_spacing(&o.points);
}

#[test]
fn arcs_sample_at_equal_arc_length() {
    // Equal arc length on a circle means equal chords between neighbours.
    let arcs = [
        Curve::arc_center(P2::new(0.0, 0.0), 0.015, 0.0, FRAC_PI_2, Ccw).unwrap(),
        Curve::arc_center(P2::new(0.3, 0.1), 0.06, 1.0, 2.5, Cw).unwrap(),
        Curve::arc_center(
            P2::zeros(),
            0.03,
            350f64.to_radians(),
            80f64.to_radians(),
            Ccw,
        )
        .unwrap(),
        Curve::arc_points(P2::zeros(), P2::new(0.04, 0.01), 0.03, Cw).unwrap(),
    ];
    for a in arcs {
        for m in [2, 7, DEFAULT_SAMPLES, 200] {
            let o = sample(&a, m, 0.005).unwrap();
            assert_equal_spacing(&o.points);
            assert!(close(o.points[0], a.start(), 1e-15));
            assert!(close(*o.points.last().unwrap(), a.end(), 1e-14));
        }
    }
}

#[test]
fn polylines_sample_by_cumulative_length() {
    let pts = [
        P2::new(0.0, 0.0),
        P2::new(0.03, 0.0),
        P2::new(0.03, 0.04),
        P2::new(0.03, 0.04),
        P2::new(0.0, 0.04),
    ];
    let p = Curve::polyline(&pts).unwrap();
    let o = sample(&p, 11, 0.005).unwrap();
    // Total 100 mm: one sample every 10 mm of path.
    let want = [
        (0.0, 0.0),
        (0.01, 0.0),
        (0.02, 0.0),
        (0.03, 0.0),
        (0.03, 0.01),
        (0.03, 0.02),
        (0.03, 0.03),
        (0.03, 0.04),
        (0.02, 0.04),
        (0.01, 0.04),
        (0.0, 0.04),
    ];
    for (got, (x, y)) in o.points.iter().zip(want) {
        assert!(close(*got, P2::new(x, y), 1e-15), "{got:?} vs ({x}, {y})");
    }
    // On a straight stretch the spacing is exact too.
    let straight: Vec<P2> = (0..5)
        .map(|i| P2::new(0.01 * (i * i) as f64, 0.0))
        .collect();
    let s = sample(&Curve::polyline(&straight).unwrap(), 33, 0.005).unwrap();
    assert_equal_spacing(&s.points);
}

#[test]
fn frames_of_lines() {
    // A line heading +y: the frame is the workpiece frame moved to the start.
    let l = Curve::line(P2::new(0.01, 0.02), P2::new(0.01, 0.05)).unwrap();
    let o = sample(&l, 10, 0.005).unwrap();
    assert!(close(o.frame.origin, P2::new(0.01, 0.02), 1e-15));
    assert!(close(o.frame.y_axis, P2::new(0.0, 1.0), 1e-12));
    assert!(close(o.frame.x_axis, P2::new(1.0, 0.0), 1e-12));
    assert!(close(*o.local.last().unwrap(), P2::new(0.0, 0.03), 1e-12));
    // A line heading +x: y along it, x turned clockwise from y, i.e. -y.
    let l = Curve::line(P2::zeros(), P2::new(0.03, 0.0)).unwrap();
    let o = sample(&l, 10, 0.005).unwrap();
    assert!(close(o.frame.y_axis, P2::new(1.0, 0.0), 1e-12));
    assert!(close(o.frame.x_axis, P2::new(0.0, -1.0), 1e-12));
    for q in &o.local {
        assert!(q.x.abs() < 1e-15 && q.y >= 0.0);
    }
}

#[test]
fn frames_of_arcs() {
    // Quarter circle of radius r about the origin from (r, 0), ccw, three samples at
    // 0°, 45°, 90°. The chord to the sample at angle θ points at 90° + θ/2.
    let r = 0.03;
    let a = Curve::arc_center(P2::zeros(), r, 0.0, FRAC_PI_2, Ccw).unwrap();
    let spacing = a.length() / 2.0;
    let dir = |deg: f64| P2::new(deg.to_radians().cos(), deg.to_radians().sin());
    // Window covering only the second sample.
    let o = sample(&a, 3, spacing * 1.001).unwrap();
    assert!(close(o.frame.origin, P2::new(r, 0.0), 1e-15));
    assert!(close(o.frame.y_axis, dir(112.5), 1e-12));
    // Window covering both: the mean of two unit vectors is their bisector.
    let o = sample(&a, 3, 2.0 * spacing * 1.001).unwrap();
    assert!(close(o.frame.y_axis, dir(123.75), 1e-12));
    assert!(close(o.frame.x_axis, dir(33.75), 1e-12));
    // A window shorter than the spacing uses the second sample alone.
    let o = sample(&a, 3, 0.0).unwrap();
    assert!(close(o.frame.y_axis, dir(112.5), 1e-12));
    // A clockwise arc curves toward +x in its frame, a ccw one toward -x.
    let cw = Curve::arc_points(P2::zeros(), P2::new(0.0, 0.04), 0.03, Cw).unwrap();
    let ccw = Curve::arc_points(P2::zeros(), P2::new(0.0, 0.04), 0.03, Ccw).unwrap();
    let mid = |c: &Curve| sample(c, 21, 0.002).unwrap().local[10];
    assert!(mid(&cw).x > 0.005 && mid(&ccw).x < -0.005);
}

#[test]
fn frame_round_trip_and_errors() {
    let f = LocalFrame::from_y_axis(P2::new(0.2, -0.1), P2::new(0.6, 0.8));
    assert!((f.x_axis.dot(&f.y_axis)).abs() < 1e-15);
    // Right-handed with z up: x × y = +z.
    assert!((f.x_axis.x * f.y_axis.y - f.x_axis.y * f.y_axis.x - 1.0).abs() < 1e-15);
    let p = P2::new(0.25, 0.03);
    assert!(close(f.to_world(f.to_local(p)), p, 1e-15));
    assert!((f.heading() - 0.8f64.atan2(0.6)).abs() < 1e-15);
    let l = Curve::line(P2::zeros(), P2::new(0.03, 0.0)).unwrap();
    assert_eq!(
        sample(&l, 1, 0.005),
        Err(GeomError::TooFewSamples { found: 1 })
    );
}
