//! Aligned text tables for the commands that print one (`cuts`, `explain`).
//!
//! Cells are padded on their plain text, so colour (ANSI escapes, only on a terminal)
//! can be added afterwards without breaking the alignment.

use std::fmt::Write as _;

/// A text style for a cell, written as an ANSI escape on a terminal.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Bold (the header).
    Bold,
    /// Yellow (a warning, such as an out-of-distribution cut).
    Warn,
    /// Red (an error).
    Error,
    /// Cyan (a note, such as a forced skill).
    Note,
}

impl Style {
    fn code(self) -> &'static str {
        match self {
            Style::Bold => "1",
            Style::Warn => "33",
            Style::Error => "31",
            Style::Note => "36",
        }
    }
}

/// True when the output is to be coloured: stdout is a terminal and `NO_COLOR` is not
/// set, or `--color always` ([`super::color`]).
pub fn stdout_colour() -> bool {
    super::color::stdout()
}

/// Renders `rows` (the first is the header) with columns two spaces apart; columns
/// whose `right[k]` is true are right-aligned. `style(row, column)` gives a cell's
/// style, applied only when `colour` is true. Trailing blanks are trimmed.
pub fn render(
    rows: &[Vec<String>],
    right: &[bool],
    colour: bool,
    style: impl Fn(usize, usize) -> Option<Style>,
) -> String {
    let columns = rows.iter().map(Vec::len).max().unwrap_or(0);
    let widths: Vec<usize> = (0..columns)
        .map(|k| {
            rows.iter()
                .filter_map(|r| r.get(k))
                .map(|c| c.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut out = String::new();
    for (i, r) in rows.iter().enumerate() {
        let mut line = String::new();
        for (k, cell) in r.iter().enumerate() {
            let w = widths[k];
            let padded = if right.get(k).copied().unwrap_or(false) {
                format!("{cell:>w$}")
            } else {
                format!("{cell:<w$}")
            };
            if k + 1 == r.len() {
                // The last cell carries no padding, so nothing trails.
                let trimmed = padded.trim_end();
                push_styled(&mut line, trimmed, colour, style(i, k));
            } else {
                push_styled(&mut line, &padded, colour, style(i, k));
                line.push_str("  ");
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}

fn push_styled(line: &mut String, text: &str, colour: bool, style: Option<Style>) {
    match style {
        Some(s) if colour && !text.trim().is_empty() => {
            let _ = write!(line, "\x1b[{}m{text}\x1b[0m", s.code());
        }
        _ => line.push_str(text),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows() -> Vec<Vec<String>> {
        vec![
            vec!["#".into(), "name".into(), "mm".into()],
            vec!["0".into(), "a".into(), "1.5".into()],
            vec!["10".into(), "long name".into(), "12.25".into()],
        ]
    }

    #[test]
    fn aligns_left_and_right() {
        let t = render(&rows(), &[true, false, true], false, |_, _| None);
        assert_eq!(
            t,
            " #  name          mm\n 0  a            1.5\n10  long name  12.25\n"
        );
    }

    #[test]
    fn colour_does_not_move_columns() {
        let plain = render(&rows(), &[false, false, true], false, |_, _| None);
        let coloured = render(&rows(), &[false, false, true], true, |r, _| {
            (r == 0).then_some(Style::Bold)
        });
        assert!(coloured.contains("\x1b[1m"));
        let stripped = coloured.replace("\x1b[1m", "").replace("\x1b[0m", "");
        assert_eq!(stripped, plain);
    }
}
