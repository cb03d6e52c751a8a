//! Statements: header settings, `use`, `let`, `for`, `if`, `pattern`, calls,
//! transforms, `cut` and plain blocks (grammar rule `statement`).

use super::expr::expr;
use super::geometry::cut;
use super::{block, ident, kw, named_args, skip_line, Ex, In, Issue};
use crate::diag::{codes, did_you_mean};
use crate::span::{Span, Spanned};
use crate::syntax::ast::{
    Block, CallArg, Expr, NamedArg, Param, Section, SkillsSource, Stmt, StmtKind, Transform,
    UseItems,
};
use crate::syntax::lexer::{Token, KEYWORDS};
use crate::units::Unit;
use chumsky::prelude::*;

/// Hard keywords that start statements, for "did you mean" on unknown statements.
const STATEMENT_WORDS: &[&str] = &[
    "units",
    "skills",
    "robot",
    "workpiece",
    "travel",
    "home",
    "limits",
    "tool",
    "set",
    "use",
    "let",
    "for",
    "if",
    "pattern",
    "cut",
    "translate",
    "rotate",
    "mirror",
    "scale",
];

/// `statement = units | skills | settings | use | let | for | if | pattern | transform
///            | cut | call | block`
pub(super) fn statement<'a>() -> impl Parser<'a, In<'a>, Stmt, Ex<'a>> + Clone {
    recursive(|stmt| {
        let expr = expr();
        let block = block(stmt.clone()).boxed();

        let string = select! { Token::Str(s) => s }.spanned().labelled("string");

        // units mm
        let units = just(Token::Units)
            .ignore_then(
                select! { Token::Ident(s) => s.to_string(), Token::In => "in".to_string() }
                    .spanned()
                    .labelled("length unit"),
            )
            .validate(
                |word: Spanned<String>, _, emitter| match Unit::parse(&word.node) {
                    Some(u) if u.is_length() => StmtKind::Units(Spanned::new(u, word.span)),
                    _ => {
                        emitter.emit(
                            Issue::new(
                                codes::BAD_UNITS,
                                format!("expected a length unit, found `{}`", word.node),
                            )
                            .label("not a length unit")
                            .help("`units` takes `mm`, `cm`, `m` or `in`")
                            .at(word.span),
                        );
                        StmtKind::Error
                    }
                },
            );

        // skills default | skills "file.json"
        let skills = just(Token::Skills).ignore_then(
            kw("default")
                .to(SkillsSource::Default)
                .or(string.map(SkillsSource::File))
                .labelled("`default` or a file name")
                .map(StmtKind::Skills),
        );

        // robot/workpiece/travel/home/limits/tool/set name=value ...
        let section = select! {
            Token::Robot => Section::Robot,
            Token::Workpiece => Section::Workpiece,
            Token::Travel => Section::Travel,
            Token::Home => Section::Home,
            Token::Limits => Section::Limits,
            Token::Tool => Section::Tool,
            Token::Set => Section::Set,
        }
        .spanned();
        let settings = section
            .then(named_args(expr.clone(), 0))
            .map(|(section, args)| StmtKind::Settings { section, args });

        // use a, b from "path" | use "path"
        let names = ident()
            .separated_by(just(Token::Comma))
            .at_least(1)
            .collect::<Vec<_>>()
            .then_ignore(kw("from"));
        let use_ = just(Token::Use)
            .ignore_then(names.or_not())
            .then(string)
            .map(|(names, path)| StmtKind::Use {
                items: names.map_or(UseItems::All, UseItems::Names),
                path,
            });

        // let name = value
        let let_ = just(Token::Let)
            .ignore_then(ident())
            .then_ignore(just(Token::Assign))
            .then(expr.clone())
            .map(|(name, value)| StmtKind::Let { name, value })
            .labelled("`let` binding")
            .as_context();

        // for i in a..b [step s] { ... } | for p in list { ... }
        let range_op = just(Token::DotDot)
            .to(false)
            .or(just(Token::DotDotEq).to(true))
            .labelled("`..` or `..=`");
        let range_rest = range_op
            .then(expr.clone())
            .then(kw("step").ignore_then(expr.clone()).or_not());
        let for_ = just(Token::For)
            .ignore_then(ident())
            .then_ignore(just(Token::In))
            .then(expr.clone())
            .then(range_rest.or_not())
            .then(block.clone())
            .map(|(((var, start), range), body)| match range {
                Some(((inclusive, end), step)) => StmtKind::For {
                    var,
                    start,
                    end,
                    inclusive,
                    step,
                    body,
                },
                None => StmtKind::ForEach {
                    var,
                    list: start,
                    body,
                },
            })
            .labelled("`for` loop")
            .as_context();

        // if c { ... } else if c { ... } else { ... }
        let if_ = recursive(|if_| {
            let else_branch = just(Token::Newline)
                .repeated()
                .ignore_then(just(Token::Else))
                .ignore_then(
                    block.clone().or(if_
                        .map_with(|kind, e| {
                            let span: Span = e.span();
                            Block {
                                stmts: vec![Spanned::new(kind, span)],
                                span,
                            }
                        })
                        .boxed()),
                );
            just(Token::If)
                .ignore_then(expr.clone())
                .then(block.clone())
                .then(else_branch.or_not())
                .map(|((cond, then), otherwise)| StmtKind::If {
                    cond,
                    then,
                    otherwise,
                })
        })
        .labelled("`if`")
        .as_context();

        // /// docs
        // pattern name(p1, p2=default) { ... }
        let param = ident()
            .then(just(Token::Assign).ignore_then(expr.clone()).or_not())
            .map(|(name, default)| Param { name, default });
        let params = param
            .separated_by(just(Token::Comma))
            .allow_trailing()
            .collect::<Vec<_>>()
            .delimited_by(just(Token::LParen), just(Token::RParen))
            .labelled("parameter list");
        let pattern = select! { Token::Doc(d) => d }
            .or_not()
            .then_ignore(just(Token::Pattern))
            .then(ident())
            .then(params)
            .then(block.clone())
            .map(|(((doc, name), params), body)| StmtKind::Pattern {
                doc,
                name,
                params,
                body,
            })
            .labelled("`pattern` definition")
            .as_context();

        // name(args)
        let call = ident()
            .then(call_args(expr.clone()).spanned())
            .map(|(name, args)| StmtKind::Call {
                name,
                args: args.node,
                args_span: args.span,
            });

        // translate/rotate/mirror/scale ... { ... }
        let about = kw("about").ignore_then(expr.clone()).or_not();
        let transform = choice((
            just(Token::Translate)
                .ignore_then(expr.clone())
                .map(Transform::Translate),
            just(Token::Rotate)
                .ignore_then(expr.clone())
                .then(about.clone())
                .map(|(angle, about)| Transform::Rotate { angle, about }),
            just(Token::Mirror)
                .ignore_then(expr.clone())
                .then(about.clone())
                .map(|(angle, about)| Transform::Mirror { angle, about }),
            just(Token::Scale)
                .ignore_then(expr.clone())
                .then(about)
                .map(|(factor, about)| Transform::Scale { factor, about }),
        ))
        .spanned()
        .then(block.clone())
        .map(|(transform, body)| StmtKind::Transform { transform, body })
        .labelled("transform")
        .as_context();

        let cut = cut(expr.clone());

        // Most frequent statements first: every alternative tried before the one that
        // matches costs an error record.
        choice((
            cut,
            unknown_block_statement(),
            call,
            let_,
            for_,
            if_,
            transform,
            pattern,
            block.map(StmtKind::Block),
            settings,
            units,
            skills,
            use_,
            stray_else(),
            unknown_statement(),
        ))
        .spanned()
        .labelled("statement")
        .boxed()
    })
}

