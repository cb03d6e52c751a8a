//! Conditioning a ProMP on observations of some DoFs, and the likelihood of those
//! observations.
//!
//! Observing DoFs `dofs` (e.g. `[0, 1]`, the drawn x and y) at phases `z_1 … z_m` with
//! per-DoF noise variances `Sigma_O` gives `o = H w + eps`, with `H` the stacked
//! basis rows of the observed DoFs (`n = m * dofs.len()` rows; row `t * k + j` holds
//! `phi(z_t)` in the block of DoF `dofs[j]`). Observations are packed **time-major**:
//! `o[t * k + j]` is DoF `dofs[j]` at phase `z_t`. Under the prior `w ~ N(mu, Sigma)`:
//!
//! - **batch form**: `S = H Sigma H^T + Sigma_O`, gain `K = Sigma H^T S^-1`,
//!   `mu+ = mu + K (o - H mu)`, `Sigma+ = Sigma - K H Sigma` ([`condition_batch`]);
//! - **recursive form** (the study's equations 5–8): the same update one time step at a
//!   time, each posterior the prior of the next ([`condition_recursive`]). It is the same
//!   result (tested); its per-step innovation terms sum to the exact joint
//!   log-likelihood;
//! - **exact joint marginal** `log N(o | H mu, S)` via the Cholesky factor of `S`
//!   ([`log_likelihood_exact`]): the observations are correlated through `w`;
//! - **the study's per-step product** `sum_t log N(o_t | H_t mu, H_t Sigma H_t^T + Sigma_O)`
//!   ([`log_likelihood_per_step`]), which uses only the diagonal blocks of `S`, i.e.
//!   treats the steps as independent given the prior. It over-counts evidence (the same
//!   weight uncertainty is counted at every step), so its values are not a probability of
//!   the whole drawing and comparing components with it is sharper than it should be.
//!
//! Nothing above but the residual `o - H mu` depends on the observed values: for a fixed
//! prior (a library component) and fixed phases (the component's cutting segment and a
//! sample count), `S`, its factor, `K` and `Sigma+` are computed once ([`Precomputed`]) and
//! every drawn cut then costs a triangular solve and a matrix-vector product.

use super::Trajectory;
use nalgebra::{DMatrix, DVector};

const LN_2PI: f64 = 1.837_877_066_409_345_3;

/// A Gaussian over weight vectors.
#[derive(Debug, Clone, PartialEq)]
pub struct Gaussian {
    /// Mean (length `P = L * D`).
    pub mean: DVector<f64>,
    /// Covariance (`P x P`, symmetric positive definite).
    pub cov: DMatrix<f64>,
}

/// Which DoFs are observed, at which phases, with what noise.
#[derive(Debug, Clone, PartialEq)]
pub struct Observed {
    /// Observed DoF indices (e.g. `[0, 1]` for x and y).
    pub dofs: Vec<usize>,
    /// Phases of the observations.
    pub phases: Vec<f64>,
    /// Noise variance per observed DoF (same order as `dofs`).
    pub noise: Vec<f64>,
}

impl Observed {
    /// Number of scalar observations `n = m * dofs.len()`.
    pub fn len(&self) -> usize {
        self.phases.len() * self.dofs.len()
    }

    /// True when there are no observations.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Why conditioning failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConditionError {
    /// The innovation covariance is not positive definite (zero noise and a degenerate
    /// prior, or a covariance that is not a covariance).
    #[error("the observation covariance `H Sigma H^T + Sigma_O` is not positive definite")]
    NotPositiveDefinite,
    /// Sizes do not fit together.
    #[error("{what}: expected {expected}, found {found}")]
    Dimension {
        /// What has the wrong size.
        what: &'static str,
        /// Expected size.
        expected: usize,
        /// Found size.
        found: usize,
    },
}

fn check(
    traj: &Trajectory,
    prior: &Gaussian,
    obs: &Observed,
    values: Option<&[f64]>,
) -> Result<(), ConditionError> {
    let p = traj.weight_len();
    let dim = |what, expected, found| {
        if expected == found {
            Ok(())
        } else {
            Err(ConditionError::Dimension {
                what,
                expected,
                found,
            })
        }
    };
    dim("prior mean length", p, prior.mean.len())?;
    dim("prior covariance rows", p, prior.cov.nrows())?;
    dim("prior covariance columns", p, prior.cov.ncols())?;
    dim("noise entries", obs.dofs.len(), obs.noise.len())?;
    if let Some(&d) = obs.dofs.iter().find(|&&d| d >= traj.dofs) {
        return Err(ConditionError::Dimension {
            what: "observed DoF index bound",
            expected: traj.dofs,
            found: d + 1,
        });
    }
    if let Some(v) = values {
        dim("observation count", obs.len(), v.len())?;
    }
    Ok(())
}

