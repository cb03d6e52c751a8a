//! The out-of-distribution test (W0701, `compile::ood`) is monotone in how far a cut's
//! length lies outside the demonstrated lengths of the skill that recognised it: once a
//! length is flagged, every length farther out on the same side is flagged too, whatever
//! its log-likelihood; and end to end, a line or an arc shorter than every skill's
//! shortest demonstration (divided by 1 + the tolerance) or longer than every skill's
//! longest (times it) gets W0701, whichever skill recognises it. Before, a 5 mm line
//! scored inside `arc_cw`'s training log-likelihoods and passed. (A program carves a
//! cut that long as several strokes; the end-to-end tests join them back into one.)

use carvec::compile::ood::{
    assess, beyond, length_distance, Shape, LENGTH_TOLERANCE, SWEEP_TOLERANCE,
};
use carvec::compile::program::adapt_all;
use carvec::drawing::Drawing;
use carvec::eval::evaluate_source;
use carvec::geom::Curve;
use carvec::library::builtin::builtin_model;
use proptest::prelude::*;

/// The drawing's strokes joined back into the one line or arc they were split from
/// (`docs/language/geometry.md`, "Shapes and strokes"): the verdict under test is about
/// one cut as the skills see it, whatever its length.
fn whole(mut d: Drawing) -> Drawing {
    let first = d.cuts[0].curve.clone();
    let last = d.cuts[d.cuts.len() - 1].curve.clone();
    let curve = match (first, last) {
        (Curve::Line { from, .. }, Curve::Line { to, .. }) => Curve::Line { from, to },
        (
            Curve::Arc {
                center,
                radius,
                start,
                ..
            },
            Curve::Arc {
                start: s1,
                sweep: w1,
                ..
            },
        ) => Curve::Arc {
            center,
            radius,
            start,
            sweep: s1 + w1 - start,
        },
        other => panic!("strokes of one line or arc: {other:?}"),
    };
    d.cuts.truncate(1);
    d.cuts[0].curve = curve;
    d
}

/// Whether the one-cut program `cut`, carved whole, gets W0701, and the skill that
/// recognised it.
fn flagged(cut: &str) -> (bool, String) {
    let ev = evaluate_source("ood.carve", &format!("units mm\n{cut}\n"), None);
    let drawing = whole(ev.drawing.expect("the cut evaluates"));
    let model = builtin_model();
    let (adapted, diags) = adapt_all(&drawing, model);
    let skill = model.library.components[adapted[0].recognition.best]
        .name
        .clone();
    (diags.iter().any(|d| d.code.id == "W0701"), skill)
}

/// The bounds beyond which every skill's length test flags a cut (m).
fn outside_every_skill() -> (f64, f64) {
    let c = &builtin_model().library.components;
    let shortest = c
        .iter()
        .map(|c| c.cut_length.min)
        .fold(f64::INFINITY, f64::min);
    let longest = c.iter().map(|c| c.cut_length.max).fold(0.0, f64::max);
    (
        shortest / (1.0 + LENGTH_TOLERANCE),
        longest * (1.0 + LENGTH_TOLERANCE),
    )
}

