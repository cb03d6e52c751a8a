//! `carvec fmt FILE...`: rewrite programs in the canonical layout.
//!
//! Each file is parsed and, when it has no syntax errors, rewritten in place through a
//! temporary file in the same folder renamed over it (a crash leaves the old file or the
//! new one, never half of one; the file keeps its permissions). A file that is already
//! formatted is not touched. A file with syntax errors is never formatted: its
//! diagnostics are printed and the exit code is 1. `--check` writes nothing and lists
//! the files that would change (exit 1 if any), or with `--diff` a unified diff of the
//! changes. `-` formats standard input to standard output. The style is in `docs/language/formatting.md`.

use super::check::{print_diagnostic_list, print_stdout, MessageFormat};
use crate::input::{read_bounded, MAX_SOURCE_BYTES};
use crate::span::{SourceFile, SourceMap};
use crate::syntax::format::format;
use clap::Args;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `carvec fmt`.
#[derive(Debug, Args)]
pub struct FmtArgs {
    /// The `.carve` files to format in place; `-` reads a program from standard input
    /// and writes it formatted to standard output.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Write nothing: list the files that are not formatted (one per line, on stdout)
    /// and exit with 1 if there is any.
    #[arg(long)]
    pub check: bool,
    /// With `--check`, print what would change as a unified diff instead of the names.
    #[arg(long, requires = "check")]
    pub diff: bool,
}

/// What happened to one file.
enum Outcome {
    Unchanged,
    Changed,
    /// Syntax errors (printed) or an I/O error (printed).
    Failed {
        usage: bool,
    },
}

/// Runs `carvec fmt`.
pub fn run(args: FmtArgs) -> ExitCode {
    let mut changed = false;
    let mut errors = false;
    let mut io_errors = false;
    for file in &args.files {
        match one(file, &args) {
            Outcome::Unchanged => {}
            Outcome::Changed => changed = true,
            Outcome::Failed { usage } => {
                errors = true;
                io_errors |= usage;
            }
        }
    }
    if io_errors {
        ExitCode::from(2)
    } else if errors || (args.check && changed) {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

fn one(file: &Path, args: &FmtArgs) -> Outcome {
    let stdin = file.as_os_str() == "-";
    let name = if stdin {
        "<stdin>".to_string()
    } else {
        file.display().to_string()
    };
    let bytes = if stdin {
        let mut buf = Vec::new();
        std::io::stdin()
            .lock()
            .take(MAX_SOURCE_BYTES + 1)
            .read_to_end(&mut buf)
            .map(|_| buf)
            .map_err(|e| e.to_string())
            .and_then(|b| {
                if b.len() as u64 > MAX_SOURCE_BYTES {
                    Err(crate::input::ReadError::TooLarge {
                        max: MAX_SOURCE_BYTES,
                    }
                    .to_string())
                } else {
                    Ok(b)
                }
            })
    } else {
        read_bounded(file, MAX_SOURCE_BYTES).map_err(|e| e.to_string())
    };
    let text = match bytes.map(String::from_utf8) {
        Ok(Ok(t)) => t,
        Ok(Err(_)) => {
            eprintln!("error: cannot format `{name}`: it is not UTF-8 text");
            return Outcome::Failed { usage: true };
        }
        Err(e) => {
            eprintln!("error: cannot read `{name}`: {e}");
            return Outcome::Failed { usage: true };
        }
    };
    let formatted = match format(&text) {
        Ok(f) => f,
        Err(diags) => {
            let mut sources = SourceMap::new();
            let path = (!stdin).then(|| file.to_path_buf());
            let body = text.strip_prefix('\u{feff}').unwrap_or(&text);
            sources.add(SourceFile::new(name.clone(), path, body));
            print_diagnostic_list(&diags, &sources, MessageFormat::Human);
            eprintln!("error: `{name}` has syntax errors; it was not formatted");
            return Outcome::Failed { usage: false };
        }
    };
    let changed = formatted != text;
    if args.check {
        if changed && args.diff {
            let diff = similar::TextDiff::from_lines(&text, &formatted);
            let unified = diff.unified_diff().header(&name, &name).to_string();
            print_stdout(&unified);
        } else if changed {
            print_stdout(&format!("{name}\n"));
        }
    } else if stdin {
        print_stdout(&formatted);
    } else if changed {
        if let Err(e) = write_atomically(file, &formatted) {
            eprintln!("error: cannot write `{name}`: {e}");
            return Outcome::Failed { usage: true };
        }
    }
    if changed {
        Outcome::Changed
    } else {
        Outcome::Unchanged
    }
}

/// Replaces `file` by `text`: a temporary file beside it, renamed over it.
fn write_atomically(file: &Path, text: &str) -> std::io::Result<()> {
    let dir = match file.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let perms = std::fs::metadata(file)?.permissions();
    let mut tmp = tempfile::NamedTempFile::new_in(dir)?;
    tmp.write_all(text.as_bytes())?;
    tmp.as_file().sync_all()?;
    std::fs::set_permissions(tmp.path(), perms)?;
    tmp.persist(file).map_err(|e| e.error)?;
    Ok(())
}
