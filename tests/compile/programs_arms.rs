//! Robot programs of arms other than the FR3: KUKA's Status and Turn on KRL's `PTP`, and
//! URScript's `servoj` streaming of the UR5e's joints.
//!
//! Both compile an example planned on the arm, end to end: `examples/rope_kr6.carve`
//! and `examples/rope_ur5e.carve` (rope on the KR 6 R900 and on the UR5e), so the joints
//! are the planner's, checked against the arm's limits like every compiled program's.

use crate::evaluated::drawing;
use crate::programs::{options, rope};
use carvec::compile::program::{compile, CompileOptions, Compiled, DEFAULT_PERIOD};
use carvec::dialect::{Dialect, Options, UrMotion};
use carvec::eval::evaluate_path;
use carvec::motion::format::Program;
use std::path::Path;
use std::sync::OnceLock;

/// `examples/{name}.carve` compiled (once per test binary and example).
fn example(name: &'static str) -> &'static Compiled {
    static KR6: OnceLock<Compiled> = OnceLock::new();
    static UR5E: OnceLock<Compiled> = OnceLock::new();
    let cell = match name {
        "rope_kr6" => &KR6,
        "rope_ur5e" => &UR5E,
        _ => panic!("no such arm example {name}"),
    };
    cell.get_or_init(|| {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("examples/{name}.carve"));
        let d = drawing(name, evaluate_path(&path));
        let opts = CompileOptions {
            period: DEFAULT_PERIOD,
            source: format!("{name}.carve"),
        };
        compile(&d, &opts)
            .0
            .unwrap_or_else(|| panic!("{name} compiles"))
    })
}

fn program(c: &Compiled) -> Program<'_> {
    Program {
        trajectory: &c.trajectory,
        meta: &c.meta,
        cuts: &c.cut_meta,
    }
}

#[test]
fn krl_ptp_carries_the_status_and_turn_of_the_planned_kuka_posture() {
    let c = example("rope_kr6");
    let traj = &c.trajectory;
    assert_eq!(traj.arm.as_ref().map(|a| a.name.as_str()), Some("kr6_r900"));
    let files = Dialect::Krl.write(&program(c), &options()).expect("writes");
    let back = Dialect::Krl.parse(&files).expect("reads back");
    // The home target's posture, read back from `S` and `T`.
    let q = traj.samples[0].joints;
    let want = carvec::robot::kr6_r900::status_turn(&q);
    assert_eq!(back.targets[0].status_turn, Some(want));
    let text = format!("S 'B{:03b}', T 'B{:06b}'}}", want.0, want.1);
    let ptp = files[0]
        .text
        .lines()
        .find(|l| l.trim_start().starts_with("PTP "));
    assert!(ptp.expect("a PTP").ends_with(&text), "{ptp:?} {text}");
    // The bits are the joints' signs and the wrist's place, as defined.
    assert_eq!(want.1, (0..6).fold(0, |t, i| t | u8::from(q[i] < 0.0) << i));
    assert_eq!(want.0 >> 2, u8::from(q[4] < 0.0));
    // LIN targets carry none (the controller keeps the status on a CP move).
    assert!(back.targets[1..].iter().all(|t| t.status_turn.is_none()));
    // A program planned on the FR3 says nothing of a KUKA's posture.
    let (c, _) = rope();
    let fr3 = Dialect::Krl
        .write(
            &Program {
                trajectory: &c.trajectory,
                meta: &c.meta,
                cuts: &c.cut_meta,
            },
            &options(),
        )
        .expect("writes");
    assert!(!fr3[0].text.contains(", S '"));
    assert_eq!(
        Dialect::Krl.parse(&fr3).expect("reads").targets[0].status_turn,
        None
    );
    // Bad status or turn: located errors.
    for (bad, msg) in [
        (text.replace(", T ", ", X2 "), "unknown frame component"),
        (text.replace("S 'B", "S 'B1"), "`S` takes 3 bits"),
        (
            text.split(", T").next().unwrap().to_string() + "}",
            "come together",
        ),
    ] {
        let mut broken = files.clone();
        broken[0].text = files[0].text.replace(&text, &bad);
        let e = Dialect::Krl.parse(&broken).expect_err("a bad PTP");
        assert!(e.message.contains(msg), "{}", e.message);
        assert!(e.line > 0);
    }
}

