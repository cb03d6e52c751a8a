//! `--format joints-csv`: the arm's joints only, for joint-space streaming (a ROS 2
//! `JointTrajectory`, libfranka's joint position control). A header row `t,<joint names>`
//! with the names of the maker's ROS description, then one row per sample: time (s) and
//! the joints (rad). The poses are not in the file; `.traj` has both.

use super::{
    joints_from, number, push_fixed_bytes, push_joints, push_rows, Facts, Layout, ParseError,
    Parsed, Program, TrajectoryFormat,
};
use crate::motion::{ArmInfo, Pose, Sample, SegmentKind};

/// The `joints-csv` dialect.
#[derive(Debug, Clone, Copy, Default)]
pub struct JointsCsv;

/// The header row: `t` and the arm's joint names.
pub fn header(facts: &Facts) -> String {
    let mut h = String::from("t");
    if let Some(arm) = &facts.arm {
        for n in &arm.joint_names {
            h.push(',');
            h.push_str(n);
        }
    }
    h
}

pub(super) fn row(out: &mut Vec<u8>, s: &Sample, layout: &Layout) {
    push_fixed_bytes(out, s.t, layout.decimals.time);
    push_joints(out, s, layout, b',', push_fixed_bytes);
    out.push(b'\n');
}

impl TrajectoryFormat for JointsCsv {
    fn name(&self) -> &'static str {
        "joints-csv"
    }

    fn extension(&self) -> &'static str {
        "csv"
    }

    fn write(&self, program: &Program) -> String {
        let facts = Facts::of(program.trajectory);
        let samples = &program.trajectory.samples;
        let mut out = String::with_capacity(100 * samples.len() + 64);
        out.push_str(&header(&facts));
        out.push('\n');
        push_rows(&mut out, samples, row, &facts.layout());
        out
    }

    /// Reads the joints back; the poses, kinds and cuts are not in the file (poses are
    /// left at the origin, kinds `travel`).
    fn parse(&self, text: &str) -> Result<Parsed, ParseError> {
        let mut lines = text.lines();
        let head = lines
            .next()
            .ok_or_else(|| ParseError::new(1, "empty file"))?;
        let names: Vec<&str> = head.split(',').collect();
        if names.first() != Some(&"t") {
            return Err(ParseError::new(
                1,
                format!("expected `t,…`, found `{head}`"),
            ));
        }
        let dof = names.len() - 1;
        let mut samples = Vec::new();
        for (i, line) in lines.enumerate() {
            let n = i + 2;
            let fields: Vec<&str> = line.split(',').collect();
            if fields.len() != dof + 1 {
                return Err(ParseError::new(
                    n,
                    format!("expected {} columns, found {}", dof + 1, fields.len()),
                ));
            }
            samples.push(Sample {
                t: number(fields[0], "t", n)?,
                pose: Pose::new(nalgebra::Vector3::zeros(), Default::default()),
                kind: SegmentKind::Travel,
                cut: None,
                joints: joints_from(&fields[1..], n)?,
            });
        }
        Ok(Parsed {
            period: None,
            meta: None,
            home: None,
            samples,
            cuts: Vec::new(),
            arm: Some(ArmInfo {
                name: String::new(),
                title: String::new(),
                joint_names: names[1..].iter().map(|s| s.to_string()).collect(),
                home: Vec::new(),
            }),
        })
    }
}
