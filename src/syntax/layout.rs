//! The pass between lexer and parser: newlines, delimiters, doc comments.
//!
//! - Invalid text becomes one [`Token::Error`] each and one `E0101` diagnostic; the
//!   parser accepts error tokens quietly so that a typo is reported once.
//! - Newlines inside `( )` and `[ ]` are dropped (long point lists span lines); runs of
//!   newlines collapse to one.
//! - Delimiters are balanced here, so the parser always sees a well-nested stream: an
//!   unclosed `(` or `[` is closed before the next line that starts a statement (or
//!   before a `{`, `}` or the end of the file), an unclosed `{` at the end of the file;
//!   each gets one `E0103` with a label at the opening delimiter. A closer that matches
//!   nothing is `E0104` and becomes an error token.
//! - `///` lines directly before a `pattern` are merged into one doc token; others are
//!   dropped like ordinary comments.

use super::lexer::{LexError, Token};
use crate::diag::{codes, Diagnostic, Kept};
use crate::span::{FileId, Span};
use crate::units::Unit;

/// Tokens ready for the parser, and the diagnostics found on the way.
pub struct Tokens<'s> {
    /// The token stream, balanced, with spans.
    pub tokens: Vec<(Token<'s>, Span)>,
    /// Lexing and delimiter errors.
    pub diagnostics: Vec<Diagnostic>,
}

/// Lexes `text` and prepares the stream for the parser.
pub fn tokenize(file: FileId, text: &str) -> Tokens<'_> {
    let mut diagnostics = Kept::default();
    // About one token per four bytes in real programs; sizing up front avoids the
    // repeated reallocation (and page faults) of a growing vector.
    let mut raw = Vec::with_capacity(text.len() / 4 + 16);
    for (tok, range) in super::lexer::lexer(text).spanned() {
        let span = Span::new(file, range.clone());
        match tok {
            Ok(Token::BlockComment) => {}
            Ok(Token::Ident(name)) if name.len() > super::limits::MAX_NAME_LEN => {
                diagnostics.push(super::limits::name_too_long(span));
                raw.push((Token::Error, span));
            }
            Ok(t) => raw.push((t, span)),
            // `name: value` for `name=value`: one message, read as `=`.
            Err(LexError::Unexpected)
                if &text[range.clone()] == ":"
                    && matches!(raw.last(), Some((Token::Ident(_), _))) =>
            {
                let name = match raw.last() {
                    Some((Token::Ident(n), _)) => n.to_string(),
                    _ => unreachable!("matched above"),
                };
                diagnostics.push(colon_for_equals(&name, span));
                raw.push((Token::Assign, span));
            }
            Err(e) => {
                diagnostics.push(lex_error(e, span, &text[range]));
                raw.push((Token::Error, span));
            }
        }
    }
    join_spaced_units(&mut raw, text, &mut diagnostics);
    let eof = Span::new(file, text.len()..text.len());
    let mut pass = Pass {
        out: Vec::with_capacity(raw.len()),
        stack: Vec::new(),
        diagnostics,
        eof,
        text,
        misfit: None,
    };
    pass.run(raw);
    Tokens {
        tokens: pass.out,
        diagnostics: pass.diagnostics.finish(),
    }
}

/// E0105 for `name:` where `name=` was meant.
fn colon_for_equals(name: &str, span: Span) -> Diagnostic {
    Diagnostic::error(
        codes::MISSING_EQUALS,
        span,
        "expected `=`, found `:`".to_string(),
    )
    .with_primary_label("settings and overrides take `=`")
    .with_help(format!("write `{name}=` followed by the value"))
}

