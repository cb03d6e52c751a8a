//! The `carvec` command line.
//!
//! Each subcommand lives in its own module with a clap `Args` struct and a `run`
//! function returning an exit code; this module only dispatches. Exit codes: 0 success,
//! 1 the input has errors (diagnostics were printed), 2 bad usage or I/O failure.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

pub mod output;

/// carvec: compile hand-written carving programs into robot tool paths shaped by
/// learned human carving skill.
#[derive(Debug, Parser)]
#[command(name = "carvec", version, about, long_about = None)]
#[command(after_help = "Examples:\n  carvec check examples/rope.carve\n\nDocs: docs/README.md")]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {}

/// Parses the command line, runs it and returns the process exit code.
#[allow(unreachable_code, unused_variables)]
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {}
}
