//! When carvec colours what it prints: `--color auto|always|never` and `NO_COLOR`.
//!
//! `--color` is a global flag, read once by [`crate::cli::main`] and kept here for the
//! whole run. `auto` (the default) colours a stream only when it is a terminal and the
//! environment has no non-empty `NO_COLOR` (<https://no-color.org>); `always` and `never`
//! are the user's explicit choice and win over both.

use clap::ValueEnum;
use std::io::IsTerminal;
use std::sync::OnceLock;

/// The `--color` flag.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum ColorChoice {
    /// Colour on a terminal, unless `NO_COLOR` is set.
    #[default]
    Auto,
    /// Always colour, even into a file or a pipe.
    Always,
    /// Never colour.
    Never,
}

static CHOICE: OnceLock<ColorChoice> = OnceLock::new();

/// Keeps the run's choice (the first call wins; later ones are ignored).
pub fn set(choice: ColorChoice) {
    let _ = CHOICE.set(choice);
}

/// The run's choice (`auto` when none was set, as in library use).
pub fn choice() -> ColorChoice {
    CHOICE.get().copied().unwrap_or_default()
}

/// Whether `NO_COLOR` asks for no colour: set and not empty.
pub fn no_color_env() -> bool {
    std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty())
}

/// Whether to colour a stream that `is_terminal` or not, under `choice`.
pub fn decide(choice: ColorChoice, is_terminal: bool, no_color: bool) -> bool {
    match choice {
        ColorChoice::Always => true,
        ColorChoice::Never => false,
        ColorChoice::Auto => is_terminal && !no_color,
    }
}

/// Whether to colour what goes to stderr (diagnostics, status lines).
pub fn stderr() -> bool {
    decide(choice(), std::io::stderr().is_terminal(), no_color_env())
}

/// Whether to colour what goes to stdout (tables).
pub fn stdout() -> bool {
    decide(choice(), std::io::stdout().is_terminal(), no_color_env())
}

/// `args` with every `--color WHEN` (or `--color=WHEN`) moved to the end: the default
/// command's arguments conflict with subcommands, which made clap refuse the global
/// flag before a subcommand (`carvec --color never check x.carve`).
pub fn hoist(args: Vec<std::ffi::OsString>) -> Vec<std::ffi::OsString> {
    let mut rest = Vec::with_capacity(args.len());
    let mut moved = Vec::new();
    let mut it = args.into_iter();
    while let Some(a) = it.next() {
        if a == "--" {
            rest.push(a);
            rest.extend(it.by_ref());
            break;
        }
        if a == "--color" {
            moved.push(a);
            moved.extend(it.next());
        } else if a.to_str().is_some_and(|s| s.starts_with("--color=")) {
            moved.push(a);
        } else {
            rest.push(a);
        }
    }
    rest.extend(moved);
    rest
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn color_flags_move_to_the_end() {
        let os = |v: &[&str]| -> Vec<std::ffi::OsString> { v.iter().map(Into::into).collect() };
        assert_eq!(
            hoist(os(&[
                "carvec",
                "--color",
                "never",
                "check",
                "x",
                "--color=always"
            ])),
            os(&["carvec", "check", "x", "--color", "never", "--color=always"])
        );
        assert_eq!(
            hoist(os(&["carvec", "--", "--color"])),
            os(&["carvec", "--", "--color"])
        );
    }

    #[test]
    fn explicit_choices_win_over_the_terminal_and_no_color() {
        for (term, no) in [(false, false), (false, true), (true, false), (true, true)] {
            assert!(decide(ColorChoice::Always, term, no));
            assert!(!decide(ColorChoice::Never, term, no));
            assert_eq!(decide(ColorChoice::Auto, term, no), term && !no);
        }
    }
}
