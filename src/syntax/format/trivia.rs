//! The trivia layer: every comment of a file, and where its literals are.
//!
//! The lexer skips comments (only `///` lines become tokens, for pattern docs), so the
//! formatter finds them again here: in the gaps between tokens, the text that is not
//! whitespace is comments. Each comment knows whether it stood on its own line and at
//! which column, which is all the printer needs to put it back.
//!
//! Literals (numbers, strings) are printed as written (`1.50mm`, `2e-3m`, escapes), so
//! their token ranges are kept too, sorted, for a binary search by position.

use crate::syntax::lexer::{raw_tokens, Token};

/// A comment as written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Comment {
    /// First byte (the `/`).
    pub start: u32,
    /// One past the last byte (trailing whitespace of a line comment excluded).
    pub end: u32,
    /// `//` (and `///`) comments run to the end of the line; `/* */` ones may not.
    pub line: bool,
    /// Only whitespace before it on its line.
    pub own_line: bool,
    /// A `///` line: it may document the pattern below, so it never trails code.
    pub doc: bool,
    /// Characters between the start of its line and the comment.
    pub column: usize,
}

/// The comments and literal ranges of a file, in source order.
#[derive(Debug, Default)]
pub struct Trivia {
    /// Every comment.
    pub comments: Vec<Comment>,
    /// The byte ranges of number and string tokens.
    pub literals: Vec<(u32, u32)>,
}

/// Scans `text` for comments and literals.
pub fn scan(text: &str) -> Trivia {
    let mut out = Trivia::default();
    let mut gap_start = 0usize;
    for (tok, range) in raw_tokens(text) {
        scan_gap(text, gap_start, range.start, &mut out.comments);
        gap_start = range.end;
        match tok {
            Ok(Token::Doc(_)) => {
                let end = range.start + text[range.clone()].trim_end().len();
                let mut c = comment(text, range.start, end, true);
                c.doc = true;
                out.comments.push(c);
            }
            Ok(Token::Number(_) | Token::Str(_)) => {
                out.literals.push((range.start as u32, range.end as u32))
            }
            _ => {}
        }
    }
    scan_gap(text, gap_start, text.len(), &mut out.comments);
    out
}

/// Finds the comments in `text[from..to]`, text the lexer skipped.
fn scan_gap(text: &str, from: usize, to: usize, out: &mut Vec<Comment>) {
    let gap = &text.as_bytes()[..to];
    let mut i = from;
    while i + 1 < to {
        if gap[i] == b'/' && gap[i + 1] == b'/' {
            let len = text[i..to].find('\n').unwrap_or(to - i);
            let end = i + text[i..i + len].trim_end().len();
            out.push(comment(text, i, end, true));
            i += len;
        } else if gap[i] == b'/' && gap[i + 1] == b'*' {
            let end = text[i + 2..to].find("*/").map_or(to, |k| i + 2 + k + 2);
            out.push(comment(text, i, end, false));
            i = end;
        } else {
            i += 1;
        }
    }
}

fn comment(text: &str, start: usize, end: usize, line: bool) -> Comment {
    let line_start = text[..start].rfind('\n').map_or(0, |k| k + 1);
    let before = &text[line_start..start];
    Comment {
        start: start as u32,
        end: end as u32,
        line,
        own_line: before.trim().is_empty(),
        doc: false,
        column: before.chars().count(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn texts(src: &str) -> Vec<(&str, bool)> {
        scan(src)
            .comments
            .iter()
            .map(|c| (&src[c.start as usize..c.end as usize], c.own_line))
            .collect()
    }

    #[test]
    fn finds_line_block_and_doc_comments_in_order() {
        let src = "// a\nlet x = 1 /* b */ + 2 // c  \n/// d\npattern p() {}\n";
        assert_eq!(
            texts(src),
            [
                ("// a", true),
                ("/* b */", false),
                ("// c", false),
                ("/// d", true)
            ]
        );
    }

    #[test]
    fn a_comment_marker_inside_a_string_is_not_a_comment() {
        assert!(texts("use \"a//b\" // real\n") == [("// real", false)]);
    }

    #[test]
    fn literals_are_found_with_their_ranges() {
        let src = "let x = 1.50mm + \"s\"";
        let t = scan(src);
        let lits: Vec<&str> = t
            .literals
            .iter()
            .map(|&(a, b)| &src[a as usize..b as usize])
            .collect();
        assert_eq!(lits, ["1.50mm", "\"s\""]);
    }
}
