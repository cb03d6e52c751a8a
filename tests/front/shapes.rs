//! Shapes and lists in evaluation: `circle` and `bezier` become skill-sized strokes of
//! one statement, long lines and polygons split, `for p in [...]` and `pts[i]`.

use carvec::drawing::Drawing;
use carvec::eval::evaluate_source;
use carvec::geom::Curve;
use carvec::library::builtin::builtin_strokes;

const MM: f64 = 1e-3;

fn drawing(src: &str) -> Drawing {
    let ev = evaluate_source("test.carve", src, None);
    assert!(!ev.has_errors(), "{:#?}", ev.diagnostics);
    ev.drawing.expect("a drawing without errors")
}

fn codes(src: &str) -> Vec<&'static str> {
    let ev = evaluate_source("test.carve", src, None);
    ev.diagnostics.iter().map(|d| d.code.id).collect()
}

#[test]
fn a_loop_over_a_list_runs_once_per_item_in_order() {
    let d = drawing(
        "let starts = [(0, 0), (0, 40), (0, 80)]\nfor p in starts {\n  cut line from p to p + (30, 0)\n}\n",
    );
    let ys: Vec<f64> = d.cuts.iter().map(|c| c.curve.start().y / MM).collect();
    assert_eq!(ys.len(), 3);
    for (y, want) in ys.iter().zip([0.0, 40.0, 80.0]) {
        assert!((y - want).abs() < 1e-9);
    }
    // Items of any kind, and nested lists.
    let d = drawing(
        "for row in [[(0, 0), (30, 0)], [(0, 10), (25, 10)]] {\n  cut line from row[0] to row[1]\n}\n",
    );
    let lens: Vec<f64> = d.cuts.iter().map(|c| c.curve.length() / MM).collect();
    assert!((lens[0] - 30.0).abs() < 1e-9 && (lens[1] - 25.0).abs() < 1e-9);
}

#[test]
fn indexing_counts_from_zero_and_len_counts_items() {
    let d = drawing(
        "let pts = [(0, 0), (30, 0), (30, 30)]\nfor i in 0..len(pts) - 1 {\n  cut line from pts[i] to pts[i + 1]\n}\n",
    );
    assert_eq!(d.cuts.len(), 2);
    assert!((d.cuts[1].curve.end() - carvec::geom::P2::new(0.03, 0.03)).norm() < 1e-12);
    assert_eq!(
        codes("let pts = [(0, 0)]\ncut line from pts[0] to pts[1]\n"),
        ["E0213"]
    );
    assert_eq!(
        codes("let pts = [(0, 0)]\ncut line from pts[0] to pts[-1]\n"),
        ["E0213"]
    );
    assert_eq!(
        codes("let p = (1, 2)\ncut line from (0, 0) to (p[0], 3)\n"),
        ["E0214"]
    );
    assert_eq!(codes("for i in 3 {\n}\n"), ["E0214"]);
    assert_eq!(
        codes("let pts = [(0, 0)]\ncut line from pts[1mm] to (1, 1)\n"),
        ["E0206"]
    );
}

#[test]
fn a_circle_is_arcs_of_one_statement_that_close_with_an_overlap() {
    let d = drawing("cut circle center (100, 60) radius 30 from 90deg cw with plane_offset=-3\n");
    assert!(d.cuts.len() >= 3);
    let sizes = builtin_strokes();
    let mut swept = 0.0;
    for (k, c) in d.cuts.iter().enumerate() {
        assert_eq!(c.stroke, k);
        assert_eq!(c.span, d.cuts[0].span);
        assert!((c.overrides.plane_offset + 3.0 * MM).abs() < 1e-12);
        let Curve::Arc { radius, sweep, .. } = c.curve else {
            panic!("a circle's strokes are arcs: {:?}", c.curve);
        };
        assert!((radius - 30.0 * MM).abs() < 1e-12);
        assert!(sweep < 0.0, "cw");
        swept += sweep.abs();
    }
    // The strokes cover the turn and overlap by the stated length at each of the n joins.
    let overlap = d.cuts.len() as f64 * sizes.overlap / (30.0 * MM);
    assert!((swept - std::f64::consts::TAU - overlap).abs() < 1e-9);
    // The first stroke starts `overlap` before 90deg, on the circle.
    let first = d.cuts[0].curve.start();
    let back = sizes.overlap / (30.0 * MM);
    let want = carvec::geom::P2::new(
        0.1 + 0.03 * (90f64.to_radians() + back).cos(),
        0.06 + 0.03 * (90f64.to_radians() + back).sin(),
    );
    assert!((first - want).norm() < 1e-9);
}

#[test]
fn a_long_line_splits_and_a_short_one_stays_whole() {
    let d = drawing("cut line from (0, 0) to (30, 0)\ncut line from (0, 10) to (200, 10)\n");
    assert_eq!(d.cuts[0].stroke, 0);
    assert_eq!(
        d.cuts[0].curve,
        Curve::Line {
            from: [0.0, 0.0],
            to: [0.03, 0.0]
        }
    );
    let long: Vec<_> = d.cuts[1..].iter().collect();
    assert!(long.len() > 1);
    assert!(long.iter().all(|c| matches!(c.curve, Curve::Line { .. })));
    assert!((long.last().unwrap().curve.end().x - 0.2).abs() < 1e-12);
}

