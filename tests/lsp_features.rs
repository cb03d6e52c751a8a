//! The language server's editor features, tested as an engine (no protocol): fixture
//! files under `tests/fixtures/lsp/` with a `$0` cursor marker, insta snapshots per
//! feature, and robustness over every byte offset of the examples and the standard
//! library.

use carvec::compile::program::{adapt_all, resolve_library};
use carvec::eval::{evaluate_file_recorded, EvalLimits, Evaluated};
use carvec::lsp::features::facts::{cut_facts, CutFacts};
use carvec::lsp::features::{hover, Doc};
use carvec::span::{FileId, SourceFile};
use carvec::syntax::ast::Program;
use std::path::{Path, PathBuf};

/// A document analysed the way the server analyses it.
struct Analysed {
    text: String,
    path: PathBuf,
    program: Program,
    evaluated: Evaluated,
    cuts: Vec<CutFacts>,
}

impl Analysed {
    fn new(path: &Path, text: &str) -> Analysed {
        let program = carvec::syntax::parse(FileId(0), text).program;
        let file = SourceFile::new(path.display().to_string(), Some(path.to_path_buf()), text);
        let dir = path.parent().unwrap().to_path_buf();
        let evaluated = evaluate_file_recorded(file, dir, EvalLimits::default());
        let cuts = match &evaluated.drawing {
            Some(d) => match resolve_library(d) {
                Ok((model, _)) => {
                    let (adapted, _) = adapt_all(d, model.model());
                    cut_facts(d, &adapted, model.model())
                }
                Err(_) => Vec::new(),
            },
            None => Vec::new(),
        };
        Analysed {
            text: text.to_string(),
            path: path.to_path_buf(),
            program,
            evaluated,
            cuts,
        }
    }

    fn doc(&self) -> Doc<'_> {
        Doc::new(
            &self.text,
            Some(&self.path),
            FileId(0),
            &self.program,
            &self.evaluated,
            &self.cuts,
        )
    }
}

fn fixture_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/lsp")
        .join(name)
}

/// The fixture with `needle` located: the cursor goes to the first byte of the
/// `occurrence`-th match of `needle` plus `shift`.
fn at(name: &str, needle: &str, shift: usize) -> (Analysed, usize) {
    let path = fixture_path(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let (text, cursor) = match text.find("$0") {
        Some(i) => (text.replacen("$0", "", 1), Some(i)),
        None => (text, None),
    };
    let pos = cursor.unwrap_or_else(|| text.find(needle).expect(needle) + shift);
    (Analysed::new(&path, &text), pos)
}

fn hover_at(name: &str, needle: &str, shift: usize) -> String {
    let (a, pos) = at(name, needle, shift);
    match hover::hover(&a.doc(), pos) {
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
        ("cut in a pattern", "cut line from (0, y)", 8),
        ("single cut", "cut line from (10, 60)", 0),
        ("arc keyword", "arc center", 0),
        ("override", "plane_offset=depth", 2),
        ("setting", "surface_z", 1),
        ("set override", "tool_tilt=4deg", 1),
        ("skill name", "straight_long", 3),
        ("keyword", "translate", 2),
        ("function-free number", "12mm", 1),
    ];
    let mut out = String::new();
    for (what, needle, shift) in cases {
        out.push_str(&format!(
            "## {what} (`{needle}` +{shift})\n{}\n\n",
            hover_at("hover.carve", needle, shift)
        ));
    }
    insta::assert_snapshot!(out);
}
