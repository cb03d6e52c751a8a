//! The streamed compile: sample, check and write a line format (`.traj`, `.csv`) block by
//! block, so that memory does not grow with the length of the program.
//!
//! [`super::program::compile`] holds every sample of the trajectory (about 90 bytes each:
//! 700k for a 1,000-cut panel at 100 Hz, 70 million for 100,000 cuts) and then checks it
//! and hands it to a writer. This stage instead joins the adapted cuts into a
//! [`motion::Plan`] and then, for each block of [`BLOCK`] samples: samples it in
//! parallel, puts its quaternions in one hemisphere, feeds it to the checks
//! ([`motion::check::Checker`], the same code [`motion::check`] runs, with the same block
//! boundaries), formats it in parallel chunks and writes it to a temporary file. Only when
//! the checks found no error is the temporary file renamed over the output: "checks before
//! anything is written" holds for the output path, and a failed compile leaves an existing
//! file untouched. The bytes are those of the in-memory compile (tested).

use super::checks;
use super::program::{adapt_all, resolve_library, CompileOptions};
use crate::diag::Diagnostic;
use crate::drawing::Drawing;
use crate::motion::check::{Checker, BLOCK};
use crate::motion::format::{Facts, Format, Meta, RowWriter, Setup, ToolInfo};
use crate::motion::travel::MAX_STREAMED_SAMPLES;
use crate::motion::{self, CutPath, Hemisphere, MotionConfig, Thresholds};
use std::io::Write;
use std::path::Path;

/// What a streamed compile wrote.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Written {
    /// Cuts compiled.
    pub cuts: usize,
    /// Samples written.
    pub samples: usize,
    /// Time of the last sample (s).
    pub duration: f64,
}

/// How a streamed compile ended.
#[derive(Debug)]
pub enum Outcome {
    /// The output was written.
    Written(Written),
    /// Diagnostics stopped the compile; nothing was written.
    Stopped,
    /// Writing failed; nothing was written.
    Io(std::io::Error),
}

/// Compiles `drawing` straight into `path` in a line format (`format.streams()`), with
/// the diagnostics (warnings, or the errors that stopped it). The file is written through
/// a temporary file and renamed over `path` only when nothing stopped the compile.
pub fn compile_to_file(
    drawing: &Drawing,
    opts: &CompileOptions,
    format: Format,
    path: &Path,
) -> (Outcome, Vec<Diagnostic>) {
    let mut ran = None;
    let result = crate::cli::output::write_atomic_with(path, |file| {
        let (outcome, diags) = compile_to_writer(drawing, opts, format, file);
        let keep = match &outcome {
            Outcome::Written(_) => Ok(()),
            // Not an I/O failure: abandons the temporary file so the output stays as it was.
            Outcome::Stopped => Err(std::io::Error::other("the compile stopped")),
            Outcome::Io(e) => Err(std::io::Error::new(e.kind(), e.to_string())),
        };
        ran = Some((outcome, diags));
        keep
    });
    match (ran, result) {
        (Some((Outcome::Written(w), diags)), Ok(())) => (Outcome::Written(w), diags),
        (Some((Outcome::Written(_), diags)), Err(e)) => (Outcome::Io(e), diags),
        (Some((outcome, diags)), _) => (outcome, diags),
        (None, Err(e)) => (Outcome::Io(e), Vec::new()),
        (None, Ok(())) => unreachable!("the writer ran"),
    }
}

/// Compiles `drawing` into `out` in a line format (`format.streams()`), block by block.
/// The bytes are written as they are checked: when the outcome is [`Outcome::Stopped`]
/// (an error in the checks) the caller must discard what was written, as
/// [`compile_to_file`] does.
pub fn compile_to_writer(
    drawing: &Drawing,
    opts: &CompileOptions,
    format: Format,
    out: &mut dyn Write,
) -> (Outcome, Vec<Diagnostic>) {
    let (choice, library_name) = match resolve_library(drawing) {
        Ok(c) => c,
        Err(d) => return (Outcome::Stopped, vec![*d]),
    };
    let model = choice.model();
    let (cuts, mut diags) = adapt_all(drawing, model);
    if diags.iter().any(Diagnostic::is_error) || drawing.cuts.is_empty() {
        return (Outcome::Stopped, diags);
    }
    // Only the paths are needed from here on.
    let paths: Vec<CutPath> = cuts.into_iter().map(|c| c.path).collect();
    let config = MotionConfig::from_settings(&drawing.settings, opts.period);
    let plan = match motion::plan_joints(&paths, &config, MAX_STREAMED_SAMPLES) {
        Ok(p) => p,
        Err(e) => {
            diags.extend(super::joint_checks::diagnostics(&e, drawing, &config.robot));
            return (Outcome::Stopped, diags);
        }
    };
    let meta = Meta {
        tool: ToolInfo::from_tool(&drawing.settings.tool),
        setup: Some(Setup::from_settings(&drawing.settings)),
        library: library_name,
        source: opts.source.clone(),
    };
    let thresholds = Thresholds::from_settings(&drawing.settings);
    let n = plan.len();
    let mut checker = Checker::new(&thresholds, plan.period()).with_joints(plan.robot());
    let mut hemisphere = Hemisphere::default();
    let mut block = Vec::with_capacity(BLOCK.min(n));
    plan.sample_block(0..BLOCK.min(n), &mut block);
    hemisphere.fix(&mut block);
    let facts = Facts {
        period: plan.period(),
        samples: n,
        duration: plan.duration(),
        cuts: plan.cut_count(),
        home: hemisphere.home(plan.home()),
        arm: plan.arm_info(),
    };
    let result = (|| -> std::io::Result<Vec<Diagnostic>> {
        let mut w = RowWriter::new(format, &mut *out, &facts, &meta)?;
        let mut start = 0;
        loop {
            checker.feed(&block);
            w.rows(&block)?;
            start += block.len();
            if start >= n {
                break;
            }
            plan.sample_block(start..(start + BLOCK).min(n), &mut block);
            hemisphere.fix(&mut block);
        }
        w.finish()?;
        Ok(checks::diagnostics(checker.finish(), drawing))
    })();
    let check_diags = match result {
        Ok(d) => d,
        Err(e) => return (Outcome::Io(e), diags),
    };
    let stopped = check_diags.iter().any(Diagnostic::is_error);
    diags.extend(check_diags);
    if stopped {
        return (Outcome::Stopped, diags);
    }
    (
        Outcome::Written(Written {
            cuts: paths.len(),
            samples: n,
            duration: facts.duration,
        }),
        diags,
    )
}
