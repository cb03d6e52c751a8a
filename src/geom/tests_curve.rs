//! Unit tests of curve construction, arc-length queries and transforms.

use super::curve::{wrap_sweep, ARC_CHORD_TOLERANCE};
use super::*;
use crate::syntax::ast::Direction::{Ccw, Cw};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

const MM: f64 = 1e-3;

fn deg(d: f64) -> f64 {
    d.to_radians()
}

fn close(a: P2, b: P2, tol: f64) -> bool {
    (a - b).norm() < tol
}

fn sweep_of(c: &Curve) -> f64 {
    match c {
        Curve::Arc { sweep, .. } => *sweep,
        other => panic!("expected an arc, got {other:?}"),
    }
}

fn arc_parts(c: &Curve) -> (P2, f64, f64, f64) {
    match c {
        Curve::Arc {
            center,
            radius,
            start,
            sweep,
        } => (P2::from(*center), *radius, *start, *sweep),
        other => panic!("expected an arc, got {other:?}"),
    }
}

#[test]
fn line_basics_and_zero_length() {
    let l = Curve::line(P2::new(0.0, 0.0), P2::new(3.0 * MM, 4.0 * MM)).unwrap();
    assert!((l.length() - 5.0 * MM).abs() < 1e-15);
    assert!(close(
        l.point_at(2.5 * MM),
        P2::new(1.5 * MM, 2.0 * MM),
        1e-15
    ));
    assert!(close(l.tangent_at(1.0 * MM), P2::new(0.6, 0.8), 1e-12));
    // Queries past the ends clamp.
    assert!(close(l.point_at(1.0), l.end(), 1e-15));
    let p = P2::new(1.0, 1.0);
    assert_eq!(
        Curve::line(p, p),
        Err(GeomError::ZeroLength { what: "line" })
    );
    assert_eq!(
        Curve::line(P2::new(f64::NAN, 0.0), p),
        Err(GeomError::NonFinite { what: "line start" })
    );
}

#[test]
fn arc_center_sweeps_in_both_directions() {
    let cases = [
        // (start, end, dir, expected sweep), all in degrees.
        (0.0, 90.0, Ccw, 90.0),
        (0.0, 90.0, Cw, -270.0),
        (90.0, 0.0, Cw, -90.0),
        (90.0, 0.0, Ccw, 270.0),
        // Wrap-around past 360°.
        (350.0, 20.0, Ccw, 30.0),
        (20.0, 350.0, Cw, -30.0),
        (20.0, 350.0, Ccw, 330.0),
        (0.0, 450.0, Ccw, 90.0),
        (400.0, 430.0, Ccw, 30.0),
        (720.0, 30.0, Cw, -330.0),
        // Negative angles.
        (-30.0, 30.0, Ccw, 60.0),
        (30.0, -30.0, Cw, -60.0),
        (-90.0, -180.0, Cw, -90.0),
        (-450.0, -420.0, Ccw, 30.0),
        // Equal angles (modulo a turn) give a full circle.
        (0.0, 360.0, Ccw, 360.0),
        (40.0, 40.0, Ccw, 360.0),
        (40.0, 40.0, Cw, -360.0),
    ];
    let c = P2::new(0.1, -0.05);
    let r = 20.0 * MM;
    for (a0, a1, dir, want) in cases {
        let arc = Curve::arc_center(c, r, deg(a0), deg(a1), dir).unwrap();
        let sweep = sweep_of(&arc);
        assert!(
            (sweep - deg(want)).abs() < 1e-12,
            "from {a0} to {a1} {dir:?}: sweep {} deg, want {want}",
            sweep.to_degrees()
        );
        assert!(close(
            arc.start(),
            c + r * P2::new(deg(a0).cos(), deg(a0).sin()),
            1e-12
        ));
        assert!(close(
            arc.end(),
            c + r * P2::new(deg(a1).cos(), deg(a1).sin()),
            1e-12
        ));
        assert!((arc.length() - r * deg(want).abs()).abs() < 1e-12);
    }
    // Floating-point noise near a whole turn is a whole turn, not a sliver.
    assert_eq!(wrap_sweep(0.1, 0.1 + TAU * (1.0 + 1e-15), Ccw), TAU);
}

