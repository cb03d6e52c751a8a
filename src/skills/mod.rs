//! Skills at compile time: recognising which skill a drawn cut is, and adapting it.
//!
//! A [`SkillModel`] is a validated [`SkillLibrary`] turned into the ProMP objects the math
//! needs. For a drawn cut (a [`crate::geom::sample::Observations`]) and every component
//! `k`, the observation phases `z_O` are embedded into the component's cutting segment,
//! `z_hat = z_s_k + z_O (z_e_k - z_s_k)`; the observed local x and y then have the exact
//! joint marginal `N(H mu_k, H Sigma_k H^T + Sigma_O)` ([`recognize`]), and the chosen
//! component is conditioned on them ([`SkillModel::adapt`]). Everything that depends only
//! on the component and the number of observations (the factor of the innovation
//! covariance, the gain, the posterior covariance) is computed once and cached, so a
//! drawn cut costs a few triangular solves and matrix-vector products.

pub mod plot;
pub mod recognize;

pub use recognize::{ComponentScore, Recognition};

use crate::library::SkillLibrary;
use crate::promp::condition::{ConditionError, Gaussian, Observed, Precomputed};
use crate::promp::{Basis, Trajectory};
use nalgebra::{DMatrix, DVector};
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

/// Number of intervals of an adapted mean path: it is evaluated at the phases
/// `i / PATH_INTERVALS`, `i = 0 … PATH_INTERVALS` (motion interpolates between them; at
/// 100 the interpolated path stays within 0.01 mm and 0.01° of the exact mean on the
/// examples).
pub const PATH_INTERVALS: usize = 100;

/// The phases at which an adapted mean path is evaluated.
pub fn path_phases() -> impl ExactSizeIterator<Item = f64> {
    (0..PATH_INTERVALS + 1).map(|i| i as f64 / PATH_INTERVALS as f64)
}

/// Which noise level a precomputation uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Purpose {
    /// Recognition: the library's `noise.recognition`.
    Recognition,
    /// Conditioning: the library's `noise.conditioning`.
    Conditioning,
}

/// A skill library ready for recognition and conditioning.
#[derive(Debug)]
pub struct SkillModel {
    /// The library it was built from.
    pub library: SkillLibrary,
    /// Basis and state dimension.
    pub trajectory: Trajectory,
    /// Each component's weight distribution.
    pub components: Vec<Gaussian>,
    /// Indices of the observed DoFs (`px`, `py`) in the state.
    pub observed_dofs: [usize; 2],
    cache: Mutex<HashMap<(usize, usize, Purpose), Arc<Precomputed>>>,
    path_basis: OnceLock<DMatrix<f64>>,
}

impl SkillModel {
    /// Builds the model of a validated library.
    pub fn new(library: SkillLibrary) -> SkillModel {
        let basis = Basis::new(library.basis.count, library.basis.width);
        let trajectory = Trajectory::new(basis, library.state_layout.len());
        let n = trajectory.weight_len();
        let components = library
            .components
            .iter()
            .map(|c| Gaussian {
                mean: DVector::from_column_slice(&c.mean),
                cov: DMatrix::from_fn(n, n, |i, j| c.covariance[i][j]),
            })
            .collect();
        let dof = |name: &str| {
            library
                .state_layout
                .iter()
                .position(|s| s == name)
                .expect("validated libraries have px and py")
        };
        let observed_dofs = [dof("px"), dof("py")];
        SkillModel {
            library,
            trajectory,
            components,
            observed_dofs,
            cache: Mutex::new(HashMap::new()),
            path_basis: OnceLock::new(),
        }
    }

    /// The basis rows at [`path_phases`] (`PATH_INTERVALS + 1` x `L`), the same for every
    /// cut: an adapted mean path is this matrix times the weights.
    pub fn path_basis(&self) -> &DMatrix<f64> {
        self.path_basis.get_or_init(|| {
            let phases: Vec<f64> = path_phases().collect();
            self.trajectory.basis.matrix(&phases)
        })
    }

    /// Index of the component called `name`.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.library.components.iter().position(|c| c.name == name)
    }

    /// Names of all skills, in library order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.library.components.iter().map(|c| c.name.as_str())
    }

    /// The phases `z_hat` of `m` equally spaced observations embedded into component
    /// `k`'s cutting segment.
    pub fn embedded_phases(&self, k: usize, m: usize) -> Vec<f64> {
        let c = &self.library.components[k];
        let last = (m.max(2) - 1) as f64;
        (0..m)
            .map(|i| c.cut_start + (i as f64 / last) * (c.cut_end - c.cut_start))
            .collect()
    }

    /// The cached precomputation for component `k`, `m` observations and `purpose`.
    pub fn precomputed(
        &self,
        k: usize,
        m: usize,
        purpose: Purpose,
    ) -> Result<Arc<Precomputed>, ConditionError> {
        let key = (k, m, purpose);
        if let Some(p) = self.cache.lock().expect("cache lock").get(&key) {
            return Ok(p.clone());
        }
        let sigma = match purpose {
            Purpose::Recognition => self.library.noise.recognition,
            Purpose::Conditioning => self.library.noise.conditioning,
        };
        let obs = Observed {
            dofs: self.observed_dofs.to_vec(),
            phases: self.embedded_phases(k, m),
            noise: vec![sigma * sigma; 2],
        };
        let p = Arc::new(Precomputed::new(
            &self.trajectory,
            &self.components[k],
            &obs,
        )?);
        self.cache
            .lock()
            .expect("cache lock")
            .insert(key, p.clone());
        Ok(p)
    }

    /// Conditions component `k` on the observed local points (time-major x, y pairs) and
    /// returns the posterior mean weights; the posterior covariance is
    /// [`Precomputed::posterior_cov`] of the same precomputation.
    pub fn adapt(
        &self,
        k: usize,
        local: &[nalgebra::Vector2<f64>],
    ) -> Result<(DVector<f64>, Arc<Precomputed>), ConditionError> {
        let pre = self.precomputed(k, local.len(), Purpose::Conditioning)?;
        let values = pack(local);
        Ok((pre.posterior_mean(&values)?, pre))
    }
}

/// Packs local points time-major: `[x_0, y_0, x_1, y_1, …]`.
pub fn pack(local: &[nalgebra::Vector2<f64>]) -> Vec<f64> {
    local.iter().flat_map(|p| [p.x, p.y]).collect()
}
