//! `carvec watch FILE -o OUT`: compile (or preview) again on every save.
//!
//! The output decides what is built: a `.svg` or `.png` is drawn as `carvec preview`
//! draws it, anything else is compiled as `carvec FILE -o OUT` compiles it (the same
//! flags, the same atomic writes: a build that fails leaves the last good output as it
//! was). The program's own files are watched, the main one and every file it `use`s
//! (found again after each build, so a new `use` is watched from then on): their
//! folders are watched with notify (inotify, FSEvents, ...), so an editor that saves by
//! writing a new file and renaming it over the old one is seen too, and the events of a
//! save are gathered for [`DEBOUNCE`] into one build.
//!
//! After each build carvec prints the diagnostics when they differ from the last
//! build's (the same mistake is not printed again on every save), then one status line:
//! `[build 3] 1 warning: rope.carve: 24 cuts, 343.1 s, ... -> rope.traj`. It runs until
//! it is stopped (Ctrl-C).

use super::check::is_stdin;
use super::compile::CompileArgs;
use super::output::is_stdout;
use super::picture;
use super::preview::PreviewArgs;
use super::report::{Report, USAGE};
use crate::diag::{json, Diagnostic};
use clap::Args;
use notify_debouncer_mini::notify::RecursiveMode;
use notify_debouncer_mini::{new_debouncer, DebounceEventResult};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::mpsc;
use std::time::Duration;

/// How long the events of one save are gathered before building: editors write a file
/// in several steps (truncate, write, rename), which should make one build.
pub const DEBOUNCE: Duration = Duration::from_millis(200);

/// Arguments of `carvec watch`: those of the compile. A `.svg` or `.png` output is
/// drawn as `carvec preview` draws it.
#[derive(Debug, Args)]
pub struct WatchArgs {
    /// The program, its output and the compile's flags.
    #[command(flatten)]
    pub compile: CompileArgs,
}

/// What one build runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Build {
    /// `carvec preview`.
    Preview,
    /// `carvec FILE -o OUT`.
    Compile,
}

/// Runs `carvec watch` until it is stopped.
pub fn run(args: WatchArgs) -> ExitCode {
    let args = args.compile;
    let (Some(file), Some(output)) = (args.file.clone(), args.output.clone()) else {
        eprintln!("error: give a program and an output: `carvec watch rope.carve -o rope.svg`");
        return ExitCode::from(USAGE);
    };
    if is_stdin(&file) {
        eprintln!(
            "error: `carvec watch` rebuilds when the program's file changes: it cannot watch \
             standard input (`-`); give a file"
        );
        return ExitCode::from(USAGE);
    }
    if is_stdout(&output) {
        eprintln!(
            "error: `carvec watch` rewrites its output on every save: give a file name, not \
             `-o -`"
        );
        return ExitCode::from(USAGE);
    }
    if !file.is_file() {
        eprintln!("error: cannot read `{}`: not a file", file.display());
        return ExitCode::from(USAGE);
    }
    let build = if output
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"))
        || picture::kind_of(&output) == picture::Kind::Png
    {
        Build::Preview
    } else {
        Build::Compile
    };
    let preview = PreviewArgs {
        file: file.clone(),
        output: output.clone(),
        message_format: args.message_format,
        no_grooves: false,
    };
    let once = || match build {
        Build::Preview => super::preview::build(&preview),
        Build::Compile => super::compile::build(&args),
    };
    let (tx, rx) = mpsc::channel::<DebounceEventResult>();
    let mut debouncer = match new_debouncer(DEBOUNCE, tx) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: cannot watch files: {e}");
            return ExitCode::from(USAGE);
        }
    };
    let mut watched = Watched::default();
    let mut last: Option<String> = None;
    // What the files held when the build started (a file an editor was still writing
    // when a build read it is seen to change again afterwards).
    let mut read = watched.contents();
    let mut report = once();
    for n in 1.. {
        let key = shown_key(&report.diagnostics, &report);
        let changed = last.as_ref() != Some(&key);
        if changed {
            report.print_diagnostics(args.message_format, false);
        }
        for line in &report.errors {
            eprintln!("{line}");
        }
        eprintln!("{}", status(n, &report, &output, changed));
        last = Some(key);
        let mut files: Vec<PathBuf> = report.files.clone();
        files.push(file.clone());
        if let Err(e) = watched.update(&files, debouncer.watcher()) {
            eprintln!("error: cannot watch `{}`: {e}", e.path.display());
            return ExitCode::from(USAGE);
        }
        if n == 1 {
            let others = watched.files.len().saturating_sub(1);
            eprintln!(
                "watching `{}`{} for changes (Ctrl-C to stop)",
                file.display(),
                match others {
                    0 => String::new(),
                    1 => " and 1 file it uses".to_string(),
                    k => format!(" and {k} files it uses"),
                }
            );
        }
        // A save that changed nothing (or a second event of the same save) builds
        // nothing. Files first found by this build count as read now.
        let mut seen = std::mem::take(&mut read);
        for (f, bytes) in watched.contents() {
            seen.entry(f).or_insert(bytes);
        }
        loop {
            if !wait_for_change(&rx, &watched) {
                return ExitCode::from(USAGE);
            }
            let now = watched.contents();
            if now != seen {
                read = now;
                break;
            }
        }
        report = once();
    }
    ExitCode::from(USAGE)
}

