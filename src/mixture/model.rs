//! The fitted mixture ([`BayesianGaussianMixture`]): fitting (the loop of sklearn's
//! `BaseMixture.fit_predict`, with its initialisations) and prediction (`predict`,
//! `predict_proba`, `score_samples`).

use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::bgmm::{e_step, lower_bound, m_step, weighted_log_prob, weights, State};
use super::gaussian::logsumexp_rows;
use super::kmeans::{kmeans, kmeans_plusplus_indices};
use super::params::{BgmmParams, InitParams, Priors};
use super::{check_data, MixtureError, WeightConcentration};

/// A fitted variational Bayesian Gaussian mixture with full covariances.
///
/// Field names are scikit-learn's attribute names without the trailing underscore:
/// `weights` is `weights_`, `lower_bound` is `lower_bound_`, and so on. `weights`,
/// `means` and `covariances` are the posterior point estimates a skill library stores.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BayesianGaussianMixture {
    /// The hyperparameters the model was fitted with.
    pub params: BgmmParams,
    /// The priors they resolved to on the training data (sklearn's `*_prior_`).
    pub priors: Priors,
    /// Mixing weights (`weights_`), summing to one.
    pub weights: Vec<f64>,
    /// Component means (`means_`).
    pub means: Vec<DVector<f64>>,
    /// Component covariances (`covariances_`): the Wishart scale over its degrees of freedom.
    pub covariances: Vec<DMatrix<f64>>,
    /// Upper-triangular `P_k` with `P_k P_k^T = covariances[k]^-1` (`precisions_cholesky_`).
    pub precisions_cholesky: Vec<DMatrix<f64>>,
    /// Posterior precision factors of the means, `beta_k` (`mean_precision_`).
    pub mean_precision: Vec<f64>,
    /// Posterior Wishart degrees of freedom, `nu_k` (`degrees_of_freedom_`).
    pub degrees_of_freedom: Vec<f64>,
    /// Posterior of the mixing weights (`weight_concentration_`).
    pub weight_concentration: WeightConcentration,
    /// Lower bound of the best initialisation at its last iteration (`lower_bound_`);
    /// minus infinity when `max_iter` is 0.
    pub lower_bound: f64,
    /// Lower bound after every iteration of the best initialisation (`lower_bounds_`).
    pub lower_bounds: Vec<f64>,
    /// Iterations the best initialisation ran (`n_iter_`).
    pub n_iter: usize,
    /// Whether the best initialisation converged (`converged_`).
    pub converged: bool,
}

struct Run {
    state: State,
    lower_bound: f64,
    lower_bounds: Vec<f64>,
    n_iter: usize,
    converged: bool,
}

fn run_em(
    x: &DMatrix<f64>,
    resp: &DMatrix<f64>,
    params: &BgmmParams,
    priors: &Priors,
) -> Result<Run, MixtureError> {
    let ptype = params.weight_concentration_prior_type;
    let mut state = m_step(x, resp, priors, ptype, params.reg_covar)?;
    let mut lb = f64::NEG_INFINITY;
    let mut lower_bounds = Vec::new();
    let mut converged = false;
    let mut n_iter = 0;
    for it in 1..=params.max_iter {
        n_iter = it;
        let prev = lb;
        let (_, log_resp) = e_step(x, &state);
        let resp = log_resp.map(f64::exp);
        state = m_step(x, &resp, priors, ptype, params.reg_covar)?;
        lb = lower_bound(&log_resp, &state);
        if !lb.is_finite() {
            return Err(MixtureError::NonFiniteLowerBound { iteration: it });
        }
        lower_bounds.push(lb);
        if (lb - prev).abs() < params.tol {
            converged = true;
            break;
        }
    }
    Ok(Run {
        state,
        lower_bound: lb,
        lower_bounds,
        n_iter,
        converged,
    })
}

fn one_hot(
    n: usize,
    k: usize,
    rows_and_cols: impl Iterator<Item = (usize, usize)>,
) -> DMatrix<f64> {
    let mut resp = DMatrix::zeros(n, k);
    for (r, c) in rows_and_cols {
        resp[(r, c)] = 1.0;
    }
    resp
}

fn initial_resp<R: Rng>(x: &DMatrix<f64>, params: &BgmmParams, rng: &mut R) -> DMatrix<f64> {
    let (n, k) = (x.nrows(), params.n_components);
    match params.init_params {
        InitParams::Kmeans => {
            let km = kmeans(x, k, rng);
            one_hot(n, k, km.labels.into_iter().enumerate())
        }
        InitParams::KmeansPlusPlus => {
            let idx = kmeans_plusplus_indices(x, k, rng);
            one_hot(n, k, idx.into_iter().enumerate().map(|(c, r)| (r, c)))
        }
        InitParams::Random => {
            let mut resp = DMatrix::from_fn(n, k, |_, _| rng.random::<f64>());
            for mut row in resp.row_iter_mut() {
                let s = row.sum();
                row /= s;
            }
            resp
        }
        InitParams::RandomFromData => {
            let idx = rand::seq::index::sample(rng, n, k).into_vec();
            one_hot(n, k, idx.into_iter().enumerate().map(|(c, r)| (r, c)))
        }
    }
}

