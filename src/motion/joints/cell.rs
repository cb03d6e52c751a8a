//! The cell around the arm as simple collision shapes: the table, the board on it, and
//! the arm's own base column.
//!
//! Shapes, in the robot base frame (m):
//! - the **base column**: a vertical cylinder of [`COLUMN_RADIUS`] about the base's z axis
//!   up to [`COLUMN_TOP`] (the FR3's base and first two links; the shoulder is at 0.333 m);
//! - the **table**: the half-space below `surface_z - thickness`;
//! - the **board**: the box from the table up to the surface over the board's rectangle
//!   (from the `workpiece` header); without a `size` only the table is known.
//!
//! Checked bodies: the arm's link points (elbow, forearm, wrist, flange) against all
//! three, and the tool (its cutting edge and the middle of its shaft) against the base
//! column only: the edge is meant to be in the board. A body closer than [`CLEARANCE`] to
//! a shape is a collision.

use serde::Serialize;

/// Radius of the base column (m): the FR3's base and first links with room to spare.
pub const COLUMN_RADIUS: f64 = 0.13;
/// Height of the base column's top (m): above the shoulder (0.333 m) by a link radius.
pub const COLUMN_TOP: f64 = 0.40;
/// Least distance of a checked body from a shape (m).
pub const CLEARANCE: f64 = 0.02;
/// Least distance the planner keeps on its coarse steps and joint-move probes (m): 2 mm
/// more than the checks, for the samples between them (a cut moves the arm about 1 mm
/// per coarse step; carving at 20° brings the flange to about 30 mm of the board).
pub const PLAN_CLEARANCE: f64 = 0.022;

/// What [`Cell::free_distance_within`] leaves off its distances (m) for rounding.
const ROUNDING: f64 = 1e-9;

/// What a body came too close to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Obstacle {
    /// The arm's base column.
    Column,
    /// The table top.
    Table,
    /// The board (above the surface, over its rectangle).
    Board,
}

impl Obstacle {
    /// Every obstacle, by index ([`Obstacle::index`]).
    pub const ALL: [Obstacle; 3] = [Obstacle::Column, Obstacle::Table, Obstacle::Board];

    /// The obstacle's index in [`Obstacle::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The obstacle of an index ([`Obstacle::index`]; out of range: the board).
    pub fn from_index(i: usize) -> Obstacle {
        Obstacle::ALL[i.min(2)]
    }

    /// A lowercase name for messages.
    pub fn name(self) -> &'static str {
        match self {
            Obstacle::Column => "the arm's base column",
            Obstacle::Table => "the table",
            Obstacle::Board => "the board",
        }
    }
}

/// The cell's collision shapes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cell {
    /// Height of the board's top surface (m).
    pub surface_z: f64,
    /// Height of the table top (m).
    pub table_z: f64,
    /// The board's rectangle: origin (x, y), unit x-axis, and size (m), if known.
    pub board: Option<BoardRect>,
}

/// The board's rectangle on the table, in the robot base frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BoardRect {
    /// The drawing origin (one corner).
    pub origin: [f64; 2],
    /// The drawing's x axis (unit).
    pub x_axis: [f64; 2],
    /// Width along x and height along y (m).
    pub size: [f64; 2],
}

impl BoardRect {
    /// Whether the point (x, y) lies over the rectangle grown by `grow` on every side.
    pub fn covers(&self, x: f64, y: f64, grow: f64) -> bool {
        let (dx, dy) = (x - self.origin[0], y - self.origin[1]);
        let u = dx * self.x_axis[0] + dy * self.x_axis[1];
        let v = -dx * self.x_axis[1] + dy * self.x_axis[0];
        u >= -grow && u <= self.size[0] + grow && v >= -grow && v <= self.size[1] + grow
    }
}

/// The closest approach of the checked bodies to the cell: (distance, obstacle, body
/// index), negative inside a shape.
pub type Approach = (f64, Obstacle, usize);

impl Cell {
    /// The closest approach of `links` (arm points) and `tool` (tool points) to the
    /// shapes; `None` when nothing comes within [`CLEARANCE`] (so only offenders cost more
    /// than the distance computation). Body indices count the links first, then the tool.
    pub fn approach(&self, links: &[[f64; 3]], tool: &[[f64; 3]]) -> Option<Approach> {
        self.approach_within(links, tool, CLEARANCE)
    }

    /// [`Cell::approach`] with another least distance (m): the planner keeps
    /// [`PLAN_CLEARANCE`] on its coarse steps so that the samples between them keep
    /// [`CLEARANCE`].
    pub fn approach_within(
        &self,
        links: &[[f64; 3]],
        tool: &[[f64; 3]],
        clearance: f64,
    ) -> Option<Approach> {
        let mut worst: Option<Approach> = None;
        let mut note = |d: f64, o: Obstacle, i: usize| {
            if d < clearance && worst.is_none_or(|w| d < w.0) {
                worst = Some((d, o, i));
            }
        };
        let column = |p: &[f64; 3]| {
            if p[2] > COLUMN_TOP {
                f64::INFINITY
            } else {
                p[0].hypot(p[1]) - COLUMN_RADIUS
            }
        };
        for (i, p) in links.iter().enumerate() {
            note(column(p), Obstacle::Column, i);
            note(p[2] - self.table_z, Obstacle::Table, i);
            if let Some(b) = &self.board {
                if b.covers(p[0], p[1], CLEARANCE) {
                    note(p[2] - self.surface_z, Obstacle::Board, i);
                }
            }
        }
        for (k, p) in tool.iter().enumerate() {
            note(column(p), Obstacle::Column, links.len() + k);
        }
        worst
    }