#[test]
fn a_bezier_becomes_lines_and_arcs_from_its_start_to_its_end() {
    let d = drawing("cut bezier [(0, 0), (20, 40), (60, 40), (80, 0)]\n");
    assert!(d.cuts.len() > 1);
    assert!(d
        .cuts
        .iter()
        .all(|c| matches!(c.curve, Curve::Line { .. } | Curve::Arc { .. })));
    assert!(d.cuts[0].curve.start().norm() < 1e-12);
    assert!((d.cuts.last().unwrap().curve.end() - carvec::geom::P2::new(0.08, 0.0)).norm() < 1e-9);
}

#[test]
fn shapes_follow_their_transform_blocks() {
    // A mirror turns a ccw circle into a cw one; a non-uniform scale makes it an ellipse.
    let d = drawing("mirror 0deg { cut circle center (50, 50) radius 30 }\n");
    assert!(d.cuts.iter().all(|c| c.curve.sweep() < 0.0));
    let d = drawing("scale (2, 1) { cut circle center (50, 50) radius 30 }\n");
    assert!(d.cuts.len() > 1);
    assert!(d
        .cuts
        .iter()
        .all(|c| matches!(c.curve, Curve::Polyline { .. })));
    // A Bezier's control points are mapped before it is fitted: translated, the strokes
    // are the translated strokes.
    let a = drawing("cut bezier [(0, 0), (20, 40), (60, 40), (80, 0)]\n");
    let b = drawing("translate (10, 5) { cut bezier [(0, 0), (20, 40), (60, 40), (80, 0)] }\n");
    assert_eq!(a.cuts.len(), b.cuts.len());
    for (x, y) in a.cuts.iter().zip(&b.cuts) {
        let d = y.curve.start() - x.curve.start();
        assert!((d - carvec::geom::P2::new(0.01, 0.005)).norm() < 1e-9);
    }
}

#[test]
fn bad_shapes_are_located_errors() {
    assert_eq!(codes("cut circle center (0, 0) radius 0\n"), ["E0307"]);
    assert_eq!(codes("cut circle center (0, 0) radius -5\n"), ["E0307"]);
    assert_eq!(codes("cut bezier [(0, 0), (1, 1), (2, 0)]\n"), ["E0310"]);
    assert_eq!(codes("cut bezier (0, 0)\n"), ["E0206"]);
    assert_eq!(codes("cut circle center (0, 0) radius 10 cww\n"), ["E0108"]);
    assert_eq!(
        codes("cut bezier [(1, 1), (1, 1), (1, 1), (1, 1)]\n"),
        ["E0302"]
    );
}

/// The figures `docs/language/geometry.md` quotes for the split, computed here.
#[test]
fn the_geometry_page_quotes_the_stroke_sizes() {
    let page = std::fs::read_to_string("docs/language/geometry.md").expect("geometry.md");
    let s = builtin_strokes();
    let mm = |x: f64| format!("{:.1}", x / MM);
    let deg = |x: f64| format!("{:.1}°", x.to_degrees());
    let bands: Vec<String> = s
        .line_bands
        .iter()
        .map(|&(lo, hi)| format!("{}–{} mm", mm(lo), mm(hi)))
        .collect();
    let line = |len: f64| {
        let d = drawing(&format!("cut line from (0, 0) to ({len}, 0)\n"));
        d.cuts
            .iter()
            .map(|c| mm(c.curve.length()))
            .collect::<Vec<_>>()
    };
    let circle = |r: f64| {
        let d = drawing(&format!("cut circle center (100, 100) radius {r}\n"));
        let sweeps: Vec<String> = d
            .cuts
            .iter()
            .skip(1)
            .map(|c| {
                format!(
                    "{:.0}°",
                    (c.curve.sweep() - s.overlap / (r * MM)).to_degrees()
                )
            })
            .collect();
        (d.cuts.len(), sweeps[0].clone())
    };
    let hundred = line(100.0);
    assert_eq!(hundred.len(), 3);
    let lines_190 = line(190.0);
    let long_190 = lines_190
        .iter()
        .filter(|l| l.parse::<f64>().unwrap() > 45.0)
        .count();
    let figures = [
        bands.join(" and "),
        format!(
            "{} counter-clockwise, {} clockwise",
            deg(s.arc_sweep[0]),
            deg(s.arc_sweep[1])
        ),
        format!(
            "{} counter-clockwise, {} clockwise",
            deg(s.arc_max_sweep[0]),
            deg(s.arc_max_sweep[1])
        ),
        format!("| {} mm |", mm(s.arc_max_length)),
        format!("| {} mm |", (s.overlap / MM).round()),
        format!(
            "one stroke of {} mm and two of {} mm",
            hundred[0], hundred[1]
        ),
        format!(
            "a 190 mm line is {} long strokes and {} short",
            ["zero", "one", "two", "three", "four"][long_190],
            ["zero", "one", "two", "three", "four"][lines_190.len() - long_190]
        ),
        format!("a line up to {} mm", mm(s.line_max())),
        format!(
            "circle of 30 mm radius is {} arcs of {}",
            ["", "", "", "three", "four", "five"][circle(30.0).0],
            circle(30.0).1
        ),
        format!(
            "one of 60 mm radius {} of {}",
            ["", "", "", "three", "four", "five", "six"][circle(60.0).0],
            circle(60.0).1
        ),
        format!(
            "within **{:.2} mm** of it",
            carvec::geom::bezier::BEZIER_TOLERANCE / MM
        ),
        format!(
            "more than **{:.0}°** is a corner",
            carvec::geom::split::CORNER_ANGLE.to_degrees()
        ),
    ];
    let missing: Vec<&String> = figures
        .iter()
        .filter(|f| !page.contains(f.as_str()))
        .collect();
    assert!(missing.is_empty(), "geometry.md does not say: {missing:#?}");
}
