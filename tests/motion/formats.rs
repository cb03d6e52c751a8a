//! Output formats: golden files of a small hand-made trajectory in every format, a golden
//! `.traj` of a built program, read-back equality, and parser errors with line numbers.

use crate::common::{cut_path, settings};
use carvec::motion::format::{CutDistribution, CutMeta, Format, Meta, Program, Setup, ToolInfo};
use carvec::motion::{build, MotionConfig, Pose, Sample, SegmentKind, Trajectory};
use carvec::robot::GougeFixture;
use nalgebra::{UnitQuaternion, Vector3};

/// Time, position, roll-pitch-yaw, kind, cut.
type Row = (f64, [f64; 3], [f64; 3], SegmentKind, Option<usize>);

fn small() -> Trajectory {
    use SegmentKind::*;
    let rows: [Row; 8] = [
        (0.0, [0.4, 0.0, 0.25], [0.0, 0.0, 0.0], Home, Some(0)),
        (0.1, [0.41, -0.005, 0.1], [0.0, 0.1, 0.0], Home, Some(0)),
        (
            0.2,
            [0.42, -0.01, -0.01],
            [0.0, 0.3, 0.1],
            Approach,
            Some(0),
        ),
        (0.3, [0.43, -0.01, -0.0192], [0.05, 0.35, 0.1], Cut, Some(0)),
        (0.4, [0.44, -0.01, -0.01], [0.0, 0.3, 0.2], Retract, Some(0)),
        (0.5, [0.45, 0.0, -0.006], [0.0, 0.2, 1.0], Travel, Some(1)),
        (0.6, [0.46, 0.0, -0.0192], [0.0, 0.3, 1.5], Cut, Some(1)),
        (0.7, [0.4, 0.0, 0.25], [0.0, 0.0, 0.0], Home, None),
    ];
    let samples = rows
        .iter()
        .map(|&(t, p, e, kind, cut)| Sample {
            t,
            pose: Pose::new(
                Vector3::from(p),
                UnitQuaternion::from_euler_angles(e[0], e[1], e[2]),
            ),
            kind,
            cut,
            joints: [0.0; 7],
        })
        .collect();
    Trajectory {
        period: 0.1,
        samples,
        home: Pose::new(Vector3::new(0.4, 0.0, 0.25), UnitQuaternion::identity()),
        segments: Vec::new(),
        arm: None,
    }
}

fn meta() -> Meta {
    Meta {
        tool: ToolInfo::from_tool(&settings(None).tool),
        setup: Some(Setup::from_settings(&settings(None))),
        library: "default".into(),
        source: "examples/two cuts.carve".into(),
    }
}

fn cut_meta() -> Vec<CutMeta> {
    vec![
        CutMeta {
            index: 0,
            info: serde_json::json!({"line": 12, "skill": "straight_short", "posterior": 0.97}),
            distribution: Some(CutDistribution {
                state: "position + quaternion log in the cut's local frame".into(),
                state_layout: vec!["px".into()],
                dofs: 1,
                basis_count: 2,
                basis_width: 0.02,
                basis_centres: vec![0.0, 1.0],
                mean: vec![0.001, -0.002],
                covariance: vec![1e-6, 0.0, 0.0, 1e-6],
                cut_phases: [0.3, 0.7],
                phase_to_time: vec![[0.0, 0.2], [1.0, 0.4]],
                frame_origin: [0.42, -0.01, -0.0182],
                frame_orientation: [0.0, 0.0, 0.0, 1.0],
                tool_rotation: [0.0, 0.0, 0.0, 1.0],
            }),
        },
        CutMeta {
            index: 1,
            info: serde_json::json!({"line": 13}),
            distribution: None,
        },
    ]
}

fn text(format: Format, traj: &Trajectory) -> String {
    let (meta, cuts) = (meta(), cut_meta());
    format.dialect().write(&Program {
        trajectory: traj,
        meta: &meta,
        cuts: &cuts,
    })
}

#[test]
fn golden_traj() {
    insta::assert_snapshot!(text(Format::Traj, &small()));
}

#[test]
fn golden_json() {
    insta::assert_snapshot!(text(Format::Json, &small()));
}

#[test]
fn golden_csv() {
    insta::assert_snapshot!(text(Format::Csv, &small()));
}

