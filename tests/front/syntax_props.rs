//! Property tests of the front end: random token soup and random mutations of real
//! `.carve` files never panic (neither parsing nor rendering the diagnostics), and the
//! result keeps the parse invariants: clean means no error nodes, error nodes mean at
//! least one error, and every diagnostic span lies inside the file.

use carvec::diag::has_errors;
use carvec::diag::render::{render_all, RenderOptions};
use carvec::span::{SourceFile, SourceMap};
use carvec::syntax::{dump, parse};
use proptest::prelude::*;
use std::fs;
use std::path::{Path, PathBuf};

fn check(text: &str) -> Result<(), TestCaseError> {
    let mut sources = SourceMap::new();
    let id = sources.add(SourceFile::new("case.carve", None, text.to_string()));
    let parsed = parse(id, text);
    let errors = has_errors(&parsed.diagnostics);
    let error_nodes = dump::has_error_nodes(&parsed.program);
    prop_assert!(
        errors || !error_nodes,
        "error node without an error: {text:?}"
    );
    for d in &parsed.diagnostics {
        prop_assert!(d.span.start <= d.span.end, "reversed span {:?}", d.span);
        prop_assert!(d.span.end as usize <= text.len(), "span outside the file");
        for l in &d.labels {
            prop_assert!(l.span.start <= l.span.end && l.span.end as usize <= text.len());
        }
    }
    let _ = render_all(
        &parsed.diagnostics,
        &sources,
        RenderOptions { color: false },
    );
    Ok(())
}

/// Tokens of the soup besides the lexer's keywords (which `vocab` adds, so the soup
/// follows the language when a keyword is added).
const EXTRA: &[&str] = &[
    "x",
    "p",
    "rope",
    "12",
    "12mm",
    "90deg",
    "60mm/s",
    ".5in",
    "1e-3m",
    "12xy",
    "\"std/rope\"",
    "\"open",
    "(",
    ")",
    "[",
    "]",
    "{",
    "}",
    ",",
    ";",
    ".",
    "..",
    "..=",
    "=",
    "==",
    "!=",
    "<",
    "<=",
    ">",
    ">=",
    "+",
    "-",
    "*",
    "/",
    "%",
    "!",
    "&&",
    "||",
    "\n",
    "\n",
    "\n",
    "// c\n",
    "/// d\n",
    "/* b */",
    "/*",
    "@",
    "°",
];

fn vocab() -> Vec<&'static str> {
    use carvec::syntax::lexer::{KEYWORDS, SOFT_KEYWORDS};
    KEYWORDS
        .iter()
        .chain(SOFT_KEYWORDS)
        .chain(EXTRA)
        .copied()
        .collect()
}

pub(crate) fn corpus() -> Vec<String> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = fs::read_dir(dir) else {
            return;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "carve") {
                out.push(p);
            }
        }
    }
    let mut files = Vec::new();
    for dir in ["examples", "stdlib", "tests/syntax"] {
        walk(Path::new(dir), &mut files);
    }
    files.sort();
    files
        .iter()
        .map(|p| fs::read_to_string(p).unwrap())
        .collect()
}

#[derive(Debug, Clone)]
pub(crate) enum Mutation {
    DeleteByte(usize),
    InsertByte(usize, u8),
    DeleteLine(usize),
    DuplicateLine(usize),
    SwapLines(usize, usize),
    Truncate(usize),
}

pub(crate) fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::DeleteByte),
        (
            any::<usize>(),
            prop::sample::select(b"(){}[],;=.\"/*\n x1m-".to_vec())
        )
            .prop_map(|(i, b)| Mutation::InsertByte(i, b)),
        any::<usize>().prop_map(Mutation::DeleteLine),
        any::<usize>().prop_map(Mutation::DuplicateLine),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        any::<usize>().prop_map(Mutation::Truncate),
    ]
}

pub(crate) fn apply(text: &str, m: &Mutation) -> String {
    let mut bytes = text.as_bytes().to_vec();
    let mut lines: Vec<&str> = text.split('\n').collect();
    let n = lines.len().max(1);
    match *m {
        Mutation::DeleteByte(i) if !bytes.is_empty() => {
            bytes.remove(i % bytes.len());
        }
        Mutation::InsertByte(i, b) => bytes.insert(i % (bytes.len() + 1), b),
        Mutation::Truncate(i) => bytes.truncate(i % (bytes.len() + 1)),
        Mutation::DeleteLine(i) => {
            lines.remove(i % n);
            return lines.join("\n");
        }
        Mutation::DuplicateLine(i) => {
            let l = lines[i % n];
            lines.insert(i % n, l);
            return lines.join("\n");
        }
        Mutation::SwapLines(a, b) => {
            lines.swap(a % n, b % n);
            return lines.join("\n");
        }
        _ => {}
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(192))]

    #[test]
    fn token_soup_never_panics(words in prop::collection::vec(prop::sample::select(vocab()), 0..60),
                               glue in prop::collection::vec(prop::bool::ANY, 60)) {
        let mut text = String::new();
        for (i, w) in words.iter().enumerate() {
            text.push_str(w);
            if glue[i] {
                text.push(' ');
            }
        }
        check(&text)?;
    }

    #[test]
    fn mutated_programs_never_panic(file in any::<prop::sample::Index>(),
                                    muts in prop::collection::vec(mutation(), 1..6)) {
        let files = corpus();
        prop_assume!(!files.is_empty());
        let mut text = files[file.index(files.len())].clone();
        for m in &muts {
            text = apply(&text, m);
        }
        check(&text)?;
    }
}

#[test]
fn arbitrary_bytes_never_panic() {
    // A few fixed nasty inputs beside the random ones.
    for text in [
        "",
        "\n",
        "(",
        ")",
        "}",
        "{",
        "[[[[",
        "))))",
        "cut",
        "cut arc",
        "pattern",
        "///",
        "/// d\n",
        "/// d\npattern",
        "let x = (\n\n\n",
        "\"",
        "/*",
        "1e",
        "1e+",
        "..",
        "..=",
        "else",
        "12mm/",
        "for i in 0..",
        "if {",
        "{ } }",
        "(]",
        "[)",
        "\u{feff}let",
        "é",
    ] {
        check(text).unwrap();
    }
}
