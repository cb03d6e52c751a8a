//! Every ```` ```carve ```` block of `README.md` and of `docs/` is evaluated and, when it
//! evaluates without errors, compiled (as `carvec FILE -o OUT` does); its diagnostics must
//! be what its info string says.
//!
//! The convention (documented in `docs/README.md`, "Examples in these pages"): a block
//! opened with ```` ```carve ```` compiles clean, without a single diagnostic; one opened
//! with ```` ```carve,E0101 ```` (or several codes, ```` ```carve,E0201,W0201 ````) is an
//! example of those diagnostics and produces exactly that set of codes. A block of
//! `docs/diagnostics.md` under the heading of a code names that code. Files the examples
//! `use` or name as libraries are in `tests/fixtures/docs/`, the folder the blocks are
//! evaluated in.
//!
//! What an example of a diagnostic quotes is the message: a comment after the code, on
//! its own line or after a statement, must occur verbatim in the rendered diagnostics (so
//! every figure in it is the code's); and each line of a ```` ```text ```` block of
//! `docs/diagnostics.md` under a code's heading (the internal guards, which no program
//! reaches) must occur in a snapshot under `tests/`, which the tests hold to the code.

use carvec::compile::program::{compile, CompileOptions, DEFAULT_PERIOD};
use carvec::diag::codes::ALL;
use carvec::diag::render::{render_all, RenderOptions};
use carvec::eval::evaluate_source;
use std::collections::BTreeSet;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// One fenced carve block.
struct Block {
    /// The page, relative to the crate root.
    page: PathBuf,
    /// The line of the block's first source line (1-based).
    line: usize,
    /// The codes the info string names (empty: compiles clean).
    expect: BTreeSet<String>,
    /// The heading (`### E0101: ...`) the block stands under, if any.
    heading: String,
    /// The block's text.
    text: String,
    /// `text` blocks are quotations; `carve` blocks are programs.
    quoted: bool,
}

/// The comments of a carve block after its first statement: what it quotes of the
/// rendered diagnostics. `//` inside a string does not occur in the examples.
fn quotes(text: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut code_seen = false;
    for line in text.lines() {
        let (code, comment) = line.split_once("//").unwrap_or((line, ""));
        code_seen |= !code.trim().is_empty();
        if code_seen && !comment.trim().is_empty() {
            out.push(comment.trim());
        }
    }
    out
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The README and every Markdown page under `docs/`, sorted.
fn pages() -> Vec<PathBuf> {
    let mut pages = vec![PathBuf::from("README.md")];
    let mut dirs = vec![PathBuf::from("docs")];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(root().join(&dir)).expect("a docs folder") {
            let name = entry.expect("a readable entry").file_name();
            let rel = dir.join(&name);
            if root().join(&rel).is_dir() {
                dirs.push(rel);
            } else if rel.extension().is_some_and(|e| e == "md") {
                pages.push(rel);
            }
        }
    }
    pages.sort();
    pages
}

/// The carve blocks of one page; an info string that is not `carve` followed by
/// comma-separated codes is an error.
fn blocks_of(page: &Path) -> Vec<Block> {
    let text = std::fs::read_to_string(root().join(page)).expect("a readable page");
    let mut out = Vec::new();
    let mut open: Option<Block> = None;
    let mut heading = String::new();
    for (i, line) in text.lines().enumerate() {
        if let Some(mut b) = open.take() {
            if line.starts_with("```") {
                out.push(b);
            } else {
                b.text.push_str(line);
                b.text.push('\n');
                open = Some(b);
            }
            continue;
        }
        if line.starts_with('#') {
            heading = line.trim_start_matches('#').trim().to_string();
        }
        if line == "```text" && heading.starts_with(['E', 'W']) {
            open = Some(Block {
                page: page.to_path_buf(),
                line: i + 2,
                expect: BTreeSet::new(),
                heading: heading.clone(),
                text: String::new(),
                quoted: true,
            });
            continue;
        }
        let Some(info) = line.strip_prefix("```carve") else {
            continue;
        };
        let codes: Vec<&str> = info.split(',').map(str::trim).collect();
        assert!(
            codes[0].is_empty() && codes[1..].iter().all(|c| !c.is_empty()),
            "{}:{}: the info string `carve{info}` is not `carve` or `carve,CODE,...`",
            page.display(),
            i + 1
        );
        open = Some(Block {
            page: page.to_path_buf(),
            line: i + 2,
            expect: codes[1..].iter().map(|c| c.to_string()).collect(),
            heading: heading.clone(),
            text: String::new(),
            quoted: false,
        });
    }
    assert!(open.is_none(), "{}: an unclosed block", page.display());
    out
}

