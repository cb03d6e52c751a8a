//! Writing demonstrations and `metadata.json`, deterministically.
//!
//! Fixed decimals, `\n` line ends, a header row, no locale: the same demonstration
//! always gives the same bytes. Time has 6 decimals (µs), positions 6 decimals (µm),
//! rotation entries and quaternion components 9 decimals (about 1e-9 rad, far below
//! sensor noise). Negative zero is written as zero. Quaternions are written with
//! `qw >= 0` (the same rotation), so a reader sees one sign convention.

use super::{Demonstration, Metadata, PoseFormat};
use std::fmt::Write;

/// Header of the 17-column layout.
const MATRIX_HEADER: &str = "time,m00,m10,m20,m30,m01,m11,m21,m31,m02,m12,m22,m32,m03,m13,m23,m33";
/// Header of the 8-column layout.
const QUAT_HEADER: &str = "time,x,y,z,qw,qx,qy,qz";

/// Formats `x` with `decimals` decimals, writing `-0.000` as `0.000`.
fn fixed(out: &mut String, x: f64, decimals: usize) {
    let start = out.len();
    let _ = write!(out, "{x:.decimals$}");
    if out[start..].starts_with('-') && out[start + 1..].bytes().all(|b| b == b'0' || b == b'.') {
        out.remove(start);
    }
}

/// The CSV text of a demonstration in the given layout (header row included).
pub fn write_csv(demo: &Demonstration, format: PoseFormat) -> String {
    let mut out = String::with_capacity(demo.times.len() * 160);
    out.push_str(match format {
        PoseFormat::Matrix16 => MATRIX_HEADER,
        PoseFormat::PositionQuaternion => QUAT_HEADER,
    });
    out.push('\n');
    for (t, pose) in demo.times.iter().zip(&demo.poses) {
        fixed(&mut out, *t, 6);
        let p = pose.translation.vector;
        match format {
            PoseFormat::Matrix16 => {
                let r = pose.rotation.to_rotation_matrix();
                let m = r.matrix();
                for c in 0..3 {
                    for row in 0..3 {
                        out.push(',');
                        fixed(&mut out, m[(row, c)], 9);
                    }
                    out.push_str(",0");
                }
                for x in [p.x, p.y, p.z] {
                    out.push(',');
                    fixed(&mut out, x, 6);
                }
                out.push_str(",1");
            }
            PoseFormat::PositionQuaternion => {
                for x in [p.x, p.y, p.z] {
                    out.push(',');
                    fixed(&mut out, x, 6);
                }
                let q = pose.rotation.into_inner();
                let s = if q.w < 0.0 { -1.0 } else { 1.0 };
                for x in [q.w, q.i, q.j, q.k] {
                    out.push(',');
                    fixed(&mut out, s * x, 9);
                }
            }
        }
        out.push('\n');
    }
    out
}

/// The text of `metadata.json` (pretty-printed, keys in a fixed order, final newline).
pub fn write_metadata(meta: &Metadata) -> String {
    let mut s = serde_json::to_string_pretty(meta).expect("metadata serialises");
    s.push('\n');
    s
}
