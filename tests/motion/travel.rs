//! Travel and sampling: built trajectories read back from every format, continuity at the
//! joins, rest at both ends, clearance, determinism, and a property test over random cuts.

use crate::common::{cut_path, panel, settings, SURFACE_Z};
use carvec::motion::format::{Format, Meta, Program, ToolInfo};
use carvec::motion::{
    build, check, MotionConfig, MotionError, SegmentKind, Thresholds, Trajectory,
};
use nalgebra::Vector3;
use proptest::prelude::*;

fn config(home: Option<[f64; 3]>) -> MotionConfig {
    MotionConfig::from_settings(&settings(home), 0.01)
}

fn three_cuts() -> Vec<carvec::motion::CutPath> {
    vec![
        cut_path(0, [0.45, -0.05], 0.0, 0.03, 0.0, 200),
        cut_path(1, [0.50, 0.02], 2.5, 0.04, 20.0, 170),
        cut_path(2, [0.42, 0.06], -1.2, 0.06, -15.0, 331),
    ]
}

fn meta() -> Meta {
    Meta {
        tool: ToolInfo::from_tool(&settings(None).tool),
        setup: None,
        library: "default".into(),
        source: "test.carve".into(),
    }
}

/// Velocities by backward differences.
fn velocities(t: &Trajectory) -> Vec<Vector3<f64>> {
    t.samples
        .windows(2)
        .map(|w| (w[1].pose.position - w[0].pose.position) / t.period)
        .collect()
}

#[test]
fn parsed_back_from_every_format() {
    let traj = build(&three_cuts(), &config(Some([0.4, 0.0, 0.25]))).unwrap();
    let meta = meta();
    let program = Program {
        trajectory: &traj,
        meta: &meta,
        cuts: &[],
    };
    for format in Format::ALL {
        let text = format.dialect().write(&program);
        let parsed = format.dialect().parse(&text).unwrap();
        assert_eq!(parsed.samples.len(), traj.samples.len(), "{format:?}");
        if let Some(p) = parsed.period {
            assert_eq!(p, 0.01);
        }
        let s = &parsed.samples;
        for (n, w) in s.windows(2).enumerate() {
            assert!(w[1].t > w[0].t, "{format:?}: time not increasing at {n}");
            assert!(
                (w[1].t - (n + 1) as f64 * 0.01).abs() < 1e-9,
                "{format:?}: off period"
            );
            let dot = w[0]
                .pose
                .orientation
                .coords
                .dot(&w[1].pose.orientation.coords);
            assert!(dot > 0.0, "{format:?}: sign flip at {n}");
        }
        for x in s {
            assert!((x.pose.orientation.quaternion().norm() - 1.0).abs() < 1e-8);
        }
        // Between cuts, travel never comes below the lower of the safe height and the
        // cut end it leaves from or descends onto; the level move reaches the safe height.
        let safe = SURFACE_Z + 0.012;
        for (i, run) in runs(s, SegmentKind::Travel).iter().enumerate() {
            let lowest_end = run
                .first()
                .unwrap()
                .pose
                .position
                .z
                .min(run.last().unwrap().pose.position.z);
            let top = run
                .iter()
                .map(|x| x.pose.position.z)
                .fold(f64::MIN, f64::max);
            assert!(
                top >= safe - 1e-6,
                "travel {i} does not reach the safe height"
            );
            for x in run {
                assert!(
                    x.pose.position.z >= safe.min(lowest_end) - 1e-6,
                    "travel {i} dips at {}",
                    x.t
                );
            }
        }
        // Rest at both ends: the first and last sample interval hardly move, and the
        // program ends where it started.
        let v0 = (s[1].pose.position - s[0].pose.position).norm() / 0.01;
        let v1 = (s[s.len() - 1].pose.position - s[s.len() - 2].pose.position).norm() / 0.01;
        assert!(v0 < 1e-4 && v1 < 1e-4, "{v0} {v1}");
        assert!((s[0].pose.position - s[s.len() - 1].pose.position).norm() < 1e-9);
        assert_eq!(s[0].kind, SegmentKind::Home);
        // The checks pass on what was read back.
        let issues = check(
            &parsed.to_trajectory(),
            &Thresholds::from_settings(&settings(None)),
        );
        assert!(issues.is_empty(), "{format:?}: {issues:#?}");
    }
}

