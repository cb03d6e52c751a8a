//! What the compile found out about each drawn cut, in the terms a hover shows.
//!
//! [`CutFacts`] is one cut after adaptation (`compile::adapt`): the recognised or forced
//! skill with its posterior, the log-likelihood beside the skill's training range and
//! the out-of-distribution verdict of `compile::ood` (likelihood and length), the drawn
//! length, the deepest point, and the cut's resolved `tool_tilt` and `plane_offset` (solved
//! for the groove asked, for a cut with `depth=` or `width=`).
//! The spans say which `cut` statement drew it and through which pattern calls, so a
//! hover on either finds it.

use crate::compile::adapt::AdaptedCut;
use crate::compile::explain::is_out_of_distribution;
use crate::drawing::Drawing;
use crate::skills::SkillModel;
use crate::span::Span;

/// One adapted cut, summarised.
#[derive(Debug, Clone, PartialEq)]
pub struct CutFacts {
    /// Index of the cut in the drawing (0-based).
    pub index: usize,
    /// The `cut` statement that drew it.
    pub span: Span,
    /// The pattern call statements that led to it, outermost first.
    pub chain: Vec<Span>,
    /// The skill used.
    pub skill: String,
    /// True when the cut's `skill` override chose it.
    pub forced: bool,
    /// `p(skill | drawing)`, also when forced.
    pub posterior: f64,
    /// The recognised skill, when a `skill` override chose another one.
    pub recognised: Option<String>,
    /// `log p(drawing | skill)` of the used skill.
    pub log_likelihood: f64,
    /// The least and greatest log-likelihood of the skill's training cuts.
    pub typical: (f64, f64),
    /// True when the recognised skill scores the cut below its out-of-distribution
    /// threshold (the compile's warning `W0701`).
    pub out_of_distribution: bool,
    /// Drawn length (m).
    pub length: f64,
    /// Deepest point below the surface (m, positive = below).
    pub depth: f64,
    /// `tool_tilt` (rad).
    pub tilt: f64,
    /// `plane_offset` (m): as written, or as solved for the groove the cut asks for.
    pub plane_offset: f64,
    /// The groove the cut asks for (`depth=`, `width=`), if any.
    pub target: Option<crate::drawing::Target>,
}

/// Summarises adapted cuts of `drawing` scored by `model`.
pub fn cut_facts(drawing: &Drawing, adapted: &[AdaptedCut], model: &SkillModel) -> Vec<CutFacts> {
    adapted
        .iter()
        .filter_map(|a| {
            let cut = drawing.cuts.get(a.index)?;
            let k = a.component;
            let comp = model.library.components.get(k)?;
            let score = a.recognition.scores.get(k)?;
            let best = &model.library.components.get(a.recognition.best)?.name;
            let t = &comp.training_log_likelihood;
            Some(CutFacts {
                index: a.index,
                span: cut.span,
                chain: cut.call_chain.iter().map(|f| f.span).collect(),
                skill: comp.name.clone(),
                forced: a.forced,
                posterior: score.posterior,
                recognised: (a.forced && *best != comp.name).then(|| best.clone()),
                log_likelihood: score.log_likelihood,
                typical: (t.min, t.max),
                out_of_distribution: is_out_of_distribution(model, a),
                length: a.length,
                depth: a.depth,
                tilt: cut.overrides.tool_tilt,
                plane_offset: a.plane_offset,
                target: cut.overrides.target,
            })
        })
        .collect()
}
