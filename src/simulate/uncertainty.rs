//! How sure a groove is: paths drawn from each cut's conditioned posterior, each
//! simulated, and the spread of their grooves (`carvec explain --samples N`,
//! `docs/simulation.md`, "Uncertainty").
//!
//! A cut's conditioned skill is a distribution over weight vectors, `N(mu+, Sigma+)`;
//! the nominal path is its mean. Each draw of the weights
//! ([`crate::compile::posterior`]) becomes a path exactly as the mean does (same frame,
//! `plane_offset`, solved offset, `tool_tilt` and times), is swept with the program's
//! edge, and is measured on the board as the cuts before it carved it, planned as they
//! are (nominal): what the maker's board will be when this cut starts, so each cut's
//! spread is its own and the spreads of earlier cuts do not pile up. A draw is measured
//! and dropped; the board is carved by the nominal path only.
//!
//! Per cut: the groove's widths and depths (mean and max) over the draws, as mean,
//! sample standard deviation, least and largest ([`Spread`]); the share of draws with a
//! corner of the edge in the wood; the share that remove no wood. A cut is flagged
//! ([`Risk`]) when the mean width or the largest depth spreads by more than a share of
//! its mean ([`WIDTH_SPREAD_LIMIT`], [`DEPTH_SPREAD_LIMIT`]: the groove's look changes
//! from draw to draw), or a share of draws passes its limit ([`CORNERS_LIMIT`],
//! [`MISSED_LIMIT`]). Draws of one cut are swept in parallel and gathered in order, so
//! every figure is the same for any thread count.

use super::{measure, sweep, Groove, Setup};
use crate::compile::adapt::AdaptedCut;
use crate::compile::posterior::{draw_rng, WeightSampler};
use crate::skills::SkillModel;
use serde::Serialize;
use std::collections::BTreeMap;

/// The seed of the draws when none is given.
pub const DEFAULT_SEED: u64 = 1;
/// Fewest draws per cut: a spread needs two.
pub const MIN_DRAWS: usize = 2;
/// Most draws per cut.
pub const MAX_DRAWS: usize = 10_000;
/// A cut whose draws' mean widths spread (standard deviation) more than this share of
/// their mean is flagged.
pub const WIDTH_SPREAD_LIMIT: f64 = 0.15;
/// A cut whose draws' largest depths spread more than this share of their mean is
/// flagged.
pub const DEPTH_SPREAD_LIMIT: f64 = 0.25;
/// A cut whose edge has a corner in the wood in at least this share of the draws is
/// flagged.
pub const CORNERS_LIMIT: f64 = 0.1;
/// A cut of which at least this share of the draws removes no wood is flagged.
pub const MISSED_LIMIT: f64 = 0.1;

/// How many paths to draw per cut, and from which seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Sampling {
    /// Draws per cut ([`MIN_DRAWS`] to [`MAX_DRAWS`]).
    pub draws: usize,
    /// The seed.
    pub seed: u64,
}

impl Sampling {
    /// `draws` paths per cut from `seed`; an error names the accepted range.
    pub fn new(draws: usize, seed: u64) -> Result<Sampling, String> {
        if !(MIN_DRAWS..=MAX_DRAWS).contains(&draws) {
            return Err(format!(
                "the draws per cut must be from {MIN_DRAWS} to {MAX_DRAWS} (a spread needs \
                 two), found {draws}"
            ));
        }
        Ok(Sampling { draws, seed })
    }
}

/// Parses a number of draws as `--samples` takes it; an error says what is accepted.
pub fn parse_draws(s: &str) -> Result<usize, String> {
    let n: usize = s.trim().parse().map_err(|_| {
        format!("expected a whole number of draws per cut from {MIN_DRAWS} to {MAX_DRAWS}")
    })?;
    Sampling::new(n, DEFAULT_SEED).map(|s| s.draws)
}

/// A figure over the draws (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (divided by draws − 1).
    pub std: f64,
    /// Least.
    pub min: f64,
    /// Largest.
    pub max: f64,
}

impl Spread {
    /// The spread of `v` (two values or more), summed in order.
    pub fn of(v: &[f64]) -> Spread {
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
        Spread {
            mean,
            std: var.sqrt(),
            min: v.iter().copied().fold(f64::INFINITY, f64::min),
            max: v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
    }
}

/// Why a cut is flagged.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Risk {
    /// The draws' mean widths spread by more than [`WIDTH_SPREAD_LIMIT`] of their mean.
    Width,
    /// The draws' largest depths spread by more than [`DEPTH_SPREAD_LIMIT`] of their
    /// mean.
    Depth,
    /// A corner is in the wood in at least [`CORNERS_LIMIT`] of the draws.
    Corners,
    /// At least [`MISSED_LIMIT`] of the draws remove no wood.
    Missed,
}

impl Risk {
    /// The word the table shows.
    pub fn word(self) -> &'static str {
        match self {
            Risk::Width => "width",
            Risk::Depth => "depth",
            Risk::Corners => "corners",
            Risk::Missed => "missed",
        }
    }
}

