//! Recognition: which skill explains a drawn cut best, with the whole posterior.
//!
//! `log p(k | O) = log pi_k + log p(O | k) - logsumexp_j(log pi_j + log p(O | j))`, with
//! `log p(O | k)` the exact joint marginal of the observed local x and y at the phases
//! embedded into component `k`'s cutting segment (see [`super`]). The study's per-step
//! product form is available as [`Likelihood::PerStep`] for comparison; it treats the
//! steps as independent given the prior and over-counts the evidence
//! (`docs/skills/promp.md`).

use super::{pack, Purpose, SkillModel};
use crate::promp::condition::ConditionError;
use nalgebra::Vector2;

/// Which form of `log p(O | k)` to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Likelihood {
    /// The exact joint marginal (default).
    #[default]
    Exact,
    /// The study's product of per-step marginals.
    PerStep,
}

/// The score of one component for one drawn cut.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ComponentScore {
    /// `log p(O | k)`.
    pub log_likelihood: f64,
    /// `log p(k | O)`.
    pub log_posterior: f64,
    /// `p(k | O)`.
    pub posterior: f64,
}

/// The result of recognising one drawn cut.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Recognition {
    /// One score per library component, in library order.
    pub scores: Vec<ComponentScore>,
    /// The component with the largest posterior.
    pub best: usize,
}

impl Recognition {
    /// The winner's score.
    pub fn best_score(&self) -> &ComponentScore {
        &self.scores[self.best]
    }
}

impl SkillModel {
    /// Recognises the skill of a cut given its observed local points (equally spaced in
    /// arc length, first at the cut's start).
    pub fn recognize(
        &self,
        local: &[Vector2<f64>],
        form: Likelihood,
    ) -> Result<Recognition, ConditionError> {
        let values = pack(local);
        let mut joint = Vec::with_capacity(self.components.len());
        let mut lls = Vec::with_capacity(self.components.len());
        for (k, c) in self.library.components.iter().enumerate() {
            let pre = self.precomputed(k, local.len(), Purpose::Recognition)?;
            let ll = match form {
                Likelihood::Exact => pre.log_likelihood(&values)?,
                Likelihood::PerStep => pre.log_likelihood_per_step(&values)?,
            };
            lls.push(ll);
            joint.push(c.weight.ln() + ll);
        }
        let max = joint.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let log_norm = max + joint.iter().map(|j| (j - max).exp()).sum::<f64>().ln();
        let scores: Vec<ComponentScore> = joint
            .iter()
            .zip(&lls)
            .map(|(j, &ll)| ComponentScore {
                log_likelihood: ll,
                log_posterior: j - log_norm,
                posterior: (j - log_norm).exp(),
            })
            .collect();
        let best = scores
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.log_posterior.total_cmp(&b.1.log_posterior))
            .map(|(k, _)| k)
            .expect("validated libraries have components");
        Ok(Recognition { scores, best })
    }
}