/// `call_args = "(" [ call_arg { "," call_arg } [","] ] ")"`; positional arguments
/// must come first (E0112).
fn call_args<'a>(
    expr: impl Parser<'a, In<'a>, Expr, Ex<'a>> + Clone + 'a,
) -> impl Parser<'a, In<'a>, Vec<CallArg>, Ex<'a>> + Clone {
    let named = ident()
        .then_ignore(just(Token::Assign))
        .then(expr.clone())
        .map(|(name, value)| CallArg::Named(NamedArg { name, value }));
    let arg = named.or(expr.map(CallArg::Positional));
    arg.separated_by(just(Token::Comma))
        .allow_trailing()
        .collect::<Vec<_>>()
        .delimited_by(just(Token::LParen), just(Token::RParen))
        .validate(|args, _, emitter| {
            let mut seen_named = false;
            for a in &args {
                match a {
                    CallArg::Named(_) => seen_named = true,
                    CallArg::Positional(e) if seen_named => {
                        emitter.emit(
                            Issue::new(
                                codes::POSITIONAL_AFTER_NAMED,
                                "positional argument after a named argument",
                            )
                            .label("this argument has no name")
                            .help("put positional arguments first, or name this one: `name=value`")
                            .at(e.span),
                        );
                        break;
                    }
                    CallArg::Positional(_) => {}
                }
            }
            args
        })
        .labelled("argument list")
}

