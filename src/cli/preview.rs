//! `carvec preview FILE -o out.svg` (or `out.png`): a picture of what the program will
//! carve.
//!
//! Compiles the program; when the compile succeeds the picture shows its cuts and its
//! travel. When it fails on a check, the per-cut stage and the motion are run again
//! without stopping, so the picture still shows every adapted cut and the travel, with
//! the failing cuts marked red (a maker previews to see what is wrong). Nothing is
//! written when the program does not evaluate (front-end errors) or names a library
//! that does not load. The SVG (or the PNG rendered from it, [`picture`]) is written
//! atomically; `-o -` writes the SVG to standard output. The cuts are simulated
//! ([`crate::simulate`]) for the grooves' outlines unless `--no-grooves`, at cells of a
//! quarter of the top view's pixel ([`groove_cell`]). Exit code 0 when the program
//! compiles, 1 when it has errors (the preview is still written when there is something
//! to show), 2 on usage or I/O errors.

use super::check::{shown, try_load, MessageFormat};
use super::output::is_stdout;
use super::picture;
use super::report::{Report, PROGRAM_ERRORS, USAGE};
use crate::compile::adapt::AdaptedCut;
use crate::compile::explain::is_out_of_distribution;
use crate::compile::program::{
    adapt_all, compile, resolve_library, CompileOptions, DEFAULT_PERIOD,
};
use crate::diag::Diagnostic;
use crate::drawing::Drawing;
use crate::motion::plan::JointFailure;
use crate::motion::{self, MotionConfig, Thresholds, Trajectory};
use crate::preview::{render_svg, top_mm_per_px, Preview};
use crate::simulate::report::simulate_cuts;
use crate::simulate::{Groove, Setup, DEFAULT_RESOLUTION};
use crate::skills::SkillModel;
use clap::Args;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `carvec preview`.
#[derive(Debug, Args)]
pub struct PreviewArgs {
    /// The `.carve` program to preview (`-`: read it from standard input).
    pub file: PathBuf,
    /// The picture to write: `.svg`, or `.png` (rendered from the SVG); `-` writes the
    /// SVG to standard output.
    #[arg(short, long)]
    pub output: PathBuf,
    /// How to print diagnostics: `human` on stderr, or `json`, one object per line on
    /// stdout (on stderr with `-o -`).
    #[arg(long, value_enum, default_value_t = MessageFormat::Human)]
    pub message_format: MessageFormat,
    /// Leave out the simulated groove outlines (the edges of each cut's groove, as
    /// `carvec simulate` carves it, at cells of a quarter of the top view's pixel): a
    /// faster preview of a large program.
    #[arg(long)]
    pub no_grooves: bool,
}

/// What the failed compile leaves to show: adapted cuts, travel if motion builds, and
/// what fails where.
struct Salvage {
    cuts: Vec<AdaptedCut>,
    trajectory: Option<Trajectory>,
    problems: BTreeMap<usize, Vec<String>>,
    note: Option<String>,
}

fn salvage(drawing: &Drawing, model: &SkillModel) -> Salvage {
    let (cuts, _) = adapt_all(drawing, model);
    let mut problems: BTreeMap<usize, Vec<String>> = BTreeMap::new();
    for i in 0..drawing.cuts.len() {
        if cuts.binary_search_by_key(&i, |a| a.index).is_err() {
            problems.entry(i).or_default().push("not adapted".into());
        }
    }
    if !problems.is_empty() || cuts.is_empty() {
        let note = (!cuts.is_empty())
            .then(|| "some cuts could not be adapted: no travel shown".to_string());
        return Salvage {
            cuts,
            trajectory: None,
            problems,
            note,
        };
    }
    let config = MotionConfig::from_settings(&drawing.settings, DEFAULT_PERIOD);
    let paths: Vec<_> = cuts.iter().map(|c| c.path.clone()).collect();
    let trajectory = match motion::build_joints(&paths, &config) {
        Ok(t) => t,
        Err(motion::MotionError::Joints(failures)) => {
            // The cuts the arm cannot carry are marked with what stops them.
            let mut home = None;
            for f in &failures {
                match f {
                    JointFailure::Cut { cut, failure, .. } => problems
                        .entry(*cut)
                        .or_default()
                        .push(failure.name().to_string()),
                    JointFailure::Home { .. } => home = Some(f.describe()),
                }
            }
            let note = home.unwrap_or_else(|| {
                format!(
                    "the arm cannot carry {} cut{}: no travel shown",
                    problems.len(),
                    if problems.len() == 1 { "" } else { "s" }
                )
            });
            return Salvage {
                cuts,
                trajectory: None,
                problems,
                note: Some(note),
            };
        }
        Err(e) => {
            return Salvage {
                cuts,
                trajectory: None,
                problems,
                note: Some(format!("the motion could not be built: {e}")),
            }
        }
    };
    let last = drawing.cuts.len() - 1;
    let thresholds = Thresholds::from_settings(&drawing.settings);
    for issue in motion::check::check_with_joints(&trajectory, &thresholds, &config.robot) {
        let cut = issue.location.responsible_cut().unwrap_or(last);
        let list = problems.entry(cut).or_default();
        let name = issue.kind.name().to_string();
        if !list.contains(&name) {
            list.push(name);
        }
    }
    Salvage {
        cuts,
        trajectory: Some(trajectory),
        problems,
        note: None,
    }
}

