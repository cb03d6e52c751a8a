//! The skill library a document uses, for skill-name completion and hovers.
//!
//! The document's `skills` statement decides: `skills default` (or none) is the
//! built-in library, `skills "oak.json"` a library file next to the document. The
//! evaluated drawing has the resolved choice; while the program has errors the
//! statement itself is read. A library file that does not load gives no names (the
//! diagnostics say why).

use super::Doc;
use crate::drawing::SkillsChoice;
use crate::library::builtin::builtin;
use crate::library::{load_library, SkillLibrary};
use crate::syntax::ast::{SkillsSource, StmtKind};
use std::borrow::Cow;
use std::path::{Path, PathBuf};

/// The library the document's `skills` statement names, if it loads.
pub fn library(doc: &Doc) -> Option<Cow<'static, SkillLibrary>> {
    let file = match doc.evaluated.drawing.as_ref().map(|d| &d.settings.skills) {
        Some(SkillsChoice::Default) => None,
        Some(SkillsChoice::File { path, .. }) => Some(path.clone()),
        None => doc.program.items.iter().find_map(|s| match &s.node {
            StmtKind::Skills(SkillsSource::File(p)) => Some(
                doc.path
                    .and_then(Path::parent)
                    .map(Path::to_path_buf)
                    .unwrap_or_else(|| PathBuf::from("."))
                    .join(&p.node),
            ),
            _ => None,
        }),
    };
    match file {
        None => Some(Cow::Borrowed(builtin())),
        Some(p) => load_library(&p).ok().map(Cow::Owned),
    }
}

/// The names of the library's skills, in library order.
pub fn skill_names(doc: &Doc) -> Vec<String> {
    library(doc)
        .map(|l| l.components.iter().map(|c| c.name.clone()).collect())
        .unwrap_or_default()
}

/// Markdown for the skill `name` of the document's library.
pub fn skill_markdown(doc: &Doc, name: &str) -> Option<String> {
    let summary = skill_summary(doc, name)?;
    Some(format!("**`{name}`** (skill): {summary}"))
}

/// One line on the skill `name` of the document's library: its demonstrations, weight,
/// cut lengths and training log-likelihoods.
pub fn skill_summary(doc: &Doc, name: &str) -> Option<String> {
    let lib = library(doc)?;
    let c = lib.components.iter().find(|c| c.name == name)?;
    Some(format!(
        "{} demonstrations, mixture weight {:.2}; cuts {:.0} ± {:.0} mm long, \
         training log-likelihood {:.1} to {:.1}",
        c.demonstrations,
        c.weight,
        c.cut_length.mean * 1e3,
        c.cut_length.std * 1e3,
        c.training_log_likelihood.min,
        c.training_log_likelihood.max
    ))
}
