//! Output formats: one small trait, one module per dialect, each with a parser.
//!
//! Every format writes the same samples (time, TCP position, quaternion, segment kind, cut
//! index, the arm's joints) with fixed decimals, so the same trajectory always gives the
//! same bytes: at 100 Hz times and positions to 6 decimals (µs, µm), quaternion components
//! and joints to 9; at shorter periods as many more as keep the rounding noise of the
//! finite-difference rates under 1% of the limits ([`Decimals`]: 9 for positions at
//! 1 kHz). Parsers read any number of decimals. Joint columns appear only in trajectories planned in joint space; the
//! `columns` header line (`.traj`), the header row (`.csv`) or the `robot` field
//! (`.json`) says whether a file has them. Each format
//! also reads its own output back ([`TrajectoryFormat::parse`]), which is how the tests
//! check what was written. See `docs/formats.md` for every column and header field.

pub mod csv;
mod decimals;
mod fixed;
pub mod joints_csv;
pub mod json;
mod meta;
pub mod traj;

pub use decimals::{Decimals, MAX_DECIMALS, NOISE_SHARE};
pub use fixed::{fixed, push_fixed, push_fixed_bytes};
pub use meta::{Board, CheckedLimits, CutDistribution, CutMeta, Load, Meta, Setup, ToolInfo};

use super::{Pose, Sample, Trajectory};
use std::path::Path;

/// Decimals of times and of the header's lengths and masses (the fewest a sample time has).
pub const DECIMALS_LINEAR: u32 = 6;
/// Decimals of the header's positions (m), and the fewest a sample position has.
pub const DECIMALS_POSITION: u32 = 6;
/// Decimals of the header's joint angles (rad), and the fewest a sample joint has.
pub const DECIMALS_JOINT: u32 = 9;
/// Decimals of the header's quaternion components, and the fewest a sample's have.
pub const DECIMALS_QUAT: u32 = 9;

/// What a format writes: the trajectory, the header facts and the per-cut metadata.
#[derive(Debug, Clone, Copy)]
pub struct Program<'a> {
    /// The samples and period.
    pub trajectory: &'a Trajectory,
    /// Tool, library, source.
    pub meta: &'a Meta,
    /// Per-cut metadata (only `.json` writes it).
    pub cuts: &'a [CutMeta],
}

/// What a parser reads back.
#[derive(Debug, Clone, PartialEq)]
pub struct Parsed {
    /// The declared sample period (s); `None` for formats without a header (`.csv`).
    pub period: Option<f64>,
    /// The header facts, where the format has them.
    pub meta: Option<Meta>,
    /// The home pose, where the format declares it.
    pub home: Option<Pose>,
    /// The samples.
    pub samples: Vec<Sample>,
    /// Per-cut metadata (`.json` only).
    pub cuts: Vec<CutMeta>,
    /// The arm the joint columns are for, where the format declares it.
    pub arm: Option<super::ArmInfo>,
}

impl Parsed {
    /// The samples as a [`Trajectory`] (for running the checks on a file): the declared
    /// period, or the first sample interval when none is declared; home the declared one
    /// or the first sample's pose; no segments.
    pub fn to_trajectory(&self) -> Trajectory {
        let period = self.period.unwrap_or(match self.samples.as_slice() {
            [a, b, ..] => b.t - a.t,
            _ => f64::NAN,
        });
        let home = self
            .home
            .or_else(|| self.samples.first().map(|s| s.pose))
            .unwrap_or_else(|| Pose::new(nalgebra::Vector3::zeros(), Default::default()));
        Trajectory {
            period,
            samples: self.samples.clone(),
            home,
            segments: Vec::new(),
            arm: self.arm.clone(),
        }
    }
}

/// A file that does not parse: where and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}: {message}")]
pub struct ParseError {
    /// 1-based line number (0 when the file as a whole is wrong).
    pub line: usize,
    /// What is wrong (lowercase, no full stop).
    pub message: String,
}

