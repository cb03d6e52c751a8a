//! Every example program and every standard pattern evaluates cleanly, and its lowered
//! drawing matches its snapshot.
//!
//! Examples are the files in `examples/` (the helpers in `examples/parts/` are used by
//! them). Standard patterns are run with the call in their doc comment's
//! `Example: \`...\`` line; when that line says how many cuts the call carves ("carves
//! 40 cuts") or how large it is ("over about 162 × 56 mm"), the drawing must agree, so
//! the documentation cannot drift from the code. Snapshots print lengths in millimetres
//! and angles in degrees rounded to 1e-4.

use crate::std_examples::{documented_patterns, example_call};
use carvec::drawing::{Cut, Drawing};
use carvec::eval::{evaluate_path, evaluate_source, Evaluated};
use carvec::geom::{Aabb, Curve};
use std::fmt::Write;
use std::path::Path;

/// A number rounded to 4 decimals, without `-0`.
fn r4(x: f64) -> String {
    let v = (x * 1e4).round() / 1e4;
    format!("{:.4}", if v == 0.0 { 0.0 } else { v })
}

fn mm(x: f64) -> String {
    r4(x * 1e3)
}

fn pt(p: [f64; 2]) -> String {
    format!("({}, {})", mm(p[0]), mm(p[1]))
}

fn render_cut(i: usize, c: &Cut, out: &mut String) {
    let geom = match &c.curve {
        Curve::Line { from, to } => format!("line {} -> {}", pt(*from), pt(*to)),
        Curve::Arc {
            center,
            radius,
            start,
            sweep,
        } => format!(
            "arc center {} radius {} start {}deg sweep {}deg",
            pt(*center),
            mm(*radius),
            r4(start.to_degrees()),
            r4(sweep.to_degrees())
        ),
        Curve::Polyline { points } => {
            let ps: Vec<String> = points.iter().map(|p| pt(*p)).collect();
            format!("polyline [{}]", ps.join(", "))
        }
    };
    let o = &c.overrides;
    let chain: Vec<&str> = c.call_chain.iter().map(|f| f.pattern.as_str()).collect();
    let _ = writeln!(
        out,
        "{i:4} {geom} | offset {} tilt {} samples {}{}{}{}",
        mm(o.plane_offset),
        r4(o.tool_tilt.to_degrees()),
        o.samples,
        o.skill
            .as_ref()
            .map(|s| format!(" skill {s}"))
            .unwrap_or_default(),
        o.speed
            .map(|v| format!(" speed {}", mm(v)))
            .unwrap_or_default(),
        if chain.is_empty() {
            String::new()
        } else {
            format!(" | via {}", chain.join(" > "))
        }
    );
}

/// The drawing as text: the settings (SI values rounded in their display units), then
/// one line per cut.
fn render(d: &Drawing) -> String {
    let s = &d.settings;
    let mut out = String::new();
    let w = &s.workpiece;
    let _ = writeln!(out, "units {:?}, skills {:?}", s.units, s.skills);
    let start = s.robot.start.as_ref().map_or("-".into(), |q| {
        let q: Vec<String> = q.iter().map(|v| r4(v.to_degrees())).collect();
        format!("({})deg", q.join(", "))
    });
    let _ = writeln!(out, "robot {} start {start}", s.robot.model);
    let _ = writeln!(
        out,
        "workpiece surface_z {} origin {} heading {}deg size {} thickness {}",
        mm(w.surface_z),
        pt(w.origin),
        r4(w.heading.to_degrees()),
        w.size.map(pt).unwrap_or_else(|| "-".into()),
        mm(w.thickness)
    );
    let t = &s.travel;
    let _ = writeln!(
        out,
        "travel safe_z {} speed {}mm/s clearance {}",
        mm(t.safe_z),
        mm(t.speed),
        mm(t.clearance)
    );
    let home = s
        .home
        .map(|h| format!("({}, {}, {})", mm(h[0]), mm(h[1]), mm(h[2])))
        .unwrap_or_else(|| "-".into());
    let _ = writeln!(out, "home {home}");
    let l = &s.limits;
    let _ = writeln!(
        out,
        "limits max_depth {} max_tilt {}deg max_speed {}mm/s max_accel {}",
        mm(l.max_depth),
        r4(l.max_tilt.to_degrees()),
        mm(l.max_speed),
        r4(l.max_accel)
    );
    let tool = &s.tool;
    let _ = writeln!(
        out,
        "tool {:?} tcp_pitch {}deg tcp_distance {} tcp_spin {}deg mass {}kg com ({}, {}, {})",
        tool.name,
        r4(tool.tcp_pitch.to_degrees()),
        mm(tool.tcp_distance),
        r4(tool.tcp_spin.to_degrees()),
        r4(tool.mass),
        mm(tool.com[0]),
        mm(tool.com[1]),
        mm(tool.com[2])
    );
    let dft = Cut {
        curve: Curve::Line {
            from: [0.0, 0.0],
            to: [0.0, 0.0],
        },
        overrides: s.defaults.clone(),
        span: d.cuts.first().map(|c| c.span).unwrap_or_default(),
        call_chain: vec![],
        stroke: 0,
    };
    let mut defaults = String::new();
    render_cut(0, &dft, &mut defaults);
    let defaults = defaults
        .split(" | ")
        .nth(1)
        .unwrap_or("")
        .trim()
        .to_string();
    let _ = writeln!(out, "set {defaults}");
    let _ = writeln!(out, "{} cuts", d.cuts.len());
    for (i, c) in d.cuts.iter().enumerate() {
        render_cut(i, c, &mut out);
    }
    out
}

