//! Lexer unit tests: units as suffixes, longest match, keywords, comments, strings.

use super::*;

fn toks(text: &str) -> Vec<Result<Token<'_>, LexError>> {
    raw_tokens(text).into_iter().map(|(t, _)| t).collect()
}

fn num(value: f64, unit: Option<Unit>) -> Result<Token<'static>, LexError> {
    Ok(Token::Number(Num { value, unit }))
}

#[test]
fn numbers_take_their_unit_suffix() {
    assert_eq!(toks("12mm"), vec![num(12.0, Some(Unit::Mm))]);
    assert_eq!(toks("90deg"), vec![num(90.0, Some(Unit::Deg))]);
    assert_eq!(toks("60mm/s"), vec![num(60.0, Some(Unit::MmPerS))]);
    assert_eq!(toks("1.5e-3m"), vec![num(1.5e-3, Some(Unit::M))]);
    assert_eq!(toks(".5in"), vec![num(0.5, Some(Unit::In))]);
    assert_eq!(toks("2m"), vec![num(2.0, Some(Unit::M))]);
    assert_eq!(toks("3ms"), vec![num(3.0, Some(Unit::Ms))]);
    assert_eq!(toks("5mm/min"), vec![num(5.0, Some(Unit::MmPerMin))]);
    assert_eq!(toks("1e3"), vec![num(1000.0, None)]);
    assert_eq!(toks("7"), vec![num(7.0, None)]);
}

#[test]
fn unknown_suffix_is_one_bad_token() {
    assert_eq!(
        raw_tokens("12xy"),
        vec![(Err(LexError::BadSuffix("xy".into())), 0..4)]
    );
    assert_eq!(toks("2em"), vec![Err(LexError::BadSuffix("em".into()))]);
    assert_eq!(
        toks("10mm/sec"),
        vec![Err(LexError::BadSuffix("mm/sec".into()))]
    );
}

#[test]
fn ranges_are_not_decimals() {
    assert_eq!(
        toks("0..10"),
        vec![num(0.0, None), Ok(Token::DotDot), num(10.0, None)]
    );
    assert_eq!(
        toks("1.5..=2.5"),
        vec![num(1.5, None), Ok(Token::DotDotEq), num(2.5, None)]
    );
}

#[test]
fn division_with_spaces_is_division() {
    assert_eq!(
        toks("12mm / s"),
        vec![
            num(12.0, Some(Unit::Mm)),
            Ok(Token::Slash),
            Ok(Token::Ident("s"))
        ]
    );
}

#[test]
fn every_keyword_has_its_own_token_and_soft_keywords_are_names() {
    for k in KEYWORDS {
        let t = toks(k);
        assert_eq!(t.len(), 1, "{k}");
        assert!(
            !matches!(t[0], Ok(Token::Ident(_))),
            "hard keyword `{k}` lexed as a name"
        );
        assert_eq!(t[0].as_ref().unwrap().to_string(), *k);
    }
    for k in SOFT_KEYWORDS {
        assert_eq!(toks(k), vec![Ok(Token::Ident(k))]);
    }
}

#[test]
fn comments_are_skipped_and_doc_comments_kept() {
    assert_eq!(
        toks("a // note\n/* block\n */ b"),
        vec![
            Ok(Token::Ident("a")),
            Ok(Token::Newline),
            Ok(Token::Ident("b"))
        ]
    );
    assert_eq!(
        toks("/// Twisted rope."),
        vec![Ok(Token::Doc("Twisted rope.".into()))]
    );
    assert_eq!(toks("//// not a doc"), vec![]);
    assert_eq!(toks("/* open"), vec![Err(LexError::UnterminatedComment)]);
}

#[test]
fn strings_resolve_escapes() {
    assert_eq!(
        toks(r#""a\"b\\c\nd""#),
        vec![Ok(Token::Str("a\"b\\c\nd".into()))]
    );
    assert_eq!(toks(r#""bad\q""#), vec![Err(LexError::BadEscape('q'))]);
    assert_eq!(
        toks("\"open\n"),
        vec![Err(LexError::UnterminatedString), Ok(Token::Newline)]
    );
}

#[test]
fn operators_take_the_longest_match() {
    assert_eq!(
        toks("<= >= == != && || ..= .. . = < >"),
        vec![
            Ok(Token::Le),
            Ok(Token::Ge),
            Ok(Token::EqEq),
            Ok(Token::NotEq),
            Ok(Token::AndAnd),
            Ok(Token::OrOr),
            Ok(Token::DotDotEq),
            Ok(Token::DotDot),
            Ok(Token::Dot),
            Ok(Token::Assign),
            Ok(Token::Lt),
            Ok(Token::Gt),
        ]
    );
    assert_eq!(
        toks("p.x"),
        vec![Ok(Token::Ident("p")), Ok(Token::Dot), Ok(Token::Ident("x"))]
    );
}

#[test]
fn unknown_characters_are_errors() {
    assert_eq!(toks("@"), vec![Err(LexError::Unexpected)]);
    assert_eq!(toks("&"), vec![Err(LexError::Unexpected)]);
}

#[test]
fn a_byte_order_mark_at_the_start_is_skipped() {
    let text = "\u{feff}let x = 1";
    let raw = raw_tokens(text);
    assert_eq!(
        raw[0],
        (Ok(Token::Let), 3..6),
        "spans stay offsets into the text"
    );
    assert_eq!(raw.len(), 4);
    // Anywhere else it is not a token.
    assert!(toks("let \u{feff}x").iter().any(Result::is_err));
}
