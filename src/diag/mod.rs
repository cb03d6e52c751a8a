//! Diagnostics: the one error/warning type every stage reports with.
//!
//! A [`Diagnostic`] has a severity, a stable [`Code`], a lowercase message without a
//! full stop (code in backticks: "unknown variable `x`"), a primary span, secondary
//! labels, notes and an optional help. It is rendered with ariadne for the terminal
//! ([`render`]) and as JSON for tools ([`json`]); the language server converts it to
//! LSP diagnostics (UTF-16 positions) from the same data.

pub mod codes;
pub mod json;
pub mod render;

pub use codes::Code;

use crate::span::Span;
use std::borrow::Cow;

/// Most diagnostics printed for one run (terminal and JSON); the rest are counted in a
/// final `E0506` (one mistake can cause thousands of others, and printing them all
/// takes longer than compiling).
pub const MAX_REPORTED: usize = 100;

/// The diagnostics to report: all of them if there are at most [`MAX_REPORTED`], else
/// the first `MAX_REPORTED` and one `E0506` at the first left out, counting the rest.
pub fn capped(diags: &[Diagnostic]) -> Cow<'_, [Diagnostic]> {
    if diags.len() <= MAX_REPORTED {
        return Cow::Borrowed(diags);
    }
    let rest = &diags[MAX_REPORTED..];
    let count = |errors: bool| -> usize {
        rest.iter()
            .filter(|d| d.is_error() == errors)
            .map(|d| 1 + d.also)
            .sum()
    };
    let (errors, warnings) = (count(true), count(false));
    let count = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
    let what = match (errors, warnings) {
        (e, 0) => count(e, "error"),
        (0, w) => count(w, "warning"),
        (e, w) => format!("{} and {}", count(e, "error"), count(w, "warning")),
    };
    let summary = Diagnostic {
        severity: if errors > 0 {
            Severity::Error
        } else {
            Severity::Warning
        },
        ..Diagnostic::error(
            codes::TOO_MANY_DIAGNOSTICS,
            rest[0].span,
            format!("and {what} more, not shown (at most {MAX_REPORTED} are printed)"),
        )
    }
    .with_primary_label("the first not shown")
    .with_help("fix the first ones: one mistake often causes many of the others");
    let mut shown = diags[..MAX_REPORTED].to_vec();
    shown.push(summary);
    Cow::Owned(shown)
}

/// How bad a diagnostic is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// Worth knowing; the compile goes on.
    Warning,
    /// The compile fails and writes nothing.
    Error,
}

/// A secondary location with a short message ("first defined here").
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Label {
    /// Where.
    pub span: Span,
    /// What about it (lowercase, no full stop).
    pub message: String,
}

/// One message about the user's input.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// Stable code, documented in `docs/diagnostics.md`.
    pub code: Code,
    /// The headline: lowercase, no full stop, code in backticks.
    pub message: String,
    /// The primary location.
    pub span: Span,
    /// Text shown at the primary location (may be empty).
    pub primary_label: String,
    /// Secondary locations.
    pub labels: Vec<Label>,
    /// Extra facts ("note: pattern call chain ...").
    pub notes: Vec<String>,
    /// A known fix ("did you mean `radius`?").
    pub help: Option<String>,
    /// How many diagnostics left out this one stands for besides itself (0 but for the
    /// `E0506` of a stage that stopped keeping them, see [`Kept`]).
    #[serde(skip)]
    pub also: usize,
}

impl Diagnostic {
    /// An error with `code` and `message` at `span`.
    pub fn error(code: Code, span: Span, message: impl Into<String>) -> Self {
        Self::new(Severity::Error, code, span, message)
    }

    /// A warning with `code` and `message` at `span`.
    pub fn warning(code: Code, span: Span, message: impl Into<String>) -> Self {
        Self::new(Severity::Warning, code, span, message)
    }

