//! `carvec fmt`: on every carve file of the repository (examples, the standard
//! library, the UI and syntax cases, the docs' examples) and on random programs, the
//! formatter keeps the AST (spans aside) and every comment, and is a fixed point of
//! itself; files with syntax errors are refused.

use carvec::span::FileId;
use carvec::syntax::format::{ast_shape, comments, format};
use carvec::syntax::parse;
use proptest::prelude::*;
use std::fs;
use std::path::{Path, PathBuf};

/// The AST without spans (the input parses cleanly).
fn shape(text: &str) -> String {
    ast_shape(text).unwrap_or_default()
}

/// Checks the three promises on `text`, which parses cleanly.
fn promises(name: &str, text: &str) -> Result<(), String> {
    let once = format(text).map_err(|d| format!("{name}: refused: {:?}", d[0].message))?;
    if shape(&once) != shape(text) {
        return Err(format!("{name}: the AST changed:\n{once}"));
    }
    if comments(&once) != comments(text) {
        return Err(format!(
            "{name}: comments changed: {:?} -> {:?}",
            comments(text),
            comments(&once)
        ));
    }
    let twice =
        format(&once).map_err(|d| format!("{name}: output refused: {:?}\n{once}", d[0].message))?;
    if twice != once {
        return Err(format!("{name}: not a fixed point:\n{once}\n---\n{twice}"));
    }
    Ok(())
}

fn carve_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in fs::read_dir(dir).expect("a folder").flatten() {
        let p = e.path();
        if p.is_dir() {
            carve_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "carve") {
            out.push(p);
        }
    }
}

/// The ```carve blocks of the README and of every page under `docs/`.
fn docs_blocks() -> Vec<(String, String)> {
    let mut pages = vec![PathBuf::from("README.md")];
    let mut dirs = vec![PathBuf::from("docs")];
    while let Some(d) = dirs.pop() {
        for e in fs::read_dir(&d).expect("docs").flatten() {
            let p = e.path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "md") {
                pages.push(p);
            }
        }
    }
    pages.sort();
    let mut out = Vec::new();
    for page in pages {
        let text = fs::read_to_string(&page).expect("a page");
        let mut open: Option<(usize, String)> = None;
        for (i, line) in text.lines().enumerate() {
            match open.take() {
                Some((at, block)) if line.starts_with("```") => {
                    out.push((format!("{}:{}", page.display(), at), block))
                }
                Some((at, mut block)) => {
                    block.push_str(line);
                    block.push('\n');
                    open = Some((at, block));
                }
                None if line.starts_with("```carve") => open = Some((i + 2, String::new())),
                None => {}
            }
        }
    }
    out
}

#[test]
fn every_file_of_the_repository_keeps_its_ast_and_comments_and_is_a_fixed_point() {
    let mut files = Vec::new();
    for dir in [
        "examples",
        "stdlib",
        "tests/ui",
        "tests/syntax",
        "tests/compile_ui",
    ] {
        carve_files(Path::new(dir), &mut files);
    }
    files.sort();
    let mut cases: Vec<(String, String)> = files
        .iter()
        // A few UI cases are not UTF-8 on purpose.
        .filter_map(|p| Some((p.display().to_string(), fs::read_to_string(p).ok()?)))
        .collect();
    cases.extend(docs_blocks());
    let (mut formatted, mut refused, mut failures) = (0, 0, Vec::new());
    for (name, text) in &cases {
        let clean = !parse(FileId(0), text)
            .diagnostics
            .iter()
            .any(|d| d.is_error());
        if !clean {
            assert!(
                format(text).is_err(),
                "{name}: a file with syntax errors was formatted"
            );
            refused += 1;
            continue;
        }
        formatted += 1;
        if let Err(e) = promises(name, text) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    // Most UI cases have syntax errors; the rest of the corpus does not.
    assert!(
        formatted >= 100 && refused >= 20,
        "{formatted} formatted, {refused} refused"
    );
}

/// What may stand between the items of a bracketed list: newlines are free there, so
/// line comments too.
fn gap() -> BoxedStrategy<&'static str> {
    prop::sample::select(vec![
        " ",
        "",
        "  ",
        "\n  ",
        " /* c */ ",
        " // c\n",
        "\n\n",
        "\n// own\n",
    ])
    .boxed()
}

