//! `carvec preview`: the SVG parses, has one cut path per cut, the cut numbers and one
//! travel per gap; the simulated grooves are outlined their width apart; failing cuts are
//! marked; bad input writes nothing.

use std::path::Path;

use crate::common::carvec;

fn preview(file: &str, out: &Path) -> (i32, String) {
    let (code, _, err) = carvec(&["preview", file, "-o", out.to_str().unwrap()]);
    (code, err)
}

/// Elements whose `class` attribute contains the word `class`.
fn with_class<'a>(doc: &'a roxmltree::Document, class: &str) -> Vec<roxmltree::Node<'a, 'a>> {
    doc.descendants()
        .filter(|n| {
            n.attribute("class")
                .is_some_and(|c| c.split(' ').any(|w| w == class))
        })
        .collect()
}

fn data_cut(n: &roxmltree::Node) -> usize {
    n.attribute("data-cut").unwrap().parse().unwrap()
}

#[test]
fn rope_preview_has_every_cut_number_and_travel() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rope.svg");
    let (code, err) = preview("examples/rope.carve", &out);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&out).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("the SVG is XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let cuts = with_class(&doc, "cut");
    let indices: Vec<usize> = cuts.iter().map(data_cut).collect();
    assert_eq!(
        indices,
        (0..24).collect::<Vec<_>>(),
        "one cut group per cut"
    );
    for c in &cuts {
        assert!(
            c.children().any(|n| n.attribute("class") == Some("depth")),
            "cut {} has a path in the wood",
            data_cut(c)
        );
    }
    let numbers: Vec<String> = with_class(&doc, "cut-number")
        .iter()
        .map(|n| n.text().unwrap().to_string())
        .collect();
    assert_eq!(numbers, (0..24).map(|i| i.to_string()).collect::<Vec<_>>());
    let travel: Vec<(String, String)> = with_class(&doc, "travel")
        .iter()
        .map(|n| {
            (
                n.attribute("data-from").unwrap().to_string(),
                n.attribute("data-to").unwrap().to_string(),
            )
        })
        .collect();
    let gaps: Vec<(String, String)> = (0..23)
        .map(|i| (i.to_string(), (i + 1).to_string()))
        .collect();
    assert_eq!(travel, gaps, "one travel per gap between consecutive cuts");
    assert_eq!(with_class(&doc, "home").len(), 2, "from and back to home");
    assert!(with_class(&doc, "failing").is_empty());
    assert_eq!(with_class(&doc, "board").len(), 1);
    // Deterministic bytes.
    let again = dir.path().join("again.svg");
    assert_eq!(preview("examples/rope.carve", &again).0, 0);
    assert_eq!(std::fs::read(&again).unwrap(), text.as_bytes());
}

#[test]
fn failing_cuts_are_previewed_and_marked() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("deep.svg");
    let (code, err) = preview("tests/fixtures/preview/too_deep.carve", &out);
    assert_eq!(code, 1, "the program has errors: {err}");
    assert!(err.contains("too_deep"), "{err}");
    let text = std::fs::read_to_string(&out).expect("the preview is still written");
    let doc = roxmltree::Document::parse(&text).unwrap();
    assert_eq!(with_class(&doc, "cut").len(), 24);
    let failing: Vec<usize> = with_class(&doc, "failing")
        .iter()
        .filter(|n| n.tag_name().name() == "g")
        .map(data_cut)
        .collect();
    assert_eq!(failing, [0, 1, 16, 17], "the deep end strands");
    let labels: Vec<String> = with_class(&doc, "cut-number")
        .iter()
        .filter(|n| failing.contains(&data_cut(n)))
        .map(|n| n.text().unwrap().to_string())
        .collect();
    assert!(
        labels.iter().all(|l| l.ends_with(": too_deep")),
        "{labels:?}"
    );
    // The travel is still shown: it comes from the motion built without stopping.
    assert_eq!(with_class(&doc, "travel").len(), 23);
}

#[test]
fn cuts_the_arm_cannot_carry_are_marked_with_what_stops_them() {
    let dir = tempfile::tempdir().unwrap();
    // The preview of a failing fixture (written all the same), its errors and cut labels.
    let failing = |fixture: &str| -> (String, String, Vec<String>) {
        let out = dir.path().join("failing.svg");
        let (code, err) = preview(fixture, &out);
        assert_eq!(code, 1, "the program has errors: {err}");
        let text = std::fs::read_to_string(&out).expect("the preview is still written");
        let doc = roxmltree::Document::parse(&text).unwrap();
        let labels = with_class(&doc, "cut-number")
            .iter()
            .map(|n| n.text().unwrap().to_string())
            .collect();
        assert!(
            with_class(&doc, "travel").is_empty(),
            "no plan, so no travel"
        );
        (err, text, labels)
    };
    let (err, text, labels) = failing("tests/compile_ui/check_joint_limit.carve");
    assert!(err.contains("E0741") && !err.contains("E0745"), "{err}");
    // The second cut is carried: numbered without a reason.
    assert_eq!(labels, ["0: joint_position", "1"]);
    assert!(text.contains("the arm cannot carry 1 cut: no travel shown"));
    // A singular posture is marked as such.
    let (err, _, labels) = failing("tests/compile_ui/check_singular.carve");
    assert!(err.contains("E0745"), "{err}");
    assert_eq!(labels, ["0: singular"]);
}

