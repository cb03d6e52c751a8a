//! `carvec check FILE`: say whether a program would compile, and why not.
//!
//! By default `check` runs everything `carvec FILE -o OUT` runs (parse, evaluation, the
//! skill library, recognition and adaptation of every cut, the joint planner and every
//! check of the trajectory) and writes nothing: the same diagnostics, the same answer.
//! `--front-end` stops after evaluation (parse, names, units, geometry, settings, the
//! board's bounds), as an editor does while you type: much faster, but it cannot see
//! the compile checks (E06xx, E07xx, W07xx).
//!
//! Diagnostics go to stderr rendered with ariadne (colour only on a terminal), or to
//! stdout as one JSON object per line with `--message-format json`. Exit code 0 when
//! the program has no errors (warnings are fine), 1 when it has, 2 when the file
//! cannot be read.

use crate::compile::program::{
    compile, resolve_library, CompileOptions, ModelChoice, DEFAULT_PERIOD,
};
use crate::diag::{json, render, Diagnostic};
use crate::drawing::Drawing;
use crate::eval::{evaluate_path, Evaluated};
use crate::span::SourceMap;
use clap::{Args, ValueEnum};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// How diagnostics are printed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum MessageFormat {
    /// Rendered for people, on stderr.
    #[default]
    Human,
    /// One JSON object per line, on stdout.
    Json,
}

/// Arguments of `carvec check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The `.carve` program to check.
    pub file: PathBuf,
    /// How to print diagnostics.
    #[arg(long, value_enum, default_value_t = MessageFormat::Human)]
    pub message_format: MessageFormat,
    /// Stop after parsing and evaluation (what an editor shows as you type): fast, but
    /// without the compile's checks (skill library, recognition, joints, trajectory).
    #[arg(long)]
    pub front_end: bool,
    /// The sample rate the compile checks run at, in hertz, as `carvec FILE --rate`
    /// (the per-sample checks depend on it).
    #[arg(long, default_value_t = 1.0 / DEFAULT_PERIOD, conflicts_with = "front_end")]
    pub rate: f64,
}

/// Evaluates `file`, or prints why it cannot be read (then the exit code is 2).
pub fn load(file: &Path) -> Result<Evaluated, ExitCode> {
    if let Err(e) = std::fs::metadata(file).and_then(|m| {
        if m.is_file() {
            Ok(())
        } else {
            Err(std::io::Error::other("not a file"))
        }
    }) {
        eprintln!("error: cannot read `{}`: {e}", file.display());
        return Err(ExitCode::from(2));
    }
    Ok(evaluate_path(file))
}

/// A program that evaluated, with the skill library it names.
pub struct WithLibrary {
    /// Diagnostics and sources (the drawing is taken out).
    pub ev: Evaluated,
    /// The drawing.
    pub drawing: Drawing,
    /// The skill model.
    pub library: ModelChoice<'static>,
    /// The library's display name.
    pub library_name: String,
}

/// Evaluates `file` and loads its skill library. On front-end errors or a library that
/// does not load, prints the diagnostics (human form) and returns exit code 1; when
/// the file cannot be read, 2.
pub fn load_with_library(file: &Path) -> Result<WithLibrary, ExitCode> {
    let mut ev = load(file)?;
    let Some(drawing) = ev.drawing.take() else {
        print_diagnostics(&ev, MessageFormat::Human);
        return Err(ExitCode::from(1));
    };
    match resolve_library(&drawing) {
        Ok((library, library_name)) => Ok(WithLibrary {
            ev,
            drawing,
            library,
            library_name,
        }),
        Err(d) => {
            ev.diagnostics.push(*d);
            print_diagnostics(&ev, MessageFormat::Human);
            Err(ExitCode::from(1))
        }
    }
}

/// Prints the diagnostics of `ev` in `format`.
pub fn print_diagnostics(ev: &Evaluated, format: MessageFormat) {
    print_diagnostic_list(&ev.diagnostics, &ev.sources, format);
}

/// Prints `diags` (spans into `sources`) in `format`: rendered on stderr (colour only on
/// a terminal), or one JSON object per line on stdout.
pub fn print_diagnostic_list(diags: &[Diagnostic], sources: &SourceMap, format: MessageFormat) {
    match format {
        MessageFormat::Human => {
            let color = std::io::stderr().is_terminal();
            let text = render::render_all(diags, sources, render::RenderOptions { color });
            eprint!("{text}");
        }
        MessageFormat::Json => print_stdout(&json::render_lines(diags, sources)),
    }
}

/// Writes `text` to stdout; a closed pipe (`carvec cuts x | head`) is not an error.
pub fn print_stdout(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes()).and_then(|_| out.flush());
}

/// Runs `carvec check`.
pub fn run(args: CheckArgs) -> ExitCode {
    if !(args.rate.is_finite() && args.rate > 0.0) {
        eprintln!("error: `--rate` must be a positive number of hertz");
        return ExitCode::from(2);
    }
    let ev = match load(&args.file) {
        Ok(ev) => ev,
        Err(code) => return code,
    };
    let mut diags = ev.diagnostics.clone();
    // The compile, unless asked not to or there is nothing it could compile.
    let mut compiled = None;
    if let Some(drawing) = ev
        .drawing
        .as_ref()
        .filter(|d| !args.front_end && !d.cuts.is_empty())
    {
        let opts = CompileOptions {
            period: 1.0 / args.rate,
            source: args.file.display().to_string(),
        };
        let (c, more) = compile(drawing, &opts);
        compiled = c;
        diags.extend(more);
    }
    print_diagnostic_list(&diags, &ev.sources, args.message_format);
    if diags.iter().any(Diagnostic::is_error) {
        return ExitCode::from(1);
    }
    if args.message_format == MessageFormat::Human {
        let n = ev.drawing.as_ref().map_or(0, |d| d.cuts.len());
        let cuts = format!("{n} cut{}", if n == 1 { "" } else { "s" });
        let what = match &compiled {
            Some(c) => format!(
                "compiles: {cuts}, {:.1} s",
                c.trajectory.samples.last().map_or(0.0, |s| s.t)
            ),
            None if n == 0 => format!("ok, {cuts}: nothing to compile"),
            None => format!("ok, {cuts} (front end only: parse and evaluation)"),
        };
        eprintln!("{}: {what}", args.file.display());
    }
    ExitCode::SUCCESS
}
