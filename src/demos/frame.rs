//! The study's local frame of a demonstration: where the cut enters and leaves the wood,
//! and which way it goes.
//!
//! The cut starts at the first sample `s` where the tool crosses below the surface plane
//! and stays below for the window `w_avg` (a duration here, so it means the same at any
//! sampling rate); it ends at the first later sample `e` where it crosses back above and
//! stays above for the window. The origin is the entry point. The y-axis is the mean of
//! the unit vectors from the origin to the samples in the window after `s`, projected
//! onto the horizontal plane; z is vertical (the robot base z, the surface normal);
//! `x = y × z`.
//!
//! One deliberate refinement of the study's rule: the entry and exit points are
//! interpolated linearly to where the path meets the surface plane, between the last
//! sample above and the first below, and the origin is that point (on the surface), not
//! the first sample below it. The local z is then the height above the wood surface
//! exactly, at any sampling rate, which is what a drawn cut (origin on the surface) needs.

use super::{DemoError, Demonstration};
use nalgebra::{Isometry3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// Where a demonstration's cut enters and leaves the wood, and its local frame.
#[derive(Debug, Clone, PartialEq)]
pub struct CutFrame {
    /// The local frame in the robot base frame (`base_H_local`).
    pub frame: Isometry3<f64>,
    /// Index of the first sample below the surface (`s`).
    pub start_index: usize,
    /// Index of the first sample back above the surface (`e`).
    pub end_index: usize,
    /// Time of the entry crossing (s), between samples `s - 1` and `s`.
    pub start_time: f64,
    /// Time of the exit crossing (s), between samples `e - 1` and `e`.
    pub end_time: f64,
}

/// Whether every sample from `i` to the end of the window after it satisfies `pred`.
fn stays(demo: &Demonstration, i: usize, window: f64, pred: impl Fn(f64) -> bool) -> bool {
    let t0 = demo.times[i];
    demo.times[i..]
        .iter()
        .zip(&demo.poses[i..])
        .take_while(|(t, _)| **t <= t0 + window)
        .all(|(_, p)| pred(p.translation.z))
}

fn crossing(demo: &Demonstration, i: usize, surface_z: f64) -> (f64, Point3<f64>) {
    let a = demo.poses[i - 1].translation.vector;
    let b = demo.poses[i].translation.vector;
    let f = if b.z != a.z {
        ((surface_z - a.z) / (b.z - a.z)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let t = demo.times[i - 1] + f * (demo.times[i] - demo.times[i - 1]);
    (t, Point3::from(a + (b - a) * f))
}

fn no_crossing(
    demo: &Demonstration,
    direction: &'static str,
    surface_z: f64,
    window: f64,
    from: usize,
) -> DemoError {
    let (lowest_i, lowest) = demo.poses[from..]
        .iter()
        .enumerate()
        .map(|(i, p)| (i + from, p.translation.z))
        .fold(
            (from, f64::INFINITY),
            |acc, x| if x.1 < acc.1 { x } else { acc },
        );
    let dt =
        (demo.times[demo.times.len() - 1] - demo.times[0]) / (demo.times.len() - 1).max(1) as f64;
    DemoError::NoSurfaceCrossing {
        file: demo.file.clone(),
        line: demo.line_of(lowest_i),
        direction,
        surface_z,
        window: (window / dt).round() as usize,
        lowest,
    }
}

/// Finds the cut and the local frame of `demo` for a wood surface at `surface_z` (m) with
/// the window `window` (s).
pub fn cut_frame(demo: &Demonstration, surface_z: f64, window: f64) -> Result<CutFrame, DemoError> {
    let n = demo.poses.len();
    let z = |i: usize| demo.poses[i].translation.z;
    let s = (1..n)
        .find(|&i| {
            z(i - 1) >= surface_z && z(i) < surface_z && stays(demo, i, window, |h| h < surface_z)
        })
        .ok_or_else(|| no_crossing(demo, "downward", surface_z, window, 0))?;
    let e = (s + 1..n)
        .find(|&i| {
            z(i - 1) < surface_z && z(i) >= surface_z && stays(demo, i, window, |h| h >= surface_z)
        })
        .ok_or_else(|| no_crossing(demo, "upward", surface_z, window, s))?;
    let (start_time, origin) = crossing(demo, s, surface_z);
    let (end_time, _) = crossing(demo, e, surface_z);
    let t0 = demo.times[s];
    let mut dir = Vector3::zeros();
    for (t, p) in demo.times[s..e].iter().zip(&demo.poses[s..e]) {
        if *t > t0 + window {
            break;
        }
        let d = p.translation.vector - origin.coords;
        if d.norm() > 0.0 {
            dir += d.normalize();
        }
    }
    dir.z = 0.0;
    if dir.norm() < 1e-9 {
        return Err(DemoError::NoCutDirection {
            file: demo.file.clone(),
            line: demo.line_of(s),
        });
    }
    let y = dir.normalize();
    let zax = Vector3::z();
    let x = y.cross(&zax);
    let rot = Rotation3::from_basis_unchecked(&[x, y, zax]);
    Ok(CutFrame {
        frame: Isometry3::from_parts(
            Translation3::from(origin.coords),
            UnitQuaternion::from_rotation_matrix(&rot),
        ),
        start_index: s,
        end_index: e,
        start_time,
        end_time,
    })
}
