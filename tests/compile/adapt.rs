//! Adapting drawn cuts with the built-in library: the cutting segment follows the drawing,
//! the path is placed on the board, the adjustments do what they say.

use carvec::compile::adapt::{adapt_cut, AdaptError};
use carvec::eval::evaluate_source;
use carvec::library::builtin::builtin_model;
use nalgebra::Vector3;

fn drawing(src: &str) -> carvec::drawing::Drawing {
    let ev = evaluate_source("test.carve", src, None);
    assert!(ev.diagnostics.is_empty(), "{:?}", ev.diagnostics);
    ev.drawing.unwrap()
}

const HEADER: &str = "units mm\nworkpiece surface_z=-18.2 origin=(480, -90) heading=30deg\n";

#[test]
fn cutting_segment_follows_the_drawing_within_half_a_millimetre() {
    let d = drawing(&format!(
        "{HEADER}cut line from (0, 0) to (30, 10)\ncut line from (0, 20) to (60, 20)\n\
         cut arc center (50, 50) radius 30 from 180deg to 90deg cw\n\
         cut arc from (100, 0) to (120, 20) radius 20 ccw\n"
    ));
    let model = builtin_model();
    let expected = ["straight_short", "straight_long", "arc_cw", "arc_ccw"];
    for (i, cut) in d.cuts.iter().enumerate() {
        let a = adapt_cut(cut, i, &d.settings, model).unwrap();
        assert_eq!(model.library.components[a.component].name, expected[i]);
        assert!(
            a.deviation < 0.5e-3,
            "cut {i}: {} mm off the drawing",
            a.deviation * 1e3
        );
        // The cutting part of the path, in the board plane of the robot base frame, lies
        // within 0.5 mm of the drawn curve placed on the board.
        let place = carvec::compile::adapt::workpiece_frame(&d.settings);
        let curve = &cut.curve;
        let drawn: Vec<Vector3<f64>> = (0..=400)
            .map(|j| {
                let p = curve.point_at(curve.length() * j as f64 / 400.0);
                place * nalgebra::Point3::new(p.x, p.y, 0.0)
            })
            .map(|p| p.coords)
            .collect();
        for (t, pose) in a.path.times.iter().zip(&a.path.poses) {
            if *t < a.path.cut_start || *t > a.path.cut_end {
                continue;
            }
            let dmin = drawn
                .iter()
                .map(|q| (q.xy() - pose.position.xy()).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(
                dmin < 0.5e-3,
                "cut {i} at t = {t}: {} mm from the drawing",
                dmin * 1e3
            );
        }
        for p in &a.path.poses {
            assert!((p.orientation.norm() - 1.0).abs() < 1e-9);
        }
        assert!(
            a.depth > 0.0 && a.depth < 3e-3,
            "depth {} mm",
            a.depth * 1e3
        );
    }
}

#[test]
fn plane_offset_lowers_the_path_and_tool_tilt_steepens_it() {
    let base = drawing(&format!("{HEADER}cut line from (0, 0) to (30, 0)\n"));
    let adjusted = drawing(&format!(
        "{HEADER}cut line from (0, 0) to (30, 0) with plane_offset=-5, tool_tilt=4deg\n"
    ));
    let model = builtin_model();
    let a = adapt_cut(&base.cuts[0], 0, &base.settings, model).unwrap();
    let b = adapt_cut(&adjusted.cuts[0], 0, &adjusted.settings, model).unwrap();
    assert!((b.depth - a.depth - 5e-3).abs() < 1e-9);
    let mid = a.path.poses.len() / 2;
    let shaft_angle = |p: &carvec::motion::Pose| {
        let z = p.orientation * Vector3::z();
        (-z.z).asin() // angle of the shaft below the horizontal
    };
    let steeper = shaft_angle(&b.path.poses[mid]) - shaft_angle(&a.path.poses[mid]);
    assert!(
        (steeper - 4f64.to_radians()).abs() < 0.2f64.to_radians(),
        "{}",
        steeper.to_degrees()
    );
}

#[test]
fn unknown_skill_override_is_reported() {
    // With a library file the front end cannot check the name (with the built-in one
    // it does: tests/ui/eval_unknown_skill.carve); adapting finds it.
    let d = drawing(&format!(
        "{HEADER}skills \"{}/stdlib/skills/default.json\"\n\
         cut line from (0, 0) to (30, 0) with skill=gouge_push\n",
        env!("CARGO_MANIFEST_DIR")
    ));
    let e = adapt_cut(&d.cuts[0], 0, &d.settings, builtin_model()).unwrap_err();
    assert_eq!(e, AdaptError::UnknownSkill("gouge_push".into()));
}
