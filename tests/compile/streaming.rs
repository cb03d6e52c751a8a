//! Streaming to an FR3 at 1 kHz, one sample per control cycle: a program compiled at a
//! 1 ms period, written and read back, keeps the finite-difference velocity,
//! acceleration and jerk of its samples within the FR3's Cartesian limits, and of its
//! joints (where the file has them) within the FR3's joint limits. The recipe the docs
//! gave before (linear position and SLERP between 100 Hz samples) does not.

use carvec::compile::program::{compile, CompileOptions};
use carvec::compile::stream::{compile_to_writer, Outcome};
use carvec::eval::evaluate_source;
use carvec::motion::format::{Format, Parsed, Program, NOISE_SHARE};
use carvec::motion::rates::{joint_rates, pose_rates, Limits, Rates, FR3_ANGULAR, FR3_LINEAR};
use carvec::motion::{build_joints, slerp, MotionConfig, Pose, Sample};

/// One twist of the rope example on its board, and one of its straight grooves (fast
/// to compile in a debug build).
const PROGRAM: &str = "units mm
skills default
workpiece surface_z=-18.2 origin=(370, -35) heading=0deg size=(220, 70)
travel safe_z=12 speed=60mm/s
home at=(400, 0, 250)
set tool_tilt=4deg, plane_offset=-5
limits max_depth=9.5mm
use rope from \"std/rope\"
translate (30, 35) {
  rope(twists=1, pitch=13mm, radius=22mm)
}
cut line from (8, 7) to (58, 7) with plane_offset=-5.8, skill=straight_long
";

fn drawing() -> carvec::drawing::Drawing {
    let ev = evaluate_source("stream.carve", PROGRAM, None);
    assert!(
        !ev.diagnostics.iter().any(|d| d.is_error()),
        "{:?}",
        ev.diagnostics
    );
    ev.drawing.unwrap()
}

fn opts(period: f64) -> CompileOptions {
    CompileOptions {
        period,
        source: "stream.carve".into(),
    }
}

/// Asserts each rate is within its limit, naming the rate, the value and the time.
fn assert_within(rates: &Rates, limits: &Limits, what: &str) {
    for (order, name) in [(1, "speed"), (2, "acceleration"), (3, "jerk")] {
        let peak = rates.of_order(order);
        assert!(
            peak.value <= limits.of_order(order),
            "{what} {name} {:.4} at {:.3} s, limit {}",
            peak.value,
            peak.t,
            limits.of_order(order)
        );
    }
}

/// Checks a file read back: poses within the FR3's Cartesian limits, joints (if any)
/// within the arm's joint limits, at the file's period.
fn assert_streamable(parsed: &Parsed, period: f64, what: &str) {
    assert!(parsed.samples.len() > 1000, "{what}");
    let r = pose_rates(&parsed.samples, period);
    assert_within(&r.linear, &FR3_LINEAR, &format!("{what}: TCP"));
    assert_within(&r.angular, &FR3_ANGULAR, &format!("{what}: TCP angular"));
    if let Some(arm) = &parsed.arm {
        let limits = carvec::robot::arm_by_name(&arm.name)
            .map_or(carvec::robot::franka::FR3_LIMITS, |a| *a.limits());
        for (k, j) in joint_rates(&parsed.samples, arm.dof(), period)
            .iter()
            .enumerate()
        {
            let l = carvec::motion::rates::joint_limits(&limits, k);
            assert_within(j, &l, &format!("{what}: joint {}", k + 1));
        }
    }
}

#[test]
fn a_kilohertz_compile_streams_within_the_fr3_limits() {
    let d = drawing();
    let (compiled, diags) = compile(&d, &opts(0.001));
    let compiled = compiled.unwrap_or_else(|| panic!("{diags:?}"));
    let program = Program {
        trajectory: &compiled.trajectory,
        meta: &compiled.meta,
        cuts: &[],
    };
    let exact = pose_rates(&compiled.trajectory.samples, 0.001);
    for format in [Format::Traj, Format::Csv, Format::Json] {
        let text = format.dialect().write(&program);
        let parsed = format.dialect().parse(&text).unwrap();
        assert_streamable(&parsed, 0.001, format.dialect().name());
        // Rounding to the written decimals moves no peak by more than 1% of its limit
        // (at 1 µm, as 100 Hz files are written, the jerk would move by up to 4,000 m/s³).
        let written = pose_rates(&parsed.samples, 0.001);
        for order in 1..=3 {
            for (w, e, l) in [
                (&written.linear, &exact.linear, &FR3_LINEAR),
                (&written.angular, &exact.angular, &FR3_ANGULAR),
            ] {
                let (w, e) = (w.of_order(order).value, e.of_order(order).value);
                assert!(
                    (w - e).abs() <= NOISE_SHARE * l.of_order(order),
                    "{format:?} order {order}: {w} written, {e} planned"
                );
            }
        }
    }
    // The streamed compile (what `carvec --rate 1000 -o x.traj` runs) writes the same.
    let mut out = Vec::new();
    let (outcome, _) = compile_to_writer(&d, &opts(0.001), Format::Traj, &mut out);
    assert!(matches!(outcome, Outcome::Written(_)), "{outcome:?}");
    let parsed = Format::Traj
        .dialect()
        .parse(std::str::from_utf8(&out).unwrap())
        .unwrap();
    assert_eq!(parsed.period, Some(0.001));
    assert_streamable(&parsed, 0.001, "streamed .traj");
}