/// The carve blocks of every page.
fn all_blocks() -> Vec<Block> {
    pages()
        .iter()
        .flat_map(|p| blocks_of(p))
        .filter(|b| !b.quoted)
        .collect()
}

/// The codes a block produces (evaluation, then the compile when evaluation has no
/// errors) and their rendering.
fn run(b: &Block) -> (BTreeSet<String>, String) {
    let name = format!("{}:{}", b.page.display(), b.line);
    let dir = root().join("tests/fixtures/docs");
    let ev = evaluate_source(&name, &b.text, Some(&dir));
    let mut diags = ev.diagnostics.clone();
    if !diags.iter().any(|d| d.is_error()) {
        let drawing = ev.drawing.as_ref().expect("no errors, a drawing");
        let opts = CompileOptions {
            period: DEFAULT_PERIOD,
            source: name,
        };
        diags.extend(compile(drawing, &opts).1);
    }
    let text = render_all(&diags, &ev.sources, RenderOptions { color: false });
    (diags.iter().map(|d| d.code.id.to_string()).collect(), text)
}

#[test]
fn every_docs_example_produces_what_its_info_string_says() {
    let blocks = all_blocks();
    assert!(blocks.len() >= 90, "only {} carve blocks", blocks.len());
    let mut failures = String::new();
    for b in &blocks {
        let (codes, text) = run(b);
        let unquoted: Vec<&str> = if b.expect.is_empty() {
            Vec::new()
        } else {
            quotes(&b.text)
                .into_iter()
                .filter(|q| !text.contains(q))
                .collect()
        };
        for q in unquoted {
            let _ = writeln!(
                failures,
                "{}:{}: `{q}` is not in the diagnostics\n{text}",
                b.page.display(),
                b.line
            );
        }
        if codes != b.expect {
            let _ = writeln!(
                failures,
                "{}:{}: expected {:?}, got {:?}\n{text}",
                b.page.display(),
                b.line,
                b.expect,
                codes
            );
        }
    }
    assert!(failures.is_empty(), "{failures}");
}

/// The info strings name real codes, and each example of the diagnostics catalogue
/// names the code of its heading, so an example cannot illustrate another code.
#[test]
fn catalogue_examples_name_their_heading_code() {
    let known: BTreeSet<&str> = ALL.iter().map(|c| c.id).collect();
    for b in all_blocks() {
        for code in &b.expect {
            assert!(
                known.contains(code.as_str()),
                "{}:{}: no code {code}",
                b.page.display(),
                b.line
            );
        }
        if b.page == Path::new("docs/diagnostics.md") {
            let code = b.heading.split(':').next().unwrap_or_default();
            assert!(
                b.expect.contains(code),
                "{}:{}: a block under `{}` does not name {code}",
                b.page.display(),
                b.line,
                b.heading
            );
        }
    }
}

/// Every file under `dir` with extension `ext`, read.
fn read_all(dir: &Path, ext: &str, out: &mut String) {
    for entry in std::fs::read_dir(dir).expect("a readable folder") {
        let path = entry.expect("a readable entry").path();
        if path.is_dir() {
            read_all(&path, ext, out);
        } else if path.extension().is_some_and(|e| e == ext) {
            out.push_str(&std::fs::read_to_string(&path).expect("a readable snapshot"));
        }
    }
}

