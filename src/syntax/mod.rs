//! Syntax: from source text to an AST with spans.
//!
//! [`lexer`] turns text into tokens with logos (units are number suffixes), [`parser`]
//! builds the [`ast`] with chumsky and recovers from errors at statement level and inside
//! nested delimiters. Parsing never fails: the result always has a program (possibly
//! with error nodes) and the diagnostics found on the way.

pub mod ast;