#[test]
fn arc_center_errors() {
    let c = P2::zeros();
    assert_eq!(
        Curve::arc_center(c, 0.0, 0.0, 1.0, Ccw),
        Err(GeomError::NonPositiveRadius { radius: 0.0 })
    );
    let e = Curve::arc_center(c, -5.0 * MM, 0.0, 1.0, Cw).unwrap_err();
    assert_eq!(e.to_string(), "arc radius must be positive, found -5 mm");
    assert!(Curve::arc_center(c, 1.0, f64::INFINITY, 1.0, Cw).is_err());
}

#[test]
fn arc_points_takes_the_shorter_arc_turning_the_right_way() {
    let p = P2::new(0.0, 0.0);
    let q = P2::new(10.0 * MM, 0.0);
    let r = 10.0 * MM;
    let h = (r * r - 25.0 * MM * MM).sqrt();
    // Counter-clockwise: centre to the left of the chord, the arc bulges to the right.
    let ccw = Curve::arc_points(p, q, r, Ccw).unwrap();
    let (c, radius, _, sweep) = arc_parts(&ccw);
    assert!(close(c, P2::new(5.0 * MM, h), 1e-15));
    assert_eq!(radius, r);
    assert!((sweep - deg(60.0)).abs() < 1e-12);
    assert!(close(ccw.start(), p, 1e-15) && close(ccw.end(), q, 1e-15));
    assert!(ccw.point_at(ccw.length() / 2.0).y < 0.0);
    // Clockwise: mirror image.
    let cw = Curve::arc_points(p, q, r, Cw).unwrap();
    let (c, _, _, sweep) = arc_parts(&cw);
    assert!(close(c, P2::new(5.0 * MM, -h), 1e-15));
    assert!((sweep + deg(60.0)).abs() < 1e-12);
    assert!(close(cw.start(), p, 1e-15) && close(cw.end(), q, 1e-15));
    assert!(cw.point_at(cw.length() / 2.0).y > 0.0);
    // Radius exactly half the chord: a half circle.
    let half = Curve::arc_points(p, q, 5.0 * MM, Ccw).unwrap();
    assert!((sweep_of(&half) - PI).abs() < 1e-12);
    // A quarter circle at an angle, going right to left.
    let a = P2::new(0.2, 0.1);
    let b = a + 30.0 * MM * P2::new(-1.0, 1.0);
    let quarter = Curve::arc_points(a, b, 30.0 * MM, Cw).unwrap();
    assert!((sweep_of(&quarter) + FRAC_PI_2).abs() < 1e-12);
    assert!(close(quarter.end(), b, 1e-15));
}

#[test]
fn arc_points_errors() {
    let p = P2::new(0.0, 0.0);
    let q = P2::new(30.0 * MM, 0.0);
    let e = Curve::arc_points(p, q, 10.0 * MM, Ccw).unwrap_err();
    match e {
        GeomError::RadiusTooSmall {
            radius,
            chord,
            min_radius,
        } => {
            assert_eq!(radius, 10.0 * MM);
            assert!((chord - 30.0 * MM).abs() < 1e-15);
            assert!((min_radius - 15.0 * MM).abs() < 1e-15);
        }
        other => panic!("unexpected {other:?}"),
    }
    assert_eq!(
        e.to_string(),
        "arc radius 10 mm is too small for end points 30 mm apart"
    );
    assert_eq!(
        e.help().unwrap(),
        "the radius must be at least half the chord: 15 mm"
    );
    assert_eq!(
        Curve::arc_points(p, p, 10.0 * MM, Cw),
        Err(GeomError::CoincidentEnds)
    );
    assert!(Curve::arc_points(p, q, 0.0, Cw).is_err());
}

