//! Measuring one cut's groove as the study measured its test cuts (Table 1 of *Learning
//! CAM from demonstration*), and carving it into the board.
//!
//! Measured against the board as it was before the cut (earlier cuts included):
//!
//! - cross-sections across the tool centre point's path in the board plane, one cell
//!   apart along it; in each, the groove is the run of cells where this cut removes wood
//!   (more than [`EPS`]) around the path, its **width** the run's extent (its ends placed
//!   where the swept surface meets the wood, interpolated between cells) and its
//!   **depth** the deepest point of the carved surface below the board's top;
//! - **width** and **depth**, mean and max over the cross-sections that cut wood;
//!   **length** from the first such cross-section to the last, along the path;
//! - **volume**: the wood above the swept surface, summed over the cells;
//! - **corners in wood**: where along the groove a corner of the edge was below the wood's
//!   surface. A carver keeps the corners out: buried, they tear the groove's sides
//!   instead of cutting them, and the groove is as wide as the tool;
//! - **edges**: the two ends of every cross-section's groove on the board, the groove's
//!   outline as `carvec preview` draws it.

use super::edge::EdgeShape;
use super::grid::{cell_of, floor_index, Heightmap, Layer, TILE};
use super::sweep::Swept;
use super::window::Window;
use serde::Serialize;

/// Least removal (m) that counts as cut: 1 µm.
pub const EPS: f64 = 1e-6;

/// A stretch along the groove where a corner of the edge was in the wood.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CornerSpan {
    /// Where it starts, along the groove from its start (m).
    pub from: f64,
    /// Where it ends (m).
    pub to: f64,
    /// The tool centre point where it starts, `[x, y]` in the workpiece frame (m).
    pub start: [f64; 2],
    /// The tool centre point where it ends.
    pub end: [f64; 2],
}

/// One cut's groove. SI units: metres, cubic metres.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Groove {
    /// Length along the path, first to last cross-section that cut wood (m).
    pub length: f64,
    /// Mean width over the cross-sections that cut wood (m).
    pub width_mean: f64,
    /// Largest width (m).
    pub width_max: f64,
    /// Mean over the cross-sections of their deepest point below the surface (m).
    pub depth_mean: f64,
    /// Deepest point of the groove below the board's top surface (m).
    pub depth_max: f64,
    /// Wood this cut removed (m³).
    pub volume: f64,
    /// Where a corner of the edge was in the wood, in order along the groove.
    pub corners_in_wood: Vec<CornerSpan>,
    /// The groove's edges: runs of consecutive cross-sections that cut wood, each
    /// cross-section's `[left, right]` ends (`[x, y]` in the workpiece frame, m; left
    /// of the path's direction first). Not in the JSON forms.
    #[serde(skip)]
    pub edges: Vec<Vec<[[f64; 2]; 2]>>,
}

impl Groove {
    /// Total length along the groove with a corner in the wood (m).
    pub fn corners_length(&self) -> f64 {
        self.corners_in_wood.iter().map(|c| c.to - c.from).sum()
    }
}

/// Which cells hold wood: those whose centres lie on the board (`workpiece size`, from
/// the drawing's origin).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extent {
    /// Cells `lo..hi` along x hold wood.
    pub i: (i32, i32),
    /// Cells `lo..hi` along y hold wood.
    pub j: (i32, i32),
}

impl Extent {
    /// Half the side of the square taken as the board when the program gives no `size`
    /// (m): 2 m around the drawing's origin, farther than any arm carvec knows reaches.
    pub const UNBOUNDED_HALF: f64 = 2.0;

    /// The cells of a board `size` (m) at `resolution`; without a size, those of the
    /// square [`Extent::UNBOUNDED_HALF`] around the origin.
    pub fn new(size: Option<[f64; 2]>, resolution: f64) -> Extent {
        // Cells whose centre (i + 0.5) r lies in [a, b].
        let cells = |a: f64, b: f64| -> (i32, i32) {
            let lo = (a / resolution - 0.5).ceil();
            let hi = (b / resolution - 0.5).floor() + 1.0;
            (lo.clamp(-1e9, 1e9) as i32, hi.clamp(-1e9, 1e9) as i32)
        };
        match size {
            None => {
                let h = Self::UNBOUNDED_HALF;
                Extent {
                    i: cells(-h, h),
                    j: cells(-h, h),
                }
            }
            Some([w, h]) => Extent {
                i: cells(0.0, w),
                j: cells(0.0, h),
            },
        }
    }

    /// True when cell `(i, j)` holds wood.
    pub fn holds(&self, i: i32, j: i32) -> bool {
        i >= self.i.0 && i < self.i.1 && j >= self.j.0 && j < self.j.1
    }
}

/// The board before a cut, as the measurement reads it.
struct Wood<'a> {
    board: &'a Heightmap,
    extent: Extent,
    inv: f64,
}

