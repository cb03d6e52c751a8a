//! `.csv`: a header row `t,x,y,z,qx,qy,qz,qw,kind,cut,q1,…,qn` and one row per sample,
//! for spreadsheets and plotting. No metadata: use `.traj` or `.json` when the tool
//! transform, the period or the arm must travel with the samples. `cut` is empty when a
//! sample has none; `q1` … `qn` are the arm's joints (rad).

use super::{
    joints_from, number, pose_from, push_fixed_bytes, push_index, push_joints, push_rows,
    push_sample_numbers, Facts, Layout, ParseError, Parsed, Program, TrajectoryFormat,
};
use crate::motion::{Sample, SegmentKind};

/// The header row's pose columns.
pub const HEADER: &str = "t,x,y,z,qx,qy,qz,qw,kind,cut";

/// The header row for `dof` joint columns.
pub fn header(dof: usize) -> String {
    let mut h = HEADER.to_string();
    for i in 1..=dof {
        h.push_str(&format!(",q{i}"));
    }
    h
}

/// The `.csv` dialect.
#[derive(Debug, Clone, Copy, Default)]
pub struct Csv;

pub(super) fn row(out: &mut Vec<u8>, s: &Sample, layout: &Layout) {
    push_sample_numbers(out, s, &layout.decimals, b',', push_fixed_bytes);
    out.push(b',');
    out.extend_from_slice(s.kind.name().as_bytes());
    out.push(b',');
    if let Some(c) = s.cut {
        push_index(out, c);
    }
    push_joints(out, s, layout, b',', push_fixed_bytes);
    out.push(b'\n');
}

impl TrajectoryFormat for Csv {
    fn name(&self) -> &'static str {
        "csv"
    }

    fn extension(&self) -> &'static str {
        "csv"
    }

    fn write(&self, program: &Program) -> String {
        let samples = &program.trajectory.samples;
        let layout = Facts::of(program.trajectory).layout();
        let mut out = String::with_capacity(200 * samples.len() + 64);
        out.push_str(&header(layout.dof));
        out.push('\n');
        push_rows(&mut out, samples, row, &layout);
        out
    }

    fn parse(&self, text: &str) -> Result<Parsed, ParseError> {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .from_reader(text.as_bytes());
        let headers = reader
            .headers()
            .map_err(|e| ParseError::new(1, format!("unreadable header row: {e}")))?
            .clone();
        let found: Vec<&str> = headers.iter().collect();
        let dof = found.len().saturating_sub(10);
        if found.join(",") != header(dof) {
            return Err(ParseError::new(
                1,
                format!(
                    "expected header `{}`, found `{}`",
                    header(dof),
                    found.join(",")
                ),
            ));
        }
        let names: Vec<&str> = HEADER.split(',').collect();
        let mut samples = Vec::new();
        for (i, record) in reader.records().enumerate() {
            let line = i + 2;
            let r = record.map_err(|e| ParseError::new(line, format!("unreadable row: {e}")))?;
            if r.len() != 10 + dof {
                return Err(ParseError::new(
                    line,
                    format!("expected {} columns, found {}", 10 + dof, r.len()),
                ));
            }
            let mut v = [0.0; 8];
            for (k, slot) in v.iter_mut().enumerate() {
                *slot = number(&r[k], names[k], line)?;
            }
            let kind = SegmentKind::from_name(&r[8]).ok_or_else(|| {
                ParseError::new(line, format!("unknown segment kind `{}`", &r[8]))
            })?;
            let cut = match &r[9] {
                "" => None,
                c => Some(c.parse::<usize>().map_err(|_| {
                    ParseError::new(line, format!("cut index is not a number: `{c}`"))
                })?),
            };
            samples.push(Sample {
                t: v[0],
                pose: pose_from(&[v[1], v[2], v[3], v[4], v[5], v[6], v[7]]),
                kind,
                cut,
                joints: joints_from(&r.iter().skip(10).collect::<Vec<_>>(), line)?,
            });
        }
        Ok(Parsed {
            period: None,
            meta: None,
            home: None,
            samples,
            cuts: Vec::new(),
            arm: None,
        })
    }
}
