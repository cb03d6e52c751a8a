//! Sweeping the edge along one cut's path: stations, and the ribbon between them
//! rasterized into a [`Layer`].
//!
//! The path is the cut's own (approach, cut, retract) as the compile samples it
//! ([`CutInterp`], the interpolation the trajectory's samples are taken from), moved into
//! the workpiece frame. Intervals of the path that stay farther above the board than the
//! edge reaches are skipped (a bound on the interval's lowest point, not a sample). The
//! others are cut into sub-steps so that the straight ribbon between two strays less than
//! [`DEVIATION_CELLS`] of a cell from the interpolated path (a tenth: the compiled path's
//! own accuracy against the skill's mean), judged half way between the interval's ends at
//! the corners of the part of the edge in the wood (a smooth path strays from a chord by
//! the square of its length), and no point of the edge moves more than [`STEP_CELLS`]
//! cells. The edge's polyline at consecutive sub-steps spans a ribbon of quadrilaterals,
//! each split into two triangles. Every cell whose centre lies under a triangle (in the
//! board plane) takes the triangle's height there if it is lower than what the cell
//! holds: the layer is the lowest surface the edge swept over each cell, and the wood
//! above it is what the cut removes. Because every triangle is rasterized at the cell
//! centres it covers, no cell is skipped however long a sub-step is. A minimum
//! does not depend on the order it is taken in, so the layer is the same bytes whatever
//! the order or the thread.

use super::edge::EdgeShape;
use super::grid::{floor_index, Layer};
use super::measure::Extent;
use crate::motion::interp::CutInterp;
use crate::motion::CutPath;
use nalgebra::{Isometry3, Point3, Vector3};

/// Most sub-steps one interval of a path is cut into (a path interval can move the edge
/// at most this many cells).
const MAX_SUBSTEPS: usize = 100_000;
/// The farthest (in cells) any point of the edge moves between two sub-steps.
pub const STEP_CELLS: f64 = 16.0;
/// How far (in cells) the ribbon between two sub-steps may stray from the edge's path.
pub const DEVIATION_CELLS: f64 = 0.1;

/// The edge at one sub-step of the path, in the workpiece frame (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Station {
    /// The tool centre point.
    pub tcp: Vector3<f64>,
    /// The two corners of the edge.
    pub corners: [Vector3<f64>; 2],
    /// The lowest point of the edge's height (m, below 0 in the wood's reach).
    pub low: f64,
    /// The tool's x-axis and the edge's up direction (unit vectors).
    pub axes: [Vector3<f64>; 2],
}

/// One cut swept: its layer and the stations it was swept through, in path order.
#[derive(Debug, Clone, Default)]
pub struct Swept {
    /// The lowest surface the edge passed over each cell.
    pub layer: Layer,
    /// The stations within reach of the wood, in order.
    pub stations: Vec<Station>,
}

