//! The preview's side view: depth and tool angle along every cut, over the cut's
//! normalised time (0 = start of the approach, 1 = end of the retract), one line per cut
//! coloured by skill (cuts of the same shape share one line); cuts that fail a check
//! are drawn red on top.

use super::svg::{n, nice_step, points, thin, tick_label, ticks, xml, SKILL_COLOURS};
use super::{PathPoint, Preview, Scene};
use std::collections::HashSet;
use std::fmt::Write as _;

/// Height of the side view (px), legend included.
pub(super) const HEIGHT: f64 = 290.0;
const LEFT: f64 = 58.0;
const GAP: f64 = 70.0;
const PANEL_H: f64 = 190.0;
const TITLE_H: f64 = 26.0;

/// One panel: what it plots and its value range.
struct Panel {
    title: &'static str,
    value: fn(&PathPoint) -> f64,
    /// Values grow downward (depth) instead of upward.
    down: bool,
    lo: f64,
    hi: f64,
}

/// Writes the side view at `y0`, `width` wide.
pub(super) fn render(out: &mut String, p: &Preview, sc: &Scene, y0: f64, width: f64) {
    let panel_w = (width - LEFT - GAP - 20.0) / 2.0;
    let max_depth = sc.max_depth.max(0.5);
    let depth = Panel {
        title: "depth below the surface (mm) over the cut's time",
        value: |q| q.depth,
        down: true,
        // The approach and retract rise far above the wood; show the wood and a little air.
        lo: -(0.5 * max_depth).max(2.0),
        hi: (1.1 * max_depth).max(1.08 * p.drawing.settings.limits.max_depth * 1e3),
    };
    let (amin, amax) = sc
        .cuts
        .iter()
        .flat_map(|c| c.path.iter().filter(|q| q.depth > 0.0).map(|q| q.angle))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    let (amin, amax) = if amin.is_finite() {
        (amin, amax)
    } else {
        (0.0, 90.0)
    };
    let pad = ((amax - amin) * 0.15).max(2.0);
    let angle = Panel {
        title: "tool angle from the surface (deg) in the wood",
        value: |q| q.angle,
        down: false,
        lo: amin - pad,
        hi: amax + pad,
    };
    for (i, panel) in [depth, angle].iter().enumerate() {
        let x0 = LEFT + i as f64 * (panel_w + GAP);
        draw_panel(out, p, sc, panel, x0, y0 + TITLE_H, panel_w, i);
    }
    legend(out, p, sc, y0 + TITLE_H + PANEL_H + 40.0);
}

