//! The `carvec` command line.
//!
//! Each subcommand lives in its own module with a clap `Args` struct and a `run`
//! function returning an exit code; this module only dispatches. Exit codes: 0 success,
//! 1 the input has errors (diagnostics were printed), 2 bad usage or I/O failure.

use clap::{Parser, Subcommand};
use std::process::ExitCode;

pub mod board_picture;
pub mod check;
pub mod color;
pub mod compile;
pub mod cuts;
pub mod demos;
pub mod explain;
pub mod fmt;
pub mod import;
pub mod learn;
pub mod lsp;
pub mod output;
pub mod picture;
pub mod preview;
pub mod report;
pub mod simulate;
pub mod skills;
pub mod suggest;
pub mod table;
pub mod watch;

/// carvec: compile hand-written carving programs into robot tool paths shaped by
/// learned human carving skill.
#[derive(Debug, Parser)]
#[command(name = "carvec", version, about, long_about = None)]
#[command(args_conflicts_with_subcommands = true)]
#[command(after_help = "Examples, one per command:\n  \
    carvec examples/rope.carve -o rope.traj                compile (the default command)\n  \
    carvec compile examples/rope.carve -o rope.csv --rate 50  the same, as CSV at 50 Hz\n  \
    carvec examples/rope.carve -o rope.script              a robot program: URScript (.script),\n  \
    \x20                                                      KUKA KRL (.src + .dat), ABB RAPID (.mod),\n  \
    \x20                                                      franky (.py), ROS 2 JointTrajectory (.yaml)\n  \
    carvec check examples/rope.carve                       would it compile? every error and warning\n  \
    carvec check examples/rope.carve --front-end           parse and evaluation only, fast\n  \
    carvec check examples/rope.carve --message-format json one JSON diagnostic per line\n  \
    carvec cuts examples/rope.carve                        table of the lowered cuts\n  \
    carvec cuts examples/rope.carve --json                 the drawing with sampled observations\n  \
    carvec explain examples/rope.carve                     per cut: skill, posterior, depth, time\n  \
    carvec explain examples/rope.carve --json              the same with observations, frames, weights\n  \
    carvec explain examples/rope.carve --samples 100       each groove's spread over 100 paths drawn\n  \
    \x20                                                      from its posterior, risky cuts flagged\n  \
    carvec simulate examples/rope.carve                    per cut: groove length, width, depth, volume\n  \
    carvec simulate examples/rope.carve --json             the same as JSON (--resolution 0.05 for finer cells)\n  \
    carvec simulate examples/rope.carve -o rope.png        the carved board: shaded relief, to scale\n  \
    \x20                                                      (light: NW, 315° at 45°; --picture depth)\n  \
    carvec preview examples/rope.carve -o rope.svg         top and side view of what will be carved,\n  \
    \x20                                                      each groove outlined (--no-grooves: faster)\n  \
    carvec preview examples/rope.carve -o rope.png         the same as a PNG picture\n  \
    carvec watch examples/rope.carve -o rope.svg           preview (or compile) again on every save\n  \
    carvec demos synth --seed 7 -o demos/                  generate the synthetic demonstrations\n  \
    carvec learn stdlib/demos/synthetic -o oak.json        learn a skill library from demonstrations\n  \
    carvec skills show default                             the skills of the built-in library\n  \
    carvec skills plot default -o skills.svg               draw them (mean ± 2σ over phase)\n  \
    carvec lsp                                             language server for editors (stdio)\n  \
    carvec fmt examples/rope.carve                         rewrite in the canonical layout (--check: list)\n  \
    carvec import examples/drawing.svg -o drawing.carve    an SVG drawing as a program (--board 300x200)\n\n\
    Conventions: `-` as the program reads standard input, `-o -` writes to standard output;\n\
    --color auto|always|never (and NO_COLOR) for diagnostics; --message-format json on every\n\
    command that reports diagnostics. Docs: docs/compile.md#the-command-line\n\n\
    Language: cuts are `line`, `arc`, `polyline`, `circle`, `bezier` and `text` (lettering in\n\
    a single-stroke font: `cut text \"OLA\" height=50mm at=(x, y)`); a long or closed\n\
    shape is carved as skill-sized strokes that overlap by 5 mm; lists loop (`for p in [...]`)\n\
    and index (`pts[i]`). Docs: docs/language/ (geometry.md#shapes-and-strokes, geometry.md#text)\n\n\
    Cut order: `travel order=nearest` (or `--order nearest` on compile and explain) reorders the\n\
    cuts to shorten the travel, keeping the order of cuts that cross or touch; `explain` prints\n\
    the travel before and after. Docs: docs/travel-and-checks.md#cut-order\n\n\
    Exit codes: 0 ok, 1 the program has errors, 2 usage or I/O errors. Docs: docs/README.md\n\
    Limits on input (nesting 64, files 4 MiB, 100 messages printed, ...): docs/limits.md")]
