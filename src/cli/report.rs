//! What one run of a command has to say: its diagnostics, its other messages and its
//! exit code, gathered before anything is printed.
//!
//! `carvec FILE -o OUT` and `carvec preview` build a [`Report`] and print it once;
//! `carvec watch` builds one per save and prints the diagnostics only when they differ
//! from the last build's, and one status line.

use super::check::{print_diagnostics_to, MessageFormat};
use crate::diag::Diagnostic;
use crate::span::SourceMap;
use std::path::PathBuf;
use std::process::ExitCode;

/// Exit code: success.
pub const OK: u8 = 0;
/// Exit code: the program has errors (diagnostics were printed).
pub const PROGRAM_ERRORS: u8 = 1;
/// Exit code: bad usage or an I/O failure.
pub const USAGE: u8 = 2;

/// What a command did, to print.
#[derive(Debug, Default)]
pub struct Report {
    /// The loaded sources the diagnostics point into.
    pub sources: SourceMap,
    /// Errors and warnings about the program, in order.
    pub diagnostics: Vec<Diagnostic>,
    /// Lines printed after the diagnostics on stderr (`error: cannot write ...`).
    pub errors: Vec<String>,
    /// The line that says what was done, printed last (human message format only).
    pub summary: Option<String>,
    /// The exit code ([`OK`], [`PROGRAM_ERRORS`] or [`USAGE`]).
    pub code: u8,
    /// The program's own files on disk: the main file and the files it `use`s (not the
    /// standard library); what `carvec watch` watches.
    pub files: Vec<PathBuf>,
}

impl Report {
    /// A report of one error line and `code`, before any program was loaded.
    pub fn failed(code: u8, message: impl Into<String>) -> Report {
        Report {
            errors: vec![message.into()],
            code,
            ..Report::default()
        }
    }

    /// Takes the sources and diagnostics of an evaluation, and the files it read.
    pub fn evaluated(ev: &mut crate::eval::Evaluated) -> Report {
        let files = ev
            .sources
            .iter()
            .filter_map(|(_, f)| f.path.clone())
            .collect();
        Report {
            sources: std::mem::take(&mut ev.sources),
            diagnostics: std::mem::take(&mut ev.diagnostics),
            files,
            ..Report::default()
        }
    }

    /// Adds an error line and sets the exit code.
    pub fn fail(mut self, code: u8, message: impl Into<String>) -> Report {
        self.errors.push(message.into());
        self.code = code;
        self
    }

    /// Prints the diagnostics in `format` (JSON on stderr when `stdout_taken`: the
    /// command writes its output there), then the error lines, then the summary.
    pub fn print(&self, format: MessageFormat, stdout_taken: bool) {
        self.print_diagnostics(format, stdout_taken);
        self.print_status(format);
    }

    /// Prints the diagnostics alone.
    pub fn print_diagnostics(&self, format: MessageFormat, stdout_taken: bool) {
        print_diagnostics_to(&self.diagnostics, &self.sources, format, stdout_taken);
    }

    /// Prints the error lines and the summary.
    pub fn print_status(&self, format: MessageFormat) {
        for line in &self.errors {
            eprintln!("{line}");
        }
        if let (Some(s), MessageFormat::Human) = (&self.summary, format) {
            eprintln!("{s}");
        }
    }

    /// The process exit code.
    pub fn exit(&self) -> ExitCode {
        ExitCode::from(self.code)
    }
}
