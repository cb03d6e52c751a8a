//! ROS 2 `trajectory_msgs/msg/JointTrajectory` of the planned joints.
//!
//! The message as JSON, which is also YAML (a JSON document is a YAML flow document), so
//! `ros2 topic pub`, a `FollowJointTrajectory` goal written from Python (`yaml.safe_load`)
//! and any JSON reader take it: `header` (stamp 0, `frame_id` empty: the controller starts
//! it on receipt), `joint_names` (the arm's ROS joint names, `fr3_joint1` …), and one
//! point per sample with `positions` (rad, the decimals of the `.traj`), `velocities`
//! (rad/s, central differences of the positions, 0 at the first and last point, where the
//! program is at rest), empty `accelerations` and `effort`, and `time_from_start` as
//! `{sec, nanosec}`. Each point is one line, so files diff well. See
//! `docs/robots/ros2.md`.

use super::{ReadBack, ReadTarget};
use crate::motion::format::{push_fixed_bytes, Facts, ParseError, Program};
use serde_json::Value;

/// Decimals of the velocities (rad/s).
const VELOCITY_DECIMALS: u32 = 6;

/// The message for a trajectory with joints; an error for one without.
pub fn write(program: &Program) -> Result<String, String> {
    let traj = program.trajectory;
    let arm = traj
        .arm
        .as_ref()
        .ok_or("the trajectory carries no joints (it was not planned on an arm)")?;
    let dof = arm.dof();
    let layout = Facts::of(traj).layout();
    let s = &traj.samples;
    if let Some(bad) = s
        .iter()
        .find(|x| x.joints[..dof].iter().any(|q| !q.is_finite()))
    {
        return Err(format!("the joints at {:.3} s are not finite", bad.t));
    }
    let mut out = String::with_capacity(256);
    out.push_str("{\n\"header\": {\"stamp\": {\"sec\": 0, \"nanosec\": 0}, \"frame_id\": \"\"},\n");
    let names: Vec<String> = arm.joint_names.iter().map(|n| format!("\"{n}\"")).collect();
    out.push_str(&format!(
        "\"joint_names\": [{}],\n\"points\": [\n",
        names.join(", ")
    ));
    // Points formatted in parallel chunks, joined in order (the same bytes for any
    // number of threads).
    use rayon::prelude::*;
    const CHUNK: usize = 8192;
    let starts: Vec<usize> = (0..s.len()).step_by(CHUNK).collect();
    let parts: Vec<Vec<u8>> = starts
        .par_iter()
        .map(|&from| {
            let mut part = Vec::with_capacity(320 * CHUNK);
            for i in from..(from + CHUNK).min(s.len()) {
                push_point(&mut part, s, i, dof, layout.decimals.joint);
            }
            part
        })
        .collect();
    out.reserve(parts.iter().map(Vec::len).sum::<usize>() + 8);
    for p in &parts {
        out.push_str(std::str::from_utf8(p).expect("points are ASCII"));
    }
    out.push_str("]\n}\n");
    Ok(out)
}

/// Appends point `i` of `s` (with the comma and line break after it).
fn push_point(out: &mut Vec<u8>, s: &[crate::motion::Sample], i: usize, dof: usize, decimals: u32) {
    let x = &s[i];
    out.extend_from_slice(b"{\"positions\": [");
    for (k, q) in x.joints[..dof].iter().enumerate() {
        if k > 0 {
            out.extend_from_slice(b", ");
        }
        push_fixed_bytes(out, *q, decimals);
    }
    out.extend_from_slice(b"], \"velocities\": [");
    for k in 0..dof {
        if k > 0 {
            out.extend_from_slice(b", ");
        }
        let v = if i == 0 || i + 1 == s.len() {
            0.0
        } else {
            (s[i + 1].joints[k] - s[i - 1].joints[k]) / (s[i + 1].t - s[i - 1].t)
        };
        push_fixed_bytes(out, v, VELOCITY_DECIMALS);
    }
    let ns = (x.t * 1e9).round() as u64;
    let mut digits = itoa::Buffer::new();
    out.extend_from_slice(
        b"], \"accelerations\": [], \"effort\": [], \"time_from_start\": {\"sec\": ",
    );
    out.extend_from_slice(digits.format(ns / 1_000_000_000).as_bytes());
    out.extend_from_slice(b", \"nanosec\": ");
    out.extend_from_slice(digits.format(ns % 1_000_000_000).as_bytes());
    out.extend_from_slice(b"}}");
    out.extend_from_slice(if i + 1 == s.len() { b"\n" } else { b",\n" });
}

/// Reads a message back: one target per point, its joints and time.
pub fn parse(text: &str) -> Result<ReadBack, ParseError> {
    let v: Value = serde_json::from_str(text)
        .map_err(|e| ParseError::new(e.line(), format!("not a JSON message: {e}")))?;
    let names = v
        .get("joint_names")
        .and_then(Value::as_array)
        .ok_or_else(|| ParseError::new(0, "missing `joint_names`"))?;
    let points = v
        .get("points")
        .and_then(Value::as_array)
        .ok_or_else(|| ParseError::new(0, "missing `points`"))?;
    let mut targets = Vec::with_capacity(points.len());
    let mut last = f64::NEG_INFINITY;
    for (i, p) in points.iter().enumerate() {
        let at = |m: &str| ParseError::new(0, format!("point {i}: {m}"));
        let positions: Vec<f64> = p
            .get("positions")
            .and_then(Value::as_array)
            .ok_or_else(|| at("missing `positions`"))?
            .iter()
            .map(|x| x.as_f64().ok_or_else(|| at("a position is not a number")))
            .collect::<Result<_, _>>()?;
        if positions.len() != names.len() {
            return Err(at(&format!(
                "{} positions for {} joints",
                positions.len(),
                names.len()
            )));
        }
        let time = p
            .get("time_from_start")
            .ok_or_else(|| at("missing `time_from_start`"))?;
        let field = |k: &str| {
            time.get(k)
                .and_then(Value::as_u64)
                .ok_or_else(|| at(&format!("`time_from_start.{k}` is not a count")))
        };
        let (sec, nanosec) = (field("sec")?, field("nanosec")?);
        if nanosec >= 1_000_000_000 {
            return Err(at("`nanosec` is a second or more"));
        }
        let t = sec as f64 + nanosec as f64 * 1e-9;
        if t <= last {
            return Err(at("`time_from_start` does not increase"));
        }
        last = t;
        targets.push(ReadTarget {
            t,
            pose: None,
            joints: positions,
            blend: 0.0,
            run: None,
            status_turn: None,
        });
    }
    let joint_names = names
        .iter()
        .map(|n| {
            n.as_str()
                .map(str::to_string)
                .ok_or_else(|| ParseError::new(0, "a joint name is not a string"))
        })
        .collect::<Result<_, _>>()?;
    Ok(ReadBack {
        tool: None,
        base: None,
        joint_names,
        targets,
    })
}
