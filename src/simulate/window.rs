//! One cut's swept layer and the board under it, copied side by side into a dense window
//! of cells for measuring.
//!
//! A cross-section reads a few hundred cells, a cut a few hundred cross-sections: in the
//! window a cell is one index, where the tiled [`Layer`] and [`Heightmap`] take a tile
//! look-up each and the board's [`Extent`] a test. The window spans the tiles the layer
//! holds; outside it the edge never passed, so no cell there is cut.

use super::grid::{cell_of, floor_index, Heightmap, Layer, TILE};
use super::measure::{Extent, EPS};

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
    /// The cells the edge passed more than [`EPS`] below the top surface lie in
    /// `i.0..=i.1` × `j.0..=j.1` (empty when `i.0 > i.1`): only there can it cut.
    cut: CellBox,
}

/// A rectangle of cells, bounds included.
#[derive(Debug, Clone, Copy, PartialEq)]
struct CellBox {
    i: (i32, i32),
    j: (i32, i32),
}

impl CellBox {
    const EMPTY: CellBox = CellBox {
        i: (i32::MAX, i32::MIN),
        j: (i32::MAX, i32::MIN),
    };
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
                cut: CellBox::EMPTY,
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
            cut: CellBox::EMPTY,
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
                let row = &tile[r * TILE..(r + 1) * TILE];
                w.layer[at..at + TILE].copy_from_slice(row);
                let deep = |z: &f32| f64::from(*z) < -EPS;
                if let (Some(a), Some(b)) = (row.iter().position(deep), row.iter().rposition(deep))
                {
                    let (j, c) = (cj + r as i32, &mut w.cut);
                    c.i = (c.i.0.min(ci + a as i32), c.i.1.max(ci + b as i32));
                    c.j = (c.j.0.min(j), c.j.1.max(j));
                }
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

    /// False when no cell of the rectangle between the cells of points `a` and `b` (cell
    /// units: cell `(i, j)` is `[i, i + 1) × [j, j + 1)`) can be cut: the edge passed none
    /// of them deeper than [`EPS`] below the top surface.
    pub fn may_cut(&self, a: [f64; 2], b: [f64; 2]) -> bool {
        let cell = |p: [f64; 2]| (floor_index(p[0]), floor_index(p[1]));
        let (a, b, c) = (cell(a), cell(b), &self.cut);
        a.0.max(b.0) >= c.i.0
            && a.0.min(b.0) <= c.i.1
            && a.1.max(b.1) >= c.j.0
            && a.1.min(b.1) <= c.j.1
    }

    /// The layer's height and the board's before the cut (NaN off the board, or where the
    /// edge never passed) at the cell holding point `(x, y)` in cell units.
    #[inline]
    pub fn probe(&self, x: f64, y: f64) -> (f64, f64) {
        let (i, j) = (
            i64::from(floor_index(x)) - i64::from(self.origin.0),
            i64::from(floor_index(y)) - i64::from(self.origin.1),
        );
        if i < 0 || j < 0 || i as usize >= self.dims.0 || j as usize >= self.dims.1 {
            return (f64::INFINITY, f64::NAN);
        }
        let k = j as usize * self.dims.0 + i as usize;
        (f64::from(self.layer[k]), f64::from(self.before[k]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The window at cell `(i, j)`: the layer, and the board (`None` where NaN).
    fn get(w: &Window, i: i32, j: i32) -> (f64, Option<f64>) {
        let (z, b) = w.probe(f64::from(i) + 0.5, f64::from(j) + 0.5);
        (z, (!b.is_nan()).then_some(b))
    }

    #[test]
    fn the_window_reads_what_the_layer_and_the_board_hold() {
        let mut layer = Layer::new();
        let mut board = Heightmap::new();
        let extent = Extent::new(Some([10e-3, 10e-3]), 1e-4);
        for (i, j) in [(5, 5), (70, 3), (-3, 2), (99, 99), (100, 50)] {
            layer.lower(i, j, -1e-3);
        }
        // Cell (70, 3) is cell (6, 3) of tile (1, 0).
        board.tile_mut((1, 0))[3 * TILE + 6] = -5e-4;
        let w = Window::new(&layer, &board, extent);
        for j in -70..140 {
            for i in -70..140 {
                let on = extent.holds(i, j);
                let (z, before) = get(&w, i, j);
                assert_eq!(z, f64::from(layer.get(i, j)), "({i}, {j})");
                if z.is_finite() {
                    let b = on.then(|| f64::from(board.get(i, j)));
                    assert_eq!(before, b, "({i}, {j})");
                }
            }
        }
        assert_eq!(
            get(&w, 70, 3),
            (f64::from(-1e-3f32), Some(f64::from(-5e-4f32)))
        );
        assert_eq!(get(&w, 100, 50).1, None, "off the 10 mm board");
        assert!(w.may_cut([70.5, 3.5], [70.5, 3.5]) && w.may_cut([-80.0, 2.5], [-2.5, 2.5]));
        assert!(!w.may_cut([-80.0, 2.0], [-3.5, 7.0]) && !w.may_cut([0.0, 100.0], [120.0, 140.0]));
        let (z, b) = w.probe(70.5, 3.99);
        assert_eq!((z, b), (f64::from(-1e-3f32), f64::from(-5e-4f32)));
        assert!(w.probe(100.5, 50.5).1.is_nan(), "off the board");
        assert!(w.probe(1e6, 0.0).0.is_infinite());
        let empty = Window::new(&Layer::new(), &board, extent);
        assert!(!empty.may_cut([0.0, 0.0], [10.0, 10.0]));
        assert_eq!(get(&empty, 0, 0), (f64::INFINITY, None));
    }
}
