//! `carvec preview`: an SVG picture of what a program will carve, for the maker.
//!
//! A top view to scale in the workpiece frame (board outline, the drawn curves, the
//! adapted cutting paths coloured by depth, travel dashed, cut numbers, axes in mm, a
//! scale bar and a depth legend) and below it a side view: depth and tool angle along
//! every cut over the cut's normalised time. When the preview is given the cuts' simulated
//! grooves ([`crate::simulate`]), the top view outlines each groove where it meets the
//! wood (the ends of its cross-sections). Cuts that fail a check (or could not be
//! adapted) are outlined and labelled in red, so that a program which does not compile
//! can still be looked at. The SVG is written by hand (as `skills plot` is): the picture
//! is a few element kinds, and fixed-precision numbers make the bytes deterministic;
//! the `svg` crate would only wrap the same strings.

mod bins;
mod side;
pub mod svg;
mod top;

use crate::compile::adapt::{workpiece_frame, AdaptedCut};
use crate::drawing::Drawing;
use crate::geom::sample;
use crate::motion::{SegmentKind, Trajectory};
use crate::skills::SkillModel;
use nalgebra::{Point3, Vector3};
use std::collections::BTreeMap;

/// Everything the picture shows.
pub struct Preview<'a> {
    /// Title line (the program's name).
    pub title: String,
    /// The drawing.
    pub drawing: &'a Drawing,
    /// The skill model (for skill names).
    pub model: &'a SkillModel,
    /// The cuts that adapted, in program order.
    pub cuts: &'a [AdaptedCut],
    /// The simulated groove of each of `cuts` (same order), or none: then no outlines.
    pub grooves: &'a [crate::simulate::Groove],
    /// The joined trajectory, when motion could build it (travel comes from it).
    pub trajectory: Option<&'a Trajectory>,
    /// What fails at each cut (check names, "not adapted"): these cuts are marked red.
    pub problems: BTreeMap<usize, Vec<String>>,
    /// Cuts flagged out of distribution (labelled in orange).
    pub out_of_distribution: Vec<usize>,
    /// A line under the title, such as why travel is missing.
    pub note: Option<String>,
}

/// One sample of a cut's path in the workpiece frame.
#[derive(Debug, Clone, Copy)]
struct PathPoint {
    /// Position in the board plane (mm).
    x: f64,
    y: f64,
    /// Depth below the surface (mm, positive = in the wood).
    depth: f64,
    /// Angle between the shaft and the surface (deg, positive = handle up).
    angle: f64,
    /// Time along the cut's path, 0 to 1.
    s: f64,
}

/// One cut as drawn and as adapted, in workpiece millimetres.
struct CutView {
    index: usize,
    component: Option<usize>,
    drawn: Vec<(f64, f64)>,
    path: Vec<PathPoint>,
    /// The simulated groove's outline (mm): runs of its left and right edges.
    edges: Vec<[Vec<(f64, f64)>; 2]>,
}

/// A travel or home move projected on the board plane (mm).
struct MoveView {
    kind: SegmentKind,
    from: Option<usize>,
    to: Option<usize>,
    points: Vec<(f64, f64)>,
}

/// The cuts and moves of a preview in workpiece millimetres, with the extent to show.
struct Scene {
    cuts: Vec<CutView>,
    moves: Vec<MoveView>,
    /// Board outline (mm), when the header gives a size.
    board: Option<[f64; 2]>,
    /// Shown extent: x0, y0, x1, y1 (mm).
    extent: [f64; 4],
    /// Deepest point of any cut (mm).
    max_depth: f64,
}

