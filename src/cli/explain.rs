//! `carvec explain FILE`: why each cut is carved the way it is.
//!
//! Evaluates the program, adapts every cut ([`crate::compile::program::adapt_all`], the
//! per-cut stage without motion, so a program whose motion checks fail can still be
//! explained) and prints one row per cut: where it was written, the skill and its
//! posterior, the log-likelihood against the skill's training range, the
//! out-of-distribution flag, length, depth, the simulated groove, adjustments and
//! duration; with `--samples N`, the spread of each groove over N paths drawn from the
//! cut's posterior and its risk flags ([`crate::simulate::uncertainty`]). `--json` prints
//! [`crate::compile::explain::Explanation`] instead (schema in `docs/compile.md`).
//! Diagnostics go to stderr (JSON too, with `--message-format json`: stdout carries
//! the explanation); exit code 0 when the program has no
//! errors, 1 when it has, 2 when the file cannot be read.

use super::check::{load_with_library, print_diagnostics_to, MessageFormat, WithLibrary};
use super::table::{render, stdout_colour, Style};
use crate::compile::explain::{explain, Explanation, JointFacts};
use crate::compile::program::adapt_all;
use crate::drawing::CutOrder;
use clap::Args;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `carvec explain`.
#[derive(Debug, Args)]
pub struct ExplainArgs {
    /// The `.carve` program to explain (`-`: read it from standard input).
    pub file: PathBuf,
    /// Print the explanation as JSON (SI units: metres, radians, seconds) with each
    /// cut's scores, observations, local frame and conditioned mean weights.
    #[arg(long)]
    pub json: bool,
    /// How to print diagnostics: `human`, or `json`, one object per line (on stderr:
    /// stdout carries the explanation).
    #[arg(long, value_enum, default_value_t = MessageFormat::Human)]
    pub message_format: MessageFormat,
    #[arg(long, value_name = "ORDER", value_parser = ["program", "nearest"], help = super::check::ORDER_HELP)]
    pub order: Option<String>,
    /// Cell size (mm, 0.01 to 2) of the carving simulation that predicts each cut's
    /// groove (see docs/simulation.md).
    #[arg(long, value_name = "MM", default_value_t = crate::simulate::DEFAULT_RESOLUTION * 1e3)]
    pub resolution: f64,
    /// Draw N paths per cut (2 to 10000) from the cut's conditioned posterior, simulate
    /// each on the board as the cuts before it carved it, and show the groove's width
    /// (mean) and depth (max) as mean ± std over the draws, flagging risky cuts (see
    /// docs/simulation.md#uncertainty).
    #[arg(long, value_name = "N", value_parser = crate::simulate::uncertainty::parse_draws)]
    pub samples: Option<usize>,
    /// Seed of the draws (default 1), recorded in `--json`; the same seed gives the same
    /// figures on every run and for any number of threads.
    #[arg(long, value_name = "S", requires = "samples")]
    pub seed: Option<u64>,
}

/// Runs `carvec explain`.
pub fn run(args: ExplainArgs) -> ExitCode {
    let WithLibrary {
        mut ev,
        mut drawing,
        library: choice,
        library_name: library,
    } = match load_with_library(&args.file, args.message_format) {
        Ok(w) => w,
        Err(code) => return code,
    };
    let setup = match crate::simulate::Setup::new(&drawing.settings, args.resolution * 1e-3) {
        Ok(s) => s,
        Err(m) => {
            eprintln!("error: `--resolution`: {m}");
            return ExitCode::from(2);
        }
    };
    let seed = args
        .seed
        .unwrap_or(crate::simulate::uncertainty::DEFAULT_SEED);
    let sampling = match args
        .samples
        .map(|n| crate::simulate::uncertainty::Sampling::new(n, seed))
        .transpose()
    {
        Ok(s) => s,
        Err(m) => {
            eprintln!("error: `--samples`: {m}");
            return ExitCode::from(2);
        }
    };
    let ordered = super::check::order_cuts(&mut drawing, args.order.as_deref());
    let model = choice.model();
    let (cuts, diags) = adapt_all(&drawing, model);
    ev.diagnostics.extend(diags);
    print_diagnostics_to(&ev.diagnostics, &ev.sources, args.message_format, true);
    let mut explanation = explain(&drawing, &ev.sources, model, &library, &cuts);
    explanation.travel = Some(ordered);
    crate::simulate::report::add_grooves(
        &mut explanation,
        &cuts,
        &setup,
        sampling.map(|s| (model, s)),
    );
    super::check::print_result(
        args.json,
        &explanation,
        "explanation",
        || table(&explanation, stdout_colour()),
        &ev.diagnostics,
    )
}

