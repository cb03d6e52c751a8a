//! Semantic tokens (full document): the lexer's tokens, coloured by what names mean.
//!
//! Every token comes from the lexer (so half-typed code is coloured as far as it lexes);
//! names are classified by the [`super::index`] (a parameter, a variable, a pattern, a
//! setting); comments, which the lexer skips, are found in the gaps between tokens.
//!
//! The legend ([`TOKEN_TYPES`], [`TOKEN_MODIFIERS`]), by index:
//!
//! | type | for |
//! |---|---|
//! | `keyword` | hard keywords, soft keywords where the grammar takes them, `true`/`false`, the unit after `units` |
//! | `number` | numbers with their unit suffix (`12mm` is one token) |
//! | `string` | strings |
//! | `comment` | `//` and `/* */` comments, and `///` doc comments (modifier `documentation`) |
//! | `function` | patterns (modifier `declaration` at the definition, `defaultLibrary` from `std/`) and built-in functions (`defaultLibrary`) |
//! | `parameter` | pattern parameters and `name=` arguments of a call |
//! | `variable` | `let` bindings and loop variables (`declaration` where bound); `pi` (`readonly defaultLibrary`) |
//! | `property` | header settings, overrides, `.x`/`.y`/`.z` |
//! | `operator` | `+ - * / % ! && \|\| == != < <= > >= = .. ..=` |
//! | `enumMember` | skill names after `skill=` |

use super::index::{DefKind, Occurrence, Role};
use super::Doc;
use crate::syntax::lexer::{raw_tokens, Token, SOFT_KEYWORDS};
use lsp_types::{Position, SemanticToken, SemanticTokenModifier, SemanticTokenType};
use std::collections::HashMap;
use std::ops::Range;

/// The token types of the legend, in index order.
pub const TOKEN_TYPES: &[SemanticTokenType] = &[
    SemanticTokenType::KEYWORD,
    SemanticTokenType::NUMBER,
    SemanticTokenType::STRING,
    SemanticTokenType::COMMENT,
    SemanticTokenType::FUNCTION,
    SemanticTokenType::PARAMETER,
    SemanticTokenType::VARIABLE,
    SemanticTokenType::PROPERTY,
    SemanticTokenType::OPERATOR,
    SemanticTokenType::ENUM_MEMBER,
];

/// The token modifiers of the legend, in bit order.
pub const TOKEN_MODIFIERS: &[SemanticTokenModifier] = &[
    SemanticTokenModifier::DECLARATION,
    SemanticTokenModifier::DOCUMENTATION,
    SemanticTokenModifier::DEFAULT_LIBRARY,
    SemanticTokenModifier::READONLY,
];

/// A token type, as its index in [`TOKEN_TYPES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum Kind {
    /// `keyword`
    Keyword = 0,
    /// `number`
    Number,
    /// `string`
    String,
    /// `comment`
    Comment,
    /// `function`
    Function,
    /// `parameter`
    Parameter,
    /// `variable`
    Variable,
    /// `property`
    Property,
    /// `operator`
    Operator,
    /// `enumMember`
    EnumMember,
}

/// Modifier bit: `declaration`.
pub const DECLARATION: u32 = 1;
/// Modifier bit: `documentation`.
pub const DOCUMENTATION: u32 = 2;
/// Modifier bit: `defaultLibrary`.
pub const DEFAULT_LIBRARY: u32 = 4;
/// Modifier bit: `readonly`.
pub const READONLY: u32 = 8;

/// One classified token: a byte range on one line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Tok {
    /// Bytes of the document (never across a newline).
    pub range: Range<usize>,
    /// Its type.
    pub kind: Kind,
    /// Modifier bits.
    pub modifiers: u32,
}

/// Every token of the document, in order.
pub fn tokens(doc: &Doc) -> Vec<Tok> {
    let by_start: HashMap<u32, &Occurrence> = doc
        .index
        .occurrences
        .iter()
        .map(|o| (o.span.start, o))
        .collect();
    let std_patterns: Vec<String> = super::patterns::visible_patterns(doc)
        .into_iter()
        .filter(|p| p.module.as_deref().is_some_and(|m| m.starts_with("std/")))
        .map(|p| p.name)
        .collect();
    let mut out = Vec::new();
    let mut last_end = 0;
    let mut prev_units = false;
    for (tok, range) in raw_tokens(doc.text) {
        comments(doc.text, last_end..range.start, &mut out);
        last_end = range.end;
        let Ok(tok) = tok else {
            prev_units = false;
            continue;
        };
        let class = match &tok {
            Token::Newline | Token::BlockComment | Token::Error => None,
            Token::Doc(_) => Some((Kind::Comment, DOCUMENTATION)),
            Token::Number(_) => Some((Kind::Number, 0)),
            Token::Str(_) => Some((Kind::String, 0)),
            Token::Ident(w) => Some(match by_start.get(&(range.start as u32)) {
                Some(o) => name(doc, o, &std_patterns),
                None if SOFT_KEYWORDS.contains(w) || prev_units => (Kind::Keyword, 0),
                None => (Kind::Variable, 0),
            }),
            t if is_operator(t) => Some((Kind::Operator, 0)),
            t if is_punctuation(t) => None,
            _ => Some((Kind::Keyword, 0)),
        };
        prev_units = matches!(tok, Token::Units);
        if let Some((kind, modifiers)) = class {
            out.push(Tok {
                range,
                kind,
                modifiers,
            });
        }
    }
    comments(doc.text, last_end..doc.text.len(), &mut out);
    out
}