#[test]
fn urscript_servoj_streams_the_planned_ur5e_joints() {
    let c = example("rope_ur5e");
    let traj = &c.trajectory;
    let program = program(c);
    let servoj = Options {
        ur_motion: UrMotion::Servoj,
        ..options()
    };
    let files = Dialect::UrScript.write(&program, &servoj).expect("writes");
    // One servoj per sample after the first, split into parts under the move limit.
    let limit = carvec::dialect::servoj::MAX_LINES;
    let lines = |t: &str| t.lines().filter(|l| l.contains("servoj(")).count();
    assert!(files.len() > 1);
    for f in &files {
        assert!(lines(&f.text) <= limit, "part `{}`", f.suffix);
        assert!(f.text.trim_end().ends_with("stopj(2.0)\nend"));
    }
    let total: usize = files.iter().map(|f| lines(&f.text)).sum();
    assert_eq!(total, traj.samples.len() - 1);
    assert!(files[0]
        .text
        .contains("t=0.010000, lookahead_time=0.100, gain=300)"));
    // Read back: the planned joints (to the .traj's decimals), their times, and their
    // poses through the UR5e's kinematics and the program's TCP.
    let back = Dialect::UrScript.parse(&files).expect("reads back");
    assert_eq!(back.targets.len(), traj.samples.len());
    let tool = back.tool.expect("set_tcp");
    assert!((tool.position - c.meta.tool.flange_to_tcp.position).norm() < 1e-6);
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    for (t, s) in back.targets.iter().zip(&traj.samples) {
        assert!((t.t - s.t).abs() < 1e-6, "time {} vs {}", t.t, s.t);
        for (a, b) in t.joints.iter().zip(&s.joints[..6]) {
            worst.0 = worst.0.max((a - b).abs());
        }
        let pose = t.pose.expect("a pose");
        worst.1 = worst.1.max((pose.position - s.pose.position).norm());
        worst.2 = worst.2.max(pose.orientation.angle_to(&s.pose.orientation));
    }
    assert!(worst.0 <= 1e-6, "joints off by {} rad", worst.0);
    assert!(worst.1 <= 1e-5 && worst.2 <= 1e-5, "poses off by {worst:?}");
    // No part boundary inside a cut: each part after the first starts after a run that
    // ends at rest in the air, named by the comment before its first servoj.
    for f in &files[1..] {
        let run = f.text.lines().find(|l| {
            l.trim_start().starts_with("# cut")
                || l.trim_start().starts_with("# travel")
                || l.trim_start().starts_with("# home")
        });
        assert!(
            !run.expect("a run comment").contains("# cut"),
            "part `{}` starts in a cut",
            f.suffix
        );
    }
    // The parts together read back as the unsplit program.
    let whole = Options {
        max_moves: Some(usize::MAX),
        ..servoj.clone()
    };
    let one = Dialect::UrScript.write(&program, &whole).expect("writes");
    assert_eq!(one.len(), 1);
    let one = Dialect::UrScript.parse(&one).expect("reads back");
    assert_eq!(one.targets.len(), back.targets.len());
    for (a, b) in one.targets.iter().zip(&back.targets) {
        assert_eq!((a.t, &a.joints, a.run), (b.t, &b.joints, b.run));
    }
    // Other arms: refused with a clear message.
    let (c, _) = rope();
    let fr3 = Program {
        trajectory: &c.trajectory,
        meta: &c.meta,
        cuts: &c.cut_meta,
    };
    let e = Dialect::UrScript
        .write(&fr3, &servoj)
        .expect_err("not a UR");
    assert!(
        e.contains("planned for `fr3`") && e.contains("robot model=ur5e"),
        "{e}"
    );
}
