//! Ridge regression of trajectories onto the basis: one weight vector per demonstration.
//!
//! For each DoF `d`, `w_d = (Phi^T Phi + lambda I)^-1 Phi^T tau_d`, with `Phi` the `T x L`
//! basis matrix at the demonstration's phases and `tau_d` its `T` values of DoF `d`. The
//! block-diagonal structure of the full basis matrix means the DoFs are independent
//! problems sharing one `L x L` system, so it is factored once (Cholesky). Prepared
//! demonstrations are all resampled at the same phases, so [`Ridge`] precomputes the
//! projection `(Phi^T Phi + lambda I)^-1 Phi^T` once and each fit is one matrix product.
//!
//! Default `lambda` ([`DEFAULT_LAMBDA`]): `1e-6`. `Phi^T Phi` has entries of order `T / L`
//! (about 10 for 200 steps and 20 functions), so this keeps the system well defined for
//! any phases while biasing the weights by a relative amount near `1e-7`: the weights
//! reproduce the demonstrations rather than shrinking them toward zero (which, with
//! positions in metres, would pull every trajectory toward the frame's origin).

use super::Basis;
use nalgebra::{DMatrix, DVector};

/// Default ridge regularisation.
pub const DEFAULT_LAMBDA: f64 = 1e-6;

/// A precomputed ridge projection for fixed phases.
#[derive(Debug, Clone)]
pub struct Ridge {
    /// `(Phi^T Phi + lambda I)^-1 Phi^T`, `L x T`.
    projection: DMatrix<f64>,
}

impl Ridge {
    /// Precomputes the projection for the basis at `phases` with regularisation `lambda`.
    /// Returns `None` if the regularised system is not positive definite (only possible
    /// with `lambda <= 0` and too few distinct phases).
    pub fn new(basis: &Basis, phases: &[f64], lambda: f64) -> Option<Ridge> {
        let phi = basis.matrix(phases);
        let mut a = phi.tr_mul(&phi);
        for i in 0..a.nrows() {
            a[(i, i)] += lambda;
        }
        let chol = a.cholesky()?;
        let projection = chol.solve(&phi.transpose());
        Some(Ridge { projection })
    }

    /// Number of phases (rows of the states) this projection expects.
    pub fn steps(&self) -> usize {
        self.projection.ncols()
    }

    /// The weight vector `w = [w_1 … w_D]` (length `L * D`) of `states`, a `T x D` matrix
    /// (row `t` is the state at phase `t`).
    pub fn fit(&self, states: &DMatrix<f64>) -> DVector<f64> {
        assert_eq!(
            states.nrows(),
            self.steps(),
            "states rows must match the phases"
        );
        let w = &self.projection * states; // L x D, column d is w_d
        DVector::from_column_slice(w.as_slice())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::promp::basis::even_phases;
    use crate::promp::Trajectory;

    #[test]
    fn reproduces_smooth_trajectories() {
        let basis = Basis::default();
        let zs = even_phases(200);
        let states = DMatrix::from_fn(200, 3, |t, d| {
            let z = zs[t];
            match d {
                0 => 0.03 * (3.0 * z).sin() + 0.01 * z,
                1 => 0.02 * (1.0 - (2.0 * z - 1.0).powi(2)),
                _ => 0.4 * (z * 5.0).cos(),
            }
        });
        let ridge = Ridge::new(&basis, &zs, DEFAULT_LAMBDA).unwrap();
        let w = ridge.fit(&states);
        assert_eq!(w.len(), 60);
        let traj = Trajectory::new(basis, 3);
        for t in (0..200).step_by(7) {
            let y = traj.state(&w, zs[t]);
            for d in 0..3 {
                // 0.1 mm on centimetre-scale positions, 2e-3 on a 0.4-amplitude wave
                let tol = if d == 2 { 2e-3 } else { 1e-4 };
                assert!(
                    (y[d] - states[(t, d)]).abs() < tol,
                    "t={t} d={d} err={}",
                    (y[d] - states[(t, d)]).abs()
                );
            }
        }
    }
}