impl ParseError {
    /// An error at `line`.
    pub fn new(line: usize, message: impl Into<String>) -> Self {
        ParseError {
            line,
            message: message.into(),
        }
    }
}

/// One output dialect.
pub trait TrajectoryFormat {
    /// The format's name as `--format` takes it.
    fn name(&self) -> &'static str;
    /// The file extension, without the dot.
    fn extension(&self) -> &'static str;
    /// The file's text.
    fn write(&self, program: &Program) -> String;
    /// Reads a file this format wrote.
    fn parse(&self, text: &str) -> Result<Parsed, ParseError>;
}

/// The formats carvec writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// `.traj`: TUM-style text with a `#` header.
    Traj,
    /// `.json`: samples plus per-cut metadata and distributions.
    Json,
    /// `.csv`: a header row and one row per sample.
    Csv,
    /// `--format joints-csv`: time and the arm's joints only, for joint-space streaming.
    JointsCsv,
}

impl Format {
    /// The formats that carry the poses (an extension selects one of these).
    pub const ALL: [Format; 3] = [Format::Traj, Format::Json, Format::Csv];
    /// Every format, [`Format::JointsCsv`] (joints only, chosen by name) too.
    pub const EVERY: [Format; 4] = [Format::Traj, Format::Json, Format::Csv, Format::JointsCsv];

    /// The format for a file name's extension (case-insensitive), if any.
    pub fn from_extension(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Format::ALL
            .into_iter()
            .find(|f| f.dialect().extension() == ext)
    }

    /// The format with this name (`traj`, `json`, `csv`, `joints-csv`).
    pub fn from_name(name: &str) -> Option<Format> {
        Format::EVERY
            .into_iter()
            .find(|f| f.dialect().name() == name)
    }

    /// The dialect that writes and parses this format.
    pub fn dialect(self) -> &'static dyn TrajectoryFormat {
        match self {
            Format::Traj => &traj::Traj,
            Format::Json => &json::Json,
            Format::Csv => &csv::Csv,
            Format::JointsCsv => &joints_csv::JointsCsv,
        }
    }

    /// Writes `program` to `path` atomically (nothing is left behind on failure). The
    /// line formats (`.traj`, `.csv`) are written through a [`RowWriter`] without building
    /// the whole text in memory; the bytes are the same as [`TrajectoryFormat::write`]'s.
    pub fn write_file(self, path: &Path, program: &Program) -> std::io::Result<()> {
        if self == Format::Json {
            return crate::cli::output::write_atomic(
                path,
                self.dialect().write(program).as_bytes(),
            );
        }
        crate::cli::output::write_atomic_with(path, |file| {
            let traj = program.trajectory;
            let mut w = RowWriter::new(self, file, &Facts::of(traj), program.meta)?;
            for block in traj.samples.chunks(ROW_BLOCK) {
                w.rows(block)?;
            }
            w.finish().map(|_| ())
        })
    }

    /// True for the formats [`RowWriter`] writes (one line per sample, header first).
    pub fn streams(self) -> bool {
        self != Format::Json
    }
}

/// Samples formatted per call of [`RowWriter::rows`] by [`Format::write_file`].
const ROW_BLOCK: usize = 65_536;

/// The header facts of a trajectory, known before its samples are (a streamed compile
/// takes them from the plan).
#[derive(Debug, Clone, PartialEq)]
pub struct Facts {
    /// Sample period (s).
    pub period: f64,
    /// Number of samples.
    pub samples: usize,
    /// Time of the last sample (s).
    pub duration: f64,
    /// Number of distinct cut indices among the samples.
    pub cuts: usize,
    /// The home pose, with the first sample's quaternion sign.
    pub home: Pose,
    /// The arm the joint columns are for (`None`: no joint columns).
    pub arm: Option<super::ArmInfo>,
}

impl Facts {
    /// Number of joint columns.
    pub fn dof(&self) -> usize {
        self.arm.as_ref().map_or(0, |a| a.dof())
    }

