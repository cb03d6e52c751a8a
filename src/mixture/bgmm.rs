//! The variational EM of scikit-learn's `BayesianGaussianMixture` (full covariance):
//! the M step (`_estimate_weights`, `_estimate_means`, `_estimate_wishart_full`), the
//! E step (`_estimate_log_prob` with its digamma terms, `_estimate_log_weights` with the
//! stick-breaking expectation), the lower bound (`_compute_lower_bound`) and the fit loop
//! of `BaseMixture.fit_predict` (stop when the lower bound changes by less than `tol`).
//!
//! Every formula keeps sklearn's order of operations where that is cheap, so that a fit
//! started from the same responsibilities agrees with sklearn to rounding.

use nalgebra::{DMatrix, DVector};

use super::gaussian::{
    estimate_gaussian_parameters, log_det_cholesky, log_gaussian_prob, logsumexp_rows,
    precision_cholesky,
};
use super::params::{Priors, WeightConcentrationPriorType};
use super::special::{betaln, digamma, gammaln};
use super::MixtureError;

/// The variational posterior over the mixing weights (sklearn's `weight_concentration_`).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum WeightConcentration {
    /// Beta posteriors of the stick-breaking fractions: `(alpha_k, beta_k)`, sklearn's
    /// tuple `weight_concentration_ = (1 + nk, gamma_0 + sum_{j>k} nk_j)`.
    DirichletProcess {
        /// First Beta parameter per component.
        alpha: Vec<f64>,
        /// Second Beta parameter per component.
        beta: Vec<f64>,
    },
    /// Dirichlet posterior `gamma_0 + nk`.
    DirichletDistribution(Vec<f64>),
}

/// The variational parameters one EM iteration updates (sklearn's `_get_parameters`).
#[derive(Clone, Debug)]
pub(crate) struct State {
    pub weight_concentration: WeightConcentration,
    pub mean_precision: Vec<f64>,
    pub means: Vec<DVector<f64>>,
    pub degrees_of_freedom: Vec<f64>,
    pub covariances: Vec<DMatrix<f64>>,
    pub precisions_cholesky: Vec<DMatrix<f64>>,
}

/// The M step from responsibilities `resp` (sklearn's `_initialize` / `_m_step`).
pub(crate) fn m_step(
    x: &DMatrix<f64>,
    resp: &DMatrix<f64>,
    priors: &Priors,
    prior_type: WeightConcentrationPriorType,
    reg_covar: f64,
) -> Result<State, MixtureError> {
    let suff = estimate_gaussian_parameters(x, resp, reg_covar);
    let k = suff.nk.len();
    let nk = &suff.nk;

    // _estimate_weights
    let gamma0 = priors.weight_concentration_prior;
    let weight_concentration = match prior_type {
        WeightConcentrationPriorType::DirichletProcess => {
            let alpha = nk.iter().map(|v| 1.0 + v).collect();
            // beta_k = gamma_0 + sum_{j>k} nk_j, summed from the last component down, as
            // `np.hstack((np.cumsum(nk[::-1])[-2::-1], 0))` does.
            let mut beta = vec![0.0; k];
            let mut tail = 0.0;
            for j in (0..k).rev() {
                beta[j] = gamma0 + tail;
                tail += nk[j];
            }
            WeightConcentration::DirichletProcess { alpha, beta }
        }
        WeightConcentrationPriorType::DirichletDistribution => {
            WeightConcentration::DirichletDistribution(nk.iter().map(|v| gamma0 + v).collect())
        }
    };

    // _estimate_means
    let beta0 = priors.mean_precision_prior;
    let mean_precision: Vec<f64> = nk.iter().map(|v| beta0 + v).collect();
    let means: Vec<DVector<f64>> = (0..k)
        .map(|j| (&priors.mean_prior * beta0 + &suff.xk[j] * nk[j]) / mean_precision[j])
        .collect();

    // _estimate_wishart_full
    let degrees_of_freedom: Vec<f64> = nk
        .iter()
        .map(|v| priors.degrees_of_freedom_prior + v)
        .collect();
    let mut covariances = Vec::with_capacity(k);
    let mut precisions_cholesky = Vec::with_capacity(k);
    for j in 0..k {
        let diff = &suff.xk[j] - &priors.mean_prior;
        let shrink = nk[j] * beta0 / mean_precision[j];
        let mut cov = &priors.covariance_prior + &suff.sk[j] * nk[j];
        for (c, mut col) in cov.column_iter_mut().enumerate() {
            let dc = diff[c];
            for (v, dr) in col.iter_mut().zip(diff.iter()) {
                *v += shrink * (dr * dc);
            }
        }
        cov /= degrees_of_freedom[j];
        precisions_cholesky.push(precision_cholesky(&cov, j)?);
        covariances.push(cov);
    }
    Ok(State {
        weight_concentration,
        mean_precision,
        means,
        degrees_of_freedom,
        covariances,
        precisions_cholesky,
    })
}