/// Index of the first largest value (numpy's `argmax`).
fn first_argmax(values: impl Iterator<Item = f64>) -> usize {
    let mut best = (0, f64::NEG_INFINITY);
    for (i, v) in values.enumerate() {
        if v > best.1 {
            best = (i, v);
        }
    }
    best.0
}

impl BayesianGaussianMixture {
    /// Fits the mixture to the rows of `x`, initialised as `params.init_params` says
    /// (`n_init` times from one ChaCha8 stream seeded with `params.random_state`; the
    /// initialisation with the best final lower bound is kept).
    pub fn fit(x: &DMatrix<f64>, params: &BgmmParams) -> Result<Self, MixtureError> {
        let priors = Self::prepare(x, params)?;
        let mut rng = ChaCha8Rng::seed_from_u64(params.random_state);
        let mut best: Option<Run> = None;
        for _ in 0..params.n_init {
            let resp = initial_resp(x, params, &mut rng);
            let run = run_em(x, &resp, params, &priors)?;
            if best.as_ref().is_none_or(|b| {
                run.lower_bound > b.lower_bound || b.lower_bound == f64::NEG_INFINITY
            }) {
                best = Some(run);
            }
        }
        let run = best.expect("n_init >= 1 is validated");
        Ok(Self::finish(params, priors, run))
    }

    /// Fits the mixture starting from hard labels: one-hot responsibilities passed to the
    /// first M step, exactly as sklearn's `_initialize(X, resp)` after its own
    /// initialisation. `init_params`, `n_init` and `random_state` are not used (the start
    /// is deterministic). Every label must be below `n_components`; a component no sample
    /// is labelled with starts from the prior.
    pub fn fit_from_labels(
        x: &DMatrix<f64>,
        labels: &[usize],
        params: &BgmmParams,
    ) -> Result<Self, MixtureError> {
        let priors = Self::prepare(x, params)?;
        if labels.len() != x.nrows() {
            return Err(MixtureError::LabelCount {
                labels: labels.len(),
                samples: x.nrows(),
            });
        }
        if let Some((sample, &label)) = labels
            .iter()
            .enumerate()
            .find(|(_, &l)| l >= params.n_components)
        {
            return Err(MixtureError::LabelOutOfRange {
                sample,
                label,
                n_components: params.n_components,
            });
        }
        let resp = one_hot(
            x.nrows(),
            params.n_components,
            labels.iter().copied().enumerate(),
        );
        let run = run_em(x, &resp, params, &priors)?;
        Ok(Self::finish(params, priors, run))
    }

    fn prepare(x: &DMatrix<f64>, params: &BgmmParams) -> Result<Priors, MixtureError> {
        params.validate()?;
        check_data(x, None)?;
        if x.nrows() < params.n_components {
            return Err(MixtureError::TooFewSamples {
                n_samples: x.nrows(),
                n_components: params.n_components,
            });
        }
        params.priors(x)
    }

    fn finish(params: &BgmmParams, priors: Priors, run: Run) -> Self {
        let s = run.state;
        BayesianGaussianMixture {
            params: params.clone(),
            priors,
            weights: weights(&s.weight_concentration),
            means: s.means,
            covariances: s.covariances,
            precisions_cholesky: s.precisions_cholesky,
            mean_precision: s.mean_precision,
            degrees_of_freedom: s.degrees_of_freedom,
            weight_concentration: s.weight_concentration,
            lower_bound: run.lower_bound,
            lower_bounds: run.lower_bounds,
            n_iter: run.n_iter,
            converged: run.converged,
        }
    }

    /// Number of components (`n_components`).
    pub fn n_components(&self) -> usize {
        self.means.len()
    }

    /// Number of features the model was fitted on.
    pub fn n_features(&self) -> usize {
        self.means.first().map_or(0, |m| m.len())
    }

    fn state(&self) -> State {
        State {
            weight_concentration: self.weight_concentration.clone(),
            mean_precision: self.mean_precision.clone(),
            means: self.means.clone(),
            degrees_of_freedom: self.degrees_of_freedom.clone(),
            covariances: self.covariances.clone(),
            precisions_cholesky: self.precisions_cholesky.clone(),
        }
    }

    fn weighted(&self, x: &DMatrix<f64>) -> Result<DMatrix<f64>, MixtureError> {
        check_data(x, Some(self.n_features()))?;
        Ok(weighted_log_prob(x, &self.state()))
    }

    /// Log density of every row of `x` under the variational predictive used by sklearn
    /// (`score_samples`: log-sum-exp of `_estimate_weighted_log_prob`).
    pub fn score_samples(&self, x: &DMatrix<f64>) -> Result<DVector<f64>, MixtureError> {
        Ok(logsumexp_rows(&self.weighted(x)?))
    }

    /// The most likely component of every row of `x` (`predict`).
    pub fn predict(&self, x: &DMatrix<f64>) -> Result<Vec<usize>, MixtureError> {
        let w = self.weighted(x)?;
        Ok(w.row_iter()
            .map(|r| first_argmax(r.iter().copied()))
            .collect())
    }

    /// Responsibilities `p(k | x_n)`, one row per sample (`predict_proba`).
    pub fn predict_proba(&self, x: &DMatrix<f64>) -> Result<DMatrix<f64>, MixtureError> {
        check_data(x, Some(self.n_features()))?;
        let (_, log_resp) = e_step(x, &self.state());
        Ok(log_resp.map(f64::exp))
    }
}