/// Sweeps `edge` along `path` (robot base frame; `to_workpiece` maps it into the
/// workpiece frame, a turn about the vertical and a shift) at `resolution` (m), over the
/// cells of `extent`.
pub fn sweep(
    path: &CutPath,
    to_workpiece: &Isometry3<f64>,
    edge: &EdgeShape,
    resolution: f64,
    extent: Extent,
) -> Swept {
    let interp = CutInterp::new(path);
    let up = up_sign(path, to_workpiece);
    // A turn about the vertical keeps heights: workpiece z = base z + this.
    let dz = to_workpiece.translation.vector.z;
    let margin = edge.reach + resolution;
    let bounds = edge.bounds();
    // The tool centre point and the edge's axes at time `t`, in the workpiece frame.
    let frame = |t: f64| -> (Vector3<f64>, [Vector3<f64>; 2]) {
        let pose = interp.pose(t);
        let p = to_workpiece * Point3::from(pose.position);
        let r = to_workpiece.rotation * pose.orientation;
        (p.coords, [r * Vector3::x(), r * Vector3::y() * up])
    };
    let station = |t: f64, points: &mut Vec<Vector3<f64>>| -> Station {
        let (p, [x, y]) = frame(t);
        points.clear();
        points.extend(edge.points.iter().map(|e| p + x * e[0] + y * e[1]));
        Station {
            tcp: p,
            corners: [points[0], points[points.len() - 1]],
            low: points.iter().map(|q| q.z).fold(f64::INFINITY, f64::min),
            axes: [x, y],
        }
    };
    let mut out = Swept::default();
    let inv = 1.0 / resolution;
    let (mut prev, mut cur, mut next) = (Vec::new(), Vec::new(), Vec::new());
    let mut last: Option<Station> = None;
    for k in 0..interp.intervals() {
        if interp.lowest_z_bound(k) + dz > margin {
            last = None;
            continue;
        }
        let (t0, t1) = (path.times[k], path.times[k + 1]);
        let from = match last {
            Some(st) => st,
            None => {
                let st = station(t0, &mut prev);
                out.stations.push(st);
                st
            }
        };
        let end = station(t1, &mut next);
        let wet = wet_bounds(edge, &prev, &next).unwrap_or(bounds);
        let n = substeps([&from, &end], frame(0.5 * (t0 + t1)), &wet, resolution);
        for s in 1..n {
            let st = station(t0 + (t1 - t0) * s as f64 / n as f64, &mut cur);
            ribbon(&mut out.layer, &prev, &cur, inv, &extent);
            std::mem::swap(&mut prev, &mut cur);
            out.stations.push(st);
        }
        ribbon(&mut out.layer, &prev, &next, inv, &extent);
        std::mem::swap(&mut prev, &mut next);
        out.stations.push(end);
        last = Some(end);
    }
    out
}

/// +1 when the tool's y-axis points away from the board over the path (the edge's
/// corners rise along +y), -1 when it points into it: decided once per cut, by the sum
/// of the axis' heights over the path's poses.
fn up_sign(path: &CutPath, to_workpiece: &Isometry3<f64>) -> f64 {
    let s: f64 = path
        .poses
        .iter()
        .map(|p| (to_workpiece.rotation * p.orientation * Vector3::y()).z)
        .sum();
    if s < 0.0 {
        -1.0
    } else {
        1.0
    }
}

/// The corners of the rectangle (in the edge's coordinates) holding the part of the edge
/// that rasterizes between two stations whose edge points are `a` and `b`: the points
/// below the board's top surface at either, and their neighbours (the quadrilaterals
/// they span reach below it). `None` when no point is below.
fn wet_bounds(edge: &EdgeShape, a: &[Vector3<f64>], b: &[Vector3<f64>]) -> Option<[[f64; 2]; 4]> {
    let wet = |&j: &usize| a[j].z.min(b[j].z) < 0.0;
    let n = edge.points.len();
    let first = (0..n).find(wet)?;
    let last = (0..n).rev().find(wet)?;
    let part = &edge.points[first.saturating_sub(1)..=(last + 1).min(n - 1)];
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in part {
        for c in 0..2 {
            lo[c] = lo[c].min(p[c]);
            hi[c] = hi[c].max(p[c]);
        }
    }
    Some([
        [lo[0], lo[1]],
        [hi[0], lo[1]],
        [lo[0], hi[1]],
        [hi[0], hi[1]],
    ])
}