/// Largest cell (m) the outlines are simulated at.
const GROOVE_CELL_MAX: f64 = 1e-3;

/// The cell size (m) the grooves' outlines are simulated at for a top view of
/// `mm_per_px`: a quarter of a pixel (half a pixel of the PNG), no finer than `carvec
/// simulate`'s default (0.1 mm: its widths apart whenever the top view has 2.5 pixels to
/// the mm or more; the rope's has 2.9) and no coarser than 1 mm.
pub fn groove_cell(mm_per_px: f64) -> f64 {
    (mm_per_px * 1e-3 / 4.0).clamp(DEFAULT_RESOLUTION, GROOVE_CELL_MAX)
}

/// Runs `carvec preview`.
pub fn run(args: PreviewArgs) -> ExitCode {
    let report = build(&args);
    report.print(args.message_format, is_stdout(&args.output));
    report.exit()
}

/// Previews as `carvec preview` does and writes the picture; says what happened
/// without printing it (`carvec watch` prints it its own way).
pub fn build(args: &PreviewArgs) -> Report {
    let mut ev = match try_load(&args.file) {
        Ok(ev) => ev,
        Err(m) => return Report::failed(USAGE, m),
    };
    // Nothing to draw on front-end errors or without a library: nothing is written.
    let drawing = ev.drawing.take();
    let mut report = Report::evaluated(&mut ev);
    let nothing = "error: nothing previewed: the program has errors";
    let Some(mut drawing) = drawing else {
        return report.fail(PROGRAM_ERRORS, nothing);
    };
    super::check::order_cuts(&mut drawing, None);
    let choice = match resolve_library(&drawing) {
        Ok((choice, _)) => choice,
        Err(d) => {
            report.diagnostics.push(*d);
            return report.fail(PROGRAM_ERRORS, nothing);
        }
    };
    let model = choice.model();
    let opts = CompileOptions {
        period: DEFAULT_PERIOD,
        source: shown(&args.file),
    };
    let (compiled, diags) = compile(&drawing, &opts);
    report.diagnostics.extend(diags);
    let ok = !report.diagnostics.iter().any(Diagnostic::is_error);
    let s = match compiled {
        Some(c) => Salvage {
            cuts: c.cuts,
            trajectory: Some(c.trajectory),
            problems: BTreeMap::new(),
            note: None,
        },
        None => salvage(&drawing, model),
    };
    let title = format!(
        "{}: {} cut{}{}",
        shown(&args.file),
        drawing.cuts.len(),
        if drawing.cuts.len() == 1 { "" } else { "s" },
        if s.problems.is_empty() {
            String::new()
        } else {
            format!(", {} failing (red)", s.problems.len())
        }
    );
    let grooves: Vec<Groove>;
    let mut preview = Preview {
        title,
        drawing: &drawing,
        model,
        cuts: &s.cuts,
        grooves: &[],
        trajectory: s.trajectory.as_ref(),
        problems: s.problems.clone(),
        out_of_distribution: s
            .cuts
            .iter()
            .filter(|a| is_out_of_distribution(model, a))
            .map(|a| a.index)
            .collect(),
        note: s.note.clone(),
    };
    if !args.no_grooves {
        let cell = groove_cell(top_mm_per_px(&preview));
        let setup = Setup::new(&drawing.settings, cell).expect("within the accepted range");
        grooves = simulate_cuts(&s.cuts, &setup).grooves;
        preview.grooves = &grooves;
    }
    let svg = render_svg(&preview);
    match picture::write(&args.output, &svg) {
        Ok(Some(warning)) => report.errors.push(warning),
        Ok(None) => {}
        Err(m) => return report.fail(USAGE, format!("error: {m}")),
    }
    report.summary = Some(format!(
        "{}: preview of {} cuts{} -> {}",
        shown(&args.file),
        drawing.cuts.len(),
        if s.problems.is_empty() {
            String::new()
        } else {
            format!(", {} marked failing", s.problems.len())
        },
        args.output.display()
    ));
    if !ok {
        report.code = PROGRAM_ERRORS;
    }
    report
}