    /// The decimals of the samples ([`Decimals::for_period`]), joints by the limits of the
    /// arm named (the FR3's for an arm carvec does not know).
    pub fn decimals(&self) -> Decimals {
        let limits = self
            .arm
            .as_ref()
            .and_then(|a| crate::robot::arm_by_name(&a.name))
            .map_or(&crate::robot::franka::FR3_LIMITS, |a| a.limits());
        Decimals::for_period(self.period, limits, self.dof())
    }

    /// How the sample lines are laid out.
    pub fn layout(&self) -> Layout {
        Layout {
            dof: self.dof(),
            decimals: self.decimals(),
        }
    }
}

/// What a row writer needs besides the sample: the joint columns and the decimals.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    /// Number of joint columns.
    pub dof: usize,
    /// Decimals of the numbers.
    pub decimals: Decimals,
}

impl Facts {
    /// The facts of a sampled trajectory.
    pub fn of(traj: &Trajectory) -> Facts {
        let mut seen: Vec<usize> = traj.samples.iter().filter_map(|s| s.cut).collect();
        seen.sort_unstable();
        seen.dedup();
        Facts {
            period: traj.period,
            samples: traj.samples.len(),
            duration: traj.duration(),
            cuts: seen.len(),
            home: traj.home,
            arm: traj.arm.clone(),
        }
    }
}

/// Writes a line format block by block: the header at creation, then the rows of each
/// block of samples, formatted in parallel chunks into reused buffers and written in
/// order, so the bytes do not depend on the number of threads or on the block sizes.
pub struct RowWriter<W: std::io::Write> {
    out: W,
    row: Row,
    layout: Layout,
    parts: Vec<Vec<u8>>,
}

/// Writes one sample's line (with its end) in a layout.
pub(crate) type Row = fn(&mut Vec<u8>, &Sample, &Layout);

/// Samples per formatting chunk of [`RowWriter`] (one rayon task each).
const ROW_CHUNK: usize = 8192;

impl<W: std::io::Write> RowWriter<W> {
    /// Starts writing `format` (`.traj` or `.csv`) to `out` with its header.
    ///
    /// # Panics
    /// For [`Format::Json`], which is not a line format.
    pub fn new(format: Format, mut out: W, facts: &Facts, meta: &Meta) -> std::io::Result<Self> {
        let layout = facts.layout();
        let row: Row = match format {
            Format::Traj => {
                out.write_all(traj::header(facts, meta).as_bytes())?;
                traj::row
            }
            Format::Csv => {
                out.write_all(csv::header(layout.dof).as_bytes())?;
                out.write_all(b"\n")?;
                csv::row
            }
            Format::JointsCsv => {
                out.write_all(joints_csv::header(facts).as_bytes())?;
                out.write_all(b"\n")?;
                joints_csv::row
            }
            Format::Json => panic!("`.json` is not written row by row"),
        };
        Ok(RowWriter {
            out,
            row,
            layout,
            parts: Vec::new(),
        })
    }

    /// Writes the rows of the next samples.
    pub fn rows(&mut self, samples: &[Sample]) -> std::io::Result<()> {
        use rayon::prelude::*;
        let chunks = samples.len().div_ceil(ROW_CHUNK);
        if self.parts.len() < chunks {
            self.parts.resize_with(chunks, Vec::new);
        }
        let (row, layout) = (self.row, &self.layout);
        self.parts[..chunks]
            .par_iter_mut()
            .zip(samples.par_chunks(ROW_CHUNK))
            .for_each(|(part, chunk)| {
                part.clear();
                for s in chunk {
                    row(part, s, layout);
                }
            });
        for p in &self.parts[..chunks] {
            self.out.write_all(p)?;
        }
        Ok(())
    }

