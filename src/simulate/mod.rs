//! Carving simulation: the groove every cut leaves in the board, measured.
//!
//! The board is a heightmap in the workpiece frame (a Z-dexel grid: one height per
//! square cell, [`grid`]), at a resolution the caller picks ([`DEFAULT_RESOLUTION`],
//! 0.1 mm). Each cut's edge ([`edge`], from the program's `tool` statement) is swept
//! along the cut's path ([`sweep`]) into a layer, the lowest surface the edge passed over
//! each cell; the wood above it is what the cut removes. Cuts are carved in the order
//! they are carved on the robot, so a later cut removes less where an earlier one already
//! did, and each is measured against the board as it was before it ([`measure`]).
//!
//! Layers are swept in parallel, a chunk of cuts at a time (memory stays bounded by two
//! chunks, whatever the program's length); measuring and carving go in order, each chunk
//! while the next one is swept. Every
//! number is the same on every run and for every thread count: a layer is a minimum,
//! which does not depend on the order it is taken in, and sums run in a fixed order.
//!
//! [`uncertainty`] simulates paths drawn from each cut's posterior beside the nominal
//! one, for the spread of its groove (`carvec explain --samples`).

pub mod edge;
pub mod grid;
pub mod measure;
pub mod picture;
pub mod report;
pub mod sweep;
pub mod target;
pub mod uncertainty;
pub mod window;

pub use edge::{sweep_radius, EdgeShape};
pub use grid::Heightmap;
pub use measure::{CornerSpan, Extent, Groove};

use crate::compile::adapt::workpiece_frame;
use crate::drawing::{Edge, Settings};
use crate::motion::CutPath;
use nalgebra::Isometry3;

/// The default cell size (m): 0.1 mm.
pub const DEFAULT_RESOLUTION: f64 = 1e-4;
/// The finest cell size accepted (m).
pub const MIN_RESOLUTION: f64 = 1e-5;
/// The coarsest cell size accepted (m).
pub const MAX_RESOLUTION: f64 = 2e-3;
/// Cuts swept at once (in parallel) before they are carved in order.
const CHUNK: usize = 64;

/// What a simulation needs of the program: the board, the edge and the resolution.
#[derive(Debug, Clone)]
pub struct Setup {
    /// From the robot base frame to the workpiece frame.
    pub to_workpiece: Isometry3<f64>,
    /// Which cells hold wood.
    pub extent: Extent,
    /// The tool's edge.
    pub edge: Edge,
    /// The edge as swept.
    pub shape: EdgeShape,
    /// Cell size (m).
    pub resolution: f64,
}

impl Setup {
    /// The setup of a program at `resolution` (m); an error names the accepted range.
    pub fn new(settings: &Settings, resolution: f64) -> Result<Setup, String> {
        if !(resolution.is_finite() && (MIN_RESOLUTION..=MAX_RESOLUTION).contains(&resolution)) {
            return Err(format!(
                "the resolution must be from {} to {} mm, found {} mm",
                MIN_RESOLUTION * 1e3,
                MAX_RESOLUTION * 1e3,
                resolution * 1e3
            ));
        }
        let edge = settings.tool.edge;
        Ok(Setup {
            to_workpiece: workpiece_frame(settings).inverse(),
            extent: Extent::new(settings.workpiece.size, resolution),
            shape: EdgeShape::new(&edge, resolution),
            edge,
            resolution,
        })
    }
}

/// A simulated program: the carved board and each cut's groove.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The board after every cut.
    pub board: Heightmap,
    /// The groove of each cut given, in the order given.
    pub grooves: Vec<Groove>,
    /// The most bytes the cuts' layers held at once (two chunks: one carved while the
    /// next is swept).
    pub layer_bytes: usize,
}

/// Simulates `paths` (cut paths in the robot base frame, in the order carved).
pub fn simulate(paths: &[&CutPath], setup: &Setup) -> Simulation {
    use rayon::prelude::*;
    let res = setup.resolution;
    let sweep_chunk = |chunk: &[&CutPath]| -> Vec<sweep::Swept> {
        chunk
            .par_iter()
            .map(|p| sweep::sweep(p, &setup.to_workpiece, &setup.shape, res, setup.extent))
            .collect()
    };
    let mut board = Heightmap::new();
    let mut grooves = Vec::with_capacity(paths.len());
    let mut layer_bytes = 0;
    let mut chunks = paths.chunks(CHUNK);
    let mut current = chunks.next().map(sweep_chunk);
    // Each chunk is measured and carved in order while the next one is swept.
    while let Some(swept) = current.take() {
        let next = chunks.next();
        let (next_swept, ()) = rayon::join(
            || next.map(sweep_chunk),
            || {
                for s in &swept {
                    let mut g = measure::measure(s, &board, setup.extent, res, &setup.shape);
                    g.volume = measure::carve(&mut board, &s.layer, setup.extent, res);
                    grooves.push(g);
                }
            },
        );
        let bytes = |v: &[sweep::Swept]| v.iter().map(|s| s.layer.bytes()).sum::<usize>();
        layer_bytes = layer_bytes.max(bytes(&swept) + next_swept.as_deref().map_or(0, bytes));
        current = next_swept;
    }
    Simulation {
        board,
        grooves,
        layer_bytes,
    }
}

#[cfg(test)]
mod tests;
