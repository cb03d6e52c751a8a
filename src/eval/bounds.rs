//! The board's bounds: a cut whose drawn curve leaves the board (`workpiece size`) is an
//! error at its `cut` statement (E0309), with the pattern calls that drew it.
//!
//! The board is the rectangle from the drawing's origin to `size` in workpiece
//! coordinates (x along its width, y along its height), the rectangle `carvec preview`
//! draws and the joint planner keeps the arm away from. The check is on the drawn curve
//! (the edge's centre line), exactly: an arc's extreme points count, not only its ends.
//! Without `workpiece size` there is no board to leave, and nothing is checked. A shape
//! split into strokes is checked whole: one error per `cut` statement.

use super::value::{fmt_number, Number};
use crate::diag::{codes, Diagnostic};
use crate::drawing::{Cut, Settings};
use crate::units::Dim;

/// How far (m) a curve may pass an edge before it leaves the board: rounding of the
/// transforms (a rotation by 90° is not exact in floating point), not a margin.
pub const EDGE_TOLERANCE: f64 = 1e-9;

/// The E0309 errors of the cuts that leave the board, in program order.
pub fn check(settings: &Settings, cuts: &[Cut]) -> Vec<Diagnostic> {
    let Some([w, h]) = settings.workpiece.size else {
        return Vec::new();
    };
    // Lengths in the program's units, to 0.1 of them (the check itself is exact).
    let unit = settings.units.to_si();
    let len = |v: f64| {
        let rounded = (v / unit * 10.0).round() / 10.0 * unit;
        fmt_number(Number::new(rounded, Dim::LENGTH), settings.units)
    };
    let mut out = Vec::new();
    // One shape at a time: the strokes of one `cut` statement follow each other.
    let mut k = 0;
    while k < cuts.len() {
        let cut = &cuts[k];
        let mut b = cut.curve.bounding_box();
        k += 1;
        while k < cuts.len() && cuts[k].stroke > 0 {
            b = b.union(&cuts[k].curve.bounding_box());
            k += 1;
        }
        // How far past each edge the curve reaches (positive: outside).
        let past = [
            (-b.min[0], "x", b.min[0]),
            (b.max[0] - w, "x", b.max[0]),
            (-b.min[1], "y", b.min[1]),
            (b.max[1] - h, "y", b.max[1]),
        ];
        let Some(&(by, axis, at)) = past
            .iter()
            .filter(|p| p.0 > EDGE_TOLERANCE)
            .max_by(|a, b| a.0.total_cmp(&b.0))
        else {
            continue;
        };
        let d = Diagnostic::error(codes::CUT_OFF_BOARD, cut.span, "this cut leaves the board")
            .with_primary_label(format!(
                "it reaches {axis} = {}, {} past the board's edge (the board is {} × {}, from (0, 0))",
                len(at),
                len(by),
                len(w),
                len(h)
            ))
            .with_help(
                "move the cut onto the board (a `translate` block), or give the board's true `workpiece size`",
            );
        out.push(cut.label_call_chain(d));
    }
    out
}
