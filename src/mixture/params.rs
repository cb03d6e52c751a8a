//! Hyperparameters of the Bayesian Gaussian mixture, named exactly as scikit-learn's
//! `BayesianGaussianMixture` names them (the `carvec learn` flags use the same names),
//! with scikit-learn's defaults, and the priors they resolve to for a given data set.

use std::fmt;
use std::str::FromStr;

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::MixtureError;

/// How the initial responsibilities are chosen (scikit-learn's `init_params`).
///
/// None of these reproduces scikit-learn's random streams bit for bit (sklearn draws from
/// numpy's Mersenne Twister); parity with scikit-learn is tested from given labels
/// ([`super::BayesianGaussianMixture::fit_from_labels`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum InitParams {
    /// `"kmeans"` (sklearn's default): k-means++ seeding, Lloyd iterations, and one-hot
    /// responsibilities from the k-means labels.
    #[default]
    #[serde(rename = "kmeans")]
    Kmeans,
    /// `"k-means++"`: k-means++ seeding only; the chosen centre samples get one-hot
    /// responsibilities, every other sample none (as in sklearn).
    #[serde(rename = "k-means++")]
    KmeansPlusPlus,
    /// `"random"`: uniform random responsibilities, normalised per sample.
    #[serde(rename = "random")]
    Random,
    /// `"random_from_data"`: `n_components` distinct random samples get one-hot
    /// responsibilities, every other sample none.
    #[serde(rename = "random_from_data")]
    RandomFromData,
}

impl InitParams {
    /// The scikit-learn spelling (`"kmeans"`, `"k-means++"`, …).
    pub fn as_str(self) -> &'static str {
        match self {
            InitParams::Kmeans => "kmeans",
            InitParams::KmeansPlusPlus => "k-means++",
            InitParams::Random => "random",
            InitParams::RandomFromData => "random_from_data",
        }
    }
}

impl fmt::Display for InitParams {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for InitParams {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "kmeans" => Ok(InitParams::Kmeans),
            "k-means++" => Ok(InitParams::KmeansPlusPlus),
            "random" => Ok(InitParams::Random),
            "random_from_data" => Ok(InitParams::RandomFromData),
            _ => Err(format!(
                "unknown init_params `{s}`, expected `kmeans`, `k-means++`, `random` or `random_from_data`"
            )),
        }
    }
}

/// The prior on the mixing weights (scikit-learn's `weight_concentration_prior_type`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum WeightConcentrationPriorType {
    /// `"dirichlet_process"` (default): a stick-breaking Dirichlet process.
    #[default]
    #[serde(rename = "dirichlet_process")]
    DirichletProcess,
    /// `"dirichlet_distribution"`: a finite symmetric Dirichlet distribution.
    #[serde(rename = "dirichlet_distribution")]
    DirichletDistribution,
}

impl WeightConcentrationPriorType {
    /// The scikit-learn spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            WeightConcentrationPriorType::DirichletProcess => "dirichlet_process",
            WeightConcentrationPriorType::DirichletDistribution => "dirichlet_distribution",
        }
    }
}

impl fmt::Display for WeightConcentrationPriorType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for WeightConcentrationPriorType {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "dirichlet_process" => Ok(WeightConcentrationPriorType::DirichletProcess),
            "dirichlet_distribution" => Ok(WeightConcentrationPriorType::DirichletDistribution),
            _ => Err(format!(
                "unknown weight_concentration_prior_type `{s}`, expected `dirichlet_process` or `dirichlet_distribution`"
            )),
        }
    }
}

/// Hyperparameters of [`super::BayesianGaussianMixture`], named and defaulted as in
/// scikit-learn's `BayesianGaussianMixture(covariance_type="full")`.
///
/// `None` priors take scikit-learn's data-dependent defaults (see [`Priors`]). Only full
/// covariances are implemented (`covariance_type="full"`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BgmmParams {
    /// Upper bound on the number of components (default 1, as in sklearn).
    pub n_components: usize,
    /// Convergence threshold on the change of the lower bound (default 1e-3).
    pub tol: f64,
    /// Added to the diagonal of every empirical covariance (default 1e-6).
    pub reg_covar: f64,
    /// Maximum number of EM iterations per initialisation (default 100).
    pub max_iter: usize,
    /// Number of initialisations; the one with the best lower bound is kept (default 1).
    pub n_init: usize,
    /// How initial responsibilities are chosen (default `"kmeans"`).
    pub init_params: InitParams,
    /// Prior on the weights (default `"dirichlet_process"`).
    pub weight_concentration_prior_type: WeightConcentrationPriorType,
    /// Concentration of the weight prior (`gamma_0`); default `1 / n_components`.
    pub weight_concentration_prior: Option<f64>,
    /// Precision prior on the means (`beta_0`); default 1.
    pub mean_precision_prior: Option<f64>,
    /// Prior mean (`m_0`); default the mean of the data.
    pub mean_prior: Option<DVector<f64>>,
    /// Degrees of freedom of the Wishart prior (`nu_0`); default `n_features`; must be
    /// greater than `n_features - 1`.
    pub degrees_of_freedom_prior: Option<f64>,
    /// Covariance prior (`W_0^-1`, not divided by `nu_0`); default the empirical
    /// covariance of the data (`np.cov(X.T)`, unbiased).
    pub covariance_prior: Option<DMatrix<f64>>,
    /// Seed of the random initialisations (sklearn's `random_state`; always explicit).
    pub random_state: u64,
}

