//! The depth classes of the top view: a cut's path in the wood is split into runs of
//! one class each, drawn in the class's colour, with the classes in the legend.

use super::svg::{nice_step, ramp};
use super::CutView;

/// The depth classes of the colour legend.
pub(super) struct DepthBins {
    /// Width of a class (mm).
    pub step: f64,
    /// Number of classes.
    pub count: usize,
}

impl DepthBins {
    pub(super) fn new(max_depth: f64) -> DepthBins {
        let step = nice_step(max_depth.max(0.5), 6.0);
        let count = ((max_depth / step).ceil() as usize).max(1);
        DepthBins { step, count }
    }

    pub(super) fn colour(&self, bin: usize) -> String {
        ramp((bin as f64 + 0.5) / self.count as f64)
    }

    fn bin(&self, depth: f64) -> Option<usize> {
        (depth > 0.0).then(|| ((depth / self.step).floor() as usize).min(self.count - 1))
    }

    /// The runs of a cut's path that are in the wood, each with its depth class; a run
    /// shares its first point with the end of the one before, so the pieces join.
    pub(super) fn runs(&self, c: &CutView) -> Vec<(usize, Vec<(f64, f64)>)> {
        let mut out: Vec<(usize, Vec<(f64, f64)>)> = Vec::new();
        let mut prev: Option<(f64, f64)> = None;
        let mut open = false;
        for q in &c.path {
            let pt = (q.x, q.y);
            match self.bin(q.depth) {
                Some(b) => {
                    match out.last_mut() {
                        Some((lb, run)) if open && *lb == b => run.push(pt),
                        _ => {
                            let mut run = Vec::new();
                            if let Some(pp) = prev.filter(|_| open) {
                                run.push(pp);
                            }
                            run.push(pt);
                            out.push((b, run));
                        }
                    }
                    open = true;
                }
                None => open = false,
            }
            prev = Some(pt);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preview::PathPoint;

    #[test]
    fn runs_split_by_class_and_join() {
        let bins = DepthBins::new(3.0);
        assert_eq!((bins.step, bins.count), (0.5, 6));
        let path: Vec<PathPoint> = [-1.0, 0.2, 0.3, 0.7, -0.5, 0.1]
            .iter()
            .enumerate()
            .map(|(i, &depth)| PathPoint {
                x: i as f64,
                y: 0.0,
                depth,
                angle: 20.0,
                s: i as f64 / 5.0,
            })
            .collect();
        let c = CutView {
            index: 0,
            component: Some(0),
            drawn: Vec::new(),
            path,
            edges: Vec::new(),
        };
        let runs: Vec<(usize, Vec<f64>)> = bins
            .runs(&c)
            .into_iter()
            .map(|(b, r)| (b, r.iter().map(|p| p.0).collect()))
            .collect();
        assert_eq!(
            runs,
            vec![(0, vec![1.0, 2.0]), (1, vec![2.0, 3.0]), (0, vec![5.0])]
        );
    }
}
