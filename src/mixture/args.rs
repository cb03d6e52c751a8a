//! Command-line flags for the mixture's hyperparameters, for `carvec learn` and any other
//! command that fits a mixture: one flag per scikit-learn hyperparameter, spelled as
//! scikit-learn spells it (`--n_components`; the kebab-case `--n-components` is accepted
//! too), with scikit-learn's defaults. All of them are dimensionless.
//!
//! `mean_prior` and `covariance_prior` are vectors and matrices and have no flag; they take
//! their data-dependent defaults.

use clap::Args;

use super::params::{BgmmParams, InitParams, WeightConcentrationPriorType};

fn parse_init(s: &str) -> Result<InitParams, String> {
    s.parse()
}

fn parse_prior_type(s: &str) -> Result<WeightConcentrationPriorType, String> {
    s.parse()
}

/// The mixture's hyperparameters as flags (see `docs/skills/mixture.md`).
#[derive(Args, Clone, Debug, PartialEq)]
pub struct BgmmArgs {
    /// Upper bound on the number of mixture components (skills) [default: chosen by the
    /// command, e.g. the number of labelled skills]
    #[arg(
        long = "n_components",
        visible_alias = "n-components",
        value_name = "K"
    )]
    pub n_components: Option<usize>,
    /// Stop when the lower bound changes by less than this between iterations
    #[arg(long = "tol", default_value_t = 1e-3, value_name = "TOL")]
    pub tol: f64,
    /// Added to the diagonal of every component covariance (squared units of the data)
    #[arg(
        long = "reg_covar",
        visible_alias = "reg-covar",
        default_value_t = 1e-6,
        value_name = "REG"
    )]
    pub reg_covar: f64,
    /// Maximum number of variational EM iterations
    #[arg(
        long = "max_iter",
        visible_alias = "max-iter",
        default_value_t = 100,
        value_name = "N"
    )]
    pub max_iter: usize,
    /// Number of initialisations (the best lower bound is kept)
    #[arg(
        long = "n_init",
        visible_alias = "n-init",
        default_value_t = 1,
        value_name = "N"
    )]
    pub n_init: usize,
    /// Initialisation without labels: kmeans, k-means++, random or random_from_data
    #[arg(long = "init_params", visible_alias = "init-params", default_value = "kmeans", value_parser = parse_init, value_name = "INIT")]
    pub init_params: InitParams,
    /// Prior on the mixing weights: dirichlet_process or dirichlet_distribution
    #[arg(long = "weight_concentration_prior_type", visible_alias = "weight-concentration-prior-type", default_value = "dirichlet_process", value_parser = parse_prior_type, value_name = "TYPE")]
    pub weight_concentration_prior_type: WeightConcentrationPriorType,
    /// Concentration of the weight prior [default: 1 / n_components]
    #[arg(
        long = "weight_concentration_prior",
        visible_alias = "weight-concentration-prior",
        value_name = "GAMMA"
    )]
    pub weight_concentration_prior: Option<f64>,
    /// Precision prior on the component means [default: 1]
    #[arg(
        long = "mean_precision_prior",
        visible_alias = "mean-precision-prior",
        value_name = "BETA"
    )]
    pub mean_precision_prior: Option<f64>,
    /// Degrees of freedom of the Wishart prior, greater than n_features - 1 [default: n_features]
    #[arg(
        long = "degrees_of_freedom_prior",
        visible_alias = "degrees-of-freedom-prior",
        value_name = "NU"
    )]
    pub degrees_of_freedom_prior: Option<f64>,
    /// Seed of the random initialisations
    #[arg(
        long = "random_state",
        visible_alias = "random-state",
        default_value_t = 0,
        value_name = "SEED"
    )]
    pub random_state: u64,
}

impl BgmmArgs {
    /// The hyperparameters, with `default_components` when `--n_components` is not given.
    pub fn to_params(&self, default_components: usize) -> BgmmParams {
        BgmmParams {
            n_components: self.n_components.unwrap_or(default_components),
            tol: self.tol,
            reg_covar: self.reg_covar,
            max_iter: self.max_iter,
            n_init: self.n_init,
            init_params: self.init_params,
            weight_concentration_prior_type: self.weight_concentration_prior_type,
            weight_concentration_prior: self.weight_concentration_prior,
            mean_precision_prior: self.mean_precision_prior,
            mean_prior: None,
            degrees_of_freedom_prior: self.degrees_of_freedom_prior,
            covariance_prior: None,
            random_state: self.random_state,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        bgmm: BgmmArgs,
    }

    #[test]
    fn defaults_are_sklearns() {
        let cli = Cli::try_parse_from(["learn"]).unwrap();
        let p = cli.bgmm.to_params(4);
        assert_eq!(
            p,
            BgmmParams {
                n_components: 4,
                ..BgmmParams::default()
            }
        );
    }

    #[test]
    fn flags_use_sklearn_names_and_kebab_aliases() {
        let cli = Cli::try_parse_from([
            "learn",
            "--n_components",
            "7",
            "--reg-covar",
            "1e-4",
            "--init_params",
            "k-means++",
            "--weight_concentration_prior_type",
            "dirichlet_distribution",
            "--weight_concentration_prior",
            "0.5",
            "--random_state",
            "9",
        ])
        .unwrap();
        let p = cli.bgmm.to_params(4);
        assert_eq!(p.n_components, 7);
        assert_eq!(p.reg_covar, 1e-4);
        assert_eq!(p.init_params, InitParams::KmeansPlusPlus);
        assert_eq!(
            p.weight_concentration_prior_type,
            WeightConcentrationPriorType::DirichletDistribution
        );
        assert_eq!(p.weight_concentration_prior, Some(0.5));
        assert_eq!(p.random_state, 9);
        let err = Cli::try_parse_from(["learn", "--init_params", "spectral"])
            .err()
            .unwrap()
            .to_string();
        assert!(err.contains("unknown init_params `spectral`"), "{err}");
    }
}