/// One cut's grooves over the draws.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Uncertainty {
    /// Draws simulated.
    pub draws: usize,
    /// The mean width of each draw's groove (m).
    pub width_mean: Spread,
    /// The largest width of each draw's groove (m).
    pub width_max: Spread,
    /// The mean depth of each draw's groove (m).
    pub depth_mean: Spread,
    /// The largest depth of each draw's groove (m).
    pub depth_max: Spread,
    /// Share of the draws with a corner of the edge in the wood.
    pub corners_in_wood: f64,
    /// Share of the draws that remove no wood.
    pub missed: f64,
    /// Why the cut is flagged, in the order of [`Risk`] (empty: not flagged).
    pub risks: Vec<Risk>,
}

impl Uncertainty {
    /// The spread of the `grooves` of a cut's draws (two or more).
    pub fn of(grooves: &[Groove]) -> Uncertainty {
        let n = grooves.len() as f64;
        let share =
            |f: &dyn Fn(&Groove) -> bool| grooves.iter().filter(|g| f(g)).count() as f64 / n;
        let spread =
            |f: &dyn Fn(&Groove) -> f64| Spread::of(&grooves.iter().map(f).collect::<Vec<_>>());
        let (width_mean, depth_max) = (spread(&|g| g.width_mean), spread(&|g| g.depth_max));
        let corners_in_wood = share(&|g| !g.corners_in_wood.is_empty());
        let missed = share(&|g| g.width_max <= 0.0);
        let risks = [
            (
                width_mean.std > WIDTH_SPREAD_LIMIT * width_mean.mean,
                Risk::Width,
            ),
            (
                depth_max.std > DEPTH_SPREAD_LIMIT * depth_max.mean,
                Risk::Depth,
            ),
            (corners_in_wood >= CORNERS_LIMIT, Risk::Corners),
            (missed >= MISSED_LIMIT, Risk::Missed),
        ]
        .into_iter()
        .filter_map(|(on, r)| on.then_some(r))
        .collect();
        Uncertainty {
            draws: grooves.len(),
            width_mean,
            width_max: spread(&|g| g.width_max),
            depth_mean: spread(&|g| g.depth_mean),
            depth_max,
            corners_in_wood,
            missed,
            risks,
        }
    }
}