/// Sub-steps between two stations `[from, end]` (`mid` the frame half way in time) so that
/// the ribbon between consecutive sub-steps strays less than [`DEVIATION_CELLS`] from
/// the path and no point of the edge moves more than [`STEP_CELLS`] cells. How far a
/// point strays from the straight line between two stations and how far it moves are
/// convex functions of its place on the edge, so both are largest at a corner of the
/// edge's bounding rectangle `bounds`. A smooth path strays from its chords by the
/// square of their length: `n` sub-steps stray `1/n²` of what one does.
fn substeps(
    [from, end]: [&Station; 2],
    mid: (Vector3<f64>, [Vector3<f64>; 2]),
    bounds: &[[f64; 2]; 4],
    resolution: f64,
) -> usize {
    let at =
        |(p, x): (Vector3<f64>, [Vector3<f64>; 2]), e: &[f64; 2]| p + x[0] * e[0] + x[1] * e[1];
    let (mut moved, mut strayed) = (0.0f64, 0.0f64);
    for e in bounds {
        let (a, m, b) = (
            at((from.tcp, from.axes), e),
            at(mid, e),
            at((end.tcp, end.axes), e),
        );
        moved = moved.max((b - a).norm());
        strayed = strayed.max((m - (a + b) * 0.5).norm());
    }
    let by_move = (moved / (STEP_CELLS * resolution)).ceil();
    let by_stray = (strayed / (DEVIATION_CELLS * resolution)).sqrt().ceil();
    (by_move.max(by_stray) as usize).clamp(1, MAX_SUBSTEPS)
}

/// Rasterizes the ribbon between the edge polylines `a` and `b` (same length), skipping
/// quadrilaterals wholly above the board's top surface (no wood there).
fn ribbon(layer: &mut Layer, a: &[Vector3<f64>], b: &[Vector3<f64>], inv: f64, ext: &Extent) {
    for j in 0..a.len().saturating_sub(1) {
        let q = [a[j], a[j + 1], b[j + 1], b[j]];
        if q.iter().all(|p| p.z >= 0.0) {
            continue;
        }
        triangle(layer, [q[0], q[1], q[2]], inv, ext);
        triangle(layer, [q[0], q[2], q[3]], inv, ext);
    }
}