    /// Flushes and returns the writer.
    pub fn finish(mut self) -> std::io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

/// Appends one line per sample, `row` writing each (with its line end); chunks of samples
/// are formatted in parallel and joined in order, so the text is the same as a sequential
/// write.
pub(crate) fn push_rows(out: &mut String, samples: &[Sample], row: Row, layout: &Layout) {
    use rayon::prelude::*;
    const CHUNK: usize = 16_384;
    let parts: Vec<Vec<u8>> = samples
        .par_chunks(CHUNK)
        .map(|chunk| {
            let mut part = Vec::with_capacity(128 * chunk.len());
            for s in chunk {
                row(&mut part, s, layout);
            }
            part
        })
        .collect();
    out.reserve(parts.iter().map(Vec::len).sum());
    for p in &parts {
        out.push_str(std::str::from_utf8(p).expect("rows are ASCII"));
    }
}

/// Appends a sample's eight numbers, `t x y z qx qy qz qw`, with `sep` between them, each
/// written by `number` with the decimals of `d` (the row writers differ only in the
/// separator and in how they spell a non-finite number).
pub(super) fn push_sample_numbers(
    out: &mut Vec<u8>,
    s: &Sample,
    d: &Decimals,
    sep: u8,
    number: fn(&mut Vec<u8>, f64, u32),
) {
    number(out, s.t, d.time);
    for v in s.pose.position.iter() {
        out.push(sep);
        number(out, *v, d.position);
    }
    for v in xyzw(&s.pose) {
        out.push(sep);
        number(out, v, d.quaternion);
    }
}

/// Appends the joints of a sample in a layout, each after `sep`.
pub(super) fn push_joints(
    out: &mut Vec<u8>,
    s: &Sample,
    layout: &Layout,
    sep: u8,
    number: fn(&mut Vec<u8>, f64, u32),
) {
    for q in &s.joints[..layout.dof] {
        out.push(sep);
        number(out, *q, layout.decimals.joint);
    }
}

/// Appends a cut index.
pub(super) fn push_index(out: &mut Vec<u8>, i: usize) {
    out.extend_from_slice(itoa::Buffer::new().format(i).as_bytes());
}

/// Reads `dof` joint fields into a joint vector (the rest 0).
pub(crate) fn joints_from(
    fields: &[&str],
    line: usize,
) -> Result<crate::robot::arm::Q, ParseError> {
    let mut q = [0.0; crate::robot::arm::MAX_DOF];
    if fields.len() > q.len() {
        return Err(ParseError::new(
            line,
            format!("{} joint columns, more than an arm has", fields.len()),
        ));
    }
    for (k, f) in fields.iter().enumerate() {
        q[k] = number(f, "joint", line)?;
    }
    Ok(q)
}

/// The quaternion's components in the order written: x, y, z, w.
pub fn xyzw(pose: &Pose) -> [f64; 4] {
    let c = pose.orientation.quaternion().coords;
    [c.x, c.y, c.z, c.w]
}

/// Parses a number field, naming it in the error.
pub(crate) fn number(field: &str, name: &str, line: usize) -> Result<f64, ParseError> {
    field
        .trim()
        .parse::<f64>()
        .map_err(|_| ParseError::new(line, format!("`{name}` is not a number: `{field}`")))
}

/// Builds a pose from x y z qx qy qz qw as read (the quaternion is kept as written, not
/// normalised, so the checks see what the file says).
pub(crate) fn pose_from(v: &[f64; 7]) -> Pose {
    let q = nalgebra::Quaternion::new(v[6], v[3], v[4], v[5]);
    Pose::new(
        nalgebra::Vector3::new(v[0], v[1], v[2]),
        nalgebra::UnitQuaternion::new_unchecked(q),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_by_extension_and_name() {
        assert_eq!(
            Format::from_extension(Path::new("a/rope.TRAJ")),
            Some(Format::Traj)
        );
        assert_eq!(
            Format::from_extension(Path::new("rope.json")),
            Some(Format::Json)
        );
        assert_eq!(
            Format::from_extension(Path::new("rope.csv")),
            Some(Format::Csv)
        );
        assert_eq!(Format::from_extension(Path::new("rope.gcode")), None);
        assert_eq!(Format::from_extension(Path::new("rope")), None);
        assert_eq!(Format::from_name("json"), Some(Format::Json));
        assert_eq!(Format::from_name("tum"), None);
    }
}
