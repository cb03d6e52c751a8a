//! The `check` and `cuts` commands: exit codes, output streams and formats.

use crate::common::carvec;

#[test]
fn check_exit_codes() {
    let (code, _, err) = carvec(&["check", "examples/rope.carve"]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = carvec(&["check", "tests/ui/eval_dimension_mismatch.carve"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("E0204") && !err.contains('\u{1b}'),
        "no colour off a terminal: {err}"
    );
    let (code, _, err) = carvec(&["check", "tests/ui/no_such_file.carve"]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot read"), "{err}");
    let (code, _, _) = carvec(&["check"]);
    assert_eq!(code, 2, "usage error");
}

#[test]
fn check_json_is_one_object_per_line_on_stdout() {
    let (code, out, _) = carvec(&[
        "check",
        "tests/ui/eval_unknown_setting.carve",
        "--message-format",
        "json",
    ]);
    assert_eq!(code, 1);
    let lines: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).expect("json"))
        .collect();
    assert_eq!(lines.len(), 3);
    assert_eq!(lines[0]["code"], "E0403");
    assert_eq!(lines[0]["location"]["line"], 2);
    assert_eq!(lines[0]["help"], "did you mean `surface_z`?");
}

#[test]
fn cuts_table_and_json() {
    let (code, out, err) = carvec(&["cuts", "examples/rope.carve"]);
    assert_eq!(code, 0, "{err}");
    let first = out.lines().next().expect("a header line");
    for col in [
        "#",
        "line",
        "kind",
        "start (mm)",
        "length mm",
        "sweep deg",
        "plane mm",
        "tilt deg",
        "skill",
        "samples",
        "patterns",
    ] {
        assert!(first.contains(col), "missing column {col}: {first}");
    }
    // The rope's strands ask for their width: the plane is solved by the compile.
    let strand = out.lines().nth(1).expect("a first cut");
    assert!(strand.contains(" width=9.000 "), "{strand}");
    let (code, out, err) = carvec(&["cuts", "examples/rope.carve", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let cut = &v["cuts"][0];
    let m = cut["overrides"]["samples"].as_u64().expect("samples") as usize;
    assert_eq!(
        cut["observations"]["local"]
            .as_array()
            .expect("local")
            .len(),
        m
    );
    assert!(cut["observations"]["frame"]["y_axis"].is_array());
    // The local frame is averaged over the library's window, as the compile does.
    let window = carvec::library::builtin::builtin_model()
        .library
        .preparation
        .frame_window_length;
    assert_eq!(v["frame_window"].as_f64(), Some(window));
    let (code, out, _) = carvec(&[
        "cuts",
        "examples/rope.carve",
        "--json",
        "--frame-window",
        "2",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["frame_window"].as_f64(), Some(0.002));
    let (code, _, err) = carvec(&["cuts", "examples/rope.carve", "--json", "--frame-window=-1"]);
    assert_eq!(code, 2, "{err}");
    let (code, _, _) = carvec(&["cuts", "tests/ui/eval_bad_step.carve"]);
    assert_eq!(code, 1);
}

/// The last line `carvec check` prints on stderr.
fn check_verdict(args: &[&str]) -> (i32, String) {
    let (code, _, err) = carvec(args);
    (code, err.lines().last().unwrap_or_default().to_string())
}

/// `check` runs the whole compile: a program that evaluates but does not compile fails
/// with the compile's error, as `carvec FILE -o OUT` would, and writes nothing;
/// `--front-end` stops after evaluation and does not see it.
#[test]
fn check_says_whether_the_program_would_compile() {
    let deep = "tests/compile_ui/check_too_deep.carve";
    let (code, out, err) = carvec(&["check", deep, "--message-format", "json"]);
    assert_eq!(code, 1, "{err}");
    let codes: Vec<String> = out
        .lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).expect("json")["code"].to_string())
        .collect();
    assert!(codes.contains(&"\"E0711\"".to_string()), "{codes:?}");
    let (code, _, err) = carvec(&["check", deep]);
    assert_eq!(code, 1);
    assert!(err.contains("[E0711]"), "{err}");
    let (code, verdict) = check_verdict(&["check", "--front-end", deep]);
    assert_eq!(code, 0);
    assert!(
        verdict.ends_with("ok, 1 cut (front end only: parse and evaluation)"),
        "{verdict}"
    );
    // The per-sample checks run at the rate asked for; a bad rate is a usage error.
    let (code, _, err) = carvec(&["check", deep, "--rate", "0"]);
    assert_eq!(code, 2, "{err}");
}

/// The verdicts `docs/compile.md` quotes are what `check` prints for `examples/rope.carve`.
#[test]
fn check_verdicts_in_the_docs_are_carvecs() {
    let page = std::fs::read_to_string("docs/compile.md").expect("docs/compile.md");
    for args in [
        &["check", "examples/rope.carve"][..],
        &["check", "--front-end", "examples/rope.carve"][..],
    ] {
        let (code, verdict) = check_verdict(args);
        assert_eq!(code, 0, "{verdict}");
        assert!(
            page.contains(&format!("`{verdict}`")),
            "docs/compile.md does not quote `{verdict}`"
        );
    }
}