#[test]
fn golden_built_program() {
    let cuts = [
        cut_path(0, [0.45, -0.05], 0.0, 0.02, 0.0, 40),
        cut_path(1, [0.47, 0.01], 1.8, 0.02, 25.0, 40),
    ];
    let traj = build(
        &cuts,
        &MotionConfig::from_settings(&settings(Some([0.42, 0.0, 0.1])), 0.25),
    )
    .unwrap();
    insta::assert_snapshot!(text(Format::Traj, &traj));
}

#[test]
fn read_back_equals_written() {
    let traj = small();
    for format in Format::ALL {
        let parsed = format.dialect().parse(&text(format, &traj)).unwrap();
        assert_eq!(parsed.samples.len(), traj.samples.len());
        for (a, b) in parsed.samples.iter().zip(&traj.samples) {
            assert_eq!((a.kind, a.cut), (b.kind, b.cut));
            assert!((a.t - b.t).abs() < 1e-9);
            assert!((a.pose.position - b.pose.position).norm() < 1e-6);
            let (qa, qb) = (a.pose.orientation.coords, b.pose.orientation.coords);
            assert!((qa - qb).norm() < 2e-9, "{format:?}");
        }
        if format != Format::Csv {
            assert_eq!(parsed.period, Some(0.1));
            let m = parsed.meta.unwrap();
            assert_eq!(
                (m.library.as_str(), m.source.as_str(), m.tool.name.as_str()),
                ("default", "examples/two cuts.carve", "gouge")
            );
            let f = m.tool.flange_to_tcp;
            let expected = ToolInfo::from_tool(&settings(None).tool).flange_to_tcp;
            assert!((f.position - expected.position).norm() < 1e-6);
            assert!(f.orientation.angle_to(&expected.orientation) < 1e-8);
            let (la, lb) = (
                m.tool.load.unwrap(),
                ToolInfo::from_tool(&settings(None).tool).load.unwrap(),
            );
            assert!((la.mass - lb.mass).abs() < 1e-6);
            assert!(la
                .com
                .iter()
                .zip(&lb.com)
                .all(|(a, b)| (a - b).abs() < 1e-6));
        }
    }
    let parsed = Format::Json
        .dialect()
        .parse(&text(Format::Json, &traj))
        .unwrap();
    assert_eq!(parsed.cuts, cut_meta());
}

#[test]
fn flange_transform_is_the_gouge_fixture_with_the_tcp_on_the_shaft() {
    let tool = settings(None).tool;
    let info = ToolInfo::from_tool(&tool);
    let m = info.f_t_ee_column_major();
    let f = GougeFixture::default().f_t_ee_column_major();
    for (a, b) in m.iter().zip(&f) {
        assert!((a - b).abs() < 1e-12, "{m:?} vs {f:?}");
    }
    // Column-major: the last column is the translation, the third the tool z-axis; the
    // TCP lies on the shaft, 150 mm from the flange centre, 60 degrees from the flange axis.
    let t = nalgebra::Vector3::new(m[12], m[13], m[14]);
    let z = nalgebra::Vector3::new(m[8], m[9], m[10]);
    assert!((t.norm() - 0.150).abs() < 1e-12);
    assert!((t.normalize() - z).norm() < 1e-12);
    assert!((z.z - 60f64.to_radians().cos()).abs() < 1e-12);
    assert_eq!(m[15], 1.0);
    let load = info.load.unwrap();
    assert_eq!((load.mass, load.com), (0.5, [0.0, 0.0, 0.06]));
}

#[test]
fn traj_header_values_with_line_breaks_round_trip() {
    let mut meta = meta();
    meta.source = "odd\nname\\.carve".into();
    let traj = small();
    let out = Format::Traj.dialect().write(&Program {
        trajectory: &traj,
        meta: &meta,
        cuts: &[],
    });
    assert_eq!(
        out.lines().filter(|l| l.starts_with("# source:")).count(),
        1
    );
    let parsed = Format::Traj.dialect().parse(&out).unwrap();
    assert_eq!(parsed.meta.unwrap().source, meta.source);
}

fn parse_err(format: Format, text: &str) -> String {
    format.dialect().parse(text).unwrap_err().to_string()
}