/// The messages `docs/diagnostics.md` quotes in `text` blocks (no program reaches them)
/// are in the snapshots the tests render them into.
#[test]
fn quoted_messages_are_in_snapshots() {
    let mut snapshots = String::new();
    read_all(&root().join("tests"), "snap", &mut snapshots);
    let quoted: Vec<Block> = blocks_of(Path::new("docs/diagnostics.md"))
        .into_iter()
        .filter(|b| b.quoted)
        .collect();
    assert!(quoted.len() >= 5, "only {} quoted messages", quoted.len());
    for b in quoted {
        for line in b.text.lines().filter(|l| !l.trim().is_empty()) {
            assert!(
                snapshots.contains(line.trim()),
                "docs/diagnostics.md:{}: `{line}` is in no snapshot",
                b.line
            );
        }
    }
}

/// The `.traj` header `docs/formats.md` shows is what carvec writes for the program the
/// page gives just before it (`two_cuts.carve`), line for line up to the `...`.
#[test]
fn formats_traj_header_is_what_carvec_writes() {
    let page = Path::new("docs/formats.md");
    let text = std::fs::read_to_string(root().join(page)).expect("docs/formats.md");
    let program = blocks_of(page)
        .into_iter()
        .find(|b| b.text.starts_with("// two_cuts.carve"))
        .expect("formats.md gives two_cuts.carve");
    let shown_at = text
        .find("```text\n# carvec-traj 1\n")
        .expect("the header block")
        + 8;
    let shown_end = text[shown_at..].find("...\n```").expect("the `...` ending") + shown_at;
    let shown = &text[shown_at..shown_end];
    let dir = tempfile::tempdir().expect("a temporary folder");
    std::fs::write(dir.path().join("two_cuts.carve"), &program.text).expect("written");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_carvec"))
        .args(["two_cuts.carve", "-o", "two_cuts.traj"])
        .current_dir(dir.path())
        .output()
        .expect("carvec runs");
    assert!(out.status.success(), "{out:?}");
    let written = std::fs::read_to_string(dir.path().join("two_cuts.traj")).expect("a .traj");
    let head: String = written
        .lines()
        .take(shown.lines().count())
        .map(|l| format!("{l}\n"))
        .collect();
    assert_eq!(shown, head, "docs/formats.md's .traj header is stale");
}

/// The decimals table of `docs/formats.md` is `Decimals::for_period`'s, and its noise
/// column follows from the decimals by the page's own bounds (position jerk
/// `√3 · 4 Δ / T³`, angular jerk `16 δ / T³`), to two significant figures.
#[test]
fn formats_decimals_table_is_the_rule() {
    use carvec::motion::format::Decimals;
    use carvec::robot::franka::FR3_LIMITS;
    let text = std::fs::read_to_string(root().join("docs/formats.md")).expect("docs/formats.md");
    let rows: Vec<&str> = text
        .lines()
        .filter(|l| l.starts_with("| ") && l.contains("Hz") && l.contains(" ms |"))
        .collect();
    assert_eq!(rows.len(), 4, "{rows:?}");
    let two_figures = |x: f64| {
        let digits = 1 - x.log10().floor() as i32;
        let r = (x * 10f64.powi(digits)).round() / 10f64.powi(digits);
        format!("{}", r)
    };
    for row in rows {
        let cells: Vec<&str> = row.trim_matches('|').split('|').map(str::trim).collect();
        let mut words = cells[0].split_whitespace();
        let n: f64 = words.next().and_then(|n| n.parse().ok()).expect("a rate");
        let hz = if words.next() == Some("kHz") {
            n * 1e3
        } else {
            n
        };
        let period = 1.0 / hz;
        let d = Decimals::for_period(period, &FR3_LIMITS, 7);
        let want = [d.time, d.position, d.quaternion, d.joint].map(|n| n.to_string());
        assert_eq!(cells[2..6], want, "{row}");
        let position = 3f64.sqrt() * 4.0 * 10f64.powi(-(d.position as i32)) / period.powi(3);
        let angular = 16.0 * 10f64.powi(-(d.quaternion as i32)) / period.powi(3);
        let noise = format!(
            "{} m/s³, {} rad/s³",
            two_figures(position),
            two_figures(angular)
        );
        assert_eq!(cells[6], noise, "{row}");
    }
}