#[allow(clippy::too_many_arguments)]
fn draw_panel(
    out: &mut String,
    p: &Preview,
    sc: &Scene,
    panel: &Panel,
    x0: f64,
    y0: f64,
    w: f64,
    id: usize,
) {
    let map_y = |v: f64| {
        let f = (v - panel.lo) / (panel.hi - panel.lo);
        if panel.down {
            y0 + f * PANEL_H
        } else {
            y0 + PANEL_H - f * PANEL_H
        }
    };
    let map_x = |s: f64| x0 + s * w;
    let _ = writeln!(
        out,
        "<text x=\"{}\" y=\"{}\" font-weight=\"bold\">{}</text>",
        n(x0),
        n(y0 - 8.0),
        xml(panel.title)
    );
    let _ = writeln!(
        out,
        "<defs><clipPath id=\"side-clip-{id}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath></defs><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#fbfbfb\" stroke=\"#999\" stroke-width=\"0.8\"/>",
        n(x0),
        n(y0),
        n(w),
        n(PANEL_H),
        n(x0),
        n(y0),
        n(w),
        n(PANEL_H)
    );
    let step = nice_step(panel.hi - panel.lo, 8.0);
    for v in ticks(panel.lo, panel.hi, step) {
        let y = map_y(v);
        let _ = writeln!(
            out,
            "<line x1=\"{}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"#eee\" stroke-width=\"0.6\"/><text x=\"{}\" y=\"{}\" text-anchor=\"end\" fill=\"#555\">{}</text>",
            n(x0),
            n(x0 + w),
            n(x0 - 5.0),
            n(y + 4.0),
            tick_label(v, step),
            y = n(y)
        );
    }
    for s in ticks(0.0, 1.0, 0.25) {
        let x = map_x(s);
        let _ = writeln!(
            out,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" fill=\"#555\">{}</text>",
            n(x),
            n(y0 + PANEL_H + 13.0),
            tick_label(s, 0.25)
        );
    }
    let _ = writeln!(
        out,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" fill=\"#333\">time along the cut (0 = approach starts, 1 = retract ends)</text>",
        n(x0 + w / 2.0),
        n(y0 + PANEL_H + 28.0)
    );
    if panel.down {
        let y = map_y(0.0);
        let _ = writeln!(
            out,
            "<line x1=\"{}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"#9a7440\" stroke-width=\"1\" stroke-dasharray=\"4 2\"/><text x=\"{}\" y=\"{}\" fill=\"#9a7440\">surface</text>",
            n(x0),
            n(x0 + w),
            n(x0 + 4.0),
            n(y - 4.0),
            y = n(y)
        );
        let limit = p.drawing.settings.limits.max_depth * 1e3;
        let y = map_y(limit);
        let _ = writeln!(
            out,
            "<line class=\"depth-limit\" x1=\"{}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"#c00000\" stroke-width=\"0.8\" stroke-dasharray=\"6 3\"/><text x=\"{}\" y=\"{}\" text-anchor=\"end\" fill=\"#c00000\">depth limit {} mm (limits max_depth)</text>",
            n(x0),
            n(x0 + w),
            n(x0 + w - 4.0),
            n(y - 4.0),
            n(limit),
            y = n(y)
        );
    }
    let _ = writeln!(out, "<g clip-path=\"url(#side-clip-{id})\">");
    let line = |c: &super::CutView| -> Vec<(f64, f64)> {
        let pts: Vec<(f64, f64)> = c
            .path
            .iter()
            .filter(|q| panel.down || q.depth > 0.0)
            .map(|q| (map_x(q.s), map_y((panel.value)(q))))
            .collect();
        thin(&pts, 1.5)
    };
    // Cuts of one shape draw the same line: each line is written once.
    let mut seen: HashSet<String> = HashSet::new();
    for c in sc
        .cuts
        .iter()
        .filter(|c| !p.problems.contains_key(&c.index))
    {
        let colour = c
            .component
            .map_or("#444", |k| SKILL_COLOURS[k % SKILL_COLOURS.len()]);
        let pts = points(&line(c));
        if !seen.insert(format!("{colour}{pts}")) {
            continue;
        }
        let _ = writeln!(
            out,
            "<polyline class=\"side\" data-cut=\"{}\" points=\"{pts}\" fill=\"none\" stroke=\"{colour}\" stroke-opacity=\"0.7\" stroke-width=\"0.9\"/>",
            c.index,
        );
    }
    for c in sc.cuts.iter().filter(|c| p.problems.contains_key(&c.index)) {
        let _ = writeln!(
            out,
            "<polyline class=\"side failing\" data-cut=\"{}\" points=\"{}\" fill=\"none\" stroke=\"#e00000\" stroke-width=\"1.6\"/>",
            c.index,
            points(&line(c))
        );
    }
    out.push_str("</g>\n");
}

fn legend(out: &mut String, p: &Preview, sc: &Scene, y: f64) {
    let mut x = LEFT;
    let mut used: Vec<usize> = sc.cuts.iter().filter_map(|c| c.component).collect();
    used.sort_unstable();
    used.dedup();
    for k in used {
        let name = &p.model.library.components[k].name;
        let colour = SKILL_COLOURS[k % SKILL_COLOURS.len()];
        let _ = writeln!(
            out,
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{colour}\" stroke-width=\"2\"/><text x=\"{}\" y=\"{}\">{}</text>",
            n(x),
            n(y),
            n(x + 22.0),
            n(y),
            n(x + 27.0),
            n(y + 4.0),
            xml(name)
        );
        x += 40.0 + 7.0 * name.len() as f64;
    }
    if !p.problems.is_empty() {
        let _ = writeln!(
            out,
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#e00000\" stroke-width=\"2\"/><text x=\"{}\" y=\"{}\">fails a check</text>",
            n(x),
            n(y),
            n(x + 22.0),
            n(y),
            n(x + 27.0),
            n(y + 4.0)
        );
    }
}
