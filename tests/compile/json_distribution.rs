//! The `.json` output's per-cut adapted distribution is enough to evaluate the ProMP
//! online: from the file alone (basis from the stated centres and width, the conditioned
//! mean weights, the phase-to-time knots, the frame and the tool rotation) the mean path
//! reproduces the cutting samples of the same file.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde_json::Value;

use crate::common::carvec;

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn quat(v: &[f64]) -> UnitQuaternion<f64> {
    UnitQuaternion::new_unchecked(Quaternion::new(v[3], v[0], v[1], v[2]))
}

/// The mean pose of a cut's distribution at program time `t`, from the JSON alone.
fn mean_pose(d: &Value, t: f64) -> (Vector3<f64>, UnitQuaternion<f64>) {
    let l = d["basis_count"].as_u64().unwrap() as usize;
    let dofs = d["dofs"].as_u64().unwrap() as usize;
    let h = d["basis_width"].as_f64().unwrap();
    let centres = floats(&d["basis_centres"]);
    let w = floats(&d["mean"]);
    assert_eq!(w.len(), l * dofs);
    assert_eq!(floats(&d["covariance"]).len(), (l * dofs).pow(2));
    // Phase at time t: piecewise linear between the knots.
    let knots: Vec<(f64, f64)> = d["phase_to_time"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| (k[0].as_f64().unwrap(), k[1].as_f64().unwrap()))
        .collect();
    let i = knots
        .windows(2)
        .position(|k| t <= k[1].1)
        .unwrap_or(knots.len() - 2);
    let ((z0, t0), (z1, t1)) = (knots[i], knots[i + 1]);
    let z = z0 + (z1 - z0) * ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
    // Normalised Gaussian basis and the mean state.
    let g: Vec<f64> = centres
        .iter()
        .map(|c| (-(z - c) * (z - c) / (2.0 * h)).exp())
        .collect();
    let sum: f64 = g.iter().sum();
    let y: Vec<f64> = (0..dofs)
        .map(|k| (0..l).map(|j| g[j] / sum * w[k * l + j]).sum())
        .collect();
    // Pose: position and exp of the half-angle log, placed by the frame, then the tool.
    let r = Vector3::new(y[3], y[4], y[5]);
    let a = r.norm();
    let s = if a > 1e-12 { a.sin() / a } else { 1.0 };
    let q_local =
        UnitQuaternion::new_normalize(Quaternion::new(a.cos(), r.x * s, r.y * s, r.z * s));
    let frame_q = quat(&floats(&d["frame_orientation"]));
    let o = floats(&d["frame_origin"]);
    let p = Vector3::new(o[0], o[1], o[2]) + frame_q * Vector3::new(y[0], y[1], y[2]);
    let q = frame_q * q_local * quat(&floats(&d["tool_rotation"]));
    (p, q)
}

#[test]
fn json_distribution_reproduces_the_cutting_samples() {
    let dir = tempfile::tempdir().unwrap();
    // tour.carve has a `tool_tilt`, `plane_offset`s, lines and arcs.
    let out = dir.path().join("tour.json");
    let (code, _, err) = carvec(&["examples/tour.carve", "-o", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let cuts = doc["cuts"].as_array().unwrap();
    assert!(cuts.len() > 3);
    let (mut worst_p, mut worst_q, mut checked) = (0.0f64, 0.0f64, 0);
    for c in cuts {
        let index = c["index"].as_u64().unwrap();
        let d = &c["distribution"];
        assert!(d.is_object(), "cut {index} has no distribution");
        for s in doc["samples"].as_array().unwrap() {
            if s[8] != "cut" || s[9].as_u64() != Some(index) {
                continue;
            }
            let v: Vec<f64> = (0..8).map(|k| s[k].as_f64().unwrap()).collect();
            let (p, q) = mean_pose(d, v[0]);
            let dp = (p - Vector3::new(v[1], v[2], v[3])).norm();
            let written = Quaternion::new(v[7], v[4], v[5], v[6]);
            let dq = (q.into_inner() - written)
                .norm()
                .min((q.into_inner() + written).norm());
            worst_p = worst_p.max(dp);
            worst_q = worst_q.max(dq);
            checked += 1;
        }
    }
    assert!(checked > 500, "{checked} cutting samples");
    eprintln!(
        "{checked} cutting samples: worst {:.2e} m, quaternion {:.2e}",
        worst_p, worst_q
    );
    // The written samples are rounded to 1 µm and 1e-9 and motion interpolates between
    // the knots (cubic Hermite in position and in the rotation vector, 101 knots at equal
    // phase steps), while this evaluates the mean at the linearly interpolated phase:
    // positions agree to some micrometres, orientations to a few 1e-4 (0.02°). Measured on
    // tour.carve: 14.8 µm (cut 30, between knots; 5.9 µm when its samples fell elsewhere
    // on the grid, before the joint planner moved the program's times).
    assert!(worst_p < 2e-5, "position off by {worst_p} m");
    assert!(worst_q < 3e-4, "orientation off by {worst_q}");
}