impl Wood<'_> {
    fn cell(&self, x: f64, y: f64) -> (i32, i32) {
        (floor_index(x * self.inv), floor_index(y * self.inv))
    }

    /// The wood's height at cell `(i, j)`, `None` off the board.
    fn before(&self, i: i32, j: i32) -> Option<f64> {
        self.extent.holds(i, j).then(|| self.board.get(i, j) as f64)
    }
}

/// One cross-section, where the cut removes wood.
struct Section {
    width: f64,
    depth: f64,
    /// The groove's ends, left and right of the path (m).
    ends: [[f64; 2]; 2],
}

/// One cross-section, or `None` where the cut removes no wood. In cell units: `centre`
/// the tool centre point's cell coordinates, `normal` a unit vector across the path (one
/// sample a cell); `step` the cell size (m).
fn section(
    cells: &Window,
    centre: [f64; 2],
    normal: [f64; 2],
    step: f64,
    (seed, reach): (usize, usize),
) -> Option<Section> {
    let point = |m: i64| {
        let m = m as f64;
        [centre[0] + m * normal[0], centre[1] + m * normal[1]]
    };
    // (layer, board before) at sample m, the board NaN off it.
    let at = |m: i64| {
        let [x, y] = point(m);
        cells.probe(x, y)
    };
    // Whether the cut removes wood at a sample (more than EPS; the wood is never above
    // the top surface, so a layer no lower than -EPS never does; NaN compares false).
    let cut = |(z, b): (f64, f64)| z < -EPS && z - b < -EPS;
    let (seed, reach) = (seed as i64, reach as i64);
    // The groove this cross-section measures holds a sample within the edge's half
    // width of the path (the middle of the edge is on it); the groove may then extend
    // as far as the edge reaches. The seed search's samples lie between its ends'
    // cells.
    if !cells.may_cut(point(-seed), point(seed)) {
        return None;
    }
    let (seed, first) = (0..=seed)
        .flat_map(|k| [-k, k])
        .map(|m| (m, at(m)))
        .find(|&(_, v)| cut(v))?;
    // Where it cuts, the carved surface is the layer.
    let mut depth = -first.0;
    // Walks from the seed to the groove's last sample in on one side (`dir` -1 or +1),
    // the deepest point on the way, and returns (last in, its removal, the first sample
    // out).
    let mut walk = |dir: i64| -> (i64, f64, (f64, f64)) {
        let (mut m, mut g_in) = (seed, first.0 - first.1);
        while m * dir < reach {
            let v = at(m + dir);
            if !cut(v) {
                return (m, g_in, v);
            }
            depth = depth.max(-v.0);
            (m, g_in) = (m + dir, v.0 - v.1);
        }
        (m, g_in, at(m + dir))
    };
    let (lo, g_lo, out_lo) = walk(-1);
    let (hi, g_hi, out_hi) = walk(1);
    // The groove's side between the last sample in and the first out, where the swept
    // surface meets the wood (linear in between), or half way if the edge never passed
    // there or it is off the board.
    let side = |inside: i64, g_in: f64, (z, b): (f64, f64), dir: i64| -> f64 {
        let g_out = z - b;
        let frac = if g_out.is_finite() && g_out > g_in {
            g_in / (g_in - g_out)
        } else {
            0.5
        };
        inside as f64 + frac.clamp(0.0, 1.0) * dir as f64
    };
    let (left, right) = (side(hi, g_hi, out_hi, 1), side(lo, g_lo, out_lo, -1));
    let end = |s: f64| {
        [
            (centre[0] + s * normal[0]) * step,
            (centre[1] + s * normal[1]) * step,
        ]
    };
    Some(Section {
        width: (left - right) * step,
        depth: depth.max(0.0),
        ends: [end(left), end(right)],
    })
}

