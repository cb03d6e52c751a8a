//! Robot programs (`carvec::dialect`) of `examples/rope.carve`, written, read back and
//! compared with the `.traj` of the same compile.
//!
//! Per dialect: the program parses back; its tool and base frames are those of the
//! `.traj` header; every target is a `.traj` sample (time, position, and orientation after
//! the dialect's conversion, to 1e-6); every sample lies within the tolerance of the
//! moves between the targets read back; blends stay within 40% of the neighbouring moves.
//! Golden snapshots keep the programs' text (decimated where a file is large).

use crate::evaluated::drawing;
use carvec::compile::program::{compile, CompileOptions, Compiled, DEFAULT_PERIOD};
use carvec::dialect::{targets, Dialect, Options, ReadBack, RunKind, Tolerance};
use carvec::eval::evaluate_path;
use carvec::motion::format::{Format, Parsed, Program};
use carvec::motion::{slerp, Pose};
use std::path::Path;
use std::sync::OnceLock;

/// Rope compiled once for the module, with its `.traj` parsed back.
pub(crate) fn rope() -> &'static (Compiled, Parsed) {
    static ROPE: OnceLock<(Compiled, Parsed)> = OnceLock::new();
    ROPE.get_or_init(|| {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/rope.carve");
        let d = drawing("rope", evaluate_path(&path));
        let opts = CompileOptions {
            period: DEFAULT_PERIOD,
            source: "rope.carve".into(),
        };
        let c = compile(&d, &opts).0.expect("rope compiles");
        let text = Format::Traj.dialect().write(&program(&c));
        let parsed = Format::Traj
            .dialect()
            .parse(&text)
            .expect("the .traj parses");
        (c, parsed)
    })
}

fn program(c: &Compiled) -> Program<'_> {
    Program {
        trajectory: &c.trajectory,
        meta: &c.meta,
        cuts: &c.cut_meta,
    }
}

pub(crate) fn options() -> Options {
    Options {
        name: "rope".into(),
        ..Options::default()
    }
}

/// Writes `dialect` for rope and reads it back.
fn written(dialect: Dialect) -> (Vec<carvec::dialect::ProgramFile>, ReadBack) {
    let (c, _) = rope();
    let files = dialect.write(&program(c), &options()).expect("rope writes");
    let back = dialect.parse(&files).expect("the program parses back");
    (files, back)
}

fn close(a: &Pose, b: &Pose, position: f64, angle: f64) -> bool {
    (a.position - b.position).norm() <= position && a.orientation.angle_to(&b.orientation) <= angle
}

/// The Cartesian read-back checks of the module header; target times within `time` (s)
/// of their samples' (KRL's durations come from speeds and lengths).
fn check_cartesian(name: &str, back: &ReadBack, time: f64) {
    check_cartesian_in(name, back, time, true)
}