/// `E[ln pi_k]` (sklearn's `_estimate_log_weights`).
pub(crate) fn log_weights(wc: &WeightConcentration) -> Vec<f64> {
    match wc {
        WeightConcentration::DirichletProcess { alpha, beta } => {
            let mut out = Vec::with_capacity(alpha.len());
            let mut acc = 0.0;
            for (a, b) in alpha.iter().zip(beta) {
                let dsum = digamma(a + b);
                out.push(digamma(*a) - dsum + acc);
                acc += digamma(*b) - dsum;
            }
            out
        }
        WeightConcentration::DirichletDistribution(c) => {
            let total = digamma(c.iter().sum());
            c.iter().map(|v| digamma(*v) - total).collect()
        }
    }
}

/// `E[ln p(x_n | k)]` under the variational posterior (sklearn's `_estimate_log_prob`).
pub(crate) fn log_prob(x: &DMatrix<f64>, s: &State) -> DMatrix<f64> {
    let d = x.ncols() as f64;
    let mut lp = log_gaussian_prob(x, &s.means, &s.precisions_cholesky);
    for (j, mut col) in lp.column_iter_mut().enumerate() {
        let dof = s.degrees_of_freedom[j];
        let log_lambda = d * std::f64::consts::LN_2
            + (0..x.ncols())
                .map(|i| digamma(0.5 * (dof - i as f64)))
                .sum::<f64>();
        let half_d_log_dof = 0.5 * d * dof.ln();
        let extra = 0.5 * (log_lambda - d / s.mean_precision[j]);
        for v in col.iter_mut() {
            *v = (*v - half_d_log_dof) + extra;
        }
    }
    lp
}

/// Weighted log probabilities `ln pi_k + ln p(x_n | k)` (`_estimate_weighted_log_prob`).
pub(crate) fn weighted_log_prob(x: &DMatrix<f64>, s: &State) -> DMatrix<f64> {
    let mut lp = log_prob(x, s);
    let lw = log_weights(&s.weight_concentration);
    for (j, mut col) in lp.column_iter_mut().enumerate() {
        col.add_scalar_mut(lw[j]);
    }
    lp
}

/// The E step: per-sample log normalisers and log responsibilities.
pub(crate) fn e_step(x: &DMatrix<f64>, s: &State) -> (DVector<f64>, DMatrix<f64>) {
    let mut wlp = weighted_log_prob(x, s);
    let norm = logsumexp_rows(&wlp);
    for (r, mut row) in wlp.row_iter_mut().enumerate() {
        row.add_scalar_mut(-norm[r]);
    }
    (norm, wlp)
}

/// sklearn's `_compute_lower_bound` (full covariance): the evidence lower bound up to a
/// constant, from the E-step log responsibilities and the M-step parameters.
pub(crate) fn lower_bound(log_resp: &DMatrix<f64>, s: &State) -> f64 {
    let d = s.means.first().map_or(0, |m| m.len());
    let df = d as f64;
    let mut log_wishart = 0.0;
    for (j, p) in s.precisions_cholesky.iter().enumerate() {
        let dof = s.degrees_of_freedom[j];
        let log_det = log_det_cholesky(p) - 0.5 * df * dof.ln();
        let gl: f64 = (0..d).map(|i| gammaln(0.5 * (dof - i as f64))).sum();
        log_wishart += -(dof * log_det + dof * df * 0.5 * std::f64::consts::LN_2 + gl);
    }
    let log_norm_weight = match &s.weight_concentration {
        WeightConcentration::DirichletProcess { alpha, beta } => -alpha
            .iter()
            .zip(beta)
            .map(|(a, b)| betaln(*a, *b))
            .sum::<f64>(),
        WeightConcentration::DirichletDistribution(c) => {
            gammaln(c.iter().sum()) - c.iter().map(|v| gammaln(*v)).sum::<f64>()
        }
    };
    let entropy: f64 = log_resp.iter().map(|lr| lr.exp() * lr).sum();
    let log_mean_precision: f64 = s.mean_precision.iter().map(|v| v.ln()).sum();
    -entropy - log_wishart - log_norm_weight - 0.5 * df * log_mean_precision
}

/// sklearn's `weights_` from the weight posterior (`_set_parameters`).
pub(crate) fn weights(wc: &WeightConcentration) -> Vec<f64> {
    let mut w: Vec<f64> = match wc {
        WeightConcentration::DirichletProcess { alpha, beta } => {
            let mut out = Vec::with_capacity(alpha.len());
            let mut stick = 1.0;
            for (a, b) in alpha.iter().zip(beta) {
                let sum = a + b;
                out.push(a / sum * stick);
                stick *= b / sum;
            }
            out
        }
        WeightConcentration::DirichletDistribution(c) => c.clone(),
    };
    let total: f64 = w.iter().sum();
    for v in &mut w {
        *v /= total;
    }
    w
}
