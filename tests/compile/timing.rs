//! A cut's timing fits the arm: short cuts, which keep the skill's turns but get less
//! time for them, are slowed down until they are within the arm's speed and acceleration
//! limits; an explicit `speed` is kept as written (and left to the checks).

use carvec::compile::program::{compile, CompileOptions, DEFAULT_PERIOD};
use carvec::eval::evaluate_source;
use carvec::library::builtin::builtin_model;

const HEADER: &str = "units mm\nworkpiece surface_z=-18.2 origin=(400, -150) heading=0deg size=(300, 300)\nhome at=(400, 0, 250)\n";

fn compiled(cuts: &str) -> (Option<carvec::compile::program::Compiled>, Vec<String>) {
    let src = format!("{HEADER}{cuts}");
    let ev = evaluate_source("short.carve", &src, None);
    let drawing = ev.drawing.expect("a drawing");
    let opts = CompileOptions {
        period: DEFAULT_PERIOD,
        source: "short.carve".into(),
    };
    let (out, diags) = compile(&drawing, &opts);
    let errors = diags
        .iter()
        .filter(|d| d.is_error())
        .map(|d| format!("{}: {}", d.code.id, d.message))
        .collect();
    (out, errors)
}

#[test]
fn short_cuts_are_slowed_to_the_arms_limits() {
    let cuts = "cut line from (50, 50) to (58, 50)\n\
                cut line from (50, 80) to (62, 80)\n\
                cut line from (80, 40) to (80, 52)\n\
                cut arc center (150, 150) radius 10 from 0deg to 70deg ccw\n\
                cut arc center (200, 100) radius 6 from 90deg to -20deg cw\n";
    let (out, errors) = compiled(cuts);
    assert!(errors.is_empty(), "{errors:#?}");
    let out = out.expect("compiled");
    let model = builtin_model();
    let mut stretched = 0;
    for a in &out.cuts {
        let c = &model.library.components[a.component];
        // The demonstrated cutting speed, scaled to the drawn length.
        let proportional =
            (c.cut_end - c.cut_start) * c.duration.mean * a.length / c.cut_length.mean;
        let cutting = a.clock.cut_end() - a.clock.cut_start();
        assert!(cutting >= proportional * (1.0 - 1e-9), "cut {}", a.index);
        if cutting > proportional * 1.05 {
            stretched += 1;
            let f = a.slowed.expect("a slowed cut says so");
            assert!((cutting - proportional * f).abs() < 1e-9, "cut {}", a.index);
        } else {
            assert_eq!(a.slowed, None, "cut {}", a.index);
        }
    }
    assert!(
        stretched >= 3,
        "only {stretched} of the short cuts were slowed down"
    );
}

#[test]
fn cuts_of_demonstrated_length_keep_the_demonstrated_speed() {
    let (out, errors) = compiled("cut line from (50, 50) to (90, 60)\ncut arc center (150, 150) radius 30 from 0deg to 80deg ccw\n");
    assert!(errors.is_empty(), "{errors:#?}");
    let model = builtin_model();
    for a in &out.expect("compiled").cuts {
        let c = &model.library.components[a.component];
        let proportional =
            (c.cut_end - c.cut_start) * c.duration.mean * a.length / c.cut_length.mean;
        let cutting = a.clock.cut_end() - a.clock.cut_start();
        assert!(
            (cutting - proportional).abs() < 1e-9,
            "cut {}: {cutting} vs {proportional}",
            a.index
        );
        assert_eq!(a.slowed, None);
    }
}

#[test]
fn an_explicit_speed_is_kept_and_checked() {
    let (out, errors) = compiled("cut line from (50, 50) to (62, 50) with speed=20mm/s\n");
    assert!(out.is_none());
    assert!(
        errors
            .iter()
            .any(|e| ["E0716", "E0717", "E0744"].iter().any(|c| e.starts_with(c))),
        "{errors:#?}"
    );
}
