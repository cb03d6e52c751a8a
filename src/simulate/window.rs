//! One cut's swept layer and the board under it, copied side by side into a dense window
//! of cells for measuring.
//!
//! A cross-section reads a few hundred cells, a cut a few hundred cross-sections: in the
//! window a cell is one index, where the tiled [`Layer`] and [`Heightmap`] take a tile
//! look-up each and the board's [`Extent`] a test. The window spans the tiles the layer
//! holds; outside it the edge never passed, so no cell there is cut.

use super::grid::{cell_of, Heightmap, Layer, TILE};
use super::measure::Extent;

/// The layer's heights and the board's beside them over the layer's tiles.
#[derive(Debug, Clone)]
pub struct Window {
    /// Cell index of the window's first cell.
    origin: (i32, i32),
    /// Cells along x and y.
    dims: (usize, usize),
    /// The layer's height per cell (`+inf` where the edge never passed), `y` major.
    layer: Vec<f32>,
    /// The board's height per cell before the cut, NaN off the board.
    before: Vec<f32>,
}

impl Window {
    /// The window of `layer` over `board` (its cells holding wood: `extent`).
    pub fn new(layer: &Layer, board: &Heightmap, extent: Extent) -> Window {
        let tiles: Vec<((i32, i32), &[f32])> = layer.tiles().collect();
        let (Some(lo), Some(hi)) = (
            tiles
                .iter()
                .map(|(t, _)| *t)
                .reduce(|a, b| (a.0.min(b.0), a.1.min(b.1))),
            tiles
                .iter()
                .map(|(t, _)| *t)
                .reduce(|a, b| (a.0.max(b.0), a.1.max(b.1))),
        ) else {
            return Window {
                origin: (0, 0),
                dims: (0, 0),
                layer: Vec::new(),
                before: Vec::new(),
            };
        };
        let dims = (
            (hi.0 - lo.0 + 1) as usize * TILE,
            (hi.1 - lo.1 + 1) as usize * TILE,
        );
        let origin = cell_of(lo, 0);
        let mut w = Window {
            origin,
            dims,
            layer: vec![f32::INFINITY; dims.0 * dims.1],
            before: vec![f32::NAN; dims.0 * dims.1],
        };
        for (t, tile) in tiles {
            let board_tile = board.tile(t);
            let (ci, cj) = cell_of(t, 0);
            let (x, y) = ((ci - origin.0) as usize, (cj - origin.1) as usize);
            // The tile's cells on the board: columns `cols` of rows `rows`.
            let span = |(lo, hi): (i32, i32), first: i32| {
                let clamp = |v: i32| (v - first).clamp(0, TILE as i32) as usize;
                clamp(lo)..clamp(hi)
            };
            let (cols, rows) = (span(extent.i, ci), span(extent.j, cj));
            for r in 0..TILE {
                let at = (y + r) * dims.0 + x;
                w.layer[at..at + TILE].copy_from_slice(&tile[r * TILE..(r + 1) * TILE]);
                if !rows.contains(&r) || cols.is_empty() {
                    continue;
                }
                let dst = &mut w.before[at + cols.start..at + cols.end];
                match board_tile {
                    Some(b) => dst.copy_from_slice(&b[r * TILE + cols.start..r * TILE + cols.end]),
                    None => dst.fill(0.0),
                }
            }
        }
        w
    }

    /// The layer's height at cell `(i, j)` (`+inf` where the edge never passed) and the
    /// board's before the cut (`None` off the board, or where the edge never passed).
    #[inline]
    pub fn get(&self, i: i32, j: i32) -> (f64, Option<f64>) {
        let (x, y) = (
            i64::from(i) - i64::from(self.origin.0),
            i64::from(j) - i64::from(self.origin.1),
        );
        if x < 0 || y < 0 || x as usize >= self.dims.0 || y as usize >= self.dims.1 {
            return (f64::INFINITY, None);
        }
        let k = y as usize * self.dims.0 + x as usize;
        let b = self.before[k];
        (
            f64::from(self.layer[k]),
            (!b.is_nan()).then_some(f64::from(b)),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_window_reads_what_the_layer_and_the_board_hold() {
        let mut layer = Layer::new();
        let mut board = Heightmap::new();
        let extent = Extent::new(Some([10e-3, 10e-3]), 1e-4);
        for (i, j) in [(5, 5), (70, 3), (-3, 2), (99, 99), (100, 50)] {
            layer.lower(i, j, -1e-3);
        }
        let (t, _) = (((70 >> 6), 0), 0);
        board.tile_mut(t)[3 * TILE + (70 - 64)] = -5e-4;
        let w = Window::new(&layer, &board, extent);
        for j in -70..140 {
            for i in -70..140 {
                let on = extent.holds(i, j);
                let (z, before) = w.get(i, j);
                assert_eq!(z, f64::from(layer.get(i, j)), "({i}, {j})");
                if z.is_finite() {
                    let b = on.then(|| f64::from(board.get(i, j)));
                    assert_eq!(before, b, "({i}, {j})");
                }
            }
        }
        assert_eq!(
            w.get(70, 3),
            (f64::from(-1e-3f32), Some(f64::from(-5e-4f32)))
        );
        assert_eq!(w.get(100, 50).1, None, "off the 10 mm board");
        let empty = Window::new(&Layer::new(), &board, extent);
        assert_eq!(empty.get(0, 0), (f64::INFINITY, None));
    }
}