fn runs(samples: &[carvec::motion::Sample], kind: SegmentKind) -> Vec<Vec<carvec::motion::Sample>> {
    let mut out: Vec<Vec<_>> = Vec::new();
    let mut prev = false;
    for s in samples {
        if s.kind == kind {
            if !prev {
                out.push(Vec::new());
            }
            out.last_mut().unwrap().push(*s);
        }
        prev = s.kind == kind;
    }
    out
}

#[test]
fn no_velocity_jumps_at_the_joins() {
    let traj = build(&three_cuts(), &config(Some([0.4, 0.0, 0.25]))).unwrap();
    let v = velocities(&traj);
    // A velocity jump of 5 mm/s at a join would show as 0.5 m/s² between two differences;
    // travel accelerates at most 0.5 m/s² and these cut paths far less.
    let mut worst: f64 = 0.0;
    for w in v.windows(2) {
        worst = worst.max((w[1] - w[0]).norm() / traj.period);
    }
    assert!(worst < 0.5 * 1.05, "largest velocity change {worst} m/s²");
    // Every join between kinds is crossed smoothly.
    let s = &traj.samples;
    let joins: Vec<usize> = (1..s.len())
        .filter(|&n| s[n].kind != s[n - 1].kind)
        .collect();
    assert!(joins.len() >= 12, "{}", joins.len());
    for n in joins {
        if n + 1 < v.len() {
            let dv = (v[n] - v[n - 1]).norm();
            assert!(dv < 0.006, "velocity jump {dv} m/s at sample {n}");
        }
    }
    // Angular velocity too: the travel turns at most 4 rad/s².
    let mut worst: f64 = 0.0;
    let w: Vec<Vector3<f64>> = s
        .windows(2)
        .map(|p| {
            carvec::motion::rotation_vector(
                &(p[1].pose.orientation * p[0].pose.orientation.inverse()),
            ) / traj.period
        })
        .collect();
    for p in w.windows(2) {
        worst = worst.max((p[1] - p[0]).norm() / traj.period);
    }
    assert!(
        worst < 4.0 * 1.05,
        "largest angular velocity change {worst} rad/s²"
    );
}

#[test]
fn default_home_is_where_the_descent_onto_the_first_cut_starts() {
    let cuts = three_cuts();
    let traj = build(&cuts, &config(None)).unwrap();
    let start = cuts[0].poses[0].position;
    let home = traj.home.position;
    // At or above the safe height, a little before the cut's start, so the descent meets
    // the cut moving the way the cut begins.
    assert!(home.z >= (SURFACE_Z + 0.012).max(start.z) - 1e-12);
    assert!((home.xy() - start.xy()).norm() < 0.05);
    let entry = cuts[0].poses[1].position - start;
    assert!((start - home).dot(&entry) > 0.0);
    assert_eq!(traj.samples[0].pose.position, home);
    assert_eq!(traj.home.orientation, cuts[0].poses[0].orientation);
    let last = traj.samples.last().unwrap();
    assert!((last.pose.position - home).norm() < 1e-12);
    assert_eq!(last.kind, SegmentKind::Home);
    assert_eq!(last.cut, None);
    // The cuts' own samples are reproduced: cut 0 starts on the grid.
    let first_cut = traj
        .samples
        .iter()
        .find(|s| s.kind == SegmentKind::Approach)
        .unwrap();
    assert!((first_cut.pose.position - start).norm() < 1e-12);
}

#[test]
fn segments_and_labels() {
    let traj = build(&three_cuts(), &config(None)).unwrap();
    let kinds: Vec<SegmentKind> = traj.segments.iter().map(|s| s.kind).collect();
    use SegmentKind::*;
    assert_eq!(kinds[0], Home);
    assert_eq!(&kinds[1..4], &[Approach, Cut, Retract]);
    assert_eq!(*kinds.last().unwrap(), Home);
    for w in traj.segments.windows(2) {
        assert!((w[1].start - w[0].end).abs() < 1e-12);
    }
    for s in &traj.samples {
        match s.kind {
            Travel => assert!(matches!(s.cut, Some(1) | Some(2))),
            Approach | Cut | Retract => assert!(s.cut.is_some()),
            Home => {}
        }
    }
    let ticks = traj.duration() / traj.period;
    assert!((ticks - ticks.round()).abs() < 1e-9);
}