/// Lowers every cell of `ext` whose centre lies in the triangle `p` (board plane, edges
/// included) to the triangle's height there. `inv` is cells per metre.
fn triangle(layer: &mut Layer, p: [Vector3<f64>; 3], inv: f64, ext: &Extent) {
    // Cell units: the centre of cell (i, j) is at (i, j).
    let v = p.map(|q| [q.x * inv - 0.5, q.y * inv - 0.5]);
    let (e1, e2) = (
        [v[1][0] - v[0][0], v[1][1] - v[0][1]],
        [v[2][0] - v[0][0], v[2][1] - v[0][1]],
    );
    let det = e1[0] * e2[1] - e1[1] * e2[0];
    // Degenerate in the board plane, or not finite (a NaN or infinite vertex makes the
    // determinant so).
    if !(det.abs() >= 1e-12 && det.is_finite()) {
        return;
    }
    let (dz1, dz2) = (p[1].z - p[0].z, p[2].z - p[0].z);
    let gx = (dz1 * e2[1] - dz2 * e1[1]) / det;
    let gy = (e1[0] * dz2 - e2[0] * dz1) / det;
    let sign = det.signum();
    // Edge functions, positive inside, with a tolerance relative to each edge's length
    // so that a centre on an edge shared by two triangles is in at least one. On row y,
    // edge k holds for `x >= lo + y dlo` (or `x <=`, by the sign of its slope), or on
    // every x or none when it runs along the row.
    let (mut left, mut right) = ([(0.0, 0.0); 3], [(0.0, 0.0); 3]);
    let (mut nl, mut nr) = (0, 0);
    // Edges along a row, `(d0, a1, tol)`: inside where `d0 (y - a1) >= -tol`.
    let mut along: [(f64, f64, f64); 3] = [(0.0, 0.0, 0.0); 3];
    let mut na = 0;
    for k in 0..3 {
        let (a, b) = (v[k], v[(k + 1) % 3]);
        let d = [sign * (b[0] - a[0]), sign * (b[1] - a[1])];
        let tol = 1e-9 * (d[0].abs() + d[1].abs());
        // Inside: d0 (y - a1) - d1 (x - a0) >= -tol.
        let s = -d[1];
        if s == 0.0 {
            along[na] = (d[0], a[1], tol);
            na += 1;
        } else {
            let bound = ((-tol - d[1] * a[0] + d[0] * a[1]) / s, -d[0] / s);
            if s > 0.0 {
                left[nl] = bound;
                nl += 1;
            } else {
                right[nr] = bound;
                nr += 1;
            }
        }
    }
    let lo = |c: usize| v[0][c].min(v[1][c]).min(v[2][c]);
    let hi = |c: usize| v[0][c].max(v[1][c]).max(v[2][c]);
    // The covered centres, within the board's cells.
    let span = |c: usize, (a, b): (i32, i32)| {
        let from = (-floor_index(-(lo(c) - 1e-9))).max(a);
        let to = floor_index(hi(c) + 1e-9).min(b.saturating_sub(1));
        (from, to)
    };
    let ((i0, i1), (j0, j1)) = (span(0, ext.i), span(1, ext.j));
    'rows: for j in j0..=j1 {
        let y = f64::from(j);
        for &(d0, a1, tol) in &along[..na] {
            if d0 * (y - a1) < -tol {
                continue 'rows;
            }
        }
        // The row's span of x where every edge function holds.
        let (mut xl, mut xr) = (f64::from(i0), f64::from(i1));
        for &(c, s) in &left[..nl] {
            xl = xl.max(c + s * y);
        }
        for &(c, s) in &right[..nr] {
            xr = xr.min(c + s * y);
        }
        if xl > xr {
            continue;
        }
        let (from, to) = (-floor_index(-xl), floor_index(xr));
        if from <= to {
            let z = p[0].z + gx * (f64::from(from) - v[0][0]) + gy * (y - v[0][1]);
            layer.lower_row(j, (from, to), z, gx);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_triangle_lowers_the_cells_whose_centres_it_covers_at_its_plane() {
        let mut l = Layer::new();
        // A right triangle over cells 0..=10 in cell units (1 mm cells), sloping in x.
        let mm = |x: f64, y: f64, z: f64| Vector3::new(x * 1e-3, y * 1e-3, z * 1e-3);
        triangle(
            &mut l,
            [mm(0.5, 0.5, -1.0), mm(10.5, 0.5, -2.0), mm(0.5, 10.5, -1.0)],
            1e3,
            &Extent::new(None, 1e-3),
        );
        assert!((l.get(0, 0) as f64 + 1e-3).abs() < 1e-9);
        assert!((l.get(10, 0) as f64 + 2e-3).abs() < 1e-9);
        assert!(
            (l.get(5, 5) as f64 + 1.5e-3).abs() < 1e-9,
            "on the hypotenuse"
        );
        assert_eq!(l.get(6, 5), f32::INFINITY);
        assert_eq!(l.get(-1, 0), f32::INFINITY);
        let covered = (0..12)
            .flat_map(|j| (0..12).map(move |i| (i, j)))
            .filter(|&(i, j)| l.get(i, j).is_finite())
            .count();
        assert_eq!(covered, 66, "11 + 10 + ... + 1 centres");
    }

    #[test]
    fn two_triangles_of_a_quad_leave_no_gap_on_their_diagonal() {
        let mut l = Layer::new();
        let p = |x: f64, y: f64| Vector3::new(x * 1e-4, y * 1e-4, -1e-4);
        // A skewed quadrilateral whose diagonal passes through many cell centres.
        let q = [p(0.0, 0.0), p(40.0, 0.0), p(43.0, 37.0), p(3.0, 37.0)];
        let ext = Extent::new(None, 1e-4);
        triangle(&mut l, [q[0], q[1], q[2]], 1e4, &ext);
        triangle(&mut l, [q[0], q[2], q[3]], 1e4, &ext);
        for j in 1..36 {
            for i in 4..39 {
                assert!(l.get(i, j).is_finite(), "({i}, {j}) left out");
            }
        }
    }
}