/// A number, blanks and a unit name (`40 mm`): one E0101 that names the unit, and the
/// two read as the one number `40mm` (the parser would say "expected `)`"). Not before
/// `=` (a named argument `m=...` after a number).
fn join_spaced_units<'s>(raw: &mut Vec<(Token<'s>, Span)>, text: &str, diagnostics: &mut Kept) {
    let mut joined = false;
    for i in 0..raw.len().saturating_sub(1) {
        let unit = match (&raw[i].0, &raw[i + 1].0) {
            (Token::Number(n), Token::Ident(w)) if n.unit.is_none() => Unit::parse(w),
            _ => None,
        };
        let Some(u) = unit else { continue };
        let (num, word) = (raw[i].1, raw[i + 1].1);
        let gap = &text[num.end as usize..word.start as usize];
        let named = matches!(raw.get(i + 2), Some((Token::Assign, _)));
        if named || gap.is_empty() || !gap.chars().all(|c| c == ' ' || c == '\t') {
            continue;
        }
        let number = &text[num.range()];
        diagnostics.push(
            Diagnostic::error(
                codes::INVALID_TOKEN,
                num.to(word),
                format!("a space between the number `{number}` and its unit `{u}`"),
            )
            .with_primary_label("a unit is written right after its number")
            .with_help(format!("write `{number}{u}`")),
        );
        if let Token::Number(n) = &mut raw[i].0 {
            n.unit = Some(u);
        }
        raw[i].1 = num.to(word);
        // The unit's token is dropped below (a comment token never reaches the parser).
        raw[i + 1].0 = Token::BlockComment;
        joined = true;
    }
    if joined {
        raw.retain(|(t, _)| *t != Token::BlockComment);
    }
}

/// The valid unit suffixes, for help texts.
pub fn unit_list() -> String {
    let names: Vec<String> = Unit::ALL.iter().map(|(_, s)| format!("`{s}`")).collect();
    names.join(", ")
}

fn lex_error(e: LexError, span: Span, text: &str) -> Diagnostic {
    let code = codes::INVALID_TOKEN;
    match e {
        LexError::BadSuffix(suffix) => {
            let mut d = Diagnostic::error(code, span, format!("unknown unit `{suffix}`"))
                .with_primary_label("not a unit")
                .with_help(format!("units are {}", unit_list()));
            if let Some((before, _)) = suffix.split_once('/') {
                if Unit::parse(before).is_some() {
                    d = d.with_note("to divide, put spaces around `/`: `12mm / x`");
                }
            } else if let Some(u) =
                crate::diag::did_you_mean(&suffix, Unit::ALL.iter().map(|(_, s)| *s))
            {
                d = d.with_help(format!("did you mean `{u}`? units are {}", unit_list()));
            }
            d
        }
        LexError::UnterminatedString => Diagnostic::error(code, span, "unterminated string")
            .with_primary_label("this string is never closed")
            .with_help("add the closing `\"` on the same line"),
        LexError::BadEscape(c) => Diagnostic::error(code, span, format!("unknown escape `\\{c}`"))
            .with_help("strings know `\\\"`, `\\\\`, `\\n` and `\\t`"),
        LexError::UnterminatedComment => {
            Diagnostic::error(code, span, "unterminated block comment")
                .with_primary_label("this comment is never closed")
                .with_help("close it with `*/`")
        }
        LexError::Unexpected => {
            let c = text.chars().next().unwrap_or('?');
            let d = Diagnostic::error(code, span, format!("unexpected character `{c}`"));
            match c {
                '&' => d.with_help("the logical and is `&&`"),
                '|' => d.with_help("the logical or is `||`"),
                '°' => d.with_help("write degrees as a suffix: `90deg`"),
                '"' => d.with_help("add the closing `\"`"),
                _ => d,
            }
        }
    }
}

