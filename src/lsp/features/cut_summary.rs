//! The compile's facts about the cuts one statement produced, as hover markdown.
//!
//! A `cut` statement draws one cut, or many when it stands in a loop or a pattern that
//! is called several times; a pattern call draws every cut of the pattern's body. One
//! cut is shown in full (skill, posterior, log-likelihood against the skill's training
//! range, length, depth, tilt, plane offset); many are summarised (skills with counts,
//! ranges of the figures, how many are out of distribution) with the first few listed.

use super::facts::CutFacts;
use crate::eval::value::fmt_float;
use crate::span::Span;

/// How many cuts of a many-cut statement are listed one by one.
pub const LISTED: usize = 5;

/// `v` with at most `decimals` decimals, without trailing zeros.
fn short(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    fmt_float(s.parse().unwrap_or(v))
}

fn mm(v: f64) -> String {
    format!("{} mm", short(v * 1e3, 2))
}

fn deg(v: f64) -> String {
    format!("{}°", short(v.to_degrees(), 2))
}

fn prob(v: f64) -> String {
    format!("{v:.3}")
}

fn span_of<T: PartialOrd + Copy>(vals: impl Iterator<Item = T>) -> Option<(T, T)> {
    vals.fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((if v < lo { v } else { lo }, if v > hi { v } else { hi })),
    })
}

fn range_text(lo: f64, hi: f64, f: fn(f64) -> String) -> String {
    if (hi - lo).abs() < 1e-9 {
        f(lo)
    } else {
        format!("{} to {}", f(lo), f(hi))
    }
}

/// The cuts a `cut` statement at `span` drew.
pub fn cuts_of_cut(cuts: &[CutFacts], span: Span) -> Vec<&CutFacts> {
    cuts.iter().filter(|c| c.span == span).collect()
}

/// The cuts a pattern call statement at `span` drew (directly or through nested calls).
pub fn cuts_of_call(cuts: &[CutFacts], span: Span) -> Vec<&CutFacts> {
    cuts.iter().filter(|c| c.chain.contains(&span)).collect()
}

fn skill_text(c: &CutFacts) -> String {
    let how = if c.forced {
        match &c.recognised {
            Some(r) => format!("chosen by `skill`; recognised as `{r}`"),
            None => "chosen by `skill`".to_string(),
        }
    } else {
        "recognised".to_string()
    };
    format!("`{}` ({how}, posterior {})", c.skill, prob(c.posterior))
}

/// Full markdown for one cut.
pub fn one_cut(c: &CutFacts) -> String {
    let ood = if c.out_of_distribution {
        " · **out of distribution** (`W0701`)"
    } else {
        ""
    };
    format!(
        "**cut {}** · skill {}\n\n\
         - log-likelihood {:.1} (training cuts {:.1} to {:.1}){ood}\n\
         - length {} · depth {} · tool_tilt {} · plane_offset {}{}",
        c.index + 1,
        skill_text(c),
        c.log_likelihood,
        c.typical.0,
        c.typical.1,
        mm(c.length),
        mm(c.depth),
        deg(c.tilt),
        mm(c.plane_offset),
        c.target.map_or(String::new(), |t| format!(
            " (solved for {} {})",
            t.kind.name(),
            mm(t.value)
        )),
    )
}

/// Summary markdown for several cuts (`what` names their source: "this statement").
pub fn many_cuts(cuts: &[&CutFacts], what: &str) -> String {
    let mut skills: Vec<(&str, usize)> = Vec::new();
    for c in cuts {
        match skills.iter_mut().find(|(s, _)| *s == c.skill) {
            Some((_, n)) => *n += 1,
            None => skills.push((&c.skill, 1)),
        }
    }
    let skills: Vec<String> = skills.iter().map(|(s, n)| format!("`{s}` ×{n}")).collect();
    let post = span_of(cuts.iter().map(|c| c.posterior)).unwrap_or((0.0, 0.0));
    let ll = span_of(cuts.iter().map(|c| c.log_likelihood)).unwrap_or((0.0, 0.0));
    let len = span_of(cuts.iter().map(|c| c.length)).unwrap_or((0.0, 0.0));
    let depth = span_of(cuts.iter().map(|c| c.depth)).unwrap_or((0.0, 0.0));
    let tilt = span_of(cuts.iter().map(|c| c.tilt)).unwrap_or((0.0, 0.0));
    let off = span_of(cuts.iter().map(|c| c.plane_offset)).unwrap_or((0.0, 0.0));
    let ood = cuts.iter().filter(|c| c.out_of_distribution).count();
    let mut s = format!(
        "**{} cuts** from {what}\n\n\
         - skills {}; posterior {}\n\
         - log-likelihood {:.1} to {:.1}{}\n\
         - length {} · depth {} · tool_tilt {} · plane_offset {}\n",
        cuts.len(),
        skills.join(", "),
        range_text(post.0, post.1, prob),
        ll.0,
        ll.1,
        if ood > 0 {
            format!(" · **{ood} out of distribution** (`W0701`)")
        } else {
            String::new()
        },
        range_text(len.0, len.1, mm),
        range_text(depth.0, depth.1, mm),
        range_text(tilt.0, tilt.1, deg),
        range_text(off.0, off.1, mm),
    );
    s.push('\n');
    for c in cuts.iter().take(LISTED) {
        s.push_str(&format!(
            "cut {}: `{}` {} · {} · depth {}{}  \n",
            c.index + 1,
            c.skill,
            prob(c.posterior),
            mm(c.length),
            mm(c.depth),
            if c.out_of_distribution { " · OOD" } else { "" }
        ));
    }
    if cuts.len() > LISTED {
        s.push_str(&format!("… and {} more", cuts.len() - LISTED));
    }
    s.trim_end().to_string()
}

/// Markdown for the cuts of a statement, or why there are none to show.
pub fn describe(cuts: &[&CutFacts], what: &str, has_errors: bool) -> String {
    match cuts {
        [] if has_errors => {
            "no skill facts while the program has errors (they come from the compile)".into()
        }
        [] => format!("{what} drew no cut"),
        [one] => one_cut(one),
        many => many_cuts(many, what),
    }
}
