//! Heights on a grid of square cells in the workpiece frame, stored in tiles.
//!
//! Cell `(i, j)` is the square `[i r, (i + 1) r) × [j r, (j + 1) r)` of the board plane
//! (`r` the resolution), its height the value at its centre, in metres above the board's
//! top surface (0 uncut, negative carved). Cells are grouped in tiles of [`TILE`] ×
//! [`TILE`]; a tile is allocated only when a cut reaches it, so memory follows the carved
//! area, not the board (a 600 × 600 mm board carved all over at 0.1 mm is at most 8,836
//! tiles of 16 KiB, 145 MB; `docs/performance.md`). The tiles sit in a dense table of
//! slots over the tiles reached so far, which grows as cuts reach further: finding a
//! cell's tile is arithmetic, not a search.
//!
//! [`Heightmap`] is the board (cells no cut reached read 0); [`Layer`] is one cut's swept
//! edge surface while it is rasterized (cells the edge never passed read `+inf`).

/// Cells along a tile's side.
pub const TILE: usize = 64;
const SHIFT: u32 = TILE.trailing_zeros();
const MASK: i32 = TILE as i32 - 1;

/// The tile of cell `(i, j)` and the cell's place in it (rows of `TILE`, `y` major).
fn tile_of(i: i32, j: i32) -> ((i32, i32), usize) {
    (
        (i >> SHIFT, j >> SHIFT),
        ((j & MASK) as usize) * TILE + (i & MASK) as usize,
    )
}

/// `x.floor()` as a cell index, without the library call `floor` is on CPUs without
/// SSE4.1 and without the checks of a saturating `as i32` (the simulation takes
/// hundreds of thousands per cut); `x` within ±2³⁰. Adding 1.5 · 2⁵² rounds `x` to the
/// nearest integer, which the low 32 bits of the sum hold in two's complement; one
/// less when that is above `x`.
#[inline]
pub fn floor_index(x: f64) -> i32 {
    const ROUND: f64 = 6_755_399_441_055_744.0;
    let t = (x + ROUND).to_bits() as u32 as i32;
    t - i32::from(f64::from(t) > x)
}

/// The cell index of cell `k` of tile `t`.
pub fn cell_of(t: (i32, i32), k: usize) -> (i32, i32) {
    (
        (t.0 << SHIFT) + (k % TILE) as i32,
        (t.1 << SHIFT) + (k / TILE) as i32,
    )
}

/// Tiles allocated on demand in a growing table of slots; unallocated cells read `fill`.
#[derive(Debug, Clone)]
struct Tiles {
    /// Tile index of slot 0.
    origin: (i32, i32),
    /// Slots along x and y.
    dims: (usize, usize),
    slots: Vec<Option<Box<[f32]>>>,
    fill: f32,
}

impl Tiles {
    fn new(fill: f32) -> Self {
        Tiles {
            origin: (0, 0),
            dims: (0, 0),
            slots: Vec::new(),
            fill,
        }
    }

    #[inline]
    fn slot(&self, t: (i32, i32)) -> Option<usize> {
        let (x, y) = (
            i64::from(t.0) - i64::from(self.origin.0),
            i64::from(t.1) - i64::from(self.origin.1),
        );
        (x >= 0 && y >= 0 && (x as usize) < self.dims.0 && (y as usize) < self.dims.1)
            .then(|| y as usize * self.dims.0 + x as usize)
    }

    /// Grows the slot table to hold tile `t`.
    #[cold]
    #[inline(never)]
    fn grow(&mut self, t: (i32, i32)) {
        let (lo, hi) = if self.slots.is_empty() {
            (t, t)
        } else {
            let hi = (
                self.origin.0 + self.dims.0 as i32 - 1,
                self.origin.1 + self.dims.1 as i32 - 1,
            );
            (
                (self.origin.0.min(t.0), self.origin.1.min(t.1)),
                (hi.0.max(t.0), hi.1.max(t.1)),
            )
        };
        let dims = ((hi.0 - lo.0 + 1) as usize, (hi.1 - lo.1 + 1) as usize);
        let mut slots: Vec<Option<Box<[f32]>>> = (0..dims.0 * dims.1).map(|_| None).collect();
        for (k, s) in std::mem::take(&mut self.slots).into_iter().enumerate() {
            if s.is_some() {
                let (tx, ty) = (
                    self.origin.0 + (k % self.dims.0) as i32,
                    self.origin.1 + (k / self.dims.0) as i32,
                );
                slots[(ty - lo.1) as usize * dims.0 + (tx - lo.0) as usize] = s;
            }
        }
        (self.origin, self.dims, self.slots) = (lo, dims, slots);
    }

    fn tile(&self, t: (i32, i32)) -> Option<&[f32]> {
        self.slot(t).and_then(|s| self.slots[s].as_deref())
    }

    #[inline]
    fn tile_mut(&mut self, t: (i32, i32)) -> &mut [f32] {
        let s = match self.slot(t) {
            Some(s) => s,
            None => {
                self.grow(t);
                self.slot(t).expect("grown to hold it")
            }
        };
        let fill = self.fill;
        self.slots[s].get_or_insert_with(|| vec![fill; TILE * TILE].into_boxed_slice())
    }

    fn get(&self, i: i32, j: i32) -> f32 {
        let (t, k) = tile_of(i, j);
        self.tile(t).map_or(self.fill, |tile| tile[k])
    }

