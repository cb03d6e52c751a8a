//! `carvec explain --samples N`: each groove's spread over paths drawn from the cut's
//! posterior. The same seed gives the same bytes for any thread count, another seed other
//! figures; the JSON parses back with the fields `docs/compile.md` lists and flags that
//! follow the limits it records; bad values are refused; the figures of
//! `docs/simulation.md` ("Uncertainty") are the command's.

use serde_json::Value;

use crate::common::{carvec, carvec_with};

const FIXTURE: &str = "tests/fixtures/simulate/uncertainty.carve";

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("a number, found {v}"))
}

/// `carvec explain FIXTURE` with `args` and `env`: its stdout.
fn run(args: &[&str], env: &[(&str, &str)]) -> String {
    let mut all = vec!["explain", FIXTURE];
    all.extend_from_slice(args);
    let (code, out, err) = carvec_with(&all, "", env);
    assert_eq!(code, 0, "{args:?}: {err}");
    String::from_utf8(out).expect("utf-8")
}

/// The flags of a cut's `uncertainty`.
fn risks(u: &Value) -> Vec<&str> {
    let list = u["risks"].as_array().expect("a list of flags");
    list.iter().map(|r| r.as_str().expect("a flag")).collect()
}

fn json(args: &[&str]) -> Value {
    let mut all = vec!["--json"];
    all.extend_from_slice(args);
    serde_json::from_str(&run(&all, &[])).expect("explain --json prints JSON")
}

#[test]
fn the_same_seed_gives_the_same_bytes_for_any_thread_count() {
    let one = run(
        &["--samples", "20", "--json"],
        &[("RAYON_NUM_THREADS", "1")],
    );
    let two = run(
        &["--samples", "20", "--json"],
        &[("RAYON_NUM_THREADS", "2")],
    );
    let seeded = run(&["--samples", "20", "--json", "--seed", "1"], &[]);
    assert!(one == two, "one thread and two differ");
    assert!(one == seeded, "the default seed is 1");
    let table = |threads| run(&["--samples", "20"], &[("RAYON_NUM_THREADS", threads)]);
    assert_eq!(table("1"), table("3"));
}

#[test]
fn another_seed_gives_other_figures_and_the_same_nominal_grooves() {
    let (a, b) = (
        json(&["--samples", "20"]),
        json(&["--samples", "20", "--seed", "2"]),
    );
    assert_eq!(a["simulation"]["sampling"]["seed"], 1);
    assert_eq!(b["simulation"]["sampling"]["seed"], 2);
    for (x, y) in a["cuts"]
        .as_array()
        .unwrap()
        .iter()
        .zip(b["cuts"].as_array().unwrap())
    {
        assert_eq!(
            x["groove"], y["groove"],
            "the nominal groove does not depend on the draws"
        );
        for k in ["width_mean", "depth_max"] {
            let (u, v) = (&x["uncertainty"][k], &y["uncertainty"][k]);
            assert_ne!(num(&u["mean"]), num(&v["mean"]), "cut {}: {k}", x["index"]);
            assert_ne!(num(&u["std"]), num(&v["std"]), "cut {}: {k}", x["index"]);
        }
    }
}

/// Every documented field, with figures that hold together, and flags that are the
/// recorded limits applied to the recorded figures.
#[test]
fn the_json_parses_back_with_the_documented_fields() {
    let e = json(&["--samples", "30", "--seed", "5"]);
    let s = &e["simulation"]["sampling"];
    assert_eq!(s["draws"], 30);
    assert_eq!(s["seed"], 5);
    let limit = |k: &str| num(&s[k]);
    let cuts = e["cuts"].as_array().unwrap();
    assert_eq!(cuts.len(), 5);
    let mut flagged = std::collections::BTreeSet::new();
    for c in cuts {
        let u = &c["uncertainty"];
        assert_eq!(u["draws"], 30);
        for k in ["width_mean", "width_max", "depth_mean", "depth_max"] {
            let (mean, std, min, max) = (
                num(&u[k]["mean"]),
                num(&u[k]["std"]),
                num(&u[k]["min"]),
                num(&u[k]["max"]),
            );
            assert!(min <= mean && mean <= max && std >= 0.0, "{k}: {}", u[k]);
            assert!(max < 0.02, "{k} in metres: {max}");
        }
        let share = |k: &str| num(&u[k]);
        assert!((0.0..=1.0).contains(&share("corners_in_wood")));
        assert!((0.0..=1.0).contains(&share("missed")));
        let cv = |k: &str| num(&u[k]["std"]) / num(&u[k]["mean"]);
        let mut want = Vec::new();
        if cv("width_mean") > limit("width_spread_limit") {
            want.push("width");
        }
        if cv("depth_max") > limit("depth_spread_limit") {
            want.push("depth");
        }
        if share("corners_in_wood") >= limit("corners_limit") {
            want.push("corners");
        }
        if share("missed") >= limit("missed_limit") {
            want.push("missed");
        }
        let risks = risks(u);
        assert_eq!(risks, want, "cut {}: {u}", c["index"]);
        flagged.extend(risks);
    }
    // The fixture holds a cut of every kind of risk, and cuts with none.
    assert_eq!(flagged.len(), 4, "{flagged:?}");
    assert!(cuts[..2]
        .iter()
        .all(|c| c["uncertainty"]["risks"] == serde_json::json!([])));
    // Without `--samples`, nothing of it.
    let plain = json(&[]);
    assert!(plain["simulation"].get("sampling").is_none());
    assert!(plain["cuts"][0].get("uncertainty").is_none());
    assert!(plain["cuts"][0].get("groove").is_some());
}