fn scene(p: &Preview) -> Scene {
    let to_wp = workpiece_frame(&p.drawing.settings).inverse();
    let local = |v: &Vector3<f64>| to_wp * Point3::from(*v);
    let mut cuts: Vec<CutView> = p
        .drawing
        .cuts
        .iter()
        .enumerate()
        .map(|(index, c)| {
            let m = ((c.curve.length() / 0.5e-3).ceil() as usize).clamp(2, 400);
            let drawn = sample(&c.curve, m, 0.0)
                .map(|o| o.points.iter().map(|q| (q.x * 1e3, q.y * 1e3)).collect())
                .unwrap_or_default();
            CutView {
                index,
                component: None,
                drawn,
                path: Vec::new(),
                edges: Vec::new(),
            }
        })
        .collect();
    for (a, g) in p.cuts.iter().zip(p.grooves) {
        let mm = |q: &[f64; 2]| (q[0] * 1e3, q[1] * 1e3);
        cuts[a.index].edges = g
            .edges
            .iter()
            .map(|run| [0, 1].map(|s| run.iter().map(|e| mm(&e[s])).collect()))
            .collect();
    }
    for a in p.cuts {
        let total = a.path.duration().max(1e-12);
        let view = &mut cuts[a.index];
        view.component = Some(a.component);
        view.path = a
            .path
            .times
            .iter()
            .zip(&a.path.poses)
            .map(|(t, pose)| {
                let q = local(&pose.position);
                let shaft = (to_wp.rotation * pose.orientation) * Vector3::z();
                PathPoint {
                    x: q.x * 1e3,
                    y: q.y * 1e3,
                    depth: -q.z * 1e3,
                    angle: (-shaft.z).clamp(-1.0, 1.0).asin().to_degrees(),
                    s: t / total,
                }
            })
            .collect();
    }
    let mut moves: Vec<MoveView> = Vec::new();
    if let Some(traj) = p.trajectory {
        let segs = &traj.segments;
        let cut_of = |j: Option<usize>| j.and_then(|j| segs.get(j)).and_then(|s| s.cut);
        let mut i = 0;
        while i < segs.len() {
            let kind = segs[i].kind;
            if !matches!(kind, SegmentKind::Travel | SegmentKind::Home) {
                i += 1;
                continue;
            }
            // A move is a run of spans of one kind (lift, move over, descend).
            let mut j = i;
            while j + 1 < segs.len() && segs[j + 1].kind == kind {
                j += 1;
            }
            let a = traj.samples.partition_point(|s| s.t < segs[i].start - 1e-9);
            let b = traj.samples.partition_point(|s| s.t <= segs[j].end + 1e-9);
            moves.push(MoveView {
                kind,
                from: cut_of(i.checked_sub(1)),
                to: cut_of(Some(j + 1)),
                points: traj.samples[a..b]
                    .iter()
                    .map(|s| {
                        let q = local(&s.pose.position);
                        (q.x * 1e3, q.y * 1e3)
                    })
                    .collect(),
            });
            i = j + 1;
        }
    }
    let board = p
        .drawing
        .settings
        .workpiece
        .size
        .map(|s| [s[0] * 1e3, s[1] * 1e3]);
    let mut ext = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    let mut grow = |x: f64, y: f64| {
        ext = [ext[0].min(x), ext[1].min(y), ext[2].max(x), ext[3].max(y)];
    };
    if let Some([w, h]) = board {
        grow(0.0, 0.0);
        grow(w, h);
    }
    for c in &cuts {
        c.drawn.iter().for_each(|&(x, y)| grow(x, y));
        c.path.iter().for_each(|q| grow(q.x, q.y));
    }
    // Travel between cuts widens the view; the moves from and to home may start far off
    // the board and are clipped to the view instead.
    for m in moves.iter().filter(|m| m.kind == SegmentKind::Travel) {
        m.points.iter().for_each(|&(x, y)| grow(x, y));
    }
    if !ext[0].is_finite() {
        ext = [0.0, 0.0, 100.0, 100.0];
    }
    let pad = 0.04 * (ext[2] - ext[0]).max(ext[3] - ext[1]).max(10.0);
    let extent = [ext[0] - pad, ext[1] - pad, ext[2] + pad, ext[3] + pad];
    let max_depth = cuts
        .iter()
        .flat_map(|c| c.path.iter().map(|q| q.depth))
        .fold(0.0, f64::max);
    Scene {
        cuts,
        moves,
        board,
        extent,
        max_depth,
    }
}

/// Millimetres per SVG pixel in the top view of `p`: the finest detail it can show (the
/// CLI simulates the grooves' outlines at a quarter of it).
pub fn top_mm_per_px(p: &Preview) -> f64 {
    1.0 / top::TopView::layout(&scene(p)).px_per_mm()
}

/// Renders the preview as a standalone SVG document.
pub fn render_svg(p: &Preview) -> String {
    let sc = scene(p);
    let mut out = String::new();
    let top = top::TopView::layout(&sc);
    let side_y = top.height + 20.0;
    let width = top.width;
    let height = side_y + side::HEIGHT;
    out.push_str(&format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" \
         font-family=\"sans-serif\" font-size=\"11\">\n",
        w = svg::n(width),
        h = svg::n(height)
    ));
    out.push_str("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
    out.push_str(&format!(
        "<text x=\"16\" y=\"22\" font-size=\"15\" font-weight=\"bold\">{}</text>\n",
        svg::xml(&p.title)
    ));
    if let Some(note) = &p.note {
        out.push_str(&format!(
            "<text x=\"16\" y=\"38\" fill=\"#c00000\">{}</text>\n",
            svg::xml(note)
        ));
    }
    top.render(&mut out, p, &sc);
    side::render(&mut out, p, &sc, side_y, width);
    out.push_str("</svg>\n");
    out
}