#[test]
fn parser_errors_name_the_line() {
    let good = text(Format::Traj, &small());
    assert_eq!(
        parse_err(Format::Traj, "hello\n"),
        "line 1: expected `# carvec-traj 1`, found `hello`"
    );
    let lines: Vec<&str> = good.lines().collect();
    let header = lines.iter().take_while(|l| l.starts_with('#')).count();
    let mut bad: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
    bad[header + 2] = bad[header + 2].replace("approach", "plunge");
    assert_eq!(
        parse_err(Format::Traj, &bad.join("\n")),
        format!("line {}: unknown segment kind `plunge`", header + 3)
    );
    let mut bad: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
    bad[header + 1] = bad[header + 1]
        .split(' ')
        .take(8)
        .collect::<Vec<_>>()
        .join(" ");
    assert_eq!(
        parse_err(Format::Traj, &bad.join("\n")),
        format!("line {}: expected 10 columns, found 8", header + 2)
    );
    let mut bad: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
    bad[header] = bad[header].replacen("0.000000", "zero", 1);
    assert_eq!(
        parse_err(Format::Traj, &bad.join("\n")),
        format!("line {}: `t` is not a number: `zero`", header + 1)
    );
    let truncated: String = lines[..lines.len() - 1].join("\n");
    assert!(parse_err(Format::Traj, &truncated).contains("header says `8` samples, the file has 7"));

    let csv = text(Format::Csv, &small());
    assert!(parse_err(Format::Csv, &csv.replace("qw,kind", "w,kind"))
        .starts_with("line 1: expected header"));
    let bad_csv = csv.replacen(",cut,0", ",cut,first", 1);
    assert_eq!(
        parse_err(Format::Csv, &bad_csv),
        "line 5: cut index is not a number: `first`"
    );

    let json = text(Format::Json, &small());
    assert!(
        parse_err(Format::Json, &json.replace("carvec-trajectory", "other"))
            .contains("expected `carvec-trajectory` version 1")
    );
    assert!(parse_err(Format::Json, "{").starts_with("line 1: invalid trajectory json"));
    assert!(
        parse_err(Format::Json, &json.replace("\"retract\"", "\"lift\""))
            .contains("sample 4: unknown segment kind \"lift\"")
    );
}