fn name(doc: &Doc, o: &Occurrence, std_patterns: &[String]) -> (Kind, u32) {
    let of_def = |d: usize, m: u32| match doc.index.defs[d].kind {
        DefKind::Pattern => (Kind::Function, m),
        DefKind::Param => (Kind::Parameter, m),
        DefKind::Let | DefKind::LoopVar => (Kind::Variable, m),
    };
    match &o.role {
        Role::Def(d) => of_def(*d, DECLARATION),
        Role::Var(Some(d)) => of_def(*d, 0),
        Role::Var(None) => (Kind::Variable, 0),
        Role::Constant => (Kind::Variable, READONLY | DEFAULT_LIBRARY),
        Role::PatternRef if std_patterns.contains(&o.name) => (Kind::Function, DEFAULT_LIBRARY),
        Role::PatternRef => (Kind::Function, 0),
        Role::Argument { .. } => (Kind::Parameter, 0),
        Role::Setting(_) | Role::Override | Role::Field => (Kind::Property, 0),
        Role::Function => (Kind::Function, DEFAULT_LIBRARY),
        Role::SkillName => (Kind::EnumMember, 0),
    }
}

fn is_operator(t: &Token) -> bool {
    use Token::*;
    matches!(
        t,
        Assign
            | EqEq
            | NotEq
            | Lt
            | Le
            | Gt
            | Ge
            | Plus
            | Minus
            | Star
            | Slash
            | Percent
            | Bang
            | AndAnd
            | OrOr
            | DotDot
            | DotDotEq
    )
}

fn is_punctuation(t: &Token) -> bool {
    use Token::*;
    matches!(
        t,
        LParen | RParen | LBracket | RBracket | LBrace | RBrace | Comma | Semi | Dot
    )
}

/// The comments in a gap between tokens (only whitespace and comments lie there),
/// one token per line.
fn comments(text: &str, gap: Range<usize>, out: &mut Vec<Tok>) {
    let Some(g) = text.get(gap.clone()) else {
        return;
    };
    let mut i = 0;
    while i < g.len() {
        let rest = &g[i..];
        let end = if rest.starts_with("//") {
            rest.find('\n').unwrap_or(rest.len())
        } else if let Some(body) = rest.strip_prefix("/*") {
            body.find("*/").map_or(rest.len(), |e| e + 4)
        } else {
            i += rest.chars().next().map_or(1, char::len_utf8);
            continue;
        };
        let start = gap.start + i;
        let mut line_start = start;
        for (j, c) in g[i..i + end].char_indices() {
            if c == '\n' {
                push_comment(line_start..start + j, out);
                line_start = start + j + 1;
            }
        }
        push_comment(line_start..start + end, out);
        i += end;
    }
}

fn push_comment(range: Range<usize>, out: &mut Vec<Tok>) {
    if !range.is_empty() {
        out.push(Tok {
            range,
            kind: Kind::Comment,
            modifiers: 0,
        });
    }
}

/// Encodes tokens (in order) as the protocol's relative form; `position` maps a byte
/// offset to an LSP position (UTF-16 columns), lengths are in UTF-16 code units.
pub fn encode(
    text: &str,
    toks: &[Tok],
    position: impl Fn(usize) -> Position,
) -> Vec<SemanticToken> {
    let mut out = Vec::with_capacity(toks.len());
    let (mut line, mut col) = (0, 0);
    for t in toks {
        let p = position(t.range.start);
        let length = text
            .get(t.range.clone())
            .map_or(0, |s| s.encode_utf16().count() as u32);
        let delta_line = p.line.saturating_sub(line);
        let delta_start = if delta_line == 0 {
            p.character.saturating_sub(col)
        } else {
            p.character
        };
        out.push(SemanticToken {
            delta_line,
            delta_start,
            length,
            token_type: t.kind as u32,
            token_modifiers_bitset: t.modifiers,
        });
        line = p.line;
        col = p.character;
    }
    out
}
