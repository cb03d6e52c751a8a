//! Expressions (grammar rules `expr`, `atom`): literals, names, points, lists,
//! built-in calls, field access, indexing and the operators, by precedence with chumsky's
//! Pratt parser. A broken `( )` or `[ ]` becomes one `Error` expression.

use super::{ident, Ex, In};
use crate::span::Spanned;
use crate::syntax::ast::{BinOp, Expr, ExprKind, UnOp};
use crate::syntax::lexer::Token;
use chumsky::pratt::{infix, left, none, postfix, prefix};
use chumsky::prelude::*;

/// Binding powers, loosest first (see the precedence table in `docs/language/syntax.md`).
mod power {
    pub const OR: u16 = 1;
    pub const AND: u16 = 2;
    pub const CMP: u16 = 3;
    pub const SUM: u16 = 4;
    pub const PRODUCT: u16 = 5;
    pub const UNARY: u16 = 6;
    pub const FIELD: u16 = 7;
}

/// `expr = or_expr` with the operators of the precedence table.
pub(super) fn expr<'a>() -> impl Parser<'a, In<'a>, Expr, Ex<'a>> + Clone {
    recursive(|expr| {
        let literal = select! {
            Token::Number(n) => ExprKind::Number { value: n.value, unit: n.unit },
            Token::True => ExprKind::Bool(true),
            Token::False => ExprKind::Bool(false),
            Token::Str(s) => ExprKind::Str(s),
            // Already reported by the lexer.
            Token::Error => ExprKind::Error,
        };

        let items = expr
            .clone()
            .separated_by(just(Token::Comma))
            .allow_trailing()
            .collect::<Vec<_>>();

        // A name, or a built-in call when `(` follows.
        let name_or_call = ident()
            .then(
                items
                    .clone()
                    .delimited_by(just(Token::LParen), just(Token::RParen))
                    .or_not(),
            )
            .map(|(func, args)| match args {
                Some(args) => ExprKind::Call { func, args },
                None => ExprKind::Var(func.node),
            });

        // `(e)` groups, `(a, b)` and `(a,)` are tuples.
        let paren = just(Token::LParen)
            .ignore_then(expr.clone())
            .then(just(Token::Comma).ignore_then(items.clone()).or_not())
            .then_ignore(just(Token::RParen))
            .map(|(first, rest): (Expr, Option<Vec<Expr>>)| match rest {
                None => first.node,
                Some(rest) => {
                    let mut all = Vec::with_capacity(rest.len() + 1);
                    all.push(first);
                    all.extend(rest);
                    ExprKind::Tuple(all)
                }
            });

        let list = items
            .delimited_by(just(Token::LBracket), just(Token::RBracket))
            .map(ExprKind::List);

        let atom = choice((name_or_call, literal, paren, list))
            .spanned()
            .labelled("expression")
            .recover_with(via_parser(nested_delimiters(
                Token::LParen,
                Token::RParen,
                [
                    (Token::LBracket, Token::RBracket),
                    (Token::LBrace, Token::RBrace),
                ],
                |span| Spanned::new(ExprKind::Error, span),
            )))
            .recover_with(via_parser(nested_delimiters(
                Token::LBracket,
                Token::RBracket,
                [
                    (Token::LParen, Token::RParen),
                    (Token::LBrace, Token::RBrace),
                ],
                |span| Spanned::new(ExprKind::Error, span),
            )))
            .boxed();

        let fold = |lhs: Expr,
                    op: Spanned<BinOp>,
                    rhs: Expr,
                    e: &mut chumsky::input::MapExtra<'a, '_, In<'a>, Ex<'a>>| {
            Spanned::new(
                ExprKind::Binary {
                    op,
                    lhs: Box::new(lhs),
                    rhs: Box::new(rhs),
                },
                e.span(),
            )
        };
        let unop = |tok: Token<'static>, op: UnOp| just(tok).to(op).spanned();
        let unary = |op: Spanned<UnOp>,
                     operand: Expr,
                     e: &mut chumsky::input::MapExtra<'a, '_, In<'a>, Ex<'a>>| {
            Spanned::new(
                ExprKind::Unary {
                    op,
                    operand: Box::new(operand),
                },
                e.span(),
            )
        };

        let index = expr
            .clone()
            .delimited_by(just(Token::LBracket), just(Token::RBracket));

        atom.pratt((
            postfix(
                power::FIELD,
                index,
                |base: Expr, index: Expr, e: &mut chumsky::input::MapExtra<'a, '_, In<'a>, Ex<'a>>| {
                    Spanned::new(
                        ExprKind::Index {
                            base: Box::new(base),
                            index: Box::new(index),
                        },
                        e.span(),
                    )
                },
            ),
            postfix(
                power::FIELD,
                just(Token::Dot).ignore_then(ident()),
                |base: Expr, field, e: &mut chumsky::input::MapExtra<'a, '_, In<'a>, Ex<'a>>| {
                    Spanned::new(
                        ExprKind::Field {
                            base: Box::new(base),
                            field,
                        },
                        e.span(),
                    )
                },
            ),
            prefix(power::UNARY, unop(Token::Minus, UnOp::Neg), unary),
            prefix(power::UNARY, unop(Token::Bang, UnOp::Not), unary),
            infix(
                left(power::PRODUCT),
                select! { Token::Star => BinOp::Mul, Token::Slash => BinOp::Div, Token::Percent => BinOp::Rem }
                    .spanned(),
                fold,
            ),
            infix(
                left(power::SUM),
                select! { Token::Plus => BinOp::Add, Token::Minus => BinOp::Sub }.spanned(),
                fold,
            ),
            infix(
                none(power::CMP),
                select! {
                    Token::EqEq => BinOp::Eq,
                    Token::NotEq => BinOp::Ne,
                    Token::Lt => BinOp::Lt,
                    Token::Le => BinOp::Le,
                    Token::Gt => BinOp::Gt,
                    Token::Ge => BinOp::Ge,
                }
                .spanned(),
                fold,
            ),
            infix(
                left(power::AND),
                just(Token::AndAnd).to(BinOp::And).spanned(),
                fold,
            ),
            infix(left(power::OR), just(Token::OrOr).to(BinOp::Or).spanned(), fold),
        ))
        .labelled("expression")
        .boxed()
    })
}