/// The `n x P` observation matrix `H` (time-major rows, see the module docs).
pub fn observation_matrix(traj: &Trajectory, obs: &Observed) -> DMatrix<f64> {
    let l = traj.basis.len();
    let k = obs.dofs.len();
    let mut h = DMatrix::zeros(obs.len(), traj.weight_len());
    let mut phi = vec![0.0; l];
    for (t, &z) in obs.phases.iter().enumerate() {
        traj.basis.eval_into(z, &mut phi);
        for (j, &d) in obs.dofs.iter().enumerate() {
            for (i, v) in phi.iter().enumerate() {
                h[(t * k + j, d * l + i)] = *v;
            }
        }
    }
    h
}

/// The batch update: posterior and exact log-likelihood of `values`.
pub fn condition_batch(
    traj: &Trajectory,
    prior: &Gaussian,
    obs: &Observed,
    values: &[f64],
) -> Result<(Gaussian, f64), ConditionError> {
    let pre = Precomputed::new(traj, prior, obs)?;
    let ll = pre.log_likelihood(values)?;
    let mean = pre.posterior_mean(values)?;
    Ok((
        Gaussian {
            mean,
            cov: pre.posterior_cov().clone(),
        },
        ll,
    ))
}

/// The study's recursive update, one time step (all observed DoFs at one phase) at a time.
/// Returns the posterior and the sum of the per-step innovation log-likelihoods, which is
/// the exact joint log-likelihood.
pub fn condition_recursive(
    traj: &Trajectory,
    prior: &Gaussian,
    obs: &Observed,
    values: &[f64],
) -> Result<(Gaussian, f64), ConditionError> {
    check(traj, prior, obs, Some(values))?;
    let k = obs.dofs.len();
    let h = observation_matrix(traj, obs);
    let noise = DMatrix::from_diagonal(&DVector::from_column_slice(&obs.noise));
    let mut mean = prior.mean.clone();
    let mut cov = prior.cov.clone();
    let mut ll = 0.0;
    for t in 0..obs.phases.len() {
        let ht = h.rows(t * k, k);
        let hs = ht * &cov; // k x P
        let s = &hs * ht.transpose() + &noise;
        let chol = s.cholesky().ok_or(ConditionError::NotPositiveDefinite)?;
        let e = DVector::from_column_slice(&values[t * k..(t + 1) * k]) - ht * &mean;
        let u = chol
            .l()
            .solve_lower_triangular(&e)
            .expect("cholesky factor is invertible");
        let log_det: f64 = chol.l().diagonal().iter().map(|d| 2.0 * d.ln()).sum();
        ll += -0.5 * (k as f64 * LN_2PI + log_det + u.norm_squared());
        let kt = chol.solve(&hs).transpose(); // P x k
        mean += &kt * e;
        cov -= &kt * hs;
        cov = (&cov + cov.transpose()) * 0.5;
    }
    Ok((Gaussian { mean, cov }, ll))
}

/// The exact joint marginal log-likelihood `log N(o | H mu, H Sigma H^T + Sigma_O)`.
pub fn log_likelihood_exact(
    traj: &Trajectory,
    prior: &Gaussian,
    obs: &Observed,
    values: &[f64],
) -> Result<f64, ConditionError> {
    Precomputed::new(traj, prior, obs)?.log_likelihood(values)
}

/// The study's per-step product form (equation 4): the sum over time steps of
/// `log N(o_t | H_t mu, H_t Sigma H_t^T + Sigma_O)`, each with the prior.
pub fn log_likelihood_per_step(
    traj: &Trajectory,
    prior: &Gaussian,
    obs: &Observed,
    values: &[f64],
) -> Result<f64, ConditionError> {
    Precomputed::new(traj, prior, obs)?.log_likelihood_per_step(values)
}

/// Everything of the conditioning that depends only on the prior and the phases.
#[derive(Debug, Clone)]
pub struct Precomputed {
    k: usize,
    /// `H mu`.
    predicted: DVector<f64>,
    /// Lower Cholesky factor of `S`.
    chol_l: DMatrix<f64>,
    /// `n log 2 pi + log det S`.
    norm_const: f64,
    /// Per time step: lower Cholesky factor of the `k x k` diagonal block of `S`,
    /// column-major, and that block's normalising constant.
    step_chol: Vec<(Vec<f64>, f64)>,
    /// `P x n` gain `K`.
    gain: DMatrix<f64>,
    prior_mean: DVector<f64>,
    posterior_cov: DMatrix<f64>,
}