#[test]
fn polyline_basics_and_errors() {
    let pts = [
        P2::new(0.0, 0.0),
        P2::new(3.0, 0.0),
        P2::new(3.0, 0.0),
        P2::new(3.0, 4.0),
    ];
    let c = Curve::polyline(&pts).unwrap();
    assert!((c.length() - 7.0).abs() < 1e-15);
    assert!(close(c.point_at(2.0), P2::new(2.0, 0.0), 1e-15));
    assert!(close(c.point_at(5.0), P2::new(3.0, 2.0), 1e-15));
    assert!(close(c.tangent_at(1.0), P2::new(1.0, 0.0), 1e-15));
    assert!(close(c.tangent_at(3.0), P2::new(0.0, 1.0), 1e-15));
    assert!(close(c.tangent_at(7.0), P2::new(0.0, 1.0), 1e-15));
    assert_eq!(
        Curve::polyline(&pts[..1]),
        Err(GeomError::TooFewPoints { found: 1 })
    );
    assert_eq!(
        Curve::polyline(&[pts[1], pts[2]]),
        Err(GeomError::ZeroLength { what: "polyline" })
    );
}

#[test]
fn bounding_boxes() {
    let q = Curve::arc_center(P2::zeros(), 1.0, 0.0, FRAC_PI_2, Ccw).unwrap();
    let b = q.bounding_box();
    assert!(close(P2::from(b.min), P2::new(0.0, 0.0), 1e-12));
    assert!(close(P2::from(b.max), P2::new(1.0, 1.0), 1e-12));
    // Crossing angle 0 reaches x = 1; clockwise the same arc is the long way round.
    let a = Curve::arc_center(P2::zeros(), 1.0, deg(-45.0), deg(45.0), Ccw).unwrap();
    assert!((a.bounding_box().max[0] - 1.0).abs() < 1e-12);
    let long = Curve::arc_center(P2::zeros(), 1.0, deg(-45.0), deg(45.0), Cw).unwrap();
    let lb = long.bounding_box();
    assert!(close(P2::from(lb.min), P2::new(-1.0, -1.0), 1e-12));
    assert!((lb.max[0] - deg(45.0).cos()).abs() < 1e-12);
    assert!((lb.max[1] - 1.0).abs() < 1e-12);
}

#[test]
fn transforms_keep_arcs_under_similarities() {
    let arc = Curve::arc_center(P2::new(0.01, 0.02), 0.03, deg(10.0), deg(100.0), Ccw).unwrap();
    let maps = [
        Affine2::translate(P2::new(0.1, -0.2)),
        Affine2::rotate(deg(37.0), P2::new(0.05, 0.0)),
        Affine2::scale(2.0, 2.0, P2::new(-0.01, 0.01)),
        Affine2::translate(P2::new(0.1, 0.0)).then(&Affine2::rotate(deg(-120.0), P2::zeros())),
    ];
    for t in maps {
        let a2 = arc.transformed(&t).unwrap();
        let sweep = sweep_of(&a2);
        assert!((sweep - deg(90.0)).abs() < 1e-12);
        assert!(close(a2.start(), t.apply(arc.start()), 1e-12));
        assert!(close(a2.end(), t.apply(arc.end()), 1e-12));
        let mid = t.apply(arc.point_at(arc.length() / 2.0));
        assert!(close(a2.point_at(a2.length() / 2.0), mid, 1e-12));
    }
    let (_, r, _, _) = arc_parts(
        &arc.transformed(&Affine2::scale(2.0, 2.0, P2::zeros()))
            .unwrap(),
    );
    assert!((r - 0.06).abs() < 1e-15);
}

#[test]
fn mirror_flips_arc_direction() {
    let arc = Curve::arc_points(P2::zeros(), P2::new(0.03, 0.0), 0.03, Cw).unwrap();
    for t in [
        Affine2::mirror(FRAC_PI_2, P2::new(0.1, 0.0)),
        Affine2::mirror(deg(30.0), P2::new(0.0, 0.02)),
        Affine2::scale(-1.0, 1.0, P2::zeros()),
        Affine2::rotate(1.0, P2::zeros()).then(&Affine2::mirror(0.0, P2::zeros())),
    ] {
        let m = arc.transformed(&t).unwrap();
        assert!((sweep_of(&m) + sweep_of(&arc)).abs() < 1e-12);
        assert!(sweep_of(&m) > 0.0, "a mirrored cw arc turns ccw");
        assert!(close(m.start(), t.apply(arc.start()), 1e-12));
        assert!(close(m.end(), t.apply(arc.end()), 1e-12));
        let mid = t.apply(arc.point_at(arc.length() / 2.0));
        assert!(close(m.point_at(m.length() / 2.0), mid, 1e-12));
    }
    // Mirroring twice gives the arc back.
    let t = Affine2::mirror(deg(30.0), P2::new(0.0, 0.02));
    let back = arc.transformed(&t).unwrap().transformed(&t).unwrap();
    assert!(close(back.start(), arc.start(), 1e-12) && close(back.end(), arc.end(), 1e-12));
    assert!((sweep_of(&back) - sweep_of(&arc)).abs() < 1e-12);
}