    fn iter(&self) -> impl Iterator<Item = ((i32, i32), &[f32])> {
        self.slots.iter().enumerate().filter_map(|(k, s)| {
            s.as_deref().map(|tile| {
                let x = (k % self.dims.0) as i32;
                let y = (k / self.dims.0) as i32;
                ((self.origin.0 + x, self.origin.1 + y), tile)
            })
        })
    }

    fn count(&self) -> usize {
        self.slots.iter().flatten().count()
    }
}

/// Bytes `n` tiles hold.
fn bytes(n: usize) -> usize {
    n * TILE * TILE * std::mem::size_of::<f32>()
}

/// The board's heights.
#[derive(Debug, Clone)]
pub struct Heightmap(Tiles);

impl Default for Heightmap {
    fn default() -> Self {
        Heightmap(Tiles::new(0.0))
    }
}

impl Heightmap {
    /// An uncut board.
    pub fn new() -> Self {
        Self::default()
    }

    /// The height of cell `(i, j)` (m, 0 uncut).
    pub fn get(&self, i: i32, j: i32) -> f32 {
        self.0.get(i, j)
    }

    /// The tile at tile index `t`, if a cut reached it.
    pub fn tile(&self, t: (i32, i32)) -> Option<&[f32]> {
        self.0.tile(t)
    }

    /// The tile at `t`, allocated uncut if no cut reached it yet.
    pub fn tile_mut(&mut self, t: (i32, i32)) -> &mut [f32] {
        self.0.tile_mut(t)
    }

    /// Number of allocated tiles.
    pub fn tiles(&self) -> usize {
        self.0.count()
    }

    /// Bytes the allocated tiles hold.
    pub fn bytes(&self) -> usize {
        bytes(self.tiles())
    }

    /// The allocated tiles with their index, `y` major: the same order on every run.
    pub fn iter(&self) -> impl Iterator<Item = ((i32, i32), &[f32])> {
        self.0.iter()
    }
}

/// One cut's swept edge surface: the lowest height the edge passed at each cell.
#[derive(Debug, Clone)]
pub struct Layer(Tiles);

impl Default for Layer {
    fn default() -> Self {
        Layer(Tiles::new(f32::INFINITY))
    }
}

impl Layer {
    /// An empty layer.
    pub fn new() -> Self {
        Self::default()
    }

    /// Lowers cell `(i, j)` to `z` if `z` is lower.
    #[inline]
    pub fn lower(&mut self, i: i32, j: i32, z: f32) {
        let (t, k) = tile_of(i, j);
        let tile = self.0.tile_mut(t);
        if z < tile[k] {
            tile[k] = z;
        }
    }

    /// Lowers cells `i0..=i1` of row `j` to the heights `z0 + dz (i - i0)` where lower:
    /// one tile look-up per tile the row crosses.
    pub fn lower_row(&mut self, j: i32, (i0, i1): (i32, i32), z0: f64, dz: f64) {
        let mut i = i0;
        while i <= i1 {
            let (t, k) = tile_of(i, j);
            let end = i1.min((t.0 << SHIFT) + MASK);
            let tile = self.0.tile_mut(t);
            let first = f64::from(i - i0);
            for (n, cell) in tile[k..=k + (end - i) as usize].iter_mut().enumerate() {
                let z = (z0 + dz * (first + n as f64)) as f32;
                if z < *cell {
                    *cell = z;
                }
            }
            i = end + 1;
        }
    }

    /// The lowest height the edge passed at cell `(i, j)`, `+inf` where it never did.
    #[inline]
    pub fn get(&self, i: i32, j: i32) -> f32 {
        self.0.get(i, j)
    }

    /// The allocated tiles with their index, `y` major.
    pub fn tiles(&self) -> impl Iterator<Item = ((i32, i32), &[f32])> {
        self.0.iter()
    }

    /// Bytes the allocated tiles hold.
    pub fn bytes(&self) -> usize {
        bytes(self.0.count())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_index_is_floor() {
        for x in [
            -2.5, -2.0, -1e-12, 0.0, 1e-12, 0.999_999, 1.0, 7.5, -7.5, 1e9, -1e9,
        ] {
            assert_eq!(floor_index(x), x.floor() as i32, "{x}");
        }
    }

    #[test]
    fn cells_of_negative_indices_land_in_their_own_tiles() {
        let mut l = Layer::new();
        for (i, j) in [(-1, -1), (0, 0), (63, 64), (-64, 5), (200, -300)] {
            l.lower(i, j, -1e-3);
            assert_eq!(l.get(i, j), -1e-3, "({i}, {j})");
            let (t, k) = tile_of(i, j);
            assert_eq!(cell_of(t, k), (i, j));
        }
        l.lower(0, 0, 5.0);
        assert_eq!(l.get(0, 0), -1e-3, "only lower");
        assert_eq!(l.get(1, 0), f32::INFINITY);
        assert_eq!(l.get(10_000, 0), f32::INFINITY);
        assert_eq!(l.tiles().count(), 5);
        let mut h = Heightmap::new();
        assert_eq!(h.get(-5, 7), 0.0);
        let (t, k) = tile_of(-5, 7);
        h.tile_mut(t)[k] = -2e-3;
        assert_eq!(h.get(-5, 7), -2e-3);
        assert_eq!(h.get(i32::MIN, i32::MAX), 0.0);
        assert_eq!(h.bytes(), TILE * TILE * 4);
        // The order of the tiles is y major, whatever order they were reached in.
        let order: Vec<(i32, i32)> = l.tiles().map(|(t, _)| t).collect();
        let mut sorted = order.clone();
        sorted.sort_by_key(|t| (t.1, t.0));
        assert_eq!(order, sorted);
    }
}