/// A probability: three decimals, or one significant digit when it is tiny.
fn prob(p: f64) -> String {
    if p == 0.0 || p >= 5e-4 {
        format!("{p:.3}")
    } else {
        format!("{p:.0e}")
    }
}

/// A length in millimetres with `decimals` places, never `-0.0`.
fn mm(v: f64, decimals: usize) -> String {
    let s = format!("{:.*}", decimals, v * 1e3);
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

const HEADER: [&str; 20] = [
    "#",
    "source",
    "patterns",
    "skill",
    "p(skill)",
    "runner-up p",
    "log-lik",
    "trained min..max",
    "ood below",
    "OOD",
    "length mm",
    "depth mm",
    "groove w×d mm",
    "corners",
    "tilt deg",
    "plane mm",
    "asked",
    "time s",
    "joint margin",
    "targets",
];
const RIGHT: [bool; 20] = [
    true, false, false, false, true, false, true, true, true, false, true, true, true, false, true,
    true, false, true, false, false,
];

/// The targets column: a robot program's targets for the cut's own path and how far the
/// blended path through them strays (`37 0.031 mm 0.08°`), or `-` when not planned.
fn targets(t: &Option<crate::dialect::CutTargets>) -> String {
    t.as_ref().map_or("-".into(), |t| {
        format!(
            "{} {} mm {:.2}°",
            t.targets,
            mm(t.position_deviation, 3),
            t.orientation_deviation.to_degrees()
        )
    })
}

/// The joint column: the smallest joint margin and its joint (`j7 0.42 rad`, with `×1.25`
/// when the planner slowed the cut), the error code of a cut the arm cannot carry, or `-`.
fn joint_margin(j: &JointFacts) -> String {
    match j {
        JointFacts::Planned {
            margin,
            joint,
            slowdown,
        } => {
            let slow = if *slowdown > 1.0 {
                format!(" ×{slowdown}")
            } else {
                String::new()
            };
            format!("j{joint} {margin:.2} rad{slow}")
        }
        JointFacts::Failed { code, .. } => code.clone(),
        JointFacts::NotPlanned => "-".into(),
    }
}

/// The asked column: what a cut's `depth=` or `width=` asked and how far the groove came
/// out from it (`w 8.00 +0.003`), or `-` for a cut given its `plane_offset`.
fn asked(t: &Option<crate::simulate::target::Solved>) -> String {
    t.as_ref().map_or("-".into(), |s| {
        let k = match s.kind {
            crate::drawing::TargetKind::Depth => "d",
            crate::drawing::TargetKind::Width => "w",
        };
        format!("{k} {} {:+.3}", mm(s.target, 2), s.residual * 1e3)
    })
}

/// Where the columns of `--samples` go: after `corners`.
const SAMPLED_AT: usize = 14;
const SAMPLED: [&str; 3] = ["draws w mm", "draws d mm", "risk"];

/// The columns of `--samples` for one cut: mean width and largest depth as mean ± std
/// over the draws, and why the cut is flagged (`-`: not flagged).
fn sampled(u: &Option<crate::simulate::uncertainty::Uncertainty>) -> [String; 3] {
    u.as_ref()
        .map_or(["-".into(), "-".into(), "-".into()], |u| {
            let pm = |s: &crate::simulate::uncertainty::Spread| {
                format!("{}±{}", mm(s.mean, 2), mm(s.std, 2))
            };
            let risks: Vec<&str> = u.risks.iter().map(|r| r.word()).collect();
            [
                pm(&u.width_mean),
                pm(&u.depth_max),
                if risks.is_empty() {
                    "-".into()
                } else {
                    risks.join(",")
                },
            ]
        })
}

/// The table of `e`: a header, one row per cut, a legend and a summary.
pub fn table(e: &Explanation, colour: bool) -> String {
    let with_samples = e.simulation.as_ref().is_some_and(|s| s.sampling.is_some());
    let mut right = RIGHT.to_vec();
    let mut rows: Vec<Vec<String>> = vec![HEADER.iter().map(|s| s.to_string()).collect()];
    if with_samples {
        rows[0].splice(
            SAMPLED_AT..SAMPLED_AT,
            SAMPLED.iter().map(|s| s.to_string()),
        );
        right.splice(SAMPLED_AT..SAMPLED_AT, [true, true, false]);
    }
    for c in &e.cuts {
        let skill = e
            .skills
            .iter()
            .find(|s| s.name == c.skill)
            .expect("cuts name library skills");
        rows.push(vec![
            c.index.to_string(),
            format!("{}:{}", c.source.file, c.source.line),
            if c.call_chain.is_empty() {
                "-".into()
            } else {
                c.call_chain.join(">")
            },
            if c.forced {
                format!("{}*", c.skill)
            } else {
                c.skill.clone()
            },
            prob(c.posterior),
            c.runner_up
                .as_ref()
                .map_or("-".into(), |r| format!("{} {}", r.skill, prob(r.posterior))),
            format!("{:.1}", c.log_likelihood),
            format!("{:.1}..{:.1}", skill.training_min, skill.training_max),
            format!("{:.1}", skill.ood_threshold),
            if c.out_of_distribution { "yes" } else { "no" }.into(),
            mm(c.length, 1),
            mm(c.depth, 2),
            c.groove.as_ref().map_or("-".into(), |g| {
                format!("{}×{}", mm(g.width_max, 1), mm(g.depth_max, 2))
            }),
            c.groove
                .as_ref()
                .map_or("-".into(), super::simulate::corners),
            format!("{:.1}", c.tool_tilt.to_degrees()),
            mm(c.plane_offset, 2),
            asked(&c.target),
            format!(
                "{:.2}{}",
                c.duration,
                if c.slowed.is_some() { "+" } else { "" }
            ),
            joint_margin(&c.joints),
            targets(&c.targets),
        ]);
        if with_samples {
            let row = rows.last_mut().expect("just pushed");
            row.splice(SAMPLED_AT..SAMPLED_AT, sampled(&c.uncertainty));
        }
    }
    let ood = |r: usize| r > 0 && e.cuts[r - 1].out_of_distribution;
    let risky = |r: usize| {
        e.cuts[r - 1]
            .uncertainty
            .as_ref()
            .is_some_and(|u| !u.risks.is_empty())
    };
    let risk_column = SAMPLED_AT + 2;
    let mut out = render(&rows, &right, colour, |r, k| match (r, k) {
        (0, _) => Some(Style::Bold),
        (r, 9) if ood(r) => Some(Style::Warn),
        (r, 3) if e.cuts[r - 1].forced => Some(Style::Note),
        (r, k) if with_samples && k == risk_column && risky(r) => Some(Style::Warn),
        _ => None,
    });
    out.push_str(&summary(e));
    out
}

fn summary(e: &Explanation) -> String {
    let s = &e.summary;
    let mut out = String::new();
    let n = e.cuts.len();
    let per: Vec<String> = s
        .cuts_per_skill
        .iter()
        .map(|(name, k)| format!("{name} {k}"))
        .collect();
    let _ = writeln!(
        out,
        "{n} cut{}{}{}; {} forced (*: chosen by `skill`, not by recognition); {} out of distribution",
        if n == 1 { "" } else { "s" },
        if per.is_empty() { "" } else { ": " },
        per.join(", "),
        s.forced,
        s.out_of_distribution,
    );
    let _ = writeln!(
        out,
        "skill time {:.1} s, of it {:.1} s in the wood (travel not included); library {}",
        s.total_duration, s.total_cutting_time, e.library
    );
    if let Some(t) = &e.travel {
        let leg = |x: &crate::compile::order::TravelEstimate| {
            format!("{:.0} mm, {:.1} s", x.length * 1e3, x.time)
        };
        let _ = match t.order {
            CutOrder::Program => writeln!(
                out,
                "travel between cuts (board plane, at travel speed): {} in program order \
                 (`--order nearest` reorders to shorten it)",
                leg(&t.before)
            ),
            CutOrder::Nearest => writeln!(
                out,
                "travel between cuts (board plane, at travel speed): {} in program order, {} \
                 in order nearest ({:+.0}%)",
                leg(&t.before),
                leg(&t.after),
                if t.before.length > 0.0 {
                    (t.after.length / t.before.length - 1.0) * 100.0
                } else {
                    0.0
                }
            ),
        };
    }
    if let Some(sim) = &e.simulation {
        let _ = writeln!(
            out,
            "grooves (w×d: largest width and depth) simulated at {} mm cells with a {}: {:.1} mm³ \
             removed (`carvec simulate` for means, lengths and volumes)",
            sim.resolution * 1e3,
            super::simulate::edge_text(&sim.edge),
            sim.volume * 1e9
        );
    }
    if let Some(u) = e.simulation.as_ref().and_then(|s| s.sampling.as_ref()) {
        let risky = e
            .cuts
            .iter()
            .filter(|c| c.uncertainty.as_ref().is_some_and(|u| !u.risks.is_empty()))
            .count();
        let _ = writeln!(
            out,
            "draws: {} paths per cut from its conditioned posterior (seed {}), each simulated on \
             the board as the cuts before it leave it; w: the groove's mean width, d: its \
             largest depth, as mean±std over the draws",
            u.draws, u.seed
        );
        let _ = writeln!(
            out,
            "risk: {risky} cut{} whose std is over {:.0}% of the mean (width) or {:.0}% (depth), \
             or with a corner in the wood in {:.0}% of the draws or more, or no wood cut in {:.0}% \
             or more (docs/simulation.md#uncertainty)",
            if risky == 1 { "" } else { "s" },
            u.width_spread_limit * 100.0,
            u.depth_spread_limit * 100.0,
            u.corners_limit * 100.0,
            u.missed_limit * 100.0
        );
    }
    if s.slowed > 0 {
        let _ = writeln!(
            out,
            "{} cut{} slowed down to stay within the arm's limits (+ after the time: cutting time \
             stretched, see docs/compile.md#timing)",
            s.slowed,
            if s.slowed == 1 { "" } else { "s" },
        );
    }
    if !s.not_adapted.is_empty() {
        let list: Vec<String> = s.not_adapted.iter().map(usize::to_string).collect();
        let _ = writeln!(
            out,
            "not adapted (see the errors above): cut{} {}",
            if list.len() == 1 { "" } else { "s" },
            list.join(", ")
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_formatted_without_negative_zero() {
        assert_eq!(mm(-0.000_001, 2), "0.00");
        assert_eq!(mm(-0.005, 2), "-5.00");
        assert_eq!(prob(1.0), "1.000");
        assert_eq!(prob(0.0), "0.000");
        assert_eq!(prob(3.2e-9), "3e-9");
    }
}
