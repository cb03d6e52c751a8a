//! The tool's flange-to-TCP transform has one definition, and what a `.traj` header says
//! is what the arm holds: an example is compiled, its `.traj` parsed back, and with the
//! header's `flange_to_tcp` (`F_T_EE`) the FR3's forward kinematics put the flange at
//! `tcp * F_T_EE⁻¹` for the file's own TCP poses, with the tool's z-axis along the
//! flange-to-TCP direction (the shaft runs through the flange centre to the edge). For
//! the default `tool` the transform is the fixture the shipped demonstrations were
//! recorded with, `GougeFixture::default()`; a program's own mount comes through the
//! same way; the joint planner and its checks use the same transform.

use crate::evaluated::drawing;
use carvec::compile::program::{compile, CompileOptions, DEFAULT_PERIOD};
use carvec::drawing::Drawing;
use carvec::eval::{evaluate_path, evaluate_source};
use carvec::motion::format::{Format, Parsed, Program};
use carvec::motion::{Pose, SegmentKind};
use carvec::robot::{self, GougeFixture, IkOptions};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use std::path::Path;

/// Compiles `d` and parses its `.traj` back.
fn traj(name: &str, d: &Drawing) -> Parsed {
    let opts = CompileOptions {
        period: DEFAULT_PERIOD,
        source: name.to_string(),
    };
    let (compiled, diags) = compile(d, &opts);
    let c = compiled.unwrap_or_else(|| {
        let m: Vec<&str> = diags.iter().map(|d| d.message.as_str()).collect();
        panic!("{name} does not compile: {m:?}")
    });
    let program = Program {
        trajectory: &c.trajectory,
        meta: &c.meta,
        cuts: &c.cut_meta,
    };
    let text = Format::Traj.dialect().write(&program);
    Format::Traj
        .dialect()
        .parse(&text)
        .expect("the .traj parses")
}

fn iso(p: &Pose) -> Isometry3<f64> {
    Isometry3::from_parts(p.position.into(), p.orientation)
}

/// The header's `flange_to_tcp` as an isometry.
fn header_f_t_ee(parsed: &Parsed) -> Isometry3<f64> {
    iso(&parsed
        .meta
        .as_ref()
        .expect("a .traj has a header")
        .tool
        .flange_to_tcp)
}

/// The flange-to-TCP transform the joint planner plans with.
fn planner_tool(d: &Drawing) -> Isometry3<f64> {
    carvec::motion::MotionConfig::from_settings(&d.settings, DEFAULT_PERIOD)
        .robot
        .tool
        .to_iso()
}

fn assert_same(a: &Isometry3<f64>, b: &Isometry3<f64>, pos_tol: f64, rot_tol: f64) {
    let dp = (a.translation.vector - b.translation.vector).norm();
    let dr = a.rotation.angle_to(&b.rotation);
    assert!(dp < pos_tol && dr < rot_tol, "{a} vs {b}: {dp} m, {dr} rad");
}

/// The shaft runs through the flange centre: the TCP's z-axis points along the flange to
/// TCP direction, `distance` from the flange centre.
fn assert_shaft_through_flange(f_t_ee: &Isometry3<f64>, distance: f64) {
    let t = f_t_ee.translation.vector;
    let z = f_t_ee.rotation * Vector3::z();
    assert!(
        (t.norm() - distance).abs() < 1e-6,
        "{} vs {distance}",
        t.norm()
    );
    assert!(
        (t.normalize() - z).norm() < 1e-5,
        "shaft {z} vs flange to TCP {t}"
    );
}

