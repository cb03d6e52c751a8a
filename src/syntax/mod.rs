//! Syntax: from source text to an AST with spans.
//!
//! [`lexer`] turns text into tokens with logos (units are number suffixes), [`layout`]
//! drops newlines inside brackets and balances delimiters, [`parser`] builds the
//! [`ast`] with chumsky and recovers from errors at statement level and inside nested
//! delimiters. The normative grammar is `grammar/carve.ebnf`.
//!
//! [`parse`] never fails and never panics. Its result keeps two invariants, checked
//! by the tests:
//!
//! - no error diagnostic implies no `Error` node anywhere in the program;
//! - an `Error` node implies at least one error diagnostic.

pub mod ast;
pub mod dump;
pub mod format;
pub mod layout;
pub mod lexer;
pub mod limits;
mod parser;
pub mod visit;

use crate::diag::Diagnostic;
use crate::span::{FileId, Span};

/// The result of parsing one file.
#[derive(Debug, Clone)]
pub struct Parse {
    /// The program, with `Error` nodes where the text did not parse.
    pub program: ast::Program,
    /// Lexing and parsing diagnostics in source order.
    pub diagnostics: Vec<Diagnostic>,
}

/// Lexes and parses `text`, the contents of `file`.
pub fn parse(file: FileId, text: &str) -> Parse {
    let mut tokens = layout::tokenize(file, text);
    limits::limit_nesting(&mut tokens.tokens, &mut tokens.diagnostics);
    limits::limit_lines(&mut tokens.tokens, &mut tokens.diagnostics);
    let eof = Span::new(file, text.len()..text.len());
    let (mut program, errors) = parser::parse_tokens(&tokens.tokens, eof);
    let mut diagnostics = tokens.diagnostics;
    limits::limit_depth(&mut program, &mut diagnostics);
    let parse_diags = parser::to_diagnostics(errors, text);
    // A parse error at a synthetic closer or at a span the lexer already reported
    // repeats that report. Sorted by start, with the furthest end reached so far, the
    // check is a binary search (a linear scan per error is quadratic in the errors).
    diagnostics.sort_by_key(|d| (d.span.start, d.span.end));
    let reach: Vec<u32> = diagnostics
        .iter()
        .scan(0, |far, l| {
            *far = (*far).max(l.span.end.max(l.span.start + 1));
            Some(*far)
        })
        .collect();
    for d in parse_diags {
        let before = diagnostics[..reach.len()].partition_point(|l| l.span.start <= d.span.start);
        if before == 0 || reach[before - 1] < d.span.end {
            diagnostics.push(d);
        }
    }
    diagnostics.sort_by_key(|d| (d.span.start, d.span.end));
    Parse {
        program,
        diagnostics,
    }
}