impl Precomputed {
    /// Factors `S` and forms the gain and posterior covariance for `prior` observed as
    /// `obs`.
    pub fn new(
        traj: &Trajectory,
        prior: &Gaussian,
        obs: &Observed,
    ) -> Result<Self, ConditionError> {
        check(traj, prior, obs, None)?;
        let l = traj.basis.len();
        let k = obs.dofs.len();
        let m = obs.phases.len();
        let n = m * k;
        let phi = traj.basis.matrix(&obs.phases); // m x L
                                                  // H Sigma (n x P), built block by block from the basis rows.
        let mut h_sigma = DMatrix::zeros(n, traj.weight_len());
        for (j, &d) in obs.dofs.iter().enumerate() {
            let rows = &phi * prior.cov.rows(d * l, l); // m x P
            for t in 0..m {
                h_sigma.row_mut(t * k + j).copy_from(&rows.row(t));
            }
        }
        // S = (H Sigma) H^T + Sigma_O (n x n).
        let mut s = DMatrix::zeros(n, n);
        for (j, &d) in obs.dofs.iter().enumerate() {
            let cols = h_sigma.columns(d * l, l) * phi.transpose(); // n x m
            for t in 0..m {
                s.column_mut(t * k + j).copy_from(&cols.column(t));
            }
        }
        for t in 0..m {
            for (j, v) in obs.noise.iter().enumerate() {
                s[(t * k + j, t * k + j)] += v;
            }
        }
        let s = (&s + s.transpose()) * 0.5;
        let mut step_chol = Vec::with_capacity(m);
        for t in 0..m {
            let block = s.view((t * k, t * k), (k, k)).clone_owned();
            let c = block
                .cholesky()
                .ok_or(ConditionError::NotPositiveDefinite)?;
            let log_det: f64 = c.l().diagonal().iter().map(|d| 2.0 * d.ln()).sum();
            step_chol.push((c.l().as_slice().to_vec(), k as f64 * LN_2PI + log_det));
        }
        let chol = s.cholesky().ok_or(ConditionError::NotPositiveDefinite)?;
        let log_det: f64 = chol.l().diagonal().iter().map(|d| 2.0 * d.ln()).sum();
        let gain = chol.solve(&h_sigma).transpose();
        let mut posterior_cov = &prior.cov - &gain * &h_sigma;
        posterior_cov = (&posterior_cov + posterior_cov.transpose()) * 0.5;
        let mut predicted = DVector::zeros(n);
        for (j, &d) in obs.dofs.iter().enumerate() {
            let pm = &phi * prior.mean.rows(d * l, l);
            for t in 0..m {
                predicted[t * k + j] = pm[t];
            }
        }
        Ok(Precomputed {
            k,
            predicted,
            chol_l: chol.l(),
            norm_const: n as f64 * LN_2PI + log_det,
            step_chol,
            gain,
            prior_mean: prior.mean.clone(),
            posterior_cov,
        })
    }

    /// Number of scalar observations expected.
    pub fn len(&self) -> usize {
        self.predicted.len()
    }

    /// True when there are no observations.
    pub fn is_empty(&self) -> bool {
        self.predicted.is_empty()
    }

    /// `H mu`, the observations the prior predicts.
    pub fn predicted(&self) -> &DVector<f64> {
        &self.predicted
    }

    /// The gain `K = Sigma H^T S^-1` (`P x n`).
    pub fn gain(&self) -> &DMatrix<f64> {
        &self.gain
    }

    /// The posterior covariance `Sigma+` (the same for any observed values).
    pub fn posterior_cov(&self) -> &DMatrix<f64> {
        &self.posterior_cov
    }

    fn residual(&self, values: &[f64]) -> Result<Vec<f64>, ConditionError> {
        if values.len() != self.len() {
            return Err(ConditionError::Dimension {
                what: "observation count",
                expected: self.len(),
                found: values.len(),
            });
        }
        Ok(values
            .iter()
            .zip(self.predicted.iter())
            .map(|(o, p)| o - p)
            .collect())
    }

    /// The exact joint log-likelihood `log N(values | H mu, S)`.
    pub fn log_likelihood(&self, values: &[f64]) -> Result<f64, ConditionError> {
        let mut r = self.residual(values)?;
        let q = forward_substitute_sq(&self.chol_l, &mut r);
        Ok(-0.5 * (self.norm_const + q))
    }

    /// The study's per-step product form of the log-likelihood.
    pub fn log_likelihood_per_step(&self, values: &[f64]) -> Result<f64, ConditionError> {
        let r = self.residual(values)?;
        let k = self.k;
        let mut ll = 0.0;
        let mut u = vec![0.0; k];
        for (t, (lc, c)) in self.step_chol.iter().enumerate() {
            u.copy_from_slice(&r[t * k..(t + 1) * k]);
            let lm = DMatrix::from_column_slice(k, k, lc);
            let q = forward_substitute_sq(&lm, &mut u);
            ll += -0.5 * (c + q);
        }
        Ok(ll)
    }

    /// The posterior mean `mu + K (values - H mu)`.
    pub fn posterior_mean(&self, values: &[f64]) -> Result<DVector<f64>, ConditionError> {
        let r = DVector::from_vec(self.residual(values)?);
        let mut mean = self.prior_mean.clone();
        mean.gemv(1.0, &self.gain, &r, 1.0);
        Ok(mean)
    }
}

/// Solves `L u = r` in place (lower-triangular, column-major `L`) and returns `|u|^2`.
fn forward_substitute_sq(l: &DMatrix<f64>, r: &mut [f64]) -> f64 {
    let n = r.len();
    let data = l.as_slice();
    let mut q = 0.0;
    for j in 0..n {
        let col = &data[j * n..(j + 1) * n];
        let u = r[j] / col[j];
        r[j] = u;
        q += u * u;
        for (ri, li) in r[j + 1..].iter_mut().zip(&col[j + 1..]) {
            *ri -= u * li;
        }
    }
    q
}
