//! Variational Bayesian Gaussian mixtures with a Dirichlet-process prior, matching
//! scikit-learn's `BayesianGaussianMixture` (full covariance).