impl Default for BgmmParams {
    fn default() -> Self {
        BgmmParams {
            n_components: 1,
            tol: 1e-3,
            reg_covar: 1e-6,
            max_iter: 100,
            n_init: 1,
            init_params: InitParams::default(),
            weight_concentration_prior_type: WeightConcentrationPriorType::default(),
            weight_concentration_prior: None,
            mean_precision_prior: None,
            mean_prior: None,
            degrees_of_freedom_prior: None,
            covariance_prior: None,
            random_state: 0,
        }
    }
}

impl BgmmParams {
    /// The defaults with `n_components` set.
    pub fn with_components(n_components: usize) -> Self {
        BgmmParams {
            n_components,
            ..BgmmParams::default()
        }
    }
}

/// The priors resolved for one data set: sklearn's `weight_concentration_prior_`,
/// `mean_precision_prior_`, `mean_prior_`, `degrees_of_freedom_prior_`, `covariance_prior_`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Priors {
    /// `gamma_0`.
    pub weight_concentration_prior: f64,
    /// `beta_0`.
    pub mean_precision_prior: f64,
    /// `m_0`.
    pub mean_prior: DVector<f64>,
    /// `nu_0`.
    pub degrees_of_freedom_prior: f64,
    /// `W_0^-1`.
    pub covariance_prior: DMatrix<f64>,
}

fn positive(name: &'static str, v: f64) -> Result<(), MixtureError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(MixtureError::InvalidParameter {
            name,
            reason: format!("must be a positive number, got {v}"),
        })
    }
}

impl BgmmParams {
    /// Checks the data-independent hyperparameters (sklearn's parameter constraints).
    pub fn validate(&self) -> Result<(), MixtureError> {
        let bad = |name, reason: &str| MixtureError::InvalidParameter {
            name,
            reason: reason.to_string(),
        };
        if self.n_components == 0 {
            return Err(bad("n_components", "must be at least 1"));
        }
        if !(self.tol.is_finite() && self.tol >= 0.0) {
            return Err(bad("tol", "must be a finite number >= 0"));
        }
        if !(self.reg_covar.is_finite() && self.reg_covar >= 0.0) {
            return Err(bad("reg_covar", "must be a finite number >= 0"));
        }
        if self.n_init == 0 {
            return Err(bad("n_init", "must be at least 1"));
        }
        if let Some(v) = self.weight_concentration_prior {
            positive("weight_concentration_prior", v)?;
        }
        if let Some(v) = self.mean_precision_prior {
            positive("mean_precision_prior", v)?;
        }
        if let Some(v) = self.degrees_of_freedom_prior {
            positive("degrees_of_freedom_prior", v)?;
        }
        Ok(())
    }

    /// Resolves the priors for data `x` (rows are samples), as sklearn's
    /// `_check_parameters` does.
    pub fn priors(&self, x: &DMatrix<f64>) -> Result<Priors, MixtureError> {
        let (n, d) = x.shape();
        let weight_concentration_prior = self
            .weight_concentration_prior
            .unwrap_or(1.0 / self.n_components as f64);
        let mean_precision_prior = self.mean_precision_prior.unwrap_or(1.0);
        let mean_prior = match &self.mean_prior {
            None => column_means(x),
            Some(m) if m.len() == d && m.iter().all(|v| v.is_finite()) => m.clone(),
            Some(m) => {
                return Err(MixtureError::InvalidParameter {
                    name: "mean_prior",
                    reason: format!("must be {d} finite numbers, got {} values", m.len()),
                })
            }
        };
        let degrees_of_freedom_prior = match self.degrees_of_freedom_prior {
            None => d as f64,
            Some(v) if v > d as f64 - 1.0 => v,
            Some(v) => {
                return Err(MixtureError::InvalidParameter {
                    name: "degrees_of_freedom_prior",
                    reason: format!("must be greater than {}, got {v}", d as f64 - 1.0),
                })
            }
        };
        let covariance_prior = match &self.covariance_prior {
            None => {
                let mean = column_means(x);
                let mut c = x.clone();
                for mut row in c.row_iter_mut() {
                    row -= mean.transpose();
                }
                c.transpose() * &c / (n as f64 - 1.0)
            }
            Some(c) => {
                check_spd(c, d)?;
                c.clone()
            }
        };
        Ok(Priors {
            weight_concentration_prior,
            mean_precision_prior,
            mean_prior,
            degrees_of_freedom_prior,
            covariance_prior,
        })
    }
}

fn column_means(x: &DMatrix<f64>) -> DVector<f64> {
    let n = x.nrows() as f64;
    DVector::from_iterator(x.ncols(), x.column_iter().map(|c| c.sum() / n))
}

fn check_spd(c: &DMatrix<f64>, d: usize) -> Result<(), MixtureError> {
    let bad = |reason: String| MixtureError::InvalidParameter {
        name: "covariance_prior",
        reason,
    };
    if c.shape() != (d, d) {
        return Err(bad(format!(
            "must be a {d} x {d} matrix, got {} x {}",
            c.nrows(),
            c.ncols()
        )));
    }
    if c.iter().any(|v| !v.is_finite()) {
        return Err(bad("must contain only finite numbers".into()));
    }
    let scale = c.amax().max(f64::MIN_POSITIVE);
    if (c - c.transpose()).amax() > 1e-10 * scale {
        return Err(bad("must be symmetric".into()));
    }
    if c.clone().cholesky().is_none() {
        return Err(bad("must be positive-definite".into()));
    }
    Ok(())
}