fn sep_list(items: Vec<(String, &'static str)>, trailing: bool) -> String {
    let mut s = String::new();
    let n = items.len();
    for (i, (it, g)) in items.into_iter().enumerate() {
        s.push_str(g);
        s.push_str(&it);
        if i + 1 < n || trailing {
            s.push(',');
        }
    }
    s
}

/// Random expressions, written with random spacing, parentheses and comments.
fn expr() -> BoxedStrategy<String> {
    let leaf = prop::sample::select(vec![
        "12", "12mm", "1.50", ".5in", "1e-3m", "90deg", "60mm/s", "x", "width", "true", "\"s\"",
        "pi",
    ])
    .prop_map(str::to_string);
    leaf.prop_recursive(4, 24, 4, |inner| {
        let item = (inner.clone(), gap());
        prop_oneof![
            (
                inner.clone(),
                prop::sample::select(vec!["+", "-", "*", "/", "%", "&&", "||"]),
                inner.clone(),
                prop::bool::ANY
            )
                .prop_map(|(a, op, b, tight)| if tight {
                    format!("{a}{op} {b}")
                } else {
                    format!("{a} {op} {b}")
                }),
            (
                inner.clone(),
                prop::sample::select(vec!["<", "==", ">="]),
                inner.clone()
            )
                .prop_map(|(a, op, b)| format!("({a} {op} {b})")),
            (inner.clone(), gap()).prop_map(|(a, g)| format!("({g}{a})")),
            inner.clone().prop_map(|a| format!("-{a}")),
            inner.clone().prop_map(|a| format!("(({a}))")),
            (
                prop::collection::vec(item.clone(), 2..4),
                prop::bool::ANY,
                gap()
            )
                .prop_map(|(xs, t, g)| format!("({}{g})", sep_list(xs, t))),
            (
                prop::collection::vec(item.clone(), 0..5),
                prop::bool::ANY,
                gap()
            )
                .prop_map(|(xs, t, g)| if xs.is_empty() {
                    "[]".into()
                } else {
                    format!("[{}{g}]", sep_list(xs, t))
                }),
            (prop::collection::vec(item, 1..4), gap())
                .prop_map(|(xs, g)| format!("max({}{g})", sep_list(xs, false))),
            inner.clone().prop_map(|a| format!("({a}).x")),
            (inner.clone(), inner).prop_map(|(a, i)| format!("({a})[{i}]")),
        ]
    })
    .boxed()
}

/// A line's end: a newline, a `;`, a trailing comment, blank lines.
fn end() -> BoxedStrategy<&'static str> {
    prop::sample::select(vec![
        "\n",
        "\n",
        ";",
        "; ",
        "   // trailing\n",
        " /* t */\n",
        "\n\n\n",
    ])
    .boxed()
}