struct Pass<'s> {
    out: Vec<(Token<'s>, Span)>,
    /// Open delimiters: the token and its span.
    stack: Vec<(Token<'s>, Span)>,
    diagnostics: Kept,
    eof: Span,
    /// The source, for the indentation of lines.
    text: &'s str,
    /// The first `}` that closed a `{` of a deeper-indented line, with that `{`: where
    /// a `}` is likely missing when one is left open at the end.
    misfit: Option<(Span, Span)>,
}

/// The indentation (leading blanks) of the line holding byte `at`, and whether only
/// blanks come before `at` on it.
fn indent_at(text: &str, at: usize) -> (usize, bool) {
    let start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let line = &text[start..at];
    let blanks = line.len() - line.trim_start_matches([' ', '\t']).len();
    (blanks, blanks == line.len())
}

/// Hard keywords that can only start a statement: seeing one at the start of a line
/// inside `( )` means the bracket was never closed.
fn starts_statement(t: &Token) -> bool {
    matches!(
        t,
        Token::Units
            | Token::Skills
            | Token::Robot
            | Token::Workpiece
            | Token::Travel
            | Token::Home
            | Token::Limits
            | Token::Tool
            | Token::Set
            | Token::Use
            | Token::Let
            | Token::For
            | Token::If
            | Token::Pattern
            | Token::Cut
            | Token::Translate
            | Token::Rotate
            | Token::Mirror
            | Token::Scale
            | Token::RBrace
            | Token::LBrace
    )
}

fn closer_of(t: &Token) -> Token<'static> {
    match t {
        Token::LParen => Token::RParen,
        Token::LBracket => Token::RBracket,
        _ => Token::RBrace,
    }
}

impl<'s> Pass<'s> {
    fn in_parens(&self) -> bool {
        matches!(
            self.stack.last(),
            Some((Token::LParen | Token::LBracket, _))
        )
    }

    /// End of the last emitted token: where a missing closer belongs.
    fn here(&self) -> Span {
        match self.out.last() {
            Some((_, s)) => Span {
                file: s.file,
                start: s.end,
                end: s.end,
            },
            None => self.eof,
        }
    }

    /// Closes every open `(`/`[` down to the innermost `{`, reporting each.
    fn close_parens(&mut self) {
        while self.in_parens() {
            let (open, open_span) = self.stack.pop().expect("in_parens implies an entry");
            self.close_one(open, open_span);
        }
    }

    /// Reports an unclosed `(`/`[` and inserts its closer where it was expected.
    fn close_one(&mut self, open: Token<'s>, open_span: Span) {
        let at = self.here();
        let closer = closer_of(&open);
        self.diagnostics.push(
            Diagnostic::error(
                codes::UNCLOSED_DELIMITER,
                at,
                format!("unclosed delimiter `{open}`"),
            )
            .with_primary_label(format!("expected `{closer}` here"))
            .with_label(open_span, "unclosed delimiter"),
        );
        self.out.push((closer, at));
    }

    fn push_newline(&mut self, span: Span) {
        if !matches!(self.out.last(), Some((Token::Newline, _)) | None) {
            self.out.push((Token::Newline, span));
        }
    }

