//! The preview's top view: the board plane to scale, in workpiece millimetres.

use super::bins::DepthBins;
use super::svg::{n, nice_step, points, thin, tick_label, ticks, xml};
use super::{CutView, Preview, Scene};
use crate::motion::SegmentKind;
use std::fmt::Write as _;

const LEFT: f64 = 58.0;
const TOP: f64 = 58.0;
const PLOT_W: f64 = 720.0;
const PLOT_H: f64 = 520.0;
const LEGEND_W: f64 = 230.0;
/// How a groove's simulated edge is drawn.
const GROOVE_EDGE: &str = "stroke=\"#8a5a20\" stroke-width=\"0.7\"";
/// Labels at most about this many cut numbers; denser drawings number every k-th cut.
const MAX_LABELS: usize = 120;

/// The top view's layout: pixels per millimetre and the plot's place.
pub(super) struct TopView {
    /// Pixels per millimetre.
    scale: f64,
    /// Shown extent (mm): x0, y0, x1, y1.
    extent: [f64; 4],
    plot_w: f64,
    plot_h: f64,
    /// Whole width of the picture (px).
    pub width: f64,
    /// Bottom of the top view, axis labels and scale bar included (px).
    pub height: f64,
}

impl TopView {
    /// Fits `sc`'s extent into the plot area.
    pub fn layout(sc: &Scene) -> TopView {
        let [x0, y0, x1, y1] = sc.extent;
        let scale = (PLOT_W / (x1 - x0)).min(PLOT_H / (y1 - y0));
        let plot_w = (x1 - x0) * scale;
        let plot_h = (y1 - y0) * scale;
        TopView {
            scale,
            extent: sc.extent,
            plot_w,
            plot_h,
            width: LEFT + plot_w.max(560.0) + 24.0 + LEGEND_W,
            height: TOP + plot_h + 64.0,
        }
    }

    /// SVG pixels per millimetre.
    pub fn px_per_mm(&self) -> f64 {
        self.scale
    }

    fn x(&self, x: f64) -> f64 {
        LEFT + (x - self.extent[0]) * self.scale
    }

    fn y(&self, y: f64) -> f64 {
        TOP + (self.extent[3] - y) * self.scale
    }

    fn px(&self, pts: &[(f64, f64)]) -> Vec<(f64, f64)> {
        pts.iter().map(|&(x, y)| (self.x(x), self.y(y))).collect()
    }

    /// Writes the top view into `out`.
    pub fn render(&self, out: &mut String, p: &Preview, sc: &Scene) {
        let _ = writeln!(
            out,
            "<defs><clipPath id=\"top-clip\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath></defs>",
            n(LEFT),
            n(TOP),
            n(self.plot_w),
            n(self.plot_h)
        );
        let _ = writeln!(
            out,
            "<text x=\"{}\" y=\"{}\" font-weight=\"bold\">top view (workpiece frame, to scale)</text>",
            n(LEFT),
            n(TOP - 8.0)
        );
        let _ = writeln!(
            out,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#fbfbfb\" stroke=\"#999\" stroke-width=\"0.8\"/>",
            n(LEFT),
            n(TOP),
            n(self.plot_w),
            n(self.plot_h)
        );
        self.axes(out);
        out.push_str("<g clip-path=\"url(#top-clip)\">\n");
        if let Some([w, h]) = sc.board {
            let _ = writeln!(
                out,
                "<rect class=\"board\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#f4e4c4\" stroke=\"#9a7440\" stroke-width=\"1.2\"/>",
                n(self.x(0.0)),
                n(self.y(h)),
                n(w * self.scale),
                n(h * self.scale)
            );
        }
        self.moves(out, sc);
        let bins = DepthBins::new(sc.max_depth);
        for c in &sc.cuts {
            self.cut(out, p, c, &bins);
        }
        self.labels(out, p, sc);
        out.push_str("</g>\n");
        self.scale_bar(out);
        self.legend(out, p, sc, &bins);
    }

    fn axes(&self, out: &mut String) {
        let [x0, y0, x1, y1] = self.extent;
        let step = nice_step((x1 - x0).max(y1 - y0), 8.0);
        let bottom = TOP + self.plot_h;
        for v in ticks(x0, x1, step) {
            let x = self.x(v);
            let _ = writeln!(
                out,
                "<line x1=\"{x}\" y1=\"{t}\" x2=\"{x}\" y2=\"{b}\" stroke=\"#eee\" stroke-width=\"0.6\"/><text x=\"{x}\" y=\"{l}\" text-anchor=\"middle\" fill=\"#555\">{}</text>",
                tick_label(v, step),
                x = n(x),
                t = n(TOP),
                b = n(bottom),
                l = n(bottom + 13.0)
            );
        }
        for v in ticks(y0, y1, step) {
            let y = self.y(v);
            let _ = writeln!(
                out,
                "<line x1=\"{l}\" y1=\"{y}\" x2=\"{r}\" y2=\"{y}\" stroke=\"#eee\" stroke-width=\"0.6\"/><text x=\"{tx}\" y=\"{ty}\" text-anchor=\"end\" fill=\"#555\">{}</text>",
                tick_label(v, step),
                y = n(y),
                l = n(LEFT),
                r = n(LEFT + self.plot_w),
                tx = n(LEFT - 5.0),
                ty = n(y + 4.0)
            );
        }
        let _ = writeln!(
            out,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" fill=\"#333\">x (mm)</text><text x=\"{}\" y=\"{}\" text-anchor=\"middle\" fill=\"#333\" transform=\"rotate(-90 {} {})\">y (mm)</text>",
            n(LEFT + self.plot_w / 2.0),
            n(bottom + 28.0),
            n(LEFT - 40.0),
            n(TOP + self.plot_h / 2.0),
            n(LEFT - 40.0),
            n(TOP + self.plot_h / 2.0)
        );
    }

