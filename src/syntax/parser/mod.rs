//! Parsing: tokens to the [`crate::syntax::ast`], with chumsky 0.14.
//!
//! The grammar is `grammar/carve.ebnf`; the rule names there match the functions here
//! (`statement`, `block`, `named_args`, `geometry`, `expr`, …). Recovery happens at
//! two levels: a statement that fails to parse is skipped up to the end of its line
//! (brackets and blocks skipped whole) and becomes one `Error` statement, and a broken
//! `( )` or `[ ]` inside an expression becomes one `Error` expression. The token stream
//! is already balanced by [`super::layout`], so recovery never runs past a closing brace
//! and a bad statement inside a block cannot also break the block.

mod errors;
mod expr;
mod geometry;
mod stmt;

pub(crate) use errors::to_diagnostics;

use super::ast::{Block, Ident, NamedArg, Program, Stmt};
use super::lexer::Token;
use crate::diag::Code;
use crate::span::{FileId, Span, Spanned};
use chumsky::input::MappedInput;
use chumsky::prelude::*;
use std::ops::Range;

/// The parser's input: tokens with our spans.
pub(crate) type In<'a> = MappedInput<'a, Token<'a>, Span, &'a [(Token<'a>, Span)]>;
/// The parser's error type; custom errors carry an [`Issue`].
pub(crate) type Error<'a> = Rich<'a, Token<'a>, Span, Issue>;
/// Parser extras: just the error type.
pub(crate) type Ex<'a> = extra::Err<Error<'a>>;

/// A parse error raised by our own checks, with its stable code and help.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Issue {
    /// Stable code.
    pub code: Code,
    /// Headline.
    pub message: String,
    /// Text at the primary span.
    pub label: String,
    /// Known fix.
    pub help: Option<String>,
}

impl Issue {
    /// An issue with a code and message.
    pub fn new(code: Code, message: impl Into<String>) -> Self {
        Issue {
            code,
            message: message.into(),
            label: String::new(),
            help: None,
        }
    }

    /// Sets the primary label.
    pub fn label(mut self, label: impl Into<String>) -> Self {
        self.label = label.into();
        self
    }

    /// Sets the help.
    pub fn help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// The chumsky error for this issue at `span`.
    pub fn at<'a>(self, span: Span) -> Error<'a> {
        Rich::custom(span, self)
    }
}

impl chumsky::span::Span for Span {
    type Context = FileId;
    type Offset = usize;

    fn new(context: FileId, range: Range<usize>) -> Self {
        Span::new(context, range)
    }

    fn context(&self) -> FileId {
        self.file
    }

    fn start(&self) -> usize {
        self.start as usize
    }

    fn end(&self) -> usize {
        self.end as usize
    }
}

impl<T> chumsky::span::WrappingSpan<T> for Span {
    type Spanned = Spanned<T>;

    fn make_wrapped(self, inner: T) -> Spanned<T> {
        Spanned::new(inner, self)
    }

    fn inner_of(spanned: &Spanned<T>) -> &T {
        &spanned.node
    }

    fn span_of(spanned: &Spanned<T>) -> &Span {
        &spanned.span
    }
}

/// Parses a balanced token stream into a program. Never fails: broken statements
/// become `Error` nodes and their errors are returned beside the program.
pub(crate) fn parse_tokens<'a>(
    tokens: &'a [(Token<'a>, Span)],
    eof: Span,
) -> (Program, Vec<Error<'a>>) {
    let input = tokens.split_token_span(eof);
    let whole = Span {
        file: eof.file,
        start: 0,
        end: eof.end,
    };
    let (items, errors) = program().parse(input).into_output_errors();
    let program = Program {
        items: items.unwrap_or_else(|| vec![Spanned::new(super::ast::StmtKind::Error, whole)]),
        span: whole,
    };
    (program, errors)
}

/// `program = separators { line separators } EOF`
fn program<'a>() -> impl Parser<'a, In<'a>, Vec<Stmt>, Ex<'a>> {
    let stmt = stmt::statement();
    body(stmt).then_ignore(end())
}

/// The statements of a file or a block: `separators { line separators }`.
fn body<'a>(
    stmt: impl Parser<'a, In<'a>, Stmt, Ex<'a>> + Clone + 'a,
) -> impl Parser<'a, In<'a>, Vec<Stmt>, Ex<'a>> + Clone {
    separators().ignore_then(line(stmt).then_ignore(separators()).repeated().collect())
}

/// `separators = { NEWLINE | ";" }`
fn separators<'a>() -> impl Parser<'a, In<'a>, (), Ex<'a>> + Clone {
    one_of([Token::Newline, Token::Semi]).repeated()
}

