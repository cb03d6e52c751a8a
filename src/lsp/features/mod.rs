//! Editor features over one analysed document: pure functions, tested directly.
//!
//! Each feature is a function of a [`Doc`] (the text, its AST, its evaluation and the
//! compile's per-cut facts) and a byte offset, returning small types of its own with
//! byte ranges; the server turns those into protocol values (UTF-16 positions). Every
//! feature answers for any offset of any text, half-typed or not, and never panics:
//! an offset past the end or inside a character is clamped.
//!
//! - [`index`]: what every name means (definitions, uses, settings), shared by all;
//! - [`hover`], [`definition`], [`symbols`], [`completion`], [`semantic`];
//! - [`docs`]: one-line docs from the language manual; [`patterns`]: the patterns a
//!   file can call; [`facts`]: the compile's facts per cut.

pub mod completion;
pub mod completion_context;
pub mod cut_summary;
pub mod definition;
pub mod docs;
pub mod facts;
pub mod formatting;
pub mod hover;
pub mod index;
pub mod patterns;
pub mod scopes;
pub mod semantic;
pub mod skills;
pub mod symbols;
mod walk;

use super::position::LineIndex;
use super::Analysis;
use crate::eval::Evaluated;
use crate::span::{FileId, Span};
use crate::syntax::ast::Program;
use facts::CutFacts;
use index::Index;
use std::path::Path;

/// One analysed document, as the features see it: borrowed from an [`Analysis`], plus
/// the [`Index`] of its names and the compile's facts per cut.
pub struct Doc<'a> {
    /// The document's text.
    pub text: &'a str,
    /// Its path on disk, if it has one (relative `use` paths start from its folder).
    pub path: Option<&'a Path>,
    /// The id of the document in `evaluated.sources` and in its AST's spans.
    pub file: FileId,
    /// The parsed document.
    pub program: &'a Program,
    /// The evaluation (with its binding log, for hovers on names).
    pub evaluated: &'a Evaluated,
    /// The compile's facts per cut (empty when the program has errors).
    pub cuts: &'a [CutFacts],
    /// The names of the document.
    pub index: &'a Index,
    /// Offsets <-> line and column of the text.
    pub lines: &'a LineIndex,
}

/// The program of a document that could not be loaded at all.
static EMPTY: Program = Program {
    items: Vec::new(),
    span: Span {
        file: FileId(0),
        start: 0,
        end: 0,
    },
};

impl<'a> Doc<'a> {
    /// The features' view of an analysis (its [`Index`] and cut facts are built once
    /// per analysis, by the first request).
    pub fn new(a: &'a Analysis) -> Doc<'a> {
        let views = a.views();
        Doc {
            text: &a.text,
            path: a.path.as_deref(),
            file: a.file,
            program: a.program().unwrap_or(&EMPTY),
            evaluated: &a.evaluated,
            cuts: &views.cuts,
            index: &views.index,
            lines: &a.line_index,
        }
    }

    /// `offset` clamped to the text and moved back to a character boundary.
    pub fn clamp(&self, offset: usize) -> usize {
        let mut o = offset.min(self.text.len());
        while !self.text.is_char_boundary(o) {
            o -= 1;
        }
        o
    }
}

/// The lexer's token at byte `pos` (one that contains it, else one that ends at it),
/// with its byte range. Lexing errors and comments are not tokens.
pub fn token_at(
    text: &str,
    pos: usize,
) -> Option<(crate::syntax::lexer::Token<'_>, std::ops::Range<usize>)> {
    let mut ending = None;
    for (tok, range) in crate::syntax::lexer::raw_tokens(text) {
        if range.start > pos {
            break;
        }
        let Ok(tok) = tok else { continue };
        if range.start <= pos && pos < range.end {
            return Some((tok, range));
        }
        if range.end == pos {
            ending = Some((tok, range));
        }
    }
    ending
}