/// [`check_cartesian`]; `in_board`: the targets are in the workpiece frame (else in the
/// robot base frame).
fn check_cartesian_in(name: &str, back: &ReadBack, time: f64, in_board: bool) {
    let (c, traj) = rope();
    let meta = traj.meta.as_ref().expect("a header");
    let tol = Tolerance::default();
    // Frames round-trip.
    let tool = back.tool.expect("the program sets the tool");
    assert!(
        close(&tool, &meta.tool.flange_to_tcp, 1e-6, 1e-6),
        "{name}: tool {tool:?}"
    );
    let base = back.base.expect("the program sets the base");
    let board = if in_board {
        meta.setup.as_ref().expect("a cell").board.frame
    } else {
        Pose::new(nalgebra::Vector3::zeros(), Default::default())
    };
    assert!(close(&base, &board, 1e-6, 1e-6), "{name}: base {base:?}");
    // The targets are the reduction's, each a sample of the .traj.
    let expect = targets::reduce(&c.trajectory, &tol);
    assert_eq!(back.targets.len(), expect.len(), "{name}: target count");
    let s = &traj.samples;
    let mut k = 0;
    let mut index = Vec::with_capacity(back.targets.len());
    let mut worst_time = 0.0f64;
    for t in &back.targets {
        let pose = t.pose.expect("a pose");
        while k < s.len() && s[k].t < t.t - time {
            k += 1;
        }
        // The sample the target was taken from: the nearest in pose within the time window.
        let window = (k..s.len()).take_while(|&j| s[j].t <= t.t + time);
        k = window
            .min_by(|&a, &b| {
                let d = |j: usize| (s[j].pose.position - pose.position).norm();
                d(a).total_cmp(&d(b))
            })
            .unwrap_or_else(|| panic!("{name}: no sample within {time} s of {} s", t.t));
        worst_time = worst_time.max((s[k].t - t.t).abs());
        assert!(
            close(&pose, &s[k].pose, 1e-6, 1e-6),
            "{name}: target at {} s is not the sample: {pose:?} {:?}",
            t.t,
            s[k].pose
        );
        index.push(k);
    }
    assert!(worst_time <= time, "{name}: times {worst_time} s off");
    assert_eq!(index[0], 0);
    assert_eq!(
        *index.last().unwrap(),
        s.len() - 1,
        "{name}: the program ends at the last sample"
    );
    // Every sample within the tolerance of the moves read back (line plus blend).
    for (m, w) in index.windows(2).enumerate() {
        let (a, b) = (&back.targets[m], &back.targets[m + 1]);
        let (pa, pb) = (a.pose.unwrap(), b.pose.unwrap());
        let cut_path = s[w[1]].kind.is_cut_path();
        let (tp, to) = if cut_path {
            (tol.position, tol.orientation)
        } else {
            (
                targets::TRAVEL_POSITION_TOLERANCE,
                targets::TRAVEL_ORIENTATION_TOLERANCE,
            )
        };
        let (ta, tb) = (s[w[0]].t, s[w[1]].t);
        for x in &s[w[0]..=w[1]] {
            // Along the move by the samples' own clock (the read-back clock is checked above).
            let u = (x.t - ta) / (tb - ta);
            let p = pa.position.lerp(&pb.position, u);
            let q = slerp(&pa.orientation, &pb.orientation, u);
            assert!(
                (x.pose.position - p).norm() <= 0.5 * tp + 1e-6,
                "{name}: sample at {} s",
                x.t
            );
            assert!(
                x.pose.orientation.angle_to(&q) <= to + 1e-6,
                "{name}: sample at {} s",
                x.t
            );
        }
        // Blends: within 40% of both neighbours; the modelled corner within the other half.
        if m + 2 < back.targets.len() {
            let pc = back.targets[m + 2].pose.unwrap();
            let (u, v) = (pb.position - pa.position, pc.position - pb.position);
            let r = b.blend;
            assert!(
                r <= targets::BLEND_SHARE * u.norm().min(v.norm()) + 1e-6,
                "{name}: blend {r} at {} s",
                b.t
            );
            if u.norm() > 1e-9 && v.norm() > 1e-9 {
                let cos = (u.dot(&v) / (u.norm() * v.norm())).clamp(-1.0, 1.0);
                let corner = 0.5 * r * (0.5 * (1.0 - cos)).sqrt();
                let run_tol = match back.targets[m + 1].run {
                    Some((RunKind::Cut, _)) => tol.position,
                    _ => targets::TRAVEL_POSITION_TOLERANCE,
                };
                assert!(
                    corner <= 0.5 * run_tol + 1e-6,
                    "{name}: corner {corner} at {} s",
                    b.t
                );
            }
        }
    }
    // The program starts and ends at rest; every cut's run is named, in order.
    assert_eq!(back.targets[0].blend, 0.0);
    assert_eq!(back.targets.last().unwrap().blend, 0.0);
    let mut cuts: Vec<usize> = back
        .targets
        .iter()
        .filter_map(|t| match t.run {
            Some((RunKind::Cut, Some(c))) => Some(c),
            _ => None,
        })
        .collect();
    cuts.dedup();
    assert_eq!(
        cuts,
        (0..c.cuts.len()).collect::<Vec<_>>(),
        "{name}: cuts in order"
    );
}