/// `else` at the start of a statement: no `if` before it (E0107).
fn stray_else<'a>() -> impl Parser<'a, In<'a>, StmtKind, Ex<'a>> + Clone {
    just(Token::Else)
        .map_with(|_, e| e.span())
        .then_ignore(skip_line().or_not())
        .validate(|span: Span, _, emitter| {
            emitter.emit(
                Issue::new(codes::ELSE_WITHOUT_IF, "`else` without `if`")
                    .label("no `if` before this `else`")
                    .help("`else` follows the `}` of an `if` block: `if c { ... } else { ... }`")
                    .at(span),
            );
            StmtKind::Error
        })
}

/// A line that starts with a name and opens a `{` block: no statement that starts with a
/// name takes a block, so it is a misspelt keyword (`transalte (10, 0) {`, `fro i in
/// 0..3 {`), not a pattern call (E0111). The block is skipped whole.
fn unknown_block_statement<'a>() -> impl Parser<'a, In<'a>, StmtKind, Ex<'a>> + Clone {
    ident()
        .then_ignore(
            none_of([Token::Newline, Token::Semi, Token::LBrace, Token::RBrace]).repeated(),
        )
        .then_ignore(just(Token::LBrace).rewind())
        .then_ignore(skip_line())
        .validate(|name, _, emitter| {
            let word = name.node.as_str();
            let issue = Issue::new(
                codes::UNKNOWN_STATEMENT,
                format!("unknown statement `{word}`"),
            );
            let issue = match did_you_mean(word, STATEMENT_WORDS.iter().copied()) {
                Some(k) => issue
                    .label("not a statement")
                    .help(format!("did you mean `{k}`?")),
                None => issue
                    .label("not a keyword that opens a block")
                    .help(format!(
                        "blocks follow `for`, `if`, `pattern` and the transforms; a pattern \
                         call takes no block: `{word}(...)`"
                    )),
            };
            emitter.emit(issue.at(name.span));
            StmtKind::Error
        })
}

/// A line that starts with a name not followed by `(`: a misspelt keyword or a
/// forgotten `let` (E0111).
fn unknown_statement<'a>() -> impl Parser<'a, In<'a>, StmtKind, Ex<'a>> + Clone {
    ident()
        .then_ignore(just(Token::LParen).not())
        .then(just(Token::Assign).or_not())
        .then_ignore(skip_line().or_not())
        .validate(|(name, assign), _, emitter| {
            let word = name.node.as_str();
            let mut issue = Issue::new(
                codes::UNKNOWN_STATEMENT,
                format!("unknown statement `{word}`"),
            );
            issue = if let Some(k) = did_you_mean(word, STATEMENT_WORDS.iter().copied()) {
                issue
                    .label("not a statement")
                    .help(format!("did you mean `{k}`?"))
            } else if assign.is_some() {
                issue
                    .label("a name cannot start a statement")
                    .help(format!("to bind a name write `let {word} = ...`"))
            } else {
                issue
                    .label("expected a keyword or a pattern call")
                    .help(format!(
                        "a statement that starts with a name calls a pattern: `{word}(...)`"
                    ))
            };
            debug_assert!(!KEYWORDS.contains(&word));
            emitter.emit(issue.at(name.span));
            StmtKind::Error
        })
}