/// The samples of a 100 Hz file interpolated to 1 kHz the way the docs once said:
/// position linearly, orientation by SLERP.
fn linear_slerp(samples: &[Sample], sub: usize) -> Vec<Sample> {
    let mut out = Vec::with_capacity(samples.len() * sub);
    for w in samples.windows(2) {
        for k in 0..sub {
            let s = k as f64 / sub as f64;
            let (a, b) = (&w[0].pose, &w[1].pose);
            let mut x = w[0];
            x.pose = Pose::new(
                a.position + (b.position - a.position) * s,
                slerp(&a.orientation, &b.orientation, s),
            );
            out.push(x);
        }
    }
    out.extend(samples.last().copied());
    out
}

#[test]
fn the_old_linear_slerp_recipe_breaks_the_angular_limits() {
    let d = drawing();
    let (compiled, _) = compile(&d, &opts(0.01));
    let compiled = compiled.expect("compiles");
    let text = Format::Traj.dialect().write(&Program {
        trajectory: &compiled.trajectory,
        meta: &compiled.meta,
        cuts: &[],
    });
    let parsed = Format::Traj.dialect().parse(&text).unwrap();
    let r = pose_rates(&linear_slerp(&parsed.samples, 10), 0.001);
    // Each 100 Hz sample is a corner: the velocity steps there within one 1 ms cycle.
    assert!(
        r.angular.accel.value > FR3_ANGULAR.accel,
        "{:?}",
        r.angular.accel
    );
    assert!(
        r.angular.jerk.value > FR3_ANGULAR.jerk,
        "{:?}",
        r.angular.jerk
    );
}

/// The joint planner's output streamed at 1 kHz keeps the FR3's joint velocity,
/// acceleration and jerk limits at every millisecond: both cuts, the moves between them
/// and the return home. The redundant arm's self-motion is a rate, faded in and out at
/// each block's ends, and the written joints follow the block's checked path, so the
/// file's rate does not change them. The compile's own joint checks run at 1 kHz too.
#[test]
fn planned_joints_stream_within_the_fr3_joint_limits() {
    let d = drawing();
    let (compiled, diags) = compile(&d, &opts(0.001));
    let compiled = compiled.unwrap_or_else(|| panic!("{diags:?}"));
    let paths: Vec<_> = compiled.cuts.iter().map(|c| c.path.clone()).collect();
    let cfg = MotionConfig::from_settings(&d.settings, 0.001);
    let traj = build_joints(&paths, &cfg).expect("the FR3 carries the two cuts");
    assert!(traj.arm.is_some());
    let program = Program {
        trajectory: &traj,
        meta: &compiled.meta,
        cuts: &[],
    };
    for format in [Format::Traj, Format::JointsCsv] {
        let text = format.dialect().write(&program);
        let mut parsed = format.dialect().parse(&text).unwrap();
        if format == Format::JointsCsv {
            // Joints only: the poses are not in the file.
            parsed.arm.as_mut().unwrap().name = "fr3".into();
            let j = joint_rates(&parsed.samples, 7, 0.001);
            for (k, r) in j.iter().enumerate() {
                let l = carvec::motion::rates::joint_limits(&carvec::robot::franka::FR3_LIMITS, k);
                assert_within(r, &l, &format!("joints-csv: joint {}", k + 1));
            }
            continue;
        }
        assert_eq!(parsed.arm.as_ref().map(|a| a.name.as_str()), Some("fr3"));
        assert_streamable(&parsed, 0.001, format.dialect().name());
    }
}
