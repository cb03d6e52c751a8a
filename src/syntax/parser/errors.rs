//! From chumsky's `Rich` errors to our [`Diagnostic`]s with stable codes.
//!
//! Custom errors carry their [`Issue`]. "Expected X, found Y" errors become `E0102`,
//! or a more precise code when the shape is known: a missing `{` after a block header
//! on its line is `E0106`, a missing arc direction `E0108`. Errors at a token the
//! lexer already rejected are dropped, and at most one error is kept per span.

use super::{Error, Issue};
use crate::diag::{codes, Diagnostic};
use crate::span::Span;
use crate::syntax::lexer::{Token, KEYWORDS};
use chumsky::error::{RichPattern, RichReason};

/// Converts parser errors to diagnostics, in source order, one per location.
pub(crate) fn to_diagnostics(errors: Vec<Error<'_>>, text: &str) -> Vec<Diagnostic> {
    let mut out = crate::diag::Kept::default();
    let mut starts = std::collections::HashSet::new();
    for err in errors {
        if let Some(d) = convert(&err, text) {
            if starts.insert(d.span.start) {
                out.push(d);
            }
        }
    }
    let mut out = out.finish();
    out.sort_by_key(|d| (d.span.start, d.span.end));
    out
}

fn convert(err: &Error<'_>, text: &str) -> Option<Diagnostic> {
    let raw: Span = *err.span();
    // Empty spans between tokens can come out reversed; normalise them.
    let span = Span {
        file: raw.file,
        start: raw.start.min(raw.end),
        end: raw.start.max(raw.end),
    };
    match err.reason() {
        RichReason::Custom(issue) => Some(from_issue(issue, span)),
        RichReason::ExpectedFound { expected, found } => {
            let found: Option<&Token> = found.as_deref();
            if matches!(found, Some(Token::Error)) {
                return None;
            }
            // Numbers are shown as written (`1e-3`, not `0.001`).
            let written = text.get(span.range()).unwrap_or("");
            let found_text = match found {
                None => "end of file".to_string(),
                Some(Token::Number(_)) => format!("number `{written}`"),
                Some(t) => t.describe(),
            };
            Some(expected_found(err, expected, found, &found_text, span))
        }
    }
}

fn from_issue(issue: &Issue, span: Span) -> Diagnostic {
    let mut d = Diagnostic::error(issue.code, span, issue.message.clone());
    if !issue.label.is_empty() {
        d = d.with_primary_label(issue.label.clone());
    }
    if let Some(h) = &issue.help {
        d = d.with_help(h.clone());
    }
    d
}

/// The innermost statement the error happened in, by its context label.
fn context(err: &Error<'_>) -> Option<String> {
    err.contexts()
        .filter_map(|(p, _)| match p {
            RichPattern::Label(l) => Some(l.to_string()),
            _ => None,
        })
        .last()
}

fn describe_pattern(p: &RichPattern<'_, Token<'_>>) -> String {
    match p {
        RichPattern::Token(t) => t.describe(),
        RichPattern::Label(l) => l.to_string(),
        RichPattern::Identifier(i) => format!("`{i}`"),
        RichPattern::Any => "any token".into(),
        RichPattern::SomethingElse => "something else".into(),
        RichPattern::EndOfInput => "end of file".into(),
        _ => "something else".into(),
    }
}

/// "a", "a or b", "a, b or c".
fn join_or(items: &[String]) -> String {
    match items {
        [] => "something else".into(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

fn expected_found(
    err: &Error<'_>,
    expected: &[RichPattern<'_, Token<'_>>],
    found: Option<&Token>,
    found_text: &str,
    span: Span,
) -> Diagnostic {
    let at_line_end = matches!(found, None | Some(Token::Newline | Token::Semi));
    let mut names: Vec<String> = expected.iter().map(describe_pattern).collect();
    // Operators and "end of line" are always possible after a complete expression;
    // naming them only adds noise next to the real alternatives.
    if names.len() > 1 {
        names.retain(|n| n != "something else");
    }
    // Tokens that can start an expression say nothing more than "expression".
    if names.iter().any(|n| n == "expression") {
        let starters = ["`-`", "`!`", "`(`", "`[`", "name"];
        names.retain(|n| !starters.contains(&n.as_str()));
    }
    names.sort();
    names.dedup();
    let wants_block = names.iter().any(|n| n == "`{`");
    if wants_block && at_line_end {
        let what = context(err).unwrap_or_else(|| "statement".into());
        return Diagnostic::error(
            codes::MISSING_BLOCK,
            span,
            format!("expected `{{` after the {what} header, found {found_text}"),
        )
        .with_primary_label("expected `{` here")
        .with_help("the `{` that opens a block goes on the same line as its header");
    }
    if names.iter().any(|n| n == "`cw` or `ccw`") {
        return Diagnostic::error(
            codes::UNKNOWN_DIRECTION,
            span,
            format!("expected `cw` or `ccw`, found {found_text}"),
        )
        .with_primary_label("the arc needs a direction")
        .with_help("end the arc with `cw` (clockwise) or `ccw` (counter-clockwise)");
    }
    let is_cmp = matches!(
        found,
        Some(Token::EqEq | Token::NotEq | Token::Lt | Token::Le | Token::Gt | Token::Ge)
    );
    if is_cmp && !names.iter().any(|n| n == "expression") {
        return Diagnostic::error(
            codes::CHAINED_COMPARISON,
            span,
            format!("comparison operators cannot be chained, found a second {found_text}"),
        )
        .with_primary_label("second comparison")
        .with_help("join two comparisons with `&&`: `a < b && b < c`");
    }
    if at_line_end && names.iter().any(|n| n == "`=`") {
        return Diagnostic::error(
            codes::MISSING_EQUALS,
            span,
            format!("expected `=` and a value, found {found_text}"),
        )
        .with_primary_label("expected `=` here")
        .with_help("settings and overrides are written `name=value`");
    }
    // Operators (and an index `[i]`) can follow any complete expression; listing them
    // hides the real alternatives ("expected `with` or end of line").
    let operators = [
        "`.`", "`[`", "`&&`", "`||`", "`+`", "`-`", "`*`", "`/`", "`%`", "`==`", "`!=`", "`<`",
        "`<=`", "`>`", "`>=`",
    ];
    let essential: Vec<String> = names
        .iter()
        .filter(|n| !operators.contains(&n.as_str()))
        .cloned()
        .collect();
    let shown = if essential.is_empty() {
        vec!["operator".to_string()]
    } else {
        essential
    };
    let mut d = Diagnostic::error(
        codes::UNEXPECTED_TOKEN,
        span,
        format!("expected {}, found {found_text}", join_or(&shown)),
    )
    .with_primary_label(format!("unexpected {found_text}"));
    if let Some(ctx) = context(err) {
        d = d.with_note(format!("while parsing a {ctx}"));
    }
    if let Some(t) = found {
        let word = t.to_string();
        if shown.iter().any(|n| n == "name") && KEYWORDS.contains(&word.as_str()) {
            d = d.with_help(format!(
                "`{word}` is a keyword and cannot be a name; choose another, e.g. `{word}_`"
            ));
        }
    }
    d
}