fn stmt() -> BoxedStrategy<String> {
    let named = (
        prop::sample::select(vec!["plane_offset", "tool_tilt", "skill", "n"]),
        expr(),
    )
        .prop_map(|(k, v)| format!("{k}={v}"))
        .boxed();
    let simple = prop_oneof![
        (prop::sample::select(vec!["a", "b"]), expr()).prop_map(|(n, e)| format!("let {n} = {e}")),
        (expr(), expr(), prop::collection::vec(named.clone(), 0..3)).prop_map(|(a, b, w)| {
            let with = if w.is_empty() {
                String::new()
            } else {
                format!(" with {}", w.join(", "))
            };
            format!("cut line from {a} to {b}{with}")
        }),
        (expr(), expr(), expr())
            .prop_map(|(c, r, a)| format!("cut arc center {c} radius {r} from {a} to 0deg cw")),
        expr().prop_map(|e| format!("cut polyline {e}")),
        expr().prop_map(|e| format!("cut bezier {e}")),
        (
            expr(),
            expr(),
            prop::option::of(expr()),
            prop::sample::select(vec!["", " cw", " ccw"])
        )
            .prop_map(|(c, r, a, d)| {
                let from = a.map(|a| format!(" from {a}")).unwrap_or_default();
                format!("cut circle center {c} radius {r}{from}{d}")
            }),
        prop::collection::vec(named.clone(), 1..3).prop_map(|w| format!("set {}", w.join(" "))),
        (
            prop::collection::vec(named.clone(), 0..3),
            prop::collection::vec(expr(), 0..2)
        )
            .prop_map(|(w, p)| {
                let mut args: Vec<String> = p;
                args.extend(w);
                format!("rope({})", args.join(", "))
            }),
        Just("use rope from \"std/rope\"".to_string()),
        Just("units mm".to_string()),
        Just("workpiece surface_z=-18.2 origin=(370, -35)".to_string()),
    ];
    simple
        .prop_recursive(3, 16, 4, |inner| {
            let body = (prop::collection::vec((inner, end()), 0..4), prop::bool::ANY)
                .prop_map(|(ss, same_line)| {
                    let mut s = String::from(if same_line { "{ // head\n" } else { "{\n" });
                    for (st, e) in ss {
                        s.push_str(&st);
                        s.push_str(e);
                    }
                    s.push('}');
                    s
                })
                .boxed();
            prop_oneof![
                (expr(), expr(), body.clone())
                    .prop_map(|(a, b, bl)| format!("for i in {a}..{b} step 1 {bl}")),
                (expr(), body.clone()).prop_map(|(a, bl)| format!("for p in {a} {bl}")),
                (expr(), body.clone(), prop::option::of(body.clone())).prop_map(
                    |(c, t, o)| match o {
                        Some(o) => format!("if {c} {t} else {o}"),
                        None => format!("if {c} {t}"),
                    }
                ),
                (expr(), body.clone()).prop_map(|(a, bl)| format!("rotate {a} about (1, 2) {bl}")),
                (
                    prop::collection::vec((prop::sample::select(vec!["w", "h=2mm"]), gap()), 0..3),
                    body.clone(),
                    prop::bool::ANY
                )
                    .prop_map(|(ps, bl, doc)| {
                        let ps: Vec<(String, &str)> =
                            ps.into_iter().map(|(p, g)| (p.to_string(), g)).collect();
                        let doc = if doc { "/// Doc.\n/// More.\n" } else { "" };
                        format!("{doc}pattern p({}) {bl}", sep_list(ps, false))
                    }),
                body,
            ]
        })
        .boxed()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn random_programs_keep_their_ast_and_comments_and_format_to_a_fixed_point(
        lines in prop::collection::vec((stmt(), end()), 1..8),
        lead in prop::sample::select(vec!["", "// head\n\n", "\n\n/* a */\n"]),
    ) {
        let mut text = lead.to_string();
        for (s, e) in &lines {
            text.push_str(s);
            text.push_str(e);
        }
        let clean = !parse(FileId(0), &text).diagnostics.iter().any(|d| d.is_error());
        prop_assume!(clean);
        if let Err(e) = promises("random", &text) {
            return Err(TestCaseError::fail(format!("{e}\n--- input:\n{text}")));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Real files with random lines moved, deleted or doubled: the ones that still
    /// parse cleanly format as promised (`else if` chains, docs, deep blocks).
    #[test]
    fn mutated_corpus_files_keep_their_ast_and_comments(
        file in any::<prop::sample::Index>(),
        muts in prop::collection::vec(super::syntax_props::mutation(), 1..4),
    ) {
        let files = super::syntax_props::corpus();
        let mut text = files[file.index(files.len())].clone();
        for m in &muts {
            text = super::syntax_props::apply(&text, m);
        }
        let clean = !parse(FileId(0), &text).diagnostics.iter().any(|d| d.is_error());
        if clean {
            if let Err(e) = promises("mutated", &text) {
                return Err(TestCaseError::fail(e));
            }
        } else {
            prop_assert!(format(&text).is_err());
        }
    }
}

/// The style on one program written every which way (the style is documented in
/// `docs/language/formatting.md`).
#[test]
fn the_canonical_style() {
    let messy = "\u{feff}units mm;skills default\r\n\
        workpiece   surface_z=-18.2   origin=( 370,-35 )\n\
        set tool_tilt=4deg plane_offset=-5   // program-wide\n\n\n\n\
        let   w=(1+2)*3mm\n\
        /// A border.\n\
        pattern border( n, inset=8mm ) { for i in 0..n step 1 { cut line from (i*10,inset) to (i*10+8, inset) with skill=straight_short plane_offset=-5 } }\n\
        if w>2mm { border(3) } else if w<0mm {} else { border(n=1,inset=2mm,) }\n\
        cut polyline [(0, 0), (10, 0), (20, 5), (30, 5), (40, 0), (50, 0), (60, 5), (70, 5), (80, 0), (90, 0)]\n\
        border(\n  2,\n  inset = 1mm  /* tight */\n)\n";
    let out = format(messy).expect("parses");
    insta::assert_snapshot!("format_style", out);
    assert_eq!(format(&out).expect("parses"), out);
    assert!(format("let x = (\n").is_err());
    assert_eq!(format("").expect("empty"), "");
}
