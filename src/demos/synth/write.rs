//! Writing a generated set in the real input formats: one sub-folder per family
//! (`arc_cw/arc_cw_007.csv`), CSV in either layout, and `metadata.json` with the wood
//! surface height and the set's provenance. Every file is written atomically.

use super::{Family, SynthSet, GENERATOR_VERSION};
use crate::cli::output::write_atomic;
use nalgebra::Isometry3;
use serde_json::json;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The two CSV layouts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SynthFormat {
    /// `time` + the 16 values of `O_T_EE` in column-major order (17 columns).
    Otee,
    /// `time,x,y,z,qw,qx,qy,qz`.
    Pose,
}

impl SynthFormat {
    /// The name used on the command line and in `metadata.json`.
    pub fn name(self) -> &'static str {
        match self {
            SynthFormat::Otee => "otee",
            SynthFormat::Pose => "pose",
        }
    }
}

const MATRIX_HEADER: &str = "time,m00,m10,m20,m30,m01,m11,m21,m31,m02,m12,m22,m32,m03,m13,m23,m33";
const QUAT_HEADER: &str = "time,x,y,z,qw,qx,qy,qz";

/// Formats `x` with `decimals` decimals, writing negative zero as zero.
fn fixed(out: &mut String, x: f64, decimals: usize) {
    let start = out.len();
    let _ = write!(out, "{x:.decimals$}");
    if out[start..].starts_with('-') && out[start + 1..].bytes().all(|b| b == b'0' || b == b'.') {
        out.remove(start);
    }
}

/// The CSV text of one recording: a header row, then time (6 decimals), positions
/// (6 decimals, µm) and rotation entries or quaternion components (9 decimals; `qw >= 0`).
pub fn render_csv(times: &[f64], poses: &[Isometry3<f64>], format: SynthFormat) -> String {
    let mut out = String::with_capacity(times.len() * 170);
    out.push_str(match format {
        SynthFormat::Otee => MATRIX_HEADER,
        SynthFormat::Pose => QUAT_HEADER,
    });
    out.push('\n');
    for (t, pose) in times.iter().zip(poses) {
        fixed(&mut out, *t, 6);
        let p = pose.translation.vector;
        match format {
            SynthFormat::Otee => {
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
            SynthFormat::Pose => {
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

/// The text of `metadata.json`: the surface height and the provenance of the set.
pub fn render_metadata(set: &SynthSet, format: SynthFormat) -> String {
    let cfg = &set.config;
    let counts: serde_json::Map<_, _> = Family::ALL
        .iter()
        .zip(cfg.counts)
        .map(|(f, n)| (f.name().to_string(), json!(n)))
        .collect();
    let total: usize = cfg.counts.iter().sum();
    let attempts: usize = set.demos.iter().map(|d| d.attempts).sum();
    let f = cfg.fixture;
    let meta = json!({
        "surface_z": cfg.board.surface_z,
        "source": "synthetic",
        "units": "metres, seconds",
        "generator": {
            "name": "carvec demos synth",
            "version": GENERATOR_VERSION,
            "seed": cfg.seed,
            "rng": "ChaCha8, one stream per demonstration",
            "docs": "docs/skills/synthetic-demonstrations.md",
        },
        "format": format.name(),
        "rate_hz": cfg.rate,
        "counts": counts,
        "total": total,
        "counts_note": "the study lists 25 + 25 + 39 + 35 = 124 demonstrations but states 129; the listed counts are used",
        "robot": "Franka Research 3, modified DH kinematics, conservative joint position limits",
        "fixture": {
            "pitch_deg": f.pitch.to_degrees(),
            "edge_distance_m": f.edge_distance,
            "spin_deg": f.spin.to_degrees(),
            "F_T_EE": f.f_t_ee_column_major().to_vec(),
        },
        "board": cfg.board,
        "placements_drawn": attempts,
        "noise": cfg.noise,
        "carver": cfg.model,
        "cuts": cfg.ranges,
    });
    let mut s = serde_json::to_string_pretty(&meta).expect("metadata serialises");
    s.push('\n');
    s
}

/// Writes the set under `dir` (created if missing): `metadata.json` and
/// `<family>/<family>_NNN.csv`. Returns the files written.
pub fn write_set(set: &SynthSet, dir: &Path, format: SynthFormat) -> std::io::Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    for family in Family::ALL {
        std::fs::create_dir_all(dir.join(family.name()))?;
    }
    for demo in &set.demos {
        let file = dir
            .join(demo.family.name())
            .join(format!("{}.csv", demo.stem()));
        write_atomic(
            &file,
            render_csv(&demo.times, &demo.poses, format).as_bytes(),
        )?;
        written.push(file);
    }
    let meta = dir.join("metadata.json");
    write_atomic(&meta, render_metadata(set, format).as_bytes())?;
    written.push(meta);
    Ok(written)
}
