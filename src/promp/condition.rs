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
//! sample count), `S`, its factors, `K` and `Sigma+` are computed once ([`Precomputed`]);
//! every drawn cut then costs two small matrix-vector products per component for the
//! likelihood, and one more for the winner's posterior mean (the low-rank form is
//! described at [`Precomputed`]).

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
    /// The layout of a drawn cut: local x and y (DoFs 0 and 1) at `m` points evenly
    /// spaced in arc length, their phases `z_O` from 0 to 1 embedded into a component's
    /// cutting segment, `z_hat = z_s + z_O (z_e - z_s)`, with noise standard deviation
    /// `noise_std` (m) on both.
    pub fn drawn(cut_start: f64, cut_end: f64, m: usize, noise_std: f64) -> Observed {
        let phases = super::basis::even_phases(m)
            .into_iter()
            .map(|z| cut_start + z * (cut_end - cut_start))
            .collect();
        let v = noise_std * noise_std;
        Observed {
            dofs: vec![0, 1],
            phases,
            noise: vec![v, v],
        }
    }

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
    /// An observation noise variance that is zero, negative or not finite.
    #[error("observation noise variances must be positive and finite")]
    NonPositiveNoise,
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

/// The posterior `p(k | O)` of each component from its log mixing weight and
/// log-likelihood, normalised with log-sum-exp (stable for log-likelihoods of any size).
/// Components with a log weight of `-inf` get probability 0; an empty input gives an
/// empty output.
pub fn posterior_probabilities(log_weights: &[f64], log_likelihoods: &[f64]) -> Vec<f64> {
    let joint: Vec<f64> = log_weights
        .iter()
        .zip(log_likelihoods)
        .map(|(w, l)| w + l)
        .collect();
    let max = joint.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !max.is_finite() {
        return vec![1.0 / joint.len().max(1) as f64; joint.len()];
    }
    let sum: f64 = joint.iter().map(|j| (j - max).exp()).sum();
    joint.iter().map(|j| (j - max).exp() / sum).collect()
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
///
/// Per-cut work uses the low-rank structure of `S = Sigma_O + B C B^T`: `B` holds the
/// basis rows of the observed DoFs (`n x q`, `q = k L`) and `C` is the prior covariance of
/// the observed DoFs' weights (`q x q`). With `C = R R^T` and
/// `M = I + R^T B^T Sigma_O^-1 B R = Lambda Lambda^T` (Cholesky factors; `M` has every
/// eigenvalue at least 1, so it is well conditioned), `E = Lambda^-1 R^T` and
/// `g = B^T Sigma_O^-1 r` for the residual `r = o - H mu`:
///
/// - `r^T S^-1 r = r^T Sigma_O^-1 r - |E g|^2` and `log det S = log det Sigma_O + log det M`
///   (matrix determinant lemma), so the exact log-likelihood costs `O(n L + q^2)`;
/// - `K r = Sigma_{:,obs} R^-T Lambda^-T (E g)`: conditioning reuses `E g` and costs one
///   `P x q` product.
///
/// `Sigma+ = Sigma - F F^T + cond cond^T` with `F = Sigma_{:,obs} R^-T` is formed once; no
/// `n x n` matrix is ever built, so the set-up cost grows linearly with `m`. Requires
/// positive observation noise.
#[derive(Debug, Clone)]
pub struct Precomputed {
    k: usize,
    m: usize,
    l: usize,
    /// The observed DoFs.
    dofs: Vec<usize>,
    /// `H mu`, time-major.
    predicted: DVector<f64>,
    /// Per observed DoF `j`: `Phi^T / noise_j` (`L x m`).
    basis_t: Vec<DMatrix<f64>>,
    /// `1 / noise_j`.
    inv_noise: Vec<f64>,
    /// `E = Lambda^-1 R^T` (`q x q`).
    e: DMatrix<f64>,
    /// `Sigma_{:,obs} R^-T Lambda^-T` (`P x q`).
    cond: DMatrix<f64>,
    /// `n log 2 pi + log det S`.
    norm_const: f64,
    /// Per time step: lower Cholesky factor of the `k x k` diagonal block of `S`
    /// and that block's normalising constant.
    step_chol: Vec<(DMatrix<f64>, f64)>,
    prior_mean: DVector<f64>,
    posterior_cov: DMatrix<f64>,
}

/// What one cut's observations tell about one component: the exact log-likelihood and
/// the whitened statistic that conditioning reuses.
#[derive(Debug, Clone, PartialEq)]
pub struct Evidence {
    /// `log N(o | H mu, S)`.
    pub log_likelihood: f64,
    /// `E g` (length `q`).
    whitened: DVector<f64>,
}

fn chol_lower(a: DMatrix<f64>) -> Result<DMatrix<f64>, ConditionError> {
    Ok(a.cholesky().ok_or(ConditionError::NotPositiveDefinite)?.l())
}

impl Precomputed {
    /// Factors everything for `prior` observed as `obs` (noise variances must be > 0).
    pub fn new(
        traj: &Trajectory,
        prior: &Gaussian,
        obs: &Observed,
    ) -> Result<Self, ConditionError> {
        check(traj, prior, obs, None)?;
        if obs.noise.iter().any(|v| !(*v > 0.0 && v.is_finite())) {
            return Err(ConditionError::NonPositiveNoise);
        }
        let l = traj.basis.len();
        let k = obs.dofs.len();
        let m = obs.phases.len();
        let n = m * k;
        let q = k * l;
        let phi = traj.basis.matrix(&obs.phases); // m x L

        // C = Sigma_{obs,obs} = R R^T; M = I + R^T N R = Lambda Lambda^T with
        // N = blockdiag(Phi^T Phi / noise_j).
        let idx: Vec<usize> = obs.dofs.iter().flat_map(|&d| d * l..(d + 1) * l).collect();
        let sigma_obs_rows = prior.cov.select_rows(&idx); // q x P
        let c = sigma_obs_rows.select_columns(&idx);
        let r = chol_lower(c)?;
        let phtph = phi.tr_mul(&phi);
        let mut nmat = DMatrix::zeros(q, q);
        for (j, v) in obs.noise.iter().enumerate() {
            nmat.view_mut((j * l, j * l), (l, l))
                .copy_from(&(&phtph / *v));
        }
        let mut mm = r.tr_mul(&nmat) * &r;
        for i in 0..q {
            mm[(i, i)] += 1.0;
        }
        let mm = (&mm + mm.transpose()) * 0.5;
        let lam = chol_lower(mm)?;
        let e = lam
            .solve_lower_triangular(&r.transpose())
            .ok_or(ConditionError::NotPositiveDefinite)?;
        // F^T = R^-1 Sigma_{obs,:}; cond^T = Lambda^-1 F^T.
        let ft = r
            .solve_lower_triangular(&sigma_obs_rows)
            .ok_or(ConditionError::NotPositiveDefinite)?;
        let cond_t = lam
            .solve_lower_triangular(&ft)
            .ok_or(ConditionError::NotPositiveDefinite)?;
        // Sigma+ = Sigma - Sigma H^T S^-1 H Sigma = Sigma - F F^T + cond cond^T, because
        // B^T S^-1 B = R^-T (I - M^-1) R^-1.
        let mut posterior_cov = &prior.cov - ft.tr_mul(&ft) + cond_t.tr_mul(&cond_t);
        posterior_cov = (&posterior_cov + posterior_cov.transpose()) * 0.5;
        let cond = cond_t.transpose();
        let log_det_noise: f64 = obs.noise.iter().map(|v| m as f64 * v.ln()).sum();
        let log_det_m: f64 = lam.diagonal().iter().map(|d| 2.0 * d.ln()).sum();

        // Per-step blocks S_tt = H_t Sigma H_t^T + Sigma_O (k x k), for the product form.
        let mut blocks = vec![DMatrix::<f64>::zeros(k, k); m];
        for (j1, &d1) in obs.dofs.iter().enumerate() {
            for (j2, &d2) in obs.dofs.iter().enumerate().take(j1 + 1) {
                let ps = &phi * prior.cov.view((d1 * l, d2 * l), (l, l)); // m x L
                for (t, b) in blocks.iter_mut().enumerate() {
                    let v = ps.row(t).dot(&phi.row(t));
                    b[(j1, j2)] = v;
                    b[(j2, j1)] = v;
                }
            }
        }
        let mut step_chol = Vec::with_capacity(m);
        for mut b in blocks {
            for (j, v) in obs.noise.iter().enumerate() {
                b[(j, j)] += v;
            }
            let lt = chol_lower(b)?;
            let log_det: f64 = lt.diagonal().iter().map(|d| 2.0 * d.ln()).sum();
            step_chol.push((lt, k as f64 * LN_2PI + log_det));
        }

        let mut predicted = DVector::zeros(n);
        for (j, &d) in obs.dofs.iter().enumerate() {
            let pm = &phi * prior.mean.rows(d * l, l);
            for t in 0..m {
                predicted[t * k + j] = pm[t];
            }
        }
        Ok(Precomputed {
            dofs: obs.dofs.clone(),
            k,
            m,
            l,
            predicted,
            basis_t: obs.noise.iter().map(|v| phi.transpose() / *v).collect(),
            inv_noise: obs.noise.iter().map(|v| 1.0 / v).collect(),
            e,
            cond,
            norm_const: n as f64 * LN_2PI + log_det_noise + log_det_m,
            step_chol,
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

    /// The dense gain `K = Sigma H^T S^-1` (`P x n`, time-major columns), formed on
    /// request from the low-rank factors (`K = cond E B^T Sigma_O^-1`); per-cut work never
    /// needs it.
    pub fn gain(&self) -> DMatrix<f64> {
        let (k, m, l) = (self.k, self.m, self.l);
        let ce = &self.cond * &self.e; // P x q
        let mut gain = DMatrix::zeros(ce.nrows(), k * m);
        for j in 0..k {
            let cols = ce.columns(j * l, l) * &self.basis_t[j]; // P x m
            for t in 0..m {
                gain.column_mut(t * k + j).copy_from(&cols.column(t));
            }
        }
        gain
    }

    /// The posterior covariance `Sigma+` (the same for any observed values).
    pub fn posterior_cov(&self) -> &DMatrix<f64> {
        &self.posterior_cov
    }

    fn check_len(&self, values: &[f64]) -> Result<(), ConditionError> {
        if values.len() != self.len() {
            return Err(ConditionError::Dimension {
                what: "observation count",
                expected: self.len(),
                found: values.len(),
            });
        }
        Ok(())
    }

    /// The exact log-likelihood of `values` and the statistic conditioning reuses.
    pub fn evidence(&self, values: &[f64]) -> Result<Evidence, ConditionError> {
        self.check_len(values)?;
        let (k, m, l) = (self.k, self.m, self.l);
        let mut g = DVector::zeros(k * l);
        let mut rj = DVector::zeros(m);
        let mut quad = 0.0;
        for j in 0..k {
            let inv = self.inv_noise[j];
            for t in 0..m {
                let r = values[t * k + j] - self.predicted[t * k + j];
                rj[t] = r;
                quad += r * r * inv;
            }
            g.rows_mut(j * l, l).gemv(1.0, &self.basis_t[j], &rj, 0.0);
        }
        let whitened = &self.e * g;
        quad -= whitened.norm_squared();
        Ok(Evidence {
            log_likelihood: -0.5 * (self.norm_const + quad),
            whitened,
        })
    }

    /// The exact joint log-likelihood `log N(values | H mu, S)`.
    pub fn log_likelihood(&self, values: &[f64]) -> Result<f64, ConditionError> {
        Ok(self.evidence(values)?.log_likelihood)
    }

    /// The posterior mean for evidence computed by [`Precomputed::evidence`] on this
    /// component.
    pub fn posterior_mean_from(&self, ev: &Evidence) -> DVector<f64> {
        let mut mean = self.prior_mean.clone();
        mean.gemv(1.0, &self.cond, &ev.whitened, 1.0);
        mean
    }

    /// `H w`: the observed DoFs of the trajectory with weights `w` at the observation
    /// phases, time-major like the observations (`[x_0, y_0, x_1, y_1, …]`).
    pub fn observed(&self, w: &DVector<f64>) -> Vec<f64> {
        let (k, m, l) = (self.k, self.m, self.l);
        let mut out = vec![0.0; m * k];
        for j in 0..k {
            let wj = w.rows(self.dofs[j] * l, l);
            // `basis_t` is `Phi^T / noise_j`; scale back.
            let col = self.basis_t[j].tr_mul(&wj);
            for t in 0..m {
                out[t * k + j] = col[t] / self.inv_noise[j];
            }
        }
        out
    }

    /// The posterior mean `mu + K (values - H mu)`.
    pub fn posterior_mean(&self, values: &[f64]) -> Result<DVector<f64>, ConditionError> {
        Ok(self.posterior_mean_from(&self.evidence(values)?))
    }

    /// The study's per-step product form of the log-likelihood.
    pub fn log_likelihood_per_step(&self, values: &[f64]) -> Result<f64, ConditionError> {
        self.check_len(values)?;
        let k = self.k;
        let mut ll = 0.0;
        let mut u = vec![0.0; k];
        for (t, (lm, c)) in self.step_chol.iter().enumerate() {
            for (j, uj) in u.iter_mut().enumerate() {
                *uj = values[t * k + j] - self.predicted[t * k + j];
            }
            let q = forward_substitute_sq(lm, &mut u);
            ll += -0.5 * (c + q);
        }
        Ok(ll)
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