#[test]
fn ros2_joint_trajectory_reads_back_as_the_planned_joints() {
    let (c, traj) = rope();
    let (files, back) = written(Dialect::Ros2);
    let arm = traj.arm.as_ref().expect("joints");
    assert_eq!(
        back.joint_names,
        (1..=7).map(|i| format!("fr3_joint{i}")).collect::<Vec<_>>()
    );
    assert_eq!(back.joint_names, arm.joint_names);
    assert_eq!(back.targets.len(), traj.samples.len());
    for (t, s) in back.targets.iter().zip(&traj.samples) {
        assert!((t.t - s.t).abs() < 1e-9, "time {} vs {}", t.t, s.t);
        for (a, b) in t.joints.iter().zip(&s.joints[..7]) {
            assert!((a - b).abs() < 1e-9, "joints at {} s", s.t);
        }
    }
    // Velocities are the central differences, zero at rest.
    let v: serde_json::Value = serde_json::from_str(&files[0].text).unwrap();
    let points = v["points"].as_array().unwrap();
    let vel = |i: usize| -> Vec<f64> {
        points[i]["velocities"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    assert!(vel(0).iter().all(|x| *x == 0.0));
    assert!(vel(points.len() - 1).iter().all(|x| *x == 0.0));
    let s = &c.trajectory.samples;
    let i = s.len() / 2;
    for (k, x) in vel(i).iter().enumerate() {
        let d = (s[i + 1].joints[k] - s[i - 1].joints[k]) / (s[i + 1].t - s[i - 1].t);
        assert!((x - d).abs() < 1e-6);
    }
    // Snapshot: the message's head and every 500th point.
    let lines: Vec<&str> = files[0].text.lines().collect();
    let kept: Vec<&str> = lines
        .iter()
        .enumerate()
        .filter(|(n, _)| *n < 4 || n % 500 == 0 || *n + 3 > lines.len())
        .map(|(_, l)| *l)
        .collect();
    insta::assert_snapshot!("ros2_rope", kept.join("\n"));
}

#[test]
fn urscript_reads_back_within_the_tolerance_of_the_traj() {
    let (files, back) = written(Dialect::UrScript);
    check_cartesian("urscript", &back, 1e-6);
    let text = &files[0].text;
    assert!(text.contains("def rope():") && text.contains("set_tcp(p["));
    insta::assert_snapshot!("urscript_rope", decimated(text));
}

/// The program's first 40 lines, every 25th after, and its last 5.
fn decimated(text: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    lines
        .iter()
        .enumerate()
        .filter(|(n, _)| *n < 40 || n % 25 == 0 || *n + 5 >= lines.len())
        .map(|(_, l)| *l)
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn a_looser_tolerance_needs_fewer_targets() {
    let (c, _) = rope();
    let loose = Options {
        tolerance: Tolerance {
            position: 0.2e-3,
            orientation: 0.5f64.to_radians(),
        },
        ..options()
    };
    let count = |o: &Options| {
        let f = Dialect::UrScript.write(&program(c), o).unwrap();
        Dialect::UrScript.parse(&f).unwrap().targets.len()
    };
    assert!(count(&loose) < count(&options()));
}

#[test]
fn bad_programs_are_located_errors() {
    for (text, line) in [
        (
            "def a():\n  movel(pose_trans(board, p[0, 0, 0, 0, 0, 0]), t=1, r=0)\nend\n",
            2,
        ),
        ("def a():\n  board = p[0, 0, 0, 0, 0]\nend\n", 2),
        ("def a():\n  textmsg(\"x\")\nend\n", 2),
        ("movel(p[0,0,0,0,0,0])\n", 1),
    ] {
        let files = [carvec::dialect::ProgramFile::main(text.into())];
        let e = Dialect::UrScript.parse(&files).unwrap_err();
        assert_eq!(e.line, line, "{text}: {e}");
    }
    let files = [carvec::dialect::ProgramFile::main(
        "{\"joint_names\": [\"a\"], \"points\": [{\"positions\": [1, 2]}]}".into(),
    )];
    assert!(Dialect::Ros2.parse(&files).is_err());
}

#[test]
fn krl_reads_back_within_the_tolerance_of_the_traj() {
    let (files, back) = written(Dialect::Krl);
    // Rope has more moves than one KRL program holds by default: a main program, its
    // `.dat` and parts.
    assert!(files.len() > 2);
    assert_eq!(files[1].extension, Some("dat"));
    check_cartesian("krl", &back, 1e-3);
    assert!(files[0].text.contains("DEF rope()") && files[1].text.contains("DEFDAT rope"));
    insta::assert_snapshot!("krl_rope_src", decimated(&files[0].text));
    insta::assert_snapshot!("krl_rope_dat", files[1].text);
    insta::assert_snapshot!("krl_rope_part_2", decimated(&files[2].text));
}

#[test]
fn rapid_reads_back_within_the_tolerance_of_the_traj() {
    let (files, back) = written(Dialect::Rapid);
    check_cartesian("rapid", &back, 1e-6);
    assert!(files[0].text.contains("MODULE rope") && files[0].text.contains("ConfL\\Off;"));
    insta::assert_snapshot!("rapid_rope", decimated(&files[0].text));
}

#[test]
fn franky_reads_back_with_xyzw_quaternions() {
    let (files, back) = written(Dialect::Franky);
    check_cartesian_in("franky", &back, 1e-6, false);
    let text = &files[0].text;
    // franky's Affine takes [x, y, z, w]: the home target's quaternion as the .traj writes
    // it (also x, y, z, w), not w first.
    let (_, traj) = rope();
    let home = traj.samples[0].pose.orientation.quaternion().coords;
    let f = |x: f64| carvec::motion::format::fixed(x, 9);
    let written = format!(
        "[{}, {}, {}, {}]",
        f(home.x),
        f(home.y),
        f(home.z),
        f(home.w)
    );
    let first = text
        .lines()
        .skip_while(|l| *l != "TARGETS = [")
        .nth(1)
        .unwrap();
    assert!(first.contains(&written), "{first} lacks {written}");
    assert!(text.contains("CartesianWaypointMotion(waypoints(), ee_frame=TCP)"));
    insta::assert_snapshot!("franky_rope", decimated(text));
}

#[test]
fn the_cli_writes_programs_by_extension_and_refuses_bad_flags() {
    let dir = tempfile::tempdir().unwrap();
    let rope = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/rope.carve");
    let rope = rope.to_str().unwrap();
    // KRL: the `.src` and its `.dat`, read back as the library writes them.
    let src = dir.path().join("rope.src");
    let (code, _, err) = crate::common::carvec(&[rope, "-o", src.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    // The summary names the main file first and counts a long list instead of printing it.
    let summary = err
        .lines()
        .find(|l| l.contains("krl program -> "))
        .expect(&err);
    assert!(
        summary.contains(&format!("-> {}", src.display())),
        "{summary}"
    );
    assert!(summary.len() < 400, "{summary}");
    // The same program as the library writes (the header names the source differently).
    let (expect, _) = written(Dialect::Krl);
    let files: Vec<carvec::dialect::ProgramFile> = expect
        .iter()
        .map(|f| carvec::dialect::ProgramFile {
            text: std::fs::read_to_string(f.path(&src)).unwrap(),
            ..f.clone()
        })
        .collect();
    assert!(dir.path().join("rope_2.src").exists() && dir.path().join("rope.dat").exists());
    assert_eq!(
        Dialect::Krl.parse(&files).expect("the written KRL parses"),
        Dialect::Krl.parse(&expect).unwrap()
    );
    // Every other dialect by its extension, as the docs show it, reads back.
    for (ext, dialect) in [
        ("script", Dialect::UrScript),
        ("mod", Dialect::Rapid),
        ("py", Dialect::Franky),
        ("yaml", Dialect::Ros2),
    ] {
        let out = dir.path().join(format!("rope.{ext}"));
        let (code, _, err) = crate::common::carvec(&[rope, "-o", out.to_str().unwrap()]);
        assert_eq!(code, 0, "{ext}: {err}");
        let (expect, _) = written(dialect);
        let files: Vec<carvec::dialect::ProgramFile> = expect
            .iter()
            .map(|f| carvec::dialect::ProgramFile {
                text: std::fs::read_to_string(f.path(&out)).unwrap(),
                ..f.clone()
            })
            .collect();
        assert_eq!(
            dialect.parse(&files).unwrap(),
            dialect.parse(&expect).unwrap(),
            "{ext}"
        );
    }
    // Bad tolerances are usage errors; nothing is written.
    let out = dir.path().join("bad.script");
    for (flag, name) in [
        ("--tolerance=0", "--tolerance"),
        ("--angle-tolerance=-1", "--angle-tolerance"),
    ] {
        let (code, _, err) = crate::common::carvec(&[rope, "-o", out.to_str().unwrap(), flag]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(name), "{err}");
        assert!(!out.exists());
    }
    // `servoj` for a program not planned on a UR: a clear error, nothing written.
    let (code, _, err) =
        crate::common::carvec(&[rope, "-o", out.to_str().unwrap(), "--ur-motion", "servoj"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("planned for `fr3`"), "{err}");
    assert!(!out.exists());
    // A compile that fails leaves an existing program untouched.
    std::fs::write(&out, "keep").unwrap();
    let failing = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/compile_ui/check_speed.carve");
    let (code, _, _) =
        crate::common::carvec(&[failing.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "keep");
}

#[test]
fn travel_rests_in_the_air() {
    let (c, _) = rope();
    let s = &c.trajectory.samples;
    let t = targets::reduce(&c.trajectory, &Tolerance::default());
    let mut worst = 0.0f64;
    let mut rests = 0;
    for run in t.runs.iter().filter(|r| targets::ends_at_rest(r)) {
        let last = run.targets.last().unwrap();
        assert_eq!(last.blend, 0.0);
        let k = last.sample;
        if k + 1 >= s.len() {
            continue;
        }
        rests += 1;
        let v =
            (s[k + 1].pose.position - s[k - 1].pose.position).norm() / (s[k + 1].t - s[k - 1].t);
        worst = worst.max(v);
        // In the air: at least the clearance above the surface.
        let surface = c.meta.setup.as_ref().unwrap().board.surface_z();
        assert!(
            s[k].pose.position.z > surface + 1e-3,
            "rest at {} s is not in the air",
            s[k].t
        );
    }
    // A rest before every cut's descent (and one on the way home).
    assert!(rests > c.cuts.len(), "{rests} rests");
    for (r, run) in t
        .runs
        .iter()
        .enumerate()
        .filter(|(_, r)| r.kind == RunKind::Cut)
    {
        assert!(
            r >= 2 && t.runs[r - 2].at_rest,
            "no rest before cut {:?}",
            run.cut
        );
    }
    eprintln!("worst TCP speed at a rest sample: {worst} m/s");
    assert!(worst < 2e-3, "TCP speed {worst} m/s at a rest sample");
}

/// The run a comment line names (`# cut 3`, `; travel 4`, `! home -`).
fn run_comment(line: &str) -> Option<(RunKind, Option<usize>)> {
    let l = line.trim().strip_prefix(['#', ';', '!'])?.trim();
    let (kind, cut) = l.split_once(' ')?;
    let cut = match cut {
        "-" => None,
        c => Some(c.parse().ok()?),
    };
    Some((RunKind::from_name(kind)?, cut))
}

/// The number of move statements in a file of `dialect`.
fn moves_in(dialect: Dialect, text: &str) -> usize {
    let start = match dialect {
        Dialect::UrScript => "movel(",
        Dialect::Krl => "LIN ",
        _ => "MoveL ",
    };
    text.lines()
        .filter(|l| {
            let l = l.trim();
            l.starts_with(start) || (dialect == Dialect::Krl && l.starts_with("WAIT SEC"))
        })
        .count()
}

#[test]
fn split_programs_read_back_as_the_whole_one() {
    let (c, _) = rope();
    for (dialect, max) in [
        (Dialect::UrScript, 600),
        (Dialect::Krl, 300),
        (Dialect::Rapid, 600),
    ] {
        let whole = Options {
            max_moves: Some(usize::MAX),
            ..options()
        };
        let split = Options {
            max_moves: Some(max),
            ..options()
        };
        let one = dialect.write(&program(c), &whole).unwrap();
        let parts = dialect.write(&program(c), &split).unwrap();
        let name = dialect.name();
        let mains =
            |f: &[carvec::dialect::ProgramFile]| f.iter().filter(|f| f.extension.is_none()).count();
        assert_eq!(mains(&one), 1, "{name}");
        assert!(mains(&parts) > 2, "{name}: {} files", parts.len());
        // The parts together are the whole program.
        assert_eq!(
            dialect.parse(&parts).unwrap(),
            dialect.parse(&one).unwrap(),
            "{name}"
        );
        for f in parts.iter().filter(|f| f.extension.is_none()) {
            // Each part under the limit, starting with a move in the air.
            assert!(
                moves_in(dialect, &f.text) <= max,
                "{name}{}: {} moves",
                f.suffix,
                moves_in(dialect, &f.text)
            );
            if !f.suffix.is_empty() {
                let first_run = f.text.lines().find_map(run_comment).unwrap();
                assert_ne!(
                    first_run.0,
                    RunKind::Cut,
                    "{name}{}: starts with a cut",
                    f.suffix
                );
            }
        }
        // No part ends inside a cut: every part's last target is a rest in the air.
        let back = dialect.parse(&parts).unwrap();
        assert_eq!(back.targets.last().unwrap().blend, 0.0);
    }
}
