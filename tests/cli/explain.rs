//! `carvec explain`: the table (snapshot), the JSON form parsed back and checked, exit
//! codes.

use serde_json::Value;

use crate::common::carvec;

fn explain_json(file: &str) -> Value {
    let (code, out, err) = carvec(&["explain", file, "--json"]);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).expect("explain --json prints JSON")
}

#[test]
fn table_of_the_rope_example() {
    let (code, out, err) = carvec(&["explain", "examples/rope.carve"]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.contains('\u{1b}'), "no colour off a terminal");
    insta::assert_snapshot!("rope_table", out);
}

#[test]
fn table_flags_forced_and_out_of_distribution_cuts() {
    let (code, out, err) = carvec(&["explain", "tests/fixtures/explain/mixed.carve"]);
    assert_eq!(code, 0, "warnings only: {err}");
    assert!(err.contains("W0701"), "{err}");
    insta::assert_snapshot!("mixed_table", out);
}

#[test]
fn slowed_cuts_are_marked_and_counted() {
    let (code, out, err) = carvec(&["explain", "tests/fixtures/explain/short.carve"]);
    assert_eq!(code, 0, "{err}");
    insta::assert_snapshot!("short_table", out);
    let json = explain_json("tests/fixtures/explain/short.carve");
    let slowed: Vec<Option<f64>> = json["cuts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["slowed"].as_f64())
        .collect();
    assert!(slowed[0].is_some_and(|f| f > 1.0), "{slowed:?}");
    assert!(slowed[1].is_some_and(|f| f > 1.0), "{slowed:?}");
    assert_eq!(slowed[2], None);
    assert_eq!(json["summary"]["slowed"], 2);
}

fn num(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

/// Checks the facts every explanation must hold for `file`, whose drawing has
/// `expected_cuts` cuts with the given `samples` each.
fn check_json(file: &str, samples: &[usize]) -> Value {
    let e = explain_json(file);
    assert_eq!(e["version"], 1);
    let cuts = e["cuts"].as_array().unwrap();
    assert_eq!(cuts.len(), samples.len(), "one entry per cut");
    let d = e["state_layout"].as_array().unwrap().len();
    let l = e["basis_count"].as_u64().unwrap() as usize;
    let skills = e["skills"].as_array().unwrap();
    for (i, c) in cuts.iter().enumerate() {
        assert_eq!(c["index"].as_u64().unwrap() as usize, i);
        let scores = c["scores"].as_array().unwrap();
        assert_eq!(scores.len(), skills.len());
        let total: f64 = scores.iter().map(|s| num(&s["posterior"])).sum();
        assert!(
            (total - 1.0).abs() < 1e-9,
            "cut {i}: posteriors sum to {total}"
        );
        let obs = &c["observations"];
        assert_eq!(obs["phase"].as_array().unwrap().len(), samples[i]);
        assert_eq!(obs["local"].as_array().unwrap().len(), samples[i]);
        // The first observation is the local frame's origin.
        let first = &obs["local"][0];
        assert!(num(&first[0]).abs() < 1e-12 && num(&first[1]).abs() < 1e-12);
        assert_eq!(c["weights"].as_array().unwrap().len(), d * l, "D·L weights");
        // The flag is the recognised skill's log-likelihood against its threshold.
        let rec = c["recognised"].as_str().unwrap();
        let k = skills.iter().position(|s| s["name"] == rec).unwrap();
        let ll = num(&scores[k]["log_likelihood"]);
        let threshold = num(&skills[k]["ood_threshold"]);
        assert_eq!(c["out_of_distribution"].as_bool().unwrap(), ll < threshold);
        // The chosen skill's posterior is the one reported.
        let used = c["skill"].as_str().unwrap();
        let u = skills.iter().position(|s| s["name"] == used).unwrap();
        assert_eq!(num(&c["posterior"]), num(&scores[u]["posterior"]));
        if !c["forced"].as_bool().unwrap() {
            assert_eq!(used, rec);
        }
        // Frames: unit axes; the base frame is the workpiece one lifted to the surface.
        for f in ["workpiece", "base"] {
            for axis in ["x_axis", "y_axis", "z_axis"] {
                let a = &c["frame"][f][axis];
                let n: f64 = (0..3).map(|j| num(&a[j]).powi(2)).sum::<f64>().sqrt();
                assert!((n - 1.0).abs() < 1e-9, "{f} {axis} has length {n}");
            }
        }
        assert!(num(&c["duration"]) > num(&c["cutting_time"]));
    }
    e
}

#[test]
fn json_of_the_rope_example() {
    let e = check_json("examples/rope.carve", &[50; 24]);
    assert_eq!(e["summary"]["forced"], 6);
    assert_eq!(e["summary"]["out_of_distribution"], 0);
    // The base frame sits at the header's surface height.
    let z = num(&e["cuts"][0]["frame"]["base"]["origin"][2]);
    assert!((z + 0.0182).abs() < 1e-12, "{z}");
}

#[test]
fn json_of_a_program_with_an_odd_cut() {
    let e = check_json("tests/fixtures/explain/mixed.carve", &[50, 30, 50, 50]);
    let ood: Vec<bool> = e["cuts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["out_of_distribution"].as_bool().unwrap())
        .collect();
    assert_eq!(ood, [false, false, true, false]);
    assert_eq!(e["cuts"][1]["forced"], true);
    assert_eq!(e["cuts"][1]["skill"], "straight_long");
    assert_eq!(e["summary"]["out_of_distribution"], 1);
}

#[test]
fn exit_codes() {
    let (code, out, err) = carvec(&["explain", "tests/ui/eval_dimension_mismatch.carve"]);
    assert_eq!(code, 1, "front-end errors");
    assert!(out.is_empty() && err.contains("E0204"), "{out}{err}");
    let (code, _, err) = carvec(&["explain", "tests/ui/no_such_file.carve"]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot read"), "{err}");
    let (code, _, _) = carvec(&["explain"]);
    assert_eq!(code, 2, "usage error");
}

#[test]
fn unknown_skill_is_an_error_and_the_other_cuts_are_explained() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("unknown.carve");
    std::fs::write(
        &file,
        format!("units mm\nskills \"{}/stdlib/skills/default.json\"\ncut line from (0, 0) to (26, 0)\ncut line from (0, 10) to (26, 10) with skill=straight_lng\n", env!("CARGO_MANIFEST_DIR")),
    )
    .unwrap();
    let (code, out, err) = carvec(&["explain", file.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(
        err.contains("E0701") && err.contains("straight_long"),
        "{err}"
    );
    assert!(
        out.contains("not adapted (see the errors above): cut 1"),
        "{out}"
    );
}
