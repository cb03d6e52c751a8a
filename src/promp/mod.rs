//! Probabilistic movement primitives (ProMPs): basis functions, weights, trajectory
//! distributions and their conditioning on observations.
//!
//! A trajectory of `D` degrees of freedom over phase `z` in `[0, 1]` is written
//! `y(z) = Phi(z) w + eps`, with `Phi(z)` block-diagonal (one row of `L` normalised
//! Gaussian basis functions per DoF, [`basis`]) and `w = [w_1 … w_D]` (DoF-major, `w_d` in
//! `R^L`). Each demonstration becomes a weight vector by ridge regression
//! ([`regression`]); a distribution `N(mu, Sigma)` over weights is a distribution over
//! trajectories ([`trajectory`]); observing some DoFs at some phases and conditioning
//! on them adapts the whole movement ([`condition`]). Orientations enter the state as
//! the study's quaternion logarithm ([`quat`]).
//!
//! Names follow the ProMP literature (Paraschos et al. 2013) and the study's notation.

pub mod basis;
pub mod condition;
pub mod quat;
pub mod regression;
pub mod trajectory;

pub use basis::Basis;
pub use condition::{condition_batch, condition_recursive, ConditionError, Gaussian, Observed};
pub use condition::{
    log_likelihood_exact, log_likelihood_per_step, posterior_probabilities, Evidence, Precomputed,
};
pub use regression::Ridge;
pub use trajectory::{pose_to_state, state_to_pose, Trajectory};