    fn moves(&self, out: &mut String, sc: &Scene) {
        for m in &sc.moves {
            let (class, style) = match m.kind {
                SegmentKind::Travel => ("travel", "stroke=\"#666\" stroke-dasharray=\"5 3\""),
                _ => ("home", "stroke=\"#999\" stroke-dasharray=\"2 3\""),
            };
            let attr = |c: Option<usize>| c.map_or("none".to_string(), |c| c.to_string());
            let _ = writeln!(
                out,
                "<polyline class=\"{class}\" data-from=\"{}\" data-to=\"{}\" points=\"{}\" fill=\"none\" {style} stroke-width=\"0.8\"/>",
                attr(m.from),
                attr(m.to),
                points(&thin(&self.px(&m.points), 3.0))
            );
        }
    }

    fn cut(&self, out: &mut String, p: &Preview, c: &CutView, bins: &DepthBins) {
        let failing = p.problems.contains_key(&c.index);
        let _ = writeln!(
            out,
            "<g class=\"cut{}\" data-cut=\"{}\">",
            if failing { " failing" } else { "" },
            c.index
        );
        let drawn = thin(&self.px(&c.drawn), 0.8);
        if failing {
            let _ = writeln!(
                out,
                "<polyline points=\"{}\" fill=\"none\" stroke=\"#e00000\" stroke-opacity=\"0.45\" stroke-width=\"7\" stroke-linecap=\"round\"/>",
                points(&drawn)
            );
        }
        if !c.path.is_empty() {
            let air: Vec<(f64, f64)> = c.path.iter().map(|q| (q.x, q.y)).collect();
            let _ = writeln!(
                out,
                "<polyline class=\"air\" points=\"{}\" fill=\"none\" stroke=\"#b8b8b8\" stroke-width=\"0.6\"/>",
                points(&thin(&self.px(&air), 1.2))
            );
            for (bin, run) in bins.runs(c) {
                let _ = writeln!(
                    out,
                    "<polyline class=\"depth\" points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2.4\" stroke-linecap=\"round\"/>",
                    points(&thin(&self.px(&run), 0.6)),
                    bins.colour(bin)
                );
            }
        }
        for run in &c.edges {
            for (side, edge) in ["left", "right"].iter().zip(run) {
                let _ = writeln!(
                    out,
                    "<polyline class=\"groove-edge\" data-side=\"{side}\" points=\"{}\" fill=\"none\" {GROOVE_EDGE}/>",
                    points(&thin(&self.px(edge), 0.8))
                );
            }
        }
        let _ = writeln!(
            out,
            "<polyline class=\"drawn\" points=\"{}\" fill=\"none\" stroke=\"#222\" stroke-width=\"0.5\"/>",
            points(&drawn)
        );
        out.push_str("</g>\n");
    }

    fn labels(&self, out: &mut String, p: &Preview, sc: &Scene) {
        let every = label_every(sc.cuts.len());
        // Boxes of the labels placed so far (x, y of the baseline's left end, width), so
        // that cuts starting at one point get their numbers stacked, not overprinted.
        let mut placed: Vec<(f64, f64, f64)> = Vec::new();
        for c in &sc.cuts {
            let Some(&(x, y)) = c.drawn.first() else {
                continue;
            };
            let problem = p.problems.get(&c.index);
            let ood = p.out_of_distribution.contains(&c.index);
            if c.index % every != 0 && problem.is_none() && !ood {
                continue;
            }
            let (fill, text) = match problem {
                Some(why) => ("#c00000", format!("{}: {}", c.index, why.join(", "))),
                None if ood => ("#c06000", format!("{} (unlike the skills)", c.index)),
                None => ("#1a1a1a", c.index.to_string()),
            };
            let (sx, sy) = (self.x(x), self.y(y));
            let (lx, mut ly) = (sx + 2.5, sy - 3.0);
            let w = 5.2 * text.chars().count() as f64;
            for _ in 0..8 {
                let hit = placed
                    .iter()
                    .any(|&(px, py, pw)| lx < px + pw && px < lx + w && (ly - py).abs() < 9.5);
                if !hit {
                    break;
                }
                ly += 10.0;
            }
            placed.push((lx, ly, w));
            let _ = writeln!(
                out,
                "<circle cx=\"{}\" cy=\"{}\" r=\"1.6\" fill=\"{fill}\"/><text class=\"cut-number\" data-cut=\"{}\" x=\"{}\" y=\"{}\" font-size=\"9\" fill=\"{fill}\" stroke=\"white\" stroke-width=\"2.5\" paint-order=\"stroke\">{}</text>",
                n(sx),
                n(sy),
                c.index,
                n(lx),
                n(ly),
                xml(&text)
            );
        }
    }

