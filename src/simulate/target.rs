//! Solving a cut's plane offset for the depth or width a maker asks for (`depth=`,
//! `width=` instead of `plane_offset=`, `docs/simulation.md`, "Asking for a depth or a
//! width").
//!
//! `plane_offset` moves the whole adapted path along the board's normal, so the path's
//! own deepest point is `depth0 - offset` (`depth0` its depth at offset 0): a depth is
//! solved from that, then corrected on the simulated groove (which lies a little deeper
//! than the tool centre point where the blade leans), one for one, to a micrometre.
//! A groove's largest width only grows as the path goes deeper (the edge's cross-section
//! widens upward), so a width is solved by a bracketed search on the simulated width
//! (regula falsi, Illinois variant, on the cut carved alone into a fresh board) between
//! the deepest plane `limits max_depth` allows and the plane where the path just touches
//! the surface. A target outside what that range reaches is an error that says what is
//! reachable.

use super::{simulate, Groove, Setup};
use crate::drawing::{Target, TargetKind};
use crate::motion::CutPath;

/// Width the search stops at: within a hundredth of a millimetre of the target.
pub const WIDTH_TOLERANCE: f64 = 1e-5;
/// Depth the correction stops at: within a micrometre of the target.
pub const DEPTH_TOLERANCE: f64 = 1e-6;
/// Most simulations one width search runs.
const MAX_STEPS: usize = 48;
/// The bracket of a width search closes at this (m): a tenth of a micrometre of offset.
const OFFSET_RESOLUTION: f64 = 1e-7;

/// What solving a cut's target gave.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Solved {
    /// What was asked.
    pub kind: TargetKind,
    /// The value asked for (m).
    pub target: f64,
    /// The plane offset chosen (m, negative = deeper).
    pub plane_offset: f64,
    /// What the simulated groove measures at that offset (m): its largest depth or width.
    pub achieved: f64,
    /// `achieved - target` (m).
    pub residual: f64,
}

/// The path moved `offset` along the board's normal.
pub fn shifted(path: &CutPath, offset: f64) -> CutPath {
    let mut p = path.clone();
    for pose in &mut p.poses {
        pose.position.z += offset;
    }
    p
}

fn groove(path: &CutPath, offset: f64, setup: &Setup) -> Groove {
    let p = shifted(path, offset);
    simulate(&[&p], setup).grooves.remove(0)
}

fn measured(kind: TargetKind, g: &Groove) -> f64 {
    match kind {
        TargetKind::Depth => g.depth_max,
        TargetKind::Width => g.width_max,
    }
}

/// Solves `target` for `path` (planned at offset 0, its deepest point `depth0` below the
/// surface), with `max_depth` the deepest the path may go. Errors say, in a maker's
/// words, what is reachable.
pub fn solve(
    path: &CutPath,
    depth0: f64,
    target: &Target,
    max_depth: f64,
    setup: &Setup,
) -> Result<Solved, String> {
    let mm = |v: f64| format!("{:.2} mm", v * 1e3);
    // The deepest plane allowed and the plane where the path just touches the surface.
    let (lo, hi) = (depth0 - max_depth, depth0);
    let offset = match target.kind {
        TargetKind::Depth => {
            // The path's own depth moves one for one with the offset; the groove's too,
            // but it can lie a little below the tool centre point where the blade leans.
            let mut offset = depth0 - target.value;
            for _ in 0..4 {
                let off_by = groove(path, offset, setup).depth_max - target.value;
                if off_by.abs() <= DEPTH_TOLERANCE {
                    break;
                }
                offset += off_by;
            }
            offset
        }
        TargetKind::Width => {
            let widest = groove(path, lo, setup).width_max;
            if target.value > widest + WIDTH_TOLERANCE {
                return Err(format!(
                    "a groove {} wide needs this cut deeper than `max_depth` ({}): at the \
                     deepest it may go (plane_offset {:+.2} mm) it is {} wide",
                    mm(target.value),
                    mm(max_depth),
                    lo * 1e3,
                    mm(widest)
                ));
            }
            search(
                |x| groove(path, x, setup).width_max,
                target.value,
                (lo, widest),
                hi,
            )
        }
    };
    let achieved = measured(target.kind, &groove(path, offset, setup));
    Ok(Solved {
        kind: target.kind,
        target: target.value,
        plane_offset: offset,
        achieved,
        residual: achieved - target.value,
    })
}