/// Blocks until one of the watched files changed; false when the watcher stopped.
fn wait_for_change(rx: &mpsc::Receiver<DebounceEventResult>, watched: &Watched) -> bool {
    loop {
        let Ok(events) = rx.recv() else {
            return false;
        };
        let mut hit = matches!(&events, Ok(list) if list.iter().any(|e| watched.covers(&e.path)));
        if let Err(e) = &events {
            eprintln!("warning: the file watcher: {e}");
        }
        // Gather what else arrived meanwhile into the same build.
        while let Ok(more) = rx.try_recv() {
            hit |= matches!(&more, Ok(list) if list.iter().any(|e| watched.covers(&e.path)));
        }
        if hit {
            return true;
        }
    }
}

/// The watched files (absolute, folders resolved) and the folders watched for them.
#[derive(Debug, Default)]
struct Watched {
    files: BTreeSet<PathBuf>,
    folders: BTreeSet<PathBuf>,
}

/// A path that could not be watched.
#[derive(Debug)]
struct WatchError {
    path: PathBuf,
    error: notify_debouncer_mini::notify::Error,
}

impl std::fmt::Display for WatchError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.error)
    }
}

impl Watched {
    /// Watches the folders of `files` that are not watched yet.
    fn update(
        &mut self,
        files: &[PathBuf],
        watcher: &mut dyn notify_debouncer_mini::notify::Watcher,
    ) -> Result<(), WatchError> {
        for f in files {
            let Some(abs) = resolved(f) else { continue };
            let Some(folder) = abs.parent().map(Path::to_path_buf) else {
                continue;
            };
            if !self.folders.contains(&folder) {
                watcher
                    .watch(&folder, RecursiveMode::NonRecursive)
                    .map_err(|error| WatchError {
                        path: folder.clone(),
                        error,
                    })?;
                self.folders.insert(folder);
            }
            self.files.insert(abs);
        }
        Ok(())
    }

    /// The bytes of every watched file (`None` for one that cannot be read now).
    fn contents(&self) -> BTreeMap<PathBuf, Option<Vec<u8>>> {
        self.files
            .iter()
            .map(|f| (f.clone(), std::fs::read(f).ok()))
            .collect()
    }

    /// True when an event at `path` is about a watched file.
    fn covers(&self, path: &Path) -> bool {
        self.files.contains(path) || resolved(path).is_some_and(|p| self.files.contains(&p))
    }
}

/// `path` made absolute with its folder resolved (links, `..`), the file name kept (the
/// file itself may be missing for a moment while an editor saves).
fn resolved(path: &Path) -> Option<PathBuf> {
    let name = path.file_name()?;
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    Some(std::fs::canonicalize(folder).ok()?.join(name))
}

/// What the diagnostics of a build say, to tell whether they changed: their JSON lines
/// (position, message, labels, help), and the error lines.
fn shown_key(diags: &[Diagnostic], report: &Report) -> String {
    let mut key = json::render_lines(diags, &report.sources);
    for e in &report.errors {
        key.push_str(e);
        key.push('\n');
    }
    key
}

/// The status line of build `n`.
fn status(n: usize, report: &Report, output: &Path, changed: bool) -> String {
    let errors = report.diagnostics.iter().filter(|d| d.is_error()).count();
    let warnings = report.diagnostics.len() - errors;
    let plural = |k: usize, what: &str| format!("{k} {what}{}", if k == 1 { "" } else { "s" });
    let mut counts = match (errors, warnings) {
        (0, 0) => "ok".to_string(),
        (0, w) => plural(w, "warning"),
        (e, 0) => plural(e, "error"),
        (e, w) => format!("{}, {}", plural(e, "error"), plural(w, "warning")),
    };
    if !changed && errors + warnings > 0 {
        counts.push_str(" (as before)");
    }
    match &report.summary {
        Some(s) => format!("[build {n}] {counts}: {s}"),
        None if output.exists() => format!(
            "[build {n}] {counts}: nothing written, `{}` is kept as it was",
            output.display()
        ),
        None => format!("[build {n}] {counts}: nothing written"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn status_lines_count_and_say_what_was_kept() {
        let mut r = Report {
            summary: Some("a.carve: 1 cuts -> o.traj".into()),
            ..Report::default()
        };
        assert_eq!(
            status(1, &r, Path::new("o.traj"), true),
            "[build 1] ok: a.carve: 1 cuts -> o.traj"
        );
        r.summary = None;
        let span = crate::span::Span::default();
        r.diagnostics = vec![
            Diagnostic::error(crate::diag::codes::UNKNOWN_VARIABLE, span, "x"),
            Diagnostic::warning(crate::diag::codes::UNKNOWN_VARIABLE, span, "y"),
        ];
        assert_eq!(
            status(2, &r, Path::new("/nonexistent/o.traj"), false),
            "[build 2] 1 error, 1 warning (as before): nothing written"
        );
    }
}