    fn scale_bar(&self, out: &mut String) {
        let len = nice_step(self.plot_w / self.scale, 4.0);
        let (x, y) = (LEFT, TOP + self.plot_h + 44.0);
        let w = len * self.scale;
        let _ = writeln!(
            out,
            "<g class=\"scale-bar\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"4\" fill=\"#222\"/><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"4\" fill=\"white\" stroke=\"#222\" stroke-width=\"0.6\"/><text x=\"{}\" y=\"{}\">{} mm</text></g>",
            n(x),
            n(y),
            n(w / 2.0),
            n(x + w / 2.0),
            n(y),
            n(w / 2.0),
            n(x + w + 6.0),
            n(y + 5.0),
            tick_label(len, len)
        );
    }

    fn legend(&self, out: &mut String, p: &Preview, sc: &Scene, bins: &DepthBins) {
        let x = LEFT + self.plot_w.max(560.0) + 24.0;
        let mut y = TOP + 4.0;
        let _ = writeln!(
            out,
            "<text x=\"{}\" y=\"{}\" font-weight=\"bold\">depth below the surface (mm)</text>",
            n(x),
            n(y)
        );
        y += 8.0;
        for b in (0..bins.count).rev() {
            let _ = writeln!(
                out,
                "<rect x=\"{}\" y=\"{}\" width=\"18\" height=\"14\" fill=\"{}\"/><text x=\"{}\" y=\"{}\">{} to {}</text>",
                n(x),
                n(y),
                bins.colour(b),
                n(x + 24.0),
                n(y + 11.0),
                tick_label(b as f64 * bins.step, bins.step),
                tick_label((b + 1) as f64 * bins.step, bins.step)
            );
            y += 15.0;
        }
        let _ = writeln!(
            out,
            "<text x=\"{}\" y=\"{}\" fill=\"#555\">deepest {} mm</text>",
            n(x),
            n(y + 11.0),
            n(sc.max_depth)
        );
        y += 30.0;
        let mut entries: Vec<(&str, &str)> = vec![
            ("stroke=\"#222\" stroke-width=\"0.8\"", "drawn curve"),
            (
                "stroke=\"#b8b8b8\" stroke-width=\"0.8\"",
                "tool path in the air",
            ),
            (
                "stroke=\"#666\" stroke-dasharray=\"5 3\"",
                "travel between cuts",
            ),
            (
                "stroke=\"#999\" stroke-dasharray=\"2 3\"",
                "move from / to home",
            ),
            (
                "stroke=\"#e00000\" stroke-opacity=\"0.45\" stroke-width=\"7\"",
                "fails a check",
            ),
        ];
        if sc.cuts.iter().any(|c| !c.edges.is_empty()) {
            entries.insert(2, (GROOVE_EDGE, "groove edge (simulated)"));
        }
        for (style, label) in entries {
            let _ = writeln!(
                out,
                "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" {style}/><text x=\"{}\" y=\"{}\">{label}</text>",
                n(x),
                n(y),
                n(x + 26.0),
                n(y),
                n(x + 32.0),
                n(y + 4.0)
            );
            y += 17.0;
        }
        let every = label_every(sc.cuts.len());
        let numbering = if every == 1 {
            "numbers: cut index at its start".to_string()
        } else {
            format!("numbers: one cut in {every}, at its start")
        };
        let _ = writeln!(
            out,
            "<text x=\"{}\" y=\"{}\" fill=\"#555\">{}</text>",
            n(x),
            n(y + 4.0),
            xml(&numbering)
        );
        if p.trajectory.is_none() && !sc.cuts.is_empty() {
            let _ = writeln!(
                out,
                "<text x=\"{}\" y=\"{}\" fill=\"#c00000\">no travel: the motion was not built</text>",
                n(x),
                n(y + 22.0)
            );
        }
    }
}

/// Every how many cuts a number is written: 1, 2, 5, 10, 20, 50, … so that at most about
/// [`MAX_LABELS`] numbers are shown.
fn label_every(cuts: usize) -> usize {
    let mut every = 1;
    let mut k = 0;
    while cuts.div_ceil(every) > MAX_LABELS {
        every = [2, 5, 10][k % 3] * 10usize.pow((k / 3) as u32);
        k += 1;
    }
    every
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn label_density() {
        assert_eq!(label_every(24), 1);
        assert_eq!(label_every(120), 1);
        assert_eq!(label_every(121), 2);
        assert_eq!(label_every(1000), 10);
        assert_eq!(label_every(100_000), 1000);
    }
}