/// Regula falsi for the offset whose groove is `want` wide (`width(offset)`, the largest
/// simulated width), between `lo` (width `w_lo >= want`) and `hi` (the surface: width
/// 0), with a bisection step whenever the
/// same end moved twice running (so the bracket at least halves every other step). The
/// largest width can jump (a cross-section's run of cut cells reaching a cell farther,
/// or another cross-section becoming the widest): when the bracket closes on such a
/// jump, or the steps run out, the bracket's end nearer the target is returned and the
/// residual says by how much.
fn search(
    mut width: impl FnMut(f64) -> f64,
    want: f64,
    (mut lo, w_lo): (f64, f64),
    mut hi: f64,
) -> f64 {
    // f(offset) = width - want: positive at lo, negative at hi.
    let (mut f_lo, mut f_hi) = (w_lo - want, -want);
    // The end that moved last (+1 lo, -1 hi), and whether the next step bisects.
    let (mut last, mut bisect) = (0i8, false);
    for _ in 0..MAX_STEPS {
        if f_lo.abs() <= WIDTH_TOLERANCE {
            return lo;
        }
        if (hi - lo).abs() <= OFFSET_RESOLUTION {
            break;
        }
        let x = if bisect {
            0.5 * (lo + hi)
        } else {
            (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        };
        let f = width(x) - want;
        if f.abs() <= WIDTH_TOLERANCE {
            return x;
        }
        let moved = if f > 0.0 {
            (lo, f_lo) = (x, f);
            1
        } else {
            (hi, f_hi) = (x, f);
            -1
        };
        bisect = !bisect && moved == last;
        last = moved;
    }
    if f_lo.abs() <= f_hi.abs() {
        lo
    } else {
        hi
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compile::adapt::{adapt_cut, AdaptError, AdaptedCut};
    use crate::eval::evaluate_source;
    use crate::library::builtin::builtin_model;

    fn adapt(src: &str) -> (Result<AdaptedCut, AdaptError>, crate::drawing::Settings) {
        let ev = evaluate_source("t.carve", &format!("units mm\n{src}\n"), None);
        assert!(!ev.has_errors(), "{:?}", ev.diagnostics);
        let d = ev.drawing.expect("evaluates");
        (
            adapt_cut(&d.cuts[0], 0, &d.settings, builtin_model()),
            d.settings,
        )
    }

    /// The solved plane reproduces the asked groove: a width within
    /// [`WIDTH_TOLERANCE`] on the simulated groove, a depth within [`DEPTH_TOLERANCE`]
    /// (the path no deeper than the groove by more than the swept ribbon strays from it).
    #[test]
    fn solved_offsets_give_the_asked_depth_or_width() {
        for cut in [
            "cut line from (10, 10) to (40, 10) with width=7",
            "cut arc center (40, 10) radius 22 from 180deg to 90deg cw with width=9, tool_tilt=4deg",
            "cut arc center (40, 10) radius 30 from 0deg to 60deg ccw with width=6",
            "cut line from (10, 40) to (60, 40) with depth=1.5",
            "cut arc center (40, 10) radius 22 from 180deg to 90deg cw with depth=2.2",
        ] {
            let (a, settings) = adapt(cut);
            let a = a.expect("adapts");
            let s = a.solved.expect("a target was asked");
            assert_eq!(s.plane_offset, a.plane_offset, "{cut}");
            let setup = Setup::new(&settings, super::super::DEFAULT_RESOLUTION).unwrap();
            let g = simulate(&[&a.path], &setup).grooves.remove(0);
            match s.kind {
                TargetKind::Width => {
                    // Within the tolerance, or at a jump of the width across the target.
                    let (deeper, shallower) = (
                        groove(&a.path, -10.0 * OFFSET_RESOLUTION, &setup).width_max,
                        groove(&a.path, 10.0 * OFFSET_RESOLUTION, &setup).width_max,
                    );
                    let jump = (deeper - s.target) * (shallower - s.target) < 0.0
                        && (deeper - shallower).abs() > WIDTH_TOLERANCE;
                    assert!(
                        (g.width_max - s.target).abs() <= WIDTH_TOLERANCE || jump,
                        "{cut}: {g:?} {deeper} {shallower}"
                    );
                    assert_eq!(g.width_max, s.achieved, "{cut}");
                }
                TargetKind::Depth => {
                    // The ribbon between sub-steps may lie that much above the path.
                    let stray = crate::simulate::sweep::DEVIATION_CELLS * setup.resolution;
                    assert!(a.depth <= s.target + stray, "{cut}: path {}", a.depth);
                    assert!((g.depth_max - s.target).abs() <= DEPTH_TOLERANCE, "{cut}: {g:?}");
                }
            }
            assert!((s.residual - (s.achieved - s.target)).abs() < 1e-15);
        }
    }

    /// On a width that jumps past the target (8.98 to 9.04 mm, as the largest width of
    /// an arc does), the search closes on the jump and returns its nearer side; on a
    /// smooth one it stops within the tolerance.
    #[test]
    fn the_width_search_closes_on_a_jump_and_returns_its_nearer_side() {
        let at = -58.8e-6;
        // Deeper (more negative) offsets cut wider: 9.5 mm at -3 mm, 0 at the surface.
        let jumpy = |x: f64| if x < at { 9.04e-3 } else { 8.98e-3 } - 1e-3 * (x - at);
        let (lo, hi) = (-3e-3, 0.0);
        let mut steps = 0;
        let x = search(
            |x| {
                steps += 1;
                jumpy(x)
            },
            9e-3,
            (lo, jumpy(lo)),
            hi,
        );
        assert!((x - at).abs() <= OFFSET_RESOLUTION, "{x}");
        assert!(
            (jumpy(x) - 8.98e-3).abs() < 1e-9,
            "the nearer side: {}",
            jumpy(x)
        );
        assert!(steps <= MAX_STEPS, "{steps}");
        let smooth = |x: f64| 9.5e-3 * (x - hi) / (lo - hi);
        let x = search(smooth, 9e-3, (lo, smooth(lo)), hi);
        assert!((smooth(x) - 9e-3).abs() <= WIDTH_TOLERANCE);
    }

    #[test]
    fn a_width_past_the_deepest_allowed_cut_says_what_is_reachable() {
        let (a, _) =
            adapt("limits max_depth=4mm\ncut line from (10, 10) to (40, 10) with width=16");
        match a {
            Err(AdaptError::Unreachable(m)) => {
                assert!(
                    m.contains("a groove 16.00 mm wide needs this cut deeper"),
                    "{m}"
                );
                assert!(m.contains("at the deepest it may go"), "{m}");
            }
            other => panic!(
                "expected an unreachable target, found {:?}",
                other.map(|a| a.solved)
            ),
        }
    }
}