/// The drawing of a clean evaluation; any diagnostic fails the test, listed.
fn clean(name: &str, e: Evaluated) -> Drawing {
    let listed: Vec<String> = e
        .diagnostics
        .iter()
        .map(|d| {
            let f = e.sources.get(d.span.file);
            let (line, col) = f.line_col(d.span.start as usize);
            format!("{}:{}:{}: {}", f.name, line, col, d.message)
        })
        .collect();
    assert!(listed.is_empty(), "{name}:\n{}", listed.join("\n"));
    e.drawing.expect("a clean evaluation has a drawing")
}

fn bbox(d: &Drawing) -> Aabb {
    let mut b = d.cuts[0].curve.bounding_box();
    for c in &d.cuts[1..] {
        b = b.union(&c.curve.bounding_box());
    }
    b
}

#[test]
fn examples_evaluate_cleanly() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "carve"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 6, "examples missing: {paths:?}");
    for p in paths {
        let stem = p.file_stem().unwrap().to_string_lossy().to_string();
        let d = clean(&stem, evaluate_path(&p));
        assert!(!d.cuts.is_empty(), "{stem} carves nothing");
        insta::assert_snapshot!(format!("example_{stem}"), render(&d));
    }
}

/// The number after `word` in `text`, e.g. `carves 40 cuts`.
fn number_after(text: &str, word: &str) -> Option<f64> {
    let rest = &text[text.find(word)? + word.len()..];
    let tok = rest.split_whitespace().next()?;
    tok.trim_end_matches([',', '.'])
        .replace(',', "")
        .parse()
        .ok()
}

#[test]
fn standard_patterns_run_their_documented_examples() {
    let mut count = 0;
    for (module, src) in carvec::stdlib::MODULES {
        for (name, doc) in documented_patterns(src) {
            let call = example_call(&doc)
                .unwrap_or_else(|| panic!("std/{module} `{name}`: no `Example: ` in its doc"));
            assert!(
                call.starts_with(&format!("{name}(")),
                "{name}: example {call}"
            );
            let program = format!("units mm\nuse \"std/{module}\"\n{call}\n");
            let label = format!("std/{module}: {call}");
            let d = clean(
                &label,
                evaluate_source(&format!("{name}.carve"), &program, None),
            );
            let example = &doc[doc.find("Example: `").unwrap()..];
            if let Some(n) = number_after(example, "carves") {
                assert_eq!(d.cuts.len() as f64, n, "{label}: the doc says {n} cuts");
            }
            let over =
                number_after(example, "over about").or_else(|| number_after(example, "over"));
            if let Some(w) = over {
                let b = bbox(&d);
                let (bw, bh) = ((b.max[0] - b.min[0]) * 1e3, (b.max[1] - b.min[1]) * 1e3);
                let near = |a: f64, b: f64| (a - b).abs() <= 1.0_f64.max(0.02 * b);
                let h = number_after(example, "×");
                assert!(
                    near(bw, w) && h.is_none_or(|h| near(bh, h)),
                    "{label}: the doc says about {w} × {} mm, the cuts span {bw:.1} × {bh:.1} mm",
                    h.map(|h| h.to_string()).unwrap_or_else(|| "-".into())
                );
            }
            insta::assert_snapshot!(format!("std_{module}_{name}"), render(&d));
            count += 1;
        }
    }
    assert!(count >= 15, "only {count} standard patterns");
}

#[test]
fn the_standard_library_page_describes_every_pattern() {
    let page = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/language/standard-library.md"),
    )
    .unwrap();
    for (module, src) in carvec::stdlib::MODULES {
        assert!(
            page.contains(&format!("## std/{module}\n")),
            "docs/language/standard-library.md has no section for std/{module}"
        );
        for (name, _) in documented_patterns(src) {
            assert!(
                page.contains(&format!("### {name}\n")) && page.contains(&format!("`{name}(")),
                "docs/language/standard-library.md does not describe `{name}` of std/{module}"
            );
        }
    }
}