    fn run(&mut self, raw: Vec<(Token<'s>, Span)>) {
        let mut i = 0;
        // The index of the first token after the current run of newlines and doc lines,
        // found once per run (a rescan at every newline of a long run is quadratic).
        let mut after_run = 0;
        // The end of a run of doc lines known not to stand before a pattern.
        let mut plain_docs_until = 0;
        while i < raw.len() {
            let (tok, span) = &raw[i];
            let span = *span;
            match tok {
                Token::Newline => {
                    if self.in_parens() {
                        if after_run <= i {
                            after_run = (i + 1..raw.len())
                                .find(|&k| !matches!(raw[k].0, Token::Newline | Token::Doc(_)))
                                .unwrap_or(raw.len());
                        }
                        match raw.get(after_run) {
                            Some((t, _)) if starts_statement(t) => {
                                self.close_parens();
                                self.push_newline(span);
                            }
                            None => {
                                self.close_parens();
                                self.push_newline(span);
                            }
                            _ => {}
                        }
                    } else {
                        self.push_newline(span);
                    }
                }
                Token::Doc(_) if i >= plain_docs_until => {
                    // A run of doc lines, then the next real token.
                    let mut j = i;
                    while j < raw.len() && matches!(raw[j].0, Token::Doc(_) | Token::Newline) {
                        j += 1;
                    }
                    if !self.in_parens() && matches!(raw.get(j), Some((Token::Pattern, _))) {
                        let lines: Vec<&str> = raw[i..j]
                            .iter()
                            .filter_map(|(t, _)| match t {
                                Token::Doc(d) => Some(d.as_str()),
                                _ => None,
                            })
                            .collect();
                        self.out
                            .push((Token::Doc(lines.join("\n")), span.to(raw[j - 1].1)));
                        i = j;
                        continue;
                    }
                    // Not before a pattern: ordinary comments (their newlines stay), the
                    // whole run (scanned once).
                    plain_docs_until = j;
                }
                Token::Doc(_) => {}
                Token::LParen | Token::LBracket => {
                    self.stack.push((tok.clone(), span));
                    self.out.push((tok.clone(), span));
                }
                Token::LBrace => {
                    self.close_parens();
                    self.stack.push((Token::LBrace, span));
                    self.out.push((Token::LBrace, span));
                }
                Token::RBrace => {
                    self.close_parens();
                    if let Some((_, open)) = self.stack.pop() {
                        let (close_indent, first) = indent_at(self.text, span.start as usize);
                        let (open_indent, _) = indent_at(self.text, open.start as usize);
                        if first && close_indent < open_indent && self.misfit.is_none() {
                            self.misfit = Some((span, open));
                        }
                        self.out.push((Token::RBrace, span));
                    } else {
                        self.stray(span, tok);
                    }
                }
                Token::RParen | Token::RBracket => self.close(tok.clone(), span),
                _ => self.out.push((tok.clone(), span)),
            }
            i += 1;
        }
        self.close_parens();
        while let Some((open, open_span)) = self.stack.pop() {
            let at = self.eof;
            let mut d = Diagnostic::error(
                codes::UNCLOSED_DELIMITER,
                at,
                format!("unclosed delimiter `{open}`"),
            )
            .with_primary_label("expected `}` before the end of the file")
            .with_label(open_span, "unclosed delimiter");
            d = match self.misfit.take() {
                // The indentation says which block lost its `}`.
                Some((close, inner)) => {
                    let line = |s: Span| 1 + self.text[..s.start as usize].matches('\n').count();
                    d.with_label(inner, "by the indentation, this `{` lost its `}`")
                        .with_label(
                            close,
                            format!(
                                "this `}}` closes the `{{` of line {}, though it is indented less",
                                line(inner)
                            ),
                        )
                        .with_help(format!(
                            "add a `}}` before line {} to close the `{{` of line {}",
                            line(close),
                            line(inner)
                        ))
                }
                None => d,
            };
            self.diagnostics.push(d);
            self.out.push((Token::RBrace, at));
            self.close_parens();
        }
    }

    /// A `)` or `]`.
    fn close(&mut self, tok: Token<'s>, span: Span) {
        let opener = if tok == Token::RParen {
            Token::LParen
        } else {
            Token::LBracket
        };
        // Search the open brackets down to the innermost `{`.
        let depth = self
            .stack
            .iter()
            .rev()
            .take_while(|(t, _)| *t != Token::LBrace)
            .position(|(t, _)| *t == opener);
        match depth {
            Some(0) => {
                self.stack.pop();
                self.out.push((tok, span));
            }
            Some(_) => {
                // Inner brackets were left open: close them first.
                while self.stack.last().map(|(t, _)| t) != Some(&opener) {
                    let (open, open_span) = self.stack.pop().expect("the opener is below");
                    self.close_one(open, open_span);
                }
                self.stack.pop();
                self.out.push((tok, span));
            }
            None if self.in_parens() => {
                let (open, open_span) = self.stack.pop().expect("in_parens");
                let want = closer_of(&open);
                self.diagnostics.push(
                    Diagnostic::error(
                        codes::MISMATCHED_DELIMITER,
                        span,
                        format!("mismatched closing delimiter, expected `{want}`, found `{tok}`"),
                    )
                    .with_primary_label(format!("expected `{want}`"))
                    .with_label(open_span, format!("this `{open}` is closed here")),
                );
                self.out.push((want, span));
            }
            None => self.stray(span, &tok),
        }
    }

    fn stray(&mut self, span: Span, tok: &Token) {
        self.diagnostics.push(
            Diagnostic::error(
                codes::MISMATCHED_DELIMITER,
                span,
                format!("unexpected closing delimiter `{tok}`"),
            )
            .with_primary_label("nothing to close here"),
        );
        self.out.push((Token::Error, span));
    }
}