/// Measures the groove `swept` leaves in `board` (before the cut), `edge` the edge it
/// was swept with.
pub fn measure(
    swept: &Swept,
    board: &Heightmap,
    extent: Extent,
    resolution: f64,
    edge: &EdgeShape,
) -> Groove {
    let reach = edge.reach;
    let half = edge.corners()[1][0];
    let wood = Wood {
        board,
        extent,
        inv: 1.0 / resolution,
    };
    let cells = Window::new(&swept.layer, board, extent);
    let st = &swept.stations;
    let xy: Vec<[f64; 2]> = st.iter().map(|s| [s.tcp.x, s.tcp.y]).collect();
    let mut along = vec![0.0; xy.len()];
    for k in 1..xy.len() {
        along[k] = along[k - 1] + (xy[k][0] - xy[k - 1][0]).hypot(xy[k][1] - xy[k - 1][1]);
    }
    let samples = (
        (half / resolution).ceil() as usize + 1,
        (reach / resolution).ceil() as usize + 2,
    );
    let (mut widths, mut depths, mut first, mut last) = (Vec::new(), Vec::new(), None, 0.0);
    let mut edges: Vec<Vec<[[f64; 2]; 2]>> = Vec::new();
    let mut run: Vec<[[f64; 2]; 2]> = Vec::new();
    // The direction of the last cross-section on the edges: where the path turns back
    // on itself (a retract pulling back), its cross-sections would swap the edges' sides,
    // so they are left off the edges (not off the measurements).
    let mut forward: Option<[f64; 2]> = None;
    // Cross-sections only where the edge can have passed: within its reach along the
    // path of the stations where it dips below the board's top.
    let dipping: Vec<usize> = (0..st.len()).filter(|&k| st[k].low < 0.0).collect();
    let (Some(&a), Some(&b)) = (dipping.first(), dipping.last()) else {
        return Groove::default();
    };
    let mut next = (along[a] - reach).max(0.0);
    let end = along[b] + reach;
    for k in 1..xy.len() {
        if along[k - 1] > end {
            break;
        }
        let len = along[k] - along[k - 1];
        if len < 1e-12 {
            continue;
        }
        let t = [
            (xy[k][0] - xy[k - 1][0]) / len,
            (xy[k][1] - xy[k - 1][1]) / len,
        ];
        while next <= along[k] {
            let u = (next - along[k - 1]) / len;
            let c = [xy[k - 1][0] + u * t[0] * len, xy[k - 1][1] + u * t[1] * len];
            let c = [c[0] * wood.inv, c[1] * wood.inv];
            match section(&cells, c, [-t[1], t[0]], resolution, samples) {
                Some(s) => {
                    widths.push(s.width);
                    depths.push(s.depth);
                    let back = forward.is_some_and(|f| f[0] * t[0] + f[1] * t[1] < 0.0);
                    if back {
                        if !run.is_empty() {
                            edges.push(std::mem::take(&mut run));
                        }
                    } else {
                        run.push(s.ends);
                        forward = Some(t);
                    }
                    first.get_or_insert(next);
                    last = next;
                }
                None if !run.is_empty() => edges.push(std::mem::take(&mut run)),
                None => {}
            }
            next += resolution;
        }
    }
    if !run.is_empty() {
        edges.push(run);
    }
    let start = first.unwrap_or(0.0);
    let mean = |v: &[f64]| {
        if v.is_empty() {
            0.0
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    let max = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    // Stations with a corner below the wood, merged into spans of consecutive stations.
    let buried = |k: usize| {
        st[k].corners.iter().any(|c| {
            let (i, j) = wood.cell(c.x, c.y);
            wood.before(i, j).is_some_and(|h| c.z < h - EPS)
        })
    };
    let mut corners: Vec<CornerSpan> = Vec::new();
    let mut open: Option<usize> = None;
    for k in 0..=st.len() {
        let b = k < st.len() && buried(k);
        match (b, open) {
            (true, None) => open = Some(k),
            (false, Some(a)) => {
                corners.push(CornerSpan {
                    from: (along[a] - start).max(0.0),
                    to: (along[k - 1] - start).max(0.0),
                    start: xy[a],
                    end: xy[k - 1],
                });
                open = None;
            }
            _ => {}
        }
    }
    Groove {
        length: if first.is_some() { last - start } else { 0.0 },
        width_mean: mean(&widths),
        width_max: max(&widths),
        depth_mean: mean(&depths),
        depth_max: max(&depths),
        volume: 0.0,
        corners_in_wood: corners,
        edges,
    }
}

/// Carves `layer` into `board` (lowering every cell on the board to the swept surface
/// where it is lower) and returns the volume removed (m³), summed in the layer's tile
/// order so that it is the same number on every run.
pub fn carve(board: &mut Heightmap, layer: &Layer, extent: Extent, resolution: f64) -> f64 {
    let mut volume = 0.0;
    for (t, tile) in layer.tiles() {
        // The tile's cells on the board: rows `j`, columns `i` of the tile.
        let (c0, c1) = cell_of(t, 0);
        let span = |(lo, hi): (i32, i32), first: i32| {
            ((lo - first).clamp(0, TILE as i32) as usize)
                ..((hi - first).clamp(0, TILE as i32) as usize)
        };
        let (is, js) = (span(extent.i, c0), span(extent.j, c1));
        if is.is_empty() || js.is_empty() {
            continue;
        }
        // The first row this layer lowers a cell of; no tile is allocated for a layer
        // that lowers none.
        let current = board.tile(t);
        let lowers = |j: &usize| {
            let (l, r) = (j * TILE + is.start, j * TILE + is.end);
            match current {
                Some(c) => tile[l..r].iter().zip(&c[l..r]).any(|(z, b)| z < b),
                None => tile[l..r].iter().any(|z| *z < 0.0),
            }
        };
        let Some(j0) = js.clone().find(lowers) else {
            continue;
        };
        let b = board.tile_mut(t);
        let mut sum = 0.0f64;
        for j in j0..js.end {
            let (l, r) = (j * TILE + is.start, j * TILE + is.end);
            for (z, h) in tile[l..r].iter().zip(&mut b[l..r]) {
                if z < h {
                    sum += (*h - z) as f64;
                    *h = *z;
                }
            }
        }
        volume += sum;
    }
    volume * resolution * resolution
}