#[test]
fn the_short_lines_of_the_issue_are_out_of_distribution() {
    for length in [5, 10] {
        let (out, skill) = flagged(&format!("cut line from (0, 0) to ({length}, 0)"));
        assert!(out, "a {length} mm line, recognised as `{skill}`, passed");
    }
    // Lines as long as the demonstrated straight cuts stay in distribution.
    for length in [26, 30, 60] {
        let (out, skill) = flagged(&format!("cut line from (0, 0) to ({length}, 0)"));
        assert!(
            !out,
            "a {length} mm line, recognised as `{skill}`, was flagged"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// Farther out on the same side is never less flagged, for every skill and any
    /// log-likelihood; and the distance grows with the factor.
    #[test]
    fn the_length_verdict_is_monotone(
        k in 0usize..4,
        log_likelihood in 400.0f64..700.0,
        length in 0.001f64..0.3,
        factor in 1.0f64..20.0,
    ) {
        let model = builtin_model();
        let lengths = &model.library.components[k].cut_length;
        let line = |length: f64| Shape { length, sweep: 0.0 };
        let here = assess(model, k, log_likelihood, line(length));
        let d = length_distance(length, lengths);
        if length <= lengths.min {
            let farther = length / factor;
            prop_assert!(length_distance(farther, lengths) >= d);
            if here.shorter == Some(true) {
                prop_assert_eq!(assess(model, k, log_likelihood, line(farther)).shorter, Some(true));
            }
        }
        if length >= lengths.max {
            let farther = length * factor;
            prop_assert!(length_distance(farther, lengths) >= d);
            if here.shorter == Some(false) {
                prop_assert_eq!(assess(model, k, log_likelihood, line(farther)).shorter, Some(false));
            }
        }
        // Inside the range the length never flags.
        if (lengths.min..=lengths.max).contains(&length) {
            prop_assert_eq!(here.shorter, None);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// End to end: a line or an arc outside every skill's lengths gets W0701, at any
    /// heading, whichever skill recognises it.
    #[test]
    fn cuts_outside_every_skills_lengths_warn(
        fraction in 0.05f64..0.98,
        heading in 0.0f64..360.0,
        radius in 8.0f64..80.0,
        long in any::<bool>(),
        arc in any::<bool>(),
    ) {
        let (short_below, long_above) = outside_every_skill();
        // The length in mm: below the short bound, or above the long one (up to twice it).
        let length = if long {
            long_above * 1e3 * (1.0 + fraction)
        } else {
            short_below * 1e3 * fraction
        };
        let cut = if arc {
            let sweep = (length / radius).to_degrees().min(340.0);
            let radius = length / sweep.to_radians();
            format!("cut arc center (0, 0) radius {radius} from {heading}deg to {}deg ccw", heading + sweep)
        } else {
            let (s, c) = heading.to_radians().sin_cos();
            format!("cut line from (0, 0) to ({}, {})", length * c, length * s)
        };
        let (out, skill) = flagged(&cut);
        prop_assert!(out, "`{}` ({:.1} mm), recognised as `{}`, passed", cut, length, skill);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// The sweep and curvature verdicts are monotone too: a cut turning farther from the
    /// demonstrated sweeps, on the same side, is never less flagged.
    #[test]
    fn the_sweep_and_curvature_verdicts_are_monotone(
        k in 0usize..4,
        length in 0.02f64..0.09,
        sweep in -3.0f64..3.0,
        more in 0.0f64..3.0,
    ) {
        let model = builtin_model();
        let c = &model.library.components[k];
        let sweeps = c.cut_sweep.as_ref().expect("the built-in library records sweeps");
        let here = assess(model, k, 600.0, Shape { length, sweep });
        let farther = if sweep > sweeps.max { sweep + more } else if sweep < sweeps.min { sweep - more } else { sweep };
        let there = assess(model, k, 600.0, Shape { length, sweep: farther });
        prop_assert!(beyond(farther, sweeps, SWEEP_TOLERANCE, LENGTH_TOLERANCE) >= beyond(sweep, sweeps, SWEEP_TOLERANCE, LENGTH_TOLERANCE));
        if here.sweep {
            prop_assert!(there.sweep);
        }
        if here.curvature {
            prop_assert!(there.curvature, "{:?} then {:?}", here, there);
        }
    }
}

/// The 19 mm straight line that recognition gives to an arc skill is flagged by its
/// curvature: the arcs' demonstrations all turn.
#[test]
fn a_line_recognised_as_an_arc_is_out_of_distribution() {
    let (out, skill) = flagged("cut line from (0, 0) to (19, 0)");
    assert!(out, "a 19 mm line, recognised as `{skill}`, passed");
}
