//! The language server's editor features, tested as an engine (no protocol).
//!
//! Fixtures are files under `tests/fixtures/lsp/features/`. A cursor is either a `$0` marker in
//! the file (rust-analyzer style; removed before analysis) or, for fixtures that hold
//! many cases, the first match of a needle plus a shift. Each feature has insta
//! snapshots; `lsp_robustness.rs` runs every feature at every offset.

use carvec::lsp::features::definition::{definition, file_path, Target};
use carvec::lsp::features::symbols::{document_symbols, Symbol};
use carvec::lsp::features::{completion, hover, semantic, Doc};
use carvec::lsp::{analyze, Analysis};
use std::path::{Path, PathBuf};

fn fixture_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/lsp/features")
        .join(name)
}

/// The fixture analysed, and the cursor: its `$0`, else the first byte of `needle`
/// plus `shift`.
fn at(name: &str, needle: &str, shift: usize) -> (Analysis, usize) {
    let path = fixture_path(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let (text, cursor) = match text.find("$0") {
        Some(i) => (text.replacen("$0", "", 1), Some(i)),
        None => (text, None),
    };
    let pos = cursor.unwrap_or_else(|| text.find(needle).expect(needle) + shift);
    (analyze(&text, Some(&path)), pos)
}

fn hover_at(name: &str, needle: &str, shift: usize) -> String {
    let (a, pos) = at(name, needle, shift);
    match hover::hover(&Doc::new(&a), pos) {
        Some(h) => format!(
            "[{}..{}] {:?}\n{}",
            h.range.start,
            h.range.end,
            &a.text[h.range.clone()],
            h.markdown
        ),
        None => "no hover".into(),
    }
}

#[test]
fn hovers() {
    let cases = [
        ("variable use", "depth, skill", 1),
        ("let definition", "let pitch", 5),
        ("loop variable", "i * gap", 0),
        ("parameter default reads a global", "gap=pitch", 5),
        ("parameter", "gap\n", 0),
        ("pattern call", "ladder(3)", 1),
        ("stdlib pattern", "rope(twists", 1),
        ("call argument", "twists=2", 1),
        ("cut in a pattern", "cut line from (0, y)", 1),
        ("single cut", "cut line from (10, 60)", 0),
        ("arc keyword", "arc center", 0),
        ("override", "plane_offset=depth", 2),
        ("setting", "surface_z", 1),
        ("set override", "tool_tilt=4deg", 1),
        ("skill name", "straight_long", 3),
        ("keyword", "translate", 2),
        ("redefined global after its use", "let depth = 2", 5),
        ("number with a unit", "12mm", 1),
        ("plain number", "-5.8", 2),
        ("comment", "Fixture for", 2),
        ("use path", "\"std/rope\"", 3),
    ];
    let mut out = String::new();
    for (what, needle, shift) in cases {
        let h = hover_at("hover.carve", needle, shift);
        out.push_str(&format!("## {what} (`{needle:?}` +{shift})\n{h}\n\n"));
    }
    insta::assert_snapshot!(out);
}

#[test]
fn a_half_typed_let_still_defines_its_name() {
    let text = "let half = (1, *\ncut line from (0, 0) to (half, 1)\n";
    let a = analyze(text, None);
    let doc = Doc::new(&a);
    let d = definition(&doc, text.find("half,").unwrap()).expect("resolved");
    assert_eq!(
        d.target,
        Target::File {
            file: a.file,
            range: 4..8
        }
    );
}

/// A cut that asks for its groove shows the plane offset solved for it, not the one
/// written (none): the figure docs/simulation.md quotes.
#[test]
fn hover_of_a_target_cut_shows_the_solved_plane() {
    let text = "units mm\ncut line from (10, 10) to (40, 10) with width=7\n";
    let a = analyze(text, None);
    let h = hover::hover(&Doc::new(&a), text.find("cut").unwrap()).unwrap();
    assert!(
        h.markdown.contains("(solved for width 7 mm)"),
        "{}",
        h.markdown
    );
    assert!(!h.markdown.contains("plane_offset 0 mm"), "{}", h.markdown);
}

#[test]
fn hover_without_compile_facts_says_why() {
    let text = "let a = 2mm\ncut line from (0, 0) to (40, a)\nlet bad = nope\n";
    let a = analyze(text, None);
    let doc = Doc::new(&a);
    let h = hover::hover(&doc, text.find("cut").unwrap()).unwrap();
    insta::assert_snapshot!(h.markdown, @"no skill facts while the program has errors (they come from the compile)");
    let h = hover::hover(&doc, text.find("a)").unwrap()).unwrap();
    assert!(h.markdown.contains("`a = 2mm`"), "{}", h.markdown);
}

fn describe_target(a: &Analysis, t: &Target) -> String {
    match t {
        Target::File { file, range } => {
            let f = a.sources().get(*file);
            let name = match &f.path {
                Some(p) => p.file_name().unwrap().to_string_lossy().to_string(),
                None => f.name.clone(),
            };
            let (line, col) = f.line_col(range.start);
            format!(
                "{name}:{}:{} {:?}",
                line + 1,
                col + 1,
                &f.text[range.clone()]
            )
        }
        Target::Path(p) => format!("path {}", p.file_name().unwrap().to_string_lossy()),
    }
}

#[test]
fn definitions() {
    let cases = [
        ("global read by a default", "width=w", 6),
        ("a local let that shadows the global", "let w = width", 4),
        ("inner let reads the outer local", "w + i * pitch", 0),
        ("innermost let", "to (w, i", 4),
        ("parameter in the body", "i * pitch)", 4),
        (
            "parameter default reads an earlier parameter",
            "width / 3",
            0,
        ),
        ("loop variable of the pattern", "i * pitch)", 0),
        ("top-level loop variable", "i * 40", 0),
        ("top-level let in a loop bound", "0..n", 3),
        ("pattern call in the file", "ladder(rungs", 2),
        ("call argument to its parameter", "rungs=i", 1),
        ("pattern of a used file", "groove(4)", 1),
        ("pattern of the standard library", "rope(twists", 1),
        ("use item", "rope from", 1),
        ("used file path", "\"parts/lib.carve\"", 3),
        ("standard module path", "\"std/rope\"", 3),
        ("nothing on a keyword", "pattern ladder", 2),
    ];
    let mut out = String::new();
    for (what, needle, shift) in cases {
        let (a, pos) = at("definition.carve", needle, shift);
        let d = definition(&Doc::new(&a), pos);
        let shown = match d {
            Some(d) => format!(
                "{:?} -> {}",
                &a.text[d.origin.clone()],
                describe_target(&a, &d.target)
            ),
            None => "none".into(),
        };
        out.push_str(&format!("{what}: {shown}\n"));
    }
    insta::assert_snapshot!(out);
}

#[test]
fn stdlib_definitions_open_as_files() {
    let (a, pos) = at("definition.carve", "rope(twists", 1);
    let d = definition(&Doc::new(&a), pos).unwrap();
    let Target::File { file, range } = d.target else {
        panic!("a loaded file");
    };
    let path = file_path(a.sources(), file).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(text, carvec::stdlib::module("rope").unwrap());
    assert_eq!(&text[range], "rope");
    assert_eq!(path.extension().unwrap(), "carve");
}

fn outline(s: &[Symbol], text: &str, depth: usize, out: &mut String) {
    for sym in s {
        let line = text[..sym.range.start].matches('\n').count() + 1;
        out.push_str(&format!(
            "{}{} [{:?}] line {line}{}\n",
            "  ".repeat(depth),
            sym.name,
            sym.kind,
            sym.detail
                .as_ref()
                .map(|d| format!(" · {d}"))
                .unwrap_or_default()
        ));
        assert!(sym.range.start <= sym.selection.start && sym.selection.end <= sym.range.end);
        outline(&sym.children, text, depth + 1, out);
    }
}

#[test]
fn document_symbols_outline() {
    for (name, path) in [
        ("hover", fixture_path("hover.carve")),
        (
            "rope_example",
            Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/rope.carve"),
        ),
        ("broken", fixture_path("broken.carve")),
    ] {
        let text = std::fs::read_to_string(&path).unwrap();
        let a = analyze(&text, Some(&path));
        let mut out = String::new();
        outline(&document_symbols(&Doc::new(&a)), &text, 0, &mut out);
        insta::assert_snapshot!(format!("symbols_{name}"), out);
    }
}

#[test]
fn completions() {
    let dir = fixture_path("completion");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    for f in files {
        let name = f.file_stem().unwrap().to_string_lossy().to_string();
        let (a, pos) = at(&format!("completion/{name}.carve"), "", 0);
        let mut items = completion::completion(&Doc::new(&a), pos);
        items.sort_by(|x, y| x.sort_text.cmp(&y.sort_text));
        let mut out = String::new();
        for it in items {
            out.push_str(&format!(
                "{} [{:?}]{}{}\n",
                it.label,
                it.kind.unwrap(),
                it.insert_text
                    .map(|t| format!(" inserts {t:?}"))
                    .unwrap_or_default(),
                it.detail.map(|d| format!(" · {d}")).unwrap_or_default()
            ));
        }
        insta::assert_snapshot!(format!("completion_{name}"), out);
    }
}

fn token_table(name: &str) -> String {
    let path = fixture_path(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let a = analyze(&text, Some(&path));
    let toks = semantic::tokens(&Doc::new(&a));
    let mut out = String::new();
    let mut last = 0;
    for t in &toks {
        assert!(t.range.start >= last, "tokens overlap or are out of order");
        assert!(!text[t.range.clone()].contains('\n'), "a token spans lines");
        last = t.range.end;
        let ty = semantic::TOKEN_TYPES[t.kind as usize].as_str();
        let mods: Vec<&str> = semantic::TOKEN_MODIFIERS
            .iter()
            .enumerate()
            .filter(|(i, _)| t.modifiers & (1 << i) != 0)
            .map(|(_, m)| m.as_str())
            .collect();
        let (line, col) = a.sources().get(a.file).line_col(t.range.start);
        out.push_str(&format!(
            "{}:{} {:?} {ty}{}\n",
            line + 1,
            col + 1,
            &text[t.range.clone()],
            if mods.is_empty() {
                String::new()
            } else {
                format!(" [{}]", mods.join(", "))
            }
        ));
    }
    let encoded = semantic::encode(&text, &toks, |o| a.line_index.position(o));
    assert_eq!(encoded.len(), toks.len());
    out
}

#[test]
fn semantic_tokens() {
    insta::assert_snapshot!("semantic_all_kinds", token_table("semantic.carve"));
    insta::assert_snapshot!("semantic_half_typed", token_table("broken.carve"));
}

#[test]
fn semantic_tokens_encode_utf16_columns() {
    let text = "// é\nlet α = 1mm\n";
    let a = analyze(text, None);
    let doc = Doc::new(&a);
    let toks = semantic::tokens(&doc);
    let enc = semantic::encode(text, &toks, |o| a.line_index.position(o));
    let rows: Vec<(u32, u32, u32, u32)> = enc
        .iter()
        .map(|t| (t.delta_line, t.delta_start, t.length, t.token_type))
        .collect();
    // comment (4 UTF-16 units), `let`, then `α` is not a name (an invalid token, not
    // coloured), `=` one UTF-16 unit after it, the number.
    assert_eq!(rows[0], (0, 0, 4, 3));
    assert_eq!(rows[1], (1, 0, 3, 0));
    assert_eq!(rows[2], (0, 6, 1, 8));
    assert_eq!(rows[3], (0, 2, 3, 1));
}

/// A generated program of `n` top-level lets, `x0` to `x{n-1}`, and a cut.
fn many_lets(n: usize) -> String {
    let mut text: String = (0..n).map(|i| format!("let x{i} = {i}mm\n")).collect();
    text.push_str("cut line from (0, 0) to (40, 0)\n");
    text
}

#[test]
fn outlines_of_huge_programs_keep_the_first_symbols() {
    use carvec::lsp::features::symbols::MAX_SYMBOLS;
    let text = many_lets(MAX_SYMBOLS + 1000);
    let a = analyze(&text, None);
    let symbols = document_symbols(&Doc::new(&a));
    assert_eq!(symbols.len(), MAX_SYMBOLS);
    assert_eq!(symbols[0].name, "x0");
    assert_eq!(
        symbols[MAX_SYMBOLS - 1].name,
        format!("x{}", MAX_SYMBOLS - 1)
    );
    // Below the limit nothing is left out: every let and the cut.
    let small = many_lets(10);
    let a = analyze(&small, None);
    assert_eq!(document_symbols(&Doc::new(&a)).len(), 11);
}

#[test]
fn completion_in_huge_programs_offers_what_is_typed() {
    use carvec::lsp::features::completion::{completion_list, MAX_COMPLETION_NAMES};
    let text = many_lets(MAX_COMPLETION_NAMES + 500);
    let names = |list: &lsp_types::CompletionList| -> Vec<String> {
        list.items
            .iter()
            .filter(|i| i.kind == Some(lsp_types::CompletionItemKind::VARIABLE))
            .filter(|i| i.label.starts_with('x'))
            .map(|i| i.label.clone())
            .collect()
    };
    // At the end of the file: too many names, so the list is cut and says so.
    let end = format!("{text}let y = ");
    let a = analyze(&end, None);
    let list = completion_list(&Doc::new(&a), end.len());
    assert!(list.is_incomplete);
    assert_eq!(names(&list).len(), MAX_COMPLETION_NAMES);
    // With `x14` typed, every name starting so is offered: x14, x140-x149, x1400-x1499.
    let typed = format!("{text}let y = x14");
    let a = analyze(&typed, None);
    let list = completion_list(&Doc::new(&a), typed.len());
    let mut got = names(&list);
    got.sort();
    let mut want: Vec<String> = (0..MAX_COMPLETION_NAMES + 500)
        .map(|i| format!("x{i}"))
        .filter(|n| n.starts_with("x14"))
        .collect();
    want.sort();
    assert_eq!(got, want);
    assert!(
        list.is_incomplete,
        "the client must ask again as the user types"
    );
    // A small program: complete and not marked.
    let small = format!("{}let y = ", many_lets(3));
    let a = analyze(&small, None);
    let list = completion_list(&Doc::new(&a), small.len());
    assert!(!list.is_incomplete);
    assert_eq!(names(&list), ["x0", "x1", "x2"]);
}
