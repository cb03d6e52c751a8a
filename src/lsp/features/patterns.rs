//! The patterns a file can call: its own, and those its `use` statements import.
//!
//! The evaluator loads every used file (standard modules from the embedded sources,
//! user files from disk) into the [`crate::span::SourceMap`] of the evaluation; the
//! patterns of a used module are read from its text there, so definitions, doc comments
//! and parameter defaults point at real spans of real files. As in the evaluator, a
//! `use` imports only the patterns the module itself defines, and a file's own pattern
//! hides an imported one of the same name.

use super::Doc;
use crate::span::{FileId, Span};
use crate::syntax::ast::{Param, Program, StmtKind, UseItems};
use std::path::{Path, PathBuf};

/// A parameter of a pattern.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamInfo {
    /// Its name.
    pub name: String,
    /// The default as written (`22mm`), if any.
    pub default: Option<String>,
    /// The span of the name.
    pub span: Span,
}

/// A pattern visible in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct PatternInfo {
    /// Its name.
    pub name: String,
    /// The `///` doc comment.
    pub doc: Option<String>,
    /// Parameters in order.
    pub params: Vec<ParamInfo>,
    /// The span of the name in its definition (possibly in another file).
    pub span: Span,
    /// The `use` path it was imported from; `None` for the file's own patterns.
    pub module: Option<String>,
}

impl PatternInfo {
    /// `name(a, b=2mm)`.
    pub fn signature(&self) -> String {
        let params: Vec<String> = self
            .params
            .iter()
            .map(|p| match &p.default {
                Some(d) => format!("{}={d}", p.name),
                None => p.name.clone(),
            })
            .collect();
        format!("{}({})", self.name, params.join(", "))
    }
}

/// The patterns a program defines itself (`text` is the file's text, `module` where it
/// was imported from).
pub fn own_patterns(program: &Program, text: &str, module: Option<&str>) -> Vec<PatternInfo> {
    program
        .items
        .iter()
        .filter_map(|s| match &s.node {
            StmtKind::Pattern {
                doc, name, params, ..
            } => Some(PatternInfo {
                name: name.node.clone(),
                doc: doc.clone(),
                params: params.iter().map(|p| param_info(p, text)).collect(),
                span: name.span,
                module: module.map(String::from),
            }),
            _ => None,
        })
        .collect()
}

fn param_info(p: &Param, text: &str) -> ParamInfo {
    ParamInfo {
        name: p.name.node.clone(),
        default: p
            .default
            .as_ref()
            .and_then(|d| text.get(d.span.range()))
            .map(|t| t.split_whitespace().collect::<Vec<_>>().join(" ")),
        span: p.name.span,
    }
}

/// The loaded file a `use` path of the document (written at `at`) names, if the
/// evaluation loaded it.
pub fn module_file(doc: &Doc, path: &str, at: Span) -> Option<FileId> {
    if let Some((file, _)) = doc.evaluated.used_at.iter().find(|(_, s)| *s == at) {
        return Some(*file);
    }
    let sources = &doc.evaluated.sources;
    if path.starts_with("std/") {
        return sources
            .iter()
            .find(|(_, f)| f.path.is_none() && f.name == path)
            .map(|(id, _)| id);
    }
    let wanted = module_path(doc, path)?;
    let wanted = wanted.canonicalize().unwrap_or(wanted);
    sources
        .iter()
        .find(|(_, f)| {
            f.path
                .as_ref()
                .is_some_and(|p| p.canonicalize().unwrap_or_else(|_| p.clone()) == wanted)
        })
        .map(|(id, _)| id)
}

/// Where a relative `use` path of the document points on disk (`.carve` added when the
/// file without it does not exist), as the evaluator resolves it.
pub fn module_path(doc: &Doc, path: &str) -> Option<PathBuf> {
    if path.starts_with("std/") {
        return None;
    }
    let dir = doc
        .path
        .and_then(Path::parent)
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."));
    let mut p = dir.join(path);
    if !p.is_file() && p.extension().is_none() {
        p.set_extension("carve");
    }
    Some(p)
}

/// Every pattern the document can call: its own first, then the imported ones in the
/// order of the `use` statements (a name already present is not added again).
pub fn visible_patterns(doc: &Doc) -> Vec<PatternInfo> {
    let mut out = own_patterns(doc.program, doc.text, None);
    for s in &doc.program.items {
        let StmtKind::Use { items, path } = &s.node else {
            continue;
        };
        let Some(file) = module_file(doc, &path.node, path.span) else {
            continue;
        };
        let src = doc.evaluated.sources.get(file);
        let parsed;
        let program = match doc.evaluated.programs.iter().find(|(f, _)| *f == file) {
            Some((_, p)) => p,
            None => {
                parsed = crate::syntax::parse(file, &src.text).program;
                &parsed
            }
        };
        for p in own_patterns(program, &src.text, Some(&path.node)) {
            let wanted = match items {
                UseItems::All => true,
                UseItems::Names(names) => names.iter().any(|n| n.node == p.name),
            };
            if wanted && !out.iter().any(|o| o.name == p.name) {
                out.push(p);
            }
        }
    }
    out
}

/// The visible pattern called `name`.
pub fn find_pattern(doc: &Doc, name: &str) -> Option<PatternInfo> {
    visible_patterns(doc).into_iter().find(|p| p.name == name)
}

/// Markdown for a pattern: signature, where it comes from, doc comment.
pub fn pattern_markdown(p: &PatternInfo) -> String {
    let mut s = format!("```carve\npattern {}\n```", p.signature());
    if let Some(m) = &p.module {
        s.push_str(&format!("\nfrom `{m}`"));
    }
    if let Some(d) = &p.doc {
        s.push_str("\n\n");
        s.push_str(d.trim());
    }
    s
}