#[test]
fn a_cut_that_does_not_adapt_is_marked() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("unknown.carve");
    std::fs::write(
        &file,
        format!("units mm\nskills \"{}/stdlib/skills/default.json\"\ncut line from (0, 0) to (26, 0)\ncut line from (0, 10) to (26, 10) with skill=nope\n", env!("CARGO_MANIFEST_DIR")),
    )
    .unwrap();
    let out = dir.path().join("unknown.svg");
    let (code, err) = preview(file.to_str().unwrap(), &out);
    assert_eq!(code, 1);
    assert!(err.contains("E0701"), "{err}");
    let text = std::fs::read_to_string(&out).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let failing: Vec<usize> = with_class(&doc, "failing")
        .iter()
        .filter(|n| n.tag_name().name() == "g")
        .map(data_cut)
        .collect();
    assert_eq!(failing, [1]);
    assert!(text.contains("1: not adapted"));
}

#[test]
fn bad_input_writes_nothing_and_keeps_an_existing_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.svg");
    let (code, err) = preview("tests/ui/eval_dimension_mismatch.carve", &out);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("E0204"), "{err}");
    assert!(!out.exists(), "nothing written on front-end errors");
    std::fs::write(&out, "old").unwrap();
    let (code, _) = preview("tests/ui/eval_dimension_mismatch.carve", &out);
    assert_eq!(code, 1);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "old");
    let (code, err) = preview("tests/ui/no_such_file.carve", &out);
    assert_eq!(code, 2, "{err}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "old");
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "no stray files"
    );
    let missing = dir.path().join("no/such/dir/out.svg");
    let (code, err) = preview("examples/rope.carve", &missing);
    assert_eq!(code, 2, "I/O error: {err}");
    assert!(err.contains("cannot write"), "{err}");
}

/// The points of a polyline, `(x, y)` in SVG pixels.
fn polyline(n: &roxmltree::Node) -> Vec<(f64, f64)> {
    n.attribute("points")
        .unwrap()
        .split(' ')
        .map(|p| {
            let (x, y) = p.split_once(',').unwrap();
            (x.parse().unwrap(), y.parse().unwrap())
        })
        .collect()
}

#[test]
fn groove_outlines_are_the_simulated_grooves_edges() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("rope.svg");
    let (code, err) = preview("examples/rope.carve", &out);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&out).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    assert!(
        text.contains(">groove edge (simulated)</text>"),
        "a legend entry"
    );
    // The board, 220 × 70 mm: SVG pixels to workpiece millimetres.
    let board = with_class(&doc, "board")[0];
    let a = |k: &str| -> f64 { board.attribute(k).unwrap().parse().unwrap() };
    let s = a("width") / 220.0;
    assert!((a("height") / 70.0 - s).abs() < 1e-3);
    let mm = |(x, y): (f64, f64)| ((x - a("x")) / s, 70.0 - (y - a("y")) / s);
    let (code, json, err) = carvec(&["simulate", "examples/rope.carve", "--json"]);
    assert_eq!(code, 0, "{err}");
    let sim: serde_json::Value = serde_json::from_str(&json).unwrap();
    for c in with_class(&doc, "cut") {
        let k = data_cut(&c);
        let edges: Vec<(String, Vec<(f64, f64)>)> = c
            .children()
            .filter(|n| n.attribute("class") == Some("groove-edge"))
            .map(|n| {
                let side = n.attribute("data-side").unwrap().to_string();
                (side, polyline(&n).into_iter().map(mm).collect())
            })
            .collect();
        let side = |name: &str| -> Vec<(f64, f64)> {
            edges
                .iter()
                .filter(|(s, _)| s == name)
                .flat_map(|(_, p)| p.iter().copied())
                .collect()
        };
        let (left, right) = (side("left"), side("right"));
        assert!(!left.is_empty() && !right.is_empty(), "cut {k} outlined");
        // The fillets (cuts 18 to 23) run along +x: their left edge is above their
        // right one by the groove's width, in the middle third of the cut.
        if k >= 18 {
            let x0 = left.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
            let x1 = left.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
            let middle = |pts: &[(f64, f64)]| -> f64 {
                let ys: Vec<f64> = pts
                    .iter()
                    .filter(|p| p.0 > x0 + (x1 - x0) / 3.0 && p.0 < x1 - (x1 - x0) / 3.0)
                    .map(|p| p.1)
                    .collect();
                ys.iter().sum::<f64>() / ys.len() as f64
            };
            let width = middle(&left) - middle(&right);
            // Between the groove's mean width (its tapering ends included) and its
            // largest, as `carvec simulate` measures them.
            let w = |f: &str| sim["cuts"][k][f].as_f64().unwrap() * 1e3;
            let (mean, widest) = (w("width_mean"), w("width_max"));
            assert!(
                width > mean - 0.2 && width < widest + 0.2,
                "cut {k}: {width} vs {mean} to {widest} mm"
            );
        }
    }
    let (code, _, err) = carvec(&[
        "preview",
        "examples/rope.carve",
        "-o",
        out.to_str().unwrap(),
        "--no-grooves",
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(!text.contains("groove-edge") && !text.contains("groove edge"));
}
