//! `carvec lsp`: the language server, over stdio.
//!
//! Editors start it and speak the Language Server Protocol on its stdin and stdout
//! (see `docs/editors.md`); it logs to stderr. Exit code 0 after the client's
//! `shutdown` and `exit`, 1 if the client left without them.

use crate::lsp::server::{self, MotionCheck, Options};
use clap::{Args, ValueEnum};
use std::process::ExitCode;
use std::time::Duration;

/// When to run the full motion check.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MotionCheckArg {
    /// After every change whose analysis is free of errors, in the background.
    Change,
    /// When a document is opened or saved.
    Save,
    /// Never (syntax, evaluation and skill diagnostics only).
    Off,
}

/// Arguments of `carvec lsp`.
#[derive(Debug, Args)]
pub struct LspArgs {
    /// Accepted for clients that pass it; stdio is the only transport.
    #[arg(long)]
    pub stdio: bool,
    /// Quiet time (ms) after a keystroke before the document is analysed.
    #[arg(long, default_value_t = 10, value_name = "MS")]
    pub debounce_ms: u64,
    /// When to run the full motion check (travel, sampling, trajectory checks), which
    /// takes about half a second for a few hundred cuts.
    #[arg(long, value_enum, default_value_t = MotionCheckArg::Change)]
    pub motion_check: MotionCheckArg,
}

/// Runs `carvec lsp`.
pub fn run(args: LspArgs) -> ExitCode {
    let opts = Options {
        debounce: Duration::from_millis(args.debounce_ms),
        motion_check: match args.motion_check {
            MotionCheckArg::Change => MotionCheck::OnChange,
            MotionCheckArg::Save => MotionCheck::OnSave,
            MotionCheckArg::Off => MotionCheck::Off,
        },
    };
    let input = std::io::BufReader::new(std::io::stdin());
    let code = server::run(opts, input, std::io::stdout());
    ExitCode::from(code as u8)
}