    fn new(severity: Severity, code: Code, span: Span, message: impl Into<String>) -> Self {
        Diagnostic {
            severity,
            code,
            message: message.into(),
            span,
            primary_label: String::new(),
            labels: Vec::new(),
            notes: Vec::new(),
            help: None,
            also: 0,
        }
    }

    /// Sets the text shown at the primary span.
    pub fn with_primary_label(mut self, text: impl Into<String>) -> Self {
        self.primary_label = text.into();
        self
    }

    /// Adds a secondary label.
    pub fn with_label(mut self, span: Span, message: impl Into<String>) -> Self {
        self.labels.push(Label {
            span,
            message: message.into(),
        });
        self
    }

    /// Adds a note.
    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        self.notes.push(note.into());
        self
    }

    /// Sets the help text.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// True for errors.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// True if any diagnostic in `diags` is an error.
pub fn has_errors(diags: &[Diagnostic]) -> bool {
    diags.iter().any(Diagnostic::is_error)
}

/// Longest name [`did_you_mean`] compares (the comparison costs the product of the
/// two lengths); a longer name or candidate gets no suggestion.
pub const MAX_SUGGESTED_LEN: usize = 64;

/// Most diagnostics one stage keeps for one file ([`Kept`]).
pub const MAX_KEPT: usize = 1000;

/// The diagnostics of one stage for one file, at most [`MAX_KEPT`]: the rest are only
/// counted, in one `E0506` at the first left out, so a 4 MiB file of four million
/// mistakes costs four million counts, not four million messages in memory.
#[derive(Debug, Default)]
pub struct Kept {
    list: Vec<Diagnostic>,
    dropped: usize,
    first_dropped: Option<Span>,
}

impl Kept {
    /// Keeps `d`, or counts it when [`MAX_KEPT`] are kept already.
    pub fn push(&mut self, d: Diagnostic) {
        if self.list.len() < MAX_KEPT {
            self.list.push(d);
        } else {
            self.dropped += 1;
            self.first_dropped.get_or_insert(d.span);
        }
    }

    /// The kept diagnostics, and the count of the others.
    pub fn finish(mut self) -> Vec<Diagnostic> {
        if let Some(at) = self.first_dropped {
            let n = self.dropped;
            let mut d = Diagnostic::error(
                codes::TOO_MANY_DIAGNOSTICS,
                at,
                format!(
                    "and {n} more syntax errors in this file, not kept (at most {MAX_KEPT} are)"
                ),
            )
            .with_primary_label("the first not kept")
            .with_help("fix the first ones: one mistake often causes many of the others");
            d.also = n - 1;
            self.list.push(d);
        }
        self.list
    }
}

/// The closest candidate to `name` by edit distance, for "did you mean" help.
pub fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    if name.len() > MAX_SUGGESTED_LEN {
        return None;
    }
    let mut best: Option<(&str, f64)> = None;
    for c in candidates
        .into_iter()
        .filter(|c| c.len() <= MAX_SUGGESTED_LEN)
    {
        let mut score = strsim::jaro_winkler(name, c);
        // Two letters swapped (`fro` for `for`) score low on Jaro-Winkler in short
        // words: one edit (an optimal-string-alignment transposition) counts as close.
        if score <= 0.8 && name.len() >= 3 && strsim::osa_distance(name, c) == 1 {
            score = 0.81;
        }
        if score > 0.8 && best.is_none_or(|(_, s)| score > s) {
            best = Some((c, score));
        }
    }
    best.map(|(c, _)| c)
}

/// Every candidate close to `name` ([`did_you_mean`]'s test), best first: for help
/// that names two (`cw` or `ccw` for `cww`).
pub fn all_close<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Vec<&'a str> {
    let mut close: Vec<(&str, f64)> = candidates
        .into_iter()
        .filter_map(|c| {
            let one = did_you_mean(name, [c])?;
            Some((one, strsim::jaro_winkler(name, one)))
        })
        .collect();
    close.sort_by(|a, b| b.1.total_cmp(&a.1));
    close.into_iter().map(|(c, _)| c).collect()
}
