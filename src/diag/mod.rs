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

/// The closest candidate to `name` by edit distance, for "did you mean" help.
pub fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    let mut best: Option<(&str, f64)> = None;
    for c in candidates {
        let score = strsim::jaro_winkler(name, c);
        if score > 0.8 && best.is_none_or(|(_, s)| score > s) {
            best = Some((c, score));
        }
    }
    best.map(|(c, _)| c)
}