    /// How far (m) the closest of the bodies is from coming within [`CLEARANCE`] of a
    /// shape, as [`Cell::approach`] judges it: the Euclidean distance from each body to
    /// the region in which `approach` would report it, 0 for one inside. No body moved
    /// by less than this is reported, so a check may skip samples while the bodies'
    /// motion since the last full check stays below it.
    pub fn free_distance(&self, links: &[[f64; 3]], tool: &[[f64; 3]]) -> f64 {
        self.free_distance_within(links, tool, CLEARANCE)
    }

    /// [`Cell::free_distance`] as [`Cell::approach_within`] judges it with `clearance`
    /// (the board's rectangle is grown by [`CLEARANCE`] in both).
    pub fn free_distance_within(
        &self,
        links: &[[f64; 3]],
        tool: &[[f64; 3]],
        clearance: f64,
    ) -> f64 {
        let c = clearance;
        // Lengths by the square root of the sum (`hypot` is several times slower, and
        // this runs for most samples); the result is made smaller by far more than the
        // few units in the last place that may differ from `approach_within`'s `hypot`.
        let len = |a: f64, b: f64| (a * a + b * b).sqrt();
        // The column's region: below its top, within its radius plus the clearance.
        let column = |p: &[f64; 3]| {
            let out = len(p[0], p[1]) - (COLUMN_RADIUS + c);
            let up = p[2] - COLUMN_TOP;
            match (out > 0.0, up > 0.0) {
                (true, true) => len(out, up),
                (true, false) => out,
                (false, true) => up,
                (false, false) => 0.0,
            }
        };
        let table = |p: &[f64; 3]| (p[2] - self.table_z - c).max(0.0);
        // The board's region: over its rectangle grown by the clearance, below the
        // surface plus the clearance.
        let board = |p: &[f64; 3]| {
            self.board.map_or(f64::INFINITY, |b| {
                let (dx, dy) = (p[0] - b.origin[0], p[1] - b.origin[1]);
                let u = dx * b.x_axis[0] + dy * b.x_axis[1];
                let v = -dx * b.x_axis[1] + dy * b.x_axis[0];
                let g = CLEARANCE;
                let outside = |x: f64, size: f64| (-g - x).max(x - size - g).max(0.0);
                let across = len(outside(u, b.size[0]), outside(v, b.size[1]));
                len(across, (p[2] - self.surface_z - c).max(0.0))
            })
        };
        let arm = links.iter().map(|p| column(p).min(table(p)).min(board(p)));
        let free = arm
            .chain(tool.iter().map(column))
            .fold(f64::INFINITY, f64::min);
        (free - ROUNDING).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_report_the_closest_body() {
        let cell = Cell {
            surface_z: -0.018,
            table_z: -0.048,
            board: Some(BoardRect {
                origin: [0.4, -0.1],
                x_axis: [1.0, 0.0],
                size: [0.2, 0.2],
            }),
        };
        // High above the board, far from the column: clear.
        assert_eq!(cell.approach(&[[0.5, 0.0, 0.3]], &[]), None);
        // A wrist 5 mm above the board's surface.
        let (d, o, i) = cell.approach(&[[0.5, 0.0, -0.013]], &[]).unwrap();
        assert_eq!((o, i), (Obstacle::Board, 0));
        assert!((d - 0.005).abs() < 1e-12);
        // Beside the board the table is lower.
        assert_eq!(cell.approach(&[[0.9, 0.0, -0.013]], &[]), None);
        // The tool's edge next to the base column.
        let (d, o, i) = cell
            .approach(&[[0.5, 0.0, 0.3]], &[[0.1, 0.0, 0.0]])
            .unwrap();
        assert_eq!((o, i), (Obstacle::Column, 1));
        assert!(d < 0.0);
    }

    #[test]
    fn no_body_moved_less_than_the_free_distance_is_reported() {
        use rand::{Rng, SeedableRng};
        let cell = Cell {
            surface_z: -0.018,
            table_z: -0.048,
            board: Some(BoardRect {
                origin: [0.3, -0.1],
                x_axis: [0.6, 0.8],
                size: [0.2, 0.15],
            }),
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let point = |rng: &mut rand_chacha::ChaCha8Rng| -> [f64; 3] {
            [
                rng.random_range(-0.6..0.8),
                rng.random_range(-0.6..0.6),
                rng.random_range(-0.1..0.6),
            ]
        };
        let (mut clear, mut close) = (0, 0);
        for k in 0..20_000 {
            // Half the cases with the checks' clearance, half with the planner's.
            let c = if k % 2 == 0 {
                CLEARANCE
            } else {
                PLAN_CLEARANCE
            };
            let links = [point(&mut rng), point(&mut rng)];
            let tool = [point(&mut rng)];
            let free = cell.free_distance_within(&links, &tool, c);
            if cell.approach_within(&links, &tool, c).is_some() {
                assert_eq!(free, 0.0, "{links:?} {tool:?}");
                close += 1;
                continue;
            }
            clear += 1;
            // Every body moved by just under the free distance, in a random direction.
            let moved = |p: &[f64; 3], rng: &mut rand_chacha::ChaCha8Rng| -> [f64; 3] {
                let d: [f64; 3] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
                let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt().max(1e-12);
                std::array::from_fn(|k| p[k] + 0.999 * free * d[k] / n)
            };
            let links2 = links.map(|p| moved(&p, &mut rng));
            let tool2 = tool.map(|p| moved(&p, &mut rng));
            assert_eq!(
                cell.approach_within(&links2, &tool2, c),
                None,
                "{links:?} {tool:?} {free}"
            );
        }
        // Both cases are exercised.
        assert!(clear > 1000 && close > 1000, "{clear} clear, {close} close");
    }
}