/// The small trajectory with the FR3's seven joint columns.
fn small_with_joints() -> Trajectory {
    let mut traj = small();
    traj.arm = Some(carvec::motion::ArmInfo::of(
        &carvec::robot::franka::FR3,
        &[0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785],
    ));
    for (i, s) in traj.samples.iter_mut().enumerate() {
        s.joints = [0.1 * i as f64, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    }
    traj
}

#[test]
fn the_cell_reads_back_from_traj_and_json() {
    let mut s = settings(None);
    s.workpiece.heading = 30f64.to_radians();
    let setup = Setup::from_settings(&s);
    let mut with_cell = meta();
    with_cell.setup = Some(setup);
    let traj = small_with_joints();
    for format in [Format::Traj, Format::Json] {
        let text = format.dialect().write(&Program {
            trajectory: &traj,
            meta: &with_cell,
            cuts: &[],
        });
        let back = format.dialect().parse(&text).unwrap().meta.unwrap();
        let got = back.setup.expect("the cell is in the file");
        let b = &got.board;
        assert!(
            (b.surface_z() - s.workpiece.surface_z).abs() < 1e-9,
            "{format:?}"
        );
        assert!((b.frame.position.x - 0.48).abs() < 1e-9);
        assert!((b.frame.position.y + 0.09).abs() < 1e-9);
        let heading = b.frame.orientation.euler_angles().2;
        assert!((heading - 30f64.to_radians()).abs() < 1e-8, "{heading}");
        assert_eq!(b.size, Some([0.3, 0.08]));
        assert_eq!(b.thickness, 0.03);
        assert_eq!((got.safe_z, got.clearance), (0.012, 0.005));
        for ((name, a), (_, b)) in got.limits.named().iter().zip(setup.limits.named()) {
            assert!((a - b).abs() < 1e-6, "{format:?} {name}: {a} vs {b}");
        }
        // The joint limits travel with the joint columns: the FR3's published ones.
        let l = got.joint_limits.expect("joint limits with joint columns");
        let fr3 = carvec::robot::franka::FR3_LIMITS;
        assert_eq!((l.q_min, l.q_max), (fr3.q_min, fr3.q_max), "{format:?}");
        assert_eq!(
            (l.qd_max, l.qdd_max, l.qddd_max),
            (fr3.qd_max, fr3.qdd_max, fr3.qddd_max)
        );
    }
    // Without joint columns the joint limits are not written (nothing held the joints).
    let text = text(Format::Traj, &small());
    assert!(!text.contains("joint_position_min"));
    let back = Format::Traj.dialect().parse(&text).unwrap().meta.unwrap();
    assert!(back.setup.unwrap().joint_limits.is_none());
    // A file without the cell reads back without it.
    let mut bare = meta();
    bare.setup = None;
    for format in [Format::Traj, Format::Json] {
        let text = format.dialect().write(&Program {
            trajectory: &small(),
            meta: &bare,
            cuts: &[],
        });
        assert!(!text.contains("surface_z"), "{format:?}");
        assert_eq!(
            format.dialect().parse(&text).unwrap().meta.unwrap().setup,
            None
        );
    }
}

#[test]
fn cell_header_errors_name_the_line() {
    let good = text(Format::Traj, &small());
    let line = |key: &str| good.lines().position(|l| l.starts_with(key)).unwrap() + 1;
    let bad = good.replace("# surface_z: -0.018200 m", "# surface_z: -0.020000 m");
    assert_eq!(
        parse_err(Format::Traj, &bad),
        format!(
            "line {}: `surface_z` and the height of `workpiece_frame` differ",
            line("# surface_z")
        )
    );
    let bad = good.replace("max_depth=", "depth=");
    assert_eq!(
        parse_err(Format::Traj, &bad),
        format!("line {}: `limits`: missing `max_depth`", line("# limits"))
    );
    let bad = good.replace(
        "# workpiece_size: 0.300000 0.080000 m",
        "# workpiece_size: 0.3 m",
    );
    assert!(parse_err(Format::Traj, &bad).contains("`workpiece_size` needs 2 numbers"));
}

#[test]
fn parsers_read_any_number_of_decimals() {
    // More decimals than carvec writes at 100 Hz (as a 1 kHz file has), and fewer.
    let good = text(Format::Traj, &small_with_joints());
    let longer = good
        .replace(" 0.410000 ", " 0.410000123456 ")
        .replace(" -0.785000000", " -0.78500000012");
    assert_ne!(longer, good);
    let a = Format::Traj.dialect().parse(&longer).unwrap();
    assert!((a.samples[1].pose.position.x - 0.410000123456).abs() < 1e-15);
    assert!((a.samples[0].joints[1] + 0.78500000012).abs() < 1e-15);
    let shorter = good.replace(" 0.410000 ", " 0.41 ");
    let b = Format::Traj.dialect().parse(&shorter).unwrap();
    assert_eq!(b.samples[1].pose.position.x, 0.41);
    let csv = text(Format::Csv, &small()).replace(",0.410000,", ",0.41000000789,");
    let c = Format::Csv.dialect().parse(&csv).unwrap();
    assert_eq!(c.samples[1].pose.position.x, 0.41000000789);
}

#[test]
fn a_kilohertz_file_is_written_to_the_nanometre() {
    let mut traj = small_with_joints();
    traj.period = 0.001;
    for (i, s) in traj.samples.iter_mut().enumerate() {
        s.t = i as f64 * 0.001;
        s.pose.position.x += 1.234e-9;
    }
    for format in Format::EVERY {
        let out = format.dialect().write(&Program {
            trajectory: &traj,
            meta: &meta(),
            cuts: &[],
        });
        let back = format.dialect().parse(&out).unwrap();
        for (a, b) in back.samples.iter().zip(&traj.samples) {
            assert!((a.t - b.t).abs() < 1e-12, "{format:?}");
            for k in 0..7 {
                assert!((a.joints[k] - b.joints[k]).abs() <= 5e-10, "{format:?}");
            }
            if format != Format::JointsCsv {
                assert!(
                    (a.pose.position - b.pose.position).norm() <= 1e-9,
                    "{format:?}"
                );
                let (qa, qb) = (a.pose.orientation.coords, b.pose.orientation.coords);
                assert!((qa - qb).norm() < 1e-9, "{format:?}");
            }
        }
    }
    // 1 kHz: positions with 9 decimals; 100 Hz keeps 6.
    let out = text(Format::Traj, &traj);
    assert!(out.contains("\n0.001000 0.410000001 "), "{out}");
    assert!(text(Format::Traj, &small()).contains("\n0.100000 0.410000 "));
}
