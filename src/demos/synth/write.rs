//! Writing a generated set in the real input formats: one sub-folder per family
//! (`arc_cw/arc_cw_007.csv`), CSV in either layout, and `metadata.json` with the wood
//! surface height and the set's provenance. The bytes come from the shared writer
//! ([`crate::demos::writer`]), so the set reads back exactly like a real recording.
//! Every file is written atomically.

use super::{Family, SynthDemo, SynthSet, GENERATOR_VERSION};
use crate::cli::output::write_atomic;
use crate::demos::{write_csv, write_metadata, Demonstration, Metadata, PoseFormat};
use serde_json::json;
use std::path::{Path, PathBuf};

/// The layout names used on the command line and in `metadata.json`.
pub fn format_name(format: PoseFormat) -> &'static str {
    match format {
        PoseFormat::Matrix16 => "otee",
        PoseFormat::PositionQuaternion => "pose",
    }
}

/// A generated demonstration as a recording (the shared [`Demonstration`] type), with
/// its file path relative to the set's folder.
pub fn to_demonstration(demo: &SynthDemo) -> Demonstration {
    Demonstration {
        label: Some(demo.family.name().to_string()),
        file: Path::new(demo.family.name()).join(format!("{}.csv", demo.stem())),
        times: demo.times.clone(),
        poses: demo.poses.clone(),
        lines: Vec::new(),
    }
}

/// The contents of `metadata.json`: the surface height and the provenance of the set.
pub fn metadata(set: &SynthSet, format: PoseFormat) -> Metadata {
    let cfg = &set.config;
    let counts: serde_json::Map<_, _> = Family::ALL
        .iter()
        .zip(cfg.counts)
        .map(|(f, n)| (f.name().to_string(), json!(n)))
        .collect();
    let total: usize = cfg.counts.iter().sum();
    let attempts: usize = set.demos.iter().map(|d| d.attempts).sum();
    let unholdable: usize = set.demos.iter().map(|d| d.unholdable).sum();
    // Degrees rounded to 1e-9 so that 60 reads as 60, not 59.99999999999999.
    let deg = |r: f64| (r.to_degrees() * 1e9).round() / 1e9;
    let f = cfg.fixture;
    let provenance = json!({
        "source": "synthetic",
        "units": "metres, seconds",
        "generator": {
            "name": "carvec demos synth",
            "version": GENERATOR_VERSION,
            "seed": cfg.seed,
            "rng": "ChaCha8, one stream per demonstration",
            "docs": "docs/skills/synthetic-demonstrations.md",
        },
        "format": format_name(format),
        "rate_hz": cfg.rate,
        "counts": counts,
        "total": total,
        "counts_note": "the study lists 25 + 25 + 39 + 35 = 124 demonstrations but states 129; the listed counts are used",
        "robot": "Franka Research 3, modified DH kinematics, conservative joint position limits",
        "fixture": {
            "pitch_deg": deg(f.pitch),
            "edge_distance_m": f.edge_distance,
            "spin_deg": deg(f.spin),
            "F_T_EE": f.f_t_ee_column_major().to_vec(),
        },
        "board": cfg.board,
        "placements_drawn": attempts,
        "placements_unholdable": unholdable,
        "placements_note": "placements are drawn uniformly on the board with uniform headings and redrawn when the cut leaves the board or the arm cannot hold every pose",
        "noise": cfg.noise,
        "carver": cfg.model,
        "carver_units": "ranges (low, high) drawn uniformly; lengths mm, angles deg, times s, speeds mm/s, roll_gain deg*mm, fractions of the cut",
        "cuts": cfg.ranges,
        "cuts_units": "lengths and radii mm, sweeps deg",
        "noise_units": "position m, rotation rad (standard deviations)",
        "board_units": "m, joint_margin rad",
    });
    let serde_json::Value::Object(map) = provenance else {
        unreachable!("json! of an object literal is an object")
    };
    Metadata {
        surface_z: cfg.board.surface_z,
        provenance: map.into_iter().collect(),
    }
}

/// Writes the set under `dir` (created if missing): `metadata.json` and
/// `<family>/<family>_NNN.csv`. Returns the files written.
pub fn write_set(set: &SynthSet, dir: &Path, format: PoseFormat) -> std::io::Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    for family in Family::ALL {
        std::fs::create_dir_all(dir.join(family.name()))?;
    }
    for demo in &set.demos {
        let rec = to_demonstration(demo);
        let file = dir.join(&rec.file);
        write_atomic(&file, write_csv(&rec, format).as_bytes())?;
        written.push(file);
    }
    let meta = dir.join("metadata.json");
    write_atomic(&meta, write_metadata(&metadata(set, format)).as_bytes())?;
    written.push(meta);
    Ok(written)
}