#[test]
fn bad_inputs_are_errors_not_panics() {
    assert_eq!(build(&[], &config(None)), Err(MotionError::NoCuts));
    let mut c = cut_path(7, [0.45, 0.0], 0.0, 0.03, 0.0, 50);
    c.times[10] = c.times[9];
    let e = build(&[c], &config(None)).unwrap_err();
    assert!(
        e.to_string().contains("cut 7") && e.to_string().contains("not increasing"),
        "{e}"
    );
    let mut c = cut_path(3, [0.45, 0.0], 0.0, 0.03, 0.0, 50);
    c.poses[4].position.x = f64::NAN;
    assert!(matches!(
        build(&[c], &config(None)),
        Err(MotionError::BadCutPath { cut: 3, .. })
    ));
    let mut cfg = config(None);
    cfg.period = 0.0;
    let e = build(&three_cuts(), &cfg).unwrap_err();
    assert_eq!(
        e.to_string(),
        "invalid motion setting `period`: must be a positive number, found 0"
    );
    cfg.period = 1e-7;
    let e = build(&three_cuts(), &cfg).unwrap_err();
    assert!(matches!(e, MotionError::TooManySamples { .. }), "{e}");
    assert!(
        e.to_string().contains("more than the 20000000 allowed"),
        "{e}"
    );
}

#[test]
fn determinism() {
    let meta = meta();
    let a = build(&panel(30, 120), &config(None)).unwrap();
    let b = build(&panel(30, 120), &config(None)).unwrap();
    assert_eq!(a, b);
    for format in Format::ALL {
        let pa = Program {
            trajectory: &a,
            meta: &meta,
            cuts: &[],
        };
        let pb = Program {
            trajectory: &b,
            meta: &meta,
            cuts: &[],
        };
        assert_eq!(
            format.dialect().write(&pa),
            format.dialect().write(&pb),
            "{format:?}"
        );
    }
}

#[test]
fn written_atomically_and_read_back() {
    let dir = tempfile::tempdir().unwrap();
    let traj = build(&three_cuts(), &config(None)).unwrap();
    let meta = meta();
    let program = Program {
        trajectory: &traj,
        meta: &meta,
        cuts: &[],
    };
    for format in Format::ALL {
        let path = dir
            .path()
            .join(format!("out.{}", format.dialect().extension()));
        assert_eq!(Format::from_extension(&path), Some(format));
        format.write_file(&path, &program).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text, format.dialect().write(&program));
    }
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        3,
        "no temporary files left"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn random_cuts_travel_above_the_board(
        // Cuts within the arm's reach at every heading: the flange is 0.15 m from the TCP,
        // so TCPs at most 0.68 m from the shoulder keep it within the 0.86 m reach.
        cuts in prop::collection::vec(
            (0.35f64..0.55, -0.2f64..0.2, -std::f64::consts::PI..std::f64::consts::PI, 0.01f64..0.07, -30.0f64..30.0),
            1..4,
        ),
        home in prop::option::of((0.3f64..0.6, -0.2f64..0.2, 0.0f64..0.3)),
    ) {
        let paths: Vec<_> = cuts
            .iter()
            .enumerate()
            .map(|(i, &(x, y, h, len, k))| cut_path(i, [x, y], h, len, k, 60))
            .collect();
        let home = home.map(|(x, y, z)| [x, y, z]);
        let traj = build(&paths, &config(home)).unwrap();
        let clearance = SURFACE_Z + 0.005;
        for (n, s) in traj.samples.iter().enumerate() {
            if !s.kind.is_cut_path() {
                prop_assert!(s.pose.position.z >= clearance - 1e-9, "sample {} at {}", n, s.pose.position.z);
            }
            if n > 0 {
                let dot = traj.samples[n - 1].pose.orientation.coords.dot(&s.pose.orientation.coords);
                prop_assert!(dot > 0.0, "sign flip at {}", n);
            }
        }
        let issues = check(&traj, &Thresholds::from_settings(&settings(home)));
        prop_assert!(issues.is_empty(), "{:#?}", issues);
    }
}