#[test]
fn the_table_shows_the_draws_only_when_asked() {
    let with = run(&["--samples", "10"], &[]);
    let header = with.lines().next().unwrap();
    for col in ["draws w mm", "draws d mm", "risk"] {
        assert!(header.contains(col), "{header}");
    }
    assert!(with.contains("draws: 10 paths per cut"), "{with}");
    assert!(with.contains("±"), "{with}");
    let without = run(&[], &[]);
    assert!(
        !without.contains("draws w mm") && !without.contains("draws:"),
        "{without}"
    );
}

#[test]
fn bad_draw_counts_and_seeds_are_refused() {
    for bad in [
        &["--samples", "0"][..],
        &["--samples", "1"],
        &["--samples", "10001"],
        &["--samples", "lots"],
        &["--samples=-4"],
    ] {
        let mut args = vec!["explain", FIXTURE];
        args.extend_from_slice(bad);
        let (code, out, err) = carvec(&args);
        assert_eq!(code, 2, "{bad:?}: {err}");
        assert!(out.is_empty(), "{bad:?}: {out}");
        assert!(err.contains("--samples"), "{bad:?}: {err}");
        assert!(err.contains("from 2 to 10000"), "{bad:?}: {err}");
    }
    let (code, _, err) = carvec(&["explain", FIXTURE, "--seed", "3"]);
    assert_eq!(code, 2, "a seed without --samples: {err}");
    assert!(err.contains("--samples"), "{err}");
    let (code, _, err) = carvec(&["explain", FIXTURE, "--samples", "5", "--seed", "x"]);
    assert_eq!(code, 2, "{err}");
}

#[test]
fn the_help_mentions_the_draws() {
    let (_, help, _) = carvec(&["explain", "--help"]);
    assert!(
        help.contains("--samples <N>") && help.contains("--seed <S>"),
        "{help}"
    );
    assert!(help.contains("docs/simulation.md#uncertainty"), "{help}");
    let (_, top, _) = carvec(&["--help"]);
    assert!(
        top.contains("carvec explain examples/rope.carve --samples 100"),
        "{top}"
    );
}

/// What each cut of the fixture is, as the page's table names it.
const WHAT: [&str; 5] = [
    "arc, `width=8`",
    "line, the manual cut's",
    "line, `plane_offset=1.2`",
    "line, `plane_offset=-5.5`",
    "the manual cut's line again",
];

/// The rows of the page's table, from `--samples 100 --json` (mm).
fn page_rows() -> Vec<String> {
    let e = json(&["--samples", "100"]);
    let mm = |v: &Value| num(v) * 1e3;
    e["cuts"]
        .as_array()
        .unwrap()
        .iter()
        .zip(WHAT)
        .map(|(c, what)| {
            let (g, u) = (&c["groove"], &c["uncertainty"]);
            let pm = |k: &str| format!("{:.2} ± {:.2}", mm(&u[k]["mean"]), mm(&u[k]["std"]));
            let risks = risks(u);
            format!(
                "| {} | {what} | {:.2} | {} | {:.2} | {} | {:.0}% | {:.0}% | {} |",
                c["index"],
                mm(&g["width_mean"]),
                pm("width_mean"),
                mm(&g["depth_max"]),
                pm("depth_max"),
                num(&u["corners_in_wood"]) * 100.0,
                num(&u["missed"]) * 100.0,
                if risks.is_empty() {
                    "—".to_string()
                } else {
                    risks.join(", ")
                }
            )
        })
        .collect()
}

#[test]
fn the_uncertainty_table_on_the_simulation_page_is_the_commands() {
    let want = page_rows();
    let page = std::fs::read_to_string("docs/simulation.md").expect("docs/simulation.md");
    let at = page
        .find("| # | cut | nominal mean width")
        .expect("the uncertainty table");
    let rows: Vec<&str> = page[at..]
        .lines()
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .collect();
    assert_eq!(
        rows,
        want,
        "docs/simulation.md, Uncertainty; the rows are now:\n{}",
        want.join("\n")
    );
}
