//! `carvec skills show|plot LIB`: look inside a skill library.

use crate::library::builtin::load_named;
use crate::library::SkillLibrary;
use crate::skills::SkillModel;
use clap::{Args, Subcommand};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `carvec skills`.
#[derive(Debug, Args)]
pub struct SkillsArgs {
    /// What to do with the library.
    #[command(subcommand)]
    pub action: SkillsAction,
}

/// `carvec skills` actions.
#[derive(Debug, Subcommand)]
pub enum SkillsAction {
    /// Print a summary of a library: skills, weights, demonstrations, lengths, timing.
    #[command(
        after_help = "Examples:\n  carvec skills show default\n  carvec skills show oak.json"
    )]
    Show {
        /// A library file, or `default` for the built-in one.
        #[arg(default_value = "default")]
        library: String,
    },
    /// Draw every skill (mean ± 2σ of each degree of freedom over phase, cutting segment
    /// shaded) as an SVG.
    #[command(after_help = "Example:\n  carvec skills plot default -o skills.svg")]
    Plot {
        /// A library file, or `default` for the built-in one.
        #[arg(default_value = "default")]
        library: String,
        /// The picture to write: `.svg`, or `.png` (rendered from the SVG); `-` writes
        /// the SVG to standard output.
        #[arg(short, long)]
        output: PathBuf,
    },
}

/// Runs `carvec skills`.
pub fn run(args: &SkillsArgs) -> ExitCode {
    let name = match &args.action {
        SkillsAction::Show { library } | SkillsAction::Plot { library, .. } => library,
    };
    let lib = match load_named(name) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(1);
        }
    };
    match &args.action {
        SkillsAction::Show { .. } => {
            print!("{}", summary(&lib));
            ExitCode::SUCCESS
        }
        SkillsAction::Plot { output, .. } => {
            let svg = crate::skills::plot::plot_svg(&SkillModel::new(lib));
            match crate::cli::picture::write(output, &svg) {
                Ok(warning) => {
                    if let Some(w) = warning {
                        eprintln!("{w}");
                    }
                    if !crate::cli::output::is_stdout(output) {
                        println!("wrote {}", output.display());
                    }
                    ExitCode::SUCCESS
                }
                Err(m) => {
                    eprintln!("error: {m}");
                    ExitCode::from(2)
                }
            }
        }
    }
}

/// A readable summary of a library (also printed by `carvec learn`).
pub fn summary(lib: &SkillLibrary) -> String {
    let p = &lib.provenance;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "skill library from `{}`: {} demonstrations ({} skipped), carvec {}",
        p.demonstrations, p.demonstration_count, p.skipped, p.carvec_version
    );
    let _ = writeln!(
        s,
        "basis: L = {}, h = {:.3e}; ridge lambda = {:e}; noise: recognition {} mm, conditioning {} mm",
        lib.basis.count,
        lib.basis.width,
        lib.ridge_lambda,
        lib.noise.recognition * 1e3,
        lib.noise.conditioning * 1e3
    );
    let _ = writeln!(
        s,
        "mixture: lower bound {:.2}, {} iterations, {}",
        p.lower_bound,
        p.iterations,
        if p.converged {
            "converged"
        } else {
            "not converged"
        }
    );
    let _ = writeln!(
        s,
        "\n  {:<3} {:<16} {:>7} {:>6} {:>17} {:>13} {:>13} {:>15}",
        "#", "skill", "weight", "demos", "cut length mm", "duration s", "cut phases", "training ll"
    );
    for (k, c) in lib.components.iter().enumerate() {
        let _ = writeln!(
            s,
            "  {:<3} {:<16} {:>7.3} {:>6} {:>8.1} ± {:>5.1} {:>6.2} ± {:>4.2} {:>6.3}–{:<6.3} {:>7.1}–{:<7.1}",
            k,
            c.name,
            c.weight,
            c.demonstrations,
            c.cut_length.mean * 1e3,
            c.cut_length.std * 1e3,
            c.duration.mean,
            c.duration.std,
            c.cut_start,
            c.cut_end,
            c.training_log_likelihood.min,
            c.training_log_likelihood.max
        );
    }
    s
}
