//! A small Wadler-style document algebra and its printer.
//!
//! A [`Doc`] is text, line breaks, nesting and groups. A group is printed flat (its soft
//! lines as spaces or nothing) when it fits in what is left of the line, otherwise
//! broken (every soft line of the group, not of its inner groups, a newline). The
//! printer is the strict one of Lindig's *Strictly Pretty*, with the look-ahead of
//! prettier: a group fits when its flat text and the text that follows it up to the
//! next possible break fit the width.
//!
//! Two additions serve comments. A hard line (and [`Doc::BreakParent`]) forces every
//! enclosing group to break: a `//` comment must end its line. [`Doc::Trailing`] is a
//! comment at the end of a line that keeps the column it was written at when the code
//! before it still leaves room, so hand-aligned comments stay aligned.
//!
//! We write our own rather than use the `pretty` crate because of those two: `pretty`
//! has no way for a trailing comment to break its group without a newline of its own,
//! and no column-keeping text.

/// A document to lay out.
#[derive(Debug, Clone)]
pub enum Doc<'a> {
    /// Text without newlines (borrowed from the source, the AST or a constant: building
    /// a document allocates no strings).
    Text(&'a str),
    /// A soft line: `flat` when its group is flat, a newline and indentation otherwise.
    Line(&'static str),
    /// A newline, always; breaks every enclosing group.
    Hard,
    /// Prints nothing; breaks every enclosing group.
    BreakParent,
    /// `broken` when the enclosing group is broken, `flat` otherwise.
    IfBreak(Box<(Doc<'a>, Doc<'a>)>),
    /// The inner document with its line breaks indented by this much more.
    Nest(usize, Box<Doc<'a>>),
    /// A group (the flag: it contains a hard break, so it never prints flat).
    Group(Box<Doc<'a>>, bool),
    /// A group that breaks only for a hard break inside it, never for the width.
    Tight(Box<Doc<'a>>, bool),
    /// Documents in sequence (the flag: one of them contains a hard break).
    Concat(Vec<Doc<'a>>, bool),
    /// A trailing comment: padded to `column` when the line is shorter, else after one
    /// space.
    Trailing(&'a str, usize),
}

/// The empty document.
pub fn nil<'a>() -> Doc<'a> {
    Doc::Concat(Vec::new(), false)
}

/// Text (no newlines).
pub fn text(s: &str) -> Doc<'_> {
    Doc::Text(s)
}

/// A soft line that is a space when flat.
pub fn line<'a>() -> Doc<'a> {
    Doc::Line(" ")
}

/// A soft line that is nothing when flat.
pub fn softline<'a>() -> Doc<'a> {
    Doc::Line("")
}

/// `broken` when the enclosing group breaks, `flat` when it does not.
pub fn if_break<'a>(broken: Doc<'a>, flat: Doc<'a>) -> Doc<'a> {
    Doc::IfBreak(Box::new((broken, flat)))
}

/// Indents the line breaks inside `d` by `by` columns.
pub fn nest(by: usize, d: Doc<'_>) -> Doc<'_> {
    Doc::Nest(by, Box::new(d))
}

/// A group: flat if it fits.
pub fn group(d: Doc<'_>) -> Doc<'_> {
    let hard = d.is_hard();
    Doc::Group(Box::new(d), hard)
}

/// A group that prints flat however long, unless it holds a hard break.
pub fn tight(d: Doc<'_>) -> Doc<'_> {
    let hard = d.is_hard();
    Doc::Tight(Box::new(d), hard)
}

/// The documents in sequence.
pub fn concat(docs: Vec<Doc<'_>>) -> Doc<'_> {
    let hard = docs.iter().any(Doc::is_hard);
    Doc::Concat(docs, hard)
}

impl Doc<'_> {
    /// True when the document contains a hard break: its groups cannot print flat.
    fn is_hard(&self) -> bool {
        match self {
            Doc::Hard | Doc::BreakParent => true,
            Doc::Group(_, h) | Doc::Tight(_, h) | Doc::Concat(_, h) => *h,
            Doc::Nest(_, d) => d.is_hard(),
            Doc::IfBreak(bf) => bf.0.is_hard() || bf.1.is_hard(),
            Doc::Text(_) | Doc::Line(_) | Doc::Trailing(..) => false,
        }
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Mode {
    Flat,
    Break,
}

/// Lays `doc` out in `width` columns. Lines carry no trailing spaces.
pub fn render(doc: &Doc<'_>, width: usize) -> String {
    let mut out = String::new();
    let mut col = 0usize;
    // Indentation owed to the current line: written before its first text only, so
    // that empty lines stay empty.
    let mut pending: Option<usize> = None;
    let mut stack: Vec<(usize, Mode, &Doc<'_>)> = vec![(0, Mode::Break, doc)];
    while let Some((ind, mode, d)) = stack.pop() {
        match d {
            Doc::Text(s) => {
                if let Some(n) = pending.take() {
                    push_spaces(&mut out, n);
                    col = n;
                }
                out.push_str(s);
                col += width_of(s);
            }
            Doc::Trailing(s, column) => {
                if let Some(n) = pending.take() {
                    push_spaces(&mut out, n);
                    col = n;
                }
                let pad = if col < *column { column - col } else { 1 };
                push_spaces(&mut out, pad);
                out.push_str(s);
                col += pad + width_of(s);
            }
            Doc::Line(flat) if mode == Mode::Flat => {
                out.push_str(flat);
                col += flat.len();
            }
            Doc::Line(_) | Doc::Hard => {
                out.push('\n');
                col = 0;
                pending = Some(ind);
            }
            Doc::BreakParent => {}
            Doc::IfBreak(bf) => {
                stack.push((ind, mode, if mode == Mode::Break { &bf.0 } else { &bf.1 }))
            }
            Doc::Nest(by, inner) => stack.push((ind + by, mode, inner)),
            Doc::Concat(parts, _) => {
                for p in parts.iter().rev() {
                    stack.push((ind, mode, p));
                }
            }
            Doc::Group(inner, hard) => {
                let flat = mode == Mode::Flat
                    || (!*hard && fits(inner, width.saturating_sub(col), &stack));
                let m = if flat { Mode::Flat } else { Mode::Break };
                stack.push((ind, m, inner));
            }
            Doc::Tight(inner, hard) => {
                let m = if *hard && mode == Mode::Break {
                    Mode::Break
                } else {
                    Mode::Flat
                };
                stack.push((ind, m, inner));
            }
        }
    }
    out
}

/// Columns of `s`: one per character (bytes for ASCII, the common case).
fn width_of(s: &str) -> usize {
    if s.is_ascii() {
        s.len()
    } else {
        s.chars().count()
    }
}

fn push_spaces(out: &mut String, n: usize) {
    out.extend(std::iter::repeat_n(' ', n));
}

/// True when `first`, flat, and what follows it on the stack up to the next line break
/// take no more than `room` columns.
fn fits(first: &Doc<'_>, room: usize, rest: &[(usize, Mode, &Doc<'_>)]) -> bool {
    let mut left = room as isize;
    let mut todo: Vec<(Mode, &Doc<'_>)> = vec![(Mode::Flat, first)];
    let mut rest = rest.iter().rev();
    loop {
        let (mode, d) = match todo.pop() {
            Some(x) => x,
            None => match rest.next() {
                Some((_, m, d)) => (*m, *d),
                None => return true,
            },
        };
        match d {
            Doc::Text(s) => left -= width_of(s) as isize,
            // A comment at the end of the line may run past the width.
            Doc::Trailing(..) => {}
            Doc::Line(flat) => match mode {
                Mode::Flat => left -= flat.len() as isize,
                Mode::Break => return true,
            },
            Doc::Hard => return mode == Mode::Break,
            Doc::BreakParent => {}
            Doc::IfBreak(bf) => todo.push((mode, if mode == Mode::Break { &bf.0 } else { &bf.1 })),
            Doc::Nest(_, inner) => todo.push((mode, inner)),
            Doc::Concat(parts, _) => {
                for p in parts.iter().rev() {
                    todo.push((mode, p));
                }
            }
            // An inner group of the one being measured is flat with it; a group
            // later on the line would break if it had to, so only its flat start counts.
            Doc::Group(inner, hard) | Doc::Tight(inner, hard) => {
                if *hard && mode == Mode::Flat {
                    return false;
                }
                todo.push((mode, inner));
            }
        }
        if left < 0 {
            return false;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn list<'a>(items: &[&'a str]) -> Doc<'a> {
        let mut parts = vec![text("("), softline()];
        for (i, it) in items.iter().enumerate() {
            if i > 0 {
                parts.push(text(","));
                parts.push(line());
            }
            parts.push(text(it));
        }
        parts.push(if_break(text(","), nil()));
        let inner = nest(2, concat(parts));
        group(concat(vec![inner, softline(), text(")")]))
    }

    #[test]
    fn a_group_prints_flat_when_it_fits() {
        assert_eq!(render(&list(&["a", "b"]), 20), "(a, b)");
    }

    #[test]
    fn a_group_breaks_every_line_when_it_does_not_fit() {
        assert_eq!(
            render(&list(&["aaaa", "bbbb"]), 8),
            "(\n  aaaa,\n  bbbb,\n)"
        );
    }

    #[test]
    fn a_break_parent_breaks_the_group() {
        let d = group(concat(vec![text("a"), line(), text("b"), Doc::BreakParent]));
        assert_eq!(render(&d, 80), "a\nb");
    }

    #[test]
    fn a_trailing_comment_keeps_its_column_or_follows_after_a_space() {
        let d = concat(vec![text("ab"), Doc::Trailing("// c", 6)]);
        assert_eq!(render(&d, 80), "ab    // c");
        let d = concat(vec![text("abcdefgh"), Doc::Trailing("// c", 6)]);
        assert_eq!(render(&d, 80), "abcdefgh // c");
    }

    #[test]
    fn empty_lines_carry_no_indentation() {
        let d = nest(4, concat(vec![text("a"), Doc::Hard, Doc::Hard, text("b")]));
        assert_eq!(render(&d, 80), "a\n\n    b");
    }
}