/// The adapted `cuts` (in the order carved) simulated with their draws: the nominal
/// groove of every cut (the same as [`super::simulate`]'s) and its [`Uncertainty`].
pub fn simulate_sampled(
    cuts: &[AdaptedCut],
    model: &SkillModel,
    setup: &Setup,
    sampling: Sampling,
) -> (Vec<Groove>, Vec<Uncertainty>) {
    use rayon::prelude::*;
    // One sampler per posterior covariance: it depends only on the skill and the number
    // of observations (the conditioning's cache key).
    let key = |c: &AdaptedCut| (c.component, c.observations.local.len());
    let keys: Vec<_> = cuts
        .iter()
        .map(key)
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    let samplers: BTreeMap<_, WeightSampler> = keys
        .par_iter()
        .map(|&k| {
            let c = cuts.iter().find(|c| key(c) == k).expect("a key of a cut");
            (k, WeightSampler::new(c.conditioning.posterior_cov()))
        })
        .collect();
    let res = setup.resolution;
    let sweep_path = |p: &crate::motion::CutPath| {
        sweep::sweep(p, &setup.to_workpiece, &setup.shape, res, setup.extent)
    };
    let mut board = super::Heightmap::new();
    let mut grooves = Vec::with_capacity(cuts.len());
    let mut spreads = Vec::with_capacity(cuts.len());
    for cut in cuts {
        let sampler = &samplers[&key(cut)];
        let (swept, drawn): (sweep::Swept, Vec<Groove>) = rayon::join(
            || sweep_path(&cut.path),
            || {
                (0..sampling.draws)
                    .into_par_iter()
                    .map(|j| {
                        let mut rng = draw_rng(sampling.seed, cut.index, j);
                        let p = cut.path_with(model, &sampler.draw(&cut.weights, &mut rng));
                        measure::measure(&sweep_path(&p), &board, setup.extent, res, &setup.shape)
                    })
                    .collect()
            },
        );
        let mut g = measure::measure(&swept, &board, setup.extent, res, &setup.shape);
        g.volume = measure::carve(&mut board, &swept.layer, setup.extent, res);
        grooves.push(g);
        spreads.push(Uncertainty::of(&drawn));
    }
    (grooves, spreads)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compile::program::adapt_all;
    use crate::eval::evaluate_source;
    use crate::library::builtin::builtin_model;

    const FIXTURE: &str = include_str!("../../tests/fixtures/simulate/uncertainty.carve");

    fn sampled(draws: usize, seed: u64) -> (Vec<Groove>, Vec<Groove>, Vec<Uncertainty>) {
        let d = evaluate_source("u.carve", FIXTURE, None)
            .drawing
            .expect("evaluates");
        let model = builtin_model();
        let (cuts, diags) = adapt_all(&d, model);
        assert_eq!(cuts.len(), d.cuts.len(), "{diags:?}");
        let setup = Setup::new(&d.settings, super::super::DEFAULT_RESOLUTION).unwrap();
        let nominal = super::super::report::simulate_cuts(&cuts, &setup).grooves;
        let sampling = Sampling::new(draws, seed).unwrap();
        let (grooves, spreads) = simulate_sampled(&cuts, model, &setup, sampling);
        (nominal, grooves, spreads)
    }

    /// The nominal grooves of a sampled simulation are the plain simulation's, to the
    /// bit; the nominal groove lies within its draws' spread (the draws' least and
    /// largest, and three standard deviations of their mean) for every cut whose own
    /// path removes wood; a different seed gives different figures.
    #[test]
    fn the_nominal_groove_lies_within_the_draws() {
        let (nominal, grooves, spreads) = sampled(40, DEFAULT_SEED);
        assert_eq!(grooves, nominal);
        let mut checked = 0;
        for (k, (g, u)) in nominal.iter().zip(&spreads).enumerate() {
            assert_eq!(u.draws, 40);
            if g.width_max <= 0.0 {
                continue;
            }
            checked += 1;
            for (what, v, s) in [
                ("mean width", g.width_mean, u.width_mean),
                ("largest width", g.width_max, u.width_max),
                ("mean depth", g.depth_mean, u.depth_mean),
                ("largest depth", g.depth_max, u.depth_max),
            ] {
                assert!(
                    s.min <= v && v <= s.max,
                    "cut {k} {what}: {v} outside {s:?}"
                );
                assert!(
                    (v - s.mean).abs() <= 3.0 * s.std,
                    "cut {k} {what}: {v}, {s:?}"
                );
                assert!(s.std > 0.0, "cut {k} {what}: {s:?}");
            }
        }
        assert_eq!(checked, 4, "the fixture's fifth cut repeats the second");
        let (_, _, other) = sampled(40, DEFAULT_SEED + 1);
        for (a, b) in spreads.iter().zip(&other) {
            assert_ne!(a.width_mean, b.width_mean);
            assert_ne!(a.depth_max, b.depth_max);
        }
    }

    fn groove(width: f64, depth: f64, corner: bool) -> Groove {
        Groove {
            width_mean: width,
            width_max: width,
            depth_mean: depth,
            depth_max: depth,
            corners_in_wood: if corner {
                vec![super::super::CornerSpan {
                    from: 0.0,
                    to: 1e-3,
                    start: [0.0; 2],
                    end: [0.0; 2],
                }]
            } else {
                Vec::new()
            },
            ..Groove::default()
        }
    }

    /// Each flag is raised past its limit and not before.
    #[test]
    fn cuts_are_flagged_past_the_limits() {
        let flags = |g: &[Groove]| Uncertainty::of(g).risks;
        let steady: Vec<Groove> = (0..10)
            .map(|k| groove(7e-3 + k as f64 * 1e-5, 1e-3, false))
            .collect();
        assert_eq!(flags(&steady), []);
        let s = Uncertainty::of(&steady).width_mean;
        assert!((s.mean - 7.045e-3).abs() < 1e-12 && s.min == 7e-3 && s.max == 7.09e-3);
        // Widths 5 and 9 mm: std 2.1 mm, 30% of the mean.
        let wide: Vec<Groove> = (0..10)
            .map(|k| groove([5e-3, 9e-3][k % 2], 1e-3, false))
            .collect();
        assert_eq!(flags(&wide), [Risk::Width]);
        let deep: Vec<Groove> = (0..10)
            .map(|k| groove(7e-3, [0.5e-3, 1.5e-3][k % 2], false))
            .collect();
        assert_eq!(flags(&deep), [Risk::Depth]);
        // One draw in ten with a corner in the wood flags it; none does not.
        let cornered: Vec<Groove> = (0..10).map(|k| groove(7e-3, 1e-3, k == 3)).collect();
        assert_eq!(flags(&cornered), [Risk::Corners]);
        let cornered: Vec<Groove> = (0..11).map(|k| groove(7e-3, 1e-3, k == 3)).collect();
        assert_eq!(flags(&cornered), []);
        let mut missed = steady.clone();
        missed[4] = Groove::default();
        assert!(flags(&missed).contains(&Risk::Missed));
        assert_eq!(Uncertainty::of(&missed).missed, 0.1);
    }

    #[test]
    fn draws_outside_the_range_are_refused() {
        for bad in ["0", "1", "10001", "-3", "many", ""] {
            let e = parse_draws(bad).expect_err(bad);
            assert!(e.contains("from 2 to 10000"), "{bad}: {e}");
        }
        assert_eq!(parse_draws("2"), Ok(2));
        assert_eq!(parse_draws("10000"), Ok(10_000));
    }
}