/// The end of a statement: a newline or `;`, or (not consumed) a `}` or the end of input.
fn terminator<'a>() -> impl Parser<'a, In<'a>, (), Ex<'a>> + Clone {
    one_of([Token::Newline, Token::Semi])
        .ignored()
        .or(just(Token::RBrace).ignored().rewind())
        .or(end())
        .labelled("end of line")
}

/// `line = statement terminator`, recovering a broken statement by skipping to the
/// end of its line.
fn line<'a>(
    stmt: impl Parser<'a, In<'a>, Stmt, Ex<'a>> + Clone + 'a,
) -> impl Parser<'a, In<'a>, Stmt, Ex<'a>> + Clone {
    stmt.then_ignore(terminator())
        .recover_with(via_parser(
            skip_line()
                .to(super::ast::StmtKind::Error)
                .spanned()
                .then_ignore(terminator()),
        ))
        .boxed()
}

/// Skips the rest of a line: any tokens but newline, `;` and `}`, with bracketed and
/// braced groups skipped whole (so a broken header skips its block too).
fn skip_line<'a>() -> impl Parser<'a, In<'a>, (), Ex<'a>> + Clone {
    skip_except(&[])
}

/// Skips at least one token, stopping before a line end, a closer or any of `stop`;
/// bracketed and braced groups are skipped whole.
fn skip_except<'a>(stop: &[Token<'static>]) -> impl Parser<'a, In<'a>, (), Ex<'a>> + Clone {
    let group = recursive(|group| {
        let inner = group
            .clone()
            .or(none_of([
                Token::LParen,
                Token::RParen,
                Token::LBracket,
                Token::RBracket,
                Token::LBrace,
                Token::RBrace,
            ])
            .ignored())
            .repeated();
        choice((
            inner
                .clone()
                .delimited_by(just(Token::LParen), just(Token::RParen)),
            inner
                .clone()
                .delimited_by(just(Token::LBracket), just(Token::RBracket)),
            inner.delimited_by(just(Token::LBrace), just(Token::RBrace)),
        ))
    });
    let mut stops: Vec<Token<'a>> = vec![
        Token::Newline,
        Token::Semi,
        Token::RBrace,
        Token::RParen,
        Token::RBracket,
    ];
    stops.extend(stop.iter().cloned());
    group.or(none_of(stops).ignored()).repeated().at_least(1)
}

/// `block = "{" body "}"`
fn block<'a>(
    stmt: impl Parser<'a, In<'a>, Stmt, Ex<'a>> + Clone + 'a,
) -> impl Parser<'a, In<'a>, Block, Ex<'a>> + Clone {
    body(stmt)
        .delimited_by(just(Token::LBrace), just(Token::RBrace))
        .map_with(|stmts, e| Block {
            stmts,
            span: e.span(),
        })
        .labelled("`{`")
}

/// An identifier (soft keywords included).
fn ident<'a>() -> impl Parser<'a, In<'a>, Ident, Ex<'a>> + Clone {
    select! { Token::Ident(s) => s.to_string() }
        .spanned()
        .labelled("name")
}

/// A soft keyword: an identifier spelt `word`.
fn kw<'a>(word: &'static str) -> impl Parser<'a, In<'a>, (), Ex<'a>> + Clone {
    just(Token::Ident(word)).ignored()
}

/// `named_args = [ named_arg { [","] named_arg } ]`, at least `min` of them.
fn named_args<'a>(
    expr: impl Parser<'a, In<'a>, super::ast::Expr, Ex<'a>> + Clone + 'a,
    min: usize,
) -> impl Parser<'a, In<'a>, Vec<NamedArg>, Ex<'a>> + Clone {
    named_arg(expr)
        .separated_by(just(Token::Comma).or_not())
        .at_least(min)
        .collect()
}

/// `named_arg = name "=" expr`; a missing `=` is reported (E0105) and the value is
/// still parsed, so the rest of the line is checked too.
fn named_arg<'a>(
    expr: impl Parser<'a, In<'a>, super::ast::Expr, Ex<'a>> + Clone + 'a,
) -> impl Parser<'a, In<'a>, NamedArg, Ex<'a>> + Clone {
    ident()
        .then(just(Token::Assign).or_not())
        .validate(|(name, equals), _, emitter| {
            if equals.is_none() {
                emitter.emit(
                    Issue::new(
                        crate::diag::codes::MISSING_EQUALS,
                        format!("expected `=` after `{}`", name.node),
                    )
                    .label("expected `=` after this name")
                    .help(format!(
                        "settings and overrides are written `name=value`: `{}=...`",
                        name.node
                    ))
                    .at(name.span),
                );
            }
            name
        })
        .then(expr)
        .map(|(name, value)| NamedArg { name, value })
}