#[test]
fn non_uniform_scale_turns_arcs_into_close_polylines() {
    let c = P2::new(0.02, 0.0);
    let r = 0.06;
    let arc = Curve::arc_center(c, r, deg(0.0), deg(90.0), Ccw).unwrap();
    let t = Affine2::scale(2.0, 0.5, P2::zeros()).then(&Affine2::rotate(0.4, P2::zeros()));
    let p = arc.transformed(&t).unwrap();
    let Curve::Polyline { points } = &p else {
        panic!("expected a polyline, got {p:?}")
    };
    let n = points.len() - 1;
    assert!(n >= 8);
    assert!(close(p.start(), t.apply(arc.start()), 1e-12));
    assert!(close(p.end(), t.apply(arc.end()), 1e-12));
    // Every vertex lies on the image of the circle, and every chord midpoint stays
    // within the tolerance of the image of the arc's midpoint over that chord.
    let sweep = FRAC_PI_2;
    for i in 0..n {
        let a0 = sweep * i as f64 / n as f64;
        let a1 = sweep * (i + 1) as f64 / n as f64;
        let on = |a: f64| t.apply(c + r * P2::new(a.cos(), a.sin()));
        assert!(close(P2::from(points[i]), on(a0), 1e-12));
        let mid_chord = (P2::from(points[i]) + P2::from(points[i + 1])) / 2.0;
        let dev = (mid_chord - on((a0 + a1) / 2.0)).norm();
        assert!(dev <= ARC_CHORD_TOLERANCE, "chord {i} deviates {dev} m");
    }
    // Lines and polylines map point by point.
    let l = Curve::line(P2::new(0.01, 0.01), P2::new(0.04, 0.01)).unwrap();
    let l2 = l.transformed(&t).unwrap();
    assert!(close(l2.end(), t.apply(l.end()), 1e-15));
}

#[test]
fn composition_equals_successive_transforms() {
    let arc = Curve::arc_center(P2::new(0.0, 0.01), 0.02, deg(-20.0), deg(70.0), Cw).unwrap();
    let outer = Affine2::translate(P2::new(0.3, 0.1)).then(&Affine2::rotate(0.7, P2::zeros()));
    let inner = Affine2::mirror(0.2, P2::new(0.01, 0.0));
    let once = arc.transformed(&outer.then(&inner)).unwrap();
    let twice = arc
        .transformed(&inner)
        .unwrap()
        .transformed(&outer)
        .unwrap();
    let (c1, r1, s1, w1) = arc_parts(&once);
    let (c2, r2, s2, w2) = arc_parts(&twice);
    assert!(close(c1, c2, 1e-12) && (r1 - r2).abs() < 1e-15 && (w1 - w2).abs() < 1e-12);
    assert!((s1 - s2).rem_euclid(TAU).min((s2 - s1).rem_euclid(TAU)) < 1e-12);
}

#[test]
fn degenerate_transform_is_an_error() {
    let l = Curve::line(P2::zeros(), P2::new(0.03, 0.0)).unwrap();
    let t = Affine2::scale(0.0, 1.0, P2::zeros());
    assert_eq!(l.transformed(&t), Err(GeomError::DegenerateTransform));
    // A tiny but invertible scale that shrinks a line to nothing is a zero length.
    let tiny = Affine2::scale(1e-10, 1e-10, P2::zeros());
    assert_eq!(
        l.transformed(&tiny),
        Err(GeomError::ZeroLength { what: "line" })
    );
}