/// For TCP poses of the file's cuts: the arm (FR3 inverse then forward kinematics, with
/// the header's transform) holds the flange at `tcp * F_T_EE⁻¹` and the TCP on the
/// shaft. Returns how many of the poses were checked.
fn check_with_fk(parsed: &Parsed, f_t_ee: &Isometry3<f64>) -> usize {
    let opts = IkOptions::default();
    let cut_samples: Vec<_> = parsed
        .samples
        .iter()
        .filter(|s| s.kind == SegmentKind::Cut)
        .collect();
    assert!(!cut_samples.is_empty());
    let step = (cut_samples.len() / 40).max(1);
    let mut held = 0;
    for s in cut_samples.iter().step_by(step) {
        let tcp = iso(&s.pose);
        let flange = tcp * f_t_ee.inverse();
        // The shaft through the flange centre, in the base frame.
        let shaft = tcp.rotation * Vector3::z();
        let d = tcp.translation.vector - flange.translation.vector;
        assert!((d.normalize() - shaft).norm() < 1e-5, "at t = {}", s.t);
        let Some(q) = robot::solve(&tcp, f_t_ee, &opts) else {
            continue;
        };
        held += 1;
        assert!(robot::within_limits(&q));
        assert_same(&robot::flange_pose(&q), &flange, 1e-4, 1e-3);
        assert_same(&robot::tool_pose(&q, f_t_ee), &tcp, 1e-4, 1e-3);
    }
    held
}

#[test]
fn default_tool_is_the_demonstrations_fixture_and_the_arm_holds_it() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/rope.carve");
    let d = drawing("rope", evaluate_path(&path));
    let parsed = traj("rope", &d);
    let f = header_f_t_ee(&parsed);
    // The file writes positions to 1 µm and quaternions to 1e-9.
    assert_same(&f, &GougeFixture::default().f_t_ee(), 2e-6, 1e-8);
    assert_same(&f, &d.settings.tool.f_t_ee(), 2e-6, 1e-8);
    assert_shaft_through_flange(&f, 0.150);
    let held = check_with_fk(&parsed, &f);
    // The built-in skills come from demonstrations held by the arm with this fixture.
    assert!(held >= 30, "the FR3 holds only {held} of the cut poses");
    // The joint planner and its checks hold the same tool.
    assert_same(&f, &planner_tool(&d), 2e-6, 1e-8);
    // The load goes to the header too.
    let load = parsed
        .meta
        .unwrap()
        .tool
        .load
        .expect("a load in the header");
    assert_eq!((load.mass, load.com), (0.5, [0.0, 0.0, 0.06]));
}

#[test]
fn a_programs_own_mount_reaches_the_header_and_the_joint_planner() {
    let src = "tool tcp_pitch=50deg tcp_distance=140 tcp_spin=30deg mass=0.8 com=(0, 10, 50)\n\
               workpiece origin=(480, -90)\n\
               cut line from (0, 0) to (30, 0)\n\
               cut arc center (60, 0) radius 20 from 180deg to 90deg cw\n";
    let d = drawing("mount", evaluate_source("mount.carve", src, None));
    let fixture = GougeFixture {
        pitch: 50f64.to_radians(),
        edge_distance: 0.140,
        spin: 30f64.to_radians(),
    };
    assert_eq!(d.settings.tool.fixture(), fixture);
    let parsed = traj("mount", &d);
    let f = header_f_t_ee(&parsed);
    assert_same(&f, &fixture.f_t_ee(), 2e-6, 1e-8);
    assert_shaft_through_flange(&f, 0.140);
    check_with_fk(&parsed, &f);
    assert_same(&f, &planner_tool(&d), 2e-6, 1e-8);
    let load = parsed.meta.unwrap().tool.load.unwrap();
    assert!((load.mass - 0.8).abs() < 1e-9);
    assert!((Vector3::from(load.com) - Vector3::new(0.0, 0.01, 0.05)).norm() < 1e-9);
}

/// The definition this replaced: a pitch about flange x with a translation chosen apart
/// from it. Read as written its shaft points 120° away from the flange-to-TCP direction,
/// which is what the check above catches.
#[test]
fn the_old_free_translation_put_the_tcp_off_the_shaft() {
    let p = 60f64.to_radians();
    let old = Isometry3::from_parts(
        Vector3::new(0.0, 0.150 * p.sin(), 0.150 * p.cos()).into(),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), p),
    );
    let t = old.translation.vector.normalize();
    let z = old.rotation * Vector3::z();
    assert!((t.dot(&z).acos().to_degrees() - 120.0).abs() < 1e-9);
}
