//! Formatting for the editor: the edits that turn the document into `carvec fmt`'s
//! output, whole or within a range of lines.
//!
//! A document with syntax errors gets no edits (the formatter refuses it, as the
//! command line does). The edits are the changed runs of lines of a line diff
//! (`similar`), not one replacement of the whole text, so the editor keeps the cursor
//! and the undo history readable. Range formatting applies the runs that touch the
//! requested lines, then checks that the result still has the document's AST; when a
//! partial application would not (a run that only makes sense with another), it
//! answers with every run instead.

use crate::syntax::format::{ast_shape, format};
use similar::{DiffOp, TextDiff};
use std::ops::Range;

/// One edit: a byte range of the document and its replacement.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Edit {
    /// The bytes replaced.
    pub range: Range<usize>,
    /// The new text.
    pub text: String,
}

/// The edits that format the whole of `text`; `None` when it has syntax errors.
pub fn format_edits(text: &str) -> Option<Vec<Edit>> {
    let formatted = format(text).ok()?;
    Some(hunks(text, &formatted))
}

/// The edits that format the lines `lines` (0-based, end inclusive) of `text`.
pub fn range_edits(text: &str, lines: Range<usize>) -> Option<Vec<Edit>> {
    let formatted = format(text).ok()?;
    let all = hunks(text, &formatted);
    let first = line_start(text, lines.start);
    let last = line_start(text, lines.end + 1);
    let some: Vec<Edit> = all
        .iter()
        .filter(|e| match e.range.is_empty() {
            true => first <= e.range.start && e.range.start <= last,
            false => e.range.start < last && e.range.end > first,
        })
        .cloned()
        .collect();
    if some.len() == all.len()
        || ast_shape(&apply(text, &some)).is_some_and(|s| Some(s) == ast_shape(text))
    {
        Some(some)
    } else {
        Some(all)
    }
}

/// Applies non-overlapping `edits` (in order) to `text`.
pub fn apply(text: &str, edits: &[Edit]) -> String {
    let mut out = String::with_capacity(text.len());
    let mut at = 0;
    for e in edits {
        out.push_str(&text[at..e.range.start]);
        out.push_str(&e.text);
        at = e.range.end;
    }
    out.push_str(&text[at..]);
    out
}

/// The byte offset where line `n` starts (the end of the text past the last line).
fn line_start(text: &str, n: usize) -> usize {
    if n == 0 {
        return 0;
    }
    text.match_indices('\n')
        .nth(n - 1)
        .map_or(text.len(), |(i, _)| i + 1)
}

/// The changed runs of lines between `old` and `new`, as edits of `old`.
fn hunks(old: &str, new: &str) -> Vec<Edit> {
    let diff = TextDiff::from_lines(old, new);
    let old_lines: Vec<&str> = diff.old_slices().to_vec();
    let new_lines: Vec<&str> = diff.new_slices().to_vec();
    let offset = |lines: &[&str], k: usize| lines[..k].iter().map(|l| l.len()).sum::<usize>();
    let mut out = Vec::new();
    for op in diff.ops() {
        let (o, n) = match *op {
            DiffOp::Equal { .. } => continue,
            DiffOp::Delete {
                old_index,
                old_len,
                new_index,
            } => (old_index..old_index + old_len, new_index..new_index),
            DiffOp::Insert {
                old_index,
                new_index,
                new_len,
            } => (old_index..old_index, new_index..new_index + new_len),
            DiffOp::Replace {
                old_index,
                old_len,
                new_index,
                new_len,
            } => (
                old_index..old_index + old_len,
                new_index..new_index + new_len,
            ),
        };
        // A run that replaces as many lines as it removes is one edit per line, so a
        // range takes exactly its lines.
        let pairs: Vec<(Range<usize>, Range<usize>)> = if o.len() == n.len() {
            o.clone()
                .zip(n.clone())
                .map(|(a, b)| (a..a + 1, b..b + 1))
                .collect()
        } else {
            vec![(o, n)]
        };
        for (o, n) in pairs {
            let start = offset(&old_lines, o.start);
            let end = start + old_lines[o].iter().map(|l| l.len()).sum::<usize>();
            out.push(Edit {
                range: start..end,
                text: new_lines[n].concat(),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const MESSY: &str = "let a=1\nlet   b =  2\n\n\n\nlet c=3\n";

    #[test]
    fn the_edits_give_the_formatted_text() {
        let edits = format_edits(MESSY).expect("parses");
        assert_eq!(apply(MESSY, &edits), format(MESSY).unwrap());
        assert_eq!(format_edits("let a = 1\n"), Some(vec![]));
        assert_eq!(format_edits("let a = (\n"), None);
    }

    #[test]
    fn a_range_formats_only_its_lines() {
        let edits = range_edits(MESSY, 1..1).expect("parses");
        assert_eq!(apply(MESSY, &edits), "let a=1\nlet b = 2\n\n\n\nlet c=3\n");
    }
}