pub struct Cli {
    /// What to do; without a command, compile `FILE -o OUT`.
    #[command(subcommand)]
    pub command: Option<Command>,
    /// The default command: compile a program.
    #[command(flatten)]
    pub compile: compile::CompileArgs,
    /// When to colour diagnostics and tables: `auto` (the default: on a terminal,
    /// unless `NO_COLOR` is set), `always` or `never`.
    // No default value: a global flag's default in a subcommand would hide the value
    // given before the subcommand.
    #[arg(long, global = true, value_enum, value_name = "WHEN")]
    pub color: Option<color::ColorChoice>,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Compile a program to a robot trajectory (the default command).
    /// Example: `carvec compile rope.carve -o rope.traj`
    Compile(compile::CompileArgs),
    /// Say whether a program would compile: run the whole compile (recognition, joints,
    /// every check) without writing, and report its diagnostics (exit 1 on errors);
    /// `--front-end` stops after parse and evaluation, fast.
    /// Example: `carvec check rope.carve`
    Check(check::CheckArgs),
    /// Print the lowered cuts of a program as a table, or the drawing as JSON: one row
    /// per stroke (a long or closed shape is split into skill-sized strokes).
    /// Example: `carvec cuts rope.carve --json`
    Cuts(cuts::CutsArgs),
    /// Explain each cut: skill, posterior, log-likelihood against the training range,
    /// depth, adjustments, duration, the simulated groove, and the arm's smallest joint
    /// margin (or the error that stops it) (`--json` for tools); `--samples N` draws N
    /// paths per cut from its posterior and shows how sure its groove is.
    /// Example: `carvec explain rope.carve`
    Explain(explain::ExplainArgs),
    /// Demonstration sets: `carvec demos synth` generates the synthetic one.
    /// Example: `carvec demos synth --seed 7 -o demos/`
    Demos(demos::DemosArgs),
    /// Learn a skill library from a folder of demonstrations.
    /// Example: `carvec learn demos/ -o oak.json`
    Learn(Box<learn::LearnArgs>),
    /// Format programs in place in the canonical layout, keeping every comment; files
    /// with syntax errors are refused; `--check` lists the files that would change
    /// (exit 1); `-` formats stdin to stdout (see docs/language/formatting.md).
    /// Example: `carvec fmt rope.carve`
    Fmt(fmt::FmtArgs),
    /// Turn an SVG drawing (Inkscape's, or any) into a carve program to edit: one `cut`
    /// per path (transforms and units honoured), scaled to fit the board (`--board`,
    /// `--margin`, or `--scale`), y up; carvec splits each into skill-sized strokes (see
    /// docs/import.md).
    /// Example: `carvec import drawing.svg -o drawing.carve`
    Import(import::ImportArgs),
    /// Run the language server on stdin/stdout, for editors (see docs/editors.md).
    /// Example: `carvec lsp`
    Lsp(lsp::LspArgs),
    /// Draw what a program will carve as an SVG: top view to scale with each cut's
    /// simulated groove outlined (`--no-grooves` to leave them out), depth and tool angle
    /// along each cut; failing cuts marked red.
    /// Example: `carvec preview rope.carve -o rope.svg`
    Preview(preview::PreviewArgs),
    /// Simulate the carving: sweep each cut's edge (the `tool` statement's gouge,
    /// chisel or V-tool) along its path through a heightmap of the board, in the order
    /// carved, and measure every groove as the study did: length, width and depth (mean
    /// and max), volume, and where the edge's corners were in the wood (`--json` for
    /// tools); `-o board.png` also draws the carved board to scale, a shaded relief lit
    /// from the north-west (azimuth 315°, altitude 45°) or a depth map (`--picture
    /// depth`) (see docs/simulation.md).
    /// Example: `carvec simulate rope.carve`
    Simulate(simulate::SimulateArgs),
    /// Show or plot a skill library.
    /// Example: `carvec skills plot default -o skills.svg`
    Skills(skills::SkillsArgs),
    /// Compile (or, for a `.svg` or `.png` output, preview) again on every save of the
    /// program or a file it uses, printing the diagnostics when they change.
    /// Example: `carvec watch rope.carve -o rope.svg`
    Watch(watch::WatchArgs),
}

/// Parses the command line, runs it and returns the process exit code.
pub fn main() -> ExitCode {
    let args = color::hoist(std::env::args_os().collect());
    let cmd = <Cli as clap::CommandFactory>::command();
    let names: Vec<&str> = cmd.get_subcommands().map(|c| c.get_name()).collect();
    if let Some(message) = suggest::misspelt_command(&args, &names) {
        eprintln!("{message}");
        return ExitCode::from(2);
    }
    let cli = Cli::parse_from(args);
    color::set(cli.color.unwrap_or_default());
    match cli.command {
        None => compile::run(cli.compile),
        Some(Command::Compile(args)) => compile::run(args),
        Some(Command::Check(args)) => check::run(args),
        Some(Command::Cuts(args)) => cuts::run(args),
        Some(Command::Demos(args)) => demos::run(args),
        Some(Command::Explain(args)) => explain::run(args),
        Some(Command::Learn(args)) => learn::run(&args),
        Some(Command::Fmt(args)) => fmt::run(args),
        Some(Command::Import(args)) => import::run(args),
        Some(Command::Lsp(args)) => lsp::run(args),
        Some(Command::Preview(args)) => preview::run(args),
        Some(Command::Simulate(args)) => simulate::run(args),
        Some(Command::Skills(args)) => skills::run(&args),
        Some(Command::Watch(args)) => watch::run(args),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn help_lists_every_command_with_an_example() {
        let cmd = Cli::command();
        let after = cmd.get_after_help().expect("examples").to_string();
        for sub in cmd.get_subcommands() {
            let name = sub.get_name();
            assert!(
                after.contains(&format!("carvec {name} ")),
                "`carvec --help` has no example of `{name}`"
            );
            let about = sub.get_about().expect("an about").to_string();
            assert!(
                about.contains("Example: `carvec"),
                "`{name}` about: {about}"
            );
        }
    }
}
