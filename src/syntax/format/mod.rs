//! `carvec fmt`: the canonical layout of a carve program.
//!
//! The formatter parses the file (a file with syntax errors is refused, never
//! formatted), turns the AST into a [`doc::Doc`] and lays that out in [`WIDTH`]
//! columns, as rustfmt, gofmt and ruff's formatter do: the tree gives the structure, a
//! trivia layer ([`trivia`]) gives back what the tree does not hold (comments,
//! literals as written), and a Wadler-style pretty-printer ([`doc`]) chooses the line
//! breaks. It guarantees, and the tests check on every file of the repository and on
//! random programs:
//!
//! - the AST of the output equals the AST of the input, spans aside;
//! - every comment (`//`, `/* */`, `///`) comes out, with the same text, in order;
//! - formatting the output again changes nothing.
//!
//! The style (the user's page is `docs/language/formatting.md`):
//!
//! - one statement per line (`;` separators become line breaks), blocks indented by
//!   [`INDENT`] spaces with `{` on the statement's line and `}` on its own; an empty
//!   block is `{}`; `} else {` on one line;
//! - a space on each side of binary operators and of the `=` of `let`; none around the
//!   `=` of `name=value` (settings, overrides, arguments, defaults), none in `a..b`;
//! - `set` and `with` lists separated by `, `, the other header sections by spaces;
//! - bracketed lists (arguments, points, lists, parameters) on one line when they fit
//!   in [`WIDTH`] columns, else one item per line with a trailing comma; settings and
//!   `with` lists stay on their line (a newline outside brackets ends a statement);
//! - blank lines between statements kept, runs of them collapsed to one, none at the
//!   start or end of a block; the file ends with one newline;
//! - numbers and strings as written (`1.50mm` stays), parentheses as written;
//! - a comment on its own line stays on its own line, indented with the code; a
//!   comment at the end of a line stays there, at its column when the code before it
//!   leaves room (hand-aligned comments stay aligned), else one space after the code.

mod doc;
mod expr;
mod print;
mod trivia;

use crate::diag::Diagnostic;
use crate::span::FileId;

/// The line width that bracketed lists wrap at.
pub const WIDTH: usize = 100;
/// Spaces per block level.
pub const INDENT: usize = 2;

/// Formats `text`, a whole carve file; `Err` holds the syntax errors when it does not
/// parse cleanly (the file is then left as it is). A leading UTF-8 byte order mark is
/// kept; line ends become `\n`.
pub fn format(text: &str) -> Result<String, Vec<Diagnostic>> {
    let (bom, body) = match text.strip_prefix('\u{feff}') {
        Some(rest) => ("\u{feff}", rest),
        None => ("", text),
    };
    let parse = crate::syntax::parse(FileId(0), body);
    let errors: Vec<Diagnostic> = parse
        .diagnostics
        .into_iter()
        .filter(Diagnostic::is_error)
        .collect();
    if !errors.is_empty() {
        return Err(errors);
    }
    let mut printer = print::Printer {
        src: body,
        trivia: trivia::scan(body),
        next: 0,
    };
    let d = printer.program(&parse.program);
    Ok(format!("{bom}{}", doc::render(&d, WIDTH)))
}

/// The text of every comment of `text` (`//`, `///`, `/* */`), in order; what the
/// formatter promises to keep.
pub fn comments(text: &str) -> Vec<&str> {
    trivia::scan(text)
        .comments
        .iter()
        .map(|c| &text[c.start as usize..c.end as usize])
        .collect()
}

/// The AST of `text` as [`crate::syntax::dump`] prints it, without the spans: equal for
/// two texts that differ only in layout and comments; `None` with syntax errors.
pub fn ast_shape(text: &str) -> Option<String> {
    let parse = crate::syntax::parse(FileId(0), text);
    if parse.diagnostics.iter().any(Diagnostic::is_error) {
        return None;
    }
    let dump = crate::syntax::dump::dump(&parse.program);
    let mut out = String::with_capacity(dump.len());
    let mut rest = dump.as_str();
    while let Some(i) = rest.find('@') {
        out.push_str(&rest[..i]);
        let tail = &rest[i + 1..];
        let skip = tail
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(tail.len());
        rest = &tail[skip..];
    }
    out.push_str(rest);
    Some(out)
}
