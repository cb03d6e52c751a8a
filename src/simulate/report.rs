//! A program's simulation as the commands report it: `carvec simulate` (table and
//! `--json`), the `groove` (and with `--samples`, the `uncertainty`) of each cut in
//! `carvec explain`, and the `groove` of each cut's `info` in a compiled `.json`
//! (`docs/simulation.md`).

use super::uncertainty::{
    simulate_sampled, Sampling, CORNERS_LIMIT, DEPTH_SPREAD_LIMIT, MISSED_LIMIT, WIDTH_SPREAD_LIMIT,
};
use super::{simulate, Groove, Setup, Simulation};
use crate::compile::adapt::AdaptedCut;
use crate::compile::explain::{source_ref, Explanation, SourceRef};
use crate::drawing::{Drawing, Edge};
use crate::span::SourceMap;
use serde::Serialize;

/// Version of the simulation's JSON form.
pub const SIMULATION_VERSION: u32 = 1;

/// The carved board as a whole.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoardFacts {
    /// Wood removed by all cuts (m³).
    pub volume: f64,
    /// Deepest point of the carved board below its top surface (m).
    pub depth_max: f64,
    /// Tiles of the heightmap allocated (64 × 64 cells each, where cuts went).
    pub tiles: usize,
    /// Bytes those tiles hold.
    pub bytes: usize,
}

/// One cut's groove with where the cut was written.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CutGroove {
    /// Index of the cut, in the order carved.
    pub index: usize,
    /// Where its `cut` statement is.
    pub source: SourceRef,
    /// The groove.
    #[serde(flatten)]
    pub groove: Groove,
}

/// What `carvec simulate --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulationReport {
    /// `"carvec-simulation"`.
    pub format: &'static str,
    /// [`SIMULATION_VERSION`].
    pub version: u32,
    /// Cell size (m).
    pub resolution: f64,
    /// The tool's edge.
    pub edge: Edge,
    /// The board after every cut.
    pub board: BoardFacts,
    /// The cuts simulated, in the order carved.
    pub cuts: Vec<CutGroove>,
    /// Cuts of the drawing that did not adapt, so were not simulated.
    pub not_simulated: Vec<usize>,
}

/// Simulates adapted `cuts` (in the order carved).
pub fn simulate_cuts(cuts: &[AdaptedCut], setup: &Setup) -> Simulation {
    let paths: Vec<&crate::motion::CutPath> = cuts.iter().map(|c| &c.path).collect();
    simulate(&paths, setup)
}

/// The report of a simulation of the adapted `cuts` of `drawing`.
pub fn report(
    drawing: &Drawing,
    sources: &SourceMap,
    cuts: &[AdaptedCut],
    setup: &Setup,
    sim: &Simulation,
) -> SimulationReport {
    let depth_max = sim
        .board
        .iter()
        .flat_map(|(_, t)| t.iter())
        .fold(0.0f64, |d, &z| d.max(-z as f64));
    let simulated: Vec<usize> = cuts.iter().map(|c| c.index).collect();
    SimulationReport {
        format: "carvec-simulation",
        version: SIMULATION_VERSION,
        resolution: setup.resolution,
        edge: setup.edge,
        board: BoardFacts {
            volume: sim.grooves.iter().map(|g| g.volume).sum(),
            depth_max,
            tiles: sim.board.tiles(),
            bytes: sim.board.bytes(),
        },
        cuts: cuts
            .iter()
            .zip(&sim.grooves)
            .map(|(c, g)| CutGroove {
                index: c.index,
                source: source_ref(drawing, sources, c.index),
                groove: g.clone(),
            })
            .collect(),
        not_simulated: (0..drawing.cuts.len())
            .filter(|i| simulated.binary_search(i).is_err())
            .collect(),
    }
}

impl Groove {
    /// The groove as a compiled `.json` writes it in a cut's `info`: each field named
    /// with its unit (`docs/formats.md`), `resolution_m` the cell size it was measured at.
    pub fn info(&self, resolution: f64) -> serde_json::Value {
        let corners: Vec<serde_json::Value> = self
            .corners_in_wood
            .iter()
            .map(|c| {
                serde_json::json!({
                    "from_m": c.from, "to_m": c.to, "start_m": c.start, "end_m": c.end,
                })
            })
            .collect();
        serde_json::json!({
            "length_m": self.length,
            "width_mean_m": self.width_mean,
            "width_max_m": self.width_max,
            "depth_mean_m": self.depth_mean,
            "depth_max_m": self.depth_max,
            "volume_m3": self.volume,
            "corners_in_wood": corners,
            "resolution_m": resolution,
        })
    }
}

/// The simulation behind the grooves of an explanation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulationFacts {
    /// Cell size (m).
    pub resolution: f64,
    /// The tool's edge.
    pub edge: Edge,
    /// Wood removed by all cuts (m³).
    pub volume: f64,
    /// The draws behind each cut's `uncertainty` (`explain --samples`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sampling: Option<SamplingFacts>,
}

/// How the cuts' paths were drawn, and the limits past which a cut is flagged.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SamplingFacts {
    /// Draws per cut.
    pub draws: usize,
    /// The seed.
    pub seed: u64,
    /// Standard deviation of the mean width, as a share of its mean, past which a cut
    /// is flagged.
    pub width_spread_limit: f64,
    /// Standard deviation of the largest depth, as a share of its mean, past which a cut
    /// is flagged.
    pub depth_spread_limit: f64,
    /// Share of draws with a corner in the wood from which a cut is flagged.
    pub corners_limit: f64,
    /// Share of draws removing no wood from which a cut is flagged.
    pub missed_limit: f64,
}

/// Simulates the adapted `cuts` an explanation `e` describes (the same cuts, in the same
/// order) and fills each cut's `groove`; with `sampling`, also each cut's `uncertainty`
/// from paths drawn from its posterior ([`super::uncertainty`]).
pub fn add_grooves(
    e: &mut Explanation,
    cuts: &[AdaptedCut],
    setup: &Setup,
    sampling: Option<(&crate::skills::SkillModel, Sampling)>,
) {
    let (grooves, spreads) = match sampling {
        None => (simulate_cuts(cuts, setup).grooves, Vec::new()),
        Some((model, s)) => {
            let (g, u) = simulate_sampled(cuts, model, setup, s);
            (g, u.into_iter().map(Some).collect())
        }
    };
    for (c, g) in e.cuts.iter_mut().zip(grooves) {
        c.groove = Some(g);
    }
    for (c, u) in e.cuts.iter_mut().zip(spreads) {
        c.uncertainty = u;
    }
    e.simulation = Some(SimulationFacts {
        resolution: setup.resolution,
        edge: setup.edge,
        volume: e
            .cuts
            .iter()
            .filter_map(|c| c.groove.as_ref())
            .map(|g| g.volume)
            .sum(),
        sampling: sampling.map(|(_, s)| SamplingFacts {
            draws: s.draws,
            seed: s.seed,
            width_spread_limit: WIDTH_SPREAD_LIMIT,
            depth_spread_limit: DEPTH_SPREAD_LIMIT,
            corners_limit: CORNERS_LIMIT,
            missed_limit: MISSED_LIMIT,
        }),
    });
}
